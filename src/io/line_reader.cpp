#include "rwtacho/io/line_reader.hpp"

namespace rwtacho::io {

int LineReader::get() {
  if (npending_ > 0) {
    return pending_[--npending_];
  }
  if (text_ != nullptr) {
    return pos_ < text_->size() ? static_cast<unsigned char>((*text_)[pos_++]) : EOF;
  }
  return getc_unlocked(file_);
}

LineReader::Status LineReader::next(std::string& line) {
  line.clear();
  if (!started_) {
    started_ = true;
    // a UTF-8 byte order mark: EF BB BF
    const int b0 = get();
    if (b0 == 0xEF) {
      const int b1 = get();
      if (b1 == 0xBB) {
        const int b2 = get();
        if (b2 != 0xBF) {
          unget(b2);
          unget(b1);
          unget(b0);
        }
      } else {
        unget(b1);
        unget(b0);
      }
    } else {
      unget(b0);
    }
  }
  int c = get();
  if (c == EOF) {
    return (file_ != nullptr && std::ferror(file_) != 0) ? Status::ReadError : Status::End;
  }
  while (c != EOF && c != '\n' && c != '\r') {
    if (line.size() >= kMaxLineBytes) {
      return Status::TooLong;
    }
    line.push_back(static_cast<char>(c));
    c = get();
  }
  ended_ = c != EOF;
  if (c == '\r') {
    const int d = get();
    if (d != '\n' && d != EOF) {
      unget(d);
    }
  }
  if (c == EOF && file_ != nullptr && std::ferror(file_) != 0) {
    return Status::ReadError;
  }
  return Status::Line;
}

}  // namespace rwtacho::io
