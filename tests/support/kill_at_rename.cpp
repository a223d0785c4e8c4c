// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Preloaded into a cordem process by the kill tests (LD_PRELOAD): counts the renames that publish a
// write_file_atomic temporary (NAME.tmp.PID.N -> NAME) and SIGKILLs the process just before the one numbered
// CORDEM_TEST_KILL_AT_RENAME (1 = the first): the complete temporary is on disk, the final name still holds
// the old content or nothing. Without the variable, or past the last rename, the process runs normally.
#include <dlfcn.h>
#include <signal.h>

#include <atomic>
#include <cstdlib>
#include <cstring>

namespace {

using RenameFunction = int (*)(const char*, const char*);

long kill_at() {
  static const long at = [] {
    const char* v = std::getenv("CORDEM_TEST_KILL_AT_RENAME");
    return v ? std::strtol(v, nullptr, 10) : 0L;
  }();
  return at;
}

}  // namespace

extern "C" int rename(const char* from, const char* to) {
  static const auto real = reinterpret_cast<RenameFunction>(::dlsym(RTLD_NEXT, "rename"));
  static std::atomic<long> count{0};
  const bool publishes = std::strstr(from, ".tmp.") != nullptr;
  const long n = publishes ? ++count : 0;
  if (n != 0 && n == kill_at()) ::raise(SIGKILL);
  return real(from, to);
}
