#pragma once
// Where wavefronts go as a field runs. The steppers hand each wavefront over as soon as
// it is known, in ascending linear index, so a sink can stream it (the HDF5 writer does)
// instead of holding the run to the end.
#include "wenn/engine/shape.hpp"

#include <span>
#include <vector>

namespace wenn {

class wavefront_sink {
public:
  virtual ~wavefront_sink() = default;
  /// Wavefront k (k = 0, 1, ... in call order): the neurons that turned active in one cycle.
  virtual void on_wavefront(std::span<const index_t> neurons) = 0;
};

/// Keeps every wavefront in memory, in the run file's layout (neurons + offsets).
class wavefront_log : public wavefront_sink {
public:
  void on_wavefront(std::span<const index_t> neurons) override {
    neurons_.insert(neurons_.end(), neurons.begin(), neurons.end());
    offsets_.push_back(static_cast<index_t>(neurons_.size()));
  }
  std::span<const index_t> neurons() const { return neurons_; }
  /// offsets()[k]..offsets()[k+1] bounds wavefront k; size() + 1 entries.
  std::span<const index_t> offsets() const { return offsets_; }
  index_t size() const { return static_cast<index_t>(offsets_.size()) - 1; }
  std::span<const index_t> wavefront(index_t k) const {
    const auto b = static_cast<std::size_t>(offsets_[static_cast<std::size_t>(k)]);
    const auto e = static_cast<std::size_t>(offsets_[static_cast<std::size_t>(k) + 1]);
    return std::span<const index_t>(neurons_).subspan(b, e - b);
  }

private:
  std::vector<index_t> neurons_;
  std::vector<index_t> offsets_{0};
};

} // namespace wenn
