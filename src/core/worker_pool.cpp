#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <vector>

#include "core/parallel.hpp"

namespace fmcwnet {

namespace {
thread_local WorkerPool* scoped_pool = nullptr;
thread_local bool inside_pool_loop = false;  // a worker, or a caller running a loop
}  // namespace

struct WorkerPool::State {
  std::mutex busy;  // held by the caller for the whole loop: one loop at a time
  std::mutex mutex;
  std::condition_variable wake, finished;
  std::vector<std::thread> workers;
  bool stop = false;
  unsigned long generation = 0;
  // The current loop.
  std::size_t n = 0;
  int participants = 0;  // workers taking part (index < participants)
  void (*call)(void*, std::size_t) = nullptr;
  void* ctx = nullptr;
  std::atomic<std::size_t> next{0};
  bool each = false;  // run_each: thread t (0 = the caller, w + 1 = worker w) calls call(ctx, t)
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  int pending = 0;  // workers of this loop still running

  void work(int thread_index) {
    if (each) {
      run_one(static_cast<std::size_t>(thread_index));
      return;
    }
    for (std::size_t i = next.fetch_add(1); i < n && !failed.load(); i = next.fetch_add(1)) {
      run_one(i);
    }
  }

  void run_one(std::size_t i) {
    try {
      call(ctx, i);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex);
      if (!error) error = std::current_exception();
      failed = true;
    }
  }

  void worker_main(int index) {
    inside_pool_loop = true;
    unsigned long seen = 0;
    for (;;) {
      {
        std::unique_lock<std::mutex> lock(mutex);
        wake.wait(lock, [&] { return stop || (generation != seen && index < participants); });
        if (stop) return;
        seen = generation;
      }
      work(index + 1);
      std::lock_guard<std::mutex> lock(mutex);
      if (--pending == 0) finished.notify_one();
    }
  }
};

WorkerPool::WorkerPool(int threads) : state_(std::make_unique<State>()) {
  const int workers = resolve_threads(threads) - 1;
  state_->workers.reserve(static_cast<std::size_t>(std::max(workers, 0)));
  for (int w = 0; w < workers; ++w)
    state_->workers.emplace_back([this, w] { state_->worker_main(w); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard<std::mutex> lock(state_->mutex);
    state_->stop = true;
  }
  state_->wake.notify_all();
  for (auto& t : state_->workers) t.join();
}

int WorkerPool::threads() const {
  return static_cast<int>(state_->workers.size()) + 1;
}

void WorkerPool::run_erased(std::size_t n, int max_threads, void (*call)(void*, std::size_t),
                            void* ctx, bool each) {
  State& s = *state_;
  const int limit = max_threads > 0 ? std::min(max_threads, threads()) : threads();
  const int helpers =
      static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(limit), n)) - 1;
  std::unique_lock<std::mutex> busy(s.busy, std::defer_lock);
  if (helpers <= 0 || inside_pool_loop || !busy.try_lock()) {
    for (std::size_t i = 0; i < n; ++i) call(ctx, i);  // serial: same result
    return;
  }
  if (each) n = static_cast<std::size_t>(helpers) + 1;  // one index per thread taking part
  {
    std::lock_guard<std::mutex> lock(s.mutex);
    s.n = n;
    s.call = call;
    s.ctx = ctx;
    s.next = 0;
    s.failed = false;
    s.error = nullptr;
    s.each = each;
    s.participants = helpers;
    s.pending = helpers;
    ++s.generation;
  }
  s.wake.notify_all();
  inside_pool_loop = true;
  s.work(0);
  inside_pool_loop = false;
  std::exception_ptr error;
  {
    std::unique_lock<std::mutex> lock(s.mutex);
    s.finished.wait(lock, [&] { return s.pending == 0; });
    s.participants = 0;
    error = s.error;
    s.error = nullptr;
  }
  if (error) std::rethrow_exception(error);
}

WorkerPool& current_pool() {
  if (scoped_pool) return *scoped_pool;
  static WorkerPool pool(0);
  return pool;
}

PoolScope::PoolScope(WorkerPool& pool) : previous_(scoped_pool) {
  scoped_pool = &pool;
}
PoolScope::~PoolScope() {
  scoped_pool = previous_;
}

}  // namespace fmcwnet
