// Atomic replacement of files (include/rwtacho/io/atomic_file.hpp): nothing already recorded is
// lost when a write fails or is abandoned, and no temporary file is left behind.
#include <dirent.h>
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>
#include <string>
#include <sys/stat.h>

#include "rwtacho/io/atomic_file.hpp"
#include "scratch_dir.hpp"

namespace rwtacho::io {
namespace {

using testing::freshDir;
using testing::slurp;

int entries(const std::string& dir) { return static_cast<int>(testing::names(dir).size()); }

TEST(AtomicFileWriter, CommitReplacesTheFile) {
  const std::string dir = freshDir("atomic_commit");
  const std::string path = dir + "/log.csv";
  std::ofstream(path) << "old\n";
  {
    AtomicFileWriter w(path);
    ASSERT_EQ(w.error(), "");
    std::fputs("new\n", w.file());
    EXPECT_EQ(slurp(path), "old\n") << "the target is untouched until commit";
    EXPECT_EQ(entries(dir), 2) << "target and temporary";
    EXPECT_EQ(w.commit(), "");
  }
  EXPECT_EQ(slurp(path), "new\n");
  EXPECT_EQ(entries(dir), 1);
}

TEST(AtomicFileWriter, AbandonedWriteKeepsTheOldFileAndLeavesNoDebris) {
  const std::string dir = freshDir("atomic_abandon");
  const std::string path = dir + "/log.csv";
  std::ofstream(path) << "recorded\n";
  {
    AtomicFileWriter w(path);
    std::fputs("half a log", w.file());
  }  // destroyed without commit
  EXPECT_EQ(slurp(path), "recorded\n");
  EXPECT_EQ(entries(dir), 1);
  {
    AtomicFileWriter w(path);
    w.discard();
    EXPECT_NE(w.commit(), "");
  }
  EXPECT_EQ(slurp(path), "recorded\n");
}

TEST(AtomicFileWriter, CreatesANewFileWithNormalPermissions) {
  const std::string dir = freshDir("atomic_new");
  const std::string path = dir + "/new.csv";
  AtomicFileWriter w(path);
  std::fputs("x", w.file());
  ASSERT_EQ(w.commit(), "");
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_NE(st.st_mode & S_IRGRP, 0U) << "not the 0600 of a mkstemp file";
}

TEST(AtomicFileWriter, ErrorsNameThePath) {
  EXPECT_EQ(
      AtomicFileWriter("/nonexistent/dir/x.csv").error().rfind("/nonexistent/dir/x.csv: cannot open for writing", 0),
      0U);
  EXPECT_EQ(AtomicFileWriter(::testing::TempDir()).error(), ::testing::TempDir() + ": is a directory");
  EXPECT_EQ(AtomicFileWriter("").error(), "'': not a file name");
  AtomicFileWriter bad("/nonexistent/dir/x.csv");
  EXPECT_EQ(bad.file(), nullptr);
  EXPECT_NE(bad.commit(), "");
}

}  // namespace
}  // namespace rwtacho::io
