#include "rwtacho/io/zip_archive.hpp"

#include <zlib.h>

#include "rwtacho/io/message_text.hpp"

namespace rwtacho::io {

namespace {

constexpr std::uint32_t kLocalSig = 0x04034b50U;
constexpr std::uint32_t kCentralSig = 0x02014b50U;
constexpr std::uint32_t kEndSig = 0x06054b50U;
constexpr std::size_t kEndSize = 22;
constexpr std::size_t kCentralSize = 46;
constexpr std::size_t kLocalSize = 30;
constexpr std::uint64_t kMaxMemberBytes = 1ULL << 32;  // 4 GiB: beyond that a capture needs ZIP64

std::uint32_t le16(const std::string& b, std::size_t at) {
  return static_cast<std::uint32_t>(static_cast<unsigned char>(b[at])) |
         static_cast<std::uint32_t>(static_cast<unsigned char>(b[at + 1])) << 8U;
}
std::uint32_t le32(const std::string& b, std::size_t at) { return le16(b, at) | le16(b, at + 2) << 16U; }

}  // namespace

std::string ZipArchive::open(std::string bytes, const std::string& name) {
  bytes_ = std::move(bytes);
  name_ = name;
  entries_.clear();
  const bool looksZip = bytes_.size() >= 4 && le32(bytes_, 0) == kLocalSig;
  // the end-of-central-directory record: the last 22 bytes, or earlier if a comment follows it
  std::size_t end = std::string::npos;
  if (bytes_.size() >= kEndSize) {
    const std::size_t lowest = bytes_.size() > kEndSize + 0xFFFFU ? bytes_.size() - kEndSize - 0xFFFFU : 0;
    for (std::size_t at = bytes_.size() - kEndSize + 1; at-- > lowest;) {
      if (le32(bytes_, at) == kEndSig && at + kEndSize + le16(bytes_, at + 20) == bytes_.size()) {
        end = at;
        break;
      }
    }
  }
  if (end == std::string::npos) {
    return looksZip ? name_ + ": truncated ZIP archive (its directory at the end of the file is missing)"
                    : name_ + ": not a ZIP archive (a sigrok session file .sr is one)";
  }
  const std::uint32_t count = le16(bytes_, end + 10);
  const std::uint32_t dirSize = le32(bytes_, end + 12);
  const std::uint32_t dirOffset = le32(bytes_, end + 16);
  if (le16(bytes_, end + 4) != 0 || le16(bytes_, end + 6) != 0 || count != le16(bytes_, end + 8)) {
    return name_ + ": multi-disk ZIP archives are not supported";
  }
  if (count == 0xFFFFU || dirOffset == 0xFFFFFFFFU) {
    return name_ + ": ZIP64 archives are not supported";
  }
  if (static_cast<std::uint64_t>(dirOffset) + dirSize > end) {
    return name_ + ": corrupt ZIP archive (the directory lies outside the file: truncated?)";
  }
  std::size_t at = dirOffset;
  for (std::uint32_t i = 0; i < count; ++i) {
    if (at + kCentralSize > end || le32(bytes_, at) != kCentralSig) {
      return name_ + ": corrupt ZIP archive (directory entry " + std::to_string(i + 1) + " of " +
             std::to_string(count) + " is damaged)";
    }
    Entry e;
    e.method = static_cast<std::uint16_t>(le16(bytes_, at + 10));
    e.crc = le32(bytes_, at + 16);
    e.compressedSize = le32(bytes_, at + 20);
    e.size = le32(bytes_, at + 24);
    const std::size_t nameLen = le16(bytes_, at + 28);
    const std::size_t extraLen = le16(bytes_, at + 30);
    const std::size_t commentLen = le16(bytes_, at + 32);
    e.localHeaderOffset = le32(bytes_, at + 42);
    if (at + kCentralSize + nameLen + extraLen + commentLen > end) {
      return name_ + ": corrupt ZIP archive (directory entry " + std::to_string(i + 1) + " runs past the directory)";
    }
    e.name = bytes_.substr(at + kCentralSize, nameLen);
    if (e.compressedSize == 0xFFFFFFFFU || e.size == 0xFFFFFFFFU || e.localHeaderOffset == 0xFFFFFFFFU) {
      return name_ + ": member " + forMessage(e.name) + " needs ZIP64, which is not supported";
    }
    entries_.push_back(e);
    at += kCentralSize + nameLen + extraLen + commentLen;
  }
  return "";
}

std::vector<std::string> ZipArchive::names() const {
  std::vector<std::string> v;
  v.reserve(entries_.size());
  for (const Entry& e : entries_) {
    v.push_back(e.name);
  }
  return v;
}

const ZipArchive::Entry* ZipArchive::find(const std::string& member) const {
  for (const Entry& e : entries_) {
    if (e.name == member) {
      return &e;
    }
  }
  return nullptr;
}

bool ZipArchive::has(const std::string& member) const { return find(member) != nullptr; }

std::string ZipArchive::extract(const std::string& member, std::string& out) const {
  out.clear();
  const std::string where = name_ + ": member " + forMessage(member) + ": ";
  const Entry* e = find(member);
  if (e == nullptr) {
    return where + "not in the archive";
  }
  const std::size_t at = static_cast<std::size_t>(e->localHeaderOffset);
  if (at + kLocalSize > bytes_.size() || le32(bytes_, at) != kLocalSig) {
    return where + "its local header is damaged (corrupt or truncated archive)";
  }
  const std::size_t data = at + kLocalSize + le16(bytes_, at + 26) + le16(bytes_, at + 28);
  if (data + e->compressedSize > bytes_.size()) {
    return where + "its data runs past the end of the file (truncated archive)";
  }
  if (e->size > kMaxMemberBytes) {
    return where + "larger than 4 GiB uncompressed";
  }
  const char* src = bytes_.data() + data;
  if (e->method == 0) {
    if (e->compressedSize != e->size) {
      return where + "stored member with different compressed and uncompressed sizes (corrupt archive)";
    }
    out.assign(src, static_cast<std::size_t>(e->size));
  } else if (e->method == 8) {
    // the output grows with what inflates, never to the claimed size up front: a corrupt or
    // hostile directory entry cannot make a 100-byte file allocate gigabytes
    z_stream z{};
    if (inflateInit2(&z, -MAX_WBITS) != Z_OK) {
      return where + "zlib could not start";
    }
    // zlib counts in uInt; members over 4 GiB were refused above
    z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(src));
    z.avail_in = static_cast<uInt>(e->compressedSize);
    const std::size_t claimed = static_cast<std::size_t>(e->size);
    std::size_t room = claimed < (std::size_t{1} << 16U) ? claimed : (std::size_t{1} << 16U);
    out.resize(room);
    int rc = Z_OK;
    for (;;) {  // bounded: each pass inflates into fresh room or ends the stream
      z.next_out = reinterpret_cast<Bytef*>(out.data()) + z.total_out;
      z.avail_out = static_cast<uInt>(room - z.total_out);
      rc = inflate(&z, Z_FINISH);
      if (rc != Z_BUF_ERROR || z.avail_out != 0U || room == claimed) {
        break;  // done, corrupt, or as long as recorded (a longer stream is corrupt below)
      }
      room = claimed - room < room ? claimed : 2U * room;
      out.resize(room);
    }
    const std::uint64_t produced = z.total_out;
    inflateEnd(&z);
    if (rc != Z_STREAM_END || produced != e->size) {
      out.clear();
      out.shrink_to_fit();
      return where + "corrupt compressed data (" +
             (rc == Z_DATA_ERROR  ? "invalid deflate stream"
              : rc == Z_BUF_ERROR ? "the stream ends early or is longer than recorded"
                                  : "zlib error " + std::to_string(rc)) +
             ")";
    }
  } else {
    return where + "compression method " + std::to_string(e->method) + " is not supported (stored or deflate only)";
  }
  const uLong crc =
      crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(out.data()), static_cast<uInt>(out.size()));
  if (static_cast<std::uint32_t>(crc) != e->crc) {
    out.clear();
    return where + "CRC-32 mismatch (corrupt archive)";
  }
  return "";
}

}  // namespace rwtacho::io
