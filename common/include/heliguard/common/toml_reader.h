// Reading a TOML file key by key, each value checked, every key of the file required to be
// known: the scenario files' and the live service's configuration. Include only in a translation
// unit that links toml++ (tomlplusplus::tomlplusplus, PRIVATE): it parses slowly.
#pragma once

#include <toml++/toml.h>

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace heliguard::common {

/// Reads keys of `root`, by table ("" for the root) and key, into values that keep what they
/// had when the key is absent. A key present with a wrong type or out of range throws `Error`
/// (constructed from a message that names the file, the key, the value and the range).
template <class Error>
class TomlReader {
 public:
  /// The TOML text `text` of file `source`; a syntax error throws Error("<source>:<line>: <what>").
  static toml::table Parse(std::string_view text, const std::string& source) {
    try {
      return toml::parse(text, source);
    } catch (const toml::parse_error& e) {
      std::ostringstream msg;
      msg << source << ":" << e.source().begin.line << ": " << e.description();
      throw Error(msg.str());
    }
  }

  /// `kind` names the file's kind in "is not a known <kind> key"; `arrays` are the root keys
  /// that hold arrays of tables, which the caller reads and checks itself.
  TomlReader(const toml::table& root, std::string source, std::string kind, std::set<std::string> arrays = {})
      : root_(root), source_(std::move(source)), kind_(std::move(kind)), arrays_(std::move(arrays)) {}

  [[noreturn]] void Fail(const std::string& key, const std::string& what) const {
    throw Error(source_ + ": key '" + key + "' " + what);
  }

  const toml::node* Find(const std::string& table, const std::string& key) {
    const toml::table* t = table.empty() ? &root_ : root_[table].as_table();
    if (!t) return nullptr;
    used_.insert(table.empty() ? key : table + "." + key);
    return t->get(key);
  }

  void Number(const std::string& table, const std::string& key, double& out, double lo, double hi,
              bool open_lo = false) {
    const toml::node* n = Find(table, key);
    if (!n) return;
    const std::string path = table.empty() ? key : table + "." + key;
    const std::optional<double> v = n->value<double>();
    if (!v) Fail(path, "must be a number");
    if (!std::isfinite(*v) || *v > hi || (open_lo ? *v <= lo : *v < lo)) {
      std::ostringstream msg;
      msg << "= " << *v << " is out of range: must be in " << (open_lo ? "(" : "[") << lo << ", " << hi << "]";
      Fail(path, msg.str());
    }
    out = *v;
  }

  void Integer(const std::string& table, const std::string& key, std::uint64_t& out, std::uint64_t hi) {
    const toml::node* n = Find(table, key);
    if (!n) return;
    const std::string path = table.empty() ? key : table + "." + key;
    const std::optional<std::int64_t> v = n->value_exact<std::int64_t>();
    if (!v || *v < 0 || static_cast<std::uint64_t>(*v) > hi) {
      Fail(path, "must be an integer in [0, " + std::to_string(hi) + "]");
    }
    out = static_cast<std::uint64_t>(*v);
  }

  void Vector(const toml::node* n, const std::string& path, Eigen::Vector3d& out) const {
    const toml::array* a = n ? n->as_array() : nullptr;
    if (!a || a->size() != 3) Fail(path, "must be an array of 3 numbers");
    for (std::size_t i = 0; i < 3; ++i) {
      const std::optional<double> v = (*a)[i].value<double>();
      if (!v || !std::isfinite(*v)) Fail(path, "must be an array of 3 finite numbers");
      out[static_cast<Eigen::Index>(i)] = *v;
    }
  }
  void Vector(const std::string& table, const std::string& key, Eigen::Vector3d& out) {
    if (const toml::node* n = Find(table, key)) Vector(n, table.empty() ? key : table + "." + key, out);
  }

  void String(const std::string& table, const std::string& key, std::string& out) {
    const toml::node* n = Find(table, key);
    if (!n) return;
    const std::optional<std::string> v = n->value<std::string>();
    if (!v) Fail(table.empty() ? key : table + "." + key, "must be a string");
    out = *v;
  }

  void Strings(const std::string& table, const std::string& key, std::vector<std::string>& out) {
    const toml::node* n = Find(table, key);
    if (!n) return;
    const std::string path = table.empty() ? key : table + "." + key;
    const toml::array* a = n->as_array();
    if (!a) Fail(path, "must be an array of strings");
    out.clear();
    for (const toml::node& e : *a) {
      const std::optional<std::string> v = e.value<std::string>();
      if (!v) Fail(path, "must be an array of strings");
      out.push_back(*v);
    }
  }

  void Bool(const std::string& table, const std::string& key, bool& out) {
    const toml::node* n = Find(table, key);
    if (!n) return;
    const std::optional<bool> v = n->value_exact<bool>();
    if (!v) Fail(table.empty() ? key : table + "." + key, "must be true or false");
    out = *v;
  }

  // Every key of the file must have been read.
  void CheckUnknown() const {
    for (const auto& [key, node] : root_) {
      const std::string k(key.str());
      if (arrays_.count(k)) continue;
      if (const toml::table* t = node.as_table()) {
        for (const auto& [sub, unused] : *t) {
          (void)unused;
          const std::string path = k + "." + std::string(sub.str());
          if (!used_.count(path)) Fail(path, "is not a known " + kind_ + " key");
        }
      } else if (!used_.count(k)) {
        Fail(k, "is not a known " + kind_ + " key");
      }
    }
  }

 private:
  const toml::table& root_;
  std::string source_;
  std::string kind_;
  std::set<std::string> arrays_;
  std::set<std::string> used_;
};

}  // namespace heliguard::common
