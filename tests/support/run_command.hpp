// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Test helper: runs the cordem executable (or any shell command) and captures output and exit status.
#pragma once

#include <fcntl.h>
#include <sys/types.h>
#include <unistd.h>

#include <array>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>
#include <sys/wait.h>

namespace cordem::testing {

struct CommandResult {
  int exit_code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

inline std::filesystem::path cordem_binary() { return std::filesystem::path(CORDEM_BINARY_DIR) / "bin" / "cordem"; }
inline std::filesystem::path source_dir() { return std::filesystem::path(CORDEM_SOURCE_DIR); }

/// A fresh empty folder under the build tree, unique per test name.
inline std::filesystem::path scratch_dir(const std::string& name) {
  auto dir = std::filesystem::path(CORDEM_BINARY_DIR) / "test-scratch" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// Writes text to p (bytes as given) and returns p, so a test can name the file it just made.
inline std::filesystem::path write(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Runs `command` through /bin/sh; stderr is captured through a temporary file.
inline CommandResult run_shell(const std::string& command) {
  CommandResult r;
  auto err_path = std::filesystem::temp_directory_path() /
                  ("cordem-test-err-" + std::to_string(::getpid()) + "-" + std::to_string(std::rand()));
  const std::string full = command + " 2>" + err_path.string();
  FILE* pipe = ::popen(full.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf{};
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) r.out.append(buf.data(), n);
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.err = slurp(err_path);
  std::filesystem::remove(err_path);
  return r;
}

/// Runs cordem with the given argument string (already shell-quoted where needed).
inline CommandResult run_cordem(const std::string& args) { return run_shell(cordem_binary().string() + " " + args); }

/// Starts cordem in the background with stdout and stderr discarded; returns its pid (the shell execs cordem, so
/// signals sent to the pid reach cordem itself). Reap it with waitpid.
inline pid_t spawn_cordem(const std::string& args) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    ::dup2(null, 2);
    const std::string cmd = "exec " + cordem_binary().string() + " " + args;
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}

/// Starts cordem in the background with stderr to `err_path` (stdout discarded); with ignore_sigchld the
/// process starts with SIGCHLD ignored, a disposition exec keeps. Reap it with waitpid.
inline pid_t spawn_cordem_logged(const std::string& args, const std::filesystem::path& err_path,
                                 bool ignore_sigchld = false) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (ignore_sigchld) ::signal(SIGCHLD, SIG_IGN);
    const int null = ::open("/dev/null", O_WRONLY);
    const int err = ::open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(null, 1);
    ::dup2(err, 2);
    const std::string cmd = "exec " + cordem_binary().string() + " " + args;
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}

/// The PIDs of the living children of `parent` (from /proc/PID/stat: the field after the state is the ppid).
inline std::vector<pid_t> children_of(pid_t parent) {
  std::vector<pid_t> out;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator("/proc", ec)) {
    const std::string name = entry.path().filename().string();
    if (name.empty() || name.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::string stat = slurp(entry.path() / "stat");
    const auto close = stat.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(stat.substr(close + 1));
    std::string state;
    long ppid = 0;
    if (rest >> state >> ppid && ppid == parent && state != "Z") out.push_back(static_cast<pid_t>(std::stol(name)));
  }
  return out;
}

/// The PID of a process that has exited and been reaped: what a killed writer's temporaries carry.
inline long reaped_pid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  int status = 0;
  ::waitpid(child, &status, 0);
  return static_cast<long>(child);
}

}  // namespace cordem::testing
