// Command-line option parsing for the rwtacho subcommands: typed options, --help generated from
// the same table, and errors that name the option and the problem. No exceptions.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace rwtacho::cli {

class ArgParser {
 public:
  ArgParser(std::string command, std::string synopsis, std::string description);

  void flag(const std::string& name, const std::string& help, bool& target);
  void text(const std::string& name, const std::string& metavar, const std::string& help,
            std::optional<std::string>& target);
  void real(const std::string& name, const std::string& metavar, const std::string& help,
            std::optional<double>& target);
  void integer(const std::string& name, const std::string& metavar, const std::string& help,
               std::optional<std::int64_t>& target);
  void repeated(const std::string& name, const std::string& metavar, const std::string& help,
                std::vector<std::string>& target);
  void positional(const std::string& metavar, const std::string& help, std::optional<std::string>& target);
  /// Extra text printed at the end of --help (e.g. the effects list).
  void epilog(std::string text) { epilog_ = std::move(text); }

  enum class Result { Ok, Help, Error };
  /// Parses argv[first..]. On Help the help text is in message(); on Error the error.
  Result parse(int argc, char** argv, int first);
  const std::string& message() const { return message_; }
  std::string help() const;

 private:
  struct Opt {
    std::string name;
    std::string metavar;
    std::string help;
    std::function<std::string(const std::string&)> set;  // returns "" or an error
    bool takesValue;
    bool repeatable;
    bool seen = false;
  };
  std::string command_;
  std::string synopsis_;
  std::string description_;
  std::string epilog_;
  /// `word` is one of this parser's options (possibly with "=value"), or --help.
  bool isOption(const std::string& word) const;
  std::vector<Opt> opts_;
  std::vector<Opt> positionals_;
  std::string message_;
};

/// "rwtacho <command>: <message>" on stderr; returns the exit code for usage errors (2).
int usageError(const std::string& command, const std::string& message);

}  // namespace rwtacho::cli
