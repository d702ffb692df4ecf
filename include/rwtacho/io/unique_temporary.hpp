// One uniquely named temporary beside a target, for io::AtomicFileWriter (a file) and
// io::StagedDirectory (a directory): the first free name STEM PID.N (N = 0..999), created
// exclusively (O_EXCL, mkdir) so that a name that exists is skipped, never overwritten, and
// registered for the SIGINT/SIGTERM cleanup in the same CleanupWindow (io/interrupt_cleanup.hpp).
#pragma once

#include <string>

namespace rwtacho::io {

enum class TemporaryKind {
  kFile,       ///< open(O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666)
  kDirectory,  ///< mkdir(0777)
};

enum class TemporaryOutcome {
  kCreated,      ///< `path` exists and is registered in `slot`
  kInterrupted,  ///< a signal handler has started: nothing created
  kNoSlot,       ///< created, but the cleanup table was full: removed again
  kFailed,       ///< the creation failed with `errnoValue` (not EEXIST)
  kAllTaken,     ///< every one of the names exists
};

struct UniqueTemporary {
  TemporaryOutcome outcome = TemporaryOutcome::kAllTaken;
  std::string path;    ///< with kCreated: the temporary
  int fd = -1;         ///< with kCreated and kFile: its descriptor, open for writing (the caller closes it)
  int slot = -1;       ///< with kCreated: its registration (unregisterTemporary when it is gone)
  int errnoValue = 0;  ///< with kFailed
  /// "" with kCreated, else "TARGET: problem" in the writer's words (a file: "cannot open for
  /// writing (...)"; a directory: "cannot write into the directory (...)", ...).
  std::string error;
};

/// Creates the first free `stem` + PID + "." + N, N = 0..999; `stem` is the directory and the
/// name's start, e.g. "out/.log.csv.tmp." (removeStaleTemporaries("out", ".log.csv.tmp.") removes
/// what a killed process left under it). Each name is created and registered with SIGINT/SIGTERM
/// held off: a signal never finds it unregistered. `target` (the file or directory being written)
/// names the problem in `error`.
UniqueTemporary createUniqueTemporary(const std::string& target, const std::string& stem, TemporaryKind kind);

}  // namespace rwtacho::io
