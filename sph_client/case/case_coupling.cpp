#include <algorithm>
#include <cmath>
#include <string>

#include "common/input_error.hpp"
#include "sph_client/case/case_keys.hpp"
#include "sph_client/case/case_sections.hpp"

namespace wavebroker::sph::sections {

void read_coupling(const JsonFields& f, CaseSpec& c) {
  if (!f.has("coupling")) return;
  const double dp = c.geometry.dp;
  const JsonFields k(f.object("coupling"), f.path("coupling"));
  k.only({"depth", "z_bed", "inlet_x", "outlet_x", "layers", "gauge_offset",
          "dt", "gauges_x", "source", "absorption", "two_way"});
  auto& cp = c.coupling;
  cp.enabled = true;
  cp.depth = positive(k, "depth");
  cp.z_bed = k.number_or("z_bed", 0.0);
  cp.inlet_x = k.number("inlet_x");
  cp.outlet_x = k.number("outlet_x");
  if (!std::isfinite(cp.z_bed) || !std::isfinite(cp.inlet_x) || !(cp.outlet_x > cp.inlet_x)) {
    k.fail("outlet_x", "expected finite inlet_x < outlet_x and z_bed");
  }
  if (k.has("layers")) {
    const double L = k.number("layers");
    if (!(L >= 1.0 && L <= 64.0 && L == std::floor(L))) k.fail("layers", "expected an integer 1-64");
    cp.layers = static_cast<int>(L);
  }
  // WG_in / WG_out distance from the thresholds [m]: max(8 dp, 0.4 d) by default, what the
  // planner validated (docs/decisions.md); a distance in metres stays when --case-dp changes dp.
  const double offset = positive_or(k, "gauge_offset", std::max(8.0 * dp, 0.4 * cp.depth));
  cp.gauge_offset = offset;
  if (!(2.0 * offset < cp.outlet_x - cp.inlet_x)) {
    k.fail("gauge_offset",
           "expected WG_in and WG_out inside the fluid: twice the offset under outlet_x - inlet_x");
  }
  cp.dt = positive(k, "dt");
  cp.gauges_x = k.numbers_or_empty("gauges_x", 1000);
  for (double x : cp.gauges_x) {
    if (!(x > cp.inlet_x && x < cp.outlet_x)) {
      k.fail("gauges_x", "expected positions between inlet_x and outlet_x (in the fluid)");
    }
  }
  if (k.has("source")) {
    cp.source = k.any("source");
    if (!cp.source.is_object()) k.fail("source", "expected a wave-source spec object");
  }
  if (k.has("absorption")) {
    const auto& a = k.any("absorption");
    if (!a.is_boolean()) k.fail("absorption", "expected true or false (eqs. 15-16 at WG_in and WG_out)");
    cp.absorption = a.get<bool>();
  }
  if (k.has("two_way")) {
    const JsonFields t(k.object("two_way"), k.path("two_way"));
    t.only({"spacing", "x_begin", "x_end", "relax_width", "mask"});
    TwoWayCase w;
    w.spacing = positive_or(t, "spacing", 0.0);
    // A gauge closer to a threshold than 2 h (4 dp) misses fluid in its kernel and reads low
    // (-0.24 m at the inlet threshold itself in a run): by default the stretch between WG_in
    // and WG_out.
    const double dp = c.geometry.dp, inside = cp.gauge_offset;
    w.x_begin = t.number_or("x_begin", cp.inlet_x + inside);
    w.x_end = t.number_or("x_end", cp.outlet_x - inside);
    if (!(w.x_begin >= cp.inlet_x + 4.0 * dp - 1e-9 && w.x_end <= cp.outlet_x - 4.0 * dp + 1e-9 &&
          w.x_end > w.x_begin)) {
      t.fail("x_end", "expected inlet_x + 4 dp <= x_begin < x_end <= outlet_x - 4 dp (closer to a "
                      "threshold the gauge's kernel reaches into the buffer and reads low)");
    }
    w.settings.relax_width = positive(t, "relax_width");
    if (2.0 * w.settings.relax_width > w.x_end - w.x_begin) {
      t.fail("relax_width", "expected at most half of x_end - x_begin");
    }
    if (t.has("mask")) {
      const std::vector<double> m = t.numbers("mask", 2);
      if (m.size() != 2 || !(m[1] > m[0]) || !std::isfinite(m[0] + m[1])) {
        t.fail("mask", "expected [x_begin, x_end] with x_begin < x_end [m]");
      }
      w.settings.mask_begin = m[0];
      w.settings.mask_end = m[1];
    }
    cp.two_way = w;
  }
}

}  // namespace wavebroker::sph::sections
