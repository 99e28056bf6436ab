#pragma once
/// The checks every capstep YAML loader makes, so each error reads the same: the file, the line
/// (yaml-cpp marks are 0-based; printed 1-based), the key path, what is wrong and the fix.
/// Configure-time only (allocates, throws std::runtime_error).
#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <string>
#include <string_view>

namespace capstep::control {

struct YamlContext {
  const std::string& file;     ///< the file's name in messages
  const std::string& example;  ///< the shipped file to copy from, e.g. "config/robot.yaml"
  /// Throws "<file>:<line>: <path>: <what>; <fix>".
  [[noreturn]] void fail(const YAML::Node& n, const std::string& path, const std::string& what,
                         const std::string& fix) const;
};

/// "a.b" from "a" and "b"; "b" at the top level.
std::string yaml_join(const std::string& path, const std::string& key);

/// The text of the file at `path`; throws "<path>: cannot read; start from <example>".
std::string read_config_file(const std::string& path, const std::string& example);

/// Parses `text`; a syntax error names the line, an empty text says to start from the example.
YAML::Node load_yaml_text(const YamlContext& c, const std::string& text);

/// `map` must be a mapping with every key of `required`, no key outside `required` and
/// `optional`, and no key twice.
void check_keys(const YamlContext& c, const YAML::Node& map, const std::string& path,
                std::initializer_list<std::string_view> required,
                std::initializer_list<std::string_view> optional = {});

/// A finite number in [lo, hi].
double get_double(const YamlContext& c, const YAML::Node& n, const std::string& path, double lo,
                  double hi);

/// true or false.
bool get_bool(const YamlContext& c, const YAML::Node& n, const std::string& path);

}  // namespace capstep::control
