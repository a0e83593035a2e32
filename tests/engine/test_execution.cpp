// The execution context: every block runs exactly once, and an exception thrown by a
// worker thread reaches the caller of for_each_block instead of terminating.
#include "wenn/engine/execution.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

using namespace wenn;

namespace {

struct block_failed : std::runtime_error {
  explicit block_failed(std::size_t b)
      : std::runtime_error("block " + std::to_string(b)), block(b) {}
  std::size_t block;
};

} // namespace

TEST(execution, every_block_runs_once_for_any_thread_count) {
  for (const int threads : {1, 2, 3}) {
    const execution_context ctx(threads);
    EXPECT_EQ(ctx.threads(), threads);
    std::vector<std::atomic<int>> runs(257);
    ctx.for_each_block(runs.size(), [&](std::size_t b) { ++runs[b]; });
    for (std::size_t b = 0; b < runs.size(); ++b) ASSERT_EQ(runs[b].load(), 1) << "block " << b;
    ctx.for_each_block(0, [](std::size_t) { FAIL() << "no blocks, no calls"; });
  }
}

TEST(execution, a_worker_exception_is_rethrown_on_the_caller) {
  const execution_context ctx(2);
  const auto caller = std::this_thread::get_id();
  std::atomic<bool> worker_threw{false};
  try {
    ctx.for_each_block(64, [&](std::size_t b) {
      if (std::this_thread::get_id() != caller) {
        worker_threw = true;
        throw block_failed(b);
      }
      // The caller's blocks wait for a worker to take one of the others (the range is
      // split into single blocks, so one will), so that the exception is a worker's.
      while (!worker_threw) std::this_thread::yield();
    });
    FAIL() << "the worker's exception was lost";
  } catch (const block_failed& e) {
    // The exception itself, with its data, not a copy of its message.
    EXPECT_TRUE(worker_threw.load());
    EXPECT_EQ(e.what(), "block " + std::to_string(e.block));
  }
}

TEST(execution, an_exception_on_one_thread_is_rethrown_as_is) {
  const execution_context ctx(1);
  EXPECT_THROW(ctx.for_each_block(8,
                                  [](std::size_t b) {
                                    if (b == 5) throw block_failed(b);
                                  }),
               block_failed);
}
