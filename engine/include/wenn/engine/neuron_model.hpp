#pragma once
// What the engine asks of a neuron model. The steppers are templates over a model M and
// never name SAPF: a new model is a new folder under models/, not an edit here.
#include <concepts>
#include <cstdint>
#include <span>

namespace wenn {

/// How a field holds a model's weights in memory, as the model declares in weight_layout.
enum class weight_encoding {
  /// One-hot weight vectors: every w_i is all 0 but for at most one connection, of
  /// weight 1 (SAPF's learning, eq. 3.10, adapts exactly one). The field holds each w_i as
  /// its connection k, the narrowest unsigned integer that holds n + 1 values: 0 for
  /// none, k for the connection from neighbour i_k (slot k - 1). n times smaller than
  /// the vectors; the model's update still sees w_i as n weights (update_neuron), and a
  /// w_i that breaks the promise is refused there (logic_error).
  adapted_slot,
  /// Every neuron's whole weight vector: n values of weight_type.
  dense,
};

/// A neuron model supplies the types of the literal state of eq. 3.1-3.5 and one cycle
/// of one neuron:
///   activation_type  x_i, the neuron's output (eq. 3.1)
///   weight_type      one element of w_i (eq. 3.2), one per neighbourhood slot
///   input_type       the external inhibitory / excitatory input (eq. 3.4, 3.5)
///   is_active(x)     whether x counts as active (a wavefront is the neurons that turn so)
///   update(x, w, X, alpha, beta) -> x'
///                    one cycle: updates the weights w (n of them, in place) and returns
///                    the next activation, given the neighbours' activations X (absent
///                    neighbours read as a resting activation, X[s] = activation_type{}).
///   weight_layout    how the field holds the weights (weight_encoding):
///                    adapted_slot only if every w_i stays one-hot, before and after
///                    every update
/// It must be a pure function of its arguments, so that any evaluation order and any
/// thread count give the same field.
///
/// It must also turn neurons active at once, and declare so (turns_active_at_once): a
/// neuron's activation and weights change only in the cycle it turns active; until then
/// an update leaves it at rest, and after that as it is. run() relies on it (a cycle in
/// which no neuron turns active is the equilibrium: it changed nothing), the event
/// stepper too (an excited neuron is evaluated in the first cycle only, any other one
/// only after a neighbour turned active), and so does replay (the state at cycle K
/// follows from the first K wavefronts and the final arrays). A model whose neurons
/// need several cycles to turn active is not a neuron_model: it needs a stepper that
/// runs until nothing changes, which the engine does not have.
template <class M>
concept neuron_model = M::turns_active_at_once &&
    requires(typename M::activation_type x, typename M::weight_type* w,
             std::span<const typename M::activation_type> nx, typename M::input_type in) {
  { M::is_active(x) } -> std::convertible_to<bool>;
  { M::update(x, w, nx, in, in) } -> std::same_as<typename M::activation_type>;
  { M::weight_layout } -> std::convertible_to<weight_encoding>;
};

/// A model whose neurons change only where a wave reaches them: a neuron can change in
/// a cycle only if it is inactive and either has a non-zero excitatory input or a
/// neighbour that turned active in the cycle before; active neurons never change. This
/// is what lets the event stepper skip everyone else and still equal the sweep.
///
/// It also says which neurons can never change again, frozen(x, alpha): the event
/// stepper leaves them off its candidate list, as the thesis's list holds only the
/// "uninhibited and inactive" neighbours of the last wavefront (Figure 3.3).
template <class M>
concept wavefront_local_model = neuron_model<M> && M::wavefront_local &&
    requires(typename M::activation_type x, typename M::input_type in) {
  { M::frozen(x, in) } -> std::convertible_to<bool>;
};

/// A model that can also update a run of neurons lying away from every border, where
/// neighbour s of neuron i is i + deltas[s], in one call the compiler can vectorise:
///   run_kernel_fits(n, N)  whether the kernel is exact for n neighbours and N neurons
///                          (it may use narrower arithmetic than update());
///   update_run(x, y, w, deltas, n, alpha, beta, first, len)
///                          for i in [first, first + len): y[i] = the next activation,
///                          weights updated in place: for dense weights w is W*, w_i is
///                          w[i * n .. i * n + n) (neuron-major, as field::weights()); for
///                          one-hot weights w is the field's connections (std::uint8_t*
///                          or std::uint16_t*, as field::connections<K>()), and the
///                          kernel returns false if some w_i did not stay one-hot.
/// It must compute exactly what update() computes; the steppers' tests compare both.
template <class M>
concept run_kernel_model = neuron_model<M> &&
    requires(const typename M::activation_type* x, typename M::activation_type* y,
             typename M::weight_type* w, std::uint8_t* k8, std::uint16_t* k16,
             const std::int64_t* d, const typename M::input_type* in, std::int64_t i) {
  { M::run_kernel_fits(int{}, i) } -> std::convertible_to<bool>;
  requires M::weight_layout != weight_encoding::dense || requires {
    M::update_run(x, y, w, d, int{}, in, in, i, i);
  };
  requires M::weight_layout != weight_encoding::adapted_slot || requires {
    { M::update_run(x, y, k8, d, int{}, in, in, i, i) } -> std::same_as<bool>;
    { M::update_run(x, y, k16, d, int{}, in, in, i, i) } -> std::same_as<bool>;
  };
};

} // namespace wenn
