#pragma once
// HDF5 record of everything a session exchanges, one group per session:
//
//   /session_000001            attributes: client_name, scene (JSON), source (JSON), started,
//                              resume_token, resumed_from (JSON: record, session; after --resume)
//     hello                     the hello as the broker read it (JSON text; what --resume rebuilds)
//     inlet_z, outlet_z, gauge_x, two_way_x         fixed 1-D [m]; gauge_x has the attribute
//                                                   names (WG_in, WG_out, G1, ...)
//     step [u64], t, dt, t_end [s], flags [u32], wall_time [s since session start]   N rows
//     eta_gauge, eta_two_way, eta_target [m], u_in, u_out [m/s], eta_in [m]          N x n rows
//     events                                        variable-length strings ("t=1.2 swap ..."); a
//                                                   swap is "swap_source before step N: {body}"
//     du_in, du_out [m/s]                           N rows, only with active absorption: the
//                                                   correction added to every u_in / u_out level
//     checks/   attributes: window [s], h [m]       one row per accuracy-check window (gauges only)
//       t_begin, t_end [s], reflection_in [-]                                         M rows
//       samples, non_finite [u64], rms_error, max_error, mean_error, rms_target,
//       H_measured, H_target [m], k_d [-]                                             M x n_gauge
//
// Every dataset has a "units" attribute (docs/recording.md). Rows are buffered in memory and
// written in batches by flush(), which ends with H5Fflush; between flushes no HDF5 call touches
// the file, so a broker killed at any moment leaves a readable file
// holding everything up to the last flush (the broker flushes every --flush-interval seconds, at
// session end and at shutdown). Not thread-safe: the broker runs it on its single I/O thread.

#include <cstdint>
#include <map>
#include <stdexcept>
#include <memory>
#include <string>
#include <vector>

#include <H5Cpp.h>
#include <nlohmann/json.hpp>

#include "protocol/messages.hpp"
#include "server/accuracy_monitor.hpp"

namespace wavebroker::server {

/// A failed HDF5 operation (disk full, file removed, ...), as a std::exception.
class RecordError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An extensible dataset of rows: 1-D [N] for scalars (width 0), 2-D [N, width] otherwise
/// (also for width 1, so per-level data always reads as a matrix). T: double, uint64, uint32.
template <class T>
class RecordColumn {
 public:
  /// `units`: the dataset's "units" attribute (SI; "1" for counts and ratios).
  RecordColumn(H5::Group& group, const std::string& name, std::size_t width, const char* units);
  void push(const std::vector<T>& row);  ///< row.size() must equal width
  void push(T value) { pending_.push_back(value); }
  void write();                          ///< appends the pending rows to the dataset
  std::size_t width() const { return width_; }

 private:
  H5::DataSet dataset_;
  std::size_t width_;  ///< 0: scalar column
  std::size_t row_values_;
  hsize_t rows_ = 0;
  std::vector<T> pending_;
};

class SessionRecord {
 public:
  /// `resumed_from`: null, or {"record": path, "session": id} of the session this one takes up.
  SessionRecord(H5::H5File& file, std::uint64_t session_id, const protocol::Hello& hello,
                const nlohmann::json& source, const std::string& resume_token,
                const nlohmann::json& resumed_from);
  ~SessionRecord();

  /// Adds the du_in/du_out columns and the attribute absorption_gain = G [1/s].
  void open_absorption(double gain);
  /// Adds the checks group; window [s] and h [m] become its attributes.
  void open_checks(double window, double h);

  /// du_in, du_out [m/s]: the absorption correction in the reply (recorded after open_absorption).
  void add_step(const protocol::StepRequest& request, const protocol::StepReply& reply,
                double wall_time, double du_in = 0.0, double du_out = 0.0);
  void add_check(const CheckWindow& window);  ///< after open_checks
  void add_event(double t, const std::string& text);
  /// A swap that takes effect before step `step`, its control body in full (--resume replays it).
  void add_swap(std::uint64_t step, double t, const nlohmann::json& body);
  std::size_t pending_rows() const { return pending_rows_; }
  /// Bytes one add_step adds to the file's data (the budget's measure, PROTOCOL.md [L3]).
  std::size_t row_bytes() const;
  void write();

 private:
  H5::Group group_;
  std::size_t n_gauge_, n_two_way_, n_in_, n_out_;
  RecordColumn<std::uint64_t> step_;
  RecordColumn<std::uint32_t> flags_;
  RecordColumn<double> t_, dt_, t_end_, wall_time_, eta_in_;
  std::unique_ptr<RecordColumn<double>> eta_gauge_, eta_two_way_, eta_target_, u_in_, u_out_;
  std::unique_ptr<RecordColumn<double>> du_in_, du_out_;
  struct Checks;
  std::unique_ptr<Checks> checks_;
  std::vector<std::string> pending_events_;
  hsize_t events_written_ = 0;
  H5::DataSet events_;
  std::size_t pending_rows_ = 0;
};

class Recorder {
 public:
  /// Creates (truncates) the file; throws InputError when it cannot. The other members throw
  /// RecordError when HDF5 fails.
  /// `total_bytes` and `session_bytes` bound the step rows recorded (all sessions, one session).
  explicit Recorder(const std::string& path, std::uint64_t total_bytes = UINT64_MAX,
                    std::uint64_t session_bytes = UINT64_MAX);
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  SessionRecord& open_session(std::uint64_t session_id, const protocol::Hello& hello,
                              const nlohmann::json& source, const std::string& resume_token = "",
                              const nlohmann::json& resumed_from = nullptr);
  /// The open record of a session (precondition: open_session was called and not closed).
  SessionRecord& open_record(std::uint64_t session_id) { return *sessions_.at(session_id); }
  /// Writes what the session still buffers, flushes the file and forgets the session.
  void close_session(std::uint64_t session_id);
  /// Writes every session's buffered rows and flushes the file to disk.
  void flush();
  /// Books `bytes` of step rows for the session; false (nothing booked) when that passes its
  /// own budget or the record's: the caller stops recording the session.
  bool charge(std::uint64_t session_id, std::size_t bytes);
  std::uint64_t booked_bytes() const { return booked_total_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::unique_ptr<H5::H5File> file_;
  std::map<std::uint64_t, std::unique_ptr<SessionRecord>> sessions_;
  std::uint64_t total_bytes_, session_bytes_, booked_total_ = 0;
  std::map<std::uint64_t, std::uint64_t> booked_;
};

}  // namespace wavebroker::server
