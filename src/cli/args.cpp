#include "args.hpp"

#include <cstdio>
#include <sstream>

#include "rwtacho/io/numbers.hpp"

namespace rwtacho::cli {

ArgParser::ArgParser(std::string command, std::string synopsis, std::string description)
    : command_(std::move(command)), synopsis_(std::move(synopsis)), description_(std::move(description)) {}

void ArgParser::flag(const std::string& name, const std::string& help, bool& target) {
  opts_.push_back(Opt{name, "", help,
                      [&target](const std::string&) {
                        target = true;
                        return std::string();
                      },
                      false, false});
}

void ArgParser::text(const std::string& name, const std::string& metavar, const std::string& help,
                     std::optional<std::string>& target) {
  opts_.push_back(Opt{name, metavar, help,
                      [&target](const std::string& v) {
                        target = v;
                        return std::string();
                      },
                      true, false});
}

void ArgParser::real(const std::string& name, const std::string& metavar, const std::string& help,
                     std::optional<double>& target) {
  opts_.push_back(Opt{name, metavar, help,
                      [&target, name](const std::string& v) {
                        double x = 0.0;
                        if (!io::parseReal(v, x)) {
                          return name + ": '" + v + "' is not a number";
                        }
                        target = x;
                        return std::string();
                      },
                      true, false});
}

void ArgParser::integer(const std::string& name, const std::string& metavar, const std::string& help,
                        std::optional<std::int64_t>& target) {
  opts_.push_back(Opt{name, metavar, help,
                      [&target, name](const std::string& v) {
                        std::int64_t x = 0;
                        if (!io::parseInteger(v, x)) {
                          return name + ": '" + v + "' is not an integer";
                        }
                        target = x;
                        return std::string();
                      },
                      true, false});
}

void ArgParser::repeated(const std::string& name, const std::string& metavar, const std::string& help,
                         std::vector<std::string>& target) {
  opts_.push_back(Opt{name, metavar, help,
                      [&target](const std::string& v) {
                        target.push_back(v);
                        return std::string();
                      },
                      true, true});
}

void ArgParser::positional(const std::string& metavar, const std::string& help, std::optional<std::string>& target) {
  positionals_.push_back(Opt{metavar, metavar, help,
                             [&target](const std::string& v) {
                               target = v;
                               return std::string();
                             },
                             true, false});
}

bool ArgParser::isOption(const std::string& word) const {
  const std::string name = word.substr(0, word.find('='));
  if (name == "--help" || name == "-h") {
    return true;
  }
  for (const Opt& o : opts_) {
    if (o.name == name) {
      return true;
    }
  }
  return false;
}

ArgParser::Result ArgParser::parse(int argc, char** argv, int first) {
  std::size_t nextPositional = 0;
  for (int i = first; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      message_ = help();
      return Result::Help;
    }
    if (a.rfind("--", 0) == 0) {
      std::string value;
      bool inlineValue = false;
      const auto eq = a.find('=');
      if (eq != std::string::npos) {
        value = a.substr(eq + 1);
        a = a.substr(0, eq);
        inlineValue = true;
      }
      Opt* opt = nullptr;
      for (Opt& o : opts_) {
        if (o.name == a) {
          opt = &o;
        }
      }
      if (opt == nullptr) {
        message_ = "unknown option '" + a + "' (see rwtacho " + command_ + " --help)";
        return Result::Error;
      }
      if (opt->seen && !opt->repeatable) {
        message_ = "option " + a + " given twice";
        return Result::Error;
      }
      opt->seen = true;
      if (opt->takesValue && !inlineValue) {
        if (i + 1 >= argc || isOption(argv[i + 1])) {
          // "--rpm --out x.csv": the value is missing, not "--out"
          message_ = "option " + a + " needs a value " + opt->metavar;
          return Result::Error;
        }
        value = argv[++i];
      } else if (!opt->takesValue && inlineValue) {
        message_ = "option " + a + " takes no value";
        return Result::Error;
      }
      const std::string err = opt->set(value);
      if (!err.empty()) {
        message_ = err;
        return Result::Error;
      }
      continue;
    }
    if (nextPositional >= positionals_.size()) {
      message_ = "unexpected argument '" + a + "' (see rwtacho " + command_ + " --help)";
      return Result::Error;
    }
    (void)positionals_[nextPositional++].set(a);
  }
  return Result::Ok;
}

std::string ArgParser::help() const {
  std::ostringstream o;
  o << "usage: rwtacho " << command_ << " " << synopsis_ << "\n\n" << description_ << "\n";
  if (!positionals_.empty()) {
    o << "\narguments:\n";
    for (const Opt& p : positionals_) {
      o << "  " << p.metavar << "\n      " << p.help << "\n";
    }
  }
  o << "\noptions:\n";
  for (const Opt& p : opts_) {
    o << "  " << p.name << (p.metavar.empty() ? "" : " " + p.metavar) << (p.repeatable ? "  (repeatable)" : "")
      << "\n      " << p.help << "\n";
  }
  o << "  --help\n      show this help\n";
  if (!epilog_.empty()) {
    o << "\n" << epilog_;
  }
  return o.str();
}

int usageError(const std::string& command, const std::string& message) {
  std::fprintf(stderr, "rwtacho %s: error: %s\n", command.c_str(), message.c_str());
  return 2;
}

}  // namespace rwtacho::cli
