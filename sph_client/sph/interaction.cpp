#include "sph_client/sph/interaction.hpp"

#include <cstddef>

#include "sph_client/sph/parallel.hpp"
#include "sph_client/sph/wendland_kernel.hpp"

namespace wavebroker::sph {

HydrostaticSeries::HydrostaticSeries(const TaitEos& e, double max_abs_g_dot_r) : eos(e) {
  rho0 = e.rho0;
  x_per_g_dot_r = -e.rho0 / e.B();
  const double a = 1.0 / e.gamma;
  const double x_max = std::abs(x_per_g_dot_r) * max_abs_g_dot_r;
  // See the header for the bound: |x|^K (1 + |x|) / ((K + 1)(1 - |x|)) < 1e-20 for both.
  K = !(a > 0.0 && a < 1.0) ? 0 : x_max <= 0x1p-8 ? 8 : x_max <= 0x1p-4 ? 16 : 0;
  c[0] = 1.0;
  for (int k = 1; k <= kMaxOrder; ++k) c[k] = c[k - 1] * (a - (k - 1)) / k;  // C(a, k)
}

template <int D>
void update_pressure(Particles<D>& P, const TaitEos& eos) {
  assert(P.p.size() == P.size() && P.rho.size() == P.size());
  const int whole = WholePower::exponent_of(eos.gamma);
  if (whole == 0) {
    parallel_for(P.size(), [&](std::size_t a) { P.p[a] = eos.pressure(P.rho[a]); });
    return;
  }
  const double B = eos.B(), rho0 = eos.rho0;
  parallel_for(P.size(), [&](std::size_t a) {
    assert(P.rho[a] > 0.0);
    P.p[a] = B * (WholePower::of(P.rho[a] / rho0, whole) - 1.0);
  });
}

template <int D>
std::size_t InteractionWorkspace<D>::memory_bytes() const {
  auto b = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  std::size_t n = b(vel) + b(rho) + b(p_rho2) + b(mass) + b(volume) + b(role) + b(acc) +
                  b(drho) + b(ddt) + b(near_boundary) + b(grad_c) + b(div_r);
  for (const auto& bl : blocks) n += b(bl);
  return n;
}

template <int D>
InteractionWorkspace<D>& thread_workspace() {
  static thread_local InteractionWorkspace<D> ws;
  return ws;
}

namespace {

// Rows of cells per block of the parallel pair loop (CellList::colour_blocks). Fixed, not derived
// from the thread count: the order of the additions, and so the result, depends on it.
constexpr std::uint32_t kBlockRows = 4;
// Candidates per batch of the pair loop's distance filter.
constexpr int kBatch = 64;
// InteractionWorkspace::role: the particle's role in the pair loop.
// kBufferRole: an open-boundary buffer particle, a fluid neighbour's fluid-fluid partner.
constexpr std::uint8_t kBoundaryRole = 0, kFluidRole = 1, kBodyRole = 2, kBufferRole = 3;

enum class Ddt { none, molteni_colagrossi, fourtakas8, fourtakas16, fourtakas_pow };

// Constants of the pair terms, from InteractionParams, once per evaluation.
template <int D>
struct PairConstants {
  double r2max;  // (2h)^2 [m^2]
  typename WendlandKernel<D>::GradFactor F;  // nabla_a W_ab = F(r) r_ab
  double eta2;     // [m^2]
  double visc_ff;  // MonaghanViscosity::coefficient of fluid-fluid pairs [m^2/s]
  double visc_fb;  // the same with visco_bound_factor (fluid-boundary pairs)
  double ddt;      // DeltaSph::coefficient [m^2/s]
  Vec<D> g;        // [m/s^2]
};

// One shared block counter per colour of the pair loop.
template <int D>
using ColourCounters = std::array<std::atomic<std::size_t>, CellList<D>::kColours>;

// The fields the pair loop reads and the sums it adds to, in the cell list's slot order.
template <int D>
struct PairFields {
  const Vec<D>* x;
  const Vec<D>* v;
  const double *rho, *pr, *m, *V;  // rho, p/rho^2, mass, volume
  const std::uint8_t* fl;          // role
  Vec<D>* acc;
  double *drho, *ddt;
  std::uint8_t* nearb;
  Vec<D>* gradc;
  double* divr;
};

template <int D>
PairFields<D> pair_fields(const CellList<D>& cells, InteractionWorkspace<D>& ws) {
  return {cells.sorted_positions().data(), ws.vel.data(), ws.rho.data(), ws.p_rho2.data(),
          ws.mass.data(), ws.volume.data(), ws.role.data(), ws.acc.data(), ws.drho.data(),
          ws.ddt.data(), ws.near_boundary.data(), ws.grad_c.data(), ws.div_r.data()};
}

// Particle a of the pair loop: its fields, and its sums over its pairs (added to the workspace
// once its pairs are done).
template <int D>
struct ParticleA {
  Vec<D> x, v;
  bool fluid, fluid_like, body;  // fluid_like: fluid or buffer
  double rho, pr, m, V;
  Vec<D> acc = Vec<D>::Zero(), gradc = Vec<D>::Zero();
  double drho = 0.0, ddt = 0.0, divr = 0.0, mv = 0.0;
  bool near = false;
};

// The terms of the pair {a, b}: eqs. (5)-(7) and (9), and grad C / div r, added to a's sums and
// to b's slots with the signs the equations give.
template <int D, Ddt kDdt, bool kConc>
[[gnu::always_inline]] inline void add_pair(const PairFields<D>& f, const PairConstants<D>& k,
                                            const HydrostaticSeries& hs, ParticleA<D>& A,
                                            std::size_t b) {
  const Vec<D> rab = A.x - f.x[b];
  const double r2 = rab.squaredNorm();
  const bool fb = f.fl[b] == kFluidRole;
  if (!A.fluid && !fb) return;  // boundary-boundary pairs do not interact
  // fluid-fluid or fluid-buffer (the buffer particle's own terms are discarded)
  const bool both_fluid = A.fluid_like && (fb || f.fl[b] == kBufferRole);
  const double F = k.F(std::sqrt(r2));  // nabla_a W_ab = F r_ab = -nabla_b W_ba
  const Vec<D> vab = A.v - f.v[b];
  const double vr = vab.dot(rab);
  const double vis = MonaghanViscosity::rate(vr, r2, k.eta2);
  A.mv = std::max(A.mv, std::abs(vis));
  const double dv = F * vr;  // v_ab . nabla_a W_ab = v_ba . nabla_b W_ba
  A.drho += ContinuityEquation::pair(f.m[b], dv);  // eq. (7), for a and for b
  f.drho[b] += ContinuityEquation::pair(A.m, dv);
  if constexpr (kConc) {  // grad C and div r (particle_shifting.hpp)
    A.gradc += (f.V[b] * F) * rab;
    f.gradc[b] -= (A.V * F) * rab;
    const double fr2 = F * r2;  // r_ba . nabla_a W_ab = -F r^2 = r_ab . nabla_b W_ba
    A.divr -= f.V[b] * fr2;
    f.divr[b] -= A.V * fr2;
  }
  const double Pi = MonaghanViscosity::Pi(both_fluid ? k.visc_ff : k.visc_fb, vis,
                                          A.rho + f.rho[b]);  // eq. (6)
  const double fo = MomentumEquation::bracket_F(A.pr, f.pr[b], Pi, F);  // eq. (5)
  if (both_fluid) {
    A.acc -= (f.m[b] * fo) * rab;
    f.acc[b] += (A.m * fo) * rab;
    if constexpr (kDdt != Ddt::none) {  // eq. (9): psi_ab and psi_ba
      double h_ab = 0.0, h_ba = 0.0;
      if constexpr (kDdt == Ddt::fourtakas8) hs.both<8>(k.g.dot(rab), h_ab, h_ba);
      if constexpr (kDdt == Ddt::fourtakas16) hs.both<16>(k.g.dot(rab), h_ab, h_ba);
      if constexpr (kDdt == Ddt::fourtakas_pow) hs.both_pow(k.g.dot(rab), h_ab, h_ba);
      const double d = f.rho[b] - A.rho;
      const double w = k.ddt * (-F);
      A.ddt += DeltaSph::pair(w, d - h_ab, f.V[b]);
      f.ddt[b] += DeltaSph::pair(w, -d - h_ba, A.V);
    }
  } else if (A.fluid) {  // b is a boundary particle: only a body particle feels the pair
    A.acc -= (f.m[b] * fo) * rab;
    if (f.fl[b] == kBodyRole) f.acc[b] += (A.m * fo) * rab;
    A.near = true;
  } else {  // a is the boundary particle
    f.acc[b] += (A.m * fo) * rab;
    if (A.body) A.acc -= (f.m[b] * fo) * rab;
    f.nearb[b] = 1;
  }
}

// Every pair {a, b} with a in `cell` and b in a later slot of that cell or in its forward
// stencil: the terms added to both. Returns max_visc raised by these pairs.
template <int D, Ddt kDdt, bool kConc>
[[gnu::always_inline]] inline double cell_pairs(const PairFields<D>& f, const CellList<D>& cells,
                                                std::size_t cell, const PairConstants<D>& k,
                                                const HydrostaticSeries& hs, double max_visc) {
  using Index = typename CellList<D>::Index;
  const Index a0 = cells.cell_begin(cell), a1 = cells.cell_end(cell);
  if (a0 == a1) return max_visc;
  const typename CellList<D>::ForwardStencil fs = cells.forward_stencil(cell);
  for (Index a = a0; a < a1; ++a) {
    const std::uint8_t role = f.fl[a];
    ParticleA<D> A{f.x[a], f.v[a], role == kFluidRole, role == kFluidRole || role == kBufferRole,
                   role == kBodyRole, f.rho[a], f.pr[a], f.m[a], f.V[a]};
    A.mv = max_visc;
    // Candidates within 2h first, without a branch per candidate (about 1 in 3 is in range),
    // then the pairs: in batches of kBatch.
    const auto range = [&](Index b0, Index b1) {
      Index batch[kBatch];
      for (Index b = b0; b < b1;) {
        int count = 0;
        for (; b < b1 && count < kBatch; ++b) {
          batch[count] = b;
          count += (A.x - f.x[b]).squaredNorm() < k.r2max ? 1 : 0;
        }
        for (int q = 0; q < count; ++q) add_pair<D, kDdt, kConc>(f, k, hs, A, batch[q]);
      }
    };
    range(a + 1, fs.own_end);
    for (int q = 0; q < fs.count; ++q) range(fs.ranges[q].first, fs.ranges[q].second);
    f.acc[a] += A.acc;
    f.drho[a] += A.drho;
    f.ddt[a] += A.ddt;
    if constexpr (kConc) {
      f.gradc[a] += A.gradc;
      f.divr[a] += A.divr;
    }
    if (A.near) f.nearb[a] = 1;
    max_visc = A.mv;
  }
  return max_visc;
}

// The pairs of every block of every colour, run by every member of the team (the blocks of a
// colour taken one at a time; a barrier between the colours). Returns the largest
// |v_ab . r_ab| / (r_ab^2 + eta^2) of the pairs this member evaluated (0 if none).
template <int D, Ddt kDdt, bool kConc>
double pair_pass(const TeamMember& member, ColourCounters<D>& next, const CellList<D>& cells,
                 const PairConstants<D>& k, const HydrostaticSeries& hs,
                 InteractionWorkspace<D>& ws) {
  const PairFields<D> f = pair_fields(cells, ws);
  double max_visc = 0.0;
  for (int colour = 0; colour < CellList<D>::kColours; ++colour) {
    const auto& blocks = ws.blocks[colour];
    member.for_dynamic(next[colour], blocks.size(), [&](std::size_t t) {
      for (std::size_t cell = blocks[t].first_cell; cell < blocks[t].end_cell; ++cell) {
        max_visc = cell_pairs<D, kDdt, kConc>(f, cells, cell, k, hs, max_visc);
      }
    });
    member.barrier();  // the next colour's blocks touch this colour's particles
  }
  return max_visc;
}

template <int D, bool kConc>
double pair_pass_ddt(Ddt mode, const TeamMember& m, ColourCounters<D>& next,
                     const CellList<D>& cells, const PairConstants<D>& k,
                     const HydrostaticSeries& hs, InteractionWorkspace<D>& ws) {
  switch (mode) {
    case Ddt::none: return pair_pass<D, Ddt::none, kConc>(m, next, cells, k, hs, ws);
    case Ddt::molteni_colagrossi:
      return pair_pass<D, Ddt::molteni_colagrossi, kConc>(m, next, cells, k, hs, ws);
    case Ddt::fourtakas8: return pair_pass<D, Ddt::fourtakas8, kConc>(m, next, cells, k, hs, ws);
    case Ddt::fourtakas16: return pair_pass<D, Ddt::fourtakas16, kConc>(m, next, cells, k, hs, ws);
    case Ddt::fourtakas_pow:
      return pair_pass<D, Ddt::fourtakas_pow, kConc>(m, next, cells, k, hs, ws);
  }
  return 0.0;
}

}  // namespace

namespace {

// The workspace and the output sized for n particles, and the blocks of cells of each colour.
template <int D>
void size_for(std::size_t n, bool conc, const CellList<D>& cells, InteractionWorkspace<D>& ws,
              Rates<D>& out) {
  ws.vel.resize(n);
  ws.rho.resize(n);
  ws.p_rho2.resize(n);
  ws.mass.resize(n);
  ws.volume.resize(n);
  ws.role.resize(n);
  ws.acc.resize(n);
  ws.drho.resize(n);
  ws.ddt.resize(n);
  ws.near_boundary.resize(n);
  ws.grad_c.resize(conc ? n : 0);
  ws.div_r.resize(conc ? n : 0);
  out.grad_c.resize(conc ? n : 0);
  out.div_r.resize(conc ? n : 0);
  out.acc.resize(n);  // every entry is written by write_back
  out.drho.resize(n);
  for (int colour = 0; colour < CellList<D>::kColours; ++colour) {
    cells.colour_blocks(colour, kBlockRows, ws.blocks[colour]);
  }
}

template <int D>
PairConstants<D> pair_constants(const InteractionParams<D>& prm) {
  const WendlandKernel<D> kernel{prm.h};
  PairConstants<D> k;
  k.r2max = kernel.support() * kernel.support();
  k.F = kernel.grad_factor_in_support();
  k.eta2 = prm.viscosity.eta2(prm.h);
  k.visc_ff = prm.viscosity.coefficient(1.0, prm.h, prm.eos.c0);
  k.visc_fb = prm.viscosity.coefficient(prm.visco_bound_factor, prm.h, prm.eos.c0);
  k.ddt = prm.delta_sph.coefficient(prm.h, prm.eos.c0);
  k.g = prm.gravity;
  return k;
}

Ddt ddt_mode(const DeltaSph& dsph, const HydrostaticSeries& hs) {
  if (!(dsph.delta > 0.0)) return Ddt::none;
  if (dsph.form == DeltaSph::Form::molteni_colagrossi) return Ddt::molteni_colagrossi;
  return hs.order() == 8 ? Ddt::fourtakas8 : hs.order() == 16 ? Ddt::fourtakas16 : Ddt::fourtakas_pow;
}

// Slot s of the workspace from particle i: its fields, and its sums zeroed.
template <int D>
void fill_slot(const Particles<D>& P, std::size_t i, std::size_t s, bool conc,
               InteractionWorkspace<D>& ws) {
  const double rho = P.rho[i];
  assert(rho > 0.0);
  ws.vel[s] = P.vel[i];
  ws.rho[s] = rho;
  ws.p_rho2[s] = P.p[i] / (rho * rho);
  ws.mass[s] = P.mass[i];
  ws.volume[s] = P.mass[i] / rho;
  ws.role[s] = P.kind[i] == ParticleKind::fluid  ? kFluidRole
               : P.kind[i] == ParticleKind::body ? kBodyRole
               : is_buffer(P.kind[i])            ? kBufferRole
                                                 : kBoundaryRole;
  ws.acc[s].setZero();
  ws.drho[s] = 0.0;
  ws.ddt[s] = 0.0;
  ws.near_boundary[s] = 0;
  if (conc) {
    ws.grad_c[s].setZero();
    ws.div_r[s] = 0.0;
  }
}

// Slot s back to particle i's rates: gravity, prescribed motion, the near-boundary rule of
// eq. (9).
template <int D>
void write_back(const InteractionWorkspace<D>& ws, std::size_t s, std::size_t i, bool conc,
                Ddt mode, const Vec<D>& gravity, Rates<D>& out) {
  if (conc) {
    out.grad_c[i] = ws.grad_c[s];
    out.div_r[i] = ws.div_r[s];
  }
  if (ws.role[s] == kFluidRole) {
    out.acc[i] = ws.acc[s] + gravity;
    const bool use_ddt = mode != Ddt::none && !ws.near_boundary[s];
    out.drho[i] = use_ddt ? ws.drho[s] + ws.ddt[s] : ws.drho[s];
  } else {
    // Body particles: the fluid's pair terms (rigid_body.hpp); other boundaries: prescribed.
    out.acc[i] = ws.role[s] == kBodyRole ? ws.acc[s] : Vec<D>::Zero();
    out.drho[i] = ws.drho[s];
  }
}

}  // namespace

template <int D>
void compute_rates(const Particles<D>& P, const CellList<D>& cells,
                   const InteractionParams<D>& prm, Rates<D>& out, InteractionWorkspace<D>& ws) {
  assert(prm.h > 0.0 && prm.eos.c0 > 0.0);
  assert(cells.size() == P.size());
  assert(cells.cell_size() >= 2.0 * prm.h);
  assert(P.vel.size() == P.size() && P.rho.size() == P.size() && P.p.size() == P.size() &&
         P.mass.size() == P.size() && P.kind.size() == P.size());
  const std::size_t n = P.size();
  const bool conc = prm.concentration;
  size_for(n, conc, cells, ws, out);
  const PairConstants<D> k = pair_constants(prm);
  const HydrostaticSeries hs(prm.eos, prm.gravity.norm() * (2.0 * prm.h));  // g (2h): the widest pair
  const Ddt mode = ddt_mode(prm.delta_sph, hs);
  const auto& order = cells.order();

  ThreadTeam& team = team_for(n);
  ColourCounters<D> next{};
  std::vector<double> max_visc(static_cast<std::size_t>(team.size()), 0.0);
  team.run_timed([&](const TeamMember& member) {
    member.for_static(n, [&](std::size_t s) { fill_slot(P, order[s], s, conc, ws); });
    member.barrier();  // all fields in place before the pairs
    max_visc[static_cast<std::size_t>(member.rank())] =
        conc ? pair_pass_ddt<D, true>(mode, member, next, cells, k, hs, ws)
             : pair_pass_ddt<D, false>(mode, member, next, cells, k, hs, ws);
    member.for_static(n, [&](std::size_t s) {
      write_back(ws, s, order[s], conc, mode, prm.gravity, out);
    });
  });
  out.max_visc = *std::max_element(max_visc.begin(), max_visc.end());
}

template <int D>
void compute_rates(const Particles<D>& P, const CellList<D>& cells,
                   const InteractionParams<D>& prm, Rates<D>& out) {
  compute_rates(P, cells, prm, out, thread_workspace<D>());
}

template void update_pressure<2>(Particles<2>&, const TaitEos&);
template void update_pressure<3>(Particles<3>&, const TaitEos&);
template void compute_rates<2>(const Particles<2>&, const CellList<2>&,
                               const InteractionParams<2>&, Rates<2>&);
template void compute_rates<3>(const Particles<3>&, const CellList<3>&,
                               const InteractionParams<3>&, Rates<3>&);
template void compute_rates<2>(const Particles<2>&, const CellList<2>&,
                               const InteractionParams<2>&, Rates<2>&, InteractionWorkspace<2>&);
template void compute_rates<3>(const Particles<3>&, const CellList<3>&,
                               const InteractionParams<3>&, Rates<3>&, InteractionWorkspace<3>&);
template InteractionWorkspace<2>& thread_workspace<2>();
template InteractionWorkspace<3>& thread_workspace<3>();
template class InteractionWorkspace<2>;
template class InteractionWorkspace<3>;

}  // namespace wavebroker::sph
