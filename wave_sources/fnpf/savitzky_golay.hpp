#pragma once
// Savitzky-Golay smoothing (Savitzky & Golay 1964): the value at a node replaced by that of the
// least-squares polynomial of degree `order` through the `points` (odd) nodes centred on it. On a
// uniform grid the weights are fixed; OceanWave3D's usual setting is 13 points, degree 10. Nodes
// closer than points/2 to an end are left as they are (usually inside a relaxation zone).

#include <span>
#include <vector>

namespace wavebroker::waves::fnpf {

/// Centred smoothing weights (sum 1); asserts points odd, order < points.
std::vector<double> savitzky_golay_weights(int points, int order);

/// Applies the weights to f in place (interior nodes only).
void savitzky_golay_smooth(std::span<double> f, const std::vector<double>& weights,
                           std::vector<double>& scratch);

}  // namespace wavebroker::waves::fnpf
