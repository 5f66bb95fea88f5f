#pragma once
// A small JSON builder for summary.json: ordered objects, arrays, numbers, strings.
#include <map>
#include <memory>
#include <string>
#include <variant>
#include <vector>

namespace mpspd::io {

class Json {
 public:
  Json() : value_(Object{}) {}
  Json(double v) : value_(v) {}
  Json(int v) : value_(double(v)) {}
  Json(long v) : value_(double(v)) {}
  Json(long long v) : value_(double(v)) {}
  Json(unsigned v) : value_(double(v)) {}
  Json(unsigned long v) : value_(double(v)) {}
  Json(unsigned long long v) : value_(double(v)) {}
  Json(bool v) : value_(v) {}
  Json(const char* v) : value_(std::string(v)) {}
  Json(std::string v) : value_(std::move(v)) {}
  // Copies are deep: a value pushed into an array and then edited does not change the copy.
  Json(const Json& other);
  Json& operator=(const Json& other);
  Json(Json&&) noexcept = default;
  Json& operator=(Json&&) noexcept = default;
  static Json array() { Json j; j.value_ = Array{}; return j; }
  static Json object() { return Json(); }

  /// Object member (created if absent; keeps insertion order).
  Json& operator[](const std::string& key);
  /// Array append.
  void push_back(Json v);
  /// Pretty-printed text (numbers with up to 17 significant digits, NaN/Inf as null).
  std::string dump(int indent = 2) const;

 private:
  using Object = std::vector<std::pair<std::string, std::shared_ptr<Json>>>;
  using Array = std::vector<Json>;
  void dump_to(std::string& out, int indent, int depth) const;
  std::variant<Object, Array, double, bool, std::string> value_;
};

}  // namespace mpspd::io
