// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Crash-safe output: content goes to a temporary file in the same folder, fsync'ed, then renamed,
// so a final name never holds a truncated file.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>

namespace cordem {

/// Writes content to path atomically; throws std::runtime_error on I/O failure. The content is written to an
/// unnamed file (O_TMPFILE) that only gets its temporary name, NAME.tmp.PID.N, just before the rename, so a kill
/// while it is written leaves nothing; where the file system has no unnamed files it is written under that name.
/// The first write of a process into a folder removes the temporaries that killed writers left there
/// (prepare_output_folder), so no command leaves them behind for long.
void write_file_atomic(const std::filesystem::path& path, std::string_view content);

/// A unique temporary name beside path for this process: NAME.tmp.PID.N.
std::filesystem::path temporary_path_for(const std::filesystem::path& path);

/// Creates dir if needed and, the first time this process writes into it, removes its stale temporaries
/// (remove_stale_temporaries). Every writer of output files calls it before writing into a folder.
void prepare_output_folder(const std::filesystem::path& dir);

/// Removes the temporaries that write_file_atomic left in dir (not its subfolders) when its process was
/// killed: names NAME.tmp.PID.N whose process no longer exists. A living process's temporaries stay, as
/// it may be writing them now. Returns how many were removed.
std::size_t remove_stale_temporaries(const std::filesystem::path& dir);

/// Whether a file name is one of write_file_atomic's temporaries (NAME.tmp.PID.N).
bool is_atomic_temporary(const std::filesystem::path& path);

/// Collects text in memory and writes it atomically on commit().
/// Without commit() nothing is written (an interrupted run leaves no partial file).
class AtomicTextFile {
 public:
  explicit AtomicTextFile(std::filesystem::path path) : path_(std::move(path)) {}
  std::ostringstream& stream() { return buffer_; }
  template <class T>
  AtomicTextFile& operator<<(const T& value) {
    buffer_ << value;
    return *this;
  }
  void commit();
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  std::ostringstream buffer_;
};

/// Reads a whole file; throws InputError naming the path if it cannot be opened.
std::string read_file(const std::filesystem::path& path);

}  // namespace cordem
