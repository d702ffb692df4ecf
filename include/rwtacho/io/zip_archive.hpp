// Reading members of a ZIP archive held in memory: the container of sigrok session files (.sr).
// Only what such files use: one disk, no ZIP64, members stored or deflated (zlib). Every member
// is checked against its CRC-32; errors name the archive and what is wrong with it (not a ZIP
// archive, truncated, a corrupt member), never a crash.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace rwtacho::io {

class ZipArchive {
 public:
  /// Takes the whole file's bytes and reads its central directory. Returns "" or "NAME: problem".
  std::string open(std::string bytes, const std::string& name);
  /// Member names in directory order.
  std::vector<std::string> names() const;
  bool has(const std::string& member) const;
  /// The member's uncompressed content, CRC-checked. Returns "" or "NAME: member M: problem".
  std::string extract(const std::string& member, std::string& out) const;

 private:
  struct Entry {
    std::string name;
    std::uint16_t method = 0;
    std::uint32_t crc = 0;
    std::uint64_t compressedSize = 0;
    std::uint64_t size = 0;
    std::uint64_t localHeaderOffset = 0;
  };
  const Entry* find(const std::string& member) const;
  std::string bytes_;
  std::string name_;
  std::vector<Entry> entries_;
};

}  // namespace rwtacho::io
