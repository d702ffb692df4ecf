// Lines of a text, read one at a time from a file or a string, so that a reader's memory is its
// data, not the file: LF, CRLF and lone CR all end a line, a UTF-8 byte order mark at the start
// is dropped, and a line longer than kMaxLineBytes stops the reader (a binary file without line
// ends must not be slurped into one string).
#pragma once

#include <cstddef>
#include <cstdio>
#include <string>

namespace rwtacho::io {

class LineReader {
 public:
  static constexpr std::size_t kMaxLineBytes = std::size_t{1} << 20;  // 1 MiB

  /// Reads `text` (borrowed: it must outlive the reader).
  explicit LineReader(const std::string& text) : text_(&text) {}
  /// Reads the open stream `f` (borrowed; the caller closes it).
  explicit LineReader(std::FILE* f) : file_(f) {}

  enum class Status { Line, End, TooLong, ReadError };
  /// The next line without its end. TooLong: the line has more than kMaxLineBytes bytes.
  Status next(std::string& line);
  /// After next() returned Line: whether that line had its line end (false: the text stopped
  /// inside it, e.g. a recording cut while writing its last line).
  bool lineEnded() const { return ended_; }

 private:
  int get();
  void unget(int c) { pending_[npending_++] = c; }
  const std::string* text_ = nullptr;
  std::FILE* file_ = nullptr;
  std::size_t pos_ = 0;
  int pending_[4] = {0, 0, 0, 0};
  int npending_ = 0;
  bool started_ = false;
  bool ended_ = false;
};

}  // namespace rwtacho::io
