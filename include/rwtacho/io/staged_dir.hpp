// Writing a set of files into a directory (the analysis plots) so that a crash, a kill or a full
// disk never leaves a truncated file there and never damages the files already in it: everything
// is written into a staging directory inside the target (DIR/.rwtacho-staging.PID.N), checked,
// synced, and only then renamed into DIR file by file (each replacement atomic, as
// io/atomic_file.hpp does for one file; SIGINT/SIGTERM are held off until the last rename, so an
// interrupted commit leaves all the old files or all the new). SIGINT/SIGTERM remove the staging
// directory (io/interrupt_cleanup.hpp); staging left by a killed process (SIGKILL) is removed by
// the next run in the same directory.
#pragma once

#include <sstream>
#include <string>
#include <vector>

namespace rwtacho::io {

class StagedDirectory {
 public:
  /// Creates DIR (one level) if missing and the staging directory inside it. Check error().
  explicit StagedDirectory(std::string dir);
  /// Removes the staging directory and what is in it, unless commit() succeeded.
  ~StagedDirectory();
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;

  /// "" or "DIR: problem".
  const std::string& error() const { return error_; }
  const std::string& dir() const { return dir_; }
  const std::string& staging() const { return staging_; }

  /// Writes `content` to the staging file `name`, checked to the last byte. The first error is
  /// kept in error() (later writes are then skipped).
  void write(const std::string& name, const std::string& content);
  /// Marks a file another program wrote into staging() (e.g. gnuplot's PNGs) for commit().
  void adopt(const std::string& name);

  /// Renames every staged file into DIR. Returns "" or the error (then nothing more is moved).
  std::string commit();

  /// A text file built in memory and written to staging when it goes out of scope.
  class File {
   public:
    File(StagedDirectory& d, std::string name) : d_(d), name_(std::move(name)) {}
    ~File() { d_.write(name_, text_.str()); }
    File(const File&) = delete;
    File& operator=(const File&) = delete;
    template <typename T>
    File& operator<<(const T& v) {
      text_ << v;
      return *this;
    }

   private:
    StagedDirectory& d_;
    std::string name_;
    std::ostringstream text_;
  };

 private:
  void removeStaging();
  std::string dir_;
  std::string staging_;
  std::vector<std::string> names_;
  std::string error_;
  bool committed_ = false;
  int signalSlot_ = -1;  ///< io/interrupt_cleanup.hpp: removed if SIGINT/SIGTERM ends the run
};

/// Removes leftovers of killed processes in `dir`: entries whose name starts with `prefix` and
/// continues with "PID." where PID is a process that no longer exists (a live PID is never
/// touched). Directories are emptied (one level) and removed.
void removeStaleTemporaries(const std::string& dir, const std::string& prefix);

}  // namespace rwtacho::io
