// Runs the leaky model (leaky_model.hpp) on a small map with both of the engine's
// steppers, checks that they give the same field, and writes both to a run file:
//
//   own_model OUT.h5
//
// The run file holds /fields/sweep and /fields/event (docs/RUN_FILE.md: the model's
// float32 activations and dense float32 weights) and /leaky_model, the model's leak and
// threshold. Exit 0 when the steppers agree, 1 when they do not, 2 on bad arguments.
#include "leaky_model.hpp"

#include "wenn/engine/execution.hpp"
#include "wenn/engine/field.hpp"
#include "wenn/engine/recorder.hpp"
#include "wenn/engine/run.hpp"
#include "wenn/runfile/run_file.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <random>
#include <string>
#include <vector>

// A run file holds its fields as the field holds them (wenn/runfile/storage.hpp): float
// activations and dense float weights are numbers it stores as they are.
static_assert(wenn::recordable_model<own::leaky_model>);

namespace {

using own::leaky_model;
using leaky_field = wenn::field<leaky_model>;

constexpr std::int64_t width = 96;
constexpr std::int64_t height = 64;
constexpr int threads = 2;

struct source {
  std::int64_t x, y;
  std::uint8_t strength; // the excitatory input, and the source's activation
};
// The weaker source's wave dies out before it reaches the stronger one's.
constexpr source sources[] = {{8, 8, 1}, {88, 56, 3}};

// dims = {width, height}: cell (x, y) is neuron x * height + y, as a map's field.
std::int64_t cell(std::int64_t x, std::int64_t y) {
  return x * height + y;
}

// A wall across the middle with a gap at the bottom, and a tenth of the other cells
// blocked at random (a fixed seed, so every run is the same).
std::vector<std::uint8_t> make_occupancy() {
  std::vector<std::uint8_t> occ(static_cast<std::size_t>(width * height), 0);
  std::mt19937 r(29);
  for (auto& o : occ) o = r() % 10 == 0 ? 1 : 0;
  for (std::int64_t y = 0; y < height - 12; ++y) occ[static_cast<std::size_t>(cell(48, y))] = 1;
  for (const source& s : sources) occ[static_cast<std::size_t>(cell(s.x, s.y))] = 0;
  return occ;
}

// A resting field with the obstacles inhibited and the sources excited.
leaky_field make_field(const std::vector<std::uint8_t>& occ) {
  leaky_field f(wenn::shape({width, height}), 1); // K = 1: 4 neighbours
  auto alpha = f.inhibitory();
  for (std::size_t i = 0; i < occ.size(); ++i) alpha[i] = occ[i];
  for (const source& s : sources)
    f.excitatory()[static_cast<std::size_t>(cell(s.x, s.y))] = s.strength;
  return f;
}

struct stepper_run {
  leaky_field field;
  wenn::wavefront_log log;
  wenn::run_result result;
};

stepper_run run_with(wenn::stepper_mode mode, const std::vector<std::uint8_t>& occ,
                     const wenn::execution_context& ctx) {
  stepper_run r{make_field(occ), {}, {}};
  wenn::run_options opt;
  opt.mode = mode;
  opt.sink = &r.log;
  r.result = wenn::run(r.field, ctx, opt);
  return r;
}

template <class T>
bool same_bits(std::span<const T> a, std::span<const T> b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size_bytes()) == 0;
}

// The first way the two runs differ, or an empty string.
std::string difference(const stepper_run& a, const stepper_run& b) {
  if (a.result.wavefronts != b.result.wavefronts) return "the number of wavefronts";
  if (!same_bits(a.log.offsets(), b.log.offsets())) return "the wavefront sizes";
  if (!same_bits(a.log.neurons(), b.log.neurons())) return "the wavefronts' neurons";
  if (!same_bits(a.field.activation(), b.field.activation())) return "the activations";
  if (!same_bits(a.field.weights(), b.field.weights())) return "the weights";
  return {};
}

void add_field(wenn::run_file_writer& w, const char* name, const stepper_run& r,
               const std::vector<std::uint8_t>& occ, int used_threads) {
  const auto& g = r.field.grid_shape();
  // The goal attribute holds one neuron: the strongest source.
  const source& goal = sources[1];
  wenn::field_meta meta = wenn::make_field_meta(g, 1, name, used_threads, cell(goal.x, goal.y),
                                                wenn::grid_axes(g.rank()));
  meta.encoding = wenn::encoding_of(r.field); // float32 activations, dense float32 weights
  auto& fw = w.begin_field(name, meta, occ);
  for (wenn::index_t k = 0; k < r.log.size(); ++k) fw.on_wavefront(r.log.wavefront(k));
  wenn::finish_field(fw, r.field);
}

} // namespace

int main(int argc, char** argv) {
  if (argc != 2 || argv[1][0] == '-') {
    std::fprintf(stderr, "usage: own_model OUT.h5\n");
    return 2;
  }
  const std::string out = argv[1];
  try {
    const auto occ = make_occupancy();
    const wenn::execution_context ctx(threads);
    const stepper_run sweep = run_with(wenn::stepper_mode::sweep, occ, ctx);
    const stepper_run event = run_with(wenn::stepper_mode::event, occ, ctx);
    const auto active = std::count_if(sweep.field.activation().begin(),
                                      sweep.field.activation().end(), leaky_model::is_active);
    std::printf("leaky model on %lld x %lld: %lld wavefronts, %lld of %lld neurons active\n",
                static_cast<long long>(width), static_cast<long long>(height),
                static_cast<long long>(sweep.result.wavefronts), static_cast<long long>(active),
                static_cast<long long>(width * height));
    std::printf("  sweep %lld neuron updates, event %lld\n",
                static_cast<long long>(sweep.result.neuron_updates),
                static_cast<long long>(event.result.neuron_updates));
    if (const std::string d = difference(sweep, event); !d.empty()) {
      std::fprintf(stderr, "own_model: the sweep and event steppers differ in %s\n", d.c_str());
      return 1;
    }
    std::printf("  sweep and event agree bit for bit\n");

    wenn::run_file_writer w(out, "own_model " + out);
    add_field(w, "sweep", sweep, occ, ctx.threads());
    add_field(w, "event", event, occ, ctx.threads());
    const double parameters[] = {leaky_model::leak, leaky_model::threshold};
    w.write_array("leaky_model", parameters, {2}, {{"values", "leak, threshold"}});
    w.commit();
    std::printf("  run file %s (fields sweep and event)\n", out.c_str());
  } catch (const wenn::input_error& e) {
    std::fprintf(stderr, "own_model: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "own_model: %s\n", e.what());
    return 1;
  }
  return 0;
}
