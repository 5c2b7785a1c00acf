#pragma once
// A JSON object given on a command line: inline text, @FILE or a plain path. Shared by the
// programs' --spec / --source options.

#include <string>

#include <nlohmann/json.hpp>

namespace wavebroker {

/// A JSON object from `text`: the JSON itself when it starts with '{' (after blanks), else the
/// contents of the file it names ("@FILE" or a plain path). Throws InputError naming `flag`, with
/// the line and column where a syntax error shows and at most a short excerpt of what was given.
nlohmann::json json_argument(const std::string& text, const std::string& flag);

/// 1-based "line L, column C" of byte `at` (1-based, as nlohmann counts) in `text`.
std::string line_and_column(const std::string& text, std::size_t at);

}  // namespace wavebroker
