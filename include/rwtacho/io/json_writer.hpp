// A small streaming JSON writer: objects, arrays, strings, numbers, booleans and null, with the
// separators and indentation chosen per container (the analyze JSON is a contract down to its
// layout, docs/analysis.md "Outputs"). It checks its own use: a value where a key is due, or an
// end without a begin, is a programming error and aborts with a message naming it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace rwtacho::io {

class JsonWriter {
 public:
  /// How a container lays out its members.
  enum class Layout {
    Lines,   ///< one member per line, indented two spaces per depth; ": " after a key
    Inline,  ///< one line, ", " between members and ": " after a key
    Compact  ///< one line, "," between members and ":" after a key
  };

  void beginObject(Layout layout);
  void endObject();
  void beginArray(Layout layout);
  void endArray();
  /// Members written until endSplice() use `layout`'s separators inside the current object; the
  /// first of them is separated from what came before by the object's own (a compact group of
  /// members inside an inline object).
  void beginSplice(Layout layout);
  void endSplice();

  /// The current Lines container ends on its own line even when it stays empty ("[\n  ]"): the
  /// analyze JSON's layout of the diagnosis array of a step without candidates.
  void endOnItsOwnLine();

  void key(const std::string& k);
  void string(const std::string& s);
  /// %.10g, or null when not finite.
  void number(double v);
  void integer(std::int64_t v);
  void boolean(bool b);
  void null();

  /// key() and a value in one call.
  void member(const std::string& k, const std::string& s) {
    key(k);
    string(s);
  }
  void member(const std::string& k, const char* s) {
    key(k);
    string(s);
  }
  void memberNumber(const std::string& k, double v) {
    key(k);
    number(v);
  }
  void memberInteger(const std::string& k, std::int64_t v) {
    key(k);
    integer(v);
  }
  void memberBool(const std::string& k, bool b) {
    key(k);
    boolean(b);
  }

  /// The text so far (complete once every container is ended).
  const std::string& text() const { return out_; }
  bool complete() const { return open_.empty() && wroteRoot_; }

  /// A JSON string literal of s (quotes, backslashes and control characters escaped).
  static std::string quote(const std::string& s);
  /// A JSON number: %.10g, or null when not finite.
  static std::string formatNumber(double v);

 private:
  struct Container {
    bool object;
    Layout layout;
    Layout sepLayout;  ///< the layout of the separators (a splice's, or the container's)
    int members = 0;
    int spliceFirst = -1;  ///< members count when the splice began (-1: no splice)
    bool keyDue = true;    ///< an object expects a key next
    bool ownLine = false;  ///< endOnItsOwnLine()
  };
  void beforeValue();
  void separator(Container& c);
  void begin(bool object, Layout layout, char open);
  void end(bool object, char close);
  [[noreturn]] static void misuse(const char* what);

  std::string out_;
  std::vector<Container> open_;
  bool wroteRoot_ = false;
};

}  // namespace rwtacho::io
