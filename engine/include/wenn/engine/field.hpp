#pragma once
// The field: one neuron per grid cell, each holding its literal state (eq. 3.1-3.5):
// activation x_i, weight vector w_i over its n neighbourhood slots, and its external
// inhibitory and excitatory inputs. Stored as structure of arrays, C-order.
#include "wenn/engine/buffer.hpp"
#include "wenn/engine/errors.hpp"
#include "wenn/engine/neighbourhood.hpp"
#include "wenn/engine/neuron_model.hpp"
#include "wenn/engine/shape.hpp"

#include <bit>
#include <cstdint>
#include <cstring>
#include <span>
#include <type_traits>
#include <vector>

namespace wenn {

/// The storage of a field's per-neuron arrays: on huge pages once they are large, zero
/// from the start without a pass that writes the zeros (zeroed_allocator).
template <class T>
using field_array = std::vector<T, zeroed_allocator<T>>;

template <neuron_model M>
class field {
public:
  using model_type = M;
  using activation_type = typename M::activation_type;
  using weight_type = typename M::weight_type;
  using input_type = typename M::input_type;

  /// A resting field (all state zero, as at the start of section 3.3).
  field(shape s, int neighbourhood_order)
      : shape_(std::move(s)), hood_(shape_, neighbourhood_order),
        x_(static_cast<std::size_t>(shape_.size())),
        w_(static_cast<std::size_t>(shape_.size()) * static_cast<std::size_t>(hood_.size())),
        alpha_(static_cast<std::size_t>(shape_.size())),
        beta_(static_cast<std::size_t>(shape_.size())) {}

  /// The grid the neurons lie on.
  const shape& grid_shape() const { return shape_; }
  const neighbourhood& hood() const { return hood_; }
  index_t size() const { return shape_.size(); }
  /// n, the number of weights per neuron.
  int connectivity() const { return hood_.size(); }

  std::span<activation_type> activation() { return x_; }
  std::span<const activation_type> activation() const { return x_; }
  /// All weights, neuron-major: w_{i_s, i} is weights()[i * n + s]. A neuron's n weights
  /// share a cache line, which is what the event stepper's scattered neurons need, and
  /// are the contiguous w_i the model's update takes.
  std::span<weight_type> weights() { return w_; }
  std::span<const weight_type> weights() const { return w_; }
  /// The n weights of neuron i.
  weight_type* weights_of(index_t i) {
    return w_.data() + static_cast<std::size_t>(i) * static_cast<std::size_t>(connectivity());
  }
  const weight_type* weights_of(index_t i) const {
    return w_.data() + static_cast<std::size_t>(i) * static_cast<std::size_t>(connectivity());
  }
  /// Exchanges the activation array with another of the same size: the sweep's double
  /// buffer flips without copying.
  void swap_activation(field_array<activation_type>& other) {
    if (other.size() != x_.size()) throw logic_error("swap_activation: size mismatch");
    x_.swap(other);
  }
  std::span<input_type> inhibitory() { return alpha_; }
  std::span<const input_type> inhibitory() const { return alpha_; }
  std::span<input_type> excitatory() { return beta_; }
  std::span<const input_type> excitatory() const { return beta_; }

  /// Back to rest: activations and weights zero, external inputs kept.
  void reset_state() {
    // Written, not cleared block by block (clear_nonzero_blocks): a page first read maps
    // the kernel's zero page, and the run's first write to it then gets ordinary pages
    // instead of a huge one, which the stepper's scattered reads of x pay for.
    std::fill(x_.begin(), x_.end(), activation_type{});
    std::fill(w_.begin(), w_.end(), weight_type{});
  }

  /// The slot of neuron i's one adapted (non-zero) connection, -1 for none; the run
  /// file's "weights" array for an adapted_slot model. Throws logic_error if more than
  /// one is non-zero or one is other than 1: a slot could not hold it.
  int adapted_slot(index_t i) const;

private:
  shape shape_;
  neighbourhood hood_;
  field_array<activation_type> x_;
  field_array<weight_type> w_;
  field_array<input_type> alpha_;
  field_array<input_type> beta_;
};

} // namespace wenn

#include "wenn/engine/errors.hpp"

namespace wenn {

template <neuron_model M>
int field<M>::adapted_slot(index_t i) const {
  int slot = -1;
  const weight_type* w = weights_of(i);
  for (int s = 0; s < hood_.size(); ++s) {
    if (w[s] != weight_type{}) {
      if (slot >= 0) throw logic_error("neuron has more than one adapted connection");
      if (w[s] != weight_type{1}) throw logic_error("neuron has an adapted weight other than 1");
      slot = s;
    }
  }
  return slot;
}

} // namespace wenn

namespace wenn {

/// The run file's "weights" array for neurons [first, first + count) of an adapted_slot
/// model: per neuron, its adapted slot or -1, into out. Throws logic_error (as
/// adapted_slot) if a neuron has more than one adapted connection or one other than 1.
template <neuron_model M>
void adapted_slots(const field<M>& f, index_t first, index_t count, std::int8_t* out) {
  const int n = f.connectivity();
  const auto* w = f.weights().data();
  // Branch-free over all neurons (the last non-zero slot and a count of non-zero ones),
  // so that the loop vectorises for the usual n: it runs after every simulation. The
  // count is checked after.
  auto scan = [&](auto nn) {
    constexpr int NN = decltype(nn)::value;
    const int m = NN > 0 ? NN : n;
    int most = 0, other = 0; // other: a non-zero weight that is not 1
    for (index_t q = 0; q < count; ++q) {
      const index_t i = first + q;
      int slot = -1, seen = 0;
      for (int s = 0; s < m; ++s) {
        const auto v = w[i * m + s];
        const bool nz = v != typename M::weight_type{};
        slot = nz ? s : slot;
        seen += nz ? 1 : 0;
        other |= nz && v != typename M::weight_type{1} ? 1 : 0;
      }
      out[q] = static_cast<std::int8_t>(slot);
      most = seen > most ? seen : most;
    }
    return other ? 2 : most;
  };
  // Byte weights, n = 4 or 8: a neuron's weights are one machine word, and its slot and
  // count come from the word's non-zero bytes without a loop over slots.
  auto scan_words = [&](auto word_tag) {
    using word = decltype(word_tag);
    constexpr word low7 = ~word{0} / 0xff * 0x7f, high = ~word{0} / 0xff * 0x80;
    constexpr word ones = ~word{0} / 0xff;
    int most = 0;
    word other = 0; // bits above bit 0 in some weight: a weight other than 0 and 1
    for (index_t q = 0; q < count; ++q) {
      word v;
      std::memcpy(&v, w + (first + q) * static_cast<index_t>(sizeof(word)), sizeof(word));
      // The top bit of each byte of nz is set where v's byte is not 0.
      const word nz = (((v & low7) + low7) | v) & high;
      // The last non-zero slot, or -1 where there is none (bit_width 0).
      out[q] = static_cast<std::int8_t>((static_cast<int>(std::bit_width(nz)) - 1) >> 3);
      const int seen = std::popcount(nz);
      most = seen > most ? seen : most;
      other |= v & ~ones;
    }
    return other ? 2 : most;
  };
  constexpr bool byte_words = std::is_same_v<typename M::weight_type, std::uint8_t> &&
                              std::endian::native == std::endian::little;
  int most = 0;
  switch (n) {
  case 4:
    if constexpr (byte_words)
      most = scan_words(std::uint32_t{});
    else
      most = scan(std::integral_constant<int, 4>{});
    break;
  case 6:
    most = scan(std::integral_constant<int, 6>{});
    break;
  case 8:
    if constexpr (byte_words)
      most = scan_words(std::uint64_t{});
    else
      most = scan(std::integral_constant<int, 8>{});
    break;
  default:
    most = scan(std::integral_constant<int, 0>{});
    break;
  }
  if (most > 1)
    for (index_t i = first; i < first + count; ++i)
      (void)f.adapted_slot(i); // the first such neuron throws
}

/// adapted_slots for the whole field.
template <neuron_model M>
std::vector<std::int8_t> adapted_slots(const field<M>& f) {
  std::vector<std::int8_t> out(static_cast<std::size_t>(f.size()));
  adapted_slots(f, 0, f.size(), out.data());
  return out;
}

} // namespace wenn
