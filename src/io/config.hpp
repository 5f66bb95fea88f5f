#pragma once
// Case files: YAML read through ConfigNode, which knows the file, line and dotted
// path of every value, so that each error can name them. Every key a module reads
// (or declares) is recorded; once all modules have read the case, check_unused()
// rejects every key nobody asked for, suggesting the nearest valid one.
#include <yaml-cpp/yaml.h>

#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/vec3.hpp"

namespace mpspd {

class CaseFile;

class ConfigNode {
 public:
  ConfigNode(std::shared_ptr<CaseFile> file, YAML::Node node, std::string path);

  const std::string& path() const { return path_; }
  bool is_map() const { return node_.IsMap(); }
  bool is_sequence() const { return node_.IsSequence(); }
  bool is_scalar() const { return node_.IsScalar(); }
  bool has(const std::string& key) const;
  std::size_t size() const;  // sequence length

  /// A required sub-map or sub-sequence.
  ConfigNode child(const std::string& key) const;
  std::optional<ConfigNode> find(const std::string& key) const;
  ConfigNode at(std::size_t i) const;  // sequence element

  template <typename T>
  T get(const std::string& key) const {
    return child_value(key).as<T>();
  }
  template <typename T>
  T get(const std::string& key, const T& fallback) const {
    auto c = find(key);
    return c ? c->as<T>() : fallback;
  }
  /// Converts this node's scalar value.
  template <typename T>
  T as() const;

  double positive(const std::string& key) const;
  double positive(const std::string& key, double fallback) const;
  Vec3 vec3(const std::string& key) const;
  Vec3 vec3(const std::string& key, const Vec3& fallback) const;
  /// One of the listed words; anything else is an error naming the choices.
  std::string choice(const std::string& key, const std::vector<std::string>& options) const;
  std::string choice(const std::string& key, const std::vector<std::string>& options,
                     const std::string& fallback) const;
  /// A path relative to the case file's folder (absolute paths stay as they are).
  std::string file_path(const std::string& key) const;

  /// Marks keys as valid here without reading them (for sections read elsewhere or later).
  void declare(std::initializer_list<const char*> keys) const;
  /// The keys present in this map, in file order (marks none as read).
  std::vector<std::string> keys() const;

  [[noreturn]] void fail(const std::string& message) const;
  [[noreturn]] void fail_key(const std::string& key, const std::string& message) const;
  std::string where() const;  // "file:line"

 private:
  ConfigNode child_value(const std::string& key) const;
  std::shared_ptr<CaseFile> file_;
  YAML::Node node_;
  std::string path_;
};

class CaseFile : public std::enable_shared_from_this<CaseFile> {
 public:
  /// Reads and parses a case; `overrides` are "dotted.path=value" strings applied on top
  /// (the value is parsed as YAML, so numbers, words and [x, y, z] lists all work).
  static std::shared_ptr<CaseFile> load(const std::string& path, const std::vector<std::string>& overrides = {});
  static std::shared_ptr<CaseFile> from_string(const std::string& text, const std::string& name = "<string>",
                                               const std::vector<std::string>& overrides = {});

  ConfigNode root();
  const std::string& file_name() const { return name_; }
  const std::string& directory() const { return dir_; }
  /// Throws InputError for the first key in the file that no module read or declared.
  void check_unused() const;
  /// The case as given (after overrides), for the record kept with the results.
  std::string dump() const;

  // Used by ConfigNode.
  void mark_used(const std::string& map_path, const std::string& key) { used_[map_path].insert(key); }
  std::string location(const YAML::Node& node, const std::string& path) const;

 private:
  void apply_override(const std::string& assignment);
  void check_map(const YAML::Node& node, const std::string& path) const;
  std::string name_, dir_;
  YAML::Node doc_;
  std::map<std::string, std::set<std::string>> used_;
  std::set<std::string> overridden_;
};

/// Edit distance, for suggesting the nearest valid key.
std::size_t edit_distance(const std::string& a, const std::string& b);

}  // namespace mpspd
