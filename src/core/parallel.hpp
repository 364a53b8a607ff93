#pragma once
// Deterministic parallel loops on a persistent worker pool: each index is computed independently
// and writes its own slot, so the result does not depend on the thread count or the schedule.
//
// Threads are started once (a WorkerPool, or the process-wide default pool on first use) and
// reused by every parallel_for; no thread is created per call. A pool runs one loop at a time: a
// parallel_for issued while its pool is busy (from another host thread, or nested inside a loop
// body) runs serially on the calling thread, which gives the same result.

#include <algorithm>
#include <cstddef>
#include <exception>
#include <memory>
#include <thread>
#include <type_traits>

namespace fmcwnet {

// Number of worker threads for a request: 0 means all hardware threads.
inline int resolve_threads(int requested) {
  if (requested > 0) return requested;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw == 0 ? 1 : static_cast<int>(hw);
}

class WorkerPool {
 public:
  // `threads` in all, the calling thread included (0 = all cores): threads - 1 workers are started.
  explicit WorkerPool(int threads = 0);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int threads() const;  // workers + the caller

  // Calls f(i) for i in [0, n) on at most `max_threads` threads (0 = all of the pool's). The first
  // exception thrown by any f(i) is rethrown on the calling thread after the loop stops.
  // No allocation: f is passed by reference through a function pointer.
  template <typename F>
  void run(std::size_t n, int max_threads, F&& f) {
    using Fn = std::remove_reference_t<F>;
    run_erased(
        n, max_threads, [](void* ctx, std::size_t i) { (*static_cast<Fn*>(ctx))(i); },
        const_cast<void*>(static_cast<const void*>(&f)), false);
  }

  // Calls f(t) once on each of `count` threads (count <= threads()): t = 0 on the calling thread,
  // t = w + 1 on worker w, so that t names the same thread call after call. Serially f(0 ..
  // count-1) on the calling thread where a loop would run serially (busy pool, nested).
  template <typename F>
  void run_each(int count, F&& f) {
    using Fn = std::remove_reference_t<F>;
    run_erased(
        static_cast<std::size_t>(count), count,
        [](void* ctx, std::size_t t) { (*static_cast<Fn*>(ctx))(t); },
        const_cast<void*>(static_cast<const void*>(&f)), true);
  }

 private:
  void run_erased(std::size_t n, int max_threads, void (*call)(void*, std::size_t), void* ctx,
                  bool each);
  struct State;
  std::unique_ptr<State> state_;
};

// The pool parallel_for uses on this thread: the innermost PoolScope's, else a process-wide pool
// of all cores (started on first use).
WorkerPool& current_pool();

// Routes this thread's parallel_for calls to `pool` while the scope lives (a Detector's pool).
class PoolScope {
 public:
  explicit PoolScope(WorkerPool& pool);
  ~PoolScope();
  PoolScope(const PoolScope&) = delete;
  PoolScope& operator=(const PoolScope&) = delete;

 private:
  WorkerPool* previous_;
};

// Calls f(i) for i in [0, n) on up to `threads` threads (0 = all cores) of current_pool().
template <typename F>
void parallel_for(std::size_t n, int threads, F&& f) {
  if (n == 0) return;
  if (n == 1 || threads == 1) {
    for (std::size_t i = 0; i < n; ++i) f(i);
    return;
  }
  current_pool().run(n, threads, f);
}

// As parallel_for, with a fixed schedule: index i runs on thread i mod T (T = the threads taking
// part, the caller first), the same thread frame after frame. For loops whose bodies keep
// per-thread scratch (thread_local) sized by their first call: every thread taking part sizes it
// in the first call, not whenever the dynamic schedule first hands it an index.
template <typename F>
void parallel_for_static(std::size_t n, int threads, F&& f) {
  if (n == 0) return;
  if (n == 1 || threads == 1) {  // serial, without starting the process-wide pool
    for (std::size_t i = 0; i < n; ++i) f(i);
    return;
  }
  WorkerPool& pool = current_pool();
  const int limit = threads > 0 ? std::min(threads, pool.threads()) : pool.threads();
  const int T = static_cast<int>(std::min<std::size_t>(n, static_cast<std::size_t>(limit)));
  if (T <= 1) {
    for (std::size_t i = 0; i < n; ++i) f(i);
    return;
  }
  pool.run_each(T, [&](std::size_t t) {
    for (std::size_t i = t; i < n; i += static_cast<std::size_t>(T)) f(i);
  });
}

}  // namespace fmcwnet
