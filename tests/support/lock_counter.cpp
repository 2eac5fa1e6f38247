#include "lock_counter.hpp"

#include <dlfcn.h>
#include <linux/futex.h>
#include <pthread.h>
#include <semaphore.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <cinttypes>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace {

using mimetic::test::kLockKindCount;
using mimetic::test::LockKind;

struct LockEvent {
  LockKind kind;
  const void* caller;
};
constexpr std::size_t kRing = 32;

// Trivially constructible and zero-initialised: the executable's static TLS, usable in every
// thread from the first instruction on (before main too) without an allocation or a TLS
// initialisation function.
struct ThreadCounters {
  std::uint64_t byKind[kLockKindCount];
  std::uint64_t serial;  // events recorded
  LockEvent ring[kRing];
};
thread_local ThreadCounters tCounters{};
thread_local int tResolving = 0;  // > 0 while this thread is inside dlsym for us

void count(LockKind kind, const void* caller) noexcept {
  if (tResolving > 0) return;  // the counter's own doing, not the code under test
  ThreadCounters& c = tCounters;
  ++c.byKind[static_cast<std::size_t>(kind)];
  c.ring[c.serial % kRing] = LockEvent{kind, caller};
  ++c.serial;
}

// Without stdio (it locks, and this may run before main).
[[noreturn]] void die(const char* what, const char* name) noexcept {
  const char prefix[] = "lock_counter: ";
  (void)!write(2, prefix, sizeof prefix - 1);
  (void)!write(2, what, std::strlen(what));
  (void)!write(2, name, std::strlen(name));
  (void)!write(2, "\n", 1);
  std::abort();
}

// The next definition of `name` after this executable: glibc's, or a sanitizer's interceptor.
// Resolved once (racing threads resolve the same pointer, harmless). Recursion: glibc's dlsym
// takes its loader lock internally, not through these public symbols, so it never calls back
// here; a loader that did would reach an already resolved function (forwarded, not counted:
// tResolving) or, for the very function being resolved, stop the test with a message at load
// time (resolveAll below) -- never a silent deadlock or a wrong count.
template <typename F>
F realOf(std::atomic<void*>& slot, const char* name) noexcept {
  void* p = slot.load(std::memory_order_acquire);
  if (p == nullptr) {
    if (tResolving > 0) die("re-entered while resolving, for ", name);
    ++tResolving;
    p = dlsym(RTLD_NEXT, name);
    --tResolving;
    if (p == nullptr) die("dlsym(RTLD_NEXT) found no ", name);
    slot.store(p, std::memory_order_release);
  }
  F f;
  static_assert(sizeof f == sizeof p);
  std::memcpy(&f, &p, sizeof f);  // object to function pointer, without the cast
  return f;
}

#define MIMETIC_REAL(name) realOf<decltype(&::name)>(g_##name, #name)

std::atomic<void*> g_pthread_mutex_lock{nullptr}, g_pthread_mutex_trylock{nullptr},
    g_pthread_mutex_timedlock{nullptr}, g_pthread_mutex_clocklock{nullptr},
    g_pthread_rwlock_rdlock{nullptr}, g_pthread_rwlock_tryrdlock{nullptr},
    g_pthread_rwlock_timedrdlock{nullptr}, g_pthread_rwlock_clockrdlock{nullptr},
    g_pthread_rwlock_wrlock{nullptr}, g_pthread_rwlock_trywrlock{nullptr},
    g_pthread_rwlock_timedwrlock{nullptr}, g_pthread_rwlock_clockwrlock{nullptr},
    g_pthread_spin_lock{nullptr}, g_pthread_spin_trylock{nullptr}, g_sem_wait{nullptr},
    g_sem_trywait{nullptr}, g_sem_timedwait{nullptr}, g_sem_clockwait{nullptr}, g_syscall{nullptr},
    g_cxa_guard_acquire{nullptr};

bool isFutexWait(long op) noexcept {
  switch (static_cast<int>(op) & FUTEX_CMD_MASK) {
    case FUTEX_WAIT:
    case FUTEX_WAIT_BITSET:
    case FUTEX_LOCK_PI:
#ifdef FUTEX_LOCK_PI2
    case FUTEX_LOCK_PI2:
#endif
    case FUTEX_TRYLOCK_PI:
    case FUTEX_WAIT_REQUEUE_PI:
      return true;
    default:
      return false;
  }
}

}  // namespace

// ---- the interposed entry points (the executable's definitions win over libc's) ----

#define MIMETIC_CALLER __builtin_return_address(0)

extern "C" {

int pthread_mutex_lock(pthread_mutex_t* m) noexcept {
  count(LockKind::Mutex, MIMETIC_CALLER);
  return MIMETIC_REAL(pthread_mutex_lock)(m);
}
int pthread_mutex_trylock(pthread_mutex_t* m) noexcept {
  count(LockKind::MutexTry, MIMETIC_CALLER);
  return MIMETIC_REAL(pthread_mutex_trylock)(m);
}
int pthread_mutex_timedlock(pthread_mutex_t* __restrict m,
                            const struct timespec* __restrict t) noexcept {
  count(LockKind::MutexTimed, MIMETIC_CALLER);
  return MIMETIC_REAL(pthread_mutex_timedlock)(m, t);
}
int pthread_mutex_clocklock(pthread_mutex_t* __restrict m, clockid_t c,
                            const struct timespec* __restrict t) noexcept {
  count(LockKind::MutexTimed, MIMETIC_CALLER);
  return MIMETIC_REAL(pthread_mutex_clocklock)(m, c, t);
}

int pthread_rwlock_rdlock(pthread_rwlock_t* l) noexcept {
  count(LockKind::RwRead, MIMETIC_CALLER);
  return MIMETIC_REAL(pthread_rwlock_rdlock)(l);
}
int pthread_rwlock_tryrdlock(pthread_rwlock_t* l) noexcept {
  count(LockKind::RwRead, MIMETIC_CALLER);
  return MIMETIC_REAL(pthread_rwlock_tryrdlock)(l);
}
int pthread_rwlock_timedrdlock(pthread_rwlock_t* __restrict l,
                               const struct timespec* __restrict t) noexcept {
  count(LockKind::RwRead, MIMETIC_CALLER);
  return MIMETIC_REAL(pthread_rwlock_timedrdlock)(l, t);
}
int pthread_rwlock_clockrdlock(pthread_rwlock_t* __restrict l, clockid_t c,
                               const struct timespec* __restrict t) noexcept {
  count(LockKind::RwRead, MIMETIC_CALLER);
  return MIMETIC_REAL(pthread_rwlock_clockrdlock)(l, c, t);
}
int pthread_rwlock_wrlock(pthread_rwlock_t* l) noexcept {
  count(LockKind::RwWrite, MIMETIC_CALLER);
  return MIMETIC_REAL(pthread_rwlock_wrlock)(l);
}
int pthread_rwlock_trywrlock(pthread_rwlock_t* l) noexcept {
  count(LockKind::RwWrite, MIMETIC_CALLER);
  return MIMETIC_REAL(pthread_rwlock_trywrlock)(l);
}
int pthread_rwlock_timedwrlock(pthread_rwlock_t* __restrict l,
                               const struct timespec* __restrict t) noexcept {
  count(LockKind::RwWrite, MIMETIC_CALLER);
  return MIMETIC_REAL(pthread_rwlock_timedwrlock)(l, t);
}
int pthread_rwlock_clockwrlock(pthread_rwlock_t* __restrict l, clockid_t c,
                               const struct timespec* __restrict t) noexcept {
  count(LockKind::RwWrite, MIMETIC_CALLER);
  return MIMETIC_REAL(pthread_rwlock_clockwrlock)(l, c, t);
}

int pthread_spin_lock(pthread_spinlock_t* l) noexcept {
  count(LockKind::Spin, MIMETIC_CALLER);
  return MIMETIC_REAL(pthread_spin_lock)(l);
}
int pthread_spin_trylock(pthread_spinlock_t* l) noexcept {
  count(LockKind::Spin, MIMETIC_CALLER);
  return MIMETIC_REAL(pthread_spin_trylock)(l);
}

// sem_wait, sem_timedwait and sem_clockwait are cancellation points: declared without noexcept.
int sem_wait(sem_t* s) {
  count(LockKind::Semaphore, MIMETIC_CALLER);
  return MIMETIC_REAL(sem_wait)(s);
}
int sem_trywait(sem_t* s) noexcept {
  count(LockKind::Semaphore, MIMETIC_CALLER);
  return MIMETIC_REAL(sem_trywait)(s);
}
int sem_timedwait(sem_t* __restrict s, const struct timespec* __restrict t) {
  count(LockKind::Semaphore, MIMETIC_CALLER);
  return MIMETIC_REAL(sem_timedwait)(s, t);
}
int sem_clockwait(sem_t* __restrict s, clockid_t c, const struct timespec* __restrict t) {
  count(LockKind::Semaphore, MIMETIC_CALLER);
  return MIMETIC_REAL(sem_clockwait)(s, c, t);
}

// libstdc++'s futex waits (bits/atomic_wait.h, inlined into our code) call syscall(SYS_futex,
// ...). The six argument registers are forwarded as they are (x86-64 and AArch64 pass the
// variadic longs in registers; reading unused ones is harmless).
long syscall(long number, ...) noexcept {
  va_list args;
  va_start(args, number);
  long a[6];
  for (long& x : a) x = va_arg(args, long);
  va_end(args);
  if (number == SYS_futex && isFutexWait(a[1])) count(LockKind::FutexWait, MIMETIC_CALLER);
#ifdef SYS_futex_waitv
  if (number == SYS_futex_waitv) count(LockKind::FutexWait, MIMETIC_CALLER);
#endif
  return MIMETIC_REAL(syscall)(number, a[0], a[1], a[2], a[3], a[4], a[5]);
}

// The Itanium C++ ABI's guard for a function-local static: the compiler calls it only while
// the guard says "not initialised yet" (the initialisation itself then runs under its lock).
int __cxa_guard_acquire(std::int64_t* guard) noexcept {
  count(LockKind::StaticInit, MIMETIC_CALLER);
  return realOf<int (*)(std::int64_t*)>(g_cxa_guard_acquire, "__cxa_guard_acquire")(guard);
}

}  // extern "C"

namespace {
// Resolves every real function at load time, so no first call inside a guarded scope goes
// through dlsym (calls made earlier, by other libraries' constructors, resolve on the spot).
__attribute__((constructor)) void resolveAll() {
  (void)MIMETIC_REAL(pthread_mutex_lock);
  (void)MIMETIC_REAL(pthread_mutex_trylock);
  (void)MIMETIC_REAL(pthread_mutex_timedlock);
  (void)MIMETIC_REAL(pthread_mutex_clocklock);
  (void)MIMETIC_REAL(pthread_rwlock_rdlock);
  (void)MIMETIC_REAL(pthread_rwlock_tryrdlock);
  (void)MIMETIC_REAL(pthread_rwlock_timedrdlock);
  (void)MIMETIC_REAL(pthread_rwlock_clockrdlock);
  (void)MIMETIC_REAL(pthread_rwlock_wrlock);
  (void)MIMETIC_REAL(pthread_rwlock_trywrlock);
  (void)MIMETIC_REAL(pthread_rwlock_timedwrlock);
  (void)MIMETIC_REAL(pthread_rwlock_clockwrlock);
  (void)MIMETIC_REAL(pthread_spin_lock);
  (void)MIMETIC_REAL(pthread_spin_trylock);
  (void)MIMETIC_REAL(sem_wait);
  (void)MIMETIC_REAL(sem_trywait);
  (void)MIMETIC_REAL(sem_timedwait);
  (void)MIMETIC_REAL(sem_clockwait);
  (void)MIMETIC_REAL(syscall);
  (void)realOf<int (*)(std::int64_t*)>(g_cxa_guard_acquire, "__cxa_guard_acquire");
}
}  // namespace

namespace mimetic::test {

const char* toString(LockKind kind) noexcept {
  switch (kind) {
    case LockKind::Mutex:
      return "pthread_mutex_lock";
    case LockKind::MutexTry:
      return "pthread_mutex_trylock";
    case LockKind::MutexTimed:
      return "pthread_mutex_timedlock/clocklock";
    case LockKind::RwRead:
      return "pthread_rwlock_rdlock";
    case LockKind::RwWrite:
      return "pthread_rwlock_wrlock";
    case LockKind::Spin:
      return "pthread_spin_lock";
    case LockKind::Semaphore:
      return "sem_wait";
    case LockKind::FutexWait:
      return "futex wait";
    case LockKind::StaticInit:
      return "__cxa_guard_acquire (static initialisation)";
  }
  return "?";
}

std::uint64_t LockCounts::total() const noexcept {
  std::uint64_t n = 0;
  for (std::uint64_t k : byKind) n += k;
  return n;
}

std::uint64_t threadLockCount() noexcept {
  return threadLockCounts().total();
}

LockCounts threadLockCounts() noexcept {
  LockCounts c;
  for (std::size_t k = 0; k < kLockKindCount; ++k) c.byKind[k] = tCounters.byKind[k];
  return c;
}

LockGuardCounter::LockGuardCounter() noexcept
    : start_(threadLockCounts()), startSerial_(tCounters.serial) {}

std::uint64_t LockGuardCounter::locks() const noexcept {
  return counts().total();
}

LockCounts LockGuardCounter::counts() const noexcept {
  LockCounts now = threadLockCounts();
  for (std::size_t k = 0; k < kLockKindCount; ++k) now.byKind[k] -= start_.byKind[k];
  return now;
}

std::string LockGuardCounter::describe() const {
  // Copy the ring first: formatting below locks (stdio) and would record itself.
  const ThreadCounters snapshot = tCounters;
  const std::uint64_t end = snapshot.serial;
  std::uint64_t first = startSerial_;
  if (end - first > kRing) first = end - kRing;
  std::string out;
  if (first > startSerial_) {
    out += "  (" + std::to_string(first - startSerial_) + " earlier calls not kept)\n";
  }
  for (std::uint64_t s = first; s < end; ++s) {
    const LockEvent& e = snapshot.ring[s % kRing];
    Dl_info info{};
    char line[512];
    const auto at = reinterpret_cast<std::uintptr_t>(e.caller);
    if (dladdr(e.caller, &info) != 0 && info.dli_sname != nullptr) {
      std::snprintf(line, sizeof line, "  %s from %s+0x%" PRIxPTR " (%s+0x%" PRIxPTR ")\n",
                    toString(e.kind), info.dli_sname,
                    at - reinterpret_cast<std::uintptr_t>(info.dli_saddr), info.dli_fname,
                    at - reinterpret_cast<std::uintptr_t>(info.dli_fbase));
    } else if (info.dli_fname != nullptr) {
      std::snprintf(line, sizeof line, "  %s from %s+0x%" PRIxPTR "\n", toString(e.kind),
                    info.dli_fname, at - reinterpret_cast<std::uintptr_t>(info.dli_fbase));
    } else {
      std::snprintf(line, sizeof line, "  %s from %p\n", toString(e.kind), e.caller);
    }
    out += line;
  }
  return out;
}

}  // namespace mimetic::test
