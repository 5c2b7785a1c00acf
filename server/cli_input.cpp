#include "server/cli_input.hpp"

#include <fstream>
#include <iterator>

#include "common/format.hpp"
#include "common/input_error.hpp"
#include "server/session_logic.hpp"

namespace wavebroker::server {
namespace {

// 1-based line and column of byte `at` (1-based, as nlohmann counts) in `text`.
std::string line_and_column(const std::string& text, std::size_t at) {
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i + 1 < at && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

std::string read_file(const std::string& path, const std::string& flag) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError(flag + ": " + excerpt(path) + " is neither JSON (it does not start with '{') "
                     "nor a file that can be read");
  }
  return {std::istreambuf_iterator<char>(in), {}};
}

}  // namespace

nlohmann::json json_argument(const std::string& text, const std::string& flag) {
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  const bool inline_json = first != std::string::npos && text[first] == '{';
  const std::string path = !text.empty() && text[0] == '@' ? text.substr(1) : text;
  const std::string where = inline_json ? flag : flag + " " + excerpt(path);
  const std::string json_text = inline_json ? text : read_file(path, flag);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(json_text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(where + ": not valid JSON near " + line_and_column(json_text, e.byte));
  } catch (const nlohmann::json::exception&) {  // a number out of range (1e400)
    throw InputError(where + ": not valid JSON (a number out of range)");
  }
  if (!j.is_object()) throw InputError(where + ": expected a JSON object {...}, got " + j.type_name());
  return j;
}

void check_default_source(const nlohmann::json& spec, double g) {
  std::string at_one_metre;
  for (double depth : {1.0, 0.1, 10.0, 100.0}) {
    protocol::Scene scene;
    scene.depth = depth;
    scene.g = g;
    try {
      make_session_source(spec, scene, "--source");
      return;
    } catch (const InputError& e) {
      if (at_one_metre.empty()) at_one_metre = e.what();
    }
  }
  throw InputError(at_one_metre + " (checked in still water 0.1 to 100 m deep)");
}

}  // namespace wavebroker::server
