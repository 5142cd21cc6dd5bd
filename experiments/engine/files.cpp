#include "experiments/engine/files.hpp"

#include "experiments/workspace/workspace.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <cerrno>
#include <cstring>

namespace imubench::engine {

namespace {

/// Writes all of `content` to fd; false with errno set on any error (a full device: ENOSPC).
bool write_all(int fd, const std::string& content) {
  const char* p = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  return true;
}

[[noreturn]] void write_error(const std::string& what, const std::filesystem::path& path, int err) {
  throw std::runtime_error(fmt::format("{}: {} ({})", path.string(), what, std::strerror(err)));
}

}  // namespace

void write_file_atomic(const std::filesystem::path& path_in, const std::string& content) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path path = path_in;
  if (fs::is_symlink(fs::symlink_status(path, ec))) path = fs::weakly_canonical(path);  // write what the link points to
  const fs::file_status st = fs::status(path, ec);
  if (fs::is_directory(st)) throw std::runtime_error(path.string() + ": is a folder, not a file");
  if (fs::exists(st) && !fs::is_regular_file(st)) {  // a FIFO, a device, a socket: written to as it is, never replaced
    const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
    if (fd < 0) write_error("cannot open for writing", path, errno);
    const bool ok = write_all(fd, content);
    const int err = errno;
    if (::close(fd) != 0 && ok) write_error("write failed", path, errno);
    if (!ok) write_error("write failed", path, err);
    return;
  }
  if (path.has_parent_path()) fs::create_directories(path.parent_path());
  const fs::path tmp = path.string() + fmt::format(".tmp{}", static_cast<long>(::getpid()));
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) write_error("cannot write", tmp, errno);
  const bool ok = write_all(fd, content);
  const int err = errno;
  const bool closed = ::close(fd) == 0;
  const int close_err = errno;
  if (!ok || !closed) {
    fs::remove(tmp, ec);
    write_error("write failed", path, ok ? close_err : err);
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp);
    throw std::runtime_error(fmt::format("{}: cannot replace ({})", path.string(), ec.message()));
  }
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": cannot open");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string hash_hex(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return fmt::format("{:016x}", h);
}

std::string display_path(const std::string& path) { return imubench::display_path(path, Workspace::current()); }

}  // namespace imubench::engine
