#pragma once
// Files that a peer names (a replay record, an FNPF record) belong to the operator: they are
// read only under the directories the operator names (--data-dir) and written only under
// --output-dir (PROTOCOL.md §9). A name from the network is relative, has no "..", resolves
// beneath its directory without following a link out of it (openat2 RESOLVE_BENEATH), opens
// without blocking (O_NONBLOCK: a FIFO cannot hold the broker), must be a regular file, and a
// new file is created exclusively (an existing file is never truncated).
// The operator's own command line (`wavebroker sample`, the SPH programs) is `trusted`: its
// paths are taken as given, still refused when they are not regular files.

#include <cstdint>
#include <string>
#include <vector>

namespace wavebroker {

struct FileAccess {
  bool trusted = true;                 ///< paths as given (the operator's command line)
  std::vector<std::string> read_dirs;  ///< untrusted names resolve beneath one of these
  std::string write_dir;               ///< untrusted new files are created beneath this
};

/// An open file. path() names it for libraries that take a path (/proc/self/fd/N: the very file
/// that was checked, whatever happens to its name afterwards); name() is what the user gave.
class OpenedFile {
 public:
  OpenedFile(int fd, std::string name);
  ~OpenedFile();
  OpenedFile(OpenedFile&& other) noexcept;
  OpenedFile& operator=(OpenedFile&&) = delete;
  OpenedFile(const OpenedFile&) = delete;
  OpenedFile& operator=(const OpenedFile&) = delete;

  int fd() const { return fd_; }
  std::string path() const { return "/proc/self/fd/" + std::to_string(fd_); }
  const std::string& name() const { return name_; }

 private:
  int fd_ = -1;
  std::string name_;
};

/// Opens `name` for reading (see the header comment); at most max_bytes long. Throws
/// InputError "<key>: ..." that never quotes the file's contents.
OpenedFile open_for_reading(const FileAccess& access, const std::string& name,
                            const std::string& key, std::uintmax_t max_bytes);

/// Creates `name` for writing: under write_dir, exclusively, mode 0644 (trusted: as given,
/// replacing an existing file as a command line's output does). Throws InputError "<key>: ...".
OpenedFile create_for_writing(const FileAccess& access, const std::string& name, const std::string& key);

/// Throws InputError "<key>: ..." unless `name` is a relative path without "." or ".."
/// components, empty components or control characters, of at most 255 bytes.
void check_relative_name(const std::string& name, const std::string& key);

}  // namespace wavebroker
