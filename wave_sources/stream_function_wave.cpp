#include "wave_sources/stream_function_wave.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

#include "common/format.hpp"
#include "wave_theory/dispersion.hpp"
#include "wave_sources/spec_keys.hpp"
#include "wave_sources/validity.hpp"

namespace wavebroker::waves {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kMinModes = 4;
constexpr int kMaxModes = kStreamFunctionMaxModes;

/// sinh(jY)/cosh(jD) and cosh(jY)/cosh(jD) for j = 1..N, written as
///   (e^{j(Y-D)} -+ e^{-j(Y+D)}) / (1 + e^{-2jD})
/// so that nothing overflows for large jD (deep water, many modes); Y = k(z + d) <= D + O(kH).
/// S[j], C[j] are filled for j = 1..N (index 0 unused).
void hyperbolic_ratios(double Y, double D, int N, double* S, double* C) {
  const double a = std::exp(Y - D), b = std::exp(-(Y + D)), e2 = std::exp(-2.0 * D);
  double aj = 1.0, bj = 1.0, dj = 1.0;
  for (int j = 1; j <= N; ++j) {
    aj *= a;
    bj *= b;
    dj *= e2;
    const double inv = 1.0 / (1.0 + dj);
    S[j] = (aj - bj) * inv;
    C[j] = (aj + bj) * inv;
  }
}

/// Layout of Fenton's (1988) vector of 2N+10 unknowns, all dimensionless with k and g.
struct Layout {
  int N;
  static constexpr int kd = 0;     // k d
  static constexpr int kH = 1;     // k H
  static constexpr int tau = 2;    // T sqrt(g k)
  static constexpr int c = 3;      // c sqrt(k/g)
  static constexpr int ubar1 = 4;  // ubar1 sqrt(k/g)
  static constexpr int ubar2 = 5;  // ubar2 sqrt(k/g)
  static constexpr int ubar = 6;   // ubar sqrt(k/g)
  static constexpr int Q = 7;      // Q sqrt(k^3/g)
  static constexpr int R = 8;      // R k / g
  int eta(int m) const { return 9 + m; }   // k eta_m (from the bed), m = 0..N
  int B(int j) const { return 9 + N + j; }  // B_j, j = 1..N
  int size() const { return 2 * N + 10; }
};

/// What one height step asks for: the target height and the fixed data of the closing
/// conditions.
struct StepTarget {
  const FourierWaveInput* in;
  double H;  // [m] this step's height
};

/// Residuals of the 2N+10 equations of Fenton (1988), labelled here (F1)-(F10):
///   (F1) kH/kd - H/d = 0
///   (F2) period given:     kH/(T sqrt(gk))^2 - H/(g T^2) = 0
///        wavelength given: kH - 2 pi H/lambda = 0
///   (F3) c sqrt(k/g) T sqrt(gk) - 2 pi = 0                      (c T k = 2 pi)
///   (F4) ubar1 + ubar - c = 0                                     (c = ubar1 + ubar)
///   (F5) kd (c - ubar2) - Q = 0                                   (c = ubar2 + Q/d)
///   (F6) eulerian: ubar1 sqrt(k/g) - U0 sqrt(kd/(g d)) = 0; mass_transport: same with ubar2
///   (F7) (1/N) sum''_{m=0..N} k eta_m - kd = 0      (mean level is the still-water level;
///        trapezoid rule over the half wave, '' halves the end terms)
///   (F8) k eta_0 - k eta_N - kH = 0                               (crest to trough)
///   (F9) psi(X_m, k eta_m) + Q = 0,          m = 0..N             (S4)
///   (F10) (U^2 + V^2)/2 + k eta_m - R = 0,   m = 0..N             (S5)
class Equations {
 public:
  explicit Equations(int N) : L_{N}, cos_(2 * N), sin_(2 * N), S_(N + 1), C_(N + 1) {
    for (int i = 0; i < 2 * N; ++i) {
      cos_[i] = std::cos(i * kPi / N);
      sin_[i] = std::sin(i * kPi / N);
    }
  }

  const Layout& layout() const { return L_; }

  void residual(const StepTarget& s, const Eigen::VectorXd& z, Eigen::VectorXd& r) {
    const FourierWaveInput& in = *s.in;
    const int N = L_.N;
    const double kd = z[L_.kd], kH = z[L_.kH], tau = z[L_.tau], c = z[L_.c];
    r[0] = kH / kd - s.H / in.depth;  // (F1)
    if (in.wavelength > 0.0) {
      r[1] = kH - 2.0 * kPi * s.H / in.wavelength;  // (F2)
    } else {
      r[1] = kH / (tau * tau) - s.H / (in.g * in.T * in.T);  // (F2)
    }
    r[2] = c * tau - 2.0 * kPi;                                 // (F3)
    r[3] = z[L_.ubar1] + z[L_.ubar] - c;                        // (F4)
    r[4] = kd * (c - z[L_.ubar2]) - z[L_.Q];                    // (F5)
    const int current = in.criterion == MeanCurrent::eulerian ? L_.ubar1 : L_.ubar2;
    r[5] = z[current] - in.current * std::sqrt(kd / (in.g * in.depth));  // (F6)
    double mean = 0.5 * (z[L_.eta(0)] + z[L_.eta(N)]);
    for (int m = 1; m < N; ++m) mean += z[L_.eta(m)];
    r[6] = mean / N - kd;                                       // (F7)
    r[7] = z[L_.eta(0)] - z[L_.eta(N)] - kH;                    // (F8)
    for (int m = 0; m <= N; ++m) {
      const double Y = z[L_.eta(m)];
      hyperbolic_ratios(Y, kd, N, S_.data(), C_.data());
      double psi = -z[L_.ubar] * Y, U = -z[L_.ubar], V = 0.0;
      for (int j = 1; j <= N; ++j) {
        const int i = (j * m) % (2 * N);
        const double Bj = z[L_.B(j)];
        psi += Bj * S_[j] * cos_[i];
        U += j * Bj * C_[j] * cos_[i];
        V += j * Bj * S_[j] * sin_[i];
      }
      r[8 + m] = psi + z[L_.Q];                                 // (F9)
      r[9 + N + m] = 0.5 * (U * U + V * V) + Y - z[L_.R];       // (F10)
    }
  }

  /// Central-difference Jacobian (Fenton 1988 evaluates all derivatives numerically).
  void jacobian(const StepTarget& s, Eigen::VectorXd z, Eigen::MatrixXd& J) {
    const int n = L_.size();
    Eigen::VectorXd rp(n), rm(n);
    for (int i = 0; i < n; ++i) {
      const double zi = z[i];
      const double h = 1e-6 * std::max(std::abs(zi), 1.0);
      z[i] = zi + h;
      residual(s, z, rp);
      z[i] = zi - h;
      residual(s, z, rm);
      z[i] = zi;
      J.col(i) = (rp - rm) / (2.0 * h);
    }
  }

 private:
  Layout L_;
  std::vector<double> cos_, sin_;  // cos(i pi/N), sin(i pi/N), i = 0..2N-1
  std::vector<double> S_, C_;
};

/// Wavenumber [rad/m] of a linear wave of period T on a uniform current U0 [m/s]:
/// (omega - k U0)^2 = g k tanh(kd) (Doppler-shifted dispersion), branch with omega - k U0 > 0.
double linear_wavenumber(double T, double depth, double g, double U0) {
  const double omega = 2.0 * kPi / T;
  double k = solve_dispersion(omega, depth, g);
  if (U0 == 0.0) return k;
  for (int it = 0; it < 100; ++it) {
    const double th = std::tanh(k * depth);
    const double sq = std::sqrt(g * k * th);
    const double F = omega - k * U0 - sq;
    const double dF = -U0 - g * (th + k * depth * (1.0 - th * th)) / (2.0 * sq);
    const double step = F / dF;
    double next = k - step;
    if (!(next > 0.0) || !std::isfinite(next)) next = 0.5 * k;
    if (std::abs(next - k) <= 1e-14 * k) return next;
    k = next;
  }
  throw std::invalid_argument("no linear wave of period " + number_text(T) +
                              " s exists on a current of " + number_text(U0) +
                              " m/s (blocked)");
}

/// Linear-theory (Airy) starting point for height H (Fenton 1988): eta_m = d + (H/2) cos X_m,
/// B_1 = kH / (2 ubar sqrt(k/g)), ubar from the linear dispersion relation, Q = ubar d,
/// R = ubar^2/2 + d.
Eigen::VectorXd linear_guess(const FourierWaveInput& in, double H, const Layout& L) {
  const double k = in.wavelength > 0.0 ? 2.0 * kPi / in.wavelength
                                       : linear_wavenumber(in.T, in.depth, in.g, in.current);
  const double kd = k * in.depth;
  const double ubar = std::sqrt(std::tanh(kd));  // intrinsic celerity, units sqrt(g/k)
  const double U0 = in.current * std::sqrt(k / in.g);
  Eigen::VectorXd z = Eigen::VectorXd::Zero(L.size());
  z[L.kd] = kd;
  z[L.kH] = k * H;
  z[L.c] = ubar + U0;
  z[L.tau] = 2.0 * kPi / z[L.c];
  z[L.ubar1] = U0;
  z[L.ubar2] = U0;
  z[L.ubar] = ubar;
  z[L.Q] = ubar * kd;
  z[L.R] = 0.5 * ubar * ubar + kd;
  for (int m = 0; m <= L.N; ++m) z[L.eta(m)] = kd + 0.5 * k * H * std::cos(m * kPi / L.N);
  z[L.B(1)] = 0.5 * k * H / ubar;
  return z;
}

// Height stepping (Fenton 1988): solve for H/n_s, 2H/n_s, ..., H, starting each step from the
// linear extrapolation 2 z_{s-1} - z_{s-2} of the two previous solutions. The number of steps
// grows with the steepness relative to the highest wave, 1 + 20 (H/H_max)^2 (the heuristic
// in Fenton's program), with the linear wavelength standing in when the period is given.
int height_steps(const FourierWaveInput& in) {
  if (in.height_steps > 0) return in.height_steps;
  const double lambda = in.wavelength > 0.0
                            ? in.wavelength
                            : 2.0 * kPi / linear_wavenumber(in.T, in.depth, in.g, in.current);
  const double ratio = in.H / highest_wave(lambda, in.depth);
  // Capped: beyond H_max the solve fails anyway, and the broker's I/O thread must not stall.
  return std::clamp(1 + static_cast<int>(std::ceil(20.0 * ratio * ratio)), 2, 40);
}

// Newton's method on the equations at one height step, from z; returns the iterations taken.
// Throws std::runtime_error when it diverges or does not converge.
int newton(Equations& eqs, const StepTarget& target, Eigen::VectorXd& z, int step, int steps) {
  const Layout& L = eqs.layout();
  const FourierWaveInput& in = *target.in;
  constexpr int kMaxIterations = 60;  // per step; ~10 suffice for ordinary waves (Fenton 1988)
  Eigen::VectorXd r(L.size()), dz(L.size());
  Eigen::MatrixXd J(L.size(), L.size());
  bool converged = false, diverged = false;
  double residual_norm = 0.0;
  int iterations = 0;
  for (int it = 0; it < kMaxIterations && !converged && !diverged; ++it) {
    eqs.residual(target, z, r);
    residual_norm = r.lpNorm<Eigen::Infinity>();
    // Stop on a round-off-level residual (the equations are O(1), R ~ kd + c^2/2 the
    // largest term) or on a negligible correction. With many modes the system is
    // ill-conditioned enough that the corrections stall at ~1e-11 while the residual is
    // already ~1e-15, so both tests are needed.
    if (residual_norm <= 1e-13 * (1.0 + std::abs(z[L.R]))) {
      converged = true;
      break;
    }
    eqs.jacobian(target, z, J);
    dz = J.partialPivLu().solve(-r);
    z += dz;
    ++iterations;
    bool sane = z.allFinite() && z[L.kd] > 0.0;
    for (int m = 0; sane && m <= in.N; ++m) sane = z[L.eta(m)] > 0.0;  // surface above bed
    diverged = !sane;
    converged = !diverged && dz.lpNorm<Eigen::Infinity>() <= 1e-12 * (1.0 + z.lpNorm<Eigen::Infinity>());
  }
  if (!converged) {
    std::ostringstream msg;
    msg << "Newton " << (diverged ? "diverged" : "did not converge") << " at height step " << step
        << " of " << steps << " (H = " << target.H << " m of " << in.H << " m, N = " << in.N << ")";
    if (!diverged) msg << " in " << kMaxIterations << " iterations, residual " << residual_norm;
    throw std::runtime_error(msg.str());
  }
  return iterations;
}

// The dimensional solution from the converged unknowns z.
FourierSolution solution_from(const FourierWaveInput& in, const Layout& L, const Eigen::VectorXd& z) {
  FourierSolution s;
  s.depth = in.depth;
  s.g = in.g;
  s.N = in.N;
  s.H = in.H;
  s.k = z[L.kd] / in.depth;
  s.wavelength = 2.0 * kPi / s.k;
  const double vel = std::sqrt(in.g / s.k);  // velocity unit sqrt(g/k) [m/s]
  // A given period is kept exactly (the solved one equals it to round-off, (F2)-(F3)).
  s.T = in.wavelength > 0.0 ? z[L.tau] / std::sqrt(in.g * s.k) : in.T;
  s.c = z[L.c] * vel;
  s.ubar1 = z[L.ubar1] * vel;
  s.ubar2 = z[L.ubar2] * vel;
  s.ubar = z[L.ubar] * vel;
  s.Q = z[L.Q] * vel / s.k;
  s.R = z[L.R] * in.g / s.k;
  s.B.resize(in.N);
  for (int j = 1; j <= in.N; ++j) s.B[j - 1] = z[L.B(j)];
  s.k_eta_nodes.resize(in.N + 1);
  for (int m = 0; m <= in.N; ++m) s.k_eta_nodes[m] = z[L.eta(m)];
  // Cosine interpolant through the nodes (discrete cosine transform, trapezoid weights):
  //   E_j = (2/N) sum''_{m=0..N} k eta_m cos(j m pi/N), with E_0 and E_N halved,
  // so that k eta(X) = sum_{j=0..N} E_j cos(jX) passes through every k eta_m.
  s.E.assign(in.N + 1, 0.0);
  for (int j = 0; j <= in.N; ++j) {
    double sum = 0.0;
    for (int m = 0; m <= in.N; ++m) {
      const double w = (m == 0 || m == in.N) ? 0.5 : 1.0;
      sum += w * s.k_eta_nodes[m] * std::cos(j * m * kPi / in.N);
    }
    s.E[j] = 2.0 * sum / in.N * ((j == 0 || j == in.N) ? 0.5 : 1.0);
  }
  return s;
}

}  // namespace

FourierSolution solve_fourier_wave(const FourierWaveInput& in) {
  if (!(in.H > 0.0) || !(in.depth > 0.0) || !(in.g > 0.0)) {
    throw std::invalid_argument("stream-function wave: H, depth and g must be positive");
  }
  if (!(in.wavelength > 0.0) && !(in.T > 0.0)) {
    throw std::invalid_argument("stream-function wave: give a positive period or wavelength");
  }
  if (in.N < kMinModes || in.N > kMaxModes) {
    throw std::invalid_argument("stream-function wave: N must be in 4..64");
  }
  Equations eqs(in.N);
  const Layout& L = eqs.layout();
  const int steps = height_steps(in);
  Eigen::VectorXd z = linear_guess(in, in.H / steps, L), previous, before;
  int total_iterations = 0;
  for (int step = 1; step <= steps; ++step) {
    if (step >= 3) z = 2.0 * previous - before;  // extrapolation in height
    total_iterations += newton(eqs, StepTarget{&in, in.H * step / steps}, z, step, steps);
    before = previous;
    previous = z;
  }
  FourierSolution s = solution_from(in, L, z);
  Eigen::VectorXd r(L.size());
  eqs.residual(StepTarget{&in, in.H}, z, r);
  s.residual = r.lpNorm<Eigen::Infinity>();
  s.height_steps = steps;
  s.iterations = total_iterations;
  return s;
}

double FourierSolution::k_eta(double X) const {
  double sum = 0.0;
  for (int j = 0; j <= N; ++j) sum += E[j] * std::cos(j * X);
  return sum;
}

double FourierSolution::psi(double X, double Y) const {
  std::array<double, kMaxModes + 1> S{}, C{};
  hyperbolic_ratios(Y, k * depth, N, S.data(), C.data());
  double sum = -ubar * std::sqrt(k / g) * Y;
  for (int j = 1; j <= N; ++j) sum += B[j - 1] * S[j] * std::cos(j * X);
  return sum;
}

double FourierSolution::U(double X, double Y) const {
  std::array<double, kMaxModes + 1> S{}, C{};
  hyperbolic_ratios(Y, k * depth, N, S.data(), C.data());
  double sum = -ubar * std::sqrt(k / g);
  for (int j = 1; j <= N; ++j) sum += j * B[j - 1] * C[j] * std::cos(j * X);
  return sum;
}

double FourierSolution::V(double X, double Y) const {
  std::array<double, kMaxModes + 1> S{}, C{};
  hyperbolic_ratios(Y, k * depth, N, S.data(), C.data());
  double sum = 0.0;
  for (int j = 1; j <= N; ++j) sum += j * B[j - 1] * S[j] * std::sin(j * X);
  return sum;
}

// ---------------------------------------------------------------------------------------------
// StreamFunctionWave: the solution seen from the fixed frame (header comment for the formulas).

StreamFunctionWave::StreamFunctionWave(const StreamFunctionWaveParams& p)
    : p_(p), s_(solve_fourier_wave(p.wave)) {
  omega_ = 2.0 * kPi / s_.T;
  velocity_scale_ = std::sqrt(s_.g / s_.k);
  inv_denominator_.resize(s_.N + 1);
  for (int j = 0; j <= s_.N; ++j) {
    inv_denominator_[j] = 1.0 / (1.0 + std::exp(-2.0 * j * s_.k * s_.depth));
  }
  ramp_ = Ramp{0.0, p_.ramp_periods * s_.T};
}

StreamFunctionWave::Phase StreamFunctionWave::phase_at(double x, double t) const {
  const double theta = p_.direction * s_.k * x - omega_ * t + p_.phase;
  Phase ph;
  // cos(j theta), sin(j theta) by the angle-addition recurrence (error ~ j ulp).
  const double c1 = std::cos(theta), s1 = std::sin(theta);
  ph.cos_j[0] = 1.0;
  ph.sin_j[0] = 0.0;
  for (int j = 1; j <= s_.N; ++j) {
    ph.cos_j[j] = ph.cos_j[j - 1] * c1 - ph.sin_j[j - 1] * s1;
    ph.sin_j[j] = ph.sin_j[j - 1] * c1 + ph.cos_j[j - 1] * s1;
  }
  ph.ramp = ramp_(t);
  return ph;
}

double StreamFunctionWave::eta_of(const Phase& ph) const {
  // eta = sum_{j=0..N} E_j cos(j theta)/k - d, scaled by the ramp r(t).
  double sum = 0.0;
  for (int j = 0; j <= s_.N; ++j) sum += s_.E[j] * ph.cos_j[j];
  return ph.ramp * (sum / s_.k - s_.depth);
}

// The ramp multiplies the whole velocity, the mean current ubar1 included: a tank at rest at
// t = 0 has no current anywhere, and the mean current (the return current under
// "mass_transport", or an imposed one) then builds up with the wave instead of starting with a
// jump.
double StreamFunctionWave::velocity(const Phase& ph, double z, int which) const {
  const double D = s_.k * s_.depth, Y = s_.k * (z + s_.depth);
  const double a = std::exp(Y - D), b = std::exp(-(Y + D));
  double aj = 1.0, bj = 1.0, sum = 0.0;
  for (int j = 1; j <= s_.N; ++j) {
    aj *= a;
    bj *= b;
    const double jB = j * s_.B[j - 1] * inv_denominator_[j];
    sum += which == 0 ? jB * (aj + bj) * ph.cos_j[j]    // j B_j cosh(jY)/cosh(jD) cos(j theta)
                      : jB * (aj - bj) * ph.sin_j[j];   // j B_j sinh(jY)/cosh(jD) sin(j theta)
  }
  if (which == 0) return ph.ramp * p_.direction * (s_.ubar1 + velocity_scale_ * sum);
  return ph.ramp * velocity_scale_ * sum;
}

double StreamFunctionWave::eta(double x, double t) const { return eta_of(phase_at(x, t)); }

double StreamFunctionWave::u(double x, double z, double t) const {
  const Phase ph = phase_at(x, t);
  require_in_water(z, eta_of(ph), s_.depth, "streamfunction u");
  return velocity(ph, z, 0);
}

double StreamFunctionWave::w(double x, double z, double t) const {
  const Phase ph = phase_at(x, t);
  require_in_water(z, eta_of(ph), s_.depth, "streamfunction w");
  return velocity(ph, z, 1);
}

std::size_t StreamFunctionWave::u_profile(double x, std::span<const double> z, double t,
                                          std::span<double> out) const {
  const Phase ph = phase_at(x, t);  // the x,t-dependent part, once per profile
  const double surface = eta_of(ph);
  std::size_t above = 0;
  for (std::size_t i = 0; i < z.size(); ++i) {
    double zi = z[i];
    if (zi > surface) {
      zi = surface;
      ++above;
    }
    if (zi < -s_.depth) require_in_water(zi, surface, s_.depth, "streamfunction u_profile");
    out[i] = velocity(ph, zi, 0);
  }
  return above;
}

nlohmann::json StreamFunctionWave::describe() const {
  const FourierWaveInput& in = p_.wave;
  return {{"kind", "streamfunction"},
          {"H", s_.H},
          {"T", s_.T},
          {"depth", s_.depth},
          {"g", s_.g},
          {"N", s_.N},
          {"current", in.criterion == MeanCurrent::eulerian ? "eulerian" : "mass_transport"},
          {"current_value", in.current},
          {"phase", p_.phase},
          {"direction", p_.direction},
          {"ramp_periods", p_.ramp_periods},
          {"wavelength", s_.wavelength},
          {"kd", s_.k * s_.depth},
          {"celerity", s_.c},
          {"ubar1", s_.ubar1},
          {"ubar2", s_.ubar2},
          {"Q", s_.Q},
          {"R", s_.R},
          {"H_over_Hmax", s_.H / highest_wave(s_.wavelength, s_.depth)}};
}

// ---------------------------------------------------------------------------------------------
// Factory

WaveSourcePtr make_streamfunction(const JsonFields& f, double depth, double g) {
  f.only({"kind", "H", "T", "depth", "N", "current", "current_value", "phase", "direction",
          "ramp_periods"});
  StreamFunctionWaveParams p;
  FourierWaveInput& in = p.wave;
  const RegularKeys r = read_regular(f, depth);
  in.H = r.H;
  in.T = r.T;
  in.depth = depth;
  in.g = g;
  p.phase = r.phase;
  p.direction = r.direction;
  p.ramp_periods = r.ramp_periods;
  if (f.has("N")) {
    // Read as a number so that 20 and 20.0 are both accepted; 20.5 is not.
    const double N = f.number("N");
    if (N != std::floor(N) || N < kMinModes || N > kMaxModes) {
      std::ostringstream got;
      got << N;
      f.fail("N", "must be an integer in " + std::to_string(kMinModes) + ".." +
                      std::to_string(kMaxModes) + ", got " + got.str());
    }
    in.N = static_cast<int>(N);
  }
  in.criterion = current_key(f);
  in.current = f.number_or("current_value", 0.0);
  // Where the linear estimate and the deep-water arithmetic are safe, as for "airy".
  double k_linear = 0.0;
  try {
    k_linear = linear_wavenumber(in.T, depth, g, in.current);
  } catch (const std::invalid_argument& e) {
    f.fail("current_value", e.what());
  }
  if (!(k_linear * depth >= 1e-3 && k_linear * depth <= 200.0)) {
    f.fail("T", "gives kd = " + number_text(k_linear * depth) +
                    " outside the supported range [1e-3, 200]");
  }

  // Clearly beyond the highest wave even with the (shorter) linear wavelength: refuse before
  // spending Newton iterations on it. 1.2: the nonlinear wavelength is longer, and so H_max.
  const double h_max_linear = highest_wave(2.0 * kPi / k_linear, depth);
  if (in.H > 1.2 * h_max_linear) {
    f.fail("H", "= " + number_text(in.H) + " m is far above the highest steady wave (about " +
                    number_text(h_max_linear) + " m, Fenton 1990) for this period and depth");
  }
  std::unique_ptr<StreamFunctionWave> wave;
  std::string failure;
  try {
    wave = std::make_unique<StreamFunctionWave>(p);
  } catch (const std::runtime_error& e) {
    failure = e.what();
  }
  if (!wave) {
    const double ratio = in.H / highest_wave(2.0 * kPi / k_linear, depth);
    f.fail("H", "the stream-function solution did not converge (" + failure +
                    "); H/H_max = " + number_text(ratio) +
                    " with the linear wavelength: try a lower wave or a larger N");
  }
  // Breaking limits (H/d, Miche, Fenton 1990 highest wave) with the converged wavelength.
  refuse_breaking(f, in.H, wave->wavelength(), depth);
  return wave;
}

}  // namespace wavebroker::waves
