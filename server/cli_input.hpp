#pragma once
// What the wavebroker command line reads before it starts: JSON arguments (inline text, @FILE or
// a path) and the default wave source, checked at start so that a bad one is refused with its
// reason instead of failing every session.

#include <string>

#include <nlohmann/json.hpp>

namespace wavebroker::server {

/// A JSON object from `text`: the JSON itself when it starts with '{' (after blanks), else the
/// contents of the file it names ("@FILE" or a plain path). Throws InputError naming `flag`, with
/// the line and column where a syntax error shows and at most a short excerpt of what was given.
nlohmann::json json_argument(const std::string& text, const std::string& flag);

/// Throws InputError ("--source: ...") unless some still-water depth of 0.1, 1, 10 or 100 m
/// accepts `spec` as a session's source (PROTOCOL.md §5.1.2: no "depth" key); the message is the
/// one for 1 m.
void check_default_source(const nlohmann::json& spec, double g = 9.81);

}  // namespace wavebroker::server
