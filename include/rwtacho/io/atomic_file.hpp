// Writing a file so that nothing already recorded is lost: the new content goes to a temporary
// file beside the target and replaces it (rename, atomic on POSIX) only once it is complete and
// flushed to disk. A failed or abandoned write leaves the old file untouched and no debris.
#pragma once

#include <cstdio>
#include <string>

namespace rwtacho::io {

class AtomicFileWriter {
 public:
  /// Creates the temporary file "DIR/.NAME.tmp.PID.N" (mode 0666 & ~umask, like fopen "w"),
  /// after removing such files of processes that no longer exist (a run killed by SIGKILL).
  /// Check error() before writing.
  explicit AtomicFileWriter(std::string path);
  /// Discards the temporary file unless commit() succeeded.
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  /// "" or "PATH: problem" (cannot create, is a directory, ...).
  const std::string& error() const { return error_; }
  /// The stream to write to (nullptr after an error or commit).
  std::FILE* file() { return file_; }
  const std::string& path() const { return path_; }

  /// Flushes, syncs and renames the temporary file over the target. Returns "" or an error (the
  /// target is then unchanged: "PATH: write failed (disk full?)").
  std::string commit();
  /// Removes the temporary file; the target is unchanged.
  void discard();

 private:
  std::string path_;
  std::string tmpPath_;
  std::FILE* file_ = nullptr;
  std::string error_;
  int signalSlot_ = -1;  ///< io/interrupt_cleanup.hpp: removed if SIGINT/SIGTERM ends the run
};

}  // namespace rwtacho::io
