#include "server/recorder.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <utility>

#include "common/input_error.hpp"
#include "protocol/codec.hpp"
#include "protocol/frame.hpp"
#include "protocol/rules.hpp"

namespace wavebroker::server {
namespace {

constexpr hsize_t kChunkRows = 256;
constexpr hsize_t kChunkValues = 1u << 17;  // 1 MiB of doubles: bounds a chunk of wide rows

// Runs an HDF5 operation, turning H5::Exception (no std::exception base) into RecordError.
template <class F>
auto h5(const char* what, F&& f) {
  try {
    return f();
  } catch (const H5::Exception& e) {
    throw RecordError(std::string("HDF5 record: ") + what + " failed: " + e.getDetailMsg());
  }
}

template <class T>
const H5::PredType& h5_type();
template <>
const H5::PredType& h5_type<double>() { return H5::PredType::NATIVE_DOUBLE; }
template <>
const H5::PredType& h5_type<std::uint64_t>() { return H5::PredType::NATIVE_UINT64; }
template <>
const H5::PredType& h5_type<std::uint32_t>() { return H5::PredType::NATIVE_UINT32; }

void string_attribute(H5::H5Object& obj, const std::string& name, const std::string& value) {
  H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
  H5::Attribute attr = obj.createAttribute(name, type, H5::DataSpace(H5S_SCALAR));
  attr.write(type, value);
}

void units(H5::H5Object& obj, const char* value) { string_attribute(obj, "units", value); }

void string_array_attribute(H5::H5Object& obj, const std::string& name,
                            const std::vector<std::string>& values) {
  H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
  const hsize_t dims[1] = {values.size()};
  H5::Attribute attr = obj.createAttribute(name, type, H5::DataSpace(1, dims));
  std::vector<const char*> ptrs;
  for (const auto& v : values) ptrs.push_back(v.c_str());
  if (!ptrs.empty()) attr.write(type, ptrs.data());
}

H5::DataSet fixed_vector(H5::Group& g, const std::string& name, const std::vector<double>& v) {
  const hsize_t dims[1] = {v.size()};
  H5::DataSet ds = g.createDataSet(name, H5::PredType::NATIVE_DOUBLE, H5::DataSpace(1, dims));
  if (!v.empty()) ds.write(v.data(), H5::PredType::NATIVE_DOUBLE);
  units(ds, "m");
  return ds;
}

std::string utc_now() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string group_name(std::uint64_t id) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "session_%06llu", static_cast<unsigned long long>(id));
  return buf;
}

}  // namespace

// ---- RecordColumn ------------------------------------------------------------------------

template <class T>
RecordColumn<T>::RecordColumn(H5::Group& group, const std::string& name, std::size_t width,
                              const char* unit)
    : width_(width), row_values_(std::max<std::size_t>(width, 1)) {
  const int rank = width == 0 ? 1 : 2;
  const hsize_t dims[2] = {0, width};
  const hsize_t max_dims[2] = {H5S_UNLIMITED, width};
  const hsize_t chunk[2] = {std::clamp<hsize_t>(kChunkValues / row_values_, 1, kChunkRows), width};
  H5::DSetCreatPropList props;
  props.setChunk(rank, chunk);
  // Rows are only appended: a cache of two chunks is all a column needs. HDF5's default (1 MiB
  // for every dataset) kept the written chunks, so a broker's memory grew with what it recorded,
  // up to 1 MiB a column: 16 sessions grew it by 50 MiB in 10 minutes (docs/results/soak.md).
  const std::size_t chunk_bytes = sizeof(T) * chunk[0] * row_values_;
  H5::DSetAccPropList access;
  access.setChunkCache(11, 2 * chunk_bytes, 1.0);
  dataset_ = group.createDataSet(name, h5_type<T>(), H5::DataSpace(rank, dims, max_dims), props, access);
  units(dataset_, unit);
}

template <class T>
void RecordColumn<T>::push(const std::vector<T>& row) {
  pending_.insert(pending_.end(), row.begin(), row.end());
}

template <class T>
void RecordColumn<T>::write() {
  if (pending_.empty()) return;
  const hsize_t new_rows = pending_.size() / row_values_;
  const int rank = width_ == 0 ? 1 : 2;
  const hsize_t size[2] = {rows_ + new_rows, width_};
  dataset_.extend(size);
  H5::DataSpace file_space = dataset_.getSpace();
  const hsize_t start[2] = {rows_, 0};
  const hsize_t count[2] = {new_rows, width_};
  file_space.selectHyperslab(H5S_SELECT_SET, count, start);
  H5::DataSpace mem_space(rank, count);
  dataset_.write(pending_.data(), h5_type<T>(), mem_space, file_space);
  rows_ += new_rows;
  pending_.clear();
}

template class RecordColumn<double>;
template class RecordColumn<std::uint64_t>;
template class RecordColumn<std::uint32_t>;

// ---- SessionRecord -----------------------------------------------------------------------

/// The checks group: one row per accuracy-check window.
struct SessionRecord::Checks {
  H5::Group group;
  RecordColumn<double> t_begin, t_end, reflection_in;
  RecordColumn<std::uint64_t> samples, non_finite;
  RecordColumn<double> rms_error, max_error, mean_error, rms_target, H_measured, H_target, k_d;
  std::vector<std::uint64_t> row_u;
  std::vector<double> row_d;

  Checks(H5::Group& parent, std::size_t n)
      : group(parent.createGroup("checks")),
        t_begin(group, "t_begin", 0, "s"), t_end(group, "t_end", 0, "s"),
        reflection_in(group, "reflection_in", 0, "1"), samples(group, "samples", n, "1"),
        non_finite(group, "non_finite", n, "1"), rms_error(group, "rms_error", n, "m"),
        max_error(group, "max_error", n, "m"), mean_error(group, "mean_error", n, "m"),
        rms_target(group, "rms_target", n, "m"), H_measured(group, "H_measured", n, "m"),
        H_target(group, "H_target", n, "m"), k_d(group, "k_d", n, "1") {}

  template <class T, class Field>
  void push(RecordColumn<T>& column, const CheckWindow& w, Field field, std::vector<T>& row) {
    row.clear();
    for (const GaugeCheck& g : w.gauges) row.push_back(static_cast<T>(g.*field));
    column.push(row);
  }
  void add(const CheckWindow& w) {
    t_begin.push(w.t_begin);
    t_end.push(w.t_end);
    reflection_in.push(w.reflection_in);
    push(samples, w, &GaugeCheck::samples, row_u);
    push(non_finite, w, &GaugeCheck::non_finite, row_u);
    push(rms_error, w, &GaugeCheck::rms_error, row_d);
    push(max_error, w, &GaugeCheck::max_error, row_d);
    push(mean_error, w, &GaugeCheck::mean_error, row_d);
    push(rms_target, w, &GaugeCheck::rms_target, row_d);
    push(H_measured, w, &GaugeCheck::H_measured, row_d);
    push(H_target, w, &GaugeCheck::H_target, row_d);
    push(k_d, w, &GaugeCheck::k_d, row_d);
  }
  void write() {
    for (auto* c : {&t_begin, &t_end, &reflection_in, &rms_error, &max_error, &mean_error,
                    &rms_target, &H_measured, &H_target, &k_d}) {
      c->write();
    }
    samples.write();
    non_finite.write();
  }
};

SessionRecord::SessionRecord(H5::H5File& file, std::uint64_t session_id,
                             const protocol::Hello& hello, const nlohmann::json& source,
                             const std::string& resume_token, const nlohmann::json& resumed_from)
    : group_(file.createGroup(group_name(session_id))),
      n_gauge_(hello.scene.gauge_x.size()),
      n_two_way_(hello.scene.two_way_x.size()),
      n_in_(hello.scene.inlet.z.size()),
      n_out_(hello.scene.outlet.z.size()),
      step_(group_, "step", 0, "1"),
      flags_(group_, "flags", 0, "1"),
      t_(group_, "t", 0, "s"),
      dt_(group_, "dt", 0, "s"),
      t_end_(group_, "t_end", 0, "s"),
      wall_time_(group_, "wall_time", 0, "s"),
      eta_in_(group_, "eta_in", 0, "m") {
  string_attribute(group_, "client_name", hello.client_name);
  string_attribute(group_, "source", source.dump());
  string_attribute(group_, "started", utc_now());
  string_attribute(group_, "resume_token", resume_token);
  if (!resumed_from.is_null()) string_attribute(group_, "resumed_from", resumed_from.dump());
  {  // a dataset, not an attribute: a hello may be larger than an attribute's 64 kB
    protocol::Hello plain = hello;
    plain.resume.reset();
    const protocol::Bytes text = protocol::encode(plain);
    H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
    H5::DataSet ds = group_.createDataSet("hello", type, H5::DataSpace(H5S_SCALAR));
    ds.write(std::string(text.begin(), text.end()), type);
    units(ds, "");
  }
  const auto& s = hello.scene;
  nlohmann::json scene = {{"g", s.g}, {"depth", s.depth}, {"dp", s.dp},
                          {"dt_coupling", s.dt_coupling}, {"t_start", s.t_start},
                          {"inlet_x", s.inlet.x}, {"outlet_x", s.outlet.x}};
  string_attribute(group_, "scene", scene.dump());
  fixed_vector(group_, "inlet_z", s.inlet.z);
  fixed_vector(group_, "outlet_z", s.outlet.z);
  H5::DataSet gauges = fixed_vector(group_, "gauge_x", s.gauge_x);
  std::vector<std::string> names;
  for (std::size_t i = 0; i < s.gauge_x.size(); ++i) names.push_back(protocol::gauge_name(i));
  string_array_attribute(gauges, "names", names);
  fixed_vector(group_, "two_way_x", s.two_way_x);
  auto column = [this](const char* name, std::size_t width, const char* unit) {
    return width == 0 ? nullptr : std::make_unique<RecordColumn<double>>(group_, name, width, unit);
  };
  eta_gauge_ = column("eta_gauge", n_gauge_, "m");
  eta_target_ = column("eta_target", n_gauge_, "m");
  eta_two_way_ = column("eta_two_way", n_two_way_, "m");
  u_in_ = column("u_in", n_in_, "m/s");
  u_out_ = column("u_out", n_out_, "m/s");

  H5::StrType str(H5::PredType::C_S1, H5T_VARIABLE);
  const hsize_t dims[1] = {0}, max_dims[1] = {H5S_UNLIMITED}, chunk[1] = {64};
  H5::DSetCreatPropList props;
  props.setChunk(1, chunk);
  events_ = group_.createDataSet("events", str, H5::DataSpace(1, dims, max_dims), props);
  units(events_, "");  // text
}

SessionRecord::~SessionRecord() = default;

void SessionRecord::add_swap(std::uint64_t step, double t, const nlohmann::json& body) {
  char prefix[40];
  std::snprintf(prefix, sizeof prefix, "t=%.9g ", t);
  nlohmann::json kept = body;
  kept.erase("auth");  // the secret stays out of the record
  pending_events_.push_back(prefix + std::string("swap_source before step ") + std::to_string(step) +
                            ": " + kept.dump());
}

std::size_t SessionRecord::row_bytes() const {
  // step (u64), flags (u32), t, dt, t_end, wall_time, eta_in, then the per-level rows.
  std::size_t values = 5 + 2 * n_gauge_ + n_two_way_ + n_in_ + n_out_ + (du_in_ ? 2 : 0);
  return 8 + 4 + 8 * values;
}

void SessionRecord::open_absorption(double gain) {
  h5("adding the absorption columns", [&] {
    H5::Attribute a = group_.createAttribute("absorption_gain", H5::PredType::NATIVE_DOUBLE,
                                             H5::DataSpace(H5S_SCALAR));
    a.write(H5::PredType::NATIVE_DOUBLE, &gain);
    du_in_ = std::make_unique<RecordColumn<double>>(group_, "du_in", 0, "m/s");
    du_out_ = std::make_unique<RecordColumn<double>>(group_, "du_out", 0, "m/s");
  });
}

void SessionRecord::open_checks(double window, double h) {
  h5("adding the checks group", [&] {
    checks_ = std::make_unique<Checks>(group_, n_gauge_);
    for (const auto& [name, value] : {std::pair<const char*, double>{"window", window}, {"h", h}}) {
      H5::Attribute a = checks_->group.createAttribute(name, H5::PredType::NATIVE_DOUBLE,
                                                       H5::DataSpace(H5S_SCALAR));
      a.write(H5::PredType::NATIVE_DOUBLE, &value);
    }
  });
}

void SessionRecord::add_check(const CheckWindow& window) {
  if (checks_) checks_->add(window);
}

void SessionRecord::add_step(const protocol::StepRequest& request,
                             const protocol::StepReply& reply, double wall_time, double du_in,
                             double du_out) {
  step_.push(request.step);
  flags_.push(reply.flags);
  t_.push(request.t);
  dt_.push(request.dt);
  t_end_.push(reply.values.t);
  wall_time_.push(wall_time);
  eta_in_.push(reply.values.eta_in);
  if (eta_gauge_) eta_gauge_->push(request.eta_gauge);
  if (eta_target_) eta_target_->push(reply.values.eta_target);
  if (eta_two_way_) eta_two_way_->push(request.eta_two_way);
  if (u_in_) u_in_->push(reply.values.u_in);
  if (u_out_) u_out_->push(reply.values.u_out);
  if (du_in_) du_in_->push(du_in);
  if (du_out_) du_out_->push(du_out);
  ++pending_rows_;
}

void SessionRecord::add_event(double t, const std::string& text) {
  char prefix[40];
  std::snprintf(prefix, sizeof prefix, "t=%.9g ", t);  // [s] to 1 ns at 1 s, round-off cut off
  // An event may quote a peer's request (a swap's spec): at most kMaxEventText bytes of it.
  constexpr std::size_t kMaxEventText = 4096;
  if (text.size() <= kMaxEventText) {
    pending_events_.push_back(prefix + text);
  } else {
    std::size_t n = kMaxEventText;
    while (n > 0 && (static_cast<unsigned char>(text[n]) & 0xC0) == 0x80) --n;
    pending_events_.push_back(prefix + text.substr(0, n) + "... (" + std::to_string(text.size() - n) +
                              " bytes cut)");
  }
}

void SessionRecord::write() {
  step_.write();
  flags_.write();
  t_.write();
  dt_.write();
  t_end_.write();
  wall_time_.write();
  eta_in_.write();
  for (auto* c : {eta_gauge_.get(), eta_target_.get(), eta_two_way_.get(), u_in_.get(),
                  u_out_.get(), du_in_.get(), du_out_.get()}) {
    if (c) c->write();
  }
  if (checks_) checks_->write();
  pending_rows_ = 0;
  if (pending_events_.empty()) return;
  std::vector<const char*> ptrs;
  for (const auto& e : pending_events_) ptrs.push_back(e.c_str());
  const hsize_t n = ptrs.size();
  const hsize_t size[1] = {events_written_ + n};
  events_.extend(size);
  H5::DataSpace file_space = events_.getSpace();
  const hsize_t start[1] = {events_written_}, count[1] = {n};
  file_space.selectHyperslab(H5S_SELECT_SET, count, start);
  H5::DataSpace mem_space(1, count);
  events_.write(ptrs.data(), H5::StrType(H5::PredType::C_S1, H5T_VARIABLE), mem_space, file_space);
  events_written_ += n;
  pending_events_.clear();
}

// ---- Recorder ----------------------------------------------------------------------------

Recorder::Recorder(const std::string& path, std::uint64_t total_bytes, std::uint64_t session_bytes)
    : path_(path), total_bytes_(total_bytes), session_bytes_(session_bytes) {
  H5::Exception::dontPrint();
  try {
    file_ = std::make_unique<H5::H5File>(path, H5F_ACC_TRUNC);
    string_attribute(*file_, "producer", "wavebroker");
    string_attribute(*file_, "protocol_version", std::to_string(protocol::kProtocolVersion));
    string_attribute(*file_, "created", utc_now());
    file_->flush(H5F_SCOPE_GLOBAL);
  } catch (const H5::Exception& e) {
    throw InputError("--record " + path + ": cannot create the HDF5 file (" +
                     e.getDetailMsg() + ")");
  }
}

Recorder::~Recorder() {
  try {
    flush();
    sessions_.clear();
    file_->close();
  } catch (...) {
    // Destructors must not throw; flush() already reported what it could.
  }
}

SessionRecord& Recorder::open_session(std::uint64_t session_id, const protocol::Hello& hello,
                                      const nlohmann::json& source, const std::string& resume_token,
                                      const nlohmann::json& resumed_from) {
  auto record = h5("opening a session group", [&] {
    return std::make_unique<SessionRecord>(*file_, session_id, hello, source, resume_token, resumed_from);
  });
  auto& ref = *record;
  sessions_[session_id] = std::move(record);
  // On disk at once: a broker killed before the next flush still knows the session (--resume).
  h5("flushing a new session group", [&] { file_->flush(H5F_SCOPE_GLOBAL); });
  return ref;
}

bool Recorder::charge(std::uint64_t session_id, std::size_t bytes) {
  std::uint64_t& mine = booked_[session_id];
  if (mine + bytes > session_bytes_ || booked_total_ + bytes > total_bytes_) return false;
  mine += bytes;
  booked_total_ += bytes;
  return true;
}

void Recorder::close_session(std::uint64_t session_id) {
  auto it = sessions_.find(session_id);
  if (it == sessions_.end()) return;
  std::unique_ptr<SessionRecord> record = std::move(it->second);
  sessions_.erase(it);
  h5("writing a closed session", [&] {
    record->write();
    file_->flush(H5F_SCOPE_GLOBAL);
  });
}

void Recorder::flush() {
  // One failing session must not keep the others (or the file flush) from being written.
  std::string failures;
  for (auto& [id, record] : sessions_) {
    try {
      record->write();
    } catch (const H5::Exception& e) {
      failures += " session " + std::to_string(id) + ": " + e.getDetailMsg() + ";";
    }
  }
  h5("flushing the file", [&] { file_->flush(H5F_SCOPE_GLOBAL); });
  if (!failures.empty()) throw RecordError("HDF5 record: writing rows failed:" + failures);
}

}  // namespace wavebroker::server
