// SessionLogic: what a session runs beside serving its source: active absorption (eqs. 15-16),
// the live accuracy checks, two-way coupling into the FNPF model (eqs. 17-18) and their record.
#include <string>

#include "common/format.hpp"
#include "common/log.hpp"
#include "protocol/rules.hpp"
#include "server/accuracy_monitor.hpp"
#include "server/active_absorption.hpp"
#include "server/recorder.hpp"
#include "server/session_logic.hpp"
#include "server/two_way_coupling.hpp"
#include "server/wave_arrival.hpp"
#include "wave_sources/fnpf/fnpf_source.hpp"

namespace wavebroker::server {

void SessionLogic::start_services() {
  const protocol::Scene& s = hello_.scene;
  if (s.absorption) {
    absorption_ = std::make_unique<ActiveAbsorption>(s.g, s.depth, s.outlet.x >= s.inlet.x ? +1 : -1);
    logger("session")->info("session {}: active absorption (eqs. 15-16) at WG_in and WG_out, "
                            "G = sqrt(g/d) = {:.4g} 1/s, from the end of the source's ramp",
                            id_, absorption_->gain());
  }
  if (!s.gauge_x.empty()) start_checks();
}

void SessionLogic::open_service_records() {
  if (!record_) return;
  if (absorption_) record_->open_absorption(absorption_->gain());
  if (checks_) record_->open_checks(checks_->window(), checks_->h());
}

void SessionLogic::start_checks() {
  const protocol::Scene& s = hello_.scene;
  double window = config_.check_window;
  if (!(window > 0.0)) window = source_->period().value_or(1.0);
  checks_ = std::make_unique<AccuracyMonitor>(s.gauge_x.size(), window, config_.check_h_over_dp * s.dp);
  const std::vector<double> from = check_start_times(*source_, s, window);
  std::string starts;
  for (std::size_t i = 0; i < from.size(); ++i) {
    checks_->set_start(i, from[i]);
    if (i < 8) starts += fmt::format("{}{} {:.3g}", i ? ", " : "", protocol::gauge_name(i), from[i]);
  }
  if (from.size() > 8) starts += ", ...";
  logger("session")->info("session {}: live checks every {:.4g} s, each gauge from the wave's "
                          "arrival: t = {} s",
                          id_, window, starts);
}

void SessionLogic::report_checks() {
  const CheckWindow& w = checks_->last();
  if (record_) record_->add_check(w);
  if (replaying_) return;  // logged when it was first served
  for (const std::string& line : check_lines(w)) {
    const bool bad = line.find("FAIL") != std::string::npos;
    logger("checks")->log(bad ? spdlog::level::warn : spdlog::level::info, "session {}: {}", id_, line);
  }
}

bool SessionLogic::attach_two_way(waves::WaveSource& source) {
  auto* fnpf = dynamic_cast<waves::fnpf::FnpfSource*>(&source);
  if (!fnpf) return false;
  two_way_->attach(*fnpf);
  if (fnpf->model().settings().smoothing.points == 0) {
    logger("session")->warn("session {}: two-way coupling into an fnpf source without \"smoothing\": "
                            "the blended SPH surface carries particle noise at the grid scale, which "
                            "can break the model; add \"smoothing\": {{\"points\": 13, \"order\": "
                            "10, \"every\": 1}}", id_);
  }
  const protocol::TwoWaySettings& t = *hello_.scene.two_way;
  logger("session")->info("session {}: two-way coupling (eqs. 17-18): eta_SPH at {} positions "
                          "nudged in over [{}, {}] m (tau {} s), relaxation width {} m, mask [{}, {}] m",
                          id_, hello_.scene.two_way_x.size(), hello_.scene.two_way_x.front(),
                          hello_.scene.two_way_x.back(), kTwoWayRelaxTime, t.relax_width,
                          t.mask_begin, t.mask_end);
  return true;
}

void SessionLogic::finish_services() {
  try {
    if (checks_ && checks_->finish()) report_checks();
    if (absorption_) {
      const std::string text = "absorption: " + std::to_string(absorption_->corrected_steps()) +
                               " steps corrected, " +
                               std::to_string(absorption_->skipped_non_finite()) +
                               " gauge readings skipped (not finite)";
      logger("session")->info("session {}: {}", id_, text);
      if (record_) record_->add_event(t_next_, text);
    }
    if (two_way_) {
      const TwoWayCoupling::Stats& st = two_way_->stats();
      const std::string text = fmt::format(
          "two-way: {} FNPF steps blended, {} skipped (no usable SPH sample); largest change "
          "{:.4g} m; lag of the SPH sample mean {:.4g} s, largest {:.4g} s",
          st.blends, st.skipped, st.largest_change, st.mean_lag(), st.lag_max);
      logger("session")->info("session {}: {}", id_, text);
      if (record_) record_->add_event(t_next_, text);
    }
  } catch (const std::exception& e) {
    logger("record")->error("session {}: could not write its last checks: {}", id_, e.what());
  }
}

}  // namespace wavebroker::server
