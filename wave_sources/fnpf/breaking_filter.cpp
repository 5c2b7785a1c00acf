#include "wave_sources/fnpf/breaking_filter.hpp"

#include <algorithm>

namespace wavebroker::waves::fnpf {
namespace {

void smooth(std::span<double> f, const std::vector<unsigned char>& mark, std::vector<double>& old) {
  const int n = static_cast<int>(f.size());
  old.assign(f.begin(), f.end());
  for (int i = 0; i < n; ++i) {
    if (!mark[i]) continue;
    const double left = old[i > 0 ? i - 1 : 1], right = old[i < n - 1 ? i + 1 : n - 2];  // mirrored ends
    f[i] = 0.25 * left + 0.5 * old[i] + 0.25 * right;
  }
}

}  // namespace

int breaking_filter(const BreakingFilterSettings& s, double g, double dt, const Stencils& dx,
                    std::span<const double> w_now, std::span<const double> w_prev,
                    std::span<const double> u_surface, std::span<double> eta,
                    std::span<double> phi_s, std::vector<double>& scratch) {
  if (!(s.beta > 0.0)) return 0;
  const int n = static_cast<int>(eta.size());
  std::vector<unsigned char> mark(n, 0);
  int flagged = 0;
  for (int i = 0; i < n; ++i) {
    const double a = (w_now[i] - w_prev[i]) / dt + u_surface[i] * dx.apply(i, w_now.data());
    if (a < -s.beta * g) {
      ++flagged;
      for (int j = std::max(0, i - s.half_width); j <= std::min(n - 1, i + s.half_width); ++j) mark[j] = 1;
    }
  }
  if (flagged == 0) return 0;
  smooth(eta, mark, scratch);
  smooth(phi_s, mark, scratch);
  return flagged;
}

}  // namespace wavebroker::waves::fnpf
