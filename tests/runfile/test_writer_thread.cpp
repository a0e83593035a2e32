// The run-file writer's background thread on its own (runfile/src/writer_thread.hpp):
// tasks run in order on one other thread, a task's exception reaches the caller, the
// queue is bounded and full-size buffers come back through the pool.
#include "writer_thread.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <future>
#include <stdexcept>
#include <thread>
#include <vector>

using wenn::detail::writer_thread;

TEST(writer_thread, runs_tasks_in_order_on_its_own_thread_then_idle_work_then_closing) {
  writer_thread w;
  w.start();
  std::vector<int> order; // touched only by the writer thread until it is joined
  std::thread::id ran_on;
  for (int k = 0; k < 100; ++k)
    w.submit([&, k](std::byte*) {
      order.push_back(k);
      ran_on = std::this_thread::get_id();
    });
  w.submit([&](std::byte*) {
    w.add_idle([&, left = 3]() mutable {
      order.push_back(1000 + left);
      return --left > 0;
    });
  });
  w.finish_and_join([&] { order.push_back(-1); });
  EXPECT_FALSE(w.running());
  EXPECT_NE(ran_on, std::this_thread::get_id());
  std::vector<int> expected;
  for (int k = 0; k < 100; ++k) expected.push_back(k);
  // The idle work may run between tasks or at the end, but always before the closing task.
  std::vector<int> tasks, idle;
  for (const int v : order) (v >= 1000 ? idle : tasks).push_back(v);
  EXPECT_EQ(idle, (std::vector<int>{1003, 1002, 1001}));
  expected.push_back(-1);
  EXPECT_EQ(tasks, expected);
  EXPECT_EQ(order.back(), -1);
}

TEST(writer_thread, a_task_exception_is_rethrown_on_the_caller_and_later_tasks_are_skipped) {
  writer_thread w;
  w.start();
  std::atomic<int> after{0};
  w.submit([](std::byte*) { throw std::runtime_error("disk full"); });
  w.submit([&](std::byte*) { ++after; });
  bool closed = false;
  w.finish_and_join([&] { closed = true; });
  EXPECT_TRUE(w.failed());
  EXPECT_EQ(after.load(), 0);
  EXPECT_FALSE(closed) << "the closing work runs only for a file worth closing";
  try {
    w.rethrow_if_failed();
    FAIL() << "the task's exception was lost";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "disk full");
  }
}

TEST(writer_thread, the_producer_waits_once_the_queue_is_full) {
  // Room for two 1 KiB buffers: with the writer thread held in its first task, the
  // third submission must wait (a stall) until that task returns.
  writer_thread w({1024, 2048, 2});
  w.start();
  std::promise<void> release;
  std::shared_future<void> go = release.get_future().share();
  w.submit([go](std::byte*) { go.wait(); });
  std::atomic<int> accepted{0};
  std::thread producer([&] {
    for (int k = 0; k < 3; ++k) {
      w.submit([](std::byte*) {}, wenn::byte_buffer(1024));
      ++accepted;
    }
  });
  // The blocked task holds the writer thread; the queue fills to its limit and the
  // producer stalls. Wait for that state (no timing involved), then check it.
  while (w.stalls() == 0) std::this_thread::yield();
  EXPECT_EQ(accepted.load(), 2);
  release.set_value();
  producer.join();
  EXPECT_EQ(accepted.load(), 3);
  w.finish_and_join([] {});
  EXPECT_FALSE(w.failed());
}

TEST(writer_thread, full_size_buffers_are_recycled) {
  writer_thread w({1024, 4096, 1});
  w.start();
  wenn::byte_buffer a = w.acquire(1024);
  const std::byte* first = a.data();
  std::promise<void> done;
  w.submit([&](std::byte*) { done.set_value(); }, std::move(a));
  done.get_future().wait();
  // pool_target 1: the next full-size buffer is the one that came back, once the
  // writer thread has recycled it (acquire waits for that, the queue not being empty
  // or the pool being full).
  const wenn::byte_buffer b = w.acquire(1024);
  EXPECT_EQ(b.data(), first);
  w.finish_and_join([] {});
}
