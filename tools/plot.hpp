#pragma once
/// Results people look at: a CSV with the numbers and a PNG drawn from it by gnuplot (pngcairo).
/// write_csv() writes the table; render_png() writes the gnuplot script next to the PNG
/// (`<png>.gp`, so the plot can be re-drawn or edited) and runs gnuplot on it. When gnuplot is
/// missing or fails, render_png() prints one warning naming the fix and returns false; the CSV
/// and the script stay, so nothing is lost.
#include <string>
#include <vector>

namespace capstep::tools {

/// Column-major table: `columns[c][row]`; every column as long as the first.
struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<double>> columns;
};

/// Writes `table` to `path` (throws std::runtime_error naming the path on failure).
void write_csv(const std::string& path, const CsvTable& table);

struct PlotSeries {
  std::string csv_path;
  int x_column = 1;  ///< 1-based, as gnuplot's `using`
  int y_column = 2;
  std::string title;
  std::string style = "lines";  ///< gnuplot `with` clause, e.g. "steps", "points pt 7"
};

struct PlotSpec {
  std::string title;
  std::string xlabel;
  std::string ylabel;
  bool log_y = false;
  std::string xrange;  ///< e.g. "[0:200]"; empty = auto
  std::string yrange;
  int width = 1000;
  int height = 600;
  std::vector<PlotSeries> series;
};

/// The gnuplot script that draws `spec` into `png_path`.
std::string gnuplot_script(const PlotSpec& spec, const std::string& png_path);
/// Writes `<png_path>.gp` and runs gnuplot; false (with one warning on stderr) if it could not.
bool render_png(const PlotSpec& spec, const std::string& png_path);
/// Same for a hand-written script (one that PlotSpec cannot express, e.g. a field drawing).
bool render_script(const std::string& script, const std::string& png_path);

}  // namespace capstep::tools
