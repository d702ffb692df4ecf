// The uniquely named temporary beside a target (include/rwtacho/io/unique_temporary.hpp): the
// first free STEM PID.N, a name that exists skipped and never overwritten, the file open for
// writing or the directory made, registered for the signal cleanup; other failures reported.
#include <cerrno>
#include <cstring>
#include <fstream>
#include <gtest/gtest.h>
#include <string>
#include <sys/stat.h>
#include <unistd.h>

#include "rwtacho/io/interrupt_cleanup.hpp"
#include "rwtacho/io/unique_temporary.hpp"
#include "scratch_dir.hpp"

namespace rwtacho::io {
namespace {

using testing::freshDir;
using testing::names;
using testing::slurp;

std::string pidName(const std::string& stem, int n) {
  return stem + std::to_string(::getpid()) + "." + std::to_string(n);
}

bool isDir(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

TEST(UniqueTemporary, AFileTakesTheFirstNameWithThePidAndIsOpenForWriting) {
  const std::string dir = freshDir("unique_first");
  const std::string stem = dir + "/.log.csv.tmp.";
  const UniqueTemporary t = createUniqueTemporary(dir + "/log.csv", stem, TemporaryKind::kFile);
  ASSERT_EQ(t.outcome, TemporaryOutcome::kCreated);
  EXPECT_EQ(t.error, "");
  EXPECT_EQ(t.path, pidName(stem, 0));
  EXPECT_GE(t.slot, 0);
  ASSERT_GE(t.fd, 0);
  EXPECT_EQ(::write(t.fd, "x", 1), 1);
  EXPECT_EQ(::close(t.fd), 0);
  EXPECT_EQ(slurp(t.path), "x");
  ::unlink(t.path.c_str());
  unregisterTemporary(t.slot);
}

TEST(UniqueTemporary, AFileNameThatExistsIsSkippedNotOverwritten) {
  const std::string dir = freshDir("unique_file_taken");
  const std::string stem = dir + "/.log.csv.tmp.";
  std::ofstream(pidName(stem, 0)) << "another writer's\n";
  ::mkdir(pidName(stem, 1).c_str(), 0755);  // a directory of that name is taken too
  const UniqueTemporary t = createUniqueTemporary(dir + "/log.csv", stem, TemporaryKind::kFile);
  ASSERT_EQ(t.outcome, TemporaryOutcome::kCreated);
  EXPECT_EQ(t.path, pidName(stem, 2));
  EXPECT_EQ(slurp(pidName(stem, 0)), "another writer's\n");
  EXPECT_TRUE(isDir(pidName(stem, 1)));
  EXPECT_EQ(names(dir).size(), 3U);
  ::close(t.fd);
  ::unlink(t.path.c_str());
  ::unlink(pidName(stem, 0).c_str());
  ::rmdir(pidName(stem, 1).c_str());
  unregisterTemporary(t.slot);
}

TEST(UniqueTemporary, ADirectoryNameThatExistsIsSkippedNotEmptied) {
  const std::string dir = freshDir("unique_dir_taken");
  const std::string stem = dir + "/.rwtacho-staging.";
  ::mkdir(pidName(stem, 0).c_str(), 0755);
  std::ofstream(pidName(stem, 0) + "/plot.png") << "kept\n";
  const UniqueTemporary t = createUniqueTemporary(dir, stem, TemporaryKind::kDirectory);
  ASSERT_EQ(t.outcome, TemporaryOutcome::kCreated);
  EXPECT_EQ(t.path, pidName(stem, 1));
  EXPECT_EQ(t.fd, -1);
  EXPECT_GE(t.slot, 0);
  EXPECT_TRUE(isDir(t.path));
  EXPECT_EQ(slurp(pidName(stem, 0) + "/plot.png"), "kept\n");
  ::rmdir(t.path.c_str());
  ::unlink((pidName(stem, 0) + "/plot.png").c_str());
  ::rmdir(pidName(stem, 0).c_str());
  unregisterTemporary(t.slot);
}

TEST(UniqueTemporary, AFailureOtherThanANameTakenIsReportedWithItsErrno) {
  const std::string dir = freshDir("unique_missing");
  const std::string target = dir + "/no-such-dir/x";
  for (const TemporaryKind kind : {TemporaryKind::kFile, TemporaryKind::kDirectory}) {
    const UniqueTemporary t = createUniqueTemporary(target, dir + "/no-such-dir/.x.tmp.", kind);
    EXPECT_EQ(t.outcome, TemporaryOutcome::kFailed);
    EXPECT_EQ(t.error, target +
                           (kind == TemporaryKind::kFile ? ": cannot open for writing ("
                                                         : ": cannot write into the directory (") +
                           std::strerror(ENOENT) + ")");
    EXPECT_EQ(t.errnoValue, ENOENT);
    EXPECT_EQ(t.fd, -1);
    EXPECT_EQ(t.slot, -1);
  }
  EXPECT_TRUE(names(dir).empty());
}

TEST(UniqueTemporary, WhenEveryNameIsTakenNothingIsCreated) {
  const std::string dir = freshDir("unique_all_taken");
  const std::string stem = dir + "/.t.";
  for (int n = 0; n < 1000; ++n) {
    std::ofstream(pidName(stem, n)) << n;
  }
  const UniqueTemporary t = createUniqueTemporary(dir + "/log.csv", stem, TemporaryKind::kFile);
  EXPECT_EQ(t.outcome, TemporaryOutcome::kAllTaken);
  EXPECT_EQ(t.error, dir + "/log.csv: cannot create a temporary file beside it");
  EXPECT_EQ(t.fd, -1);
  EXPECT_EQ(t.slot, -1);
  EXPECT_EQ(names(dir).size(), 1000U);
  EXPECT_EQ(slurp(pidName(stem, 999)), "999");
  for (int n = 0; n < 1000; ++n) {
    ::unlink(pidName(stem, n).c_str());
  }
}

}  // namespace
}  // namespace rwtacho::io
