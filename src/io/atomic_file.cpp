#include "rwtacho/io/atomic_file.hpp"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "rwtacho/io/interrupt_cleanup.hpp"
#include "rwtacho/io/staged_dir.hpp"

namespace rwtacho::io {

namespace {
std::string dirOf(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
}
std::string baseOf(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}
}  // namespace

AtomicFileWriter::AtomicFileWriter(std::string path) : path_(std::move(path)) {
  struct stat st {};
  if (!path_.empty() && ::stat(path_.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) {
    error_ = path_ + ": is a directory";
    return;
  }
  if (path_.empty() || path_.back() == '/') {
    error_ = "'" + path_ + "': not a file name";
    return;
  }
  removeStaleTemporaries(dirOf(path_), "." + baseOf(path_) + ".tmp.");
  const std::string stem = dirOf(path_) + "/." + baseOf(path_) + ".tmp." + std::to_string(::getpid()) + ".";
  for (int attempt = 0; attempt < 1000; ++attempt) {
    const std::string candidate = stem + std::to_string(attempt);
    int fd = -1;
    int openErrno = 0;
    {
      // created and registered with SIGINT/SIGTERM held off: a signal never finds it unregistered
      const CleanupWindow window;
      if (!window.open()) {
        error_ = path_ + ": not created, the run is being interrupted";
        return;
      }
      fd = ::open(candidate.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
      openErrno = errno;
      if (fd >= 0) {
        cleanupTestPoint(CleanupPoint::kCreated);
        signalSlot_ = registerTemporary(candidate.c_str());
        if (signalSlot_ < 0) {
          ::close(fd);
          ::unlink(candidate.c_str());
        }
      }
    }
    if (fd >= 0 && signalSlot_ < 0) {
      error_ = path_ + ": too many files being written at once (no slot left for its signal cleanup)";
      return;
    }
    if (fd >= 0) {
      tmpPath_ = candidate;
      file_ = ::fdopen(fd, "w");  // allocates (slow under ASan): after the registration
      if (file_ == nullptr) {
        error_ = path_ + ": cannot open for writing (" + std::strerror(errno) + ")";
        ::close(fd);
        discard();
      }
      return;
    }
    if (openErrno != EEXIST) {
      error_ = path_ + ": cannot open for writing (" + std::strerror(openErrno) + ")";
      return;
    }
  }
  error_ = path_ + ": cannot create a temporary file beside it";
}

AtomicFileWriter::~AtomicFileWriter() { discard(); }

void AtomicFileWriter::discard() {
  if (file_ != nullptr) {
    std::fclose(file_);
    file_ = nullptr;
  }
  const CleanupWindow window;
  if (!tmpPath_.empty()) {
    ::unlink(tmpPath_.c_str());
    tmpPath_.clear();
    cleanupTestPoint(CleanupPoint::kUnlinked);
  }
  unregisterTemporary(signalSlot_);
  signalSlot_ = -1;
}

std::string AtomicFileWriter::commit() {
  if (!error_.empty()) {
    return error_;
  }
  if (file_ == nullptr) {
    return path_ + ": already committed or discarded";
  }
  bool ok = std::fflush(file_) == 0 && std::ferror(file_) == 0;
  ok = ok && ::fsync(::fileno(file_)) == 0;
  const int closed = std::fclose(file_);
  file_ = nullptr;
  if (!ok || closed != 0) {
    discard();
    return path_ + ": write failed (disk full?); the existing file is unchanged";
  }
  int renameErrno = 0;
  {
    const CleanupWindow window;
    if (::rename(tmpPath_.c_str(), path_.c_str()) == 0) {
      tmpPath_.clear();
      cleanupTestPoint(CleanupPoint::kRenamed);
      unregisterTemporary(signalSlot_);
      signalSlot_ = -1;
    } else {
      renameErrno = errno;
    }
  }
  if (renameErrno != 0) {
    discard();
    return path_ + ": cannot replace the file (" + std::strerror(renameErrno) + ")";
  }
  return "";
}

}  // namespace rwtacho::io
