// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
#include "core/atomic_file.hpp"

#include "core/error.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <mutex>
#include <set>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

namespace cordem {

namespace {

constexpr std::string_view kTemporaryMark = ".tmp.";

// The writer's PID of a temporary's name NAME.tmp.PID.N.
std::optional<long> temporary_owner(const std::string& name) {
  const auto mark = name.rfind(kTemporaryMark);
  if (mark == std::string::npos || mark == 0) return std::nullopt;
  const std::string rest = name.substr(mark + kTemporaryMark.size());
  const auto dot = rest.find('.');
  const auto all_digits = [](std::string_view s) {
    return !s.empty() && s.size() < 19 &&
           std::all_of(s.begin(), s.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; });
  };
  if (dot == std::string::npos || !all_digits(rest.substr(0, dot)) || !all_digits(rest.substr(dot + 1)))
    return std::nullopt;
  return std::stol(rest.substr(0, dot));
}

bool process_exists(long pid) {
  if (pid <= 0) return false;
  return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

}  // namespace

bool is_atomic_temporary(const std::filesystem::path& path) {
  return temporary_owner(path.filename().string()).has_value();
}

std::size_t remove_stale_temporaries(const std::filesystem::path& dir) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return 0;
  std::vector<std::filesystem::path> stale;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const auto owner = temporary_owner(entry.path().filename().string());
    if (owner && entry.is_regular_file() && !process_exists(*owner)) stale.push_back(entry.path());
  }
  for (const auto& p : stale) std::filesystem::remove(p, ec);  // gone already is fine
  return stale.size();
}

std::filesystem::path temporary_path_for(const std::filesystem::path& path) {
  static std::atomic<unsigned long> counter{0};
  return path.string() + fmt::format("{}{}.{}", kTemporaryMark, static_cast<long>(::getpid()), counter++);
}

void prepare_output_folder(const std::filesystem::path& dir) {
  static std::mutex mutex;
  static std::set<std::string> prepared;
  const std::filesystem::path folder = dir.empty() ? std::filesystem::path(".") : dir;
  std::filesystem::create_directories(folder);
  std::error_code ec;
  const std::filesystem::path key = std::filesystem::weakly_canonical(folder, ec);
  const std::lock_guard lock(mutex);
  if (prepared.insert(ec ? folder.string() : key.string()).second) remove_stale_temporaries(folder);
}

namespace {

void write_all(int fd, std::string_view content, const std::filesystem::path& shown) {
  const char* data = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(fmt::format("{}: write failed: {}", shown.string(), std::strerror(errno)));
    }
    data += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 && errno != EINVAL)
    throw std::runtime_error(fmt::format("{}: fsync failed: {}", shown.string(), std::strerror(errno)));
}

// Closes a descriptor on every path out, and unlinks a named temporary unless it was renamed.
struct TemporaryGuard {
  int fd = -1;
  std::filesystem::path named;
  ~TemporaryGuard() {
    if (fd >= 0) ::close(fd);
    if (!named.empty()) ::unlink(named.c_str());
  }
};

// The content in an unnamed file of the folder, linked under tmp once complete; false where the file system
// (or a missing /proc) does not allow it, with nothing created.
bool write_unnamed_then_link(const std::filesystem::path& folder, const std::filesystem::path& tmp,
                             std::string_view content, TemporaryGuard& guard) {
  const int fd = ::open(folder.c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0644);
  if (fd < 0) return false;
  guard.fd = fd;
  write_all(fd, content, tmp);
  const std::string self = fmt::format("/proc/self/fd/{}", fd);
  if (::linkat(AT_FDCWD, self.c_str(), AT_FDCWD, tmp.c_str(), AT_SYMLINK_FOLLOW) != 0) {
    ::close(fd);
    guard.fd = -1;
    return false;
  }
  guard.named = tmp;
  return true;
}

}  // namespace

void write_file_atomic(const std::filesystem::path& path, std::string_view content) {
  const std::filesystem::path folder = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  prepare_output_folder(folder);
  const std::filesystem::path tmp = temporary_path_for(path);
  TemporaryGuard guard;
  if (!write_unnamed_then_link(folder, tmp, content, guard)) {
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) throw std::runtime_error(fmt::format("{}: cannot create: {}", tmp.string(), std::strerror(errno)));
    guard.fd = fd;
    guard.named = tmp;
    write_all(fd, content, tmp);
  }
  ::close(guard.fd);
  guard.fd = -1;
  if (::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error(fmt::format("{}: rename failed: {}", path.string(), std::strerror(errno)));
  guard.named.clear();
}

void AtomicTextFile::commit() { write_file_atomic(path_, buffer_.str()); }

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), 0, "", "cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace cordem
