#include "control/actuation/actuation_edit.hpp"

#include <yaml-cpp/yaml.h>

#include <cctype>
#include <stdexcept>

namespace capstep::control {
namespace {

constexpr const char* kTopLevel[] = {"gravity_scale", "limp_stiffness_below",
                                     "goal_current_margin_nm", "single_support_share"};
constexpr const char* kScales[] = {"stand", "stance", "swing", "double_support"};
constexpr const char* kSections[] = {"servo_models", "joints"};

bool is_scale(const std::string& k) {
  for (const char* s : kScales)
    if (k == s) return true;
  return false;
}

/// The end of the value token starting at `at` (a number: up to a separator or a comment).
std::size_t token_end(const std::string& t, std::size_t at) {
  while (at < t.size() && t[at] != ',' && t[at] != '}' && t[at] != '\n' && t[at] != '#' &&
         t[at] != ' ')
    ++at;
  return at;
}

/// Where `key:` starts as a key (at a line start after indentation, or after '{' or ',') in
/// t[from, to), or npos.
std::size_t find_key(const std::string& t, const std::string& key, std::size_t from,
                     std::size_t to) {
  for (std::size_t at = t.find(key + ":", from); at != std::string::npos && at < to;
       at = t.find(key + ":", at + 1)) {
    std::size_t b = at;
    while (b > 0 && t[b - 1] == ' ') --b;
    if (b == 0 || t[b - 1] == '\n' || t[b - 1] == '{' || t[b - 1] == ',') return at;
  }
  return std::string::npos;
}

/// Replaces the value after `key:` at `at`.
std::string replace_value(const std::string& t, std::size_t at, const std::string& key,
                          const std::string& value) {
  std::size_t v = at + key.size() + 1;
  while (v < t.size() && t[v] == ' ') ++v;
  return t.substr(0, v) + value + t.substr(token_end(t, v));
}

}  // namespace

std::map<std::string, double> actuation_live_values(const std::string& yaml_text) {
  const YAML::Node root = YAML::Load(yaml_text);
  std::map<std::string, double> out;
  for (const char* k : kTopLevel) {
    double v = 0.0;
    if (root[k] && YAML::convert<double>::decode(root[k], v)) out[k] = v;
  }
  for (const char* section : kSections) {
    for (const auto& entry : root[section]) {
      for (const auto& kv : entry.second) {
        const std::string key = kv.first.as<std::string>();
        double v = 0.0;
        if (is_scale(key) && YAML::convert<double>::decode(kv.second, v))
          out[std::string(section) + "." + entry.first.as<std::string>() + "." + key] = v;
      }
    }
  }
  return out;
}

bool actuation_start_only(const std::string& key) {
  const std::size_t dot = key.rfind('.');
  const std::string leaf = dot == std::string::npos ? key : key.substr(dot + 1);
  return leaf == "position_p_gain" || leaf == "stall_current_a" || leaf == "mode" ||
         leaf == "feed_forward";
}

std::string with_actuation_value(const std::string& t, const std::string& key,
                                 const std::string& value, const std::string& name) {
  auto fail = [&](const char* why) {
    return std::runtime_error(name + ": " + key + ": " + why +
                              "; restore the file from config/actuation.yaml");
  };
  const std::size_t d1 = key.find('.');
  if (d1 == std::string::npos) {  // a top-level key: a line starting with it
    const std::size_t at = t.rfind("\n" + key + ":") != std::string::npos
                               ? t.rfind("\n" + key + ":") + 1
                               : (t.rfind(key + ":", 0) == 0 ? 0 : std::string::npos);
    if (at == std::string::npos) throw fail("no such line");
    return replace_value(t, at, key, value);
  }
  // section.entry.leaf: the section's line, the entry's key within it, the leaf within the entry
  // (its flow map, or the more indented lines below it).
  const std::size_t d2 = key.rfind('.');  // model names hold dots (MX-106-2.0), keys do not
  if (d2 == d1) throw fail("not section.entry.key");
  const std::string section = key.substr(0, d1), entry = key.substr(d1 + 1, d2 - d1 - 1),
                    leaf = key.substr(d2 + 1);
  const std::size_t s = t.rfind("\n" + section + ":") != std::string::npos
                            ? t.rfind("\n" + section + ":") + 1
                            : (t.rfind(section + ":", 0) == 0 ? 0 : std::string::npos);
  if (s == std::string::npos) throw fail("no such section");
  // The section ends at the next line that starts with a key at column 0.
  std::size_t section_end = s;
  do {
    section_end = t.find('\n', section_end + 1);
  } while (section_end != std::string::npos && section_end + 1 < t.size() &&
           (t[section_end + 1] == ' ' || t[section_end + 1] == '#' || t[section_end + 1] == '\n'));
  if (section_end == std::string::npos) section_end = t.size();
  const std::size_t e = find_key(t, entry, s, section_end);
  if (e == std::string::npos) throw fail("no such entry");
  // The entry's extent: its flow map to the matching '}', else its block up to the next line
  // indented as much as it is.
  std::size_t entry_end = section_end;
  const std::size_t brace = t.find_first_not_of(' ', e + entry.size() + 1);
  if (brace != std::string::npos && t[brace] == '{') {
    entry_end = t.find('}', brace);
    if (entry_end == std::string::npos) throw fail("unclosed flow map");
  }
  const std::size_t l = find_key(t, leaf, e + entry.size() + 1, entry_end);
  if (l == std::string::npos) throw fail("no such key in the entry");
  return replace_value(t, l, leaf, value);
}

}  // namespace capstep::control
