#pragma once
// The broker's control secret (PROTOCOL.md §8.1): 32 random bytes as 64 hex digits, made at
// start, written to a file only its owner can read, and required as "auth" by every control
// that acts beyond the sender's own session. `wavebroker ctl` reads it from the same file.

#include <cstdint>
#include <string>

namespace wavebroker::server {

/// 64 hex digits from the kernel's random source (getrandom); throws std::runtime_error.
std::string new_control_secret();

/// $XDG_RUNTIME_DIR/wavebroker/port-PORT.secret, else $HOME/.wavebroker/port-PORT.secret, else
/// /tmp/wavebroker-UID/port-PORT.secret.
std::string default_secret_path(std::uint16_t port);

/// Writes `secret` to `path` with mode 0600 (through a new file renamed over it), creating its
/// directory with mode 0700 when missing; refuses a directory that others may write to.
/// Throws InputError naming the path.
void write_secret_file(const std::string& path, const std::string& secret);

/// Reads the secret back; refuses a file that is not the caller's own or that others may read.
/// Throws InputError naming the path.
std::string read_secret_file(const std::string& path);

/// Whether `given` equals `secret` (not empty), compared in a time that does not depend on where
/// they differ.
bool same_secret(const std::string& given, const std::string& secret);

/// Removes the file if it still holds `secret` (another broker may have replaced it).
void remove_secret_file(const std::string& path, const std::string& secret);

}  // namespace wavebroker::server
