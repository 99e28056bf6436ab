#pragma once
// Running the built `capstep` command (CAPSTEP_EXE) from end-to-end tests.
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace capstep::test {

struct CliResult {
  int status = -1;     ///< exit status; -1 if it did not exit normally
  std::string output;  ///< stdout and stderr, interleaved
};

/// Runs `capstep <args>` through the shell and waits for it.
inline CliResult run_capstep(const std::string& args) {
  CliResult r;
  const std::string cmd = std::string(CAPSTEP_EXE) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) r.output += buf;
  const int rc = pclose(p);
  r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  return r;
}

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A path in the temporary folder with nothing at it.
inline std::filesystem::path fresh_path(const std::string& name) {
  const std::filesystem::path d = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(d);
  return d;
}

/// A new, empty folder of its own in the temporary folder (mkdtemp): tests running at the same
/// time never share it.
inline std::filesystem::path unique_temp_dir(const std::string& prefix) {
  std::string pattern = (std::filesystem::temp_directory_path() / (prefix + "-XXXXXX")).string();
  if (mkdtemp(pattern.data()) == nullptr) return {};
  return pattern;
}

}  // namespace capstep::test
