#include "control/model/yaml_checks.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace capstep::control {

void YamlContext::fail(const YAML::Node& n, const std::string& path, const std::string& what,
                       const std::string& fix) const {
  std::ostringstream s;
  s << file;
  if (n.IsDefined() && n.Mark().line >= 0) s << ":" << n.Mark().line + 1;
  s << ": " << path << ": " << what << "; " << fix;
  throw std::runtime_error(s.str());
}

std::string yaml_join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

std::string read_config_file(const std::string& path, const std::string& example) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read; start from " + example);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

YAML::Node load_yaml_text(const YamlContext& c, const std::string& text) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    std::ostringstream s;
    s << c.file << ":" << e.mark.line + 1 << ": YAML syntax error: " << e.msg
      << "; fix the YAML syntax at that line";
    throw std::runtime_error(s.str());
  }
  if (!root || root.IsNull()) {
    throw std::runtime_error(c.file + ": empty config; start from " + c.example);
  }
  return root;
}

void check_keys(const YamlContext& c, const YAML::Node& map, const std::string& path,
                std::initializer_list<std::string_view> required,
                std::initializer_list<std::string_view> optional) {
  if (!map.IsMap()) c.fail(map, path, "expected a mapping", "write it as `key: value` pairs");
  std::string allowed;
  for (auto k : required) allowed += std::string(allowed.empty() ? "" : ", ") + std::string(k);
  for (auto k : optional) allowed += std::string(allowed.empty() ? "" : ", ") + std::string(k);
  std::vector<std::string> seen;
  for (const auto& kv : map) {
    const auto key = kv.first.as<std::string>();
    // yaml-cpp keeps both entries of a repeated key and lookups see only the first: the second
    // would be silently ignored.
    if (std::find(seen.begin(), seen.end(), key) != seen.end())
      c.fail(kv.first, yaml_join(path, key), "duplicate key",
             "keep one `" + key + ":` (the earlier one would win)");
    seen.push_back(key);
    const bool known = std::find(required.begin(), required.end(), key) != required.end() ||
                       std::find(optional.begin(), optional.end(), key) != optional.end();
    if (!known)
      c.fail(kv.first, yaml_join(path, key), "unknown key", "remove it or use one of: " + allowed);
  }
  for (auto k : required) {
    if (!map[std::string(k)]) {
      c.fail(map, yaml_join(path, std::string(k)), "missing key",
             "add `" + std::string(k) + ":` (see " + c.example + ")");
    }
  }
}

double get_double(const YamlContext& c, const YAML::Node& n, const std::string& path, double lo,
                  double hi) {
  double v = 0.0;
  if (!n.IsScalar()) c.fail(n, path, "expected a number", "write a plain number");
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    c.fail(n, path, "expected a number, got '" + n.Scalar() + "'", "write a plain number");
  }
  if (!std::isfinite(v) || v < lo || v > hi) {
    std::ostringstream s, f;
    s << "value " << v << " out of range";
    f << "use a value in [" << lo << ", " << hi << "]";
    c.fail(n, path, s.str(), f.str());
  }
  return v;
}

bool get_bool(const YamlContext& c, const YAML::Node& n, const std::string& path) {
  if (!n.IsScalar()) c.fail(n, path, "expected true or false", "write true or false");
  try {
    return n.as<bool>();
  } catch (const YAML::Exception&) {
    c.fail(n, path, "expected true or false, got '" + n.Scalar() + "'", "write true or false");
  }
}

}  // namespace capstep::control
