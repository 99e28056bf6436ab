// Real-time process and thread settings (see the header), and the one missing-rights warning.
#include "rt/realtime_setup.hpp"

#include <alloca.h>
#include <fcntl.h>
#include <malloc.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace capstep::rt {
namespace {

constexpr std::size_t kMaxPrefaultBytes = 64U * 1024U * 1024U;

std::string cpu_list(const cpu_set_t& set) {
  std::string out;
  for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu) {
    if (!CPU_ISSET(cpu, &set)) continue;
    int last = cpu;
    while (last + 1 < CPU_SETSIZE && CPU_ISSET(last + 1, &set)) ++last;
    if (!out.empty()) out += ',';
    out += std::to_string(cpu);
    if (last > cpu) out += '-' + std::to_string(last);
    cpu = last;
  }
  return out.empty() ? "none" : out;
}

std::string limit_text(int resource, const char* unit) {
  rlimit lim{};
  if (getrlimit(resource, &lim) != 0) return "unknown";
  if (lim.rlim_cur == RLIM_INFINITY) return "unlimited";
  return std::to_string(lim.rlim_cur) + unit;
}

// Touches `bytes` of stack below the caller so those pages are resident (and locked with
// mlockall) before the first cycle; noinline keeps the alloca in its own frame.
[[gnu::noinline]] void prefault_stack(std::size_t bytes) noexcept {
  auto* p = static_cast<volatile unsigned char*>(alloca(bytes));
  const auto page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
  for (std::size_t i = 0; i < bytes; i += page) p[i] = 0;
  p[bytes - 1] = 0;
}

}  // namespace

void validate_realtime_options(const RealtimeOptions& options) {
  const int max_prio = sched_get_priority_max(SCHED_FIFO);
  const int min_prio = sched_get_priority_min(SCHED_FIFO);
  if (options.priority != 0 && (options.priority < min_prio || options.priority > max_prio)) {
    throw std::invalid_argument("priority " + std::to_string(options.priority) +
                                " is out of range: SCHED_FIFO priorities are " +
                                std::to_string(min_prio) + ".." + std::to_string(max_prio) +
                                " (0 keeps the default scheduler)");
  }
  if (options.cpu < -1) {
    throw std::invalid_argument("cpu " + std::to_string(options.cpu) +
                                " is invalid: give a CPU number >= 0, or -1 for no pinning");
  }
  if (options.cpu >= 0) {
    cpu_set_t allowed;
    CPU_ZERO(&allowed);
    if (sched_getaffinity(0, sizeof(allowed), &allowed) != 0) CPU_ZERO(&allowed);
    const long configured = sysconf(_SC_NPROCESSORS_CONF);
    if (options.cpu >= CPU_SETSIZE || options.cpu >= configured) {
      throw std::invalid_argument(
          "cpu " + std::to_string(options.cpu) + " does not exist: this machine has CPUs 0-" +
          std::to_string(configured - 1) + " (usable here: " + cpu_list(allowed) + ")");
    }
    if (!CPU_ISSET(options.cpu, &allowed)) {
      throw std::invalid_argument("cpu " + std::to_string(options.cpu) +
                                  " is not in this process's affinity mask (usable: " +
                                  cpu_list(allowed) + "); check taskset/cgroup cpusets");
    }
  }
  if (options.prefault_stack_bytes > kMaxPrefaultBytes) {
    throw std::invalid_argument("prefault_stack_bytes " +
                                std::to_string(options.prefault_stack_bytes) +
                                " is too large (at most 64 MiB)");
  }
}

int first_allowed_cpu() noexcept {
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  if (sched_getaffinity(0, sizeof(allowed), &allowed) != 0) return 0;
  for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu)
    if (CPU_ISSET(cpu, &allowed)) return cpu;
  return 0;
}

bool CpuDmaLatencyRequest::acquire() noexcept {
  if (fd_ >= 0) return true;
  const int fd = open("/dev/cpu_dma_latency", O_WRONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const std::int32_t zero = 0;
  if (write(fd, &zero, sizeof(zero)) != static_cast<ssize_t>(sizeof(zero))) {
    close(fd);
    return false;
  }
  fd_ = fd;
  return true;
}

CpuDmaLatencyRequest::~CpuDmaLatencyRequest() {
  if (fd_ >= 0) close(fd_);
}

void apply_process_settings(const RealtimeOptions& options, CpuDmaLatencyRequest& dma,
                            RealtimeReport& report) noexcept {
  if (options.tune_malloc) {
    // Never give heap back to the kernel and never serve allocations by mmap: both would
    // page-fault later, inside the loop.
    report.malloc_tuned = mallopt(M_TRIM_THRESHOLD, -1) == 1 && mallopt(M_MMAP_MAX, 0) == 1;
  }
  if (options.lock_memory) {
    report.memory_locked = mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
    if (!report.memory_locked) report.missing |= kMissingMemlock;
  }
  if (options.hold_cpu_dma_latency) {
    report.dma_latency_held = dma.acquire();
    if (!report.dma_latency_held) report.missing |= kMissingDmaLatency;
  }
}

void apply_thread_settings(const RealtimeOptions& options, RealtimeReport& report) noexcept {
  prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);  // matters only without SCHED_FIFO
  if (options.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(options.cpu, &set);
    report.affinity_error = pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
    report.pinned = report.affinity_error == 0;
    report.cpu = report.pinned ? options.cpu : -1;
  }
  if (options.priority > 0) {
    sched_param param{};
    param.sched_priority = options.priority;
    report.sched_fifo = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param) == 0;
    report.priority = report.sched_fifo ? options.priority : 0;
    if (!report.sched_fifo) report.missing |= kMissingRtPrio;
  }
  if (options.prefault_stack_bytes > 0) {
    prefault_stack(options.prefault_stack_bytes);
    report.stack_prefaulted_bytes = options.prefault_stack_bytes;
  }
}

std::string missing_rights_warning(const RealtimeReport& report) {
  if (report.missing == 0) return {};
  std::string w =
      "capstep: warning: running without full real-time rights, latency will be worse:\n";
  if (report.missing & kMissingRtPrio) {
    w += "  - SCHED_FIFO was refused: needs CAP_SYS_NICE or an RLIMIT_RTPRIO at least the priority "
         "(now ulimit -r = " +
         limit_text(RLIMIT_RTPRIO, "") + ")\n";
  }
  if (report.missing & kMissingMemlock) {
    w += "  - mlockall was refused: needs CAP_IPC_LOCK or RLIMIT_MEMLOCK unlimited (now ulimit -l "
         "= " +
         limit_text(RLIMIT_MEMLOCK, " bytes") + ")\n";
  }
  if (report.missing & kMissingDmaLatency) {
    w += "  - /dev/cpu_dma_latency is not writable (root only by default; a udev rule can give a "
         "group write access), so CPUs may enter deep idle states\n";
  }
  w += "  Grant without running as root, one of:\n"
       "    sudo setcap cap_sys_nice,cap_ipc_lock+ep \"$(command -v capstep)\"\n"
       "    /etc/security/limits.d/capstep.conf: '@realtime - rtprio 99' and "
       "'@realtime - memlock unlimited' (add yourself to group realtime, log in again, check "
       "ulimit -r -l)\n"
       "    a systemd unit with LimitRTPRIO=99, LimitMEMLOCK=infinity, CPUSchedulingPolicy=fifo, "
       "CPUSchedulingPriority=80\n";
  return w;
}

void warn_missing_rights_once(const RealtimeReport& report) {
  static std::atomic<bool> warned{false};
  if (report.missing == 0 || warned.exchange(true)) return;
  const std::string w = missing_rights_warning(report);
  std::fputs(w.c_str(), stderr);
}

}  // namespace capstep::rt
