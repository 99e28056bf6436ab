// CSV + gnuplot PNG helper (see the header).
#include "tools/plot.hpp"

#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>

extern char** environ;

namespace capstep::tools {
namespace {

std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

}  // namespace

void write_csv(const std::string& path, const CsvTable& table) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) {
    throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  }
  for (std::size_t c = 0; c < table.header.size(); ++c)
    std::fprintf(f, "%s%s", c ? "," : "", table.header[c].c_str());
  std::fputc('\n', f);
  const std::size_t rows = table.columns.empty() ? 0 : table.columns[0].size();
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < table.columns.size(); ++c) {
      const double v = r < table.columns[c].size() ? table.columns[c][r] : 0.0;
      std::fprintf(f, "%s%.10g", c ? "," : "", v);
    }
    std::fputc('\n', f);
  }
  const bool ok = std::ferror(f) == 0;
  if (std::fclose(f) != 0 || !ok) throw std::runtime_error("error writing " + path);
}

std::string gnuplot_script(const PlotSpec& spec, const std::string& png_path) {
  std::string s;
  s += "set terminal pngcairo size " + std::to_string(spec.width) + "," +
       std::to_string(spec.height) + " enhanced font 'sans,10'\n";
  s += "set output " + quoted(png_path) + "\n";
  s += "set datafile separator ','\n";
  s += "set key top right\nset grid\n";
  s += "set title " + quoted(spec.title) + " noenhanced\n";
  s += "set xlabel " + quoted(spec.xlabel) + "\n";
  s += "set ylabel " + quoted(spec.ylabel) + "\n";
  if (spec.log_y) s += "set logscale y\n";
  if (!spec.xrange.empty()) s += "set xrange " + spec.xrange + "\n";
  if (!spec.yrange.empty()) s += "set yrange " + spec.yrange + "\n";
  s += "plot ";
  for (std::size_t i = 0; i < spec.series.size(); ++i) {
    const PlotSeries& p = spec.series[i];
    if (i) s += ", \\\n     ";
    s += quoted(p.csv_path) + " using " + std::to_string(p.x_column) + ":" +
         std::to_string(p.y_column) + " skip 1 with " + p.style + " title " + quoted(p.title) +
         " noenhanced";
  }
  s += "\n";
  return s;
}

bool render_png(const PlotSpec& spec, const std::string& png_path) {
  return render_script(gnuplot_script(spec, png_path), png_path);
}

bool render_script(const std::string& script, const std::string& png_path) {
  const std::string script_path = png_path + ".gp";
  {
    std::ofstream out(script_path);
    out << script;
    if (!out) {
      std::fprintf(stderr, "capstep: warning: cannot write %s; no plot drawn\n",
                   script_path.c_str());
      return false;
    }
  }
  char gnuplot[] = "gnuplot";
  std::string script_arg = script_path;
  char* argv[] = {gnuplot, script_arg.data(), nullptr};
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, "gnuplot", nullptr, nullptr, argv, environ);
  if (rc != 0) {
    std::fprintf(stderr,
                 "capstep: warning: gnuplot not found (%s), so %s was not drawn; install it "
                 "(sudo apt-get install gnuplot-nox) and run: gnuplot %s\n",
                 std::strerror(rc), png_path.c_str(), script_path.c_str());
    return false;
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::fprintf(stderr, "capstep: warning: gnuplot failed on %s; %s not drawn\n",
                 script_path.c_str(), png_path.c_str());
    return false;
  }
  return true;
}

}  // namespace capstep::tools
