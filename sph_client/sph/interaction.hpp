#pragma once
// Particle interaction of the SPH core: the rates dv/dt and drho/dt of every particle from the
// momentum equation (paper eq. 5) with Monaghan's artificial viscosity (eq. 6), the continuity
// equation (eq. 7) and the delta-SPH density diffusion (eq. 9), as DualSPHysics evaluates them
// (shared/notes/dualsphysics.md section 2).
//
// Call order, every force evaluation (every stage of the time scheme):
//
//   cells.build(P.pos);                        // CellList<D> with cell_size >= 2h
//   update_pressure(P, prm.eos);               // p_a = p(rho_a), eq. (8)
//   compute_rates(P, cells, prm, rates);       // acc, drho, max_visc of every particle
//
// Notation: a is the particle whose rates are computed, b a neighbour within 2h,
// r_ab = r_a - r_b, v_ab = v_a - v_b, grad W = nabla_a W_ab = F(r) r_ab (WendlandKernel::grad,
// F < 0: it points from a towards b), V_b = m_b / rho_b.
//
// Particle kinds. Only ParticleKind::fluid moves with the flow. Every other kind (wall, inlet,
// outlet, body) is a dynamic boundary particle (DBC, Crespo et al. 2007, paper ref. [39]): it
// takes part in the fluid's momentum equation with its own pressure p(rho) like a fluid
// neighbour, its density evolves by the continuity equation (7) summed over its fluid neighbours
// only, and its acceleration is 0 because its motion is prescribed, except for body particles:
// they get the momentum equation's (5) pair terms from their fluid neighbours, as a fluid
// particle at their place would (no gravity, no boundary neighbours), so that m_a acc_a is the
// reaction of the force the body exerts on the fluid and rigid_body.hpp sums it to the fluid's
// force on the body (DualSPHysics' floating particles, note section 3). Boundary-boundary pairs
// do not interact.
//
// Open-boundary buffer particles (inlet, outlet) stand for fluid, so for their fluid neighbours
// a fluid-buffer pair is a fluid-fluid pair: the fluid's viscosity alpha (not
// visco_bound_factor), the delta-SPH term (9) with the buffer particle's density, and the buffer
// particle does not count as a boundary neighbour for DeltaSph::NearBoundary. This is how
// DualSPHysics treats its inout particles (fluid with a zone code, their own rates discarded).
// The buffer particle's own rates stay those of a boundary particle (acc 0; its velocity and
// density are imposed, open_boundary.hpp). Treating the pair as fluid-boundary (no viscosity
// across a threshold with visco_bound_factor 0, no delta-SPH in a strip 2h wide along it) drove
// a circulation at the inlet of the coupled flume; the viscosity is what mattered. The wave's
// decay along the flume fell from 0.03-0.05 to 0.01-0.03 1/m at dp = H/10
// (docs/validation/open_boundaries.md, 2026-12-22).
//
// The equations are the small structs below; the one loop over particles (with its
// `#pragma omp parallel for`) is in compute_rates / update_pressure (STYLE.md habit 2).
//
// Two evaluations of the same sums. particle_rates is the gather form: one particle a over all
// its neighbours, written with the structs below term by term; it is the reference. compute_rates
// is the symmetric form, the one the solver runs: every pair {a, b} is evaluated once (distance,
// kernel gradient, v_ab . r_ab, viscosity) and its terms are added to both a and b with the
// signs the equations give (nabla_b W_ba = -nabla_a W_ab, r_ba = -r_ab, psi_ba from rho_a - rho_b
// and rho^H(-r_ab)), on cell-sorted copies of the fields (InteractionWorkspace). The sums are
// the same; only the order of the additions differs, so the two agree to round-off (tests:
// 1e-12 relative to the largest rate) and compute_rates is not bit-identical to particle_rates.
// Across OpenMP thread counts compute_rates IS bit-identical: the pairs are grouped into blocks of
// cells (CellList::colour_blocks) whose order of addition into every particle is fixed by
// the grid, not by which thread runs which block.

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "sph_client/sph/cell_list.hpp"
#include "sph_client/sph/particles.hpp"
#include "sph_client/sph/tait_eos.hpp"
#include "sph_client/sph/vec.hpp"

namespace wavebroker::sph {

/// Pressure part of the momentum equation, paper eq. (5), in the form the paper writes:
///
///   dv_a/dt = - sum_b m_b (p_b/rho_b^2 + p_a/rho_a^2 + Pi_ab) nabla_a W_ab + g      [m/s^2]
///
/// The bracket is symmetric in a and b and nabla_a W_ab = -nabla_b W_ba, so m_a m_b times the
/// pair term is antisymmetric: total momentum is conserved pair by pair (without g).
struct MomentumEquation {
  /// p_a/rho_a^2 + p_b/rho_b^2 [m^5/(kg s^2)] = [Pa / (kg/m^3)^2]; p [Pa], rho [kg/m^3].
  static double pressure_term(double p_a, double rho_a, double p_b, double rho_b) {
    assert(rho_a > 0.0 && rho_b > 0.0);
    return p_a / (rho_a * rho_a) + p_b / (rho_b * rho_b);
  }
  /// Contribution of b to dv_a/dt [m/s^2]: -m_b (pressure_term + Pi_ab) nabla_a W_ab, with m_b
  /// [kg], bracket [m^5/(kg s^2)] and grad_W [1/m^(D+1)].
  template <int D>
  static Vec<D> pair(double m_b, double bracket, const Vec<D>& grad_W) {
    return (-m_b * bracket) * grad_W;
  }
};

/// Monaghan's artificial viscosity, paper eq. (6) (Monaghan 1992, paper ref. [28]):
///
///   Pi_ab = -alpha cbar_ab mu_ab / rhobar_ab   if v_ab . r_ab < 0 (approaching pair),
///           0                                 otherwise,                    [m^5/(kg s^2)]
///   mu_ab = h v_ab . r_ab / (r_ab^2 + eta^2),  eta^2 = 0.01 h^2,                    [m/s]
///   rhobar_ab = (rho_a + rho_b) / 2.
///
/// Pi_ab > 0 for an approaching pair: it adds to the pressure bracket of eq. (5) and pushes the
/// pair apart, so it only ever removes kinetic energy. The paper writes the mean sound speed
/// cbar_ab; DualSPHysics uses the constant c0 (note section 2, JSphCpu.cpp:997), so the speed is
/// an argument here and InteractionParams chooses it. alpha = 0.01 in the paper (after Altomare
/// et al. 2015); eta^2 = (0.1 h)^2 as DualSPHysics (JSph.cpp:1501).
struct MonaghanViscosity {
  double alpha = 0.01;        ///< [-], paper section 2.2
  double eta2_factor = 0.01;  ///< eta^2 / h^2 [-]

  /// eta^2 [m^2] for the smoothing length h [m].
  double eta2(double h) const { return eta2_factor * h * h; }

  /// v_ab . r_ab / (r_ab^2 + eta^2) [1/s]: mu_ab / h, also the Monaghan & Kos viscous dt term.
  static double rate(double vr, double r2, double eta2) { return vr / (r2 + eta2); }

  /// Pi_ab [m^5/(kg s^2)] from v_ab . r_ab = vr [m^2/s], r_ab^2 = r2 [m^2], h [m], the pair's
  /// sound speed c [m/s] and rhobar_ab = rho_bar [kg/m^3]. Zero unless vr < 0.
  double Pi(double vr, double r2, double h, double c, double rho_bar) const {
    if (!(vr < 0.0)) return 0.0;
    assert(rho_bar > 0.0);
    const double mu = h * rate(vr, r2, eta2(h));
    return -alpha * c * mu / rho_bar;
  }
};

/// Continuity equation, paper eq. (7):
///
///   drho_a/dt = sum_b m_b v_ab . nabla_a W_ab                                 [kg/(m^3 s)]
///
/// Positive for a converging flow (v_ab . r_ab < 0 and nabla_a W_ab along -r_ab).
struct ContinuityEquation {
  /// Contribution of b [kg/(m^3 s)]: m_b [kg], v_ab [m/s], grad_W [1/m^(D+1)].
  template <int D>
  static double pair(double m_b, const Vec<D>& v_ab, const Vec<D>& grad_W) {
    return m_b * v_ab.dot(grad_W);
  }
};

/// Delta-SPH density diffusion, the term added to the continuity equation in paper eq. (9)
/// (Molteni & Colagrossi 2009, paper ref. [36]):
///
///   D_a = 2 delta h c0 sum_b psi_ab (r_ba . nabla_a W_ab) / r_ab^2  V_b          [kg/(m^3 s)]
///
///   molteni_colagrossi:  psi_ab = rho_b - rho_a
///   fourtakas:           psi_ab = (rho_b - rho_a) - rho_ba^H,
///                        rho_ba^H = rho0 ((1 + rho0 g (z_a - z_b) / B)^(1/gamma) - 1)
///                                 = rho0 ((1 - rho0 g_vec . r_ab / B)^(1/gamma) - 1)
///
/// Sign. The paper prints r_ab . nabla_a W_ab with r_ab = r_a - r_b; with its own definitions
/// that term is anti-diffusive (r_ab . nabla_a W_ab < 0). Molteni & Colagrossi's original has
/// r_ji = r_j - r_i, i.e. r_ba: then D_a approximates +delta h c0 nabla^2 rho (the Brookshaw
/// Laplacian 2 sum_b (f_a - f_b) F(r) V_b), which is what the paper describes in words
/// ("adding the Laplacian of the density field"). The diffusive sign is used here; the tests
/// check that a density bump decays. (r_ba . nabla_a W_ab) / r^2 = -F(r), finite at r = 0.
///
/// Fourtakas et al. (2019) subtract the hydrostatic part of the density difference (note
/// section 2, DualSPHysics DensityDT = 2 and 3): in a fluid at rest under gravity the plain
/// form is not zero where the kernel is truncated (free surface, boundaries) and drives a
/// spurious flow there, which the corrected form removes. rho_ba^H is the exact hydrostatic
/// difference only when rho_a = rho0; deeper down it differs from the true one by a relative
/// (1 - 1/gamma) rho0 g depth / B, about 1.5 % at c0 = 20 sqrt(g H) (measured in the tests).
/// delta = 0.1 (paper, after Crespo et al. 2015); c0 is the constant reference speed
/// (DualSPHysics: DDTkh = 2 h delta, times c0).
struct DeltaSph {
  enum class Form {
    molteni_colagrossi,  ///< DualSPHysics DensityDT = 1
    fourtakas,           ///< DualSPHysics DensityDT = 2 (and 3 with NearBoundary::skip_pairs)
  };
  /// How a fluid particle with boundary neighbours is treated (note section 2): DualSPHysics
  /// switches the term off for the whole particle (DensityDT 1 and 2) or, in its "Fourtakas
  /// full" variant (DensityDT 3), only leaves the boundary pairs out. Boundary particles
  /// themselves never get the term.
  enum class NearBoundary { off_for_particle, skip_pairs };

  double delta = 0.1;  ///< delta_Phi [-]; 0 switches the term off
  Form form = Form::molteni_colagrossi;
  NearBoundary near_boundary = NearBoundary::off_for_particle;

  /// rho_ba^H [kg/m^3] for g_vec . r_ab = g_dot_rab [m^2/s^2] and the equation of state.
  static double hydrostatic_difference(const TaitEos& eos, double g_dot_rab) {
    return eos.rho0 * (std::pow(1.0 - eos.rho0 * g_dot_rab / eos.B(), 1.0 / eos.gamma) - 1.0);
  }

  /// psi_ab [kg/m^3]: the density difference the term diffuses.
  double psi(double rho_a, double rho_b, const TaitEos& eos, double g_dot_rab) const {
    const double d = rho_b - rho_a;
    return form == Form::fourtakas ? d - hydrostatic_difference(eos, g_dot_rab) : d;
  }

  /// Contribution of b to D_a [kg/(m^3 s)]: h [m], c0 [m/s], psi_ab [kg/m^3],
  /// F = (r_ab . nabla_a W_ab) / r_ab^2 = WendlandKernel::grad_factor(r) [1/m^(D+2)] (< 0; passed
  /// as F so that coincident particles need no 0/0), V_b [m^D].
  double pair(double h, double c0, double psi_ab, double F, double V_b) const {
    return 2.0 * delta * h * c0 * psi_ab * (-F) * V_b;
  }
};

/// Fourtakas' rho_ba^H (DeltaSph::hydrostatic_difference) without std::pow, for both orders of a
/// pair at once, by the binomial series of (1 + x)^a with a = 1/gamma:
///
///   rho_ba^H = rho0 ((1 + x)^a - 1) = rho0 sum_{k=1..K} C(a, k) x^k + R_K,   x = -rho0 g.r_ab / B
///   rho_ab^H (the pair seen from b, r_ba = -r_ab) = the same series at -x: odd part flipped.
///
/// Error bound, for 0 < a < 1 (gamma > 1): |C(a, k)| <= a/k, so |R_K| <= rho0 a |x|^(K+1) /
/// ((K+1)(1 - |x|)), and |rho_ba^H| >= rho0 a |x| / (1 + |x|); relative truncation error <=
/// |x|^K (1 + |x|) / ((K + 1)(1 - |x|)). The series is used with K = 8 for |x| <= 2^-8 and K = 16
/// for |x| <= 2^-4: both bounds are below 1e-20, so what is left is the rounding of x itself and
/// of a few multiply-adds (tests: 1e-15 relative against a long-double reference, measured
/// 5.4e-16). |x| <= rho0 |g| 2h / B (r_ab < 2h): 2.5e-4 for the dam break (c0 = 20 sqrt(g H),
/// h = 0.014 m, H = 2 m). For larger x or gamma <= 1 it is std::pow, as DeltaSph writes it
/// (order() == 0).
///
/// The series is more accurate than the std::pow form itself: that one rounds 1 + x to a double
/// (relative error 1.1e-16 / |x| in x) and then subtracts 1 from the power, so the two differ by
/// up to about rho0 2^-52 absolute (2e-13 kg/m^3), about the rounding of rho_b - rho_a itself.
struct HydrostaticSeries {
  static constexpr int kMaxOrder = 16;
  double rho0 = 0.0;
  double x_per_g_dot_r = 0.0;  ///< -rho0 / B [s^2/m^2]
  int K = 0;                   ///< terms: 8, 16, or 0 for the std::pow fallback
  double c[kMaxOrder + 1] = {};  ///< C(a, k), k = 0..K (c[0] unused)
  TaitEos eos;                 ///< for the fallback

  /// For the equation of state and the largest |g . r_ab| a pair can have [m^2/s^2].
  HydrostaticSeries(const TaitEos& e, double max_abs_g_dot_r);

  int order() const { return K; }

  /// From y = g . r_ab [m^2/s^2]: h_ab = the rho^H that psi_ab subtracts (DeltaSph's rho_ba^H at
  /// g . r_ab) and h_ba = the one psi_ba subtracts (at g . r_ba = -y) [kg/m^3].
  template <int KK>
  void both(double y, double& h_ab, double& h_ba) const {
    const double x = x_per_g_dot_r * y;
    const double x2 = x * x;
    double odd = c[KK - 1], even = c[KK];  // KK even: odd terms 1, 3, .., KK-1; even 2, .., KK
    for (int k = KK - 3; k >= 1; k -= 2) odd = odd * x2 + c[k];
    for (int k = KK - 2; k >= 2; k -= 2) even = even * x2 + c[k];
    odd *= x;
    even *= x2;
    h_ab = rho0 * (even + odd);
    h_ba = rho0 * (even - odd);
  }
  void both_pow(double y, double& h_ab, double& h_ba) const {
    h_ab = DeltaSph::hydrostatic_difference(eos, y);
    h_ba = DeltaSph::hydrostatic_difference(eos, -y);
  }
  /// rho_ba^H alone (tests), by whichever evaluation order() selects.
  double operator()(double y) const {
    double h_ab, h_ba;
    if (K == 8) {
      both<8>(y, h_ab, h_ba);
    } else if (K == 16) {
      both<16>(y, h_ab, h_ba);
    } else {
      both_pow(y, h_ab, h_ba);
    }
    return h_ab;
  }
};

/// Everything the interaction needs besides the particles, fixed at set-up from the case file.
template <int D>
struct InteractionParams {
  /// Which sound speed the artificial viscosity uses.
  enum class ViscositySoundSpeed {
    reference_c0,  ///< the constant c0, as DualSPHysics (default)
    pair_mean,     ///< cbar_ab = (c(rho_a) + c(rho_b)) / 2, as paper eq. (6) is written
  };

  TaitEos eos;                 ///< eq. (8); its c0 also scales eq. (9)
  double h = 0.0;              ///< smoothing length [m]; the interaction radius is 2h
  MonaghanViscosity viscosity;
  /// Multiplies alpha for fluid-boundary pairs (DualSPHysics' ViscoBoundFactor; its wave
  /// examples use 0); fluid-buffer pairs use alpha itself (see the top of this file) [-].
  double visco_bound_factor = 1.0;
  ViscositySoundSpeed visc_sound_speed = ViscositySoundSpeed::reference_c0;
  DeltaSph delta_sph;
  Vec<D> gravity = Vec<D>::Zero();  ///< g [m/s^2], e.g. (0, -9.81)
  /// Also sum Rates::grad_c and div_r in the pair loop (for particle shifting).
  bool concentration = false;
};

/// x^n for a whole exponent n in [1, 16] by binary powering (at most 7 multiplications), what
/// update_pressure uses for (rho/rho0)^gamma when gamma is a whole number (7 for water) instead
/// of std::pow. Each multiplication rounds once (relative 2^-53) and the relative errors add up
/// with the exponent's weight: |x^n computed / x^n - 1| <= n 2^-52 (tests: against std::pow
/// over the densities a run can have). In p = B (x^gamma - 1) that is an absolute error of at
/// most gamma 2^-52 B x^gamma, 2e-9 Pa for B = 1.1e6 Pa: far below the rounding of rho itself
/// (2^-53 relative in rho moves p by gamma 2^-53 B, the same size).
struct WholePower {
  /// n if gamma is a whole number in [1, 16], else 0 (then std::pow is used).
  static int exponent_of(double gamma) {
    return gamma >= 1.0 && gamma <= 16.0 && gamma == std::floor(gamma) ? static_cast<int>(gamma)
                                                                       : 0;
  }
  static double of(double x, int n) {
    assert(n >= 1 && n <= 16);
    double result = 1.0, base = x;
    for (;;) {
      if (n & 1) result *= base;
      n >>= 1;
      if (n == 0) return result;
      base *= base;
    }
  }
};

/// p_a = eos.pressure(rho_a) for every particle, eq. (8), boundary particles included; for a
/// whole-number gamma with (rho/rho0)^gamma by WholePower, which can differ from std::pow in the
/// last bits (see there).
template <int D>
void update_pressure(Particles<D>& P, const TaitEos& eos);

/// Scratch of compute_rates, kept between calls so that an evaluation allocates nothing once
/// the particle count stops growing: the fields of the particles in the cell list's slot order
/// and the per-slot sums. Per particle: 2 Vec<D>, 6 doubles and 2 bytes (82 bytes in 2-D, 98 in
/// 3-D); 8 more with pair_mean sound speeds, 24 (32) more with concentration; plus the block
/// lists (per block of cells).
template <int D>
class InteractionWorkspace {
 public:
  /// Bytes held (capacities).
  std::size_t memory_bytes() const;

  // Slot order, filled by compute_rates (k: slot, i = cells.order()[k]).
  std::vector<Vec<D>> vel;       ///< v_i [m/s]
  std::vector<double> rho;       ///< rho_i [kg/m^3]
  std::vector<double> p_rho2;    ///< p_i / rho_i^2 [m^5/(kg s^2)]
  std::vector<double> mass;      ///< m_i [kg]
  std::vector<double> volume;    ///< V_i = m_i / rho_i [m^D]
  std::vector<double> c;         ///< c(rho_i) [m/s], only for ViscositySoundSpeed::pair_mean
  std::vector<std::uint8_t> fluid;   ///< 1 for ParticleKind::fluid, 2 for body, 0 other
  std::vector<Vec<D>> acc;       ///< sum of the pair terms of eq. (5) [m/s^2]
  std::vector<double> drho;      ///< sum of eq. (7) [kg/(m^3 s)]
  std::vector<double> ddt;       ///< sum of eq. (9) [kg/(m^3 s)]
  std::vector<std::uint8_t> near_boundary;  ///< fluid particle with a boundary neighbour (not buffer)
  std::vector<Vec<D>> grad_c;    ///< Rates::grad_c (only with InteractionParams::concentration)
  std::vector<double> div_r;     ///< Rates::div_r (likewise)
  /// The non-empty blocks of cells of each colour (CellList::colour_blocks).
  std::array<std::vector<typename CellList<D>::Block>, CellList<D>::kColours> blocks;
};

/// Rates of every particle (out is resized to P.size()):
///   out.acc[a]   fluid: eq. (5) with (6) and g; body: eq. (5) with (6) over its fluid
///                neighbours, without g; other boundary particles: 0              [m/s^2]
///   out.drho[a]  eq. (7) (+ eq. (9) for fluid particles, see DeltaSph)           [kg/(m^3 s)]
///   out.max_visc max over interacting pairs of |v_ab . r_ab| / (r_ab^2 + eta^2)   [1/s]
///                (DualSPHysics: dt_cv = h / (c + h max_visc)).
///   out.grad_c, out.div_r  with prm.concentration (Rates), over the pairs that interact
///                (a boundary particle's own sums leave out its boundary neighbours); else
///                emptied.
/// P.p must be current (update_pressure); cells must have been built from P.pos with a cell
/// size >= 2h. Symmetric form (see the top of this file): each pair is evaluated once and
/// added to both particles; the result equals particle_rates for every a up to round-off, and
/// does not depend on the number of OpenMP threads, bit for bit. The Fourtakas term uses
/// HydrostaticSeries. The overload without a workspace uses thread_workspace<D>().
template <int D>
void compute_rates(const Particles<D>& P, const CellList<D>& cells,
                   const InteractionParams<D>& prm, Rates<D>& out, InteractionWorkspace<D>& ws);
template <int D>
void compute_rates(const Particles<D>& P, const CellList<D>& cells,
                   const InteractionParams<D>& prm, Rates<D>& out);

/// The workspace of the calling thread that compute_rates without a workspace argument uses.
template <int D>
InteractionWorkspace<D>& thread_workspace();

/// Rates of one particle a: the per-particle physics compute_rates runs for every a.
template <int D>
struct ParticleRates {
  Vec<D> acc = Vec<D>::Zero();  ///< [m/s^2]
  double drho = 0.0;            ///< [kg/(m^3 s)]
  double max_visc = 0.0;        ///< [1/s]
};
template <int D>
ParticleRates<D> particle_rates(const Particles<D>& P, const CellList<D>& cells,
                                const InteractionParams<D>& prm, std::size_t a);

extern template void update_pressure<2>(Particles<2>&, const TaitEos&);
extern template void update_pressure<3>(Particles<3>&, const TaitEos&);
extern template void compute_rates<2>(const Particles<2>&, const CellList<2>&,
                                      const InteractionParams<2>&, Rates<2>&);
extern template void compute_rates<3>(const Particles<3>&, const CellList<3>&,
                                      const InteractionParams<3>&, Rates<3>&);
extern template void compute_rates<2>(const Particles<2>&, const CellList<2>&,
                                      const InteractionParams<2>&, Rates<2>&,
                                      InteractionWorkspace<2>&);
extern template void compute_rates<3>(const Particles<3>&, const CellList<3>&,
                                      const InteractionParams<3>&, Rates<3>&,
                                      InteractionWorkspace<3>&);
extern template InteractionWorkspace<2>& thread_workspace<2>();
extern template InteractionWorkspace<3>& thread_workspace<3>();
extern template class InteractionWorkspace<2>;
extern template class InteractionWorkspace<3>;
extern template ParticleRates<2> particle_rates<2>(const Particles<2>&, const CellList<2>&,
                                                   const InteractionParams<2>&, std::size_t);
extern template ParticleRates<3> particle_rates<3>(const Particles<3>&, const CellList<3>&,
                                                   const InteractionParams<3>&, std::size_t);

}  // namespace wavebroker::sph
