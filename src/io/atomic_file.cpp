#include "rwtacho/io/atomic_file.hpp"

#include <cerrno>
#include <cstring>
#include <sys/stat.h>
#include <unistd.h>
#include <utility>

#include "rwtacho/io/interrupt_cleanup.hpp"
#include "rwtacho/io/staged_dir.hpp"
#include "rwtacho/io/unique_temporary.hpp"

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
  const std::string prefix = "." + baseOf(path_) + ".tmp.";
  removeStaleTemporaries(dirOf(path_), prefix);
  UniqueTemporary tmp = createUniqueTemporary(path_, dirOf(path_) + "/" + prefix, TemporaryKind::kFile);
  if (tmp.outcome != TemporaryOutcome::kCreated) {
    error_ = tmp.error;
    return;
  }
  signalSlot_ = tmp.slot;
  tmpPath_ = std::move(tmp.path);
  file_ = ::fdopen(tmp.fd, "w");  // allocates (slow under ASan): after the registration
  if (file_ == nullptr) {
    error_ = path_ + ": cannot open for writing (" + std::strerror(errno) + ")";
    ::close(tmp.fd);
    discard();
  }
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
