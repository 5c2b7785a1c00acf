// What wavebroker's command line reads (server/cli_input.hpp) and the message text helpers
// (common/format.hpp): JSON arguments as text or a file, syntax errors with their place, the
// default source checked at start, numbers and excerpts in messages, memory errors in words.

#include <filesystem>
#include <fstream>
#include <new>
#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include "common/format.hpp"
#include "common/input_error.hpp"
#include "server/cli_input.hpp"

namespace wavebroker::server {
namespace {

using ::testing::HasSubstr;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(CliInput, JsonArgumentIsTextOrAFileByPathOrAt) {
  EXPECT_EQ(json_argument(R"(  {"kind": "airy"})", "--spec")["kind"], "airy");
  const auto path = std::filesystem::temp_directory_path() / ("wb_cli_" + std::to_string(::getpid()) + ".json");
  std::ofstream(path) << "{\n  \"kind\": \"stokes5\"\n}\n";
  EXPECT_EQ(json_argument(path.string(), "--spec")["kind"], "stokes5");
  EXPECT_EQ(json_argument("@" + path.string(), "--spec")["kind"], "stokes5");
  // A syntax error names the line and column of the file (the ':' missing after "H").
  std::ofstream(path) << "{\n  \"kind\": \"airy\",\n  \"H\" 0.1\n}\n";
  EXPECT_THAT(error_of([&] { json_argument(path.string(), "--spec"); }),
              HasSubstr(": not valid JSON near line 3, column 9"));  // the end of the token "0.1"
  EXPECT_THAT(error_of([&] { json_argument("{\"H\": 1e400}", "--spec"); }), HasSubstr("a number out of range"));
  EXPECT_THAT(error_of([&] { json_argument("{\"a\":1,}", "--spec"); }), HasSubstr("--spec: not valid JSON near line 1, column 8"));
  std::ofstream(path) << "[1, 2]";
  EXPECT_THAT(error_of([&] { json_argument(path.string(), "--spec"); }), HasSubstr("expected a JSON object {...}, got array"));
  std::filesystem::remove(path);
  EXPECT_THAT(error_of([&] { json_argument("no_such_file.json", "--spec"); }),
              HasSubstr("--spec: \"no_such_file.json\" is neither JSON (it does not start with '{') nor a file"));
  // What was given is echoed as a short excerpt, whatever its length.
  EXPECT_LT(error_of([&] { json_argument(std::string(10000, 'x'), "--spec"); }).size(), 200u);
}

TEST(CliInput, DefaultSourceIsCheckedAtStart) {
  EXPECT_NO_THROW(check_default_source({{"kind", "stokes5"}, {"H", 0.1}, {"T", 1.2}, {"ramp_periods", 2}}, {}));
  // Valid only in deep enough water (H/d > 0.78 at 0.1 and 1 m, fine at 10 m): accepted.
  EXPECT_NO_THROW(check_default_source({{"kind", "airy"}, {"H", 1.0}, {"T", 6.0}}, {}));
  EXPECT_THAT(error_of([] { check_default_source({{"kind", "airy"}, {"H", 0.1}}, {}); }),
              HasSubstr("--source.T: missing required key (checked in still water 0.1 to 100 m deep)"));
  EXPECT_THAT(error_of([] { check_default_source({{"kind", "stoke5"}, {"H", 0.1}, {"T", 1.2}}, {}); }),
              HasSubstr("--source.kind: unknown wave-source kind \"stoke5\""));
  EXPECT_THAT(error_of([] { check_default_source({{"kind", "airy"}, {"H", 0.1}, {"T", 1.2}, {"depth", 1.0}}, {}); }),
              HasSubstr("--source.depth: not allowed"));
}

TEST(MessageText, NumbersAreShortAndExact) {
  EXPECT_EQ(number_text(200060004.0), "200060004");  // not 200060004.000000
  EXPECT_EQ(number_text(0.1), "0.1");
  EXPECT_EQ(number_text(1e300), "1e+300");
  EXPECT_EQ(number_text(-2.5e-7), "-2.5e-07");
  EXPECT_EQ(number_text(0.22049818622162276), "0.220498");  // a computed value: 6 digits
  EXPECT_EQ(number_text(1234567.125), "1234567.125");       // 10 digits: kept whole
  EXPECT_EQ(number_text(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(number_text(-std::numeric_limits<double>::infinity()), "-inf");
}

TEST(MessageText, ExcerptsAreShortAndEscaped) {
  EXPECT_EQ(excerpt("airy"), "\"airy\"");
  EXPECT_EQ(excerpt("a\"b\\c\n\x01\xC3\xA9"), "\"a\\\"b\\\\c\\x0a\\x01\\xc3\\xa9\"");
  EXPECT_EQ(excerpt(std::string(100, 'z')), "\"" + std::string(64, 'z') + "\"...");
  EXPECT_EQ(excerpt("abcdef", 3), "\"abc\"...");
}

TEST(MessageText, OutOfMemoryIsSaidInWords) {
  EXPECT_EQ(user_message(std::bad_alloc(), "building the source"),
            "out of memory while building the source: the input asks for more memory than this "
            "machine can give (check its sizes)");
  EXPECT_EQ(user_message(std::runtime_error("disk full"), "writing"), "disk full");
}

}  // namespace
}  // namespace wavebroker::server
