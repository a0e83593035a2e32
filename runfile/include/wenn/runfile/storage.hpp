#pragma once
// How a run file stores a model's fields (docs/RUN_FILE.md): a trait the run-file
// library owns, so that the engine's model contract (neuron_model.hpp) names no file.
// The model says how its field holds the weights in memory (weight_layout: one-hot
// weights as one connection a neuron, or dense vectors); the file stores them as the
// field holds them, the activations in the model's activation_type.
#include "wenn/engine/neuron_model.hpp"

#include <cstdint>
#include <type_traits>

namespace wenn {

/// A number the run file stores as it is: a fixed-width integer or an IEEE float.
template <class T>
concept run_file_number = std::is_same_v<T, std::int8_t> || std::is_same_v<T, std::uint8_t> ||
    std::is_same_v<T, std::int16_t> || std::is_same_v<T, std::uint16_t> ||
    std::is_same_v<T, std::int32_t> || std::is_same_v<T, std::uint32_t> ||
    std::is_same_v<T, std::int64_t> || std::is_same_v<T, std::uint64_t> ||
    std::is_same_v<T, float> || std::is_same_v<T, double>;

/// How model M's fields are stored: `weights`, the file's weight encoding (adapted slots,
/// the connections of a one-hot field, or dense vectors), and the stored types of the
/// activations and, for dense weights, of each weight. Derived from the model: the one
/// place the run-file library reads a model's storage from, so that the model contract
/// needs no member for the file. The writer copies the field's arrays as they are and
/// the reader hands them back so: a specialisation keeps to the field's own layout and
/// types (recordable_model checks it).
template <neuron_model M>
struct run_file_storage {
  static constexpr weight_encoding weights = M::weight_layout;
  using activation_type = typename M::activation_type;
  using weight_type = typename M::weight_type;
};

/// A model whose fields a run file can hold: its storage's encoding is the field's
/// layout, its activations (and dense weights) numbers the file stores as they are.
template <class M>
concept recordable_model =
    neuron_model<M> && run_file_storage<M>::weights ==
        M::weight_layout&& std::is_same_v<typename run_file_storage<M>::activation_type,
                                          typename M::activation_type>&&
            run_file_number<typename run_file_storage<M>::activation_type> &&
    (run_file_storage<M>::weights == weight_encoding::adapted_slot ||
     (std::is_same_v<typename run_file_storage<M>::weight_type, typename M::weight_type> &&
      run_file_number<typename run_file_storage<M>::weight_type>));

} // namespace wenn
