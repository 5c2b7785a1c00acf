#include "common/file_access.hpp"

#include <fcntl.h>
#include <linux/openat2.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "common/format.hpp"
#include "common/input_error.hpp"

namespace wavebroker {
namespace {

constexpr std::size_t kMaxNameBytes = 255;

// openat2 with RESOLVE_BENEATH: no absolute paths, no ".." above dir_fd, no symlink that leads
// out of it, no /proc magic links. Linux >= 5.6; older kernels get ENOSYS and the caller refuses.
int open_beneath(int dir_fd, const std::string& name, int flags, mode_t mode) {
  open_how how{};
  how.flags = static_cast<std::uint64_t>(flags) | O_CLOEXEC;
  how.mode = (flags & O_CREAT) ? mode : 0;
  how.resolve = RESOLVE_BENEATH | RESOLVE_NO_MAGICLINKS;
  return static_cast<int>(::syscall(SYS_openat2, dir_fd, name.c_str(), &how, sizeof how));
}

std::string why(int err) {
  switch (err) {
    case ENOENT: return "no such file";
    case EEXIST: return "the file exists already (files named by a client are never replaced)";
    case EXDEV: return "the name leads out of the directory (through a link or \"..\")";
    case ELOOP: return "the name leads through a link that is not allowed";
    case EACCES:
    case EPERM: return "permission denied";
    case ENOSYS: return "this kernel has no openat2 (Linux >= 5.6 is needed to open client-named files safely)";
    default: return std::strerror(err);
  }
}

int open_dir(const std::string& dir, const std::string& key) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) throw InputError(key + ": the operator's directory " + excerpt(dir, 256) + " cannot be opened: " + why(errno));
  return fd;
}

void require_regular(int fd, const std::string& shown, const std::string& key, std::uintmax_t max_bytes) {
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int e = errno;
    ::close(fd);
    throw InputError(key + ": " + shown + ": " + why(e));
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    throw InputError(key + ": " + shown + " is not a regular file (no pipes, devices or directories)");
  }
  if (static_cast<std::uintmax_t>(st.st_size) > max_bytes) {
    ::close(fd);
    throw InputError(key + ": " + shown + " has " + std::to_string(st.st_size) + " bytes, more than the " +
                     std::to_string(max_bytes) + " accepted");
  }
  // O_NONBLOCK has no effect on a regular file; cleared so that later readers see a plain fd.
  const int fl = ::fcntl(fd, F_GETFL);
  if (fl >= 0) ::fcntl(fd, F_SETFL, fl & ~O_NONBLOCK);
}

}  // namespace

OpenedFile::OpenedFile(int fd, std::string name) : fd_(fd), name_(std::move(name)) {}
OpenedFile::~OpenedFile() {
  if (fd_ >= 0) ::close(fd_);
}
OpenedFile::OpenedFile(OpenedFile&& other) noexcept : fd_(other.fd_), name_(std::move(other.name_)) {
  other.fd_ = -1;
}

void check_relative_name(const std::string& name, const std::string& key) {
  if (name.empty()) throw InputError(key + ": empty file name");
  if (name.size() > kMaxNameBytes) {
    throw InputError(key + ": the file name has " + std::to_string(name.size()) + " bytes, at most " +
                     std::to_string(kMaxNameBytes) + " are accepted");
  }
  if (name.front() == '/') {
    throw InputError(key + ": " + excerpt(name) + " is absolute; name a file relative to the broker's "
                     "--data-dir (reading) or --output-dir (writing)");
  }
  for (unsigned char c : name) {
    if (c < 0x20 || c == 0x7f) throw InputError(key + ": the file name holds a control character");
  }
  std::size_t begin = 0;
  while (begin <= name.size()) {
    const std::size_t end = std::min(name.find('/', begin), name.size());
    const std::string part = name.substr(begin, end - begin);
    if (part.empty() || part == "." || part == "..") {
      throw InputError(key + ": " + excerpt(name) + " has an empty, \".\" or \"..\" component; "
                       "name a file beneath the operator's directory");
    }
    begin = end + 1;
  }
}

OpenedFile open_for_reading(const FileAccess& access, const std::string& name, const std::string& key,
                            std::uintmax_t max_bytes) {
  const int flags = O_RDONLY | O_NONBLOCK | O_NOCTTY;
  if (access.trusted) {
    const int fd = ::open(name.c_str(), flags | O_CLOEXEC);
    if (fd < 0) throw InputError(key + ": " + excerpt(name, 256) + ": cannot open for reading: " + why(errno));
    require_regular(fd, excerpt(name, 256), key, max_bytes);
    return {fd, name};
  }
  if (access.read_dirs.empty()) {
    throw InputError(key + ": this broker reads no files named by clients; its operator allows it "
                     "with --data-dir DIR (the files are then named relative to DIR)");
  }
  check_relative_name(name, key);
  int last_error = ENOENT;
  for (const std::string& dir : access.read_dirs) {
    const int dir_fd = open_dir(dir, key);
    const int fd = open_beneath(dir_fd, name, flags, 0);
    const int err = errno;
    ::close(dir_fd);
    if (fd >= 0) {
      require_regular(fd, excerpt(name), key, max_bytes);
      return {fd, name};
    }
    if (err != ENOENT) last_error = err;
  }
  throw InputError(key + ": " + excerpt(name) + " cannot be read beneath the broker's --data-dir: " +
                   why(last_error));
}

OpenedFile create_for_writing(const FileAccess& access, const std::string& name, const std::string& key) {
  if (access.trusted) {
    const int fd = ::open(name.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOCTTY | O_NONBLOCK, 0644);
    if (fd < 0) throw InputError(key + ": " + excerpt(name, 256) + ": cannot create: " + why(errno));
    require_regular(fd, excerpt(name, 256), key, UINTMAX_MAX);
    return {fd, name};
  }
  if (access.write_dir.empty()) {
    throw InputError(key + ": this broker writes no files named by clients; its operator allows it "
                     "with --output-dir DIR (the files are then named relative to DIR)");
  }
  check_relative_name(name, key);
  const int dir_fd = open_dir(access.write_dir, key);
  const int fd = open_beneath(dir_fd, name, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_NOCTTY, 0644);
  const int err = errno;
  ::close(dir_fd);
  if (fd < 0) throw InputError(key + ": " + excerpt(name) + " cannot be created beneath the broker's --output-dir: " + why(err));
  return {fd, name};
}

}  // namespace wavebroker
