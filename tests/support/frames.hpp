#pragma once
// Test helpers: feed messages to a SessionLogic as frames and read what it answers.

#include <gtest/gtest.h>

#include "protocol/codec.hpp"
#include "server/session_logic.hpp"
#include "sph_client/stand_in.hpp"

namespace wavebroker::testing_support {

/// Sends `m` to `logic` as a verified frame.
template <class Message>
server::Outcome feed(server::SessionLogic& logic, const Message& m) {
  const protocol::Bytes f = protocol::frame(m);
  const auto view = protocol::next_frame(f);
  return logic.on_frame(view->header, view->payload);
}

/// The single frame of an outcome, split into header and payload copy.
struct Reply {
  protocol::MessageType type;
  protocol::Bytes payload;
};

inline Reply only_frame(const server::Outcome& o) {
  EXPECT_EQ(o.frames.size(), 1u);
  if (o.frames.empty()) return {protocol::MessageType::bye, {}};
  const auto view = protocol::next_frame(o.frames.front());
  return {view->header.type, protocol::Bytes(view->payload.begin(), view->payload.end())};
}

/// The paper's flume: d = 0.4 m, dp = 0.01 m, 2.4 m between inlet and outlet, Δt_c = 0.01 s.
inline protocol::Scene flume() { return client::flume_scene(0.4, 0.01, 2.4, 0.01); }

/// The same without active absorption: u served exactly as the source gives it.
inline protocol::Scene plain_flume() {
  protocol::Scene s = flume();
  s.absorption = false;
  return s;
}

inline protocol::Hello hello(const protocol::Scene& scene = flume(),
                             nlohmann::json source = nullptr) {
  return {protocol::kProtocolVersion, "test", scene, std::move(source)};
}

inline nlohmann::json airy(double H = 0.1, double T = 1.2) {
  return {{"kind", "airy"}, {"H", H}, {"T", T}};
}

}  // namespace wavebroker::testing_support
