#pragma once
// Replay: the state of a field at any cycle K rebuilt from its run file alone, without
// simulating. Cycle K is the state after wavefronts 0..K-1 (cycle 0 is the resting
// field, cycle C the equilibrium), so the active set at K is exactly the neurons of
// those wavefronts, and the wavefront a neuron appears in is the one at which it turned
// active. That much holds for any neuron model.
//
// Activations and weights at K need one assumption more, which every neuron_model
// declares (turns_active_at_once, neuron_model.hpp): an active neuron never changes, and
// a neuron changes from rest only in the cycle it turns active. Then a neuron active at K already
// holds its equilibrium value (the file's activation and weights), and every other one
// is still at rest (activation 0; weights all 0, or connection 0), as every field of
// wenn's tools starts: the file does not hold a state other than rest to start from.
// Values come in the model's types (encoding_of); for SAPF this is eq. 3.9
// and 3.10 with I(x_i + alpha_i) = gamma, and it gives activation k + 1 for wavefront k;
// we read the stored value instead of assuming that formula, so nothing here knows SAPF.
//
// Cost: replay at K reads offsets[0..K] and neurons[0..offsets[K]) with HDF5 hyperslabs
// and the equilibrium arrays only at those neurons, so it is O(size of the first K
// wavefronts), not of the file. No HDF5 type appears here.
#include "wenn/engine/errors.hpp"
#include "wenn/engine/shape.hpp"
#include "wenn/runfile/run_file.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

namespace wenn {

/// Parts of one field of a run file, read on demand. Opening checks the file as
/// run_file_reader does and reads the field's attributes, the arrays' shapes and the
/// first and last offset, no array itself (attributes through the same reader as
/// run_file_reader's). Every read
/// throws run_file_error for a damaged or inconsistent file; asking for a range outside
/// the log is a logic_error (the caller's bug).
class field_log_reader {
public:
  field_log_reader(const std::filesystem::path& path, const std::string& field);
  ~field_log_reader();
  field_log_reader(const field_log_reader&) = delete;
  field_log_reader& operator=(const field_log_reader&) = delete;

  const std::string& field_name() const;
  /// The field's attributes (meta().cycles = C, the number of wavefronts).
  const field_meta& meta() const;
  /// Neurons in the field, the product of meta().dims.
  index_t size() const;
  index_t cycles() const { return meta().cycles; }
  /// M, the length of wavefronts/neurons.
  index_t logged_neurons() const;

  /// offsets[first..last], last - first + 1 values; 0 <= first <= last <= C.
  std::vector<index_t> read_offsets(index_t first, index_t last) const;
  /// neurons[begin..end), each checked to lie in the field; 0 <= begin <= end <= M.
  std::vector<index_t> read_neurons(index_t begin, index_t end) const;
  /// The whole occupancy array, C order.
  std::vector<std::uint8_t> read_occupancy() const;
  /// How activation and weights are stored (meta().encoding).
  const field_encoding& encoding() const { return meta().encoding; }
  /// The equilibrium activation at the given linear indices, in their order, as values
  /// of type A, which must be the type stored (else a run_file_error naming both).
  template <run_file_number A = std::int32_t>
  std::vector<A> read_activation_at(std::span<const index_t> neurons) const {
    std::vector<A> out;
    read_at("activation", number_type_of<A>(), neurons, sink_into(out));
    return out;
  }
  /// The same for the weights: one connection per neuron (W = uint16: 0 for none, k
  /// for i_k, whatever width and version the file stores), or the connectivity dense
  /// weights of each neuron, neuron after neuron.
  template <run_file_number W = std::uint16_t>
  std::vector<W> read_weights_at(std::span<const index_t> neurons) const {
    if (encoding().weights == weight_encoding::adapted_slot) {
      if constexpr (std::is_same_v<W, std::uint16_t>)
        return read_connections_at(neurons);
      else
        throw logic_error(
            "read_weights_at: an adapted-slot field's weights are uint16 connections");
    }
    std::vector<W> out;
    read_at("weights", number_type_of<W>(), neurons, sink_into(out));
    return out;
  }

private:
  std::vector<std::uint16_t> read_connections_at(std::span<const index_t> neurons) const;
  void read_at(const char* what, number_type t, std::span<const index_t> neurons,
               const array_sink& sink) const;
  struct impl;
  std::unique_ptr<impl> impl_;
};

/// A field at cycle K as the log records it.
struct replayed_state {
  index_t cycle = 0;            ///< K
  std::vector<index_t> offsets; ///< offsets[0..K] of the log, K + 1 values
  std::vector<index_t> neurons; ///< the active neurons in the order they turned active

  index_t active() const { return static_cast<index_t>(neurons.size()); }
  /// Wavefront k < K.
  std::span<const index_t> wavefront(index_t k) const;
  /// Over all n neurons: the wavefront at which each turned active, -1 if not active at K.
  std::vector<index_t> turned_active(index_t n) const;
};

/// The state at cycle K in [0, C]; a K outside that is an input_error naming the field.
replayed_state replay(const field_log_reader& log, index_t cycle);

/// Values at cycle K over the whole field (see the file comment): the stored
/// equilibrium value where active, rest elsewhere (activation 0; weights or connection
/// 0), in the stored types (A, W as for read_activation_at, read_weights_at).
template <run_file_number A = std::int32_t>
std::vector<A> replayed_activation(const field_log_reader& log, const replayed_state& state) {
  std::vector<A> out(static_cast<std::size_t>(log.size()), A{});
  const auto v = log.read_activation_at<A>(state.neurons);
  for (std::size_t q = 0; q < v.size(); ++q) out[static_cast<std::size_t>(state.neurons[q])] = v[q];
  return out;
}
template <run_file_number W = std::uint16_t>
std::vector<W> replayed_weights(const field_log_reader& log, const replayed_state& state) {
  const bool dense = log.encoding().weights == weight_encoding::dense;
  const std::size_t per = dense ? static_cast<std::size_t>(log.encoding().connectivity) : 1;
  std::vector<W> out(static_cast<std::size_t>(log.size()) * per, W{});
  const auto v = log.read_weights_at<W>(state.neurons);
  for (std::size_t q = 0; q < state.neurons.size(); ++q)
    std::copy_n(v.begin() + static_cast<std::ptrdiff_t>(q * per), per,
                out.begin() +
                    static_cast<std::ptrdiff_t>(static_cast<std::size_t>(state.neurons[q]) * per));
  return out;
}

/// Per-axis bounds of a set of neurons: lo[a] <= coordinate a <= hi[a]. Empty when the
/// set is.
struct bounding_box {
  std::vector<index_t> lo, hi;
  bool empty() const { return lo.empty(); }
};
bounding_box bounds_of(const shape& s, std::span<const index_t> neurons);

} // namespace wenn
