// The io tests' scratch files: a directory of their own under gtest's TempDir, a file's text, and
// the names a directory holds (debris checks).
#pragma once

#include <dirent.h>
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <vector>

namespace rwtacho::io::testing {

inline std::string freshDir(const std::string& name) {
  const std::string d = ::testing::TempDir() + "/" + name;
  ::mkdir(d.c_str(), 0755);
  return d;
}

inline std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Every entry of `dir` but "." and "..".
inline std::vector<std::string> names(const std::string& dir) {
  std::vector<std::string> out;
  DIR* d = ::opendir(dir.c_str());
  while (const dirent* e = ::readdir(d)) {
    const std::string n = e->d_name;
    if (n != "." && n != "..") {
      out.push_back(n);
    }
  }
  ::closedir(d);
  return out;
}

}  // namespace rwtacho::io::testing
