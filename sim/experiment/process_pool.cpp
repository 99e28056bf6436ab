#include "sim/experiment/process_pool.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <thread>

namespace capstep::sim {
namespace {

using Clock = std::chrono::steady_clock;

struct Running {
  std::size_t job = 0;
  pid_t pid = -1;
  int fd = -1;
  std::uint64_t done = 0;
  Clock::time_point start;
};

void draw(std::uint64_t done, std::uint64_t total, Clock::time_point start, std::size_t finished,
          std::size_t jobs) {
  // On a terminal the bar redraws in place; in a log (CI, Slurm) one line every ~10 s.
  static const bool tty = isatty(STDERR_FILENO) != 0;
  static Clock::time_point last_line{};
  const bool complete = done >= total && finished >= jobs;
  if (!tty && !complete && Clock::now() - last_line < std::chrono::seconds(10)) return;
  last_line = Clock::now();
  const double frac = total ? static_cast<double>(done) / static_cast<double>(total) : 1.0;
  const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  const double eta = frac > 0.0 ? elapsed * (1.0 - frac) / frac : 0.0;
  constexpr int kWidth = 32;
  const int filled = static_cast<int>(frac * kWidth);
  char bar[kWidth + 1];
  for (int i = 0; i < kWidth; ++i) bar[i] = i < filled ? '#' : '.';
  bar[kWidth] = '\0';
  std::fprintf(stderr, "%s[%s] %5.1f%%  %llu/%llu  jobs %zu/%zu  elapsed %4.0fs  ETA %4.0fs %s",
               tty ? "\r" : "", bar,
               100.0 * frac, static_cast<unsigned long long>(done),
               static_cast<unsigned long long>(total), finished, jobs, elapsed, eta, tty ? "" : "\n");
}

}  // namespace

std::vector<PoolResult> run_process_pool(const std::vector<PoolJob>& jobs, int workers,
                                         bool show_progress, bool in_process) {
  if (workers < 1) workers = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::vector<PoolResult> results(jobs.size());
  std::uint64_t total = 0;
  for (const auto& j : jobs) total += j.units;
  const auto start = Clock::now();

  if (in_process) {
    std::uint64_t base = 0;
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      const auto t0 = Clock::now();
      results[i].name = jobs[i].name;
      results[i].exit_status = jobs[i].run([&](std::uint64_t n) {
        if (show_progress) draw(base + n, total, start, i, jobs.size());
      });
      results[i].seconds = std::chrono::duration<double>(Clock::now() - t0).count();
      base += jobs[i].units;
    }
    if (show_progress) std::fprintf(stderr, "\n");
    return results;
  }

  std::fflush(stdout);
  std::fflush(stderr);
  std::vector<Running> running;
  std::vector<std::uint64_t> finished_units(jobs.size(), 0);
  std::size_t next = 0, finished = 0;
  while (finished < jobs.size()) {
    while (next < jobs.size() && static_cast<int>(running.size()) < workers) {
      int fds[2];
      if (pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error("pipe2 failed");
      const pid_t pid = fork();
      if (pid < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
      if (pid == 0) {
        close(fds[0]);
        const int out = fds[1];
        int rc = 1;
        try {
          rc = jobs[next].run([out](std::uint64_t n) {
            [[maybe_unused]] auto w = write(out, &n, sizeof n);
          });
        } catch (const std::exception& e) {
          std::fprintf(stderr, "\njob %s: error: %s\n", jobs[next].name.c_str(), e.what());
          rc = 1;
        }
        std::fflush(stdout);
        std::fflush(stderr);
        _exit(rc & 0x7f);
      }
      close(fds[1]);
      running.push_back({next, pid, fds[0], 0, Clock::now()});
      results[next].name = jobs[next].name;
      ++next;
    }
    std::vector<pollfd> pfds;
    for (const auto& r : running) pfds.push_back({r.fd, POLLIN, 0});
    poll(pfds.data(), pfds.size(), 500);
    for (std::size_t k = 0; k < running.size();) {
      auto& r = running[k];
      bool closed = false;
      if (pfds[k].revents & (POLLIN | POLLHUP | POLLERR)) {
        std::uint64_t buf[64];
        const ssize_t n = read(r.fd, buf, sizeof buf);
        if (n > 0) {
          r.done = buf[static_cast<std::size_t>(n) / sizeof(std::uint64_t) - 1];
        } else if (n == 0) {
          closed = true;
        }
      }
      if (closed) {
        close(r.fd);
        int status = 0;
        waitpid(r.pid, &status, 0);
        auto& res = results[r.job];
        res.exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        res.seconds = std::chrono::duration<double>(Clock::now() - r.start).count();
        finished_units[r.job] = jobs[r.job].units;
        ++finished;
        running.erase(running.begin() + static_cast<std::ptrdiff_t>(k));
        pfds.erase(pfds.begin() + static_cast<std::ptrdiff_t>(k));
        continue;
      }
      ++k;
    }
    if (show_progress) {
      std::uint64_t done = 0;
      for (auto u : finished_units) done += u;
      for (const auto& r : running) done += r.done;
      draw(done, total, start, finished, jobs.size());
    }
  }
  if (show_progress) std::fprintf(stderr, "\n");
  return results;
}

}  // namespace capstep::sim
