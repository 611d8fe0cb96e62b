#include "anisometric/adapt/remesh/child_heap.hpp"

#include <dlfcn.h>
#include <sys/mman.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <new>

#if defined(__SANITIZE_ADDRESS__)
#define ANISOMETRIC_CHILD_HEAP 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define ANISOMETRIC_CHILD_HEAP 0
#endif
#endif
#ifndef ANISOMETRIC_CHILD_HEAP
#define ANISOMETRIC_CHILD_HEAP 1
#endif

namespace anisometric {

#if ANISOMETRIC_CHILD_HEAP
namespace {

// Size classes: multiples of 16 bytes up to 4 KiB, then powers of two up to 2^40.
constexpr std::size_t kSmallStep = 16, kSmallLimit = 4096;
constexpr int kSmallClasses = static_cast<int>(kSmallLimit / kSmallStep);
constexpr int kClasses = kSmallClasses + 29;
constexpr std::size_t kHeader = 16;  // the block's class, keeping the payload 16-byte aligned
constexpr std::uintptr_t kFixedAddress = 0x200000000000;
constexpr std::size_t kReserve = std::size_t{64} << 30;

int class_of(std::size_t n) {
  if (n > (std::size_t{1} << 40)) return kClasses;
  if (n <= kSmallLimit) return static_cast<int>((n + kSmallStep - 1) / kSmallStep) - 1;
  int c = kSmallClasses;
  for (std::size_t s = 2 * kSmallLimit; s < n; s *= 2) ++c;
  return c;
}

std::size_t class_size(int c) {
  if (c < kSmallClasses) return static_cast<std::size_t>(c + 1) * kSmallStep;
  return (2 * kSmallLimit) << (c - kSmallClasses);
}

struct FreeBlock {
  FreeBlock* next;
};

struct Heap {
  char* base = nullptr;
  char* top = nullptr;
  char* end = nullptr;
  FreeBlock* free_list[kClasses] = {};
  std::atomic<bool> active{false};
  std::atomic_flag lock = ATOMIC_FLAG_INIT;
};

Heap& heap() {
  static Heap h;  // constant-initialised: usable from the first operator new
  return h;
}

bool owns(const Heap& h, const void* p) {
  const char* c = static_cast<const char*>(p);
  return h.base && c >= h.base && c < h.end;
}

void* take(Heap& h, std::size_t n) {
  const int c = class_of(n);
  if (c >= kClasses) return nullptr;
  while (h.lock.test_and_set(std::memory_order_acquire)) {
  }
  void* payload = nullptr;
  if (FreeBlock* b = h.free_list[c]) {
    h.free_list[c] = b->next;
    payload = b;
  } else if (static_cast<std::size_t>(h.end - h.top) >= kHeader + class_size(c)) {
    char* block = h.top;
    h.top += kHeader + class_size(c);
    *reinterpret_cast<int*>(block) = c;
    payload = block + kHeader;
  }
  h.lock.clear(std::memory_order_release);
  return payload;
}

void give_back(Heap& h, void* p) {
  const int c = *reinterpret_cast<int*>(static_cast<char*>(p) - kHeader);
  while (h.lock.test_and_set(std::memory_order_acquire)) {
  }
  auto* b = static_cast<FreeBlock*>(p);
  b->next = h.free_list[c];
  h.free_list[c] = b;
  h.lock.clear(std::memory_order_release);
}

void* allocate(std::size_t n) {
  if (n == 0) n = 1;
  for (;;) {
    Heap& h = heap();
    void* p = nullptr;
    if (h.active.load(std::memory_order_relaxed)) p = take(h, n);
    if (!p) p = std::malloc(n);  // inactive, or the reservation is used up
    if (p) return p;
    const std::new_handler handler = std::get_new_handler();
    if (!handler) throw std::bad_alloc();
    handler();
  }
}

void release(void* p) noexcept {
  if (!p) return;
  Heap& h = heap();
  if (owns(h, p)) {
    give_back(h, p);
  } else {
    std::free(p);
  }
}

}  // namespace

bool child_heap_available() {
  // Every library must reach these definitions, or a block of this heap could reach the C
  // library's free(): so they must be the first in the global scope (the executable exports
  // them), not only in the local scope of a module loaded with RTLD_LOCAL (Python).
  void* program = ::dlopen(nullptr, RTLD_LAZY);
  if (!program) return false;
  void* (*ours_new)(std::size_t) = &::operator new;
  void (*ours_delete)(void*) noexcept = &::operator delete;
  const bool ours = ::dlsym(program, "_Znwm") == reinterpret_cast<void*>(ours_new) &&
                    ::dlsym(program, "_ZdlPv") == reinterpret_cast<void*>(ours_delete);
  ::dlclose(program);
  return ours;
}

void activate_child_heap() {
  if (!child_heap_available()) return;
  Heap& h = heap();
  if (h.active.load()) return;
  const int flags = MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE;
  void* p = ::mmap(reinterpret_cast<void*>(kFixedAddress), kReserve, PROT_READ | PROT_WRITE, flags | MAP_FIXED_NOREPLACE, -1, 0);
  if (p == MAP_FAILED) return;  // no room at that address: stay on malloc
  h.base = h.top = static_cast<char*>(p);
  h.end = h.base + kReserve;
  h.active.store(true);
}

bool child_heap_active() { return heap().active.load(); }

#else  // AddressSanitizer: its operator new stays

bool child_heap_available() { return false; }
void activate_child_heap() {}
bool child_heap_active() { return false; }

#endif

}  // namespace anisometric

#if ANISOMETRIC_CHILD_HEAP
// The replaceable global allocation functions ([new.delete.single], [new.delete.array]); the
// aligned forms keep the library's versions (they never reach this heap).
void* operator new(std::size_t n) { return anisometric::allocate(n); }
void* operator new[](std::size_t n) { return anisometric::allocate(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return anisometric::allocate(n);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return anisometric::allocate(n);
  } catch (...) {
    return nullptr;
  }
}
void operator delete(void* p) noexcept { anisometric::release(p); }
void operator delete[](void* p) noexcept { anisometric::release(p); }
void operator delete(void* p, std::size_t) noexcept { anisometric::release(p); }
void operator delete[](void* p, std::size_t) noexcept { anisometric::release(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { anisometric::release(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { anisometric::release(p); }
#endif
