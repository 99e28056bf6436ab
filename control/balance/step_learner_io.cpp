// Save/load of the learned step-size table. Format (text, version 1, one item per line):
//   capstep-step-learner 1
//   y <y_min> <y_max> <y_nodes>
//   ydot <ydot_min> <ydot_max> <ydot_nodes>
//   alpha <alpha>
//   values            followed by y_nodes lines of ydot_nodes values each
//   checksum <16 hex digits>   FNV-1a 64 of the value lines' bytes, newlines included
// Numbers are written with 17 significant digits so a round trip is exact.
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "control/balance/step_learner.hpp"

namespace capstep::control {
namespace {

constexpr const char* kMagic = "capstep-step-learner";
constexpr int kVersion = 1;

std::uint64_t fnv1a(const std::string& s, std::uint64_t h = 1469598103934665603ULL) {
  for (const unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h;
}

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

[[noreturn]] void fail(const std::string& path, int line, const std::string& what) {
  std::ostringstream os;
  os << path << ":" << line << ": " << what;
  throw std::runtime_error(os.str());
}

// Reads and checks one header line "<key> <numbers...>".
std::istringstream expect_key(std::istream& in, const std::string& path, int& line,
                              const char* key) {
  std::string text;
  ++line;
  if (!std::getline(in, text))
    fail(path, line, std::string("missing '") + key + "' line (truncated file?)");
  std::istringstream ls(text);
  std::string k;
  ls >> k;
  if (k != key) fail(path, line, std::string("expected '") + key + "', found '" + k + "'");
  return ls;
}

bool same(double a, double b) { return std::abs(a - b) <= 1e-12 * (1.0 + std::abs(a)); }

}  // namespace

void StepLearner::save(const std::string& path) const {
  std::ostringstream body;
  const int n = params_.ydot_nodes;
  for (int iy = 0; iy < params_.y_nodes; ++iy) {
    for (int id = 0; id < n; ++id) {
      body << (id ? " " : "") << fmt(f_[static_cast<std::size_t>(iy) * n + id]);
    }
    body << "\n";
  }
  const std::string values = body.str();
  std::ostringstream out;
  out << kMagic << " " << kVersion << "\n"
      << "y " << fmt(params_.y_min) << " " << fmt(params_.y_max) << " " << params_.y_nodes << "\n"
      << "ydot " << fmt(params_.ydot_min) << " " << fmt(params_.ydot_max) << " " << n << "\n"
      << "alpha " << fmt(alpha_) << "\n"
      << "values\n"
      << values;
  char sum[32];
  std::snprintf(sum, sizeof sum, "%016llx", static_cast<unsigned long long>(fnv1a(values)));
  out << "checksum " << sum << "\n";
  const std::string text = out.str();

  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  std::FILE* file = std::fopen(tmp.c_str(), "wb");
  if (!file) {
    throw std::runtime_error(path + ": cannot create '" + tmp + "': " + std::strerror(errno) +
                             "; check that the folder exists and is writable");
  }
  const bool ok = std::fwrite(text.data(), 1, text.size(), file) == text.size() &&
                  std::fflush(file) == 0 && ::fsync(::fileno(file)) == 0;
  const int write_errno = errno;
  if (std::fclose(file) != 0 || !ok) {
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": writing the learner table failed: " +
                             std::strerror(write_errno) + " (old file left unchanged)");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot replace the learner table: " + std::strerror(e));
  }
}

void StepLearner::load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw std::runtime_error(path + ": cannot open the learner table: " + std::strerror(errno));
  }
  int line = 0;
  {
    std::istringstream ls = expect_key(in, path, line, kMagic);
    int version = 0;
    if (!(ls >> version)) fail(path, line, "missing format version");
    if (version != kVersion) {
      fail(path, line,
           "format version " + std::to_string(version) + " is not supported (this build reads " +
               std::to_string(kVersion) + "); delete the file to start learning from f = 0");
    }
  }
  const std::string grid_fix =
      "; the table was learned on a different grid or alpha: restore that learner config or delete "
      "the "
      "file to relearn from f = 0";
  auto check_axis = [&](const char* key, double lo, double hi, int nodes) {
    std::istringstream ls = expect_key(in, path, line, key);
    double flo = 0, fhi = 0;
    int fn = 0;
    if (!(ls >> flo >> fhi >> fn)) fail(path, line, std::string("malformed '") + key + "' line");
    if (!same(flo, lo) || !same(fhi, hi) || fn != nodes) {
      std::ostringstream os;
      os << key << " axis is [" << flo << ", " << fhi << "] with " << fn
         << " nodes, the config says [" << lo << ", " << hi << "] with " << nodes << grid_fix;
      fail(path, line, os.str());
    }
  };
  check_axis("y", params_.y_min, params_.y_max, params_.y_nodes);
  check_axis("ydot", params_.ydot_min, params_.ydot_max, params_.ydot_nodes);
  {
    std::istringstream ls = expect_key(in, path, line, "alpha");
    double a = 0;
    if (!(ls >> a)) fail(path, line, "malformed 'alpha' line");
    if (!same(a, alpha_)) {
      fail(path, line, "alpha is " + fmt(a) + ", the controller uses " + fmt(alpha_) + grid_fix);
    }
  }
  expect_key(in, path, line, "values");

  std::vector<double> values(f_.size());
  std::string values_text;
  double worst = 0.0;  // the largest |f| in the file, checked against the bound after the checksum
  int worst_line = 0;
  const int n = params_.ydot_nodes;
  for (int iy = 0; iy < params_.y_nodes; ++iy) {
    std::string text;
    ++line;
    if (!std::getline(in, text))
      fail(path, line, "truncated: expected " + std::to_string(params_.y_nodes) + " value rows");
    values_text += text + "\n";
    std::istringstream ls(text);
    for (int id = 0; id < n; ++id) {
      double v = 0;
      if (!(ls >> v))
        fail(path, line,
             "row " + std::to_string(iy) + " has fewer than " + std::to_string(n) + " numbers");
      if (!std::isfinite(v)) fail(path, line, "value " + fmt(v) + " is not a finite number");
      if (std::abs(v) > worst) {
        worst = std::abs(v);
        worst_line = line;
      }
      values[static_cast<std::size_t>(iy) * n + id] = v;
    }
    std::string extra;
    if (ls >> extra)
      fail(path, line,
           "row " + std::to_string(iy) + " has more than " + std::to_string(n) + " numbers");
  }
  {
    std::istringstream ls = expect_key(in, path, line, "checksum");
    std::string hex;
    ls >> hex;
    char sum[32];
    std::snprintf(sum, sizeof sum, "%016llx", static_cast<unsigned long long>(fnv1a(values_text)));
    if (hex != sum)
      fail(path, line, "checksum mismatch: the file is corrupt; delete it to relearn");
  }
  if (worst > params_.max_correction * (1 + 1e-12)) {
    // Rounded up, so the suggested bound does admit the table.
    const double at_least = std::ceil(worst * 1e4) / 1e4;
    char what[256];
    std::snprintf(what, sizeof what,
                  "correction %.4f m exceeds learner.max_correction = %.4g m of the balance config "
                  "(the table was learned with a larger bound): delete the file to start from "
                  "f = 0, or raise max_correction to at least %.4f",
                  worst, params_.max_correction, at_least);
    fail(path, worst_line, what);
  }
  f_ = std::move(values);
  reset_step();
}

}  // namespace capstep::control
