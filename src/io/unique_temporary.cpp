// One uniquely named temporary beside a target, created and registered in one CleanupWindow.
#include "rwtacho/io/unique_temporary.hpp"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <utility>

#include "rwtacho/io/interrupt_cleanup.hpp"

namespace rwtacho::io {

namespace {

constexpr int kNamesToTry = 1000;

/// Creates `path` exclusively: a descriptor (file) or 0 (directory), or -1 with errno.
int createExclusive(const std::string& path, TemporaryKind kind) {
  if (kind == TemporaryKind::kFile) {
    return ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  }
  return ::mkdir(path.c_str(), 0777);
}

/// The problem an outcome other than kCreated is, in the words each writer has always used.
std::string problem(const UniqueTemporary& t, TemporaryKind kind) {
  const bool file = kind == TemporaryKind::kFile;
  switch (t.outcome) {
    case TemporaryOutcome::kCreated: return "";
    case TemporaryOutcome::kInterrupted:
      return file ? "not created, the run is being interrupted" : "not written, the run is being interrupted";
    case TemporaryOutcome::kNoSlot: return "too many files being written at once (no slot left for its signal cleanup)";
    case TemporaryOutcome::kFailed:
      return (file ? "cannot open for writing (" : "cannot write into the directory (") +
             std::string(std::strerror(t.errnoValue)) + ")";
    case TemporaryOutcome::kAllTaken:
      return file ? "cannot create a temporary file beside it" : "cannot create a staging directory in it";
  }
  return "";
}

/// Tries the names in turn; the outcome without its error text.
UniqueTemporary createFirstFree(const std::string& stem, TemporaryKind kind) {
  UniqueTemporary out;
  const std::string pidStem = stem + std::to_string(::getpid()) + ".";
  for (int attempt = 0; attempt < kNamesToTry; ++attempt) {
    std::string candidate = pidStem + std::to_string(attempt);  // built before the window: no allocation in it
    int made = -1;
    int madeErrno = 0;
    {
      const CleanupWindow window;
      if (!window.open()) {
        out.outcome = TemporaryOutcome::kInterrupted;
        return out;
      }
      made = createExclusive(candidate, kind);
      madeErrno = errno;
      if (made >= 0) {
        cleanupTestPoint(CleanupPoint::kCreated);
        out.slot = kind == TemporaryKind::kFile ? registerTemporary(candidate.c_str())
                                                : registerTemporaryDirectory(candidate.c_str());
        if (out.slot < 0) {
          if (kind == TemporaryKind::kFile) {
            ::close(made);
            ::unlink(candidate.c_str());
          } else {
            ::rmdir(candidate.c_str());
          }
        }
      }
    }
    if (made >= 0 && out.slot < 0) {
      out.outcome = TemporaryOutcome::kNoSlot;
      return out;
    }
    if (made >= 0) {
      out.outcome = TemporaryOutcome::kCreated;
      out.path = std::move(candidate);
      out.fd = kind == TemporaryKind::kFile ? made : -1;
      return out;
    }
    if (madeErrno != EEXIST) {
      out.outcome = TemporaryOutcome::kFailed;
      out.errnoValue = madeErrno;
      return out;
    }
  }
  out.outcome = TemporaryOutcome::kAllTaken;
  return out;
}

}  // namespace

UniqueTemporary createUniqueTemporary(const std::string& target, const std::string& stem, TemporaryKind kind) {
  UniqueTemporary out = createFirstFree(stem, kind);
  if (out.outcome != TemporaryOutcome::kCreated) {
    out.error = target + ": " + problem(out, kind);
  }
  return out;
}

}  // namespace rwtacho::io
