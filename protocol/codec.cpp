// The JSON messages: hello, welcome, control, control_reply, error, bye (PROTOCOL.md §5). The
// binary step messages are in step_codec.cpp.
#include "protocol/codec.hpp"

#include <string>

#include "common/format.hpp"
#include "common/json_fields.hpp"
#include "protocol/json_payload.hpp"

namespace wavebroker::protocol {
namespace {

using nlohmann::json;

// JSON payload decoders report key-path mistakes as InputError; on the wire they are bad_payload.
template <class Decode>
auto json_payload(Decode&& decode) {
  try {
    return decode();
  } catch (const InputError& e) {
    throw ProtocolError(ErrorCode::bad_payload, e.what());
  }
}

bool boolean(const JsonFields& f, const char* key) {
  const json& v = f.any(key);
  if (!v.is_boolean()) f.fail(key, "expected true or false");
  return v.get<bool>();
}

/// A string of at most `max_bytes` bytes (UTF-8, as the frame carries it).
std::string bounded_string(const JsonFields& f, const char* key, std::size_t max_bytes) {
  std::string s = f.string(key);
  if (s.size() > max_bytes) {
    f.fail(key, std::to_string(s.size()) + " bytes, at most " + std::to_string(max_bytes) +
                    " bytes of UTF-8 allowed");
  }
  return s;
}

json line_json(const BoundaryLine& l) { return {{"x", l.x}, {"z", l.z}}; }

BoundaryLine line_from(const json& j, const std::string& path) {
  JsonFields f(j, path);
  f.only({"x", "z"});
  return {f.number("x"), f.numbers("z", kMaxArray)};
}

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

json scene_json(const Scene& s) {
  json scene = {{"g", s.g},
                {"depth", s.depth},
                {"dp", s.dp},
                {"dt_coupling", s.dt_coupling},
                {"t_start", s.t_start},
                {"inlet", line_json(s.inlet)},
                {"outlet", line_json(s.outlet)},
                {"gauge_x", s.gauge_x},
                {"two_way_x", s.two_way_x},
                {"absorption", s.absorption}};
  if (s.two_way) scene["two_way"] = two_way_json(*s.two_way);
  return scene;
}

Scene scene_from(const json& j) {
  JsonFields s(j, "hello.scene");
  s.only({"g", "depth", "dp", "dt_coupling", "t_start", "inlet", "outlet", "gauge_x", "two_way_x",
          "absorption", "two_way"});
  Scene scene;
  scene.g = s.number_or("g", 9.81);
  scene.depth = s.number("depth");
  scene.dp = s.number("dp");
  scene.dt_coupling = s.number("dt_coupling");
  scene.t_start = s.number_or("t_start", 0.0);
  scene.inlet = line_from(s.object("inlet"), "hello.scene.inlet");
  scene.outlet = line_from(s.object("outlet"), "hello.scene.outlet");
  scene.gauge_x = s.numbers_or_empty("gauge_x", kMaxArray);
  scene.two_way_x = s.numbers_or_empty("two_way_x", kMaxArray);
  if (s.has("absorption")) scene.absorption = boolean(s, "absorption");
  if (s.has("two_way")) scene.two_way = two_way_from(s.object("two_way"), "hello.scene.two_way");
  return scene;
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

// The keys each control command takes (PROTOCOL.md §5.3), and their types.
void check_control(const JsonFields& f, const std::string& command) {
  if (command == "status") {
    f.only({"command", "session", "auth"});
  } else if (command == "swap_source") {
    f.only({"command", "session", "source", "fade_time", "auth"});
    f.object("source");
    if (f.has("fade_time")) f.number("fade_time");
  } else if (command == "shutdown") {
    f.only({"command", "auth"});
  } else {
    f.fail("command", "unknown command " + excerpt(command) +
                          " (expected \"status\", \"swap_source\" or \"shutdown\")");
  }
  if (f.has("session")) f.unsigned_integer("session");
  if (f.has("auth")) bounded_string(f, "auth", kMaxAuth);
}

// The first `max_bytes` bytes of `s`, not cutting a UTF-8 sequence.
std::string cut_utf8(const std::string& s, std::size_t max_bytes) {
  if (s.size() <= max_bytes) return s;
  std::size_t n = max_bytes;
  while (n > 0 && (static_cast<unsigned char>(s[n]) & 0xC0) == 0x80) --n;
  return s.substr(0, n);
}

}  // namespace

// ---- hello -------------------------------------------------------------------------------

Bytes encode(const Hello& m) {
  json j = {{"protocol_version", m.protocol_version},
            {"client_name", m.client_name},
            {"scene", scene_json(m.scene)}};
  if (!m.source.is_null()) j["source"] = m.source;
  if (m.resume) {
    j["resume"] = {{"session_id", m.resume->session_id}, {"token", m.resume->token},
                   {"next_step", m.resume->next_step}};
  }
  return dump_json_payload(j);
}

Hello decode_hello(ByteSpan payload) {
  const json j = parse_json_payload(payload, "hello");
  Hello m;
  m.protocol_version = json_payload([&] { return version_from(JsonFields(j, "hello")); });
  if (m.protocol_version != kProtocolVersion) {
    throw ProtocolError(ErrorCode::unsupported_version,
                        "hello.protocol_version " + std::to_string(m.protocol_version) +
                            " not supported (this broker speaks version " +
                            std::to_string(kProtocolVersion) + ")");
  }
  return json_payload([&] {
    JsonFields f(j, "hello");
    f.only({"protocol_version", "client_name", "scene", "source", "resume"});
    m.client_name = bounded_string(f, "client_name", kMaxClientName);
    m.scene = scene_from(f.object("scene"));
    if (f.has("source")) m.source = f.object("source");
    if (f.has("resume")) {
      const JsonFields r(f.object("resume"), f.path("resume"));
      r.only({"session_id", "token", "next_step"});
      m.resume = Resume{r.unsigned_integer("session_id"), bounded_string(r, "token", kMaxAuth),
                        r.unsigned_integer("next_step")};
    }
    return m;
  });
}

// ---- welcome -----------------------------------------------------------------------------

Bytes encode(const Welcome& m) {
  json j = {{"protocol_version", m.protocol_version},
            {"session_id", m.session_id},
            {"broker", m.broker},
            {"source", m.source},
            {"initial", values_json(m.initial)}};
  if (m.period) j["period"] = *m.period;
  if (!m.resume_token.empty()) j["resume_token"] = m.resume_token;
  if (m.resume_from) j["resume_from"] = *m.resume_from;
  return dump_json_payload(j);
}

Welcome decode_welcome(ByteSpan payload) {
  const json j = parse_json_payload(payload, "welcome");
  return json_payload([&] {
    JsonFields f(j, "welcome");  // unknown keys are ignored: later brokers may add some
    Welcome m;
    m.protocol_version = version_from(f);
    m.session_id = f.unsigned_integer("session_id");
    m.broker = f.string("broker");
    m.source = f.object("source");
    m.initial = values_from(f.object("initial"), "welcome.initial");
    if (f.has("period")) m.period = f.number("period");
    m.resume_token = f.string_or("resume_token", "");
    if (f.has("resume_from")) m.resume_from = f.unsigned_integer("resume_from");
    return m;
  });
}

// ---- control, error, bye (JSON) ----------------------------------------------------------

Bytes encode(const Control& m) { return dump_json_payload(m.body); }

Control decode_control(ByteSpan payload) {
  Control m{parse_json_payload(payload, "control")};
  json_payload([&] {
    JsonFields f(m.body, "control");
    check_control(f, f.string("command"));
    return 0;
  });
  return m;
}

Bytes encode(const ControlReply& m) { return dump_json_payload(m.body); }

ControlReply decode_control_reply(ByteSpan payload) {
  return {parse_json_payload(payload, "control_reply")};
}

Bytes encode(const ErrorMessage& m) {
  return dump_json_payload({{"code", static_cast<int>(m.code)},
                            {"name", std::string(error_name(m.code))},
                            {"message", cut_utf8(m.message, kMaxErrorMessage)}});
}

ErrorMessage decode_error(ByteSpan payload) {
  const json j = parse_json_payload(payload, "error");
  return json_payload([&] {
    JsonFields f(j, "error");
    const std::uint64_t code = f.unsigned_integer("code");
    if (code == 0 || code > 0xFFFF) f.fail("code", "expected 1-65535 (PROTOCOL.md section 7)");
    return ErrorMessage{static_cast<ErrorCode>(code), f.string_or("message", "")};
  });
}

Bytes encode(const Bye& m) { return dump_json_payload({{"reason", m.reason}}); }

Bye decode_bye(ByteSpan payload) {
  if (payload.empty()) return Bye{};
  const json j = parse_json_payload(payload, "bye");
  return json_payload([&] {
    JsonFields f(j, "bye");
    f.only({"reason"});
    return Bye{f.has("reason") ? bounded_string(f, "reason", kMaxByeReason) : std::string()};
  });
}

}  // namespace wavebroker::protocol
