#include "writer_thread.hpp"

#include "hdf5_detail.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>

namespace wenn::detail {

void writer_thread::start() {
  spdlog::debug("run file writer: thread started (queue up to {} MiB, buffers of {} MiB)",
                lim_.queue_bytes >> 20, lim_.buffer_bytes >> 20);
  thread_ = std::thread([this] { loop(); });
}

void writer_thread::submit(task t, byte_buffer buf) {
  const std::size_t bytes = buf.size();
  enqueue({std::move(t), std::move(buf), bytes, false});
}

byte_buffer writer_thread::acquire(std::size_t bytes) {
  if (bytes != lim_.buffer_bytes) return byte_buffer(bytes);
  {
    std::unique_lock lk(m_);
    space_cv_.wait(
        lk, [&] { return !free_.empty() || pooled_ < lim_.pool_target || queued_bytes_ == 0; });
    if (!free_.empty()) {
      byte_buffer b = std::move(free_.back());
      free_.pop_back();
      return b;
    }
    ++pooled_;
  }
  return byte_buffer(bytes);
}

void writer_thread::set_pool_target(std::size_t k) {
  {
    std::lock_guard lk(m_);
    lim_.pool_target = std::max<std::size_t>(1, k);
  }
  space_cv_.notify_all();
}

void writer_thread::finish_and_join(std::function<void()> closing) {
  enqueue({[this, closing = std::move(closing)](std::byte*) {
             stop_ = true;
             if (failed()) return;
             while (!idle_.empty())
               if (!idle_.front()()) idle_.pop_front();
             closing();
           },
           {},
           0,
           true});
  thread_.join();
  std::lock_guard lk(m_);
  spdlog::debug("run file writer: thread finished{}: {} jobs, {} MiB queued, {} stalls",
                failed() ? " after a failure" : "", jobs_, total_bytes_ >> 20, stalls_);
}

void writer_thread::abandon() noexcept {
  if (thread_.joinable()) {
    {
      std::lock_guard lk(m_);
      abandon_ = true;
    }
    work_cv_.notify_one();
    thread_.join();
  }
  // The thread is gone: what it held (HDF5 ids among them) goes with the caller.
  idle_.clear();
  queue_.clear();
  free_.clear();
}

void writer_thread::rethrow_if_failed() const {
  if (!failed()) return;
  std::exception_ptr e;
  {
    std::lock_guard lk(m_);
    e = error_;
  }
  std::rethrow_exception(e);
}

std::size_t writer_thread::stalls() const {
  std::lock_guard lk(m_);
  return stalls_;
}

void writer_thread::warm(std::size_t k) {
  while (true) {
    {
      std::lock_guard lk(m_);
      if (pooled_ >= k) return;
      ++pooled_;
    }
    byte_buffer b(lim_.buffer_bytes);
    b.fault_in();
    {
      std::lock_guard lk(m_);
      free_.push_back(std::move(b));
    }
    space_cv_.notify_all();
  }
}

void writer_thread::enqueue(job j) {
  std::chrono::steady_clock::duration waited{};
  std::size_t queued = 0;
  {
    std::unique_lock lk(m_);
    const auto room = [&] {
      return queued_bytes_ == 0 || queued_bytes_ + j.bytes <= lim_.queue_bytes;
    };
    if (!room()) {
      // The disk (or compression) is slower than the run: the run waits.
      ++stalls_;
      queued = queued_bytes_;
      const auto t0 = std::chrono::steady_clock::now();
      space_cv_.wait(lk, room);
      waited = std::chrono::steady_clock::now() - t0;
    }
    queued_bytes_ += j.bytes;
    total_bytes_ += j.bytes;
    ++jobs_;
    queue_.push_back(std::move(j));
  }
  work_cv_.notify_one();
  if (waited.count() > 0)
    spdlog::debug("run file writer: the run waited {:.1f} ms for the writer thread ({} MiB queued)",
                  std::chrono::duration<double, std::milli>(waited).count(), queued >> 20);
}

void writer_thread::loop() {
  h5::quiet(); // HDF5's automatic error printing is set per thread
  while (!stop_) {
    job j;
    bool have = false;
    {
      std::unique_lock lk(m_);
      if (idle_.empty()) work_cv_.wait(lk, [&] { return abandon_ || !queue_.empty(); });
      if (abandon_) return;
      if (!queue_.empty()) {
        j = std::move(queue_.front());
        queue_.pop_front();
        have = true;
      }
    }
    if (have) {
      // After a failure only the closing task runs (it checks for itself).
      guarded([&] {
        if (!failed() || j.closing) j.run(j.buf.data());
      });
      recycle(j);
    } else {
      guarded([&] {
        if (!idle_.front()()) idle_.pop_front();
      });
    }
  }
}

template <class F>
void writer_thread::guarded(F&& f) {
  try {
    f();
  } catch (...) {
    // Kept for the caller's next call; the rest of the file is not worth writing.
    {
      std::lock_guard lk(m_);
      if (!error_) error_ = std::current_exception();
    }
    failed_.store(true, std::memory_order_release);
    idle_.clear();
  }
}

void writer_thread::recycle(job& j) {
  byte_buffer drop;
  {
    std::lock_guard lk(m_);
    queued_bytes_ -= j.bytes;
    if (j.buf.size() == lim_.buffer_bytes) {
      if (free_.size() < lim_.queue_bytes / lim_.buffer_bytes)
        free_.push_back(std::move(j.buf));
      else {
        drop = std::move(j.buf);
        --pooled_;
      }
    }
  }
  // Both a producer waiting for room and one waiting for a buffer may be waiting.
  space_cv_.notify_all();
}

} // namespace wenn::detail
