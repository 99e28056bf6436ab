// cyclictest side-by-side runs: argv, process spawn with captured output, histogram parsing.
#include "rt/cyclictest.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <stdexcept>
#include <utility>

extern char** environ;

namespace capstep::rt {
namespace {

bool parse_u64(std::string_view text, std::uint64_t& out) {
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
  return ec == std::errc{} && ptr == text.data() + text.size();
}

// "# Key: 00012" -> 12 (the first thread's column).
bool field(std::string_view line, std::string_view key, std::int64_t& out) {
  if (line.substr(0, key.size()) != key) return false;
  std::string_view rest = line.substr(key.size());
  while (!rest.empty() && rest.front() == ' ') rest.remove_prefix(1);
  const std::size_t end = rest.find(' ');
  std::uint64_t v = 0;
  if (!parse_u64(rest.substr(0, end), v)) return false;
  out = static_cast<std::int64_t>(v);
  return true;
}

}  // namespace

std::vector<std::string> cyclictest_arguments(const CyclictestOptions& o) {
  std::vector<std::string> args;
  if (o.lock_memory) args.emplace_back("-m");
  args.emplace_back("-q");
  if (o.priority > 0) {
    args.emplace_back("-p");
    args.push_back(std::to_string(o.priority));
  }
  args.emplace_back("-i");
  args.push_back(std::to_string(o.period_us));
  args.emplace_back("-h");
  args.push_back(std::to_string(o.histogram_range_us));
  args.emplace_back("-l");
  args.push_back(std::to_string(o.loops));
  if (o.cpu >= 0) {
    args.emplace_back("-a");
    args.push_back(std::to_string(o.cpu));
  }
  return args;
}

CyclictestRun parse_cyclictest_output(std::string_view output, LatencyHistogram& into) {
  LatencyHistogram slice(into.range_us(), 0);
  CyclictestRun run;
  bool have_min = false, have_avg = false, have_max = false, have_overflows = false;
  std::uint64_t in_range = 0;
  while (!output.empty()) {
    const std::size_t nl = output.find('\n');
    std::string_view line = output.substr(0, nl);
    output.remove_prefix(nl == std::string_view::npos ? output.size() : nl + 1);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty()) continue;
    if (line.front() == '#') {
      have_min |= field(line, "# Min Latencies:", run.min_us);
      have_avg |= field(line, "# Avg Latencies:", run.avg_us);
      have_max |= field(line, "# Max Latencies:", run.max_us);
      std::int64_t overflows = 0;
      if (field(line, "# Histogram Overflows:", overflows)) {
        have_overflows = true;
        run.overflows = static_cast<std::uint64_t>(overflows);
      }
      continue;
    }
    // Histogram row: "BIN COUNT" (one count column per thread; we run one thread).
    const std::size_t space = line.find(' ');
    if (space == std::string_view::npos) continue;
    std::string_view count_text = line.substr(space + 1);
    count_text = count_text.substr(0, count_text.find(' '));
    std::uint64_t bin = 0, count = 0;
    if (!parse_u64(line.substr(0, space), bin) || !parse_u64(count_text, count)) continue;
    slice.add_bin_count(static_cast<std::int64_t>(bin), count);
    in_range += count;
  }
  if (!have_min || !have_avg || !have_max || !have_overflows) {
    throw std::runtime_error(
        "cyclictest output has no '# Min/Avg/Max Latencies' and '# Histogram Overflows' lines "
        "(was it run with -q -h?)");
  }
  slice.add_bin_count(into.range_us(), run.overflows);
  run.samples = in_range + run.overflows;
  slice.set_exact_stats(run.min_us * 1000, run.max_us * 1000,
                        run.avg_us * 1000 * static_cast<std::int64_t>(run.samples));
  into.merge(slice);
  return run;
}

std::string run_cyclictest(const CyclictestOptions& options) {
  std::vector<std::string> args;
  args.reserve(16);
  args.push_back(options.executable);
  for (std::string& a : cyclictest_arguments(options)) args.push_back(std::move(a));
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  int pipe_fds[2];
  if (pipe2(pipe_fds, O_CLOEXEC) != 0)
    throw std::runtime_error("pipe: " + std::string(std::strerror(errno)));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], STDERR_FILENO);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(pipe_fds[1]);
  if (rc != 0) {
    close(pipe_fds[0]);
    if (rc == ENOENT) {
      throw std::runtime_error("'" + options.executable +
                               "' not found on PATH: install Debian's rt-tests package "
                               "(sudo apt-get install rt-tests)");
    }
    throw std::runtime_error("cannot start " + options.executable + ": " + std::strerror(rc));
  }
  std::string output;
  char buffer[65536];
  for (;;) {
    const ssize_t n = read(pipe_fds[0], buffer, sizeof(buffer));
    if (n > 0) {
      output.append(buffer, static_cast<std::size_t>(n));
    } else if (n == 0 || errno != EINTR) {
      break;
    }
  }
  close(pipe_fds[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::string command;
    for (const std::string& a : args) command += (command.empty() ? "" : " ") + a;
    const std::string tail = output.size() > 600 ? output.substr(output.size() - 600) : output;
    throw std::runtime_error(
        "'" + command + "' failed (" +
        (WIFEXITED(status) ? "exit " + std::to_string(WEXITSTATUS(status)) : "killed by signal") +
        "): " + tail);
  }
  return output;
}

}  // namespace capstep::rt
