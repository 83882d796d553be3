// Command-line flags for the example programs (CLI11): every flag known, typed, range-checked.
#pragma once

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <functional>
#include <map>
#include <memory>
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

/// --help: the programs print the usage on stdout and exit 0.
class HelpRequested : public std::exception {};

/// `--name value` or `--name=value` flags, plus boolean `--name` switches and an optional
/// positional argument, parsed by CLI11; the accessors below check and convert the values.
/// Built once per program: it keeps references into itself, so it is neither copied nor moved.
class CommandLine {
 public:
  explicit CommandLine(std::string program) : app_(std::make_unique<CLI::App>("", std::move(program))) {
    app_->option_defaults()->always_capture_default(false);
  }
  CommandLine(const CommandLine&) = delete;
  CommandLine& operator=(const CommandLine&) = delete;

  void AddValue(const std::string& name, const std::string& default_value, const std::string& help) {
    Flag& f = flags_[name];
    f.value = default_value;
    CLI::Option* option = app_->add_option("--" + name, f.value, help)->type_name("VALUE");
    if (!default_value.empty()) option->default_str(default_value);
  }
  void AddSwitch(const std::string& name, const std::string& help) {
    Flag& f = flags_[name];
    f.is_switch = true;
    app_->add_flag("--" + name, f.on, help);
  }
  /// Takes one argument that is not a flag (a file name, say), shown as `name` in the usage.
  void AddPositional(const std::string& name, const std::string& help) {
    positional_name_ = name;
    app_->add_option(name, positional_, help);
  }

  void Parse(int argc, char** argv) {
    // "--name value" becomes "--name=value" for the value flags, so that a value that starts
    // with '-' (a southern latitude, a negative offset) is never taken for a flag.
    std::vector<std::string> args;
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      const auto it = arg.rfind("--", 0) == 0 && arg.find('=') == std::string::npos ? flags_.find(arg.substr(2))
                                                                                     : flags_.end();
      if (it != flags_.end() && !it->second.is_switch && i + 1 < argc) {
        args.push_back(arg + "=" + argv[++i]);
      } else {
        args.push_back(arg);
      }
    }
    std::reverse(args.begin(), args.end());  // CLI11 takes a vector in reverse order
    try {
      app_->parse(args);
    } catch (const CLI::CallForHelp&) {
      throw HelpRequested();
    } catch (const CLI::ParseError& e) {
      throw UsageError(e.what());
    }
  }

  /// The positional argument; throws UsageError if it was not given.
  const std::string& Positional() const {
    if (positional_.empty()) throw UsageError("no " + positional_name_ + " given");
    return positional_;
  }

  std::string String(const std::string& name) const { return Find(name).value; }
  bool Switch(const std::string& name) const { return Find(name).on; }

  /// The flag as a finite number in [lo, hi] (an exclusive bound when `open_lo`).
  double Number(const std::string& name, double lo, double hi, bool open_lo = false) const {
    const std::string& text = Find(name).value;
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
    const std::string& text = Find(name).value;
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

  /// CLI11's help: every flag with its help and, where it has one, its default.
  std::string Usage() const { return app_->help(); }

 private:
  struct Flag {
    std::string value;
    bool on = false;
    bool is_switch = false;
  };
  const Flag& Find(const std::string& name) const {
    const auto it = flags_.find(name);
    if (it == flags_.end()) throw std::logic_error("CommandLine: no flag --" + name + " was declared");
    return it->second;
  }

  std::unique_ptr<CLI::App> app_;
  std::string positional_name_, positional_;
  std::map<std::string, Flag> flags_;  // a map: the options keep references to its values
};

/// The programs' common main(): parses `cli`, runs `run`, and maps failures to exit codes:
/// 0 after --help (the usage on stdout); 2 for a bad command line or bad input
/// (std::invalid_argument, with the message); 1 when the run itself failed.
inline int RunProgram(const char* name, CommandLine& cli, int argc, char** argv,
                      const std::function<int(const CommandLine&)>& run) {
  try {
    cli.Parse(argc, argv);
    return run(cli);
  } catch (const HelpRequested&) {
    std::printf("%s", cli.Usage().c_str());
    return 0;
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
