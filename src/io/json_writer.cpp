// A small streaming JSON writer (see json_writer.hpp).
#include "rwtacho/io/json_writer.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace rwtacho::io {

namespace {

const char* memberSeparator(JsonWriter::Layout l) { return l == JsonWriter::Layout::Compact ? "," : ", "; }
const char* keySeparator(JsonWriter::Layout l) { return l == JsonWriter::Layout::Compact ? ":" : ": "; }

}  // namespace

void JsonWriter::misuse(const char* what) {
  std::fprintf(stderr, "JsonWriter misuse: %s\n", what);
  std::abort();
}

std::string JsonWriter::quote(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    switch (c) {
      case '"': o += "\\\""; break;
      case '\\': o += "\\\\"; break;
      case '\n': o += "\\n"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
          o += buf;
        } else {
          o += c;
        }
    }
  }
  return o + "\"";
}

std::string JsonWriter::formatNumber(double v) {
  if (!std::isfinite(v)) {
    return "null";
  }
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

void JsonWriter::separator(Container& c) {
  // the layout of this member's separator: a splice's first member keeps the container's own
  const Layout l = (c.spliceFirst >= 0 && c.members > c.spliceFirst) ? c.sepLayout : c.layout;
  if (l == Layout::Lines) {
    out_ += c.members > 0 ? ",\n" : "\n";
    out_.append(2 * open_.size(), ' ');
  } else if (c.members > 0) {
    out_ += memberSeparator(l);
  }
  ++c.members;
}

void JsonWriter::beforeValue() {
  if (open_.empty()) {
    if (wroteRoot_) {
      misuse("a second value at the top level");
    }
    wroteRoot_ = true;
    return;
  }
  Container& c = open_.back();
  if (c.object) {
    if (c.keyDue) {
      misuse("a value in an object where a key is due");
    }
    c.keyDue = true;
    return;
  }
  separator(c);
}

void JsonWriter::key(const std::string& k) {
  if (open_.empty() || !open_.back().object || !open_.back().keyDue) {
    misuse("a key outside an object, or two keys in a row");
  }
  Container& c = open_.back();
  separator(c);
  out_ += quote(k);
  out_ += keySeparator(c.sepLayout);
  c.keyDue = false;
}

void JsonWriter::begin(bool object, Layout layout, char open) {
  beforeValue();
  out_ += open;
  open_.push_back(Container{object, layout, layout});
}

void JsonWriter::end(bool object, char close) {
  if (open_.empty() || open_.back().object != object || (object && !open_.back().keyDue) ||
      open_.back().spliceFirst >= 0) {
    misuse(object ? "endObject without a matching beginObject (or after a key, or in a splice)"
                  : "endArray without a matching beginArray (or in a splice)");
  }
  const Container c = open_.back();
  open_.pop_back();
  if (c.layout == Layout::Lines && (c.members > 0 || c.ownLine)) {
    out_ += "\n";
    out_.append(2 * open_.size(), ' ');
  }
  out_ += close;
}

void JsonWriter::beginObject(Layout layout) { begin(true, layout, '{'); }
void JsonWriter::endObject() { end(true, '}'); }
void JsonWriter::beginArray(Layout layout) { begin(false, layout, '['); }
void JsonWriter::endArray() { end(false, ']'); }

void JsonWriter::endOnItsOwnLine() {
  if (open_.empty() || open_.back().layout != Layout::Lines) {
    misuse("endOnItsOwnLine outside a Lines container");
  }
  open_.back().ownLine = true;
}

void JsonWriter::beginSplice(Layout layout) {
  if (open_.empty() || !open_.back().object || open_.back().spliceFirst >= 0) {
    misuse("beginSplice outside an object, or inside a splice");
  }
  Container& c = open_.back();
  c.sepLayout = layout;
  c.spliceFirst = c.members;
}

void JsonWriter::endSplice() {
  if (open_.empty() || open_.back().spliceFirst < 0) {
    misuse("endSplice without beginSplice");
  }
  Container& c = open_.back();
  c.sepLayout = c.layout;
  c.spliceFirst = -1;
}

void JsonWriter::string(const std::string& s) {
  beforeValue();
  out_ += quote(s);
}

void JsonWriter::number(double v) {
  beforeValue();
  out_ += formatNumber(v);
}

void JsonWriter::integer(std::int64_t v) {
  beforeValue();
  out_ += std::to_string(v);
}

void JsonWriter::boolean(bool b) {
  beforeValue();
  out_ += b ? "true" : "false";
}

void JsonWriter::null() {
  beforeValue();
  out_ += "null";
}

}  // namespace rwtacho::io
