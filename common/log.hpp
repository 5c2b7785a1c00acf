#pragma once
// One named spdlog logger per component ("broker", "session", "record", "client", "sph"),
// all writing to stderr with the same pattern, and to a file as well after log_also_to_file.
// Every line's message is cut at kMaxLogLine bytes, so no peer's input grows the log by more.
// Header-only so that layers without logging (protocol, wave_sources) do not link spdlog.

#include <memory>
#include <mutex>
#include <string>

#include <vector>

#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "common/input_error.hpp"

namespace wavebroker {

inline constexpr std::size_t kMaxLogLine = 2048;  ///< bytes of one line's message

/// Passes each message on, cut at kMaxLogLine bytes with a note of how much was cut.
class CappedSink final : public spdlog::sinks::sink {
 public:
  explicit CappedSink(spdlog::sink_ptr inner) : inner_(std::move(inner)) {}
  void log(const spdlog::details::log_msg& msg) override {
    if (msg.payload.size() <= kMaxLogLine) {
      inner_->log(msg);
      return;
    }
    std::size_t n = kMaxLogLine;  // not inside a UTF-8 sequence
    while (n > 0 && (static_cast<unsigned char>(msg.payload.data()[n]) & 0xC0) == 0x80) --n;
    const std::string cut = std::string(msg.payload.data(), n) + "... (" +
                            std::to_string(msg.payload.size() - n) + " bytes cut)";
    spdlog::details::log_msg copy(msg);
    copy.payload = spdlog::string_view_t(cut.data(), cut.size());
    inner_->log(copy);
  }
  void flush() override { inner_->flush(); }
  void set_pattern(const std::string& pattern) override { inner_->set_pattern(pattern); }
  void set_formatter(std::unique_ptr<spdlog::formatter> f) override { inner_->set_formatter(std::move(f)); }

 private:
  spdlog::sink_ptr inner_;
};

/// Sinks every logger writes to besides stderr (log_also_to_file).
inline std::vector<spdlog::sink_ptr>& extra_log_sinks() {
  static std::vector<spdlog::sink_ptr> sinks;
  return sinks;
}

/// The component's logger, made on first use (from any thread).
inline std::shared_ptr<spdlog::logger> logger(const std::string& name) {
  if (auto existing = spdlog::get(name)) return existing;
  static std::mutex making;
  const std::lock_guard<std::mutex> lock(making);
  if (auto existing = spdlog::get(name)) return existing;
  auto created = std::make_shared<spdlog::logger>(
      name, std::make_shared<CappedSink>(std::make_shared<spdlog::sinks::stderr_color_sink_mt>()));
  spdlog::initialize_logger(created);
  for (const auto& sink : extra_log_sinks()) created->sinks().push_back(sink);
  created->set_pattern("[%H:%M:%S.%e] [%n] [%^%l%$] %v");
  if (!extra_log_sinks().empty()) created->flush_on(spdlog::level::info);
  return created;
}

/// Every logger, those made later too, also writes to the file at `path` (truncated), each line
/// flushed (a killed run keeps its log). Throws spdlog::spdlog_ex when the file cannot be created.
inline void log_also_to_file(const std::string& path) {
  auto sink = std::make_shared<CappedSink>(std::make_shared<spdlog::sinks::basic_file_sink_mt>(path, true));
  sink->set_pattern("[%H:%M:%S.%e] [%n] [%l] %v");
  extra_log_sinks().push_back(sink);
  spdlog::apply_all([&](const std::shared_ptr<spdlog::logger>& l) {
    l->sinks().push_back(sink);
    l->flush_on(spdlog::level::info);
  });
}

/// Parses "trace|debug|info|warn|error|critical|off"; throws InputError otherwise.
inline spdlog::level::level_enum parse_log_level(const std::string& text) {
  const auto level = spdlog::level::from_str(text);
  if (level == spdlog::level::off && text != "off") {
    throw InputError("--log-level: \"" + text +
                     "\" is not one of trace, debug, info, warn, error, critical, off");
  }
  return level;
}

}  // namespace wavebroker
