#pragma once
// Fails a test if code takes a lock inside a scope, as AllocGuard does for heap allocations.
// lock_counter.cpp defines the locking entry points of glibc in the test executable, so every
// call to them -- from our code, from inlined libstdc++ (std::mutex, std::shared_mutex and
// std::timed_mutex go through gthreads to these), and from shared libraries through their PLT --
// lands there first, is counted in a per-thread counter and is forwarded to the real function
// (dlsym(RTLD_NEXT, ...): glibc's, or AddressSanitizer's interceptor in front of it).
//
// Counted, per thread: pthread_mutex_lock / trylock / timedlock / clocklock;
// pthread_rwlock_{rd,wr}lock, try- and timed/clock- forms; pthread_spin_lock / trylock;
// sem_wait / trywait / timedwait / clockwait; futex waits made with syscall(SYS_futex, ...)
// (std::atomic::wait, std::counting_semaphore, std::latch); and __cxa_guard_acquire, entered only
// when a function-local static is initialised (a lazy one-time initialisation, which takes the
// guard's lock). A try-lock counts even when it fails: the point is that the code tried.
// Not seen: glibc's internal locks that never leave libc through a public symbol (stdio's
// FILE locks, malloc's arenas -- AllocGuard catches the allocations), and raw futex system
// calls made without syscall() (inline assembly).
//
// Usage: { LockGuardCounter g; rtCall(); const auto n = g.locks(); EXPECT_EQ(n, 0U) << ... }
// (read the count before any gtest assertion: gtest itself locks).

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace mimetic::test {

enum class LockKind : std::uint8_t {
  Mutex,       ///< pthread_mutex_lock (std::mutex::lock, std::lock_guard, std::unique_lock)
  MutexTry,    ///< pthread_mutex_trylock (std::mutex::try_lock)
  MutexTimed,  ///< pthread_mutex_timedlock / clocklock (std::timed_mutex)
  RwRead,      ///< pthread_rwlock_rdlock / tryrdlock / timed / clock (std::shared_mutex shared)
  RwWrite,     ///< pthread_rwlock_wrlock / trywrlock / timed / clock (std::shared_mutex)
  Spin,        ///< pthread_spin_lock / trylock
  Semaphore,   ///< sem_wait / trywait / timedwait / clockwait
  FutexWait,   ///< syscall(SYS_futex, FUTEX_WAIT*, FUTEX_LOCK_PI*, ...) (std::atomic::wait)
  StaticInit,  ///< __cxa_guard_acquire: a function-local static initialised here
};
inline constexpr std::size_t kLockKindCount = 9;
const char* toString(LockKind kind) noexcept;

/// Lock calls, by kind.
struct LockCounts {
  std::array<std::uint64_t, kLockKindCount> byKind{};
  std::uint64_t total() const noexcept;
  std::uint64_t operator[](LockKind k) const noexcept {
    return byKind[static_cast<std::size_t>(k)];
  }
};

/// Lock calls made by this thread so far (all kinds). Real-time safe (reads a thread_local).
std::uint64_t threadLockCount() noexcept;
/// The same by kind. Real-time safe.
LockCounts threadLockCounts() noexcept;

class LockGuardCounter {
 public:
  LockGuardCounter() noexcept;
  LockGuardCounter(const LockGuardCounter&) = delete;
  LockGuardCounter& operator=(const LockGuardCounter&) = delete;

  /// Lock calls by this thread since construction.
  std::uint64_t locks() const noexcept;
  /// The same by kind.
  LockCounts counts() const noexcept;
  /// The calls since construction that are still in the per-thread ring of the last 32, one
  /// line each: kind and caller, "symbol+0xoff (object+0xoff)", or "object+0xoff" where the
  /// symbol is not in the dynamic table (the executable's own code: `addr2line -Cfie <object>
  /// 0x<off>` names it). Allocates and locks: call it once the guarded code has run.
  std::string describe() const;

 private:
  LockCounts start_;
  std::uint64_t startSerial_;
};

}  // namespace mimetic::test
