#pragma once
// The field: one neuron per grid cell, each holding its literal state (eq. 3.1-3.5):
// activation x_i, weight vector w_i over its n neighbourhood slots, and its external
// inhibitory and excitatory inputs. Stored as structure of arrays, C-order.
#include "wenn/engine/buffer.hpp"
#include "wenn/engine/errors.hpp"
#include "wenn/engine/neighbourhood.hpp"
#include "wenn/engine/neuron_model.hpp"
#include "wenn/engine/shape.hpp"

#include <algorithm>
#include <array>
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

/// How many bytes one neuron's connection takes in a one-hot field of n weights per
/// neuron: the narrowest unsigned integer that holds n + 1 values (0 is "none").
constexpr int connection_bytes(int n) {
  return n + 1 <= 256 ? 1 : 2;
}

template <neuron_model M>
class field {
public:
  using model_type = M;
  using activation_type = typename M::activation_type;
  using weight_type = typename M::weight_type;
  using input_type = typename M::input_type;
  /// Whether the field holds each w_i as its one connection (weight_encoding::adapted_slot)
  /// rather than as n weights.
  static constexpr bool one_hot = M::weight_layout == weight_encoding::adapted_slot;

  /// A resting field (all state zero, as at the start of section 3.3).
  field(shape s, int neighbourhood_order)
      : shape_(std::move(s)), hood_(shape_, neighbourhood_order),
        x_(static_cast<std::size_t>(shape_.size())),
        w_(static_cast<std::size_t>(shape_.size()) *
           (one_hot ? static_cast<std::size_t>(connection_bytes(hood_.size()))
                    : static_cast<std::size_t>(hood_.size()) * sizeof(weight_type))),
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
  /// All weights of a dense field, neuron-major: w_{i_s, i} is weights()[i * n + s]. A
  /// neuron's n weights share a cache line, which is what the event stepper's scattered
  /// neurons need, and are the contiguous w_i the model's update takes.
  std::span<weight_type> weights() requires(!one_hot) {
    return {reinterpret_cast<weight_type*>(w_.data()), w_.size() / sizeof(weight_type)};
  }
  std::span<const weight_type> weights() const requires(!one_hot) {
    return {reinterpret_cast<const weight_type*>(w_.data()), w_.size() / sizeof(weight_type)};
  }
  /// The n weights of neuron i (dense fields).
  weight_type* weights_of(index_t i) requires(!one_hot) {
    return weights().data() +
           static_cast<std::size_t>(i) * static_cast<std::size_t>(connectivity());
  }
  const weight_type* weights_of(index_t i) const requires(!one_hot) {
    return weights().data() +
           static_cast<std::size_t>(i) * static_cast<std::size_t>(connectivity());
  }

  /// Bytes per connection of a one-hot field: 1 or 2 (connection_bytes).
  int connection_width() const requires one_hot { return connection_bytes(connectivity()); }
  /// The connections of a one-hot field as K (std::uint8_t or std::uint16_t, which must
  /// be connection_width() bytes): per neuron 0 for none, k for the connection from
  /// neighbour i_k, whose weight is 1; the run file's "weights" array as it is.
  template <class K>
  std::span<K> connections() requires one_hot {
    if (sizeof(K) != static_cast<std::size_t>(connection_width()))
      throw logic_error("connections: width mismatch");
    return {reinterpret_cast<K*>(w_.data()), static_cast<std::size_t>(size())};
  }
  template <class K>
  std::span<const K> connections() const requires one_hot {
    if (sizeof(K) != static_cast<std::size_t>(connection_width()))
      throw logic_error("connections: width mismatch");
    return {reinterpret_cast<const K*>(w_.data()), static_cast<std::size_t>(size())};
  }
  /// Neuron i's connection (0 for none, k for i_k), either layout; throws logic_error for
  /// a dense w_i that is not one-hot.
  int connection(index_t i) const;
  /// Sets neuron i's connection (one-hot fields), k in [0, n].
  void set_connection(index_t i, int k) requires one_hot {
    const auto u = static_cast<std::size_t>(i);
    if (connection_width() == 1)
      w_[u] = static_cast<std::uint8_t>(k);
    else {
      const auto v = static_cast<std::uint16_t>(k);
      std::memcpy(w_.data() + 2 * u, &v, 2);
    }
  }
  /// The bytes that hold the weights: what the run file writer and the stepper's bulk
  /// passes read (the layout above).
  std::span<std::uint8_t> weight_bytes() { return w_; }
  std::span<const std::uint8_t> weight_bytes() const { return w_; }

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
    std::fill(w_.begin(), w_.end(), std::uint8_t{});
  }

  /// The slot of neuron i's one adapted (non-zero) connection, -1 for none: connection
  /// minus 1. Throws logic_error if more than one weight is non-zero or one is other
  /// than 1.
  int adapted_slot(index_t i) const { return connection(i) - 1; }

private:
  shape shape_;
  neighbourhood hood_;
  field_array<activation_type> x_;
  field_array<std::uint8_t> w_; ///< dense weights (weight_type) or connections
  field_array<input_type> alpha_;
  field_array<input_type> beta_;
};

} // namespace wenn

#include "wenn/engine/errors.hpp"

namespace wenn {

template <neuron_model M>
int field<M>::connection(index_t i) const {
  if constexpr (one_hot) {
    const auto u = static_cast<std::size_t>(i);
    if (connection_width() == 1) return w_[u];
    std::uint16_t v;
    std::memcpy(&v, w_.data() + 2 * u, 2);
    return v;
  } else {
    int slot = -1;
    const weight_type* w = weights_of(i);
    for (int s = 0; s < hood_.size(); ++s) {
      if (w[s] != weight_type{}) {
        if (slot >= 0) throw logic_error("neuron has more than one adapted connection");
        if (w[s] != weight_type{1}) throw logic_error("neuron has an adapted weight other than 1");
        slot = s;
      }
    }
    return slot + 1;
  }
}

namespace detail {

/// Which of the n weights w the update left non-zero: how many (nonzero), the last one's
/// slot + 1 (next, 0 for none), and whether all of them are 1 (one). One-byte weights are
/// read eight at a time, most words being all zero: at rank 4 a scan slot by slot was a
/// quarter of an evaluation (bench/README.md, "The engine at high rank"). Both
/// steppers' updates use it: update_neuron and the event stepper's own.
template <class W>
inline void scan_weights(const W* w, int n, unsigned& next, unsigned& nonzero, bool& one) {
  int s = 0;
  if constexpr (sizeof(W) == 1 && std::is_unsigned_v<W> &&
                std::endian::native == std::endian::little) {
    constexpr std::uint64_t low7 = 0x7f7f7f7f7f7f7f7fULL, high = 0x8080808080808080ULL;
    constexpr std::uint64_t above1 = 0xfefefefefefefefeULL;
    for (; s + 8 <= n; s += 8) {
      std::uint64_t v;
      std::memcpy(&v, w + s, sizeof v);
      if (v == 0) continue;
      // The top bit of each byte that is non-zero.
      const std::uint64_t set = (((v & low7) + low7) | v) & high;
      nonzero += static_cast<unsigned>(std::popcount(set));
      one = one && (v & above1) == 0;
      next = static_cast<unsigned>(s + (63 - std::countl_zero(set)) / 8 + 1);
    }
  }
  for (; s < n; ++s) {
    const W v = w[s];
    if (v == W{}) continue;
    ++nonzero;
    one = one && v == W{1};
    next = static_cast<unsigned>(s) + 1;
  }
}

/// What update_neuron and the event stepper throw when a model that declared its weights
/// one-hot (weight_encoding::adapted_slot) left a w_i that is not.
[[noreturn]] inline void throw_not_one_hot() {
  throw logic_error("a one-hot model's update left more than one weight, or one other than 1, "
                    "non-zero");
}

} // namespace detail

/// One update of neuron i (M::update) with w_i as the model sees it, n weights; returns
/// the next activation. A one-hot field decodes the connection into n weights and
/// stores the result back as its connection (eq. 3.10's one adapted weight), so the
/// model's update stays the literal one; a w_i that update leaves other than one-hot
/// is the model breaking its declaration: logic_error.
template <neuron_model M>
typename M::activation_type update_neuron(field<M>& f, index_t i, typename M::activation_type x,
                                          std::span<const typename M::activation_type> X,
                                          typename M::input_type alpha,
                                          typename M::input_type beta) {
  using W = typename M::weight_type;
  if constexpr (field<M>::one_hot) {
    const int n = f.connectivity();
    // Only the n weights the update sees are zeroed: the array is max_neighbours long.
    std::array<W, max_neighbours> w;
    std::fill_n(w.data(), n, W{});
    const int k = f.connection(i);
    if (k > 0) w[static_cast<std::size_t>(k - 1)] = W{1};
    const auto xn = M::update(x, w.data(), X, alpha, beta);
    unsigned next = 0, nonzero = 0;
    bool one = true;
    detail::scan_weights(w.data(), n, next, nonzero, one);
    if (nonzero > 1 || !one) detail::throw_not_one_hot();
    if (static_cast<int>(next) != k) f.set_connection(i, static_cast<int>(next));
    return xn;
  } else {
    return M::update(x, f.weights_of(i), X, alpha, beta);
  }
}

/// Every neuron's connection (0 for none, k for i_k), either layout: the run file's
/// "weights" array of a one-hot field, widened to 16 bits. Throws logic_error (as
/// connection) where a dense w_i is not one-hot.
template <neuron_model M>
std::vector<std::uint16_t> adapted_connections(const field<M>& f) {
  std::vector<std::uint16_t> out(static_cast<std::size_t>(f.size()));
  if constexpr (field<M>::one_hot) {
    if (f.connection_width() == 1) {
      const auto k = f.template connections<std::uint8_t>();
      std::copy(k.begin(), k.end(), out.begin());
    } else {
      const auto k = f.template connections<std::uint16_t>();
      std::copy(k.begin(), k.end(), out.begin());
    }
  } else {
    for (index_t i = 0; i < f.size(); ++i)
      out[static_cast<std::size_t>(i)] = static_cast<std::uint16_t>(f.connection(i));
  }
  return out;
}

} // namespace wenn
