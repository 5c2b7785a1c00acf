#pragma once
// Local smoothing where a wave is about to break, in the manner of OceanWave3D's local smoothing
// (LocalSmoothing2D): where the downward acceleration of the surface particles exceeds beta g
// (the limiting Stokes wave's crest has 0.5 g), eta and phi_s are smoothed with the filter
// [1/4, 1/2, 1/4] over the nodes within `half_width` of each such node. A potential-flow model
// cannot overturn; this keeps it running through a spilling crest at the cost of some energy,
// and the model counts the steps and nodes where it acted (FnpfSource::describe()).
//
// The surface particle's vertical acceleration is taken as Dw/Dt = w_t + u_s w_x along the
// surface, with w_t from two successive steps: a = (w^n - w^{n-1}) / dt + u_s D_x w^n.

#include <span>
#include <vector>

#include "wave_sources/fnpf/fd_stencil.hpp"

namespace wavebroker::waves::fnpf {

struct BreakingFilterSettings {
  double beta = 0.0;   ///< threshold as a fraction of g; 0: off
  int half_width = 5;  ///< nodes smoothed on each side of a flagged node
};

/// Returns how many nodes were flagged (0: nothing changed).
int breaking_filter(const BreakingFilterSettings& s, double g, double dt, const Stencils& dx,
                    std::span<const double> w_now, std::span<const double> w_prev,
                    std::span<const double> u_surface, std::span<double> eta,
                    std::span<double> phi_s, std::vector<double>& scratch);

}  // namespace wavebroker::waves::fnpf
