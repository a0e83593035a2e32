#pragma once
// Private to runfile/src: the one thread that makes every HDF5 call of a run-file writer
// while it runs. The caller's side copies what it is given into a buffer and queues it,
// so a run is held up neither by compression nor by the disk, and HDF5 is never entered
// from two threads at once. The queue is bounded (the producer waits past a limit, so a
// run whose wavefronts come faster than the disk takes them cannot use unbounded memory)
// and full-size buffers are recycled through a pool. Nothing here knows HDF5 but the
// thread's start, which silences HDF5's per-thread error printing.
#include "wenn/engine/buffer.hpp"

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace wenn::detail {

/// What the caller's thread hands the writer thread at a time: one stream chunk of 2^19
/// int64 wavefront entries, or one block of an equilibrium array.
inline constexpr std::size_t buffer_bytes = std::size_t{4} << 20;
inline constexpr std::size_t buffer_entries = buffer_bytes / sizeof(std::int64_t);

class writer_thread {
public:
  using task = std::function<void(std::byte*)>;

  /// The queue's bounds.
  struct limits {
    /// The size of a pooled (full-size) buffer; other sizes are not recycled.
    std::size_t buffer_bytes = detail::buffer_bytes;
    /// At most this much waits for the writer thread; past it the producer waits.
    std::size_t queue_bytes = std::size_t{64} << 20;
    /// Full-size buffers in circulation before the caller waits for one to come back
    /// rather than fault in a new one; the writer thread faults them in ahead (warm).
    std::size_t pool_target = 8;
  };

  writer_thread() = default;
  explicit writer_thread(limits l) : lim_(l) {}
  writer_thread(const writer_thread&) = delete;
  writer_thread& operator=(const writer_thread&) = delete;
  ~writer_thread() { abandon(); }

  void start();

  // --- the caller's thread

  /// Queues t, to be run with buf's bytes; waits while too much is queued already.
  void submit(task t, byte_buffer buf = {});

  /// A buffer of `bytes`. Full-size ones are recycled: while pool_target of them are
  /// out and some are queued, waiting for one to come back (the writer thread takes
  /// ~1 ms per buffer) costs less than faulting in fresh memory.
  byte_buffer acquire(std::size_t bytes);

  bool running() const { return thread_.joinable(); }

  /// Runs everything queued, then the idle work, then `closing`; joins.
  void finish_and_join(std::function<void()> closing);

  /// Drops whatever is queued and joins. Never throws.
  void abandon() noexcept;

  /// Whether a task or idle step has thrown; the first exception is kept.
  bool failed() const { return failed_.load(std::memory_order_acquire); }

  /// Rethrows, on the caller, the first exception a task or idle step threw.
  void rethrow_if_failed() const;

  /// How often the producer has had to wait for room in the queue.
  std::size_t stalls() const;

  // --- the writer thread

  /// Work for when the queue is empty, one step per call; false when done.
  void add_idle(std::function<bool()> step) { idle_.push_back(std::move(step)); }

  /// Faults in full-size buffers for the pool, up to k in circulation.
  void warm(std::size_t k);

  /// Sets the pool's target (limits::pool_target), at least 1: how many full-size
  /// buffers circulate before the producer waits for one to come back.
  void set_pool_target(std::size_t k);

private:
  struct job {
    task run;
    byte_buffer buf;
    std::size_t bytes = 0;
    bool closing = false; // runs even after a failure
  };

  void enqueue(job j);
  void loop();
  template <class F>
  void guarded(F&& f);
  void recycle(job& j);

  limits lim_;
  mutable std::mutex m_;
  std::condition_variable work_cv_, space_cv_;
  std::deque<job> queue_;         // m_
  std::size_t queued_bytes_ = 0;  // m_
  std::vector<byte_buffer> free_; // m_
  std::size_t pooled_ = 0;        // m_: full-size buffers in existence
  std::size_t stalls_ = 0;        // m_
  std::size_t jobs_ = 0;          // m_: jobs queued so far
  std::size_t total_bytes_ = 0;   // m_: bytes queued so far
  bool abandon_ = false;          // m_
  std::exception_ptr error_;      // m_
  std::atomic<bool> failed_{false};
  std::deque<std::function<bool()>> idle_; // the writer thread's
  bool stop_ = false;                      // the writer thread's
  std::thread thread_;
};

} // namespace wenn::detail
