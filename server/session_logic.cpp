#include "server/session_logic.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include "common/input_error.hpp"
#include "common/json_fields.hpp"
#include "common/log.hpp"
#include "server/accuracy_monitor.hpp"
#include "server/wave_arrival.hpp"
#include "server/active_absorption.hpp"
#include "server/boundary_sampler.hpp"
#include "server/recorder.hpp"
#include "server/two_way_coupling.hpp"
#include "wave_sources/fnpf/fnpf_source.hpp"
#include "wave_sources/source_factory.hpp"
#include "wave_sources/validity.hpp"

namespace wavebroker::server {
namespace {

using protocol::ErrorCode;
using protocol::MessageType;
using protocol::ProtocolError;

std::string str(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

// |a - b| <= 1e-9 max(1, |a|): times accumulate round-off over many steps (PROTOCOL.md).
bool same_time(double a, double b) {
  return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(a));
}

// A source that produces NaN or infinity is the broker's failure (internal), not the client's.
void require_finite_source(const protocol::BoundaryValues& v) {
  bool finite = std::isfinite(v.eta_in);
  for (const auto* values : {&v.u_in, &v.u_out, &v.eta_target}) {
    for (double x : *values) finite = finite && std::isfinite(x);
  }
  if (!finite) {
    throw std::runtime_error("the wave source produced a non-finite value at t = " + str(v.t) + " s");
  }
}

// The source's description plus the validity advice for it, each piece of advice logged.
nlohmann::json described_with_advice(const waves::WaveSource& source, std::uint64_t id) {
  nlohmann::json d = source.describe();
  const auto warnings = waves::validity_warnings(d);
  for (const auto& w : warnings) logger("session")->warn("session {}: source: {}", id, w);
  if (!warnings.empty()) d["warnings"] = warnings;
  return d;
}

// With absorption a NaN gauge reading means "no water at the gauge" and is let through (the
// correction skips it); infinity is never a reading.
void require_no_infinity(const std::vector<double>& values, const char* what) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (std::isinf(values[i])) {
      throw ProtocolError(protocol::ErrorCode::non_finite,
                          std::string(what) + "[" + std::to_string(i) + "] is " + str(values[i]) +
                              " (NaN marks a missing reading; infinity is not allowed)");
    }
  }
}

}  // namespace

SessionLogic::SessionLogic(std::uint64_t session_id, SessionConfig config)
    : id_(session_id), config_(std::move(config)), started_(std::chrono::steady_clock::now()) {}

SessionLogic::~SessionLogic() { finish("session destroyed"); }

Outcome SessionLogic::on_frame(const protocol::FrameHeader& header, protocol::ByteSpan payload) {
  if (state_ == State::closed) return {};
  try {
    return handle(header, payload);
  } catch (const ProtocolError& e) {
    return fail(e.code(), e.what());
  } catch (const InputError& e) {
    return fail(ErrorCode::bad_payload, e.what());
  } catch (const std::exception& e) {
    logger("session")->error("session {}: internal error: {}", id_, e.what());
    return fail(ErrorCode::internal, std::string("broker internal error: ") + e.what());
  }
}

Outcome SessionLogic::handle(const protocol::FrameHeader& header, protocol::ByteSpan payload) {
  const bool hello = header.type == MessageType::hello;
  if (state_ == State::awaiting_hello && !hello && header.type != MessageType::bye &&
      header.type != MessageType::control) {
    return fail(ErrorCode::bad_state, std::string(protocol::message_name(header.type)) +
                                          " before hello: a session starts with a hello");
  }
  switch (header.type) {
    case MessageType::hello:
      if (state_ != State::awaiting_hello) return fail(ErrorCode::bad_state, "second hello in one session");
      return on_hello(payload);
    case MessageType::step_request: return on_step(payload);
    case MessageType::control: return on_control(payload);
    case MessageType::bye: return on_bye(payload);
    case MessageType::welcome:
    case MessageType::step_reply:
    case MessageType::control_reply:
      return fail(ErrorCode::bad_state, std::string(protocol::message_name(header.type)) +
                                            " is sent by the broker, not to it");
    case MessageType::error: {
      const auto e = protocol::decode_error(payload);
      logger("session")->warn("session {}: client reported error {}: {}", id_,
                              protocol::error_name(e.code), e.message);
      finish("client sent an error");
      return {{}, After::close};
    }
  }
  return fail(ErrorCode::unknown_type, "unhandled message type");
}

Outcome SessionLogic::on_hello(protocol::ByteSpan payload) {
  hello_ = protocol::decode_hello(payload);
  if (hello_.protocol_version != protocol::kProtocolVersion) {
    return fail(ErrorCode::unsupported_version,
                "hello.protocol_version " + std::to_string(hello_.protocol_version) +
                    " not supported (this broker speaks version " +
                    std::to_string(protocol::kProtocolVersion) + ")");
  }
  protocol::validate_scene(hello_.scene);
  const nlohmann::json& spec = hello_.source.is_null() ? config_.default_source : hello_.source;
  try {
    source_ = waves::make_source(spec, hello_.scene.depth, hello_.scene.g,
                                 hello_.source.is_null() ? "default source" : "hello.source");
  } catch (const InputError& e) {
    return fail(ErrorCode::bad_source, e.what());
  }
  if (hello_.scene.two_way) {
    two_way_ = std::make_unique<TwoWayCoupling>(*hello_.scene.two_way, hello_.scene.two_way_x);
    if (!attach_two_way(*source_)) {
      return fail(ErrorCode::bad_scene,
                  "hello.scene.two_way: two-way coupling blends the SPH surface into the bundled "
                  "FNPF model, so it needs the \"fnpf\" source, not " + source_->describe().value("kind", std::string("?")));
    }
  }
  t_next_ = hello_.scene.t_start;
  source_->advance_to(t_next_);
  bool clamped = false;
  protocol::Welcome w;
  w.session_id = id_;
  w.protocol_version = protocol::kProtocolVersion;
  w.broker = config_.broker_name;
  w.source = described_with_advice(*source_, id_);
  w.initial = sample_boundaries(*source_, hello_.scene, t_next_, clamped);
  require_finite_source(w.initial);
  if (config_.recorder) record_ = &config_.recorder->open_session(id_, hello_, w.source);
  eta_target_now_ = w.initial.eta_target;
  start_absorption_and_checks(w.source);
  state_ = State::ready;
  logger("session")->info("session {}: hello from \"{}\": d = {} m, dp = {} m, dt_c = {} s, "
                          "{} inlet / {} outlet levels, {} gauges, {} two-way samples; source {}",
                          id_, hello_.client_name, hello_.scene.depth, hello_.scene.dp,
                          hello_.scene.dt_coupling, hello_.scene.inlet.z.size(),
                          hello_.scene.outlet.z.size(), hello_.scene.gauge_x.size(),
                          hello_.scene.two_way_x.size(), w.source.dump());
  return {{protocol::frame(w)}, After::keep_open};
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

void SessionLogic::start_absorption_and_checks(const nlohmann::json& source_description) {
  const protocol::Scene& s = hello_.scene;
  if (s.absorption) {
    absorption_ = std::make_unique<ActiveAbsorption>(s.g, s.depth, s.outlet.x >= s.inlet.x ? +1 : -1);
    if (record_) record_->open_absorption(absorption_->gain());
    logger("session")->info("session {}: active absorption (eqs. 15-16) at WG_in and WG_out, "
                            "G = sqrt(g/d) = {:.4g} 1/s, from the end of the source's ramp",
                            id_, absorption_->gain());
  }
  if (!s.gauge_x.empty()) {
    double window = config_.check_window;
    if (!(window > 0.0)) {
      const double period = source_period(source_description);
      window = period > 0.0 ? period : 1.0;
    }
    checks_ = std::make_unique<AccuracyMonitor>(s.gauge_x.size(), window,
                                                config_.check_h_over_dp * s.dp);
    const std::vector<double> from = check_start_times(*source_, source_description, s, window);
    for (std::size_t i = 0; i < from.size(); ++i) checks_->set_start(i, from[i]);
    logger("session")->info("session {}: accuracy checks every {:.4g} s, each gauge from the "
                            "wave's arrival: t = {} s (ramp, group velocity, one window)",
                            id_, window, nlohmann::json(from).dump());
    if (record_) record_->open_checks(window, checks_->h());
  }
}

void SessionLogic::report_checks() {
  const CheckWindow& w = checks_->last();
  if (record_) record_->add_check(w);
  const auto warnings = check_warnings(w);
  if (warnings.empty()) {
    logger("checks")->info("session {}: {}", id_, check_summary(w));
    return;
  }
  std::string text;
  for (const auto& x : warnings) text += (text.empty() ? "" : "; ") + x;
  logger("checks")->warn("session {}: {} -- {}", id_, text, check_summary(w));
}

void SessionLogic::advance_source(double t) {
  source_->advance_to(t);
  if (fade_ && fade_->finished(t)) {
    source_ = fade_->release();
    fade_ = nullptr;
    if (record_) record_->add_event(t, "cross-fade finished: " + source_->describe().dump());
    logger("session")->info("session {}: cross-fade finished at t = {} s", id_, t);
  }
}

Outcome SessionLogic::on_step(protocol::ByteSpan payload) {
  const protocol::StepRequest req = protocol::decode_step_request(payload);
  if (req.step != next_step_) {
    return fail(ErrorCode::step_out_of_order, "step_request.step = " + std::to_string(req.step) +
                                                  ", expected " + std::to_string(next_step_));
  }
  if (!std::isfinite(req.t) || !std::isfinite(req.dt)) {
    return fail(ErrorCode::non_finite, "step_request " + std::to_string(req.step) +
                                           ": t or dt is not finite");
  }
  if (!(req.dt > 0.0)) {
    return fail(ErrorCode::step_out_of_order, "step_request " + std::to_string(req.step) +
                                                  ": dt = " + str(req.dt) + " s must be positive");
  }
  if (!same_time(req.t, t_next_)) {
    return fail(ErrorCode::step_out_of_order, "step_request " + std::to_string(req.step) +
                                                  ": t = " + str(req.t) + " s, expected " +
                                                  str(t_next_) + " s (previous t + dt)");
  }
  if (req.eta_gauge.size() != hello_.scene.gauge_x.size() ||
      req.eta_two_way.size() != hello_.scene.two_way_x.size()) {
    return fail(ErrorCode::wrong_length,
                "step_request " + std::to_string(req.step) + ": " +
                    std::to_string(req.eta_gauge.size()) + " gauge and " +
                    std::to_string(req.eta_two_way.size()) + " two-way values, hello declared " +
                    std::to_string(hello_.scene.gauge_x.size()) + " and " +
                    std::to_string(hello_.scene.two_way_x.size()));
  }
  if (absorption_) {
    require_no_infinity(req.eta_gauge, "step_request.eta_gauge");
  } else {
    protocol::require_finite(req.eta_gauge, "step_request.eta_gauge");
  }
  if (two_way_) {
    require_no_infinity(req.eta_two_way, "step_request.eta_two_way");  // NaN: no water there
  } else {
    protocol::require_finite(req.eta_two_way, "step_request.eta_two_way");
  }

  const double t_end = req.t + req.dt;
  if (two_way_) two_way_->sample(req.t, req.eta_two_way);
  advance_source(t_end);
  bool clamped = false;
  protocol::StepReply reply;
  reply.step = req.step;
  reply.values = sample_boundaries(*source_, hello_.scene, t_end, clamped);
  if (source_->ramping(t_end)) reply.flags |= protocol::step_flag_ramp;
  if (fade_) reply.flags |= protocol::step_flag_crossfade;
  if (clamped) reply.flags |= protocol::step_flag_clamped;
  require_finite_source(reply.values);

  // eta_gauge is measured at t, eta_target_now_ is the source at t: the error of eqs. 15-16 is
  // taken at one instant and corrects u(t + dt), one coupling step later.
  ActiveAbsorption::Correction correction;
  if (absorption_) {
    correction = absorption_->correct(req.eta_gauge, eta_target_now_,
                                      (reply.flags & protocol::step_flag_ramp) != 0,
                                      reply.values.u_in, reply.values.u_out);
    if (correction.applied) reply.flags |= protocol::step_flag_absorption;
  }
  if (checks_ && checks_->add(req.t, req.eta_gauge, eta_target_now_)) report_checks();
  eta_target_now_.assign(reply.values.eta_target.begin(), reply.values.eta_target.end());

  if (record_) {
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
    record_->add_step(req, reply, wall, correction.du_in, correction.du_out);
  }
  ++next_step_;
  t_next_ = t_end;
  return {{protocol::frame(reply)}, After::keep_open};
}

Outcome SessionLogic::on_control(protocol::ByteSpan payload) {
  const protocol::Control c = protocol::decode_control(payload);
  const std::string command = c.body.at("command").get<std::string>();
  if (command == "shutdown") {
    logger("session")->warn("session {}: {} asked the broker to shut down", id_,
                          ready() ? "client \"" + hello_.client_name + "\"" : std::string("a control connection"));
    if (record_) record_->add_event(t_next_, "shutdown requested by the client");
    finish("client asked for shutdown");
    // This session's bye goes out now, after its control_reply; the others get theirs from the
    // broker's shutdown.
    const protocol::ControlReply reply{{{"command", "shutdown"}, {"ok", true}}};
    return {{protocol::frame(reply), protocol::frame(protocol::Bye{"shutdown"})},
            After::shutdown_broker};
  }
  const bool for_other = c.body.contains("session") &&
                         !(c.body["session"].is_number_unsigned() && c.body["session"] == id_ && ready());
  nlohmann::json reply;
  if (for_other || (!ready() && command == "status")) {
    reply = config_.broker_control
                ? config_.broker_control(c.body)
                : nlohmann::json{{"command", command}, {"ok", false}, {"error", "no broker to ask"}};
  } else {
    reply = local_control(c.body);
  }
  return {{protocol::frame(protocol::ControlReply{reply})}};
}

nlohmann::json SessionLogic::local_control(const nlohmann::json& body) {
  const std::string command = body.value("command", "");
  if (!ready()) {
    return {{"command", command}, {"ok", false},
            {"error", "session " + std::to_string(id_) + " has not said hello: send hello first, "
                      "or name a running session with \"session\""}};
  }
  if (command == "status") return status();
  if (command == "swap_source") return swap_source(body);
  return {{"command", command}, {"ok", false}, {"error", "not a per-session command"}};
}

nlohmann::json SessionLogic::summary() const {
  return {{"session_id", id_},
          {"client_name", hello_.client_name},
          {"ready", ready()},
          {"step", next_step_},
          {"t", t_next_},
          {"source", source_ ? source_->describe().value("kind", "?") : "none"}};
}

nlohmann::json SessionLogic::status() const {
  nlohmann::json reply = {{"command", "status"},
                          {"ok", true},
                          {"session_id", id_},
                          {"step", next_step_},
                          {"t", t_next_},
                          {"source", source_->describe()},
                          {"sessions", config_.live_sessions ? config_.live_sessions() : 1}};
  if (absorption_) {
    reply["absorption"] = {{"gain_per_s", absorption_->gain()},
                           {"corrected_steps", absorption_->corrected_steps()},
                           {"skipped_non_finite", absorption_->skipped_non_finite()}};
  }
  if (two_way_) {
    reply["two_way"] = {{"blends", two_way_->stats().blends},
                        {"skipped", two_way_->stats().skipped},
                        {"largest_change", two_way_->stats().largest_change},
                        {"mean_lag", two_way_->stats().mean_lag()}};
  }
  return reply;
}

nlohmann::json SessionLogic::swap_source(const nlohmann::json& body) {
  nlohmann::json reply = {{"command", "swap_source"}};
  try {
    JsonFields f(body, "control");
    f.only({"command", "source", "fade_time", "session"});
    auto next = waves::make_source(f.object("source"), hello_.scene.depth, hello_.scene.g,
                                   "control.source");
    // Default: one period of the new source (of the old one if the new has none).
    const nlohmann::json d_new = next->describe(), d_old = source_->describe();
    const double period = d_new.contains("T")   ? d_new["T"].get<double>()
                          : d_old.contains("T") ? d_old["T"].get<double>()
                                                : config_.default_fade_time;
    const double fade_time = f.number_or("fade_time", period);
    if (!(fade_time >= 0.0)) f.fail("fade_time", "must not be negative");
    if (two_way_ && !attach_two_way(*next)) {
      logger("session")->warn("session {}: the new source is not the fnpf model: two-way coupling "
                              "stops when the cross-fade ends", id_);
    }
    next->advance_to(t_next_);
    const nlohmann::json advice = described_with_advice(*next, id_);
    // A swap during a fade fades from the current blend (the running CrossFade), so the served
    // field stays continuous; the inner fade is dropped when the outer one finishes. Each level
    // of nesting doubles the cost of a step, so at most three fades run at once.
    if (fade_ && fade_->nesting() >= 3) {
      f.fail("source", "three swaps are already fading; wait until t = " +
                           std::to_string(fade_->describe()["t0"].get<double>() +
                                          fade_->describe()["fade_time"].get<double>()) + " s");
    }
    auto fade = std::make_unique<waves::CrossFade>(std::move(source_), std::move(next), t_next_,
                                                   fade_time);
    fade_ = fade.get();
    source_ = std::move(fade);
    reply["ok"] = true;
    reply["t_from"] = t_next_;
    reply["t_to"] = t_next_ + fade_time;
    reply["source"] = source_->describe();
    reply["warnings"] = advice.value("warnings", nlohmann::json::array());
    if (record_) record_->add_event(t_next_, "swap_source: " + body.dump());
    logger("session")->info("session {}: swapping source over {} s from t = {} s", id_, fade_time,
                            t_next_);
  } catch (const InputError& e) {
    reply["ok"] = false;
    reply["error"] = e.what();
    logger("session")->warn("session {}: swap_source rejected: {}", id_, e.what());
  } catch (const std::exception& e) {  // the new source failed while reaching t (e.g. a model
    reply["ok"] = false;               // that went unstable): the old one keeps serving
    reply["error"] = std::string("control.source: the new source failed to reach t = ") +
                     std::to_string(t_next_) + " s: " + e.what();
    logger("session")->warn("session {}: swap_source rejected: {}", id_, e.what());
  }
  return reply;
}

Outcome SessionLogic::on_bye(protocol::ByteSpan payload) {
  const protocol::Bye bye = protocol::decode_bye(payload);
  logger("session")->info("session {}: bye from client after {} steps (t = {} s){}", id_,
                          next_step_, t_next_, bye.reason.empty() ? "" : ": " + bye.reason);
  finish("client said bye");
  return {{protocol::frame(protocol::Bye{"bye"})}, After::close};
}

Outcome SessionLogic::fail(ErrorCode code, const std::string& message) {
  logger("session")->warn("session {}: {} ({}); closing it", id_, message,
                          protocol::error_name(code));
  if (record_) record_->add_event(t_next_, std::string("error ") +
                                               std::string(protocol::error_name(code)) + ": " +
                                               message);
  finish("protocol error");
  return {{protocol::frame(protocol::ErrorMessage{code, message})}, After::close};
}

Outcome SessionLogic::on_protocol_error(const ProtocolError& error) {
  if (state_ == State::closed) return {};
  return fail(error.code(), error.what());
}

Outcome SessionLogic::on_timeout(double seconds) {
  if (state_ == State::closed) return {};
  return fail(ErrorCode::timeout, "no frame from the client for " + str(seconds) + " s " +
                                      (state_ == State::awaiting_hello ? "(waiting for hello)"
                                                                       : "(waiting for a step)"));
}

Outcome SessionLogic::on_shutdown() {
  if (state_ == State::closed) return {};
  if (record_) record_->add_event(t_next_, "broker shutdown");
  finish("broker shutdown");
  return {{protocol::frame(protocol::Bye{"shutdown"})}, After::close};
}

void SessionLogic::finish(const std::string& why) {
  if (state_ == State::closed) return;
  state_ = State::closed;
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
      char buf[256];
      std::snprintf(buf, sizeof buf,
                    "two-way: %llu FNPF steps blended, %llu skipped (no usable SPH sample); "
                    "largest change %.4g m; lag of the SPH sample mean %.4g s, largest %.4g s",
                    static_cast<unsigned long long>(st.blends),
                    static_cast<unsigned long long>(st.skipped), st.largest_change, st.mean_lag(),
                    st.lag_max);
      logger("session")->info("session {}: {}", id_, buf);
      if (record_) record_->add_event(t_next_, buf);
    }
  } catch (const std::exception& e) {
    logger("record")->error("session {}: could not write its last checks: {}", id_, e.what());
  }
  if (record_) {
    record_ = nullptr;
    try {
      config_.recorder->open_record(id_).add_event(t_next_, "session closed: " + why);
      config_.recorder->close_session(id_);
    } catch (const std::exception& e) {
      logger("record")->error("session {}: could not write its last records: {}", id_, e.what());
    }
  }
}

}  // namespace wavebroker::server
