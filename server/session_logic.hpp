#pragma once
// What one coupling session does with each incoming frame, free of sockets: the asio Session
// (session.hpp) feeds it frames and sends what it returns, and tests drive it directly.
//
// States: awaiting_hello -> ready -> closed. Every handler returns the frames to send and what to
// do afterwards; no handler throws. Protocol violations produce one error frame and `close`.
// The code is split by concept: session_logic.cpp (hello, steps, bye, errors, the end),
// session_control.cpp (status, swap_source, shutdown), session_services.cpp (what a session
// runs beside serving the source: absorption, live checks, two-way coupling, the record).

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "protocol/codec.hpp"
#include "protocol/frame.hpp"
#include "protocol/messages.hpp"
#include "wave_sources/cross_fade.hpp"
#include "wave_sources/source_factory.hpp"
#include "wave_sources/wave_source.hpp"

namespace wavebroker::server {

class Recorder;
class SessionRecord;
class ActiveAbsorption;
class AccuracyMonitor;
class TwoWayCoupling;
struct ResumableSession;

struct Outcome;
/// Work that must not hold the broker's I/O thread (building a source: a stream-function solve,
/// a replay's read, a model's catch-up). It runs on a worker and returns the Finish that
/// completes it on the I/O thread. Work touches no state of the session but what it captured.
using Finish = std::function<Outcome()>;
using Work = std::function<Finish()>;

/// A control reply, or the work that makes it: `work` runs on a worker and returns what makes
/// the reply on the I/O thread.
struct ControlJob {
  nlohmann::json reply;
  std::function<std::function<nlohmann::json()>()> work = {};
};

/// What a connection occupies at the broker (separate limits, PROTOCOL.md [L1]).
enum class Slot { pending, session, control };

struct SessionConfig {
  std::string broker_name = "wavebroker";
  nlohmann::json default_source;     ///< used when the hello names no source
  double default_fade_time = 2.0;    ///< [s] cross-fade of swap_source without fade_time, when
                                     ///< neither source has a period
  Recorder* recorder = nullptr;      ///< null: nothing recorded
  std::function<std::size_t()> live_sessions;  ///< for status replies (may be empty)
  /// Control addressed to the broker or to another session (body has "session": N, or a
  /// status from a connection without hello), already authorized; returns the reply or the
  /// work that makes it. Empty: not available.
  std::function<ControlJob(const nlohmann::json& body)> broker_control;
  /// Moves this connection into a slot of `kind`; false when that kind's slots are all taken.
  /// Empty: always granted.
  std::function<bool(Slot kind)> claim_slot;
  /// The broker's control secret (PROTOCOL.md §8.1): a control that acts beyond the sender's own
  /// session must carry it as "auth". Empty: no such control is accepted.
  std::string control_secret;
  waves::SourcePolicy policy{{false, {}, {}}, 600.0, 50000};  ///< files and catch-up a client may ask for
  /// A session of the record the broker was started with (--resume) that a hello may take up;
  /// null when there is none (or it is taken). take_resumable marks it taken (false: it was).
  std::function<const ResumableSession*(std::uint64_t id)> find_resumable;
  std::function<bool(std::uint64_t id)> take_resumable;
  bool defer_work = false;  ///< true: heavy work comes back as Outcome::work (the broker runs it
                            ///< on a worker); false: it runs inline (tests, embedded uses)
  double check_window = 0.0;     ///< [s] accuracy-check window; 0: the source's period (else 1 s)
  double check_h_over_dp = 2.0;  ///< the checks compare errors with h = check_h_over_dp * dp
};

enum class After { keep_open, close, shutdown_broker };

struct Outcome {
  std::vector<protocol::Bytes> frames;  ///< complete frames, to send in order
  After after = After::keep_open;
  Work work = {};  ///< set: run it off the I/O thread, read nothing more until its Finish is applied
};

class SessionLogic {
 public:
  SessionLogic(std::uint64_t session_id, SessionConfig config);
  ~SessionLogic();
  SessionLogic(const SessionLogic&) = delete;
  SessionLogic& operator=(const SessionLogic&) = delete;

  /// A complete frame whose header and checksum have been verified.
  Outcome on_frame(const protocol::FrameHeader& header, protocol::ByteSpan payload);
  /// Completes deferred work on the I/O thread (what Outcome::work returned); never throws.
  Outcome complete(const Finish& finish);
  /// A framing error found by the transport (bad magic, oversize, checksum, truncated, ...).
  Outcome on_protocol_error(const protocol::ProtocolError& error);
  /// The peer stayed silent longer than allowed, or sent no hello in time.
  Outcome on_timeout(double seconds);
  /// The broker is stopping: say bye.
  Outcome on_shutdown();
  /// The connection is gone (orderly or not); ends the record. Idempotent.
  void finish(const std::string& why);
  /// Ends the record only (the connection closed while a worker still builds this session's
  /// new source, which touches no record): the recorder may be gone before finish() comes.
  void close_record(const std::string& why);

  /// status / swap_source applied to this session (for controls sent from another connection);
  /// returns the reply body, {"ok": false, "error": ...} if this session cannot take it, or the
  /// work that makes it (a swap builds its source off the I/O thread).
  ControlJob local_control(const nlohmann::json& body);
  /// One line of a broker-wide status: id, client, step, t, source kind.
  nlohmann::json summary() const;

  std::uint64_t id() const { return id_; }
  bool ready() const { return state_ == State::ready; }
  bool closed() const { return state_ == State::closed; }
  std::uint64_t next_step() const { return next_step_; }
  double time() const { return t_next_; }
  const std::string& client_name() const { return hello_.client_name; }

 private:
  enum class State { awaiting_hello, ready, closed };

  Outcome handle(const protocol::FrameHeader& header, protocol::ByteSpan payload);
  Outcome on_hello(protocol::ByteSpan payload);
  Outcome on_step(protocol::ByteSpan payload);
  Outcome on_control(protocol::ByteSpan payload);
  Outcome on_bye(protocol::ByteSpan payload);
  Outcome on_client_error(protocol::ByteSpan payload);
  Outcome fail(protocol::ErrorCode code, const std::string& message);
  Outcome run_or_defer(Work work);
  Outcome hello_ready(waves::WaveSourcePtr source);
  Outcome resume_hello();
  Outcome resumed_ready(std::uint64_t from_step, const ResumableSession& old, double replay_seconds);
  void replay(const struct SessionHistory& history);
  protocol::StepReply serve_step(const protocol::StepRequest& req);
  bool authorized(const nlohmann::json& body) const;
  protocol::Welcome welcome();
  ControlJob swap_source(const nlohmann::json& body);
  nlohmann::json finish_swap(waves::WaveSourcePtr next, const nlohmann::json& body);
  void start_fade(waves::WaveSourcePtr next, double fade_time);
  nlohmann::json status() const;
  void advance_source(double t);
  void stop_recording();
  // session_services.cpp
  void start_services();
  void open_service_records();
  void start_checks();
  void report_checks();
  bool attach_two_way(waves::WaveSource& source);
  void finish_services();

  std::uint64_t id_;
  SessionConfig config_;
  State state_ = State::awaiting_hello;
  Slot slot_ = Slot::pending;
  std::string token_;              ///< welcome.resume_token
  nlohmann::json resumed_from_;    ///< null, or {"record", "session"} this session takes up
  bool replaying_ = false;         ///< serving recorded steps again: nothing logged per window
  protocol::Hello hello_;
  waves::WaveSourcePtr source_;
  waves::CrossFade* fade_ = nullptr;  ///< source_ while a swap is cross-faded
  SessionRecord* record_ = nullptr;
  std::unique_ptr<ActiveAbsorption> absorption_;  ///< null: u is served as the source gives it
  std::unique_ptr<AccuracyMonitor> checks_;       ///< null: no gauges to check
  std::unique_ptr<TwoWayCoupling> two_way_;       ///< null: one-way (the fnpf source's hook
                                                  ///< points at it)
  std::vector<double> eta_target_now_;  ///< [m] the source at the gauges at t_next_ (eta_AWAS)
  std::uint64_t next_step_ = 0;
  double t_next_ = 0.0;   ///< [s] the t the next step request must carry
  double dt_last_ = 0.0;  ///< [s] the previous request's dt (dt_coupling before step 0)
  std::chrono::steady_clock::time_point started_;
};

/// The source spec for a session (the hello's, or the broker's default), built in the scene's
/// depth; throws InputError for a spec the wave-source module refuses or one that gives "depth"
/// (the scene's depth is the source's: PROTOCOL.md §5.1.2).
waves::WaveSourcePtr make_session_source(const nlohmann::json& spec, const protocol::Scene& scene,
                                         const std::string& path, const waves::SourcePolicy& policy);

/// The source's description with the validity advice ("warnings"), each piece logged for
/// session `id`; throws InputError when the description is over protocol::kMaxDescription bytes.
nlohmann::json described_with_advice(const waves::WaveSource& source, std::uint64_t id);

}  // namespace wavebroker::server
