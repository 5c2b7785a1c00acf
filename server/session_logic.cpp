// SessionLogic: hello, steps, bye, errors and the end of a session (PROTOCOL.md §8).
#include "server/session_logic.hpp"

#include <cmath>
#include <string>

#include "common/format.hpp"
#include "common/input_error.hpp"
#include "common/log.hpp"
#include "protocol/rules.hpp"
#include "server/accuracy_monitor.hpp"
#include "server/active_absorption.hpp"
#include "server/boundary_sampler.hpp"
#include "server/control_secret.hpp"
#include "server/recorder.hpp"
#include "server/two_way_coupling.hpp"
#include "wave_sources/source_factory.hpp"
#include "wave_sources/validity.hpp"

namespace wavebroker::server {
namespace {

using protocol::ErrorCode;
using protocol::MessageType;
using protocol::ProtocolError;

// A source that produces NaN or infinity is the broker's failure (internal), not the client's.
void require_finite_source(const protocol::BoundaryValues& v) {
  bool finite = std::isfinite(v.eta_in);
  for (const auto* values : {&v.u_in, &v.u_out, &v.eta_target}) {
    for (double x : *values) finite = finite && std::isfinite(x);
  }
  if (!finite) {
    throw std::runtime_error("the wave source produced a non-finite value at t = " + number_text(v.t) + " s");
  }
}

}  // namespace

waves::WaveSourcePtr make_session_source(const nlohmann::json& spec, const protocol::Scene& scene,
                                         const std::string& path, const waves::SourcePolicy& policy) {
  if (spec.is_object() && spec.contains("depth")) {
    throw InputError(path + ".depth: not allowed: the source's depth is hello.scene.depth");
  }
  return waves::make_source(spec, scene.depth, scene.g, path, policy);
}

nlohmann::json described_with_advice(const waves::WaveSource& source, std::uint64_t id) {
  nlohmann::json d = source.describe();
  const auto warnings = waves::validity_warnings(d);
  for (const auto& w : warnings) logger("session")->warn("session {}: source: {}", id, w);
  if (!warnings.empty()) d["warnings"] = warnings;
  const std::size_t size = d.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace).size();
  if (size > protocol::kMaxDescription) {
    throw InputError("the source's description has " + std::to_string(size) + " bytes, more than the " +
                     std::to_string(protocol::kMaxDescription) + " a welcome may carry");
  }
  return d;
}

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
    const std::string text = user_message(e, std::string("serving a ") + protocol::message_name(header.type));
    logger("session")->error("session {}: internal error: {}", id_, text);
    return fail(ErrorCode::internal, "broker internal error: " + text);
  }
}

Outcome SessionLogic::complete(const Finish& finish) {
  try {
    return finish();
  } catch (const ProtocolError& e) {
    return fail(e.code(), e.what());
  } catch (const InputError& e) {
    return fail(ErrorCode::bad_payload, e.what());
  } catch (const std::exception& e) {
    const std::string text = user_message(e, "finishing a request");
    logger("session")->error("session {}: internal error: {}", id_, text);
    return fail(ErrorCode::internal, "broker internal error: " + text);
  }
}

Outcome SessionLogic::handle(const protocol::FrameHeader& header, protocol::ByteSpan payload) {
  if (state_ == State::awaiting_hello && header.type == MessageType::step_request) {
    return fail(ErrorCode::bad_state, "step_request before hello: a session starts with a hello");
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
    case MessageType::error: return on_client_error(payload);
  }
  return fail(ErrorCode::unknown_type, "unhandled message type");
}

Outcome SessionLogic::on_client_error(protocol::ByteSpan payload) {
  // Answered with nothing, readable or not (PROTOCOL.md §5.5): the client closes after it.
  try {
    const auto e = protocol::decode_error(payload);
    logger("session")->warn("session {}: client reported error {}: {}", id_,
                            protocol::error_name(e.code), excerpt(e.message, 256));
  } catch (const ProtocolError& e) {
    logger("session")->warn("session {}: client sent an unreadable error frame: {}", id_, e.what());
  }
  finish("client sent an error");
  return {{}, After::close};
}

Outcome SessionLogic::run_or_defer(Work work) {
  if (!config_.defer_work) return work()();
  return {{}, After::keep_open, std::move(work)};
}

Outcome SessionLogic::on_hello(protocol::ByteSpan payload) {
  hello_ = protocol::decode_hello(payload);
  protocol::validate_scene(hello_.scene);
  if (config_.claim_slot && !config_.claim_slot(Slot::session)) {
    return fail(ErrorCode::busy, "the broker serves as many sessions as its --max-sessions allows; "
                                 "try again later");
  }
  slot_ = Slot::session;
  token_ = new_control_secret().substr(0, 32);
  if (hello_.scene.two_way) {
    two_way_ = std::make_unique<TwoWayCoupling>(*hello_.scene.two_way, hello_.scene.two_way_x);
  }
  if (hello_.resume) return resume_hello();
  // Built and brought to t_start on a worker (a stream-function solve, a replay's read and an
  // FNPF catch-up take long); nothing else touches this session until hello_ready.
  const bool given = !hello_.source.is_null();
  Work work = [this, spec = given ? hello_.source : config_.default_source,
               where = std::string(given ? "hello.source" : "the broker's default source")]() -> Finish {
    std::string error;
    ErrorCode code = ErrorCode::bad_source;
    try {
      waves::WaveSourcePtr source = make_session_source(spec, hello_.scene, where, config_.policy);
      if (two_way_ && !attach_two_way(*source)) {
        code = ErrorCode::bad_scene;
        error = "hello.scene.two_way: two-way coupling blends the SPH surface into the bundled FNPF "
                "model, so it needs the \"fnpf\" source, not " +
                source->describe().value("kind", std::string("?"));
      } else {
        source->advance_to(hello_.scene.t_start);
        auto box = std::make_shared<waves::WaveSourcePtr>(std::move(source));
        return [this, box] { return hello_ready(std::move(*box)); };
      }
    } catch (const InputError& e) {
      error = e.what();
    } catch (const std::exception& e) {
      code = ErrorCode::internal;
      error = "broker internal error: " + user_message(e, "building the source");
    }
    return [this, code, error] { return state_ == State::closed ? Outcome{} : fail(code, error); };
  };
  return run_or_defer(std::move(work));
}

Outcome SessionLogic::hello_ready(waves::WaveSourcePtr source) {
  if (state_ == State::closed) return {};
  source_ = std::move(source);
  t_next_ = hello_.scene.t_start;
  dt_last_ = hello_.scene.dt_coupling;
  protocol::Welcome w;
  try {
    w = welcome();
  } catch (const InputError& e) {
    return fail(ErrorCode::bad_source, e.what());
  }
  if (config_.recorder) record_ = &config_.recorder->open_session(id_, hello_, w.source, token_);
  eta_target_now_ = w.initial.eta_target;
  start_services();
  open_service_records();
  state_ = State::ready;
  const protocol::Scene& s = hello_.scene;
  logger("session")->info("session {}: hello from {}: d = {} m, dp = {} m, dt_c = {} s, {} inlet / "
                          "{} outlet levels, {} gauges, {} two-way samples; source {}",
                          id_, excerpt(hello_.client_name), s.depth, s.dp, s.dt_coupling,
                          s.inlet.z.size(), s.outlet.z.size(), s.gauge_x.size(), s.two_way_x.size(),
                          w.source.dump());
  return {{protocol::frame(w)}, After::keep_open};
}

protocol::Welcome SessionLogic::welcome() {
  protocol::Welcome w;
  w.session_id = id_;
  w.protocol_version = protocol::kProtocolVersion;
  w.broker = config_.broker_name;
  w.source = described_with_advice(*source_, id_);
  w.period = source_->period();
  w.resume_token = token_;
  bool clamped = false;
  w.initial = sample_boundaries(*source_, hello_.scene, t_next_, clamped);
  require_finite_source(w.initial);
  return w;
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
  return {{protocol::frame(serve_step(req))}, After::keep_open};
}

protocol::StepReply SessionLogic::serve_step(const protocol::StepRequest& req) {
  protocol::check_step(req, {next_step_, t_next_, dt_last_, two_way_ != nullptr},
                       hello_.scene);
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

  if (record_ && !config_.recorder->charge(id_, record_->row_bytes())) stop_recording();
  if (record_) {
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
    record_->add_step(req, reply, wall, correction.du_in, correction.du_out);
  }
  ++next_step_;
  t_next_ = t_end;
  dt_last_ = req.dt;
  return reply;
}

Outcome SessionLogic::on_bye(protocol::ByteSpan payload) {
  const protocol::Bye bye = protocol::decode_bye(payload);
  logger("session")->info("session {}: bye from client after {} steps (t = {} s){}", id_,
                          next_step_, t_next_, bye.reason.empty() ? "" : ": " + excerpt(bye.reason));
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
  return fail(ErrorCode::timeout,
              state_ == State::awaiting_hello
                  ? "no hello within " + number_text(seconds) + " s of connecting"
                  : "no frame from the client for " + number_text(seconds) + " s (waiting for a step)");
}

Outcome SessionLogic::on_shutdown() {
  if (state_ == State::closed) return {};
  if (record_) record_->add_event(t_next_, "broker shutdown");
  finish("broker shutdown");
  return {{protocol::frame(protocol::Bye{"shutdown"})}, After::close};
}

void SessionLogic::stop_recording() {
  const std::string text = "record budget spent (the broker's --session-record-max-bytes or "
                           "--record-max-bytes): steps from " + std::to_string(next_step_) +
                           " on are served but not recorded";
  logger("record")->warn("session {}: {}", id_, text);
  try {
    record_->add_event(t_next_, text);
    config_.recorder->close_session(id_);
  } catch (const std::exception& e) {
    logger("record")->error("session {}: could not close its record: {}", id_, e.what());
  }
  record_ = nullptr;
}

void SessionLogic::finish(const std::string& why) {
  if (state_ == State::closed) return;
  state_ = State::closed;
  finish_services();
  close_record(why);
}

void SessionLogic::close_record(const std::string& why) {
  if (!record_) return;
  record_ = nullptr;
  try {
    config_.recorder->open_record(id_).add_event(t_next_, "session closed: " + why);
    config_.recorder->close_session(id_);
  } catch (const std::exception& e) {
    logger("record")->error("session {}: could not write its last records: {}", id_, e.what());
  }
}

}  // namespace wavebroker::server
