#pragma once
// The execution context: made once with a thread count and passed explicitly, so the
// thread pool (TBB) never appears in a public header. A worker's exception is rethrown
// on the caller.
#include <cstddef>
#include <functional>
#include <memory>

namespace wenn {

class execution_context {
public:
  /// threads <= 0: all cores.
  explicit execution_context(int threads = 0);
  ~execution_context();
  execution_context(const execution_context&) = delete;
  execution_context& operator=(const execution_context&) = delete;

  int threads() const { return threads_; }

  /// Runs body(b) for every b in [0, blocks), in parallel, each block exactly once.
  void for_each_block(std::size_t blocks, const std::function<void(std::size_t)>& body) const;

  /// Cores this process may run on (its CPU affinity; the machine's cores without one).
  static int hardware_threads();

private:
  struct impl;
  int threads_;
  std::unique_ptr<impl> impl_;
};

} // namespace wenn
