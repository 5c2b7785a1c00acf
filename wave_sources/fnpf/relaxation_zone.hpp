#pragma once
// Relaxation zones of the FNPF flume (Jacobsen, Fuhrman & Fredsoe 2012; Engsig-Karup et al. 2009):
// after each time step, in a zone,
//   eta   <- G eta   + (1 - G) eta_T
//   phi_s <- G phi_s + (1 - G) phi_T
// with G(xh) the weight of the computed solution, xh = 0 at the zone's inner edge (G = 1) and 1 at
// its outer edge, the flume end (G = 0):
//   polynomial:   G = 1 - xh^p                            (p = 3.5 by default)
//   exponential:  G = 1 - (exp(xh^p) - 1) / (exp(1) - 1)  (waves2Foam's form)
// Targets: a generation zone relaxes towards the wave source (its start-up ramp included), an
// absorption zone towards still water (eta_T = phi_T = 0). Both pin the level of the potential,
// as OceanWave3D does: the interior then settles to the mean level (set-down) that balances
// Bernoulli's equation between them instead of a mean current that grows with time (which a
// "free" potential level in either zone gives).

#include <span>
#include <string>
#include <vector>

namespace wavebroker::waves::fnpf {

enum class RelaxationShape { polynomial, exponential };

struct RelaxationZoneSpec {
  double x_begin = 0.0, x_end = 0.0;  ///< [m]
  bool generation = true;             ///< towards the source; false: absorption (still water)
  bool outer_at_begin = true;         ///< whether x_begin is the flume end (G = 0 there)
  RelaxationShape shape = RelaxationShape::polynomial;
  double exponent = 3.5;
};

/// G at xh in [0, 1].
double relaxation_weight(RelaxationShape shape, double exponent, double xh);

/// The zone on a grid: the nodes it covers and 1 - G at each.
struct RelaxationZone {
  RelaxationZoneSpec spec;
  int first = 0;                   ///< first node index in the zone
  std::vector<double> target_weight;  ///< 1 - G per node from `first`

  RelaxationZone(const RelaxationZoneSpec& s, std::span<const double> x);
  int size() const { return static_cast<int>(target_weight.size()); }

  /// Blends field[first + j] towards target[j].
  void blend(std::span<double> field, std::span<const double> target) const;
};

}  // namespace wavebroker::waves::fnpf
