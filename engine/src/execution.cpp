#include "wenn/engine/execution.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include <thread>

namespace wenn {

struct execution_context::impl {
  explicit impl(int n) : arena(n) {}
  tbb::task_arena arena;
};

int execution_context::hardware_threads() {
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
  // One task per block; TBB rethrows the first worker exception here.
  impl_->arena.execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, blocks, 1),
        [&](const tbb::blocked_range<std::size_t>& r) {
          for (std::size_t b = r.begin(); b != r.end(); ++b) body(b);
        },
        tbb::simple_partitioner());
  });
}

} // namespace wenn
