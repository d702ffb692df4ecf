// libFuzzer target: the CLI argument parser (src/cli/args.hpp) with one option of every kind, as
// the subcommands declare them. The input is the argument list, one argument per line. Accepted
// arguments must round-trip: the parsed values, written back as a canonical argument list
// (--name=value, repeats in order, positionals last), parse to the same values. Rejected ones must
// get an error that names the option or quotes the argument at fault.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "args.hpp"
#include "fuzz_check.hpp"
#include "rwtacho/io/numbers.hpp"

namespace {

struct Values {
  bool flag = false;
  std::optional<std::string> text;
  std::optional<double> real;
  std::optional<std::int64_t> integer;
  std::vector<std::string> repeated;
  std::optional<std::string> first;
  std::optional<std::string> second;
  bool operator==(const Values& o) const {
    return flag == o.flag && text == o.text && real == o.real && integer == o.integer && repeated == o.repeated &&
           first == o.first && second == o.second;
  }
};

const char* const kNames[] = {"--flag", "--text", "--real", "--integer", "--effect"};

rwtacho::cli::ArgParser::Result parse(const std::vector<std::string>& args, Values& v, std::string& message) {
  rwtacho::cli::ArgParser ap("fuzz", "[options] FIRST [SECOND]", "fuzz target");
  ap.flag("--flag", "a flag", v.flag);
  ap.text("--text", "T", "a text", v.text);
  ap.real("--real", "X", "a number", v.real);
  ap.integer("--integer", "N", "an integer", v.integer);
  ap.repeated("--effect", "E", "repeatable", v.repeated);
  ap.positional("FIRST", "first", v.first);
  ap.positional("SECOND", "second", v.second);
  std::vector<std::string> storage{"rwtacho", "fuzz"};
  storage.insert(storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& s : storage) {
    argv.push_back(s.data());
  }
  argv.push_back(nullptr);
  const auto r = ap.parse(static_cast<int>(storage.size()), argv.data(), 2);
  message = ap.message();
  return r;
}

std::string exact(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> args;
  std::string cur;
  for (std::size_t i = 0; i < size; ++i) {
    if (data[i] == '\n') {
      args.push_back(cur);
      cur.clear();
    } else if (data[i] != '\0') {  // argv strings cannot hold NUL
      cur.push_back(static_cast<char>(data[i]));
    }
  }
  if (!cur.empty()) {
    args.push_back(cur);
  }
  if (args.size() > 64) {
    return 0;
  }
  Values v;
  std::string message;
  const auto r = parse(args, v, message);
  using R = rwtacho::cli::ArgParser::Result;
  if (r == R::Help) {
    FUZZ_CHECK(message.find("usage: rwtacho fuzz") == 0, "help without usage line");
    return 0;
  }
  if (r == R::Error) {
    bool named = false;
    for (const std::string& a : args) {
      const std::string shown = a.rfind("--", 0) == 0 ? a.substr(0, a.find('=')) : a;  // "--name=value": the name
      named = named || message.find("'" + shown + "'") != std::string::npos;
    }
    for (const char* n : kNames) {
      named = named || message.find(n) != std::string::npos;
    }
    FUZZ_CHECK(named, "error names no option and no argument: " + message);
    return 0;
  }
  // canonical argument list
  std::vector<std::string> canon;
  if (v.flag) {
    canon.push_back("--flag");
  }
  if (v.text) {
    canon.push_back("--text=" + *v.text);
  }
  if (v.real) {
    canon.push_back("--real=" + exact(*v.real));
  }
  if (v.integer) {
    canon.push_back("--integer=" + std::to_string(*v.integer));
  }
  for (const std::string& e : v.repeated) {
    canon.push_back("--effect=" + e);
  }
  if (v.first) {
    FUZZ_CHECK(v.first->rfind("--", 0) != 0, "a positional that looks like an option: " + *v.first);
    canon.push_back(*v.first);
  }
  if (v.second) {
    canon.push_back(*v.second);
  }
  Values w;
  std::string message2;
  const auto r2 = parse(canon, w, message2);
  FUZZ_CHECK(r2 == R::Ok, "canonical arguments rejected: " + message2);
  FUZZ_CHECK(w == v, "values changed in the round trip");
  return 0;
}
