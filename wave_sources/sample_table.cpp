#include "wave_sources/sample_table.hpp"

#include <cmath>
#include <cstdio>

namespace wavebroker::waves {
namespace {

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

}  // namespace

void write_sample_csv(WaveSource& source, const SampleGrid& g, std::ostream& out) {
  const bool several = g.x.size() > 1;
  out << (several ? "t,x,eta" : "t,eta");
  for (double z : g.z) out << ",u@" << number(z);
  for (double z : g.z) out << ",w@" << number(z);
  out << "\n";
  const double d = source.depth();
  const auto n = static_cast<long>(std::floor((g.t1 - g.t0) / g.dt + 1e-9));
  for (long i = 0; i <= n; ++i) {
    const double t = g.t0 + static_cast<double>(i) * g.dt;  // no accumulated round-off
    source.advance_to(t);
    for (double x : g.x) {
      const double eta = source.eta(x, t);
      out << number(t) << "," << (several ? number(x) + "," : "") << number(eta);
      for (double z : g.z) out << "," << (z <= eta && z >= -d ? number(source.u(x, z, t)) : "");
      for (double z : g.z) out << "," << (z <= eta && z >= -d ? number(source.w(x, z, t)) : "");
      out << "\n";
    }
  }
}

}  // namespace wavebroker::waves
