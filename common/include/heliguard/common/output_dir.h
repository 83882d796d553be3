// Output directories: all-or-nothing writes, and gnuplot figures made from the files written.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace heliguard::common {

/// Files written as "<name>.partial" and renamed into place by Commit(), so that a failed run
/// leaves no half-written file behind (pending partial files are removed). Commit() may be
/// called more than once: each call publishes the files opened since the previous one.
class OutputDir {
 public:
  explicit OutputDir(std::filesystem::path dir) : dir_(std::move(dir)) {
    std::error_code ec;
    std::filesystem::create_directories(dir_, ec);
    if (ec) throw std::runtime_error("cannot create output directory " + dir_.string() + ": " + ec.message());
  }
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;
  ~OutputDir() {
    for (const auto& f : files_) {
      std::error_code ec;
      std::filesystem::remove(Partial(f.name), ec);
    }
  }

  /// A stream for `name` in the directory.
  std::ofstream& Open(const std::string& name) {
    files_.push_back({name, std::make_unique<std::ofstream>(Partial(name))});
    if (!*files_.back().stream) throw std::runtime_error("cannot write " + Partial(name).string());
    files_.back().stream->precision(10);
    return *files_.back().stream;
  }
  /// Path a helper program (gnuplot) may write to; it is committed like the others.
  std::filesystem::path External(const std::string& name) {
    files_.push_back({name, nullptr});
    return Partial(name);
  }
  std::filesystem::path Final(const std::string& name) const { return dir_ / name; }
  /// Where `name` is while it is pending (before Commit()).
  std::filesystem::path Pending(const std::string& name) const { return Partial(name); }

  /// Closes every stream and renames the files into place; throws if any write failed.
  void Commit() {
    for (auto& f : files_) {
      if (!f.stream) {
        if (!std::filesystem::exists(Partial(f.name))) throw std::runtime_error("missing output " + f.name);
        continue;
      }
      f.stream->close();
      if (!*f.stream) throw std::runtime_error("writing " + Partial(f.name).string() + " failed");
    }
    for (auto& f : files_) std::filesystem::rename(Partial(f.name), dir_ / f.name);
    files_.clear();
  }

 private:
  struct File {
    std::string name;
    std::unique_ptr<std::ofstream> stream;
  };
  std::filesystem::path Partial(const std::string& name) const { return dir_ / (name + ".partial"); }

  std::filesystem::path dir_;
  std::vector<File> files_;
};

/// `text` as the inside of a single-quoted gnuplot string.
inline std::string GnuplotEscape(const std::string& text) {
  std::string out;
  for (char c : text) out += (c == '\'') ? std::string("''") : std::string(1, c);
  return out;
}

/// Runs gnuplot on `script` (a file). Throws with gnuplot's exit status if it fails or is absent.
inline void RunGnuplot(const std::filesystem::path& script) {
  if (script.string().find('\'') != std::string::npos) {
    throw std::runtime_error("output path " + script.string() + " contains a single quote, which gnuplot's command line cannot take");
  }
  const std::string cmd = "gnuplot '" + script.string() + "' 2>&1";
  std::FILE* pipe = ::popen(cmd.c_str(), "r");
  if (pipe == nullptr) throw std::runtime_error("cannot start gnuplot");
  std::string output;
  char buffer[256];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) output += buffer;
  const int status = ::pclose(pipe);
  if (status != 0) {
    throw std::runtime_error("gnuplot failed on " + script.string() + " (status " + std::to_string(status) +
                             "; is gnuplot installed? `make deps` installs it):\n" + output);
  }
}

}  // namespace heliguard::common
