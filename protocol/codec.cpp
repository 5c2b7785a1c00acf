#include "protocol/codec.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "protocol/byte_buffer.hpp"
#include "common/json_fields.hpp"

namespace wavebroker::protocol {
namespace {

using nlohmann::json;

Bytes dump(const json& j) {
  const std::string s = j.dump();
  return Bytes(s.begin(), s.end());
}

// Deepest nesting of arrays/objects in JSON text (brackets inside strings do not count).
// Checked before parsing: nlohmann recurses per level, and copies of a 10^5-deep value overflow
// the stack.
std::size_t nesting_depth(ByteSpan text) {
  std::size_t depth = 0, deepest = 0;
  bool in_string = false, escaped = false;
  for (std::uint8_t c : text) {
    if (in_string) {
      if (escaped) escaped = false;
      else if (c == '\\') escaped = true;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '{' || c == '[') {
      deepest = std::max(deepest, ++depth);
    } else if ((c == '}' || c == ']') && depth > 0) {
      --depth;
    }
  }
  return deepest;
}

json parse(ByteSpan payload, const char* what) {
  if (nesting_depth(payload) > kMaxJsonDepth) {
    throw ProtocolError(ErrorCode::bad_payload, std::string(what) + ": JSON nested deeper than " +
                                                    std::to_string(kMaxJsonDepth) + " levels");
  }
  json j = json::parse(payload.begin(), payload.end(), nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) {
    throw ProtocolError(ErrorCode::bad_payload, std::string(what) + ": payload is not valid JSON");
  }
  if (!j.is_object()) {
    throw ProtocolError(ErrorCode::bad_payload, std::string(what) + ": payload must be a JSON object");
  }
  return j;
}

// JSON payload decoders report key-path mistakes as InputError; on the wire they are bad_payload.
template <class Decode>
auto json_payload(Decode&& decode) {
  try {
    return decode();
  } catch (const InputError& e) {
    throw ProtocolError(ErrorCode::bad_payload, e.what());
  }
}

std::uint32_t count(std::size_t n, const char* what) {
  if (n > kMaxArray) {
    throw ProtocolError(ErrorCode::wrong_length, std::string(what) + ": " + std::to_string(n) +
                                                     " values, at most " +
                                                     std::to_string(kMaxArray) + " allowed");
  }
  return static_cast<std::uint32_t>(n);
}

json line_json(const BoundaryLine& l) { return {{"x", l.x}, {"z", l.z}}; }

BoundaryLine line_from(const json& j, const std::string& path) {
  JsonFields f(j, path);
  f.only({"x", "z"});
  return {f.number("x"), f.numbers("z", kMaxArray)};
}

}  // namespace

namespace {

json two_way_json(const TwoWaySettings& t) {
  json j = {{"relax_width", t.relax_width}};
  if (t.mask_end > t.mask_begin) j["mask"] = {t.mask_begin, t.mask_end};
  return j;
}

TwoWaySettings two_way_from(const json& j, const std::string& path) {
  JsonFields f(j, path);
  f.only({"relax_width", "mask"});
  TwoWaySettings t;
  t.relax_width = f.number("relax_width");
  if (f.has("mask")) {
    const std::vector<double> m = f.numbers("mask", 2);
    if (m.size() != 2) f.fail("mask", "expected [x_begin, x_end] [m]");
    t.mask_begin = m[0];
    t.mask_end = m[1];
  }
  return t;
}

json values_json(const BoundaryValues& v) {
  return {{"t", v.t}, {"eta_in", v.eta_in}, {"u_in", v.u_in}, {"u_out", v.u_out},
          {"eta_target", v.eta_target}};
}

BoundaryValues values_from(const json& j, const std::string& path) {
  JsonFields f(j, path);
  return {f.number("t"), f.number("eta_in"), f.numbers("u_in", kMaxArray),
          f.numbers("u_out", kMaxArray), f.numbers("eta_target", kMaxArray)};
}

std::uint16_t version_from(const JsonFields& f) {
  const std::uint64_t v = f.unsigned_integer("protocol_version");
  if (v > 0xFFFF) f.fail("protocol_version", "out of range");
  return static_cast<std::uint16_t>(v);
}

void check_end(const ByteReader& r, const char* what) {
  if (r.remaining() != 0) {
    throw ProtocolError(ErrorCode::wrong_length, std::string(what) + ": " +
                                                     std::to_string(r.remaining()) +
                                                     " bytes left over after the last array");
  }
}

std::uint32_t read_count(ByteReader& r, const char* what) {
  const std::uint32_t n = r.u32();
  if (n > kMaxArray) {
    throw ProtocolError(ErrorCode::wrong_length, std::string(what) + ": count " +
                                                     std::to_string(n) + " above the limit " +
                                                     std::to_string(kMaxArray));
  }
  return n;
}

}  // namespace

// ---- hello -------------------------------------------------------------------------------

Bytes encode(const Hello& m) {
  const Scene& s = m.scene;
  json scene = {{"g", s.g},
                {"depth", s.depth},
                {"dp", s.dp},
                {"dt_coupling", s.dt_coupling},
                {"t_start", s.t_start},
                {"inlet", line_json(s.inlet)},
                {"outlet", line_json(s.outlet)},
                {"gauge_x", s.gauge_x},
                {"two_way_x", s.two_way_x}};
  scene["absorption"] = s.absorption;
  if (s.two_way) scene["two_way"] = two_way_json(*s.two_way);
  json j = {{"protocol_version", m.protocol_version},
            {"client_name", m.client_name},
            {"scene", scene}};
  if (!m.source.is_null()) j["source"] = m.source;
  return dump(j);
}

Hello decode_hello(ByteSpan payload) {
  return json_payload([&] {
    const json j = parse(payload, "hello");
    JsonFields f(j, "hello");
    f.only({"protocol_version", "client_name", "scene", "source"});
    Hello m;
    m.protocol_version = version_from(f);
    m.client_name = f.string("client_name");
    if (m.client_name.size() > 256) f.fail("client_name", "longer than 256 characters");
    JsonFields s(f.object("scene"), "hello.scene");
    s.only({"g", "depth", "dp", "dt_coupling", "t_start", "inlet", "outlet", "gauge_x", "two_way_x",
            "absorption", "two_way"});
    m.scene.g = s.number_or("g", 9.81);
    m.scene.depth = s.number("depth");
    m.scene.dp = s.number("dp");
    m.scene.dt_coupling = s.number("dt_coupling");
    m.scene.t_start = s.number_or("t_start", 0.0);
    m.scene.inlet = line_from(s.object("inlet"), "hello.scene.inlet");
    m.scene.outlet = line_from(s.object("outlet"), "hello.scene.outlet");
    m.scene.gauge_x = s.numbers_or_empty("gauge_x", kMaxArray);
    m.scene.two_way_x = s.numbers_or_empty("two_way_x", kMaxArray);
    if (s.has("absorption")) {
      const json& a = s.any("absorption");
      if (!a.is_boolean()) s.fail("absorption", "expected true or false");
      m.scene.absorption = a.get<bool>();
    }
    if (s.has("two_way")) m.scene.two_way = two_way_from(s.object("two_way"), "hello.scene.two_way");
    if (f.has("source")) {
      m.source = f.any("source");
      if (!m.source.is_object()) f.fail("source", "expected a wave-source spec object");
    }
    return m;
  });
}

// ---- welcome -----------------------------------------------------------------------------

Bytes encode(const Welcome& m) {
  return dump({{"protocol_version", m.protocol_version},
               {"session_id", m.session_id},
               {"broker", m.broker},
               {"source", m.source},
               {"initial", values_json(m.initial)}});
}

Welcome decode_welcome(ByteSpan payload) {
  return json_payload([&] {
    const json j = parse(payload, "welcome");
    JsonFields f(j, "welcome");  // unknown keys are ignored: later brokers may add some
    Welcome m;
    m.protocol_version = version_from(f);
    m.session_id = f.unsigned_integer("session_id");
    m.broker = f.string("broker");
    m.source = f.object("source");
    m.initial = values_from(f.object("initial"), "welcome.initial");
    return m;
  });
}

// ---- step request / reply (binary) -------------------------------------------------------

std::size_t step_request_size(std::size_t n_gauge, std::size_t n_two_way) {
  return 32 + 8 * (n_gauge + n_two_way);
}

std::size_t step_reply_size(std::size_t n_in, std::size_t n_out, std::size_t n_gauge) {
  return 40 + 8 * (n_in + n_out + n_gauge);
}

Bytes encode(const StepRequest& m) {
  Bytes out;
  out.reserve(step_request_size(m.eta_gauge.size(), m.eta_two_way.size()));
  ByteWriter w(out);
  w.u64(m.step);
  w.f64(m.t);
  w.f64(m.dt);
  w.u32(count(m.eta_gauge.size(), "step_request.eta_gauge"));
  w.u32(count(m.eta_two_way.size(), "step_request.eta_two_way"));
  w.f64s(m.eta_gauge);
  w.f64s(m.eta_two_way);
  return out;
}

StepRequest decode_step_request(ByteSpan payload) {
  ByteReader r(payload, "step_request");
  StepRequest m;
  m.step = r.u64();
  m.t = r.f64();
  m.dt = r.f64();
  const std::uint32_t n_gauge = read_count(r, "step_request.n_gauge");
  const std::uint32_t n_two_way = read_count(r, "step_request.n_two_way");
  if (payload.size() != step_request_size(n_gauge, n_two_way)) {
    throw ProtocolError(ErrorCode::wrong_length,
                        "step_request: " + std::to_string(payload.size()) + " bytes, but " +
                            std::to_string(n_gauge) + " gauges and " + std::to_string(n_two_way) +
                            " two-way samples need " +
                            std::to_string(step_request_size(n_gauge, n_two_way)));
  }
  m.eta_gauge = r.f64s(n_gauge);
  m.eta_two_way = r.f64s(n_two_way);
  check_end(r, "step_request");
  return m;
}

Bytes encode(const StepReply& m) {
  const BoundaryValues& v = m.values;
  Bytes out;
  out.reserve(step_reply_size(v.u_in.size(), v.u_out.size(), v.eta_target.size()));
  ByteWriter w(out);
  w.u64(m.step);
  w.f64(v.t);
  w.u32(m.flags);
  w.u32(count(v.u_in.size(), "step_reply.u_in"));
  w.u32(count(v.u_out.size(), "step_reply.u_out"));
  w.u32(count(v.eta_target.size(), "step_reply.eta_target"));
  w.f64(v.eta_in);
  w.f64s(v.u_in);
  w.f64s(v.u_out);
  w.f64s(v.eta_target);
  return out;
}

StepReply decode_step_reply(ByteSpan payload) {
  ByteReader r(payload, "step_reply");
  StepReply m;
  m.step = r.u64();
  m.values.t = r.f64();
  m.flags = r.u32();
  const std::uint32_t n_in = read_count(r, "step_reply.n_in");
  const std::uint32_t n_out = read_count(r, "step_reply.n_out");
  const std::uint32_t n_gauge = read_count(r, "step_reply.n_gauge");
  if (payload.size() != step_reply_size(n_in, n_out, n_gauge)) {
    throw ProtocolError(ErrorCode::wrong_length,
                        "step_reply: " + std::to_string(payload.size()) + " bytes, counts need " +
                            std::to_string(step_reply_size(n_in, n_out, n_gauge)));
  }
  m.values.eta_in = r.f64();
  m.values.u_in = r.f64s(n_in);
  m.values.u_out = r.f64s(n_out);
  m.values.eta_target = r.f64s(n_gauge);
  check_end(r, "step_reply");
  return m;
}

// ---- control, error, bye (JSON) ----------------------------------------------------------

Bytes encode(const Control& m) { return dump(m.body); }

Control decode_control(ByteSpan payload) {
  return json_payload([&] {
    Control m{parse(payload, "control")};
    JsonFields f(m.body, "control");
    const std::string command = f.string("command");
    if (command != "swap_source" && command != "status" && command != "shutdown") {
      f.fail("command", "unknown command \"" + command + "\" (expected swap_source, status, shutdown)");
    }
    return m;
  });
}

Bytes encode(const ControlReply& m) { return dump(m.body); }

ControlReply decode_control_reply(ByteSpan payload) { return {parse(payload, "control_reply")}; }

Bytes encode(const ErrorMessage& m) {
  return dump({{"code", static_cast<int>(m.code)},
               {"name", std::string(error_name(m.code))},
               {"message", m.message}});
}

ErrorMessage decode_error(ByteSpan payload) {
  return json_payload([&] {
    const json j = parse(payload, "error");
    JsonFields f(j, "error");
    const std::uint64_t code = f.unsigned_integer("code");
    if (code > 0xFFFF) f.fail("code", "out of range");
    return ErrorMessage{static_cast<ErrorCode>(code), f.string_or("message", "")};
  });
}

Bytes encode(const Bye& m) { return dump({{"reason", m.reason}}); }

Bye decode_bye(ByteSpan payload) {
  return json_payload([&] {
    if (payload.empty()) return Bye{};
    const json j = parse(payload, "bye");
    return Bye{JsonFields(j, "bye").string_or("reason", "")};
  });
}

// ---- validation --------------------------------------------------------------------------

void require_finite(std::span<const double> values, const char* what) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      throw ProtocolError(ErrorCode::non_finite, std::string(what) + "[" + std::to_string(i) +
                                                     "] is " + std::to_string(values[i]));
    }
  }
}

namespace {

void positive(double v, const char* key) {
  if (!(v > 0.0) || !std::isfinite(v)) {
    throw ProtocolError(ErrorCode::bad_scene, std::string("hello.scene.") + key +
                                                  " must be positive and finite, got " +
                                                  std::to_string(v));
  }
}

void check_line(const BoundaryLine& l, double depth, const char* name) {
  const std::string key = std::string("hello.scene.") + name;
  if (!std::isfinite(l.x)) throw ProtocolError(ErrorCode::bad_scene, key + ".x is not finite");
  if (l.z.empty()) throw ProtocolError(ErrorCode::bad_scene, key + ".z has no levels");
  for (std::size_t i = 0; i < l.z.size(); ++i) {
    const std::string zi = key + ".z[" + std::to_string(i) + "]";
    if (!std::isfinite(l.z[i])) throw ProtocolError(ErrorCode::bad_scene, zi + " is not finite");
    if (l.z[i] < -depth || l.z[i] > depth) {
      throw ProtocolError(ErrorCode::bad_scene,
                          zi + " = " + std::to_string(l.z[i]) + " m lies outside [-depth, +depth] = [" +
                              std::to_string(-depth) + ", " + std::to_string(depth) + "] m");
    }
    if (i > 0 && !(l.z[i] > l.z[i - 1])) {
      throw ProtocolError(ErrorCode::bad_scene, zi + " is not above " + key + ".z[" +
                                                    std::to_string(i - 1) +
                                                    "]: levels must increase strictly");
    }
  }
}

void check_positions(const std::vector<double>& xs, const char* name) {
  for (std::size_t i = 0; i < xs.size(); ++i) {
    if (!std::isfinite(xs[i])) {
      throw ProtocolError(ErrorCode::bad_scene, std::string("hello.scene.") + name + "[" +
                                                    std::to_string(i) + "] is not finite");
    }
  }
}

// Absorption needs its gauges WG_in = gauge_x[0] and WG_out = gauge_x[1].
void check_absorption(std::size_t n_gauge) {
  if (n_gauge < 2) {
    throw ProtocolError(ErrorCode::bad_scene,
                        "hello.scene.absorption: true (the default) needs the gauges WG_in = "
                        "hello.scene.gauge_x[0] and WG_out = gauge_x[1], but gauge_x has " +
                            std::to_string(n_gauge) + " entries (send \"absorption\": false for "
                            "none)");
  }
}

// Two-way coupling needs an increasing stretch of samples longer than both relaxation ends.
void check_two_way(const TwoWaySettings& t, const std::vector<double>& x) {
  const std::string key = "hello.scene.two_way.";
  const auto bad = [&](const std::string& what) { throw ProtocolError(ErrorCode::bad_scene, key + what); };
  if (x.size() < 2) bad("needs at least 2 positions in hello.scene.two_way_x");
  for (std::size_t i = 1; i < x.size(); ++i) {
    if (!(x[i] > x[i - 1])) bad("needs hello.scene.two_way_x strictly increasing (entry " + std::to_string(i) + ")");
  }
  if (!(std::isfinite(t.relax_width) && t.relax_width > 0.0 &&
        2.0 * t.relax_width <= x.back() - x.front())) {
    bad("relax_width = " + std::to_string(t.relax_width) + " m must be > 0 and at most half of "
        "two_way_x's stretch (" + std::to_string(x.back() - x.front()) + " m)");
  }
  if (!std::isfinite(t.mask_begin) || !std::isfinite(t.mask_end) || t.mask_end < t.mask_begin) {
    bad("mask must be [x_begin, x_end] with x_begin <= x_end");
  }
}

}  // namespace

void validate_scene(const Scene& s) {
  positive(s.g, "g");
  positive(s.depth, "depth");
  positive(s.dp, "dp");
  positive(s.dt_coupling, "dt_coupling");
  if (!std::isfinite(s.t_start)) throw ProtocolError(ErrorCode::bad_scene, "hello.scene.t_start is not finite");
  if (s.dp > s.depth) {
    throw ProtocolError(ErrorCode::bad_scene, "hello.scene.dp = " + std::to_string(s.dp) +
                                                  " m is larger than the depth " +
                                                  std::to_string(s.depth) + " m");
  }
  check_line(s.inlet, s.depth, "inlet");
  check_line(s.outlet, s.depth, "outlet");
  check_positions(s.gauge_x, "gauge_x");
  check_positions(s.two_way_x, "two_way_x");
  if (s.absorption) check_absorption(s.gauge_x.size());
  if (s.two_way) check_two_way(*s.two_way, s.two_way_x);
}

}  // namespace wavebroker::protocol
