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

// The pairs of every block of every colour, run by every member of the team (the blocks of a
// colour taken one at a time; a barrier between the colours). Returns the largest
// |v_ab . r_ab| / (r_ab^2 + eta^2) of the pairs this member evaluated (0 if none).
template <int D, Ddt kDdt, bool kConc>
double pair_pass(const TeamMember& member, ColourCounters<D>& next, const CellList<D>& cells,
                 const PairConstants<D>& k, const HydrostaticSeries& hs,
                 InteractionWorkspace<D>& ws) {
  using Index = typename CellList<D>::Index;
  const Vec<D>* const x = cells.sorted_positions().data();
  const Vec<D>* const v = ws.vel.data();
  const double* const rho = ws.rho.data();
  const double* const pr = ws.p_rho2.data();
  const double* const m = ws.mass.data();
  const double* const V = ws.volume.data();
  const std::uint8_t* const fl = ws.role.data();
  Vec<D>* const acc = ws.acc.data();
  double* const drho = ws.drho.data();
  double* const ddt = ws.ddt.data();
  std::uint8_t* const nearb = ws.near_boundary.data();
  Vec<D>* const gradc = ws.grad_c.data();
  double* const divr = ws.div_r.data();

  double max_visc = 0.0;
  for (int colour = 0; colour < CellList<D>::kColours; ++colour) {
    const auto& blocks = ws.blocks[colour];
    member.for_dynamic(next[colour], blocks.size(), [&](std::size_t t) {
      for (std::size_t cell = blocks[t].first_cell; cell < blocks[t].end_cell; ++cell) {
        const Index a0 = cells.cell_begin(cell), a1 = cells.cell_end(cell);
        if (a0 == a1) continue;
        const typename CellList<D>::ForwardStencil fs = cells.forward_stencil(cell);
        for (Index a = a0; a < a1; ++a) {
          const Vec<D> xa = x[a], va = v[a];
          const bool fa = fl[a] == kFluidRole;
          const bool fluid_like_a = fa || fl[a] == kBufferRole;  // fluid or buffer
          const double rho_a = rho[a], pr_a = pr[a], m_a = m[a], V_a = V[a];
          Vec<D> acc_a = Vec<D>::Zero();
          double drho_a = 0.0, ddt_a = 0.0, mv = max_visc;
          Vec<D> gradc_a = Vec<D>::Zero();
          double divr_a = 0.0;
          bool near_a = false;

          auto pair = [&](Index b) {
            const Vec<D> rab = xa - x[b];
            const double r2 = rab.squaredNorm();
            const bool fb = fl[b] == kFluidRole;
            if (!fa && !fb) return;  // boundary-boundary pairs do not interact
            // fluid-fluid or fluid-buffer (the buffer particle's own terms are discarded)
            const bool both_fluid = fluid_like_a && (fb || fl[b] == kBufferRole);
            const double F = k.F(std::sqrt(r2));  // nabla_a W_ab = F r_ab = -nabla_b W_ba
            const Vec<D> vab = va - v[b];
            const double vr = vab.dot(rab);
            const double vis = MonaghanViscosity::rate(vr, r2, k.eta2);
            mv = std::max(mv, std::abs(vis));
            const double dv = F * vr;  // v_ab . nabla_a W_ab = v_ba . nabla_b W_ba
            drho_a += ContinuityEquation::pair(m[b], dv);  // eq. (7), for a and for b
            drho[b] += ContinuityEquation::pair(m_a, dv);
            if constexpr (kConc) {     // grad C and div r (particle_shifting.hpp)
              gradc_a += (V[b] * F) * rab;
              gradc[b] -= (V_a * F) * rab;
              const double fr2 = F * r2;  // r_ba . nabla_a W_ab = -F r^2 = r_ab . nabla_b W_ba
              divr_a -= V[b] * fr2;
              divr[b] -= V_a * fr2;
            }
            const double Pi = MonaghanViscosity::Pi(both_fluid ? k.visc_ff : k.visc_fb, vis,
                                                    rho_a + rho[b]);  // eq. (6)
            const double f = MomentumEquation::bracket_F(pr_a, pr[b], Pi, F);  // eq. (5)
            if (both_fluid) {
              acc_a -= (m[b] * f) * rab;
              acc[b] += (m_a * f) * rab;
              if constexpr (kDdt != Ddt::none) {  // eq. (9): psi_ab and psi_ba
                double h_ab = 0.0, h_ba = 0.0;
                if constexpr (kDdt == Ddt::fourtakas8) hs.both<8>(k.g.dot(rab), h_ab, h_ba);
                if constexpr (kDdt == Ddt::fourtakas16) hs.both<16>(k.g.dot(rab), h_ab, h_ba);
                if constexpr (kDdt == Ddt::fourtakas_pow) hs.both_pow(k.g.dot(rab), h_ab, h_ba);
                const double d = rho[b] - rho_a;
                const double w = k.ddt * (-F);
                ddt_a += DeltaSph::pair(w, d - h_ab, V[b]);
                ddt[b] += DeltaSph::pair(w, -d - h_ba, V_a);
              }
            } else if (fa) {  // b is a boundary particle: only a body particle feels the pair
              acc_a -= (m[b] * f) * rab;
              if (fl[b] == kBodyRole) acc[b] += (m_a * f) * rab;
              near_a = true;
            } else {  // a is the boundary particle
              acc[b] += (m_a * f) * rab;
              if (fl[a] == kBodyRole) acc_a -= (m[b] * f) * rab;
              nearb[b] = 1;
            }
          };
          // Candidates within 2h first, without a branch per candidate (about 1 in 3 is in
          // range), then the pairs: in batches of kBatch.
          auto range = [&](Index b0, Index b1) {
            Index batch[kBatch];
            for (Index b = b0; b < b1;) {
              int count = 0;
              for (; b < b1 && count < kBatch; ++b) {
                batch[count] = b;
                count += (xa - x[b]).squaredNorm() < k.r2max ? 1 : 0;
              }
              for (int q = 0; q < count; ++q) pair(batch[q]);
            }
          };
          range(a + 1, fs.own_end);
          for (int q = 0; q < fs.count; ++q) range(fs.ranges[q].first, fs.ranges[q].second);
          acc[a] += acc_a;
          drho[a] += drho_a;
          ddt[a] += ddt_a;
          if constexpr (kConc) {
            gradc[a] += gradc_a;
            divr[a] += divr_a;
          }
          if (near_a) nearb[a] = 1;
          max_visc = mv;
        }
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

template <int D>
void compute_rates(const Particles<D>& P, const CellList<D>& cells,
                   const InteractionParams<D>& prm, Rates<D>& out, InteractionWorkspace<D>& ws) {
  assert(prm.h > 0.0 && prm.eos.c0 > 0.0);
  assert(cells.size() == P.size());
  assert(cells.cell_size() >= 2.0 * prm.h);
  assert(P.vel.size() == P.size() && P.rho.size() == P.size() && P.p.size() == P.size() &&
         P.mass.size() == P.size() && P.kind.size() == P.size());
  const std::size_t n = P.size();
  const TaitEos& eos = prm.eos;
  const DeltaSph& dsph = prm.delta_sph;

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
  const bool conc = prm.concentration;
  ws.grad_c.resize(conc ? n : 0);
  ws.div_r.resize(conc ? n : 0);
  out.grad_c.resize(conc ? n : 0);
  out.div_r.resize(conc ? n : 0);
  out.acc.resize(n);  // every entry is written below
  out.drho.resize(n);
  for (int colour = 0; colour < CellList<D>::kColours; ++colour) {
    cells.colour_blocks(colour, kBlockRows, ws.blocks[colour]);
  }

  const WendlandKernel<D> kernel{prm.h};
  PairConstants<D> k;
  k.r2max = kernel.support() * kernel.support();
  k.F = kernel.grad_factor_in_support();
  k.eta2 = prm.viscosity.eta2(prm.h);
  k.visc_ff = prm.viscosity.coefficient(1.0, prm.h, eos.c0);
  k.visc_fb = prm.viscosity.coefficient(prm.visco_bound_factor, prm.h, eos.c0);
  k.ddt = dsph.coefficient(prm.h, eos.c0);
  k.g = prm.gravity;
  const HydrostaticSeries hs(eos, prm.gravity.norm() * kernel.support());
  Ddt mode = Ddt::none;
  if (dsph.delta > 0.0) {
    if (dsph.form == DeltaSph::Form::molteni_colagrossi) {
      mode = Ddt::molteni_colagrossi;
    } else {
      mode = hs.order() == 8    ? Ddt::fourtakas8
             : hs.order() == 16 ? Ddt::fourtakas16
                                : Ddt::fourtakas_pow;
    }
  }
  const auto& order = cells.order();

  ThreadTeam& team = team_for(n);
  ColourCounters<D> next{};
  std::vector<double> max_visc(static_cast<std::size_t>(team.size()), 0.0);
  team.run_timed([&](const TeamMember& member) {
    // The fields in slot order; the sums zeroed.
    member.for_static(n, [&](std::size_t s) {
      const std::size_t i = order[s];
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
    });
    member.barrier();  // all fields in place before the pairs
    max_visc[static_cast<std::size_t>(member.rank())] =
        conc ? pair_pass_ddt<D, true>(mode, member, next, cells, k, hs, ws)
             : pair_pass_ddt<D, false>(mode, member, next, cells, k, hs, ws);
    // Back to particle order: gravity, prescribed motion, the near-boundary rule of eq. (9).
    member.for_static(n, [&](std::size_t s) {
      const std::size_t i = order[s];
      if (conc) {
        out.grad_c[i] = ws.grad_c[s];
        out.div_r[i] = ws.div_r[s];
      }
      if (ws.role[s] == kFluidRole) {
        out.acc[i] = ws.acc[s] + prm.gravity;
        const bool use_ddt = mode != Ddt::none && !ws.near_boundary[s];
        out.drho[i] = use_ddt ? ws.drho[s] + ws.ddt[s] : ws.drho[s];
      } else {
        // Body particles: the fluid's pair terms (rigid_body.hpp); other boundaries: prescribed.
        out.acc[i] = ws.role[s] == kBodyRole ? ws.acc[s] : Vec<D>::Zero();
        out.drho[i] = ws.drho[s];
      }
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
