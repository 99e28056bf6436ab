// Background load threads for latency measurements (see the header).
#include "rt/load_generator.hpp"

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace capstep::rt {
namespace {

void busy_load(const std::atomic<bool>& stop, std::atomic<std::uint64_t>& work) {
  std::uint64_t x = 88172645463325252ULL;
  while (!stop.load(std::memory_order_relaxed)) {
    for (int i = 0; i < 100'000; ++i) {
      x ^= x << 13;
      x ^= x >> 7;
      x ^= x << 17;
    }
    asm volatile("" : : "r"(x));
    work.fetch_add(1, std::memory_order_relaxed);
  }
}

void alloc_load(const std::atomic<bool>& stop, std::atomic<std::uint64_t>& work) {
  void* slots[64] = {};
  std::uint32_t r = 12345;
  while (!stop.load(std::memory_order_relaxed)) {
    for (int i = 0; i < 1000; ++i) {
      r = r * 1664525U + 1013904223U;
      void*& slot = slots[r % 64];
      std::free(slot);
      slot = std::malloc(16 + (r >> 8) % 65536);
      if (slot != nullptr) static_cast<char*>(slot)[0] = 1;
    }
    work.fetch_add(1, std::memory_order_relaxed);
  }
  for (void* p : slots) std::free(p);
}

void memory_load(const std::atomic<bool>& stop, std::atomic<std::uint64_t>& work) {
  constexpr std::size_t kBytes = 64U * 1024U * 1024U;
  auto buffer = std::make_unique<unsigned char[]>(kBytes);
  unsigned char value = 0;
  while (!stop.load(std::memory_order_relaxed)) {
    for (std::size_t off = 0; off < kBytes && !stop.load(std::memory_order_relaxed); off += 1 << 20)
      std::memset(buffer.get() + off, ++value, 1 << 20);
    work.fetch_add(1, std::memory_order_relaxed);
  }
}

}  // namespace

const char* to_string(LoadKind kind) noexcept {
  switch (kind) {
    case LoadKind::busy:
      return "busy";
    case LoadKind::alloc:
      return "alloc";
    case LoadKind::memory:
      return "memory";
  }
  return "?";
}

std::vector<LoadKind> parse_load_kinds(std::string_view text) {
  std::vector<LoadKind> kinds;
  while (!text.empty()) {
    const std::size_t comma = text.find(',');
    const std::string_view word = text.substr(0, comma);
    if (word == "busy") {
      kinds.push_back(LoadKind::busy);
    } else if (word == "alloc") {
      kinds.push_back(LoadKind::alloc);
    } else if (word == "memory") {
      kinds.push_back(LoadKind::memory);
    } else {
      throw std::invalid_argument("unknown load '" + std::string(word) +
                                  "': use busy, alloc, memory (comma separated)");
    }
    if (comma == std::string_view::npos) break;
    text.remove_prefix(comma + 1);
  }
  return kinds;
}

LoadGenerator::LoadGenerator(const std::vector<LoadKind>& kinds, int threads_per_kind) {
  for (LoadKind kind : kinds) {
    for (int i = 0; i < threads_per_kind; ++i) {
      threads_.emplace_back([this, kind] {
        switch (kind) {
          case LoadKind::busy:
            busy_load(stop_, work_);
            break;
          case LoadKind::alloc:
            alloc_load(stop_, work_);
            break;
          case LoadKind::memory:
            memory_load(stop_, work_);
            break;
        }
      });
    }
  }
}

LoadGenerator::~LoadGenerator() { stop(); }

void LoadGenerator::stop() noexcept {
  stop_.store(true, std::memory_order_relaxed);
  for (std::thread& t : threads_)
    if (t.joinable()) t.join();
}

}  // namespace capstep::rt
