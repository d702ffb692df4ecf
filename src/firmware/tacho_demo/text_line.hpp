// A fixed-capacity text line built from integers and literals (no printf: newlib's stdio
// allocates its buffers on the heap). Overflow truncates and is remembered, never overruns.
#pragma once

#include <cstdint>

namespace rwtacho::demo {

class TextLine {
 public:
  static constexpr std::uint32_t kCapacity = 192U;

  TextLine& text(const char* s);
  TextLine& u32(std::uint32_t v);
  TextLine& i32(std::int32_t v);
  TextLine& hex(std::uint32_t v);
  /// `key=value ` (the telemetry's field syntax).
  TextLine& field(const char* key, std::uint32_t v) { return text(key).text("=").u32(v).text(" "); }

  const char* data() const { return buf_; }
  std::uint32_t size() const { return n_; }
  bool truncated() const { return truncated_; }

 private:
  void put(char c);
  char buf_[kCapacity] = {};
  std::uint32_t n_ = 0U;
  bool truncated_ = false;
};

}  // namespace rwtacho::demo
