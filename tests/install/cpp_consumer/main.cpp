// The C++ API of the installed client: connect, 20 steps of still water, bye. Exit 0 on success.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "client/coupling_client.hpp"

int main(int argc, char** argv) {
  using namespace wavebroker;
  if (argc < 2) return 2;
  client::ClientOptions o;
  o.port = static_cast<std::uint16_t>(std::atoi(argv[1]));
  o.client_name = "cpp_consumer";
  protocol::Scene s;
  s.depth = 0.4;
  s.dp = 0.02;
  s.dt_coupling = 0.01;
  for (int k = 0; k < 20; ++k) s.inlet.z.push_back(-0.4 + (k + 0.5) * 0.02);
  s.outlet = s.inlet;
  s.outlet.x = 4.08;
  s.inlet.x = -0.08;
  s.gauge_x = {0.16, 3.84};  // WG_in, WG_out
  try {
    client::CouplingClient c(o);
    c.connect(s);
    const std::vector<double> eta{0.0, 0.0};
    for (int k = 0; k < 20; ++k) {
      const auto& r = c.step(eta);
      if (!std::isfinite(r.values.u_in.back())) return 1;
    }
    std::printf("cpp_consumer: t = %.3f s\n", c.time());
    c.bye();
  } catch (const client::CouplingError& e) {
    std::fprintf(stderr, "cpp_consumer: %s\n", e.what());
    return 1;
  }
  return 0;
}
