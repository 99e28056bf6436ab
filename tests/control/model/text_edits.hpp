#pragma once
// Reading and editing config and URDF text in the model tests: a file's text, one replacement,
// the line a piece of text starts on (for the line numbers errors must name).
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>

namespace capstep::test {

inline std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::string replace_once(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << "test setup: '" << from << "' not found";
  if (pos != std::string::npos) s.replace(pos, from.size(), to);
  return s;
}

/// 1-based line of the first occurrence of `needle`.
inline int line_of(const std::string& text, const std::string& needle) {
  const auto pos = text.find(needle);
  return 1 +
         static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(pos), '\n'));
}

/// ":<line>" (built with a stream: GCC 12 warns falsely on string concatenation here).
inline std::string colon_line(int line) {
  std::ostringstream s;
  s << ':' << line;
  return s.str();
}

}  // namespace capstep::test
