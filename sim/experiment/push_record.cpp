// CSV storage of push records: one row per push, per step energy, per series sample and per
// trajectory sample, keyed by (controller, run, push).
#include "sim/experiment/push_record.hpp"

#include <charconv>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <tuple>

namespace capstep::sim {
namespace {

namespace fs = std::filesystem;
using Key = std::tuple<std::string, std::int32_t, std::int32_t>;

class AtomicFile {
 public:
  explicit AtomicFile(fs::path path) : path_(std::move(path)), tmp_(path_.string() + ".tmp") {
    out_.open(tmp_, std::ios::trunc);
    if (!out_) throw std::runtime_error(tmp_.string() + ": cannot open for writing");
    out_.precision(17);
  }
  std::ofstream& out() { return out_; }
  void commit() {
    out_.close();
    if (!out_) throw std::runtime_error(tmp_.string() + ": write failed (disk full?)");
    fs::rename(tmp_, path_);
  }
  ~AtomicFile() {
    if (out_.is_open()) {
      out_.close();
      std::error_code ec;
      fs::remove(tmp_, ec);
    }
  }
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

 private:
  fs::path path_, tmp_;
  std::ofstream out_;
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

struct CsvReader {
  fs::path path;
  std::ifstream in;
  int line_no = 0;
  std::size_t columns = 0;

  CsvReader(fs::path p, const std::string& header) : path(std::move(p)), in(path) {
    if (!in) throw std::runtime_error(path.string() + ": missing (is this a push shard directory?)");
    std::string line;
    if (!std::getline(in, line) || line != header)
      throw std::runtime_error(path.string() + ":1: header must be '" + header + "'");
    line_no = 1;
    columns = split(header).size();
  }
  bool next(std::vector<std::string>& cells) {
    std::string line;
    while (std::getline(in, line)) {
      ++line_no;
      if (line.empty()) continue;
      cells = split(line);
      if (cells.size() != columns) fail("expected " + std::to_string(columns) + " columns");
      return true;
    }
    return false;
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error(path.string() + ":" + std::to_string(line_no) + ": " + what);
  }
  double number(const std::string& s) const {
    double v = 0.0;
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc{} || p != s.data() + s.size()) fail("'" + s + "' is not a number");
    return v;
  }
  std::int32_t integer(const std::string& s) const {
    std::int32_t v = 0;
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc{} || p != s.data() + s.size()) fail("'" + s + "' is not an integer");
    return v;
  }
};

constexpr const char* kPushesHeader =
    "controller,run,push,impulse_n_s,gait_phase,fell,time_to_fall_s,energy_dt_s,window_s,recovered";
constexpr const char* kStepsHeader = "controller,run,push,step,excess_energy";
constexpr const char* kSeriesHeader = "controller,run,push,t_s,excess_energy";
constexpr const char* kTrajectoryHeader = "controller,run,push,t_s,y_m,ydot_m_s";

}  // namespace

void write_push_records(const fs::path& dir, const std::vector<PushRecord>& records) {
  fs::create_directories(dir);
  AtomicFile pushes(dir / "pushes.csv"), steps(dir / "steps.csv"), series(dir / "series.csv"),
      traj(dir / "trajectories.csv");
  pushes.out() << kPushesHeader << '\n';
  steps.out() << kStepsHeader << '\n';
  series.out() << kSeriesHeader << '\n';
  traj.out() << kTrajectoryHeader << '\n';
  for (const auto& r : records) {
    const std::string key = r.controller + ',' + std::to_string(r.run) + ',' + std::to_string(r.push);
    pushes.out() << key << ',' << r.impulse_n_s << ',' << r.gait_phase << ',' << (r.fell ? 1 : 0)
                 << ',' << r.time_to_fall_s << ',' << r.energy_dt_s << ',' << r.window_s << ','
                 << (r.recovered ? 1 : 0) << '\n';
    for (std::size_t s = 0; s < r.step_excess_energy.size(); ++s)
      steps.out() << key << ',' << s << ',' << r.step_excess_energy[s] << '\n';
    for (std::size_t i = 0; i < r.excess_energy_series.size(); ++i)
      series.out() << key << ',' << static_cast<double>(i) * r.energy_dt_s << ','
                   << r.excess_energy_series[i] << '\n';
    for (const auto& p : r.trajectory)
      traj.out() << key << ',' << p.t_s << ',' << p.y_m << ',' << p.ydot_m_s << '\n';
  }
  pushes.commit();
  steps.commit();
  series.commit();
  traj.commit();
}

std::vector<PushRecord> read_push_records(const fs::path& dir) {
  std::vector<PushRecord> records;
  std::map<Key, std::size_t> index;
  std::vector<std::string> c;
  {
    CsvReader in(dir / "pushes.csv", kPushesHeader);
    while (in.next(c)) {
      PushRecord r;
      r.controller = c[0];
      r.run = in.integer(c[1]);
      r.push = in.integer(c[2]);
      r.impulse_n_s = in.number(c[3]);
      r.gait_phase = in.number(c[4]);
      if (c[5] != "0" && c[5] != "1") in.fail("fell must be 0 or 1");
      r.fell = c[5] == "1";
      r.time_to_fall_s = in.number(c[6]);
      r.energy_dt_s = in.number(c[7]);
      r.window_s = in.number(c[8]);
      if (c[9] != "0" && c[9] != "1") in.fail("recovered must be 0 or 1");
      r.recovered = c[9] == "1";
      if (!index.emplace(Key{r.controller, r.run, r.push}, records.size()).second)
        in.fail("duplicate push " + c[0] + " run " + c[1] + " push " + c[2]);
      records.push_back(std::move(r));
    }
  }
  auto find = [&](CsvReader& in, const std::vector<std::string>& cells) -> PushRecord& {
    auto it = index.find(Key{cells[0], in.integer(cells[1]), in.integer(cells[2])});
    if (it == index.end()) in.fail("row refers to a push not listed in pushes.csv");
    return records[it->second];
  };
  {
    CsvReader in(dir / "steps.csv", kStepsHeader);
    while (in.next(c)) {
      auto& r = find(in, c);
      const auto s = static_cast<std::size_t>(in.integer(c[3]));
      if (s != r.step_excess_energy.size()) in.fail("step indices must be consecutive from 0");
      r.step_excess_energy.push_back(in.number(c[4]));
    }
  }
  {
    CsvReader in(dir / "series.csv", kSeriesHeader);
    while (in.next(c)) find(in, c).excess_energy_series.push_back(in.number(c[4]));
  }
  {
    CsvReader in(dir / "trajectories.csv", kTrajectoryHeader);
    while (in.next(c))
      find(in, c).trajectory.push_back({in.number(c[3]), in.number(c[4]), in.number(c[5])});
  }
  return records;
}

}  // namespace capstep::sim
