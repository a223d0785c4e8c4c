// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "support/run_command.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <string>
#include <vector>

namespace cordem {
namespace {

TEST(AtomicFile, WritesContentAndLeavesNoTemporary) {
  const auto dir = testing::scratch_dir("AtomicFile.Writes");
  write_file_atomic(dir / "a.txt", "hello\n");
  EXPECT_EQ(testing::slurp(dir / "a.txt"), "hello\n");
  int files = 0;
  for ([[maybe_unused]] auto& e : std::filesystem::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1);
}

TEST(AtomicFile, UncommittedFileIsNeverCreated) {
  const auto dir = testing::scratch_dir("AtomicFile.Uncommitted");
  {
    AtomicTextFile f(dir / "b.txt");
    f << "partial";
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "b.txt"));
}

TEST(AtomicFile, RemovesOnlyTheTemporariesOfProcessesThatAreGone) {
  const auto dir = testing::scratch_dir("AtomicFile.Stale");
  const std::string dead = std::to_string(testing::reaped_pid());
  const std::string alive = std::to_string(::getpid());
  for (const std::string& name : std::vector<std::string>{"cor.csv.tmp." + dead + ".3", "cor.csv.tmp." + alive + ".4", "cor.csv",
                                 "notes.tmp.txt", "x.tmp." + dead})
    write_file_atomic(dir / name, "x");
  EXPECT_TRUE(is_atomic_temporary(dir / ("cor.csv.tmp." + dead + ".3")));
  EXPECT_FALSE(is_atomic_temporary(dir / "notes.tmp.txt"));
  EXPECT_EQ(remove_stale_temporaries(dir), 1u);
  EXPECT_FALSE(std::filesystem::exists(dir / ("cor.csv.tmp." + dead + ".3")));
  // A living writer may be about to rename its temporary; names that only look alike are not ours.
  for (const std::string& name : std::vector<std::string>{"cor.csv.tmp." + alive + ".4", "cor.csv", "notes.tmp.txt", "x.tmp." + dead})
    EXPECT_TRUE(std::filesystem::exists(dir / name)) << name;
  EXPECT_EQ(remove_stale_temporaries(dir / "missing"), 0u);
}

TEST(InputError, FormatsPathLineKeyMessage) {
  InputError e("scene.toml", 12, "materials.maize.density", "must be positive");
  EXPECT_STREQ(e.what(), "scene.toml:12: materials.maize.density: must be positive");
  InputError no_line("x.csv", 0, "", "cannot open file");
  EXPECT_STREQ(no_line.what(), "x.csv: cannot open file");
}

}  // namespace
}  // namespace cordem
