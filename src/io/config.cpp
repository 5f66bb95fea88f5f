#include "io/config.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace mpspd {

namespace {
std::string join(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }

template <typename T>
const char* type_name() {
  if constexpr (std::is_same_v<T, bool>) return "true or false";
  else if constexpr (std::is_integral_v<T>) return "an integer";
  else if constexpr (std::is_floating_point_v<T>) return "a number";
  else return "a string";
}
}  // namespace

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

// ---------------------------------------------------------------- ConfigNode

ConfigNode::ConfigNode(std::shared_ptr<CaseFile> file, YAML::Node node, std::string path)
    : file_(std::move(file)), node_(std::move(node)), path_(std::move(path)) {}

std::string ConfigNode::where() const { return file_->location(node_, path_); }

void ConfigNode::fail(const std::string& message) const {
  throw InputError(where() + ": key '" + (path_.empty() ? "<root>" : path_) + "': " + message);
}

void ConfigNode::fail_key(const std::string& key, const std::string& message) const {
  if (node_.IsMap() && node_[key]) {
    ConfigNode(file_, node_[key], join(path_, key)).fail(message);
  }
  throw InputError(where() + ": key '" + join(path_, key) + "': " + message);
}

bool ConfigNode::has(const std::string& key) const {
  file_->mark_used(path_, key);
  return node_.IsMap() && node_[key] && !node_[key].IsNull();
}

std::size_t ConfigNode::size() const { return node_.IsSequence() ? node_.size() : 0; }

std::optional<ConfigNode> ConfigNode::find(const std::string& key) const {
  if (!node_.IsMap()) {
    if (node_.IsNull()) return std::nullopt;
    fail("expected a map of keys, got a single value");
  }
  file_->mark_used(path_, key);
  YAML::Node c = node_[key];
  if (!c || c.IsNull()) return std::nullopt;
  return ConfigNode(file_, c, join(path_, key));
}

ConfigNode ConfigNode::child_value(const std::string& key) const {
  auto c = find(key);
  if (!c) {
    // A missing key is often a misspelt one: point at the nearest key that is there.
    std::string hint;
    std::size_t best = std::max<std::size_t>(2, key.size() / 3) + 1;
    if (node_.IsMap())
      for (const auto& kv : node_) {
        const std::string k = kv.first.as<std::string>();
        if (std::size_t d = edit_distance(k, key); d > 0 && d < best) {
          best = d;
          hint = " (found '" + k + "' at " + file_->location(kv.first, join(path_, k)) + ": misspelt?)";
        }
      }
    fail_key(key, "required key is missing" + hint);
  }
  return *c;
}

ConfigNode ConfigNode::child(const std::string& key) const { return child_value(key); }

ConfigNode ConfigNode::at(std::size_t i) const {
  if (!node_.IsSequence() || i >= node_.size()) fail("expected a list with an element " + std::to_string(i));
  return ConfigNode(file_, node_[i], path_ + "[" + std::to_string(i) + "]");
}

template <typename T>
T ConfigNode::as() const {
  if (!node_.IsScalar()) fail(std::string("expected ") + type_name<T>() + ", got a list or map");
  T v{};
  try {
    v = node_.as<T>();
  } catch (const YAML::Exception&) {
    fail(std::string("expected ") + type_name<T>() + ", got '" + node_.Scalar() + "'");
  }
  if constexpr (std::is_floating_point_v<T>) {
    if (!std::isfinite(v)) fail("value must be finite, got '" + node_.Scalar() + "'");
  }
  return v;
}

template double ConfigNode::as<double>() const;
template int ConfigNode::as<int>() const;
template long ConfigNode::as<long>() const;
template unsigned ConfigNode::as<unsigned>() const;
template bool ConfigNode::as<bool>() const;
template std::string ConfigNode::as<std::string>() const;

double ConfigNode::positive(const std::string& key) const {
  const double v = get<double>(key);
  if (!(v > 0)) fail_key(key, "must be positive, got " + node_[key].Scalar());
  return v;
}

double ConfigNode::positive(const std::string& key, double fallback) const {
  return has(key) ? positive(key) : fallback;
}

Vec3 ConfigNode::vec3(const std::string& key) const {
  ConfigNode c = child_value(key);
  if (!c.node_.IsSequence() || c.node_.size() != 3) c.fail("expected a list of three numbers [x, y, z]");
  return {c.at(0).as<double>(), c.at(1).as<double>(), c.at(2).as<double>()};
}

Vec3 ConfigNode::vec3(const std::string& key, const Vec3& fallback) const {
  return has(key) ? vec3(key) : fallback;
}

std::string ConfigNode::choice(const std::string& key, const std::vector<std::string>& options) const {
  const std::string v = get<std::string>(key);
  if (std::find(options.begin(), options.end(), v) != options.end()) return v;
  std::string list, best;
  std::size_t best_d = 1000;
  for (const auto& o : options) {
    list += (list.empty() ? "" : ", ") + o;
    if (std::size_t d = edit_distance(v, o); d < best_d) best_d = d, best = o;
  }
  std::string hint = best_d <= 3 ? " (did you mean '" + best + "'?)" : "";
  fail_key(key, "'" + v + "' is not one of: " + list + hint);
}

std::string ConfigNode::choice(const std::string& key, const std::vector<std::string>& options,
                               const std::string& fallback) const {
  return has(key) ? choice(key, options) : fallback;
}

std::string ConfigNode::file_path(const std::string& key) const {
  std::filesystem::path p = get<std::string>(key);
  if (p.is_relative()) p = std::filesystem::path(file_->directory()) / p;
  std::error_code ec;
  if (!std::filesystem::exists(p, ec)) fail_key(key, "file '" + p.string() + "' does not exist");
  return p.string();
}

void ConfigNode::declare(std::initializer_list<const char*> keys) const {
  for (const char* k : keys) file_->mark_used(path_, k);
}

std::vector<std::string> ConfigNode::keys() const {
  std::vector<std::string> out;
  if (node_.IsMap())
    for (const auto& kv : node_) out.push_back(kv.first.as<std::string>());
  return out;
}

// ---------------------------------------------------------------- CaseFile

std::shared_ptr<CaseFile> CaseFile::load(const std::string& path, const std::vector<std::string>& overrides) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path + ": case file does not exist");
  if (std::filesystem::is_directory(path, ec)) throw InputError(path + ": is a folder, not a case file");
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot be read");
  std::stringstream ss;
  ss << in.rdbuf();
  auto f = from_string(ss.str(), path, overrides);
  f->dir_ = std::filesystem::path(path).parent_path().string();
  if (f->dir_.empty()) f->dir_ = ".";
  return f;
}

std::shared_ptr<CaseFile> CaseFile::from_string(const std::string& text, const std::string& name,
                                                const std::vector<std::string>& overrides) {
  auto f = std::shared_ptr<CaseFile>(new CaseFile());
  f->name_ = name;
  f->dir_ = ".";
  try {
    f->doc_ = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(name + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
  }
  if (f->doc_.IsNull()) throw InputError(name + ": case file is empty");
  if (!f->doc_.IsMap()) throw InputError(name + ":1: the case must be a map of keys");
  for (const auto& o : overrides) f->apply_override(o);
  return f;
}

ConfigNode CaseFile::root() { return ConfigNode(shared_from_this(), doc_, ""); }

std::string CaseFile::location(const YAML::Node& node, const std::string& path) const {
  for (const auto& o : overridden_)
    if (path == o || path.rfind(o + ".", 0) == 0 || path.rfind(o + "[", 0) == 0)
      return name_ + " (--set " + o + ")";
  const auto m = node.Mark();
  if (m.is_null()) return name_;
  return name_ + ":" + std::to_string(m.line + 1);
}

void CaseFile::apply_override(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--set " + assignment + ": expected key.path=value");
  const std::string path = assignment.substr(0, eq), value = assignment.substr(eq + 1);
  YAML::Node v;
  try {
    v = YAML::Load(value);
  } catch (const YAML::Exception& e) {
    throw InputError("--set " + path + ": value '" + value + "' is not valid YAML");
  }
  // Walk down the dotted path; numeric parts index lists. Nodes are handles: assigning
  // through the last one edits the document.
  std::vector<std::string> parts;
  std::stringstream ss(path);
  for (std::string p; std::getline(ss, p, '.');) parts.push_back(p);
  std::vector<YAML::Node> chain{doc_};
  std::string walked;
  for (std::size_t k = 0; k + 1 < parts.size(); ++k) {
    YAML::Node cur = chain.back();
    const std::string& p = parts[k];
    walked = join(walked, p);
    bool numeric = !p.empty() && std::all_of(p.begin(), p.end(), ::isdigit);
    if (cur.IsSequence() && numeric) {
      std::size_t i = std::stoul(p);
      if (i >= cur.size()) throw InputError("--set " + path + ": '" + walked + "' has no element " + p);
      chain.push_back(cur[i]);
    } else if (cur.IsMap() || cur.IsNull()) {
      chain.push_back(cur[p]);
    } else {
      throw InputError("--set " + path + ": '" + walked + "' is a single value, not a map");
    }
  }
  YAML::Node parent = chain.back();
  const std::string& last = parts.back();
  bool numeric = !last.empty() && std::all_of(last.begin(), last.end(), ::isdigit);
  if (parent.IsSequence() && numeric) {
    std::size_t i = std::stoul(last);
    if (i >= parent.size()) throw InputError("--set " + path + ": list has no element " + last);
    parent[i] = v;
  } else {
    parent[last] = v;
  }
  // Record the path in the dotted/indexed form ConfigNode uses, for error locations.
  std::string norm;
  for (const auto& p : parts) {
    bool num = !p.empty() && std::all_of(p.begin(), p.end(), ::isdigit);
    norm = num ? norm + "[" + p + "]" : join(norm, p);
  }
  overridden_.insert(norm);
}

void CaseFile::check_map(const YAML::Node& node, const std::string& path) const {
  if (node.IsMap()) {
    auto it = used_.find(path);
    for (const auto& kv : node) {
      const std::string key = kv.first.as<std::string>();
      const std::string kp = join(path, key);
      if (it == used_.end() || !it->second.count(key)) {
        std::string hint;
        if (it != used_.end()) {
          std::size_t best = 1000;
          std::string nearest;
          for (const auto& valid : it->second)
            if (std::size_t d = edit_distance(key, valid); d < best) best = d, nearest = valid;
          if (!nearest.empty() && best <= std::max<std::size_t>(2, key.size() / 3))
            hint = " (did you mean '" + nearest + "'?)";
          else if (!it->second.empty()) {
            std::string all;
            for (const auto& valid : it->second) all += (all.empty() ? "" : ", ") + valid;
            hint = " (valid keys here: " + all + ")";
          }
        }
        throw InputError(location(kv.first, kp) + ": key '" + kp + "': unknown key" + hint);
      }
      check_map(kv.second, kp);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) check_map(node[i], path + "[" + std::to_string(i) + "]");
  }
}

void CaseFile::check_unused() const { check_map(doc_, ""); }

std::string CaseFile::dump() const {
  YAML::Emitter e;
  e << doc_;
  return e.c_str();
}

}  // namespace mpspd
