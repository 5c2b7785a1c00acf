#pragma once
// Linear dispersion relation omega^2 = g k tanh(k d) (Airy theory; e.g. Dean & Dalrymple 1991,
// eq. 3.34), solved for the wavenumber k by Newton's method.

namespace wavebroker::waves {

/// Wavenumber k [rad/m] of a linear wave of angular frequency omega [rad/s] in depth d [m].
/// Converges for kd from about 1e-4 to 1e3 (Newton from the explicit guess of Fenton & McKee 1990,
/// kd ≈ k0 d · coth((k0 d)^(3/4))^(2/3), k0 = omega^2/g). Throws std::invalid_argument for
/// non-positive or non-finite input.
double solve_dispersion(double omega, double depth, double g);

}  // namespace wavebroker::waves
