// Command-line flags for the example programs: every flag known, typed, range-checked.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace heliguard::examples {

/// A bad command line: the programs print it with the usage and exit 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// `--name value` or `--name=value` flags, plus boolean `--name` switches.
class CommandLine {
 public:
  explicit CommandLine(std::string program) : program_(std::move(program)) {}

  void AddValue(const std::string& name, const std::string& default_value, const std::string& help) {
    flags_[name] = {default_value, default_value, help, false};
    order_.push_back(name);
  }
  void AddSwitch(const std::string& name, const std::string& help) {
    flags_[name] = {"false", "false", help, true};
    order_.push_back(name);
  }

  void Parse(int argc, char** argv) {
    for (int i = 1; i < argc; ++i) {
      std::string arg = argv[i];
      if (arg == "--help" || arg == "-h") throw UsageError("");
      if (arg.rfind("--", 0) != 0) {
        if (positional_name_.empty() || !positional_.empty()) throw UsageError("unexpected argument '" + arg + "'");
        positional_ = arg;
        continue;
      }
      std::string name = arg.substr(2), value;
      const auto eq = name.find('=');
      const bool inline_value = eq != std::string::npos;
      if (inline_value) value = name.substr(eq + 1), name = name.substr(0, eq);
      auto it = flags_.find(name);
      if (it == flags_.end()) throw UsageError("unknown flag --" + name);
      if (it->second.is_switch) {
        if (inline_value) throw UsageError("flag --" + name + " takes no value");
        it->second.value = "true";
        continue;
      }
      if (!inline_value) {
        if (i + 1 >= argc) throw UsageError("flag --" + name + " needs a value");
        value = argv[++i];
      }
      it->second.value = value;
    }
  }

  /// Takes one argument that is not a flag (a file name, say), shown as `name` in the usage.
  void AddPositional(const std::string& name, const std::string& help) {
    positional_name_ = name;
    positional_help_ = help;
  }
  /// The positional argument; throws UsageError if it was not given.
  const std::string& Positional() const {
    if (positional_.empty()) throw UsageError("no " + positional_name_ + " given");
    return positional_;
  }

  std::string String(const std::string& name) const { return flags_.at(name).value; }
  bool Switch(const std::string& name) const { return flags_.at(name).value == "true"; }

  /// The flag as a finite number in [lo, hi] (an exclusive bound when `open_lo`).
  double Number(const std::string& name, double lo, double hi, bool open_lo = false) const {
    const std::string& text = flags_.at(name).value;
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    const bool parsed = !text.empty() && end == text.c_str() + text.size();
    if (!parsed || !std::isfinite(v) || v > hi || (open_lo ? v <= lo : v < lo)) {
      std::ostringstream msg;
      msg << "--" << name << " = '" << text << "' is out of range: must be a number in "
          << (open_lo ? "(" : "[") << lo << ", " << hi << "]";
      throw UsageError(msg.str());
    }
    return v;
  }

  int Integer(const std::string& name, int lo, int hi) const {
    const double v = Number(name, lo, hi);
    if (v != std::floor(v)) throw UsageError("--" + name + " = '" + String(name) + "' must be an integer");
    return static_cast<int>(v);
  }

  /// The flag as `count` comma-separated finite numbers ("48.35,11.78,450").
  std::vector<double> Numbers(const std::string& name, std::size_t count) const {
    const std::string& text = flags_.at(name).value;
    std::vector<double> out;
    std::size_t start = 0;
    while (out.size() <= count) {
      const std::size_t comma = std::min(text.find(',', start), text.size());
      const std::string item = text.substr(start, comma - start);
      char* end = nullptr;
      const double v = std::strtod(item.c_str(), &end);
      if (item.empty() || end != item.c_str() + item.size() || !std::isfinite(v)) break;
      out.push_back(v);
      if (comma == text.size()) break;
      start = comma + 1;
    }
    if (out.size() != count || text.empty() || text.back() == ',') {
      throw UsageError("--" + name + " = '" + text + "' must be " + std::to_string(count) +
                       " finite numbers separated by commas");
    }
    return out;
  }

  std::string Usage() const {
    std::ostringstream out;
    out << "usage: " << program_ << (positional_name_.empty() ? "" : " " + positional_name_) << " [flags]\n";
    if (!positional_name_.empty()) out << "  " << positional_name_ << "  " << positional_help_ << '\n';
    for (const std::string& name : order_) {
      const Flag& f = flags_.at(name);
      out << "  --" << name << (f.is_switch ? "" : " VALUE") << "  " << f.help;
      if (!f.is_switch) out << " (default " << f.default_value << ")";
      out << '\n';
    }
    return out.str();
  }

 private:
  struct Flag {
    std::string value, default_value, help;
    bool is_switch = false;
  };
  std::string program_;
  std::string positional_name_, positional_help_, positional_;
  std::map<std::string, Flag> flags_;
  std::vector<std::string> order_;
};

/// The programs' common main(): parses `cli`, runs `run`, and maps failures to exit codes:
/// 2 for a bad command line or bad input (std::invalid_argument, with the message), 1 when the
/// run itself failed.
inline int RunProgram(const char* name, CommandLine& cli, int argc, char** argv,
                      const std::function<int(const CommandLine&)>& run) {
  try {
    cli.Parse(argc, argv);
    return run(cli);
  } catch (const UsageError& e) {
    if (*e.what() != '\0') std::fprintf(stderr, "%s: %s\n", name, e.what());
    std::fprintf(stderr, "%s", cli.Usage().c_str());
    return 2;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "%s: %s\n", name, e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", name, e.what());
    return 1;
  }
}

}  // namespace heliguard::examples
