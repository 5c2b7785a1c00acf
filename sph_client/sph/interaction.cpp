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
  const auto n = static_cast<std::ptrdiff_t>(P.size());
  assert(P.p.size() == P.size() && P.rho.size() == P.size());
  const int whole = WholePower::exponent_of(eos.gamma);
  const bool threads = use_threads(P.size());
  if (whole == 0) {
#pragma omp parallel for schedule(static) if (threads)
    for (std::ptrdiff_t a = 0; a < n; ++a) P.p[a] = eos.pressure(P.rho[a]);
    return;
  }
  const double B = eos.B(), rho0 = eos.rho0;
#pragma omp parallel for schedule(static) if (threads)
  for (std::ptrdiff_t a = 0; a < n; ++a) {
    assert(P.rho[a] > 0.0);
    P.p[a] = B * (WholePower::of(P.rho[a] / rho0, whole) - 1.0);
  }
}

template <int D>
ParticleRates<D> particle_rates(const Particles<D>& P, const CellList<D>& cells,
                                const InteractionParams<D>& prm, std::size_t a) {
  using Speed = typename InteractionParams<D>::ViscositySoundSpeed;
  const WendlandKernel<D> kernel{prm.h};
  const TaitEos& eos = prm.eos;
  const DeltaSph& ddt = prm.delta_sph;
  const double h = prm.h;
  const double eta2 = prm.viscosity.eta2(h);
  const bool mean_c = prm.visc_sound_speed == Speed::pair_mean;

  MonaghanViscosity visc_bound = prm.viscosity;  // fluid-boundary pairs
  visc_bound.alpha *= prm.visco_bound_factor;

  const bool fluid_a = P.kind[a] == ParticleKind::fluid;
  const bool ddt_a = fluid_a && ddt.delta > 0.0;
  const double rho_a = P.rho[a];
  const double p_a = P.p[a];
  const Vec<D> v_a = P.vel[a];
  const double c_a = mean_c ? eos.sound_speed(rho_a) : eos.c0;

  ParticleRates<D> out;
  double ddt_sum = 0.0;
  bool boundary_neighbour = false;
  const bool body_a = P.kind[a] == ParticleKind::body;
  cells.for_each_neighbour(a, kernel.support(), [&](std::size_t b, const Vec<D>& r_ab, double r) {
    const bool fluid_b = P.kind[b] == ParticleKind::fluid;
    if (!fluid_a && !fluid_b) return;  // boundary-boundary pairs do not interact
    const bool fluid_like_b = fluid_b || is_buffer(P.kind[b]);  // a fluid-buffer pair: fluid-fluid
    const double m_b = P.mass[b];
    const double rho_b = P.rho[b];
    const double r2 = r_ab.squaredNorm();
    const Vec<D> grad_W = kernel.grad(r_ab, r);
    const Vec<D> v_ab = v_a - P.vel[b];
    const double vr = v_ab.dot(r_ab);

    out.max_visc = std::max(out.max_visc, std::abs(MonaghanViscosity::rate(vr, r2, eta2)));
    out.drho += ContinuityEquation::pair<D>(m_b, v_ab, grad_W);  // eq. (7)
    if (!fluid_a && !body_a) return;

    const double c = mean_c ? 0.5 * (c_a + eos.sound_speed(rho_b)) : eos.c0;
    const double Pi = (fluid_a && fluid_like_b ? prm.viscosity : visc_bound)
                          .Pi(vr, r2, h, c, 0.5 * (rho_a + rho_b));
    const double bracket = MomentumEquation::pressure_term(p_a, rho_a, P.p[b], rho_b) + Pi;
    out.acc += MomentumEquation::pair<D>(m_b, bracket, grad_W);  // eqs. (5), (6)
    if (!fluid_a) return;  // a body particle: the pressure and viscosity of its fluid neighbours

    if (!fluid_like_b) {
      boundary_neighbour = true;
      return;
    }
    if (ddt_a) {  // eq. (9)
      const double psi = ddt.psi(rho_a, rho_b, eos, prm.gravity.dot(r_ab));
      ddt_sum += ddt.pair(h, eos.c0, psi, kernel.grad_factor(r), m_b / rho_b);
    }
  });

  if (ddt_a && !(boundary_neighbour &&
                 ddt.near_boundary == DeltaSph::NearBoundary::off_for_particle)) {
    out.drho += ddt_sum;
  }
  if (fluid_a) {
    out.acc += prm.gravity;
  } else if (!body_a) {
    out.acc.setZero();  // prescribed motion
  }
  return out;
}

template <int D>
std::size_t InteractionWorkspace<D>::memory_bytes() const {
  auto b = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  std::size_t n = b(vel) + b(rho) + b(p_rho2) + b(mass) + b(volume) + b(c) + b(fluid) + b(acc) +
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
// InteractionWorkspace::fluid: the particle's role in the pair loop.
// kBufferRole: an open-boundary buffer particle, a fluid neighbour's fluid-fluid partner.
constexpr std::uint8_t kBoundaryRole = 0, kFluidRole = 1, kBodyRole = 2, kBufferRole = 3;

enum class Ddt { none, molteni_colagrossi, fourtakas8, fourtakas16, fourtakas_pow };

// Constants of the pair terms, from InteractionParams, once per evaluation.
template <int D>
struct PairConstants {
  double r2max;    // (2h)^2 [m^2]
  double inv_2h;   // 1 / (2h) [1/m]
  double F0;       // F(0) = -5 alpha_D / h^2, F(r) = F0 (1 - r/(2h))^3 [1/m^(D+2)]
  double eta2;     // [m^2]
  double visc_ff;  // Pi = visc_ff c_ab min(vis, 0) / (rho_a + rho_b), fluid-fluid pairs
  double visc_fb;  // the same with alpha visco_bound_factor (fluid-boundary pairs)
  double ddt;      // 2 delta h c0 [m^2/s]
  Vec<D> g;        // [m/s^2]
};

// The pairs of every block of every colour, run by the threads of the enclosing parallel region
// (orphaned `omp for`; its implicit barrier separates the colours). Returns the largest
// |v_ab . r_ab| / (r_ab^2 + eta^2) of the pairs this thread evaluated (0 if none).
template <int D, bool kMeanC, Ddt kDdt, bool kConc>
double pair_pass(const CellList<D>& cells, const PairConstants<D>& k,
                 const HydrostaticSeries& hs, InteractionWorkspace<D>& ws) {
  using Index = typename CellList<D>::Index;
  const Vec<D>* const x = cells.sorted_positions().data();
  const Vec<D>* const v = ws.vel.data();
  const double* const rho = ws.rho.data();
  const double* const pr = ws.p_rho2.data();
  const double* const m = ws.mass.data();
  const double* const V = ws.volume.data();
  const double* const cs = ws.c.data();
  const std::uint8_t* const fl = ws.fluid.data();
  Vec<D>* const acc = ws.acc.data();
  double* const drho = ws.drho.data();
  double* const ddt = ws.ddt.data();
  std::uint8_t* const nearb = ws.near_boundary.data();
  Vec<D>* const gradc = ws.grad_c.data();
  double* const divr = ws.div_r.data();

  double max_visc = 0.0;
  for (int colour = 0; colour < CellList<D>::kColours; ++colour) {
    const auto& blocks = ws.blocks[colour];
    const auto nblocks = static_cast<std::ptrdiff_t>(blocks.size());
#pragma omp for schedule(dynamic, 1)
    for (std::ptrdiff_t t = 0; t < nblocks; ++t) {
      for (std::size_t cell = blocks[t].first_cell; cell < blocks[t].end_cell; ++cell) {
        const Index a0 = cells.cell_begin(cell), a1 = cells.cell_end(cell);
        if (a0 == a1) continue;
        const typename CellList<D>::ForwardStencil fs = cells.forward_stencil(cell);
        for (Index a = a0; a < a1; ++a) {
          const Vec<D> xa = x[a], va = v[a];
          const bool fa = fl[a] == kFluidRole;
          const bool fluid_like_a = fa || fl[a] == kBufferRole;  // fluid or buffer
          const double rho_a = rho[a], pr_a = pr[a], m_a = m[a], V_a = V[a];
          const double c_a = kMeanC ? cs[a] : 0.0;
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
            const double r = std::sqrt(r2);
            const double s = 1.0 - r * k.inv_2h;
            const double F = k.F0 * (s * s * s);  // nabla_a W_ab = F r_ab = -nabla_b W_ba
            const Vec<D> vab = va - v[b];
            const double vr = vab.dot(rab);
            const double vis = vr / (r2 + k.eta2);  // mu_ab / h
            mv = std::max(mv, std::abs(vis));
            const double dv = F * vr;  // v_ab . nabla_a W_ab = v_ba . nabla_b W_ba
            drho_a += m[b] * dv;       // eq. (7), for a and for b
            drho[b] += m_a * dv;
            if constexpr (kConc) {     // grad C and div r (particle_shifting.hpp)
              gradc_a += (V[b] * F) * rab;
              gradc[b] -= (V_a * F) * rab;
              const double fr2 = F * r2;  // r_ba . nabla_a W_ab = -F r^2 = r_ab . nabla_b W_ba
              divr_a -= V[b] * fr2;
              divr[b] -= V_a * fr2;
            }
            // eq. (6): Pi_ab > 0 only for approaching pairs (vis < 0)
            const double visc = both_fluid ? k.visc_ff : k.visc_fb;
            const double c_ab = kMeanC ? c_a + cs[b] : 1.0;
            const double Pi = visc * c_ab * std::min(vis, 0.0) / (rho_a + rho[b]);
            const double f = (pr_a + pr[b] + Pi) * F;  // eq. (5): the bracket times F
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
                ddt_a += w * (d - h_ab) * V[b];
                ddt[b] += w * (-d - h_ba) * V_a;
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
    }
  }
  return max_visc;
}

template <int D, bool kMeanC, bool kConc>
double pair_pass_ddt(Ddt mode, const CellList<D>& cells, const PairConstants<D>& k,
                     const HydrostaticSeries& hs, InteractionWorkspace<D>& ws) {
  switch (mode) {
    case Ddt::none: return pair_pass<D, kMeanC, Ddt::none, kConc>(cells, k, hs, ws);
    case Ddt::molteni_colagrossi:
      return pair_pass<D, kMeanC, Ddt::molteni_colagrossi, kConc>(cells, k, hs, ws);
    case Ddt::fourtakas8: return pair_pass<D, kMeanC, Ddt::fourtakas8, kConc>(cells, k, hs, ws);
    case Ddt::fourtakas16: return pair_pass<D, kMeanC, Ddt::fourtakas16, kConc>(cells, k, hs, ws);
    case Ddt::fourtakas_pow:
      return pair_pass<D, kMeanC, Ddt::fourtakas_pow, kConc>(cells, k, hs, ws);
  }
  return 0.0;
}

template <int D>
double pair_pass_all(bool mean_c, bool conc, Ddt mode, const CellList<D>& cells,
                     const PairConstants<D>& k, const HydrostaticSeries& hs,
                     InteractionWorkspace<D>& ws) {
  if (conc) {
    return mean_c ? pair_pass_ddt<D, true, true>(mode, cells, k, hs, ws)
                  : pair_pass_ddt<D, false, true>(mode, cells, k, hs, ws);
  }
  return mean_c ? pair_pass_ddt<D, true, false>(mode, cells, k, hs, ws)
                : pair_pass_ddt<D, false, false>(mode, cells, k, hs, ws);
}

}  // namespace

template <int D>
void compute_rates(const Particles<D>& P, const CellList<D>& cells,
                   const InteractionParams<D>& prm, Rates<D>& out, InteractionWorkspace<D>& ws) {
  using Speed = typename InteractionParams<D>::ViscositySoundSpeed;
  assert(prm.h > 0.0 && prm.eos.c0 > 0.0);
  assert(cells.size() == P.size());
  assert(cells.cell_size() >= 2.0 * prm.h);
  assert(P.vel.size() == P.size() && P.rho.size() == P.size() && P.p.size() == P.size() &&
         P.mass.size() == P.size() && P.kind.size() == P.size());
  const std::size_t n = P.size();
  const auto ns = static_cast<std::ptrdiff_t>(n);
  const bool mean_c = prm.visc_sound_speed == Speed::pair_mean;
  const TaitEos& eos = prm.eos;
  const DeltaSph& dsph = prm.delta_sph;

  ws.vel.resize(n);
  ws.rho.resize(n);
  ws.p_rho2.resize(n);
  ws.mass.resize(n);
  ws.volume.resize(n);
  ws.c.resize(mean_c ? n : 0);
  ws.fluid.resize(n);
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
  k.inv_2h = 1.0 / kernel.support();
  k.F0 = kernel.grad_factor(0.0);
  k.eta2 = prm.viscosity.eta2(prm.h);
  // Pi = -alpha c h vis / rhobar = (-2 alpha h c) vis / (rho_a + rho_b); with pair_mean
  // c = (c_a + c_b)/2, so the constant is -alpha h and the loop multiplies by c_a + c_b.
  const double c_visc = mean_c ? 1.0 : 2.0 * eos.c0;
  k.visc_ff = -prm.viscosity.alpha * prm.h * c_visc;
  k.visc_fb = -prm.viscosity.alpha * prm.visco_bound_factor * prm.h * c_visc;
  k.ddt = 2.0 * dsph.delta * prm.h * eos.c0;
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
  const bool ddt_off_near = dsph.near_boundary == DeltaSph::NearBoundary::off_for_particle;
  const auto& order = cells.order();

  double max_visc = 0.0;
#pragma omp parallel reduction(max : max_visc) if (use_threads(P.size()))
  {
    // The fields in slot order; the sums zeroed.
#pragma omp for schedule(static)
    for (std::ptrdiff_t s = 0; s < ns; ++s) {
      const std::size_t i = order[s];
      const double rho = P.rho[i];
      assert(rho > 0.0);
      ws.vel[s] = P.vel[i];
      ws.rho[s] = rho;
      ws.p_rho2[s] = P.p[i] / (rho * rho);
      ws.mass[s] = P.mass[i];
      ws.volume[s] = P.mass[i] / rho;
      if (mean_c) ws.c[s] = eos.sound_speed(rho);
      ws.fluid[s] = P.kind[i] == ParticleKind::fluid  ? kFluidRole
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
    // The pairs (the barrier at the end of the loop above: all fields are in place).
    max_visc = pair_pass_all<D>(mean_c, conc, mode, cells, k, hs, ws);
    // Back to particle order: gravity, prescribed motion, the near-boundary rule of eq. (9).
#pragma omp for schedule(static)
    for (std::ptrdiff_t s = 0; s < ns; ++s) {
      const std::size_t i = order[s];
      if (conc) {
        out.grad_c[i] = ws.grad_c[s];
        out.div_r[i] = ws.div_r[s];
      }
      if (ws.fluid[s] == kFluidRole) {
        out.acc[i] = ws.acc[s] + prm.gravity;
        const bool use_ddt = mode != Ddt::none && !(ddt_off_near && ws.near_boundary[s]);
        out.drho[i] = use_ddt ? ws.drho[s] + ws.ddt[s] : ws.drho[s];
      } else {
        // Body particles: the fluid's pair terms (rigid_body.hpp); other boundaries: prescribed.
        out.acc[i] = ws.fluid[s] == kBodyRole ? ws.acc[s] : Vec<D>::Zero();
        out.drho[i] = ws.drho[s];
      }
    }
  }
  out.max_visc = max_visc;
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
template ParticleRates<2> particle_rates<2>(const Particles<2>&, const CellList<2>&,
                                            const InteractionParams<2>&, std::size_t);
template ParticleRates<3> particle_rates<3>(const Particles<3>&, const CellList<3>&,
                                            const InteractionParams<3>&, std::size_t);

}  // namespace wavebroker::sph
