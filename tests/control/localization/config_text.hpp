#pragma once
// The localization config tests' helpers: a shipped config's text, and the message a loader
// throws for an edited one ("" when it loads).
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace capstep::test {

inline std::string shipped_config_text(const std::string& name) {
  std::ifstream in(std::string(CAPSTEP_SOURCE_DIR) + "/config/" + name);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

template <class Load>
std::string load_error(Load load, const std::string& text, const std::string& file) {
  try {
    load(text, file);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace capstep::test
