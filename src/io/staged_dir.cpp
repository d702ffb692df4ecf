#include "rwtacho/io/staged_dir.hpp"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>
#include <utility>

#include "rwtacho/io/interrupt_cleanup.hpp"
#include "rwtacho/io/unique_temporary.hpp"

namespace rwtacho::io {

namespace {

bool isDir(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

std::vector<std::string> entries(const std::string& dir) {
  std::vector<std::string> out;
  if (DIR* d = ::opendir(dir.c_str())) {
    while (const dirent* e = ::readdir(d)) {
      const std::string n = e->d_name;
      if (n != "." && n != "..") {
        out.push_back(n);
      }
    }
    ::closedir(d);
  }
  return out;
}

bool syncFile(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    return false;
  }
  const bool ok = ::fsync(fd) == 0;
  return ::close(fd) == 0 && ok;
}

}  // namespace

void removeStaleTemporaries(const std::string& dir, const std::string& prefix) {
  for (const std::string& n : entries(dir)) {
    if (n.compare(0, prefix.size(), prefix) != 0) {
      continue;
    }
    char* end = nullptr;
    const long pid = std::strtol(n.c_str() + prefix.size(), &end, 10);
    if (end == n.c_str() + prefix.size() || *end != '.' || pid <= 0 || pid == ::getpid()) {
      continue;
    }
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) {
      continue;  // alive (or not ours to judge): leave it
    }
    const std::string p = dir + "/" + n;
    if (isDir(p)) {
      for (const std::string& f : entries(p)) {
        ::unlink((p + "/" + f).c_str());
      }
      ::rmdir(p.c_str());
    } else {
      ::unlink(p.c_str());
    }
  }
}

StagedDirectory::StagedDirectory(std::string dir) : dir_(std::move(dir)) {
  if (dir_.empty()) {
    error_ = "'': not a directory name";
    return;
  }
  if (!isDir(dir_) && ::mkdir(dir_.c_str(), 0777) != 0 && !isDir(dir_)) {
    error_ = dir_ + ": cannot create the directory (" + std::strerror(errno) + ")";
    return;
  }
  if (!isDir(dir_)) {
    error_ = dir_ + ": not a directory";
    return;
  }
  removeStaleTemporaries(dir_, ".rwtacho-staging.");
  UniqueTemporary tmp = createUniqueTemporary(dir_, dir_ + "/.rwtacho-staging.", TemporaryKind::kDirectory);
  if (tmp.outcome != TemporaryOutcome::kCreated) {
    error_ = tmp.error;
    return;
  }
  signalSlot_ = tmp.slot;
  staging_ = std::move(tmp.path);
}

StagedDirectory::~StagedDirectory() {
  if (!committed_) {
    removeStaging();
  }
}

void StagedDirectory::removeStaging() {
  if (staging_.empty()) {
    return;
  }
  for (const std::string& f : entries(staging_)) {
    ::unlink((staging_ + "/" + f).c_str());
  }
  ::rmdir(staging_.c_str());
  unregisterTemporary(signalSlot_);
  signalSlot_ = -1;
}

void StagedDirectory::write(const std::string& name, const std::string& content) {
  if (!error_.empty()) {
    return;
  }
  const std::string p = staging_ + "/" + name;
  std::FILE* f = std::fopen(p.c_str(), "wb");
  if (f == nullptr) {
    error_ = dir_ + "/" + name + ": cannot open for writing (" + std::strerror(errno) + ")";
    return;
  }
  bool ok = std::fwrite(content.data(), 1, content.size(), f) == content.size();
  ok = std::fflush(f) == 0 && ok;
  ok = ::fsync(::fileno(f)) == 0 && ok;
  ok = std::fclose(f) == 0 && ok;
  if (!ok) {
    error_ = dir_ + "/" + name + ": write failed (disk full?); the files in " + dir_ + " are unchanged";
    return;
  }
  names_.push_back(name);
}

void StagedDirectory::adopt(const std::string& name) {
  if (error_.empty()) {
    names_.push_back(name);
  }
}

std::string StagedDirectory::commit() {
  if (!error_.empty()) {
    return error_;
  }
  for (const std::string& n : names_) {
    if (!syncFile(staging_ + "/" + n)) {
      error_ = dir_ + "/" + n + ": cannot sync to disk; the files in " + dir_ + " are unchanged";
      return error_;
    }
  }
  // the paths are built first: no allocation while SIGINT/SIGTERM are held off
  std::vector<std::pair<std::string, std::string>> moves;
  for (const std::string& n : names_) {
    moves.emplace_back(staging_ + "/" + n, dir_ + "/" + n);
  }
  // all renamed before a signal is let in: an interrupted commit leaves all the old files or all the new
  std::size_t failed = moves.size();
  int renameErrno = 0;
  {
    const CleanupWindow window;
    for (std::size_t i = 0; i < moves.size() && failed == moves.size(); ++i) {
      if (::rename(moves[i].first.c_str(), moves[i].second.c_str()) != 0) {
        failed = i;
        renameErrno = errno;
      } else {
        cleanupTestPoint(CleanupPoint::kRenamed);
      }
    }
  }
  if (failed < moves.size()) {
    error_ = dir_ + "/" + names_[failed] + ": cannot replace the file (" + std::strerror(renameErrno) + ")";
    return error_;
  }
  committed_ = true;
  removeStaging();
  return "";
}

}  // namespace rwtacho::io
