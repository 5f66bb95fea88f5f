#include "io/json_writer.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace mpspd::io {

namespace {
void append_escaped(std::string& out, const std::string& s) {
  out += '"';
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (c < 0x20)
          out += fmt::format("\\u{:04x}", unsigned(c));
        else
          out += ch;  // UTF-8 passes through unchanged
    }
  }
  out += '"';
}

void append_number(std::string& out, double v) {
  // JSON has no NaN or infinity; a reader should see "no value" rather than fail to parse.
  if (!std::isfinite(v)) {
    out += "null";
    return;
  }
  // fmt's default is the shortest text that reads back to the same double (at most 17 digits).
  out += fmt::format("{}", v);
}

void newline(std::string& out, int indent, int depth) {
  if (indent <= 0) return;
  out += '\n';
  out.append(std::size_t(indent) * depth, ' ');
}
}  // namespace

Json::Json(const Json& other) : value_(other.value_) {
  if (auto* obj = std::get_if<Object>(&value_))
    for (auto& member : *obj) member.second = std::make_shared<Json>(*member.second);
}

Json& Json::operator=(const Json& other) {
  if (this != &other) {
    Json copy(other);
    *this = std::move(copy);
  }
  return *this;
}

Json& Json::operator[](const std::string& key) {
  if (!std::holds_alternative<Object>(value_)) {
    // A null-like default (an empty object) may become an object; anything else is a bug.
    throw std::logic_error("Json: member '" + key + "' requested on a value that is not an object");
  }
  auto& obj = std::get<Object>(value_);
  for (auto& [k, v] : obj)
    if (k == key) return *v;
  obj.emplace_back(key, std::make_shared<Json>());
  return *obj.back().second;
}

void Json::push_back(Json v) {
  // An empty object (the default value) turns into an array on the first append.
  if (auto* obj = std::get_if<Object>(&value_); obj && obj->empty()) value_ = Array{};
  auto* arr = std::get_if<Array>(&value_);
  if (!arr) throw std::logic_error("Json: push_back on a value that is not an array");
  arr->push_back(std::move(v));
}

std::string Json::dump(int indent) const {
  std::string out;
  dump_to(out, indent, 0);
  if (indent > 0) out += '\n';
  return out;
}

void Json::dump_to(std::string& out, int indent, int depth) const {
  const char* sep = indent > 0 ? ": " : ":";
  if (const auto* obj = std::get_if<Object>(&value_)) {
    if (obj->empty()) {
      out += "{}";
      return;
    }
    out += '{';
    for (std::size_t i = 0; i < obj->size(); ++i) {
      if (i) out += ',';
      newline(out, indent, depth + 1);
      append_escaped(out, (*obj)[i].first);
      out += sep;
      (*obj)[i].second->dump_to(out, indent, depth + 1);
    }
    newline(out, indent, depth);
    out += '}';
  } else if (const auto* arr = std::get_if<Array>(&value_)) {
    if (arr->empty()) {
      out += "[]";
      return;
    }
    out += '[';
    for (std::size_t i = 0; i < arr->size(); ++i) {
      if (i) out += ',';
      newline(out, indent, depth + 1);
      (*arr)[i].dump_to(out, indent, depth + 1);
    }
    newline(out, indent, depth);
    out += ']';
  } else if (const auto* d = std::get_if<double>(&value_)) {
    append_number(out, *d);
  } else if (const auto* b = std::get_if<bool>(&value_)) {
    out += *b ? "true" : "false";
  } else {
    append_escaped(out, std::get<std::string>(value_));
  }
}

}  // namespace mpspd::io
