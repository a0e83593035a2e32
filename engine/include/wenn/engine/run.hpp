#pragma once
// Running a field: run(field, context, options) with one of two steppers. Both call the
// model's update for one neuron with the activations of the cycle before (double
// buffering), so the field after each cycle does not depend on evaluation order or
// thread count:
//   sweep  evaluates every neuron in every cycle, in parallel: O(N x C), the literal
//          neural-network emulation of section 3.3 (detail/sweep_stepper.hpp);
//   event  evaluates only the neurons next to the last wavefront (the thesis's list
//          emulation, Figure 3.3): O(N) (detail/event_stepper.hpp).
// A run starts from the field's current state and goes until equilibrium (the first
// cycle in which no neuron turns active), a cycle budget, or cancellation.
#include "wenn/engine/detail/event_stepper.hpp"
#include "wenn/engine/detail/field_walk.hpp"
#include "wenn/engine/detail/sweep_stepper.hpp"
#include "wenn/engine/errors.hpp"
#include "wenn/engine/execution.hpp"
#include "wenn/engine/field.hpp"
#include "wenn/engine/recorder.hpp"

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string_view>
#include <vector>

namespace wenn {

enum class stepper_mode { sweep, event };

/// Which code evaluates the interior of the field in a sweep: the model's run kernel
/// when it has one and says it fits (automatic), or the scalar update everywhere.
/// Both must give the same field; the choice exists so tests can compare them.
enum class kernel_choice { automatic, scalar };

inline std::string_view to_string(stepper_mode m) {
  return m == stepper_mode::sweep ? "sweep" : "event";
}

/// The inverse of to_string; nothing for any other text.
inline std::optional<stepper_mode> parse_stepper_mode(std::string_view text) {
  if (text == "sweep") return stepper_mode::sweep;
  if (text == "event") return stepper_mode::event;
  return std::nullopt;
}

/// After every cycle that produced a wavefront.
struct cycle_report {
  index_t wavefronts = 0;     ///< wavefronts so far (the last one is wavefronts - 1)
  index_t wavefront_size = 0; ///< neurons in the last wavefront
  index_t active = 0;         ///< active neurons so far
};

struct run_options {
  stepper_mode mode = stepper_mode::sweep;
  /// Stop after this many cycles even if the field still changes; < 0: no budget.
  index_t max_cycles = -1;
  /// Receives every wavefront; may be null.
  wavefront_sink* sink = nullptr;
  /// Sweep only: see kernel_choice.
  kernel_choice kernel = kernel_choice::automatic;
  /// Called after each cycle that produced a wavefront; returning false cancels the run.
  std::function<bool(const cycle_report&)> on_cycle;
};

enum class run_status { equilibrium, cycle_budget, cancelled };

struct run_result {
  run_status status = run_status::equilibrium;
  index_t wavefronts = 0;     ///< C, the number of wavefronts
  index_t cycles_run = 0;     ///< cycles evaluated, the equilibrium cycle included
  index_t neuron_updates = 0; ///< model updates evaluated
  index_t active = 0;         ///< active neurons at the end
};

/// Runs the field f until a termination condition; see the file comment.
template <neuron_model M>
run_result run(field<M>& f, const execution_context& ctx, const run_options& opt);

// ---------------------------------------------------------------------------------------

namespace detail {

/// Active neurons of f in [lo, hi), counted in parallel blocks: a pass over x.
template <neuron_model M>
index_t active_in(const field<M>& f, const execution_context& ctx, index_t lo, index_t hi) {
  std::vector<index_t> counts(chunks_of(hi - lo), 0);
  const auto x = f.activation();
  for_each_chunk(ctx, hi - lo, [&](std::size_t b, index_t i0, index_t i1) {
    index_t c = 0;
    for (index_t i = lo + i0; i < lo + i1; ++i)
      c += M::is_active(x[static_cast<std::size_t>(i)]) ? 1 : 0;
    counts[b] = c;
  });
  index_t active = 0;
  for (const index_t c : counts) active += c;
  return active;
}

/// The cycles of one run on a stepper S (sweep or event): until equilibrium, the cycle
/// budget or cancellation, each wavefront to the sink and on_cycle.
template <class S>
run_result run_cycles(S& stepper, index_t active_before, const run_options& opt) {
  run_result r;
  r.active = active_before;
  r.status = run_status::equilibrium;
  while (true) {
    if (opt.max_cycles >= 0 && r.cycles_run >= opt.max_cycles) {
      r.status = run_status::cycle_budget;
      break;
    }
    const auto& wave = stepper.cycle();
    ++r.cycles_run;
    r.neuron_updates += stepper.updates_per_cycle();
    if (wave.empty()) break; // equilibrium: the first cycle with no new activation
    ++r.wavefronts;
    r.active += static_cast<index_t>(wave.size());
    if (opt.sink) opt.sink->on_wavefront(wave);
    if (opt.on_cycle &&
        !opt.on_cycle({r.wavefronts, static_cast<index_t>(wave.size()), r.active})) {
      r.status = run_status::cancelled;
      break;
    }
  }
  return r;
}

} // namespace detail

template <neuron_model M>
run_result run(field<M>& f, const execution_context& ctx, const run_options& opt) {
  if (f.grid_shape().rank() > detail::max_rank)
    throw input_error("fields of more than 16 dimensions are not supported");
  if (opt.mode == stepper_mode::sweep) {
    const index_t active = detail::active_in(f, ctx, 0, f.size());
    // Its lists hold 32-bit indices where they fit.
    auto sweep = [&]<class J>(J) {
      detail::sweep_stepper<M, J> s(f, ctx, opt.kernel == kernel_choice::automatic);
      return detail::run_cycles(s, active, opt);
    };
    if (f.size() <= static_cast<index_t>(std::numeric_limits<std::uint32_t>::max()))
      return sweep(std::uint32_t{});
    return sweep(index_t{});
  }
  if constexpr (wavefront_local_model<M>) {
    // The stepper's own first pass over the field counts the active neurons. Its lists
    // hold 32-bit indices where they fit.
    auto event = [&]<class J>(J) {
      detail::event_stepper<M, J> s(f, ctx);
      const run_result r = detail::run_cycles(s, s.active_at_start(), opt);
      s.finish();
      return r;
    };
    if (f.size() <= static_cast<index_t>(std::numeric_limits<std::uint32_t>::max()))
      return event(std::uint32_t{});
    return event(index_t{});
  } else {
    throw input_error("the event stepper needs a wavefront-local neuron model");
  }
}

} // namespace wenn
