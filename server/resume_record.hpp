#pragma once
// What a restarted broker (--resume RECORD) reads back from the record a killed one left: which
// sessions it can take up again, and each one's inputs (hello, every step request, every swap)
// from which the session's state is rebuilt by serving them again (PROTOCOL.md §8, "Resuming").
// A session that was itself resumed names its earlier record ("resumed_from"): its history is
// read along that chain.

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "protocol/messages.hpp"

namespace wavebroker::server {

struct ResumableSession {
  std::string record;   ///< the record holding its group
  std::uint64_t session_id = 0;
  std::string token;
  std::string hello;    ///< the hello's JSON text as recorded
  bool ended = false;   ///< closed by bye or an error: nothing to take up
};

struct SessionHistory {
  protocol::Hello hello;
  std::vector<protocol::StepRequest> steps;  ///< steps 0, 1, ... as the record holds them
  std::vector<std::pair<std::uint64_t, nlohmann::json>> swaps;  ///< (before step, control body)
};

/// The sessions of a broker record, by session id. Throws InputError naming the file when it is
/// not a readable wavebroker record.
std::map<std::uint64_t, ResumableSession> read_resumable(const std::string& record);

/// The inputs of one session along its resume chain. Throws InputError when a record of the chain
/// is unreadable or its steps do not follow on.
SessionHistory read_history(const ResumableSession& session);

}  // namespace wavebroker::server
