#pragma once
/// Process and thread settings that a hard-real-time loop needs, applied the way cyclictest and
/// ros2_control's realtime examples do, with one clear warning when a right is missing.
///
/// Process-wide (apply_process_settings): mlockall(MCL_CURRENT|MCL_FUTURE); mallopt
/// M_TRIM_THRESHOLD=-1 and M_MMAP_MAX=0 so freed heap is never returned to the kernel nor served
/// by fresh mmaps (which would fault pages in the loop); optionally hold /dev/cpu_dma_latency = 0
/// (no deep C-states) for as long as the returned guard lives.
/// Per thread (apply_thread_settings, on the loop thread): SCHED_FIFO at `priority`, CPU affinity,
/// timer slack 1 ns, and a stack pre-fault of `prefault_stack_bytes`.
/// None of these throws when a right is missing: the report names what was refused and
/// missing_rights_warning() turns it into one message saying how to grant it without root.
#include <cstddef>
#include <cstdint>
#include <string>

namespace capstep::rt {

struct RealtimeOptions {
  int priority = 0;  ///< SCHED_FIFO priority 1..99; 0 keeps the default (SCHED_OTHER) policy
  int cpu = -1;      ///< pin the loop thread to this CPU; -1 = no pinning
  bool lock_memory = false;              ///< mlockall(MCL_CURRENT | MCL_FUTURE)
  std::size_t prefault_stack_bytes = 0;  ///< stack bytes touched before the loop starts
  bool tune_malloc = false;              ///< mallopt(M_TRIM_THRESHOLD, -1), mallopt(M_MMAP_MAX, 0)
  bool hold_cpu_dma_latency = false;     ///< write 0 to /dev/cpu_dma_latency while running

  /// Everything on, as a robot loop wants it.
  static RealtimeOptions full(int priority, int cpu = -1) {
    return RealtimeOptions{priority, cpu, true, 256 * 1024, true, true};
  }
};

/// Throws std::invalid_argument with a message naming the field and the valid range: priority
/// outside 0..sched_get_priority_max(SCHED_FIFO), a CPU that does not exist or that is not in this
/// process's affinity mask, an absurd stack pre-fault.
void validate_realtime_options(const RealtimeOptions& options);

/// The lowest-numbered CPU in this process's affinity mask (0 if the mask cannot be read).
/// cyclictest 2.x pins its first measurement thread there when no -a is given.
int first_allowed_cpu() noexcept;

/// Rights that were needed and refused.
enum MissingRight : unsigned {
  kMissingRtPrio = 1U << 0,      ///< SCHED_FIFO refused: CAP_SYS_NICE / RLIMIT_RTPRIO
  kMissingMemlock = 1U << 1,     ///< mlockall refused: CAP_IPC_LOCK / RLIMIT_MEMLOCK
  kMissingDmaLatency = 1U << 2,  ///< /dev/cpu_dma_latency not writable
};

/// What was applied. Plain data, filled by the apply_* functions.
struct RealtimeReport {
  bool sched_fifo = false;
  int priority = 0;
  bool pinned = false;
  int cpu = -1;
  bool memory_locked = false;
  bool malloc_tuned = false;
  bool dma_latency_held = false;
  std::size_t stack_prefaulted_bytes = 0;
  unsigned missing = 0;    ///< MissingRight bits
  int affinity_error = 0;  ///< errno of a failed pthread_setaffinity_np (0 = ok or not asked)
};

/// Holds a /dev/cpu_dma_latency request (0 us) open; the kernel drops it when the fd closes.
class CpuDmaLatencyRequest {
 public:
  CpuDmaLatencyRequest() = default;
  /// Opens the device and writes 0; false (and no fd) when not permitted or not present.
  bool acquire() noexcept;
  ~CpuDmaLatencyRequest();
  CpuDmaLatencyRequest(const CpuDmaLatencyRequest&) = delete;
  CpuDmaLatencyRequest& operator=(const CpuDmaLatencyRequest&) = delete;
  bool held() const noexcept { return fd_ >= 0; }

 private:
  int fd_ = -1;
};

/// Applies the process-wide settings; `dma` receives the latency request if asked for.
void apply_process_settings(const RealtimeOptions& options, CpuDmaLatencyRequest& dma,
                            RealtimeReport& report) noexcept;
/// Applies the settings of the calling thread (call it on the loop thread). No allocation.
void apply_thread_settings(const RealtimeOptions& options, RealtimeReport& report) noexcept;

/// One warning naming each missing right, the current limit and how to grant it (setcap,
/// limits.d, systemd unit); empty when nothing is missing.
std::string missing_rights_warning(const RealtimeReport& report);
/// Prints missing_rights_warning() to stderr, at most once per process.
void warn_missing_rights_once(const RealtimeReport& report);

}  // namespace capstep::rt
