// SessionLogic: taking up a session that a killed broker served (PROTOCOL.md §8, "Resuming").
// The session's state (its source, a model's fields, the absorption's and the checks' memory, a
// fade in progress) is rebuilt by serving its recorded inputs again: the hello, every step request
// and every swap, in order. Each is a deterministic function of what came before, so the rebuilt
// state is the one the killed broker held, bit for bit, and the replies that follow are the ones
// an uninterrupted broker would have sent.
#include <chrono>
#include <string>

#include "common/format.hpp"
#include "common/input_error.hpp"
#include "common/log.hpp"
#include "server/boundary_sampler.hpp"
#include "server/control_secret.hpp"
#include "server/recorder.hpp"
#include "server/resume_record.hpp"
#include "server/session_logic.hpp"
#include "server/two_way_coupling.hpp"

namespace wavebroker::server {

using protocol::ErrorCode;

Outcome SessionLogic::resume_hello() {
  const protocol::Resume r = *hello_.resume;
  const std::string which = "hello.resume: session " + std::to_string(r.session_id);
  const ResumableSession* found = config_.find_resumable ? config_.find_resumable(r.session_id) : nullptr;
  if (!found) {
    return fail(ErrorCode::bad_state, which + " is not one this broker can take up (start it with "
                                              "--resume RECORD; a session is taken up once)");
  }
  if (found->ended) return fail(ErrorCode::bad_state, which + " ended with bye or an error");
  if (!same_secret(r.token, found->token)) {
    return fail(ErrorCode::unauthorized, which + ": the token is not that session's");
  }
  protocol::Hello plain = hello_;
  plain.resume.reset();
  const protocol::Bytes text = protocol::encode(plain);
  if (std::string(text.begin(), text.end()) != found->hello) {
    return fail(ErrorCode::bad_state, which + ": the scene, source or client name differ from the "
                                              "session's own hello");
  }
  if (!config_.take_resumable || !config_.take_resumable(r.session_id)) {
    return fail(ErrorCode::bad_state, which + " is being taken up by another connection");
  }
  Work work = [this, old = *found, next = r.next_step]() -> Finish {
    std::string error;
    try {
      const auto t0 = std::chrono::steady_clock::now();
      const SessionHistory history = read_history(old);
      if (history.steps.size() > next) {
        throw InputError("the record holds " + std::to_string(history.steps.size()) +
                         " steps, the client says its next is " + std::to_string(next));
      }
      replay(history);
      const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      return [this, n = history.steps.size(), old, took] { return resumed_ready(n, old, took); };
    } catch (const std::exception& e) {
      error = "hello.resume: cannot take up session " + std::to_string(old.session_id) + " of " +
              old.record + ": " + e.what();
    }
    return [this, error] { return state_ == State::closed ? Outcome{} : fail(ErrorCode::bad_state, error); };
  };
  return run_or_defer(std::move(work));
}

// On the worker: nothing else reads this session until resumed_ready (it is not ready yet).
void SessionLogic::replay(const SessionHistory& h) {
  const bool given = !hello_.source.is_null();
  source_ = make_session_source(given ? hello_.source : config_.default_source, hello_.scene,
                                given ? "hello.source" : "the broker's default source", config_.policy);
  if (two_way_ && !attach_two_way(*source_)) throw InputError("the recorded source is not the fnpf model");
  t_next_ = hello_.scene.t_start;
  dt_last_ = hello_.scene.dt_coupling;
  source_->advance_to(t_next_);
  bool clamped = false;
  eta_target_now_ = sample_boundaries(*source_, hello_.scene, t_next_, clamped).eta_target;
  start_services();
  replaying_ = true;
  std::size_t swap = 0;
  auto swaps_before = [&](std::uint64_t step) {
    for (; swap < h.swaps.size() && h.swaps[swap].first <= step; ++swap) {
      const nlohmann::json& body = h.swaps[swap].second;
      waves::WaveSourcePtr next =
          make_session_source(body.at("source"), hello_.scene, "control.source", config_.policy);
      const nlohmann::json reply = finish_swap(std::move(next), body);
      if (reply.value("ok", false) != true) {
        throw InputError("the swap before step " + std::to_string(h.swaps[swap].first) + " failed again: " +
                         reply.value("error", std::string("?")));
      }
    }
  };
  for (const protocol::StepRequest& req : h.steps) {
    swaps_before(req.step);
    serve_step(req);
  }
  swaps_before(h.steps.size());
  replaying_ = false;
}

Outcome SessionLogic::resumed_ready(std::uint64_t from_step, const ResumableSession& old, double took) {
  if (state_ == State::closed) return {};
  resumed_from_ = {{"record", old.record}, {"session", old.session_id}};
  protocol::Welcome w = welcome();  // the values at t_next_, the next step's start
  w.resume_from = from_step;
  if (config_.recorder) {
    record_ = &config_.recorder->open_session(id_, hello_, w.source, token_, resumed_from_);
    open_service_records();
    record_->add_event(t_next_, "took up session " + std::to_string(old.session_id) + " of " + old.record +
                                    " at step " + std::to_string(from_step));
  }
  state_ = State::ready;
  logger("session")->info("session {}: takes up session {} of {} at step {} (t = {} s): {} steps "
                          "served again in {:.3g} s",
                          id_, old.session_id, old.record, from_step, t_next_, from_step, took);
  return {{protocol::frame(w)}, After::keep_open};
}

}  // namespace wavebroker::server
