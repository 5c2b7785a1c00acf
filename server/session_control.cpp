// SessionLogic: the control commands (PROTOCOL.md §5.3 and §8, "Control"): status, swap_source
// and shutdown, for the sender's own session or, through the broker, for another one. What acts
// beyond the sender's own session needs the broker's secret (§8.1, "Authentication").
#include <string>

#include "common/format.hpp"
#include "common/input_error.hpp"
#include "common/json_fields.hpp"
#include "common/log.hpp"
#include "protocol/rules.hpp"
#include "server/active_absorption.hpp"
#include "server/control_secret.hpp"
#include "server/recorder.hpp"
#include "server/session_logic.hpp"
#include "server/two_way_coupling.hpp"

namespace wavebroker::server {
namespace {

nlohmann::json refused(const std::string& command, const std::string& why) {
  return {{"command", command}, {"ok", false}, {"error", why}};
}

}  // namespace

bool SessionLogic::authorized(const nlohmann::json& body) const {
  return body.contains("auth") && same_secret(body["auth"].get<std::string>(), config_.control_secret);
}

Outcome SessionLogic::on_control(protocol::ByteSpan payload) {
  const protocol::Control c = protocol::decode_control(payload);  // keys and types checked
  const std::string command = c.body.at("command").get<std::string>();
  if (slot_ == Slot::pending) {  // a connection that controls before (or without) hello
    if (config_.claim_slot && !config_.claim_slot(Slot::control)) {
      return fail(protocol::ErrorCode::busy, "the broker holds as many control connections as its "
                                   "--max-control allows; try again later");
    }
    slot_ = Slot::control;
  }
  // Only the sender's own session, once it said hello, is open to it without the secret.
  const bool own = ready() && (!c.body.contains("session") || c.body["session"] == id_);
  const bool needs_secret = command == "shutdown" || (!own && (c.body.contains("session") || command == "status"));
  if (needs_secret && !authorized(c.body)) {
    return fail(protocol::ErrorCode::unauthorized,
                "control " + excerpt(command) + (c.body.contains("auth") ? " with a wrong \"auth\"" : " without \"auth\"") +
                    ": shutdown, another session's status or swap and the list of sessions need the "
                    "broker's control secret (wavebroker ctl reads it from the file the broker "
                    "printed at start)");
  }
  if (command == "shutdown") {
    logger("session")->warn("session {}: {} asked the broker to shut down", id_,
                            ready() ? "client " + excerpt(hello_.client_name) : std::string("a control connection"));
    if (record_) record_->add_event(t_next_, "shutdown requested by the client");
    finish("client asked for shutdown");
    // This session's bye goes out now, after its control_reply; the others get theirs from the
    // broker's shutdown.
    const protocol::ControlReply reply{{{"command", "shutdown"}, {"ok", true}}};
    return {{protocol::frame(reply), protocol::frame(protocol::Bye{"shutdown"})},
            After::shutdown_broker};
  }
  ControlJob job;
  if (!own && (c.body.contains("session") || command == "status")) {
    job = config_.broker_control ? config_.broker_control(c.body)
                                 : ControlJob{refused(command, "no broker to ask"), {}};
  } else {
    job = local_control(c.body);
  }
  if (!job.work) return {{protocol::frame(protocol::ControlReply{job.reply})}};
  return run_or_defer([work = std::move(job.work)]() -> Finish {
    auto make_reply = work();
    return [make_reply] { return Outcome{{protocol::frame(protocol::ControlReply{make_reply()})}}; };
  });
}

ControlJob SessionLogic::local_control(const nlohmann::json& body) {
  const std::string command = body.value("command", "");
  if (!ready()) {
    return {refused(command, "session " + std::to_string(id_) + " has not said hello: send hello "
                             "first, or name a running session with \"session\""), {}};
  }
  if (command == "status") return {status(), {}};
  if (command == "swap_source") return swap_source(body);
  return {refused(command, "not a per-session command"), {}};
}

nlohmann::json SessionLogic::summary() const {
  // Before its hello is answered a worker may be building this session: nothing else is read.
  if (!ready()) return {{"session_id", id_}, {"client_name", hello_.client_name}, {"ready", false}};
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
                          {"open_sessions", config_.live_sessions ? config_.live_sessions() : 1}};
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

// The new source is built and brought to the session's time on a worker; finish_swap, on the
// I/O thread, takes it the rest of the way (the session may have stepped on meanwhile when the
// swap came from another connection) and starts the fade.
ControlJob SessionLogic::swap_source(const nlohmann::json& body) {
  const std::uint64_t id = id_;
  return {{}, [this, body, id, spec = body.at("source"), scene = hello_.scene, t = t_next_,
               policy = config_.policy]() -> std::function<nlohmann::json()> {
            try {
              waves::WaveSourcePtr next = make_session_source(spec, scene, "control.source", policy);
              next->advance_to(t);
              auto box = std::make_shared<waves::WaveSourcePtr>(std::move(next));
              return [this, box, body] { return finish_swap(std::move(*box), body); };
            } catch (const InputError& e) {
              const std::string error = e.what();
              logger("session")->warn("session {}: swap_source rejected: {}", id, error);
              return [error] { return refused("swap_source", error); };
            } catch (const std::exception& e) {  // the new source failed while reaching t (a
              const std::string error =           // model that went unstable): the old one serves on
                  "control.source: the new source failed to reach t = " + number_text(t) +
                  " s: " + user_message(e, "building the new source");
              logger("session")->warn("session {}: swap_source rejected: {}", id, error);
              return [error] { return refused("swap_source", error); };
            }
          }};
}

nlohmann::json SessionLogic::finish_swap(waves::WaveSourcePtr next, const nlohmann::json& body) {
  nlohmann::json reply = {{"command", "swap_source"}};
  if (!ready() && !replaying_) {
    return refused("swap_source", "session " + std::to_string(id_) + " closed meanwhile");
  }
  try {
    const JsonFields f(body, "control");
    // Default: one period of the new source (of the old one if the new has none).
    const double fade_time =
        f.number_or("fade_time", next->period().value_or(source_->period().value_or(config_.default_fade_time)));
    if (!protocol::kFadeTime.holds(fade_time)) {
      f.fail("fade_time", number_text(fade_time) + " s lies outside [" +
                              number_text(protocol::kFadeTime.lo) + ", " + number_text(protocol::kFadeTime.hi) + "] s");
    }
    // Each level of nesting doubles the cost of a step, so at most three fades run at once.
    if (fade_ && fade_->nesting() >= 3) {
      f.fail("source", "three swaps are already fading; wait until t = " +
                           number_text(fade_->describe()["t0"].get<double>() +
                                    fade_->describe()["fade_time"].get<double>()) + " s");
    }
    if (two_way_ && !attach_two_way(*next)) {
      logger("session")->warn("session {}: the new source is not the fnpf model: two-way coupling "
                              "stops when the cross-fade ends", id_);
    }
    next->advance_to(t_next_);  // the steps the session went on meanwhile (none for its own swap)
    const nlohmann::json advice = described_with_advice(*next, id_);
    start_fade(std::move(next), fade_time);
    reply["ok"] = true;
    reply["t_from"] = t_next_;
    reply["t_to"] = t_next_ + fade_time;
    reply["source"] = source_->describe();
    reply["warnings"] = advice.value("warnings", nlohmann::json::array());
    if (record_) {
      record_->add_swap(next_step_, t_next_, body);
      try {
        config_.recorder->flush();  // on disk before the reply: --resume serves it again
      } catch (const std::exception& e) {
        logger("record")->error("session {}: flushing the swap to the record failed: {}", id_, e.what());
      }
    }
    logger("session")->info("session {}: swapping source over {} s from t = {} s", id_, fade_time,
                            t_next_);
  } catch (const InputError& e) {
    reply["ok"] = false;
    reply["error"] = e.what();
    logger("session")->warn("session {}: swap_source rejected: {}", id_, e.what());
  } catch (const std::exception& e) {  // the new source failed while reaching t (e.g. a model
    reply["ok"] = false;               // that went unstable): the old one keeps serving
    reply["error"] = "control.source: the new source failed to reach t = " + number_text(t_next_) +
                     " s: " + user_message(e, "building the new source");
    logger("session")->warn("session {}: swap_source rejected: {}", id_, reply["error"].get<std::string>());
  }
  return reply;
}

// A swap during a fade fades from the current blend (the running CrossFade), so the served field
// stays continuous; the inner fade is dropped when the outer one finishes.
void SessionLogic::start_fade(waves::WaveSourcePtr next, double fade_time) {
  auto fade = std::make_unique<waves::CrossFade>(std::move(source_), std::move(next), t_next_, fade_time);
  fade_ = fade.get();
  source_ = std::move(fade);
}

}  // namespace wavebroker::server
