#include "server/control_secret.hpp"

#include <fcntl.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "common/input_error.hpp"

namespace wavebroker::server {
namespace {

std::string parent_of(const std::string& path) {
  const auto parent = std::filesystem::path(path).parent_path();
  return parent.empty() ? "." : parent.string();
}

// The directory must be the caller's (or root's) and closed to writing by others, so nobody
// else can replace the file in it.
void check_private_dir(const std::string& dir, const std::string& path) {
  struct stat st {};
  if (::stat(dir.c_str(), &st) != 0) {
    throw InputError("control secret " + path + ": its directory cannot be used: " + std::strerror(errno));
  }
  if (!S_ISDIR(st.st_mode)) throw InputError("control secret " + path + ": " + dir + " is not a directory");
  if ((st.st_uid != ::geteuid() && st.st_uid != 0) || (st.st_mode & (S_IWGRP | S_IWOTH))) {
    throw InputError("control secret " + path + ": " + dir +
                     " may be written by others; choose a private directory (--secret-file)");
  }
}

}  // namespace

std::string new_control_secret() {
  unsigned char bytes[32];
  std::size_t got = 0;
  while (got < sizeof bytes) {
    const ssize_t n = ::getrandom(bytes + got, sizeof bytes - got, 0);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("no random bytes for the control secret: ") + std::strerror(errno));
    }
    got += static_cast<std::size_t>(n);
  }
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (unsigned char b : bytes) {
    out += hex[b >> 4];
    out += hex[b & 15];
  }
  return out;
}

std::string default_secret_path(std::uint16_t port) {
  const std::string name = "port-" + std::to_string(port) + ".secret";
  if (const char* run = std::getenv("XDG_RUNTIME_DIR"); run && *run && std::filesystem::is_directory(run)) {
    return std::string(run) + "/wavebroker/" + name;
  }
  if (const char* home = std::getenv("HOME"); home && *home && std::filesystem::is_directory(home)) {
    return std::string(home) + "/.wavebroker/" + name;
  }
  // write_secret_file creates it 0700 and refuses it when someone else made it first.
  return "/tmp/wavebroker-" + std::to_string(::geteuid()) + "/" + name;
}

void write_secret_file(const std::string& path, const std::string& secret) {
  const std::string dir = parent_of(path);
  if (::mkdir(dir.c_str(), 0700) != 0 && errno != EEXIST) {
    throw InputError("control secret " + path + ": cannot create " + dir + ": " + std::strerror(errno));
  }
  check_private_dir(dir, path);
  const std::string tmp = path + ".new." + std::to_string(::getpid());
  ::unlink(tmp.c_str());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0600);
  if (fd < 0) throw InputError("control secret " + path + ": cannot create " + tmp + ": " + std::strerror(errno));
  const std::string text = secret + "\n";
  const bool written = ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size()) &&
                       ::fsync(fd) == 0;
  ::close(fd);
  if (!written || ::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    throw InputError("control secret " + path + ": cannot write it: " + std::strerror(e));
  }
}

std::string read_secret_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    throw InputError("control secret " + path + ": cannot read it (" + std::strerror(errno) +
                     "); is the broker running on this port as this user? Else give --secret-file");
  }
  struct stat st {};
  const bool ok = ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size <= 1024;
  if (!ok || st.st_uid != ::geteuid() || (st.st_mode & 077)) {
    ::close(fd);
    throw InputError("control secret " + path + ": not a small file of yours that only you can read; "
                     "refused");
  }
  char buf[1025] = {};
  const ssize_t n = ::read(fd, buf, sizeof buf - 1);
  ::close(fd);
  std::string s(buf, n > 0 ? static_cast<std::size_t>(n) : 0);
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
  if (s.empty()) throw InputError("control secret " + path + ": the file is empty");
  return s;
}

bool same_secret(const std::string& given, const std::string& secret) {
  unsigned char diff = given.size() == secret.size() ? 0 : 1;
  for (std::size_t i = 0; i < given.size(); ++i) {
    diff |= static_cast<unsigned char>(given[i] ^ secret[i % std::max<std::size_t>(secret.size(), 1)]);
  }
  return diff == 0 && !secret.empty();
}

void remove_secret_file(const std::string& path, const std::string& secret) {
  try {
    if (read_secret_file(path) == secret) ::unlink(path.c_str());
  } catch (const InputError&) {
  }
}

}  // namespace wavebroker::server
