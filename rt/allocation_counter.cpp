// Replaced global operator new/delete and interposed malloc family (normal builds), or sanitizer
// allocator hooks (ASan/TSan builds), feeding one thread-local counter pair. See the header.
#include "rt/allocation_counter.hpp"

#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <new>

#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
    __has_feature(memory_sanitizer)
#define CAPSTEP_SANITIZER_ALLOCATOR 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define CAPSTEP_SANITIZER_ALLOCATOR 1
#endif
#if !defined(CAPSTEP_SANITIZER_ALLOCATOR) && defined(__GLIBC__)
#define CAPSTEP_INTERPOSE_MALLOC 1
#endif

namespace {

struct Counts {
  std::uint64_t allocations;
  std::uint64_t deallocations;
};
// Trivial type, zero-initialised, initial-exec TLS: no constructor, no __tls_get_addr (which could
// itself allocate) on the allocation path.
[[gnu::tls_model("initial-exec")]] constinit thread_local Counts t_counts{0, 0};

inline void count_allocation() noexcept { ++t_counts.allocations; }
inline void count_deallocation(const void* p) noexcept {
  if (p != nullptr) ++t_counts.deallocations;
}

}  // namespace

namespace capstep::rt {

std::uint64_t thread_allocation_count() noexcept { return t_counts.allocations; }
std::uint64_t thread_deallocation_count() noexcept { return t_counts.deallocations; }

#if defined(CAPSTEP_SANITIZER_ALLOCATOR)

}  // namespace capstep::rt

extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*,
                                                                             std::size_t),
                                                         void (*free_hook)(const volatile void*));

namespace {
void on_sanitizer_malloc(const volatile void*, std::size_t) { count_allocation(); }
void on_sanitizer_free(const volatile void* p) { count_deallocation(const_cast<const void*>(p)); }
const bool g_hooks_installed =
    __sanitizer_install_malloc_and_free_hooks(on_sanitizer_malloc, on_sanitizer_free) != 0;
}  // namespace

namespace capstep::rt {
bool allocation_counting_active() noexcept { return g_hooks_installed; }
const char* allocation_counting_method() noexcept { return "sanitizer allocator hooks"; }
}  // namespace capstep::rt

#elif defined(CAPSTEP_INTERPOSE_MALLOC)

bool allocation_counting_active() noexcept { return true; }
const char* allocation_counting_method() noexcept { return "operator new + malloc interposition"; }

}  // namespace capstep::rt

// glibc's own allocator entry points (exported for exactly this use).
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void* __libc_valloc(std::size_t size);
void* __libc_pvalloc(std::size_t size);
void __libc_free(void* p);
}

namespace {
inline void* raw_malloc(std::size_t size) noexcept { return __libc_malloc(size); }
inline void* raw_aligned(std::size_t alignment, std::size_t size) noexcept {
  return __libc_memalign(alignment, size);
}
inline void raw_free(void* p) noexcept { __libc_free(p); }
}  // namespace

extern "C" {
void* malloc(std::size_t size) noexcept {
  count_allocation();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) noexcept {
  count_allocation();
  return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t size) noexcept {
  if (p != nullptr && size == 0) {
    count_deallocation(p);
  } else {
    count_allocation();
    if (p != nullptr) count_deallocation(p);
  }
  return __libc_realloc(p, size);
}
void* reallocarray(void* p, std::size_t count, std::size_t size) noexcept {
  std::size_t bytes = 0;
  if (__builtin_mul_overflow(count, size, &bytes)) {
    errno = ENOMEM;
    return nullptr;
  }
  return realloc(p, bytes);
}
void free(void* p) noexcept {
  count_deallocation(p);
  __libc_free(p);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) noexcept {
  if (alignment < sizeof(void*) || (alignment & (alignment - 1)) != 0) return EINVAL;
  count_allocation();
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  count_allocation();
  return __libc_memalign(alignment, size);
}
void* memalign(std::size_t alignment, std::size_t size) noexcept {
  count_allocation();
  return __libc_memalign(alignment, size);
}
void* valloc(std::size_t size) noexcept {
  count_allocation();
  return __libc_valloc(size);
}
void* pvalloc(std::size_t size) noexcept {
  count_allocation();
  return __libc_pvalloc(size);
}
}  // extern "C"

// ---- global operator new/delete: counted once, then straight to glibc ----------------------
namespace {

void* allocate(std::size_t size) {
  count_allocation();
  if (size == 0) size = 1;
  for (;;) {
    if (void* p = raw_malloc(size)) return p;
    std::new_handler handler = std::get_new_handler();
    if (handler == nullptr) throw std::bad_alloc();
    handler();
  }
}
void* allocate_aligned(std::size_t size, std::align_val_t alignment) {
  count_allocation();
  if (size == 0) size = 1;
  const auto al = static_cast<std::size_t>(alignment);
  for (;;) {
    if (void* p = raw_aligned(al < sizeof(void*) ? sizeof(void*) : al, size)) return p;
    std::new_handler handler = std::get_new_handler();
    if (handler == nullptr) throw std::bad_alloc();
    handler();
  }
}
template <typename F>
void* nothrow(F&& f) noexcept {
  try {
    return f();
  } catch (...) {
    return nullptr;
  }
}
void release(void* p) noexcept {
  count_deallocation(p);
  raw_free(p);
}

}  // namespace

void* operator new(std::size_t size) { return allocate(size); }
void* operator new[](std::size_t size) { return allocate(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  return nothrow([&] { return allocate(size); });
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  return nothrow([&] { return allocate(size); });
}
void* operator new(std::size_t size, std::align_val_t al) { return allocate_aligned(size, al); }
void* operator new[](std::size_t size, std::align_val_t al) { return allocate_aligned(size, al); }
void* operator new(std::size_t size, std::align_val_t al, const std::nothrow_t&) noexcept {
  return nothrow([&] { return allocate_aligned(size, al); });
}
void* operator new[](std::size_t size, std::align_val_t al, const std::nothrow_t&) noexcept {
  return nothrow([&] { return allocate_aligned(size, al); });
}
void operator delete(void* p) noexcept { release(p); }
void operator delete[](void* p) noexcept { release(p); }
void operator delete(void* p, std::size_t) noexcept { release(p); }
void operator delete[](void* p, std::size_t) noexcept { release(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { release(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { release(p); }
void operator delete(void* p, std::align_val_t) noexcept { release(p); }
void operator delete[](void* p, std::align_val_t) noexcept { release(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { release(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { release(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { release(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { release(p); }

#else

bool allocation_counting_active() noexcept { return false; }
const char* allocation_counting_method() noexcept { return "none (unsupported platform)"; }

}  // namespace capstep::rt

#endif
