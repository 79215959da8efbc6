#include "sensors/config_node.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "sensors/config_error.h"

namespace cellwatch {

struct ConfigNode::Impl {
  YAML::Node node;  // invalid (IsDefined() false) when missing
  std::shared_ptr<const std::string> file;
  std::string path;
};

namespace {

std::string shorten(std::string s) {
  for (char& c : s)
    if (c == '\n') c = ' ';
  if (s.size() > 80) s = s.substr(0, 77) + "...";
  return s;
}

std::string flow_text(const YAML::Node& n) {
  if (!n.IsDefined()) return "nothing";
  YAML::Emitter e;
  e.SetMapFormat(YAML::Flow);
  e.SetSeqFormat(YAML::Flow);
  e << n;
  return shorten(e.c_str());
}

}  // namespace

ConfigNode::ConfigNode(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}

ConfigNode ConfigNode::load_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse(ss.str(), path);
}

ConfigNode ConfigNode::parse(const std::string& text, const std::string& origin) {
  auto impl = std::make_shared<Impl>();
  impl->file = std::make_shared<const std::string>(origin);
  try {
    impl->node = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(origin + ": YAML syntax error at line " + std::to_string(e.mark.line + 1) + ", column " +
                      std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
  return ConfigNode(std::move(impl));
}

ConfigNode ConfigNode::operator[](const std::string& key) const {
  auto child = std::make_shared<Impl>();
  child->file = impl_->file;
  child->path = impl_->path.empty() ? key : impl_->path + "." + key;
  if (impl_->node.IsMap()) {
    const YAML::Node& parent = impl_->node;
    const YAML::Node c = parent[key];  // a const lookup never inserts; missing gives an invalid node
    if (c.IsDefined()) child->node = c;
    else child->node = YAML::Node(YAML::NodeType::Undefined);
  } else {
    child->node = YAML::Node(YAML::NodeType::Undefined);
  }
  return ConfigNode(std::move(child));
}

ConfigNode ConfigNode::operator[](size_t index) const {
  auto child = std::make_shared<Impl>();
  child->file = impl_->file;
  child->path = impl_->path + "[" + std::to_string(index) + "]";
  if (impl_->node.IsSequence() && index < impl_->node.size()) {
    const YAML::Node& parent = impl_->node;
    child->node = parent[index];
  } else {
    child->node = YAML::Node(YAML::NodeType::Undefined);
  }
  return ConfigNode(std::move(child));
}

bool ConfigNode::exists() const { return impl_->node.IsDefined() && !impl_->node.IsNull(); }
bool ConfigNode::is_map() const { return impl_->node.IsMap(); }
bool ConfigNode::is_sequence() const { return impl_->node.IsSequence(); }
bool ConfigNode::is_scalar() const { return impl_->node.IsScalar(); }
size_t ConfigNode::size() const {
  return impl_->node.IsSequence() || impl_->node.IsMap() ? impl_->node.size() : 0;
}

std::vector<std::string> ConfigNode::keys() const {
  std::vector<std::string> k;
  if (!impl_->node.IsMap()) return k;
  for (const auto& kv : impl_->node) {
    // YAML allows any node as a key (`? [a, b]: 1`); cellwatch's keys are names (found by fuzzing:
    // the conversion threw YAML::BadConversion past every caller).
    if (!kv.first.IsScalar()) fail("expected names as keys, got the key " + flow_text(kv.first));
    k.push_back(kv.first.Scalar());
  }
  return k;
}

const std::string& ConfigNode::file() const { return *impl_->file; }
const std::string& ConfigNode::path() const { return impl_->path; }

std::string ConfigNode::directory() const {
  const std::filesystem::path p(file());
  return p.has_parent_path() ? p.parent_path().string() : std::string(".");
}

std::string ConfigNode::resolve_path(const std::string& relative) const {
  const std::filesystem::path p(relative);
  if (p.is_absolute()) return relative;
  return (std::filesystem::path(directory()) / p).lexically_normal().string();
}

std::string ConfigNode::text() const { return flow_text(impl_->node); }

void ConfigNode::fail(const std::string& what) const {
  throw ConfigError(file() + ": " + (path().empty() ? std::string("(top level)") : path()) + ": " + what);
}

namespace {
[[noreturn]] void expected(const ConfigNode& n, const std::string& what) {
  if (!n.exists()) n.fail("missing (expected " + what + ")");
  n.fail("expected " + what + ", got " + n.text());
}
}  // namespace

double ConfigNode::as_double() const {
  if (!is_scalar()) expected(*this, "a number");
  try {
    const double v = impl_->node.as<double>();
    if (!std::isfinite(v)) expected(*this, "a finite number");
    return v;
  } catch (const YAML::Exception&) {
    expected(*this, "a number");
  }
}

double ConfigNode::as_positive() const {
  const double v = as_double();
  if (!(v > 0)) expected(*this, "a positive number");
  return v;
}

double ConfigNode::as_non_negative() const {
  const double v = as_double();
  if (!(v >= 0)) expected(*this, "a non-negative number");
  return v;
}

int ConfigNode::as_int() const {
  if (!is_scalar()) expected(*this, "an integer");
  try {
    return impl_->node.as<int>();
  } catch (const YAML::Exception&) {
    expected(*this, "an integer");
  }
}

bool ConfigNode::as_bool() const {
  if (!is_scalar()) expected(*this, "true or false");
  try {
    return impl_->node.as<bool>();
  } catch (const YAML::Exception&) {
    expected(*this, "true or false");
  }
}

std::string ConfigNode::as_string() const {
  if (!is_scalar()) expected(*this, "a string");
  return impl_->node.as<std::string>();
}

std::vector<double> ConfigNode::as_doubles() const {
  if (!is_sequence()) expected(*this, "a list of numbers");
  std::vector<double> v;
  for (size_t i = 0; i < size(); ++i) {
    const ConfigNode e = (*this)[i];
    if (!e.is_scalar()) expected(*this, "a list of numbers");
    try {
      const double x = e.impl_->node.as<double>();
      if (!std::isfinite(x)) expected(*this, "a list of finite numbers");
      v.push_back(x);
    } catch (const YAML::Exception&) {
      expected(*this, "a list of numbers");
    }
  }
  return v;
}

std::vector<double> ConfigNode::as_doubles(size_t n) const {
  const std::string what = n == 1 ? "1 number" : std::to_string(n) + " numbers";
  if (!is_sequence() || size() != n) expected(*this, what);
  return as_doubles();
}

Vec3 ConfigNode::as_vec3() const {
  const auto v = as_doubles(3);
  return {v[0], v[1], v[2]};
}

double ConfigNode::get(const std::string& key, double fallback) const {
  const ConfigNode c = (*this)[key];
  return c.exists() ? c.as_double() : fallback;
}
int ConfigNode::get(const std::string& key, int fallback) const {
  const ConfigNode c = (*this)[key];
  return c.exists() ? c.as_int() : fallback;
}
bool ConfigNode::get(const std::string& key, bool fallback) const {
  const ConfigNode c = (*this)[key];
  return c.exists() ? c.as_bool() : fallback;
}
std::string ConfigNode::get(const std::string& key, const std::string& fallback) const {
  const ConfigNode c = (*this)[key];
  return c.exists() ? c.as_string() : fallback;
}

void ConfigNode::check_keys(std::initializer_list<const char*> allowed) const {
  if (!is_map()) {
    if (exists()) expected(*this, "a map");
    return;
  }
  for (const std::string& k : keys()) {
    bool ok = false;
    for (const char* a : allowed) ok = ok || k == a;
    if (!ok) {
      std::string list;
      for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
      (*this)[k].fail("unknown key '" + k + "' (allowed here: " + list + ")");
    }
  }
}

}  // namespace cellwatch
