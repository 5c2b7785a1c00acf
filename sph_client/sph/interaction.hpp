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
// r_ab = r_a - r_b, v_ab = v_a - v_b, nabla_a W_ab = F(r) r_ab (WendlandKernel::grad_factor,
// F < 0), V_b = m_b / rho_b.
//
// Particle kinds. Only ParticleKind::fluid moves with the flow. Every other kind (wall, inlet,
// outlet, body) is a dynamic boundary particle (DBC, Crespo et al. 2007, paper ref. [39]): it
// enters the fluid's momentum equation with its own pressure p(rho), its density follows the
// continuity equation (7) over its fluid neighbours, and its acceleration is 0 (prescribed
// motion), except for body particles: they get the pair terms of eq. (5) from their fluid
// neighbours (no gravity), so that m_a acc_a is the reaction of the force the body exerts on the
// fluid (rigid_body.hpp sums it; DualSPHysics' floating particles). Boundary-boundary pairs do
// not interact.
//
// Open-boundary buffer particles (inlet, outlet) stand for fluid: for a fluid neighbour a
// fluid-buffer pair is a fluid-fluid pair (the fluid's alpha, delta-SPH with the buffer's density,
// no boundary neighbour), as DualSPHysics treats its inout particles. The buffer particle's own
// rates are those of a boundary particle (its velocity and density are imposed, open_boundary.hpp).
//
// One path. compute_rates evaluates every pair {a, b} once (distance, kernel gradient, v_ab . r_ab,
// viscosity) and adds its terms to both particles with the signs the equations give
// (nabla_b W_ba = -nabla_a W_ab, r_ba = -r_ab), on cell-sorted copies of the fields
// (InteractionWorkspace). Each term is one of the inline functions below, called by that loop.
// The pairs are grouped into blocks of cells (CellList::colour_blocks) whose order of addition
// into every particle is fixed by the grid, so the result is bit-identical for any number of
// threads of the team (parallel.hpp).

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

/// Momentum equation, paper eq. (5):
///
///   dv_a/dt = - sum_b m_b (p_b/rho_b^2 + p_a/rho_a^2 + Pi_ab) nabla_a W_ab + g      [m/s^2]
///
/// The bracket is symmetric in a and b and nabla_a W_ab = -nabla_b W_ba, so total momentum is
/// conserved pair by pair (without g).
struct MomentumEquation {
  /// (p_a/rho_a^2 + p_b/rho_b^2 + Pi_ab) F, from p/rho^2 of each particle and Pi_ab
  /// [m^5/(kg s^2)] and F [1/m^(D+2)]; times -m_b r_ab it is b's contribution to dv_a/dt.
  static double bracket_F(double p_rho2_a, double p_rho2_b, double Pi, double F) {
    return (p_rho2_a + p_rho2_b + Pi) * F;
  }
};

/// Monaghan's artificial viscosity, paper eq. (6) (Monaghan 1992, paper ref. [28]):
///
///   Pi_ab = -alpha c0 mu_ab / rhobar_ab   if v_ab . r_ab < 0 (approaching pair), else 0
///   mu_ab = h v_ab . r_ab / (r_ab^2 + eta^2),  eta^2 = 0.01 h^2,  rhobar_ab = (rho_a + rho_b)/2
///
/// Pi_ab > 0 for an approaching pair: it only ever removes kinetic energy. The sound speed is the
/// constant c0, as DualSPHysics (the paper prints the pair's mean; note section 2).
/// alpha = 0.01 in the paper; eta^2 = (0.1 h)^2 as DualSPHysics.
struct MonaghanViscosity {
  double alpha = 0.01;        ///< [-]
  double eta2_factor = 0.01;  ///< eta^2 / h^2 [-]

  /// eta^2 [m^2] for the smoothing length h [m].
  double eta2(double h) const { return eta2_factor * h * h; }
  /// -2 alpha factor h c0 [m^2/s]: Pi_ab = coefficient min(rate, 0) / (rho_a + rho_b); factor
  /// multiplies alpha (visco_bound_factor for fluid-boundary pairs).
  double coefficient(double factor, double h, double c0) const {
    return -alpha * factor * h * (2.0 * c0);
  }
  /// v_ab . r_ab / (r_ab^2 + eta^2) [1/s]: mu_ab / h, also the Monaghan & Kos viscous dt term.
  static double rate(double vr, double r2, double eta2) { return vr / (r2 + eta2); }
  /// Pi_ab [m^5/(kg s^2)] from coefficient(), rate() and rho_a + rho_b [kg/m^3].
  static double Pi(double coefficient, double rate, double rho_sum) {
    return coefficient * std::min(rate, 0.0) / rho_sum;
  }
};

/// Continuity equation, paper eq. (7): drho_a/dt = sum_b m_b v_ab . nabla_a W_ab [kg/(m^3 s)].
struct ContinuityEquation {
  /// Contribution of b: m_b [kg] times v_ab . nabla_a W_ab = F (v_ab . r_ab) [1/(m^D s)]; the same
  /// value serves the pair seen from b.
  static double pair(double m_b, double F_vr) { return m_b * F_vr; }
};

/// Delta-SPH density diffusion, the term added to the continuity equation in paper eq. (9)
/// (Molteni & Colagrossi 2009, paper ref. [36]):
///
///   D_a = 2 delta h c0 sum_b psi_ab (r_ba . nabla_a W_ab) / r_ab^2  V_b          [kg/(m^3 s)]
///
///   molteni_colagrossi:  psi_ab = rho_b - rho_a
///   fourtakas:           psi_ab = (rho_b - rho_a) - rho_ba^H,
///                        rho_ba^H = rho0 ((1 - rho0 g_vec . r_ab / B)^(1/gamma) - 1)
///
/// Sign: with r_ba (Molteni & Colagrossi's r_ji) the term approximates +delta h c0 nabla^2 rho,
/// the diffusion the paper describes in words; (r_ba . nabla_a W_ab) / r^2 = -F(r). Fourtakas et
/// al. (2019) subtract the hydrostatic part of the density difference so that a fluid at rest
/// under gravity has no diffusion flux where the kernel is truncated (DualSPHysics DensityDT = 2).
/// A fluid particle with a boundary (not buffer) neighbour gets no term, as DualSPHysics.
/// delta = 0.1 (paper).
struct DeltaSph {
  enum class Form {
    molteni_colagrossi,  ///< DualSPHysics DensityDT = 1 (the paper's)
    fourtakas,           ///< DualSPHysics DensityDT = 2 (the case files' default)
  };
  double delta = 0.1;  ///< delta [-]; 0 switches the term off
  Form form = Form::molteni_colagrossi;

  /// rho_ba^H [kg/m^3] for g_vec . r_ab = g_dot_rab [m^2/s^2] and the equation of state.
  static double hydrostatic_difference(const TaitEos& eos, double g_dot_rab) {
    return eos.rho0 * (std::pow(1.0 - eos.rho0 * g_dot_rab / eos.B(), 1.0 / eos.gamma) - 1.0);
  }
  /// 2 delta h c0 [m^2/s] for h [m] and c0 [m/s].
  double coefficient(double h, double c0) const { return 2.0 * delta * h * c0; }
  /// Contribution of b: coefficient() (-F) psi_ab V_b, with -F passed in as weight =
  /// coefficient (-F) [1/(m^D s)], psi_ab [kg/m^3], V_b [m^D].
  static double pair(double weight, double psi_ab, double V_b) { return weight * psi_ab * V_b; }
};

/// Fourtakas' rho_ba^H (DeltaSph::hydrostatic_difference) without std::pow, for both orders of a
/// pair at once, by the binomial series of (1 + x)^a with a = 1/gamma:
///
///   rho_ba^H = rho0 ((1 + x)^a - 1) = rho0 sum_{k=1..K} C(a, k) x^k + R_K,   x = -rho0 g.r_ab / B
///   rho_ab^H (the pair seen from b, r_ba = -r_ab) = the same series at -x: odd part flipped.
///
/// For 0 < a < 1, |C(a, k)| <= a/k, so the relative truncation error is at most
/// |x|^K (1 + |x|) / ((K + 1)(1 - |x|)): K = 8 for |x| <= 2^-8 and K = 16 for |x| <= 2^-4 keep it
/// below 1e-20 (tests: 1e-15 against a long-double reference). |x| <= rho0 |g| 2h / B. Larger x,
/// or gamma <= 1, use std::pow (order() == 0).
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

  /// From y = g . r_ab [m^2/s^2]: h_ab = the rho^H that psi_ab subtracts and h_ba = the one
  /// psi_ba subtracts (at g . r_ba = -y) [kg/m^3].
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
/// The defaults here are the bare scheme; a case file's defaults are sph_client/case/case_physics.hpp.
template <int D>
struct InteractionParams {
  TaitEos eos;                 ///< eq. (8); its c0 also scales eqs. (6) and (9)
  double h = 0.0;              ///< smoothing length [m]; the interaction radius is 2h
  MonaghanViscosity viscosity;
  /// Multiplies alpha for fluid-wall and fluid-body pairs (DualSPHysics' ViscoBoundFactor) [-].
  double visco_bound_factor = 1.0;
  DeltaSph delta_sph;
  Vec<D> gravity = Vec<D>::Zero();  ///< g [m/s^2], e.g. (0, -9.81)
  /// Also sum Rates::grad_c and div_r in the pair loop (for particle shifting).
  bool concentration = false;
};

/// x^n for a whole exponent n in [1, 16] by binary powering (at most 7 multiplications), what
/// update_pressure uses for (rho/rho0)^gamma when gamma is a whole number (7 for water) instead
/// of std::pow: |x^n computed / x^n - 1| <= n 2^-52, below the rounding of rho itself in p.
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

/// p_a = eos.pressure(rho_a) for every particle, eq. (8), boundary particles included (with
/// WholePower for a whole-number gamma).
template <int D>
void update_pressure(Particles<D>& P, const TaitEos& eos);

/// Scratch of compute_rates, kept between calls so that an evaluation allocates nothing once
/// the particle count stops growing: the fields of the particles in the cell list's slot order
/// and the per-slot sums (about 80 bytes per particle in 2-D, more with concentration).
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
  std::vector<std::uint8_t> role;    ///< the particle's role in the pair loop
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
/// size >= 2h. The Fourtakas term uses HydrostaticSeries. The overload without a workspace uses
/// thread_workspace<D>().
template <int D>
void compute_rates(const Particles<D>& P, const CellList<D>& cells,
                   const InteractionParams<D>& prm, Rates<D>& out, InteractionWorkspace<D>& ws);
template <int D>
void compute_rates(const Particles<D>& P, const CellList<D>& cells,
                   const InteractionParams<D>& prm, Rates<D>& out);

/// The workspace of the calling thread that compute_rates without a workspace argument uses.
template <int D>
InteractionWorkspace<D>& thread_workspace();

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

}  // namespace wavebroker::sph
