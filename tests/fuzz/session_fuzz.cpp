// libFuzzer target for what a session does with a peer's JSON: the input is a hello payload
// (first byte even) or a control payload sent after a valid hello (first byte odd), handed to a
// SessionLogic as the broker would, source building included (no file access is allowed, catch-up
// is bounded). Property checked beyond "no crash, no sanitizer report": every answer is complete
// frames, an error frame closes the session, and an error message stays within its bound.
// Build and run: scripts/fuzz.sh [seconds]

#include <spdlog/spdlog.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "protocol/codec.hpp"
#include "protocol/rules.hpp"
#include "server/session_logic.hpp"

namespace {

using namespace wavebroker;

protocol::Scene scene() {
  protocol::Scene s;
  s.depth = 0.4;
  s.dp = 0.02;
  s.dt_coupling = 0.02;
  std::vector<double> levels;
  for (double z = -0.39; z <= 0.2; z += 0.02) levels.push_back(z);
  s.inlet = {0.0, levels};
  s.outlet = {2.0, levels};
  s.gauge_x = {0.16, 1.84};
  return s;
}

server::SessionConfig config() {
  server::SessionConfig c;
  c.default_source = {{"kind", "airy"}, {"H", 0.05}, {"T", 1.2}};
  c.control_secret = "fuzz";
  c.policy.files = {false, {}, {}};  // a fuzzed name never reaches the file system
  c.policy.max_catch_up = 2.0;
  return c;
}

// Every frame of the outcome parses; an error frame means the session closes.
void check(const server::Outcome& o, const server::SessionLogic& logic) {
  for (const auto& bytes : o.frames) {
    const auto f = protocol::next_frame(bytes);
    if (!f || f->consumed != bytes.size()) std::abort();
    if (f->header.type == protocol::MessageType::error) {
      const auto e = protocol::decode_error(f->payload);
      if (e.message.size() > protocol::kMaxErrorMessage || !logic.closed()) std::abort();
    }
  }
}

server::Outcome feed(server::SessionLogic& logic, protocol::MessageType type, std::span<const std::uint8_t> payload) {
  const auto frame = protocol::encode_frame(type, payload);
  const auto view = protocol::next_frame(frame);
  return logic.on_frame(view->header, view->payload);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool quiet = (spdlog::set_level(spdlog::level::off), true);
  (void)quiet;
  if (size == 0) return 0;
  const std::span<const std::uint8_t> payload(data + 1, size - 1);
  server::SessionLogic logic(1, config());
  if (data[0] % 2 == 0) {
    check(feed(logic, protocol::MessageType::hello, payload), logic);
  } else {
    const protocol::Hello hello{protocol::kProtocolVersion, "fuzz", scene(), nullptr};
    const auto welcome = protocol::encode(hello);
    check(feed(logic, protocol::MessageType::hello, welcome), logic);
    check(feed(logic, protocol::MessageType::control, payload), logic);
  }
  if (logic.ready()) {  // whatever was accepted serves a step
    const protocol::StepRequest step{logic.next_step(), logic.time(), 0.02,
                                     std::vector<double>(2, 0.0), {}};
    check(feed(logic, protocol::MessageType::step_request, protocol::encode(step)), logic);
  }
  return 0;
}
