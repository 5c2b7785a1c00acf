#include <algorithm>
#include <cmath>
#include <string>

#include "common/input_error.hpp"
#include "sph_client/case/case_keys.hpp"
#include "sph_client/case/case_sections.hpp"

namespace wavebroker::sph::sections {

namespace {

// A gauge closer to a threshold than 2 h = 4 dp misses fluid in its kernel and reads low.
constexpr double kGaugeClearanceDp = 4.0;

// The two-way block (eqs. 17-18): where the client measures eta_SPH and how the broker blends it.
TwoWayCase read_two_way(const JsonFields& k, const CouplingSpec& cp, double dp) {
  const JsonFields t(k.object("two_way"), k.path("two_way"));
  t.only({"spacing", "x_begin", "x_end", "relax_width", "mask"});
  TwoWayCase w;
  // By default the stretch between WG_in and WG_out.
  w.x_begin = t.number_or("x_begin", cp.inlet_x + cp.gauge_offset);
  w.x_end = t.number_or("x_end", cp.outlet_x - cp.gauge_offset);
  const double clear = kGaugeClearanceDp * dp;
  if (!(w.x_begin >= cp.inlet_x + clear - 1e-9 && w.x_end <= cp.outlet_x - clear + 1e-9 &&
        w.x_end > w.x_begin)) {
    t.fail("x_end", "expected inlet_x + 4 dp <= x_begin < x_end <= outlet_x - 4 dp (closer to a "
                    "threshold the gauge's kernel reaches into the buffer and reads low)");
  }
  w.spacing = positive_or(t, "spacing", 0.0);  // 0: 4 dp (coupled_boundaries.cpp)
  const double spacing = w.spacing > 0.0 ? w.spacing : kGaugeClearanceDp * dp;
  if (!(spacing >= 0.5 * dp && spacing <= 0.5 * (w.x_end - w.x_begin))) {
    t.fail("spacing", "expected 0.5 dp to half of x_end - x_begin [m] (at least 3 positions, at "
                      "most one per half particle)");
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
    if (!(m[0] < w.x_end && m[1] > w.x_begin)) {
      t.fail("mask", "expected a mask that overlaps [x_begin, x_end] (elsewhere it hides nothing)");
    }
    w.settings.mask_begin = m[0];
    w.settings.mask_end = m[1];
  }
  return w;
}

}  // namespace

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
  if (!std::isfinite(cp.z_bed)) k.fail("z_bed", "expected a finite bed level [m]");
  cp.inlet_x = k.number("inlet_x");
  if (!std::isfinite(cp.inlet_x)) k.fail("inlet_x", "expected a finite position [m]");
  cp.outlet_x = k.number("outlet_x");
  if (!(std::isfinite(cp.outlet_x) && cp.outlet_x > cp.inlet_x)) {
    k.fail("outlet_x", "expected a finite position above inlet_x [m]");
  }
  cp.layers = integer_or(k, "layers", 1, 64, cp.layers);
  // WG_in / WG_out distance from the thresholds [m]: max(8 dp, 0.4 d) by default, what the
  // planner validated (docs/decisions.md OB-12); metres stay when --case-dp changes dp.
  cp.gauge_offset = positive_or(k, "gauge_offset", std::max(8.0 * dp, 0.4 * cp.depth));
  if (!(2.0 * cp.gauge_offset < cp.outlet_x - cp.inlet_x)) {
    k.fail("gauge_offset",
           "expected WG_in and WG_out inside the fluid: twice the offset under outlet_x - inlet_x");
  }
  cp.dt = positive(k, "dt");
  cp.gauges_x = k.numbers_or_empty("gauges_x", 1000);
  const double clear = kGaugeClearanceDp * dp;
  for (double x : cp.gauges_x) {
    if (!(x >= cp.inlet_x + clear - 1e-9 && x <= cp.outlet_x - clear + 1e-9)) {
      k.fail("gauges_x", "expected positions in inlet_x + 4 dp .. outlet_x - 4 dp (closer to a "
                         "threshold the gauge's kernel reaches into the buffer and reads low)");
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
  if (k.has("two_way")) cp.two_way = read_two_way(k, cp, dp);
}

}  // namespace wavebroker::sph::sections
