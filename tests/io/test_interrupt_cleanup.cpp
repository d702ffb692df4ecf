// SIGINT/SIGTERM during a write (include/rwtacho/io/interrupt_cleanup.hpp): whenever the signal
// lands, the process dies of it, the targets are as they were (or wholly replaced, if the signal came
// after the replacement) and no temporary file or staging directory is left behind. Each case runs
// in a forked child with the real handlers, which a test hook (setCleanupTestHook) signals at one
// exact point: on the thread in the window (raise), or from another thread while the window's
// thread waits (the kernel may hand a process signal to any thread, e.g. an analysis fit worker).
#include <dirent.h>
#include <fstream>
#include <functional>
#include <gtest/gtest.h>
#include <signal.h>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <sys/wait.h>
#include <thread>
#include <time.h>
#include <unistd.h>
#include <vector>

#include "rwtacho/io/atomic_file.hpp"
#include "rwtacho/io/interrupt_cleanup.hpp"
#include "rwtacho/io/staged_dir.hpp"
#include "scratch_dir.hpp"

namespace rwtacho::io {
namespace {

using testing::freshDir;
using testing::names;
using testing::slurp;

void put(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

/// The temporaries and staging directories in `dir` (names starting with '.').
std::string debris(const std::string& dir) {
  std::string out;
  for (const std::string& n : names(dir)) {
    out += n[0] == '.' ? n + " " : "";
  }
  return out;
}

/// Removes what a failed case left, so that the next case starts clean.
void clearDebris(const std::string& dir) {
  for (const std::string& n : names(dir)) {
    const std::string p = dir + "/" + n;
    struct stat st {};
    if (n[0] != '.' || ::lstat(p.c_str(), &st) != 0) {
      continue;
    }
    if (S_ISDIR(st.st_mode)) {
      for (const std::string& f : names(p)) {
        ::unlink((p + "/" + f).c_str());
      }
      ::rmdir(p.c_str());
    } else {
      ::unlink(p.c_str());
    }
  }
}

void sleepMs(long ms) {
  timespec t{ms / 1000, (ms % 1000) * 1000000L};
  ::nanosleep(&t, nullptr);
}

// The child's hook: signals once, at the chosen point.
CleanupPoint gPoint = CleanupPoint::kCreated;
int gSignal = SIGTERM;
bool gFromOtherThread = false;
int gSkip = 0;  // occurrences of gPoint to let pass first
bool gFired = false;

void signalAtPoint(CleanupPoint p) {
  if (p != gPoint || gFired || gSkip-- > 0) {
    return;
  }
  gFired = true;
  if (gFromOtherThread) {
    ::kill(::getpid(), gSignal);  // only the idle thread accepts it; this thread stays in the window
    sleepMs(100);
  } else {
    ::raise(gSignal);
  }
}

struct Case {
  CleanupPoint point;
  int skip;
  bool otherThread;
};

std::string describe(const Case& c, int sig) {
  static const char* const kPoints[] = {"created", "filling", "renamed", "unlinked"};
  return std::string(sig == SIGTERM ? "SIGTERM" : "SIGINT") + " at " + kPoints[static_cast<int>(c.point)] +
         (c.skip > 0 ? " (#" + std::to_string(c.skip + 1) + ")" : "") +
         (c.otherThread ? ", taken by another thread" : ", on the writing thread");
}

/// Runs `work` in a child with the handlers installed and the hook armed; returns "" if the child
/// died of `sig`, else what happened.
std::string runChild(const Case& c, int sig, const std::function<void()>& work) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    removeTemporariesOnInterrupt();
    gPoint = c.point;
    gSignal = sig;
    gFromOtherThread = c.otherThread;
    gSkip = c.skip;
    if (c.otherThread) {
      std::thread([] {
        for (;;) {
          ::pause();
        }
      }).detach();
      sigset_t s;
      sigemptyset(&s);
      sigaddset(&s, SIGINT);
      sigaddset(&s, SIGTERM);
      ::pthread_sigmask(SIG_BLOCK, &s, nullptr);
    }
    setCleanupTestHook(signalAtPoint);
    work();
    sleepMs(3000);  // a pending signal has long been delivered by now
    ::_exit(gFired ? 3 : 4);
  }
  int status = 0;
  for (int i = 0; i < 1000 && ::waitpid(pid, &status, WNOHANG) == 0; ++i) {
    sleepMs(10);
  }
  if (::waitpid(pid, &status, WNOHANG) == 0) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, &status, 0);
    return "the child hung";
  }
  if (WIFSIGNALED(status) && WTERMSIG(status) == sig) {
    return "";
  }
  if (WIFEXITED(status)) {
    return WEXITSTATUS(status) == 4 ? "the hook never fired" : "the child survived the signal";
  }
  return "the child died of signal " + std::to_string(WTERMSIG(status));
}

const Case kNoHook = {CleanupPoint::kCreated, 1 << 30, false};  // the work signals itself

const Case kWriterCases[] = {
    {CleanupPoint::kCreated, 0, false},  {CleanupPoint::kCreated, 0, true},  {CleanupPoint::kFilling, 0, false},
    {CleanupPoint::kFilling, 0, true},   {CleanupPoint::kRenamed, 0, false}, {CleanupPoint::kRenamed, 0, true},
    {CleanupPoint::kUnlinked, 0, false}, {CleanupPoint::kUnlinked, 0, true},
};

TEST(InterruptCleanup, ASignalAnywhereInAFileWriteLeavesTheTargetAndNoTemporary) {
  const std::string dir = freshDir("interrupt_writer");
  const std::string path = dir + "/log.csv";
  for (const Case& c : kWriterCases) {
    for (const int sig : {SIGTERM, SIGINT}) {
      put(path, "old\n");
      const std::string how = runChild(c, sig, [&] {
        AtomicFileWriter w(path);
        if (w.file() == nullptr) {
          ::_exit(5);  // "the child survived the signal": the writer failed
        }
        std::fputs("new\n", w.file());
        if (c.point == CleanupPoint::kRenamed) {
          w.commit();
        } else if (c.point == CleanupPoint::kUnlinked) {
          w.discard();
        }
      });
      const std::string what = describe(c, sig);
      EXPECT_EQ(how, "") << what;
      EXPECT_EQ(debris(dir), "") << what << ": temporary files left behind";
      clearDebris(dir);
      // after the rename the new content is the target; before it, the old one stays
      EXPECT_EQ(slurp(path), c.point == CleanupPoint::kRenamed ? "new\n" : "old\n") << what;
    }
  }
}

TEST(InterruptCleanup, ASignalWhileStagingLeavesTheDirectoryAsItWas) {
  const std::string dir = freshDir("interrupt_staged");
  // created (before registration), filling its slot, after a write into staging, between two of
  // the commit's renames: the plots are all old or all new, and no staging directory is left
  const Case cases[] = {
      {CleanupPoint::kCreated, 0, false}, {CleanupPoint::kCreated, 0, true},  {CleanupPoint::kFilling, 0, false},
      {CleanupPoint::kFilling, 0, true},  {CleanupPoint::kRenamed, 0, false}, {CleanupPoint::kRenamed, 0, true},
  };
  for (const Case& c : cases) {
    for (const int sig : {SIGTERM, SIGINT}) {
      put(dir + "/a.dat", "old a\n");
      put(dir + "/b.dat", "old b\n");
      const std::string how = runChild(c, sig, [&] {
        StagedDirectory s(dir);
        s.write("a.dat", "new a\n");
        s.write("b.dat", "new b\n");
        if (c.point == CleanupPoint::kRenamed) {
          s.commit();
        }
      });
      const std::string what = describe(c, sig);
      EXPECT_EQ(how, "") << what;
      EXPECT_EQ(debris(dir), "") << what << ": staging left behind";
      clearDebris(dir);
      const std::string a = slurp(dir + "/a.dat");
      const std::string b = slurp(dir + "/b.dat");
      EXPECT_EQ(a.substr(0, 4), b.substr(0, 4)) << what << ": a mix of old and new plots: " << a << b;
    }
  }
}

TEST(InterruptCleanup, ASignalAfterTheStagedWritesRemovesTheStaging) {
  const std::string dir = freshDir("interrupt_staged_written");
  for (const int sig : {SIGTERM, SIGINT}) {
    put(dir + "/a.dat", "old a\n");
    const std::string how = runChild(kNoHook, sig, [&] {
      StagedDirectory s(dir);
      s.write("a.dat", "new a\n");
      s.write("b.dat", "new b\n");
      ::raise(sig);  // e.g. while gnuplot draws into the staging directory
    });
    EXPECT_EQ(how, "");
    EXPECT_EQ(debris(dir), "") << (sig == SIGTERM ? "SIGTERM" : "SIGINT") << ": staging left behind";
    clearDebris(dir);
    EXPECT_EQ(slurp(dir + "/a.dat"), "old a\n");
  }
}

TEST(InterruptCleanup, AForkedChildSignalledBeforeItsExecLeavesTheParentsTemporaries) {
  const std::string dir = freshDir("interrupt_fork");
  const std::string path = dir + "/log.csv";
  put(path, "old\n");
  const std::string how = runChild(kNoHook, SIGTERM, [&] {
    AtomicFileWriter w(path);
    std::fputs("new\n", w.file());
    const pid_t child = ::fork();  // as the plots fork gnuplot: the handlers are inherited until the exec
    if (child == 0) {
      ::raise(SIGTERM);
      ::_exit(0);
    }
    int status = 0;
    ::waitpid(child, &status, 0);
    if (!WIFSIGNALED(status) || w.commit() != "") {
      ::_exit(6);  // "the child survived the signal"
    }
    ::raise(SIGTERM);
  });
  EXPECT_EQ(how, "") << "the forked child removed its parent's temporary, the commit failed";
  EXPECT_EQ(slurp(path), "new\n");
  EXPECT_EQ(debris(dir), "");
}

TEST(InterruptCleanup, AWriterThatCannotBeRegisteredFailsInsteadOfRiskingDebris) {
  const std::string dir = freshDir("interrupt_full");
  std::vector<int> taken;
  for (int i = 0; i < 1000; ++i) {
    const int slot = registerTemporary("/nonexistent/placeholder");
    if (slot < 0) {
      break;
    }
    taken.push_back(slot);
  }
  ASSERT_GT(taken.size(), 0U);
  ASSERT_LT(taken.size(), 1000U);
  {
    AtomicFileWriter w(dir + "/x.csv");
    EXPECT_NE(w.error().find("x.csv: too many files being written at once"), std::string::npos) << w.error();
    EXPECT_EQ(w.file(), nullptr);
    EXPECT_EQ(debris(dir), "");
    StagedDirectory s(dir + "/plots");
    EXPECT_NE(s.error().find("too many files being written at once"), std::string::npos) << s.error();
    EXPECT_EQ(debris(dir + "/plots"), "");
  }
  for (const int slot : taken) {
    unregisterTemporary(slot);
  }
  AtomicFileWriter w(dir + "/x.csv");
  EXPECT_EQ(w.error(), "") << "the slots are free again";
}

}  // namespace
}  // namespace rwtacho::io
