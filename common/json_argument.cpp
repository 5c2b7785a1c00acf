#include "common/json_argument.hpp"

#include <fstream>
#include <iterator>

#include "common/format.hpp"
#include "common/input_error.hpp"

namespace wavebroker {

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

namespace {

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

}  // namespace wavebroker
