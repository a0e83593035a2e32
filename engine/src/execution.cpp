#include "wenn/engine/execution.hpp"

// The parallel backend is chosen at build time (WENN_PARALLEL_BACKEND): TBB in
// production; a small pool of std::threads where ThreadSanitizer must see every
// synchronisation (Debian's libtbb is not built for it). Both run each block exactly
// once and rethrow the first exception on the caller.
#if WENN_PARALLEL_STD
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <mutex>
#include <vector>
#else
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>
#endif

#include <thread>

#ifdef __linux__
#include <sched.h>
#endif

namespace wenn {

#if WENN_PARALLEL_STD

// threads - 1 workers wait for a call; the caller works too. Blocks are handed out one
// at a time from an atomic counter, as TBB's simple_partitioner does with grain 1.
struct execution_context::impl {
  explicit impl(int threads) {
    workers.reserve(static_cast<std::size_t>(threads - 1));
    for (int t = 1; t < threads; ++t) workers.emplace_back([this] { work(); });
  }
  ~impl() {
    {
      const std::lock_guard lock(m);
      stop = true;
    }
    wake.notify_all();
    for (auto& w : workers) w.join();
  }

  void run(std::size_t blocks, const std::function<void(std::size_t)>& body) {
    // A block that calls for_each_block again (none does today) runs the inner blocks
    // itself: waiting for the pool from inside it would deadlock.
    if (inside == this) {
      for (std::size_t b = 0; b < blocks; ++b) body(b);
      return;
    }
    const std::lock_guard one_call(calls); // the pool serves one call at a time
    {
      const std::lock_guard lock(m);
      job = &body;
      job_blocks = blocks;
      next.store(0, std::memory_order_relaxed);
      failed.store(false, std::memory_order_relaxed);
      error = nullptr;
      busy = workers.size();
      ++generation;
    }
    wake.notify_all();
    take();
    std::unique_lock lock(m);
    done.wait(lock, [&] { return busy == 0; });
    job = nullptr;
    if (error) std::rethrow_exception(error);
  }

  // Runs blocks until none is left, or until a block has thrown.
  void take() {
    inside = this;
    for (;;) {
      if (failed.load(std::memory_order_relaxed)) break;
      const std::size_t b = next.fetch_add(1, std::memory_order_relaxed);
      if (b >= job_blocks) break;
      try {
        (*job)(b);
      } catch (...) {
        const std::lock_guard lock(m);
        if (!error) error = std::current_exception();
        failed.store(true, std::memory_order_relaxed);
      }
    }
    inside = nullptr;
  }

  void work() {
    std::uint64_t seen = 0;
    for (;;) {
      {
        std::unique_lock lock(m);
        wake.wait(lock, [&] { return stop || generation != seen; });
        if (stop) return;
        seen = generation;
      }
      take();
      const std::lock_guard lock(m);
      if (--busy == 0) done.notify_one();
    }
  }

  std::vector<std::thread> workers;
  std::mutex calls;
  std::mutex m; // guards everything below but the two atomics
  std::condition_variable wake, done;
  const std::function<void(std::size_t)>* job = nullptr;
  std::size_t job_blocks = 0;
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::size_t busy = 0;
  std::uint64_t generation = 0;
  bool stop = false;
  static thread_local const impl* inside;
};

thread_local const execution_context::impl* execution_context::impl::inside = nullptr;

#else

struct execution_context::impl {
  explicit impl(int n) : arena(n) {}
  void run(std::size_t blocks, const std::function<void(std::size_t)>& body) {
    // One task per block; TBB rethrows the first worker exception here.
    arena.execute([&] {
      tbb::parallel_for(
          tbb::blocked_range<std::size_t>(0, blocks, 1),
          [&](const tbb::blocked_range<std::size_t>& r) {
            for (std::size_t b = r.begin(); b != r.end(); ++b) body(b);
          },
          tbb::simple_partitioner());
    });
  }
  tbb::task_arena arena;
};

#endif

int execution_context::hardware_threads() {
#ifdef __linux__
  // The cores this process may run on: fewer than the machine's when a launcher bound
  // it (mpirun binds each rank to a core), where asking TBB for more only draws its
  // warning and oversubscribes the core.
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) {
    const int n = CPU_COUNT(&set);
    if (n > 0) return n;
  }
#endif
  const unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : static_cast<int>(n);
}

execution_context::execution_context(int threads)
    : threads_(threads > 0 ? threads : hardware_threads()),
      impl_(std::make_unique<impl>(threads_)) {}

execution_context::~execution_context() = default;

void execution_context::for_each_block(std::size_t blocks,
                                       const std::function<void(std::size_t)>& body) const {
  if (blocks == 0) return;
  if (threads_ == 1 || blocks == 1) {
    for (std::size_t b = 0; b < blocks; ++b) body(b);
    return;
  }
  impl_->run(blocks, body);
}

} // namespace wenn
