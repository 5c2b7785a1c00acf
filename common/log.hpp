#pragma once
// One named spdlog logger per component ("broker", "session", "record", "client", "sph"),
// all writing to stderr with the same pattern, and to a file as well after log_also_to_file.
// Header-only so that layers without logging (protocol, wave_sources) do not link spdlog.

#include <memory>
#include <string>

#include <vector>

#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "common/input_error.hpp"

namespace wavebroker {

/// Sinks every logger writes to besides stderr (log_also_to_file).
inline std::vector<spdlog::sink_ptr>& extra_log_sinks() {
  static std::vector<spdlog::sink_ptr> sinks;
  return sinks;
}

inline std::shared_ptr<spdlog::logger> logger(const std::string& name) {
  if (auto existing = spdlog::get(name)) return existing;
  auto created = spdlog::stderr_color_mt(name);
  for (const auto& sink : extra_log_sinks()) created->sinks().push_back(sink);
  created->set_pattern("[%H:%M:%S.%e] [%n] [%^%l%$] %v");
  if (!extra_log_sinks().empty()) created->flush_on(spdlog::level::info);
  return created;
}

/// Every logger, those made later too, also writes to the file at `path` (truncated), each line
/// flushed (a killed run keeps its log). Throws spdlog::spdlog_ex when the file cannot be created.
inline void log_also_to_file(const std::string& path) {
  auto sink = std::make_shared<spdlog::sinks::basic_file_sink_mt>(path, true);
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
