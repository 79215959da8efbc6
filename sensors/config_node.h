// Read-only view of one node of a YAML configuration file that knows where it came from, so that
// every error names the file, the key path and the bad value. Unknown keys are errors too
// (check_keys), because a misspelt safety parameter silently taking its default is dangerous.
#pragma once

#include <initializer_list>
#include <memory>
#include <string>
#include <vector>

#include "kernels/pose.h"
#include "kernels/vec3.h"

namespace cellwatch {

class ConfigNode {
 public:
  // Throws ConfigError naming the file when it cannot be read or parsed.
  static ConfigNode load_file(const std::string& path);
  // `origin` stands in for the file name in messages.
  static ConfigNode parse(const std::string& text, const std::string& origin);

  // Child by key or index; a missing child is a node for which exists() is false (its path is
  // still known, so reading it reports "missing").
  ConfigNode operator[](const std::string& key) const;
  ConfigNode operator[](size_t index) const;

  bool exists() const;
  bool is_map() const;
  bool is_sequence() const;
  bool is_scalar() const;
  size_t size() const;  // elements of a sequence or map; 0 otherwise
  bool has(const std::string& key) const { return (*this)[key].exists(); }
  std::vector<std::string> keys() const;  // of a map, in file order

  const std::string& file() const;  // the file (or origin) this node came from
  const std::string& path() const;  // e.g. "sensors[1].pose.position"; "" for the root
  // The directory of file(), for resolving relative paths ("" when parsed from a string).
  std::string directory() const;
  // `relative` resolved against directory() unless it is absolute.
  std::string resolve_path(const std::string& relative) const;
  // The node as YAML text (for error messages and for passing sections on).
  std::string text() const;

  // Typed reads: throw ConfigError "file: path: expected <what>, got <text>" (or "missing").
  double as_double() const;
  double as_positive() const;  // finite and > 0
  double as_non_negative() const;
  int as_int() const;
  bool as_bool() const;
  std::string as_string() const;
  std::vector<double> as_doubles() const;  // any length
  std::vector<double> as_doubles(size_t n) const;  // exactly n
  Vec3 as_vec3() const;

  // Optional reads: the default when the key is absent, the typed read (with its errors) otherwise.
  double get(const std::string& key, double fallback) const;
  int get(const std::string& key, int fallback) const;
  bool get(const std::string& key, bool fallback) const;
  std::string get(const std::string& key, const std::string& fallback) const;
  std::string get(const std::string& key, const char* fallback) const { return get(key, std::string(fallback)); }

  // Throws when this map holds a key not in `allowed`, naming it and listing the allowed ones.
  void check_keys(std::initializer_list<const char*> allowed) const;
  // Throws ConfigError "file: path: what".
  [[noreturn]] void fail(const std::string& what) const;

 private:
  struct Impl;
  ConfigNode(std::shared_ptr<const Impl> impl);
  std::shared_ptr<const Impl> impl_;
};

}  // namespace cellwatch
