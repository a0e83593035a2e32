#pragma once
// How the event stepper shares one cycle's search among threads without locks.
//
// The wavefront (ascending neuron indices) is cut into blocks of consecutive positions;
// bounds[b] is the index of block b's first wavefront neuron. A neighbour j of a
// wavefront neuron i lies within reach (the neighbourhood's largest |delta|) of i
// unless a periodic axis wraps, so the stretch [bounds[b] + reach, bounds[b + 1] - reach)
// holds only neighbours of block b's own wavefront neurons: block b alone writes the
// neurons there (their cells, weights and, when it settles, activations). Every other
// neighbour it meets it hands to the serial pass; without a wrap those lie in a seam,
// [bounds[b] - reach, bounds[b] + reach), between two blocks' stretches, which is what
// lets the stepper join seams and blocks into an ascending wavefront without sorting.
#include "wenn/engine/shape.hpp"

#include <algorithm>
#include <cstddef>
#include <limits>
#include <span>
#include <vector>

namespace wenn::detail {

class block_partition {
public:
  /// Wavefronts shorter than this are searched by one thread: a parallel region costs a
  /// few microseconds, about a thousand neurons' worth.
  static constexpr std::size_t parallel_from = 768;
  /// The ends of the first and the last block's stretch: no neuron lies beyond them, and
  /// they stay clear of overflow when reach is added or taken.
  static constexpr index_t lowest = std::numeric_limits<index_t>::min() / 2;
  static constexpr index_t highest = std::numeric_limits<index_t>::max() / 2;

  /// Cuts wave (ascending neuron indices) into at most `threads` blocks, one when it is
  /// short; reach is the neighbourhood's largest |delta|.
  void plan(std::span<const index_t> wave, std::size_t threads, index_t reach) {
    const std::size_t m = wave.size();
    reach_ = reach;
    std::size_t blocks = 1;
    if (m >= parallel_from && threads > 1) blocks = std::min(threads, m / (parallel_from / 2));
    // A block's stretch is its wavefront's span less reach at each end: where spans are
    // short against reach (3-D, K >= 2), most neurons would go to the serial seams.
    while (blocks > 1 && (wave.back() - wave.front()) / static_cast<index_t>(blocks) < 8 * reach)
      --blocks;
    bounds_.resize(blocks + 1);
    starts_.resize(blocks + 1);
    for (std::size_t b = 0; b <= blocks; ++b) {
      starts_[b] = b * m / blocks;
      bounds_[b] = b == 0 ? lowest : (b == blocks ? highest : wave[starts_[b]]);
    }
  }

  std::size_t blocks() const { return starts_.size() - 1; }
  /// Block b's wavefront positions: [first(b), last(b)).
  std::size_t first(std::size_t b) const { return starts_[b]; }
  std::size_t last(std::size_t b) const { return starts_[b + 1]; }
  /// Block b's own stretch of neuron indices: [own_lo(b), own_hi(b)), empty where its
  /// wavefront spans less than 2 reach.
  index_t own_lo(std::size_t b) const { return b == 0 ? lowest : bounds_[b] + reach_; }
  index_t own_hi(std::size_t b) const {
    return b + 1 == blocks() ? highest : bounds_[b + 1] - reach_;
  }

private:
  std::vector<index_t> bounds_;     ///< per block: the index its wavefront stretch starts at
  std::vector<std::size_t> starts_; ///< per block: its first wavefront position
  index_t reach_ = 0;
};

} // namespace wenn::detail
