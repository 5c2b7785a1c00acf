#pragma once
// Text for messages: numbers in their shortest round-trip form (or 6 digits when that is long), and short escaped excerpts of
// what a peer or a user sent, so that no message grows with its input.

#include <cstddef>
#include <exception>
#include <string>
#include <string_view>

namespace wavebroker {

/// A number for a message: its shortest round-trip text when that has at most 10 significant
/// digits ("0.1", "200060004", "1e+300", "nan", "inf"), else 6 significant digits ("0.220498"):
/// what a user typed reads back as typed, a computed value reads short. Never "%f" padding.
std::string number_text(double v);

/// At most `max_bytes` bytes of `text`, quoted, with '"', '\\', control and non-ASCII bytes
/// escaped as \" \\ \xNN, and "..." after the quote when it was cut: "\"ab\\x0a\"...".
std::string excerpt(std::string_view text, std::size_t max_bytes = 64);

/// The text of an exception for a user: its what(), except for std::bad_alloc ("out of memory
/// while <doing>: ..."), whose what() says nothing a user can act on.
std::string user_message(const std::exception& e, std::string_view doing);

}  // namespace wavebroker
