#pragma once
// Test helper: "FF FF FD" -> bytes.
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

namespace capstep::test {
inline std::vector<std::uint8_t> hex(const std::string& s) {
  std::vector<std::uint8_t> out;
  std::istringstream in(s);
  std::string tok;
  while (in >> tok) out.push_back(static_cast<std::uint8_t>(std::stoul(tok, nullptr, 16)));
  return out;
}
}  // namespace capstep::test
