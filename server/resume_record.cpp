#include "server/resume_record.hpp"

#include <H5Cpp.h>

#include <optional>

#include "common/input_error.hpp"
#include "protocol/codec.hpp"

namespace wavebroker::server {
namespace {

std::string read_string_attribute(const H5::H5Object& obj, const std::string& name) {
  if (!obj.attrExists(name)) return {};
  H5::Attribute a = obj.openAttribute(name);
  std::string value;
  a.read(a.getStrType(), value);
  return value;
}

std::string read_string_dataset(const H5::Group& g, const std::string& name) {
  H5::DataSet ds = g.openDataSet(name);
  std::string value;
  ds.read(value, ds.getStrType());
  return value;
}

std::vector<std::string> read_events(const H5::Group& g) {
  H5::DataSet ds = g.openDataSet("events");
  const hsize_t n = static_cast<hsize_t>(ds.getSpace().getSimpleExtentNpoints());
  std::vector<char*> raw(n, nullptr);
  std::vector<std::string> out;
  if (n == 0) return out;
  H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
  ds.read(raw.data(), type);
  for (char* p : raw) out.emplace_back(p ? p : "");
  H5::DataSet::vlenReclaim(raw.data(), type, ds.getSpace());
  return out;
}

template <class T>
std::vector<T> read_column(const H5::Group& g, const std::string& name, const H5::PredType& type,
                           std::size_t width) {
  if (!g.nameExists(name)) return {};
  H5::DataSet ds = g.openDataSet(name);
  std::vector<T> v(static_cast<std::size_t>(ds.getSpace().getSimpleExtentNpoints()));
  if (!v.empty()) ds.read(v.data(), type);
  if (width > 0 && v.size() % width != 0) throw InputError(name + ": rows of the wrong width");
  return v;
}

std::string group_name(std::uint64_t id) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "session_%06llu", static_cast<unsigned long long>(id));
  return buf;
}

void read_into(const std::string& record, std::uint64_t id, SessionHistory& h, int depth) {
  if (depth > 1000) throw InputError(record + ": a resume chain of more than 1000 records");
  H5::H5File file(record, H5F_ACC_RDONLY);
  const H5::Group g = file.openGroup(group_name(id));
  const std::string text = read_string_dataset(g, "hello");  // the same along the chain
  h.hello = protocol::decode_hello(protocol::ByteSpan(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
  const std::string from = read_string_attribute(g, "resumed_from");
  if (!from.empty()) {
    const nlohmann::json f = nlohmann::json::parse(from);
    read_into(f.at("record").get<std::string>(), f.at("session").get<std::uint64_t>(), h, depth + 1);
  }
  const std::size_t ng = h.hello.scene.gauge_x.size(), nt = h.hello.scene.two_way_x.size();
  const auto step = read_column<std::uint64_t>(g, "step", H5::PredType::NATIVE_UINT64, 0);
  const auto t = read_column<double>(g, "t", H5::PredType::NATIVE_DOUBLE, 0);
  const auto dt = read_column<double>(g, "dt", H5::PredType::NATIVE_DOUBLE, 0);
  const auto eg = read_column<double>(g, "eta_gauge", H5::PredType::NATIVE_DOUBLE, ng);
  const auto et = read_column<double>(g, "eta_two_way", H5::PredType::NATIVE_DOUBLE, nt);
  // Columns are written together at each flush, but a kill may cut one short: the shortest wins.
  std::size_t n = std::min({step.size(), t.size(), dt.size()});
  if (ng > 0) n = std::min(n, eg.size() / ng);
  if (nt > 0) n = std::min(n, et.size() / nt);
  for (std::size_t i = 0; i < n; ++i) {
    if (step[i] != h.steps.size()) {
      if (step[i] < h.steps.size()) continue;  // already read from the earlier record
      throw InputError(record + ": session " + std::to_string(id) + " holds step " + std::to_string(step[i]) +
                       " where step " + std::to_string(h.steps.size()) + " should follow");
    }
    protocol::StepRequest r;
    r.step = step[i];
    r.t = t[i];
    r.dt = dt[i];
    r.eta_gauge.assign(eg.begin() + static_cast<std::ptrdiff_t>(i * ng), eg.begin() + static_cast<std::ptrdiff_t>((i + 1) * ng));
    r.eta_two_way.assign(et.begin() + static_cast<std::ptrdiff_t>(i * nt), et.begin() + static_cast<std::ptrdiff_t>((i + 1) * nt));
    h.steps.push_back(std::move(r));
  }
  const std::string mark = "swap_source before step ";
  for (const std::string& e : read_events(g)) {
    const auto at = e.find(mark);
    if (at == std::string::npos) continue;
    const auto colon = e.find(": ", at);
    const std::uint64_t before = std::stoull(e.substr(at + mark.size(), colon - at - mark.size()));
    if (before > n && depth > 0) continue;  // the swap's steps are not in this record: its successor has it
    h.swaps.emplace_back(before, nlohmann::json::parse(e.substr(colon + 2)));
  }
}

}  // namespace

std::map<std::uint64_t, ResumableSession> read_resumable(const std::string& record) {
  H5::Exception::dontPrint();
  std::map<std::uint64_t, ResumableSession> out;
  try {
    H5::H5File file(record, H5F_ACC_RDONLY);
    if (read_string_attribute(file, "producer") != "wavebroker") {
      throw InputError("--resume " + record + ": not a wavebroker record (no producer attribute)");
    }
    for (hsize_t i = 0; i < file.getNumObjs(); ++i) {
      const std::string name = file.getObjnameByIdx(i);
      if (name.rfind("session_", 0) != 0) continue;
      const H5::Group g = file.openGroup(name);
      ResumableSession s;
      s.record = record;
      s.session_id = std::stoull(name.substr(8));
      s.token = read_string_attribute(g, "resume_token");
      if (s.token.empty() || !g.nameExists("hello")) continue;  // recorded before resuming existed
      s.hello = read_string_dataset(g, "hello");
      for (const std::string& e : read_events(g)) {
        if (e.find("session closed: client said bye") != std::string::npos ||
            e.find("session closed: protocol error") != std::string::npos) {
          s.ended = true;
        }
      }
      out[s.session_id] = std::move(s);
    }
  } catch (const H5::Exception& e) {
    throw InputError("--resume " + record + ": cannot read it as an HDF5 record (" + e.getDetailMsg() + ")");
  }
  return out;
}

SessionHistory read_history(const ResumableSession& session) {
  H5::Exception::dontPrint();
  SessionHistory h;
  try {
    read_into(session.record, session.session_id, h, 0);
  } catch (const H5::Exception& e) {
    throw InputError("resuming session " + std::to_string(session.session_id) + " from " + session.record +
                     ": " + e.getDetailMsg());
  } catch (const nlohmann::json::exception& e) {
    throw InputError("resuming session " + std::to_string(session.session_id) + " from " + session.record +
                     ": a damaged entry (" + e.what() + ")");
  } catch (const protocol::ProtocolError& e) {
    throw InputError("resuming session " + std::to_string(session.session_id) + ": its recorded hello: " + e.what());
  }
  return h;
}

}  // namespace wavebroker::server
