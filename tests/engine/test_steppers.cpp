// Sweep and event steppers against each other and against an independent plain BFS
// (the NF1 of section 4.3), on random fields with fixed seeds.
#include "wenn/engine/run.hpp"
#include "wenn/sapf/setup.hpp"

#include "spreading_model.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <functional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

using namespace wenn;

namespace {

struct random_case {
  std::vector<index_t> dims;
  std::vector<bool> periodic;
  int k = 1;
  std::vector<std::uint8_t> occupancy;
  index_t goal = 0;
  std::string name;
};

random_case make_case(std::mt19937_64& rng, int rank, bool with_periodic, int k) {
  random_case c;
  std::uniform_int_distribution<int> ext(3, rank == 2 ? 40 : (rank == 3 ? 12 : 6));
  index_t n = 1;
  for (int a = 0; a < rank; ++a) {
    c.dims.push_back(ext(rng));
    n *= c.dims.back();
  }
  c.periodic.assign(static_cast<std::size_t>(rank), false);
  if (with_periodic) c.periodic[static_cast<std::size_t>(rank - 1)] = true;
  c.k = k;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double density = 0.45 * u(rng);
  c.occupancy.resize(static_cast<std::size_t>(n));
  for (auto& o : c.occupancy) o = u(rng) < density ? 1 : 0;
  c.goal = std::uniform_int_distribution<index_t>(0, n - 1)(rng);
  c.occupancy[static_cast<std::size_t>(c.goal)] = 0;
  std::ostringstream name; // (GCC 12 warns falsely on chains of string + literal)
  name << rank << "-D";
  for (auto d : c.dims) name << " " << d;
  name << (with_periodic ? " periodic" : "") << " K=" << k << " density=" << density;
  c.name = name.str();
  return c;
}

// A field of the given shape with each neuron an obstacle with probability wall, and the
// goal (kept free) at the given index.
random_case walled_case(std::mt19937_64& rng, std::vector<index_t> dims, std::vector<bool> periodic,
                        int k, double wall, index_t goal) {
  random_case c;
  c.dims = std::move(dims);
  c.periodic = std::move(periodic);
  c.k = k;
  index_t n = 1;
  for (auto d : c.dims) n *= d;
  c.occupancy.resize(static_cast<std::size_t>(n));
  std::bernoulli_distribution is_wall(wall);
  for (auto& o : c.occupancy) o = is_wall(rng) ? 1 : 0;
  c.goal = goal;
  c.occupancy[static_cast<std::size_t>(c.goal)] = 0;
  return c;
}

// A plain BFS with its own neighbour enumeration: distances from the goal over free
// cells, -1 where unreachable.
std::vector<index_t> bfs(const random_case& c) {
  const int d = static_cast<int>(c.dims.size());
  index_t n = 1;
  for (auto v : c.dims) n *= v;
  std::vector<std::vector<int>> offsets;
  std::vector<int> o(static_cast<std::size_t>(d), -1);
  for (index_t code = 0; code < static_cast<index_t>(std::pow(3, d)); ++code) {
    index_t t = code;
    int nz = 0;
    for (int a = 0; a < d; ++a) {
      o[static_cast<std::size_t>(a)] = static_cast<int>(t % 3) - 1;
      nz += o[static_cast<std::size_t>(a)] != 0;
      t /= 3;
    }
    if (nz >= 1 && nz <= c.k) offsets.push_back(o);
  }
  auto to_coords = [&](index_t i) {
    std::vector<index_t> x(static_cast<std::size_t>(d));
    for (int a = d - 1; a >= 0; --a) {
      x[static_cast<std::size_t>(a)] = i % c.dims[static_cast<std::size_t>(a)];
      i /= c.dims[static_cast<std::size_t>(a)];
    }
    return x;
  };
  std::vector<index_t> dist(static_cast<std::size_t>(n), -1);
  std::deque<index_t> q{c.goal};
  dist[static_cast<std::size_t>(c.goal)] = 0;
  while (!q.empty()) {
    const index_t i = q.front();
    q.pop_front();
    const auto x = to_coords(i);
    for (const auto& off : offsets) {
      index_t j = 0;
      bool ok = true;
      for (int a = 0; a < d; ++a) {
        const auto ua = static_cast<std::size_t>(a);
        index_t v = x[ua] + off[ua];
        if (v < 0 || v >= c.dims[ua]) {
          if (!c.periodic[ua]) {
            ok = false;
            break;
          }
          v = (v + c.dims[ua]) % c.dims[ua];
        }
        j = j * c.dims[ua] + v;
      }
      if (!ok || c.occupancy[static_cast<std::size_t>(j)] || dist[static_cast<std::size_t>(j)] >= 0)
        continue;
      dist[static_cast<std::size_t>(j)] = dist[static_cast<std::size_t>(i)] + 1;
      q.push_back(j);
    }
  }
  return dist;
}

struct outcome {
  std::vector<sapf::activation> x;
  std::vector<std::uint8_t> w; ///< the field's weight bytes: its connections
  std::vector<index_t> neurons, offsets;
  run_result result;
};

struct parallel_case {
  std::vector<index_t> dims;
  std::vector<bool> periodic;
  int k;
};

// The case's field before its run: obstacles inhibited, the goal excited (map_cspace).
sapf::sapf_field field_of(const random_case& c) {
  sapf::sapf_field f(shape(c.dims, c.periodic), c.k);
  sapf::map_cspace(f, c.occupancy, c.goal);
  return f;
}

// What a run left: the field's final state and its wavefronts.
outcome outcome_of(const sapf::sapf_field& f, const wavefront_log& log, run_result result) {
  outcome o;
  o.result = result;
  o.x.assign(f.activation().begin(), f.activation().end());
  o.w.assign(f.weight_bytes().begin(), f.weight_bytes().end());
  o.neurons.assign(log.neurons().begin(), log.neurons().end());
  o.offsets.assign(log.offsets().begin(), log.offsets().end());
  return o;
}

outcome simulate(const random_case& c, stepper_mode mode, int threads, index_t max_cycles = -1,
                 kernel_choice kernel = kernel_choice::automatic,
                 const std::function<void(sapf::sapf_field&)>& prepare = {}) {
  sapf::sapf_field f = field_of(c);
  if (prepare) prepare(f);
  const execution_context ctx(threads);
  wavefront_log log;
  run_options opt;
  opt.mode = mode;
  opt.sink = &log;
  opt.max_cycles = max_cycles;
  opt.kernel = kernel;
  return outcome_of(f, log, run(f, ctx, opt));
}

// The same run, bit for bit: activations, weights, and every wavefront in order.
void assert_same_run(const outcome& got, const outcome& want) {
  ASSERT_EQ(got.x, want.x);
  ASSERT_EQ(got.w, want.w);
  ASSERT_EQ(got.neurons, want.neurons);
  ASSERT_EQ(got.offsets, want.offsets);
  ASSERT_EQ(got.result.wavefronts, want.result.wavefronts);
}

void expect_equals_bfs(const random_case& c, const outcome& o) {
  const auto dist = bfs(c);
  index_t max_d = -1;
  for (std::size_t i = 0; i < dist.size(); ++i) {
    ASSERT_EQ(o.x[i], dist[i] < 0 ? 0 : dist[i] + 1) << "neuron " << i;
    max_d = std::max(max_d, dist[i]);
  }
  ASSERT_EQ(o.result.status, run_status::equilibrium);
  ASSERT_EQ(o.result.wavefronts, max_d + 1);
  ASSERT_EQ(o.offsets.size(), static_cast<std::size_t>(max_d + 2));
  // Each wavefront's neurons, ascending, from one pass over the distances.
  std::vector<std::vector<index_t>> at_distance(static_cast<std::size_t>(max_d + 1));
  for (std::size_t i = 0; i < dist.size(); ++i)
    if (dist[i] >= 0)
      at_distance[static_cast<std::size_t>(dist[i])].push_back(static_cast<index_t>(i));
  for (index_t k = 0; k <= max_d; ++k) {
    const std::vector<index_t>& want = at_distance[static_cast<std::size_t>(k)];
    const std::vector<index_t> got(o.neurons.begin() + o.offsets[static_cast<std::size_t>(k)],
                                   o.neurons.begin() + o.offsets[static_cast<std::size_t>(k) + 1]);
    ASSERT_EQ(got, want) << "wavefront " << k;
  }
}

// Every active neuron but the goal adapted exactly one connection: the highest-priority
// neighbour that was active when it learned, i.e. the first slot whose neighbour holds
// activation x_i - 1 (eq. 3.10, 3.12).
void expect_weights_follow_priority(const random_case& c, const outcome& o) {
  const shape s(c.dims, c.periodic);
  const neighbourhood h(s, c.k);
  const auto n = static_cast<std::size_t>(h.size());
  std::vector<index_t> xc(c.dims.size());
  for (index_t i = 0; i < s.size(); ++i) {
    const auto ui = static_cast<std::size_t>(i);
    s.coords(i, xc);
    int want = -1;
    if (o.x[ui] > 1) {
      for (int slot = 0; slot < h.size(); ++slot) {
        const index_t j = h.neighbour(s, xc, slot);
        if (j >= 0 && o.x[static_cast<std::size_t>(j)] == o.x[ui] - 1) {
          want = slot;
          break;
        }
      }
    }
    // One connection a neuron (one byte for n < 256): 0 for none, k for slot k - 1.
    ASSERT_LT(n, 256u);
    ASSERT_EQ(o.w[ui], want + 1) << "neuron " << i;
  }
}

void check_family(int rank, bool periodic, std::uint64_t seed, int cases) {
  std::mt19937_64 rng(seed);
  for (int t = 0; t < cases; ++t) {
    for (int k = 1; k <= rank; ++k) {
      const random_case c = make_case(rng, rank, periodic, k);
      SCOPED_TRACE(c.name);
      // The reference: the scalar update everywhere, one thread.
      const outcome ref = simulate(c, stepper_mode::sweep, 1, -1, kernel_choice::scalar);
      expect_equals_bfs(c, ref);
      expect_weights_follow_priority(c, ref);
      for (const auto mode : {stepper_mode::sweep, stepper_mode::event})
        for (const int threads : {1, 2}) {
          SCOPED_TRACE(std::string(to_string(mode)) + " threads=" + std::to_string(threads));
          const outcome o = simulate(c, mode, threads);
          ASSERT_NO_FATAL_FAILURE(assert_same_run(o, ref));
        }
    }
  }
}

} // namespace

TEST(steppers, sweep_equals_event_equals_bfs_2d) {
  check_family(2, false, 20261213, 25);
}
TEST(steppers, sweep_equals_event_equals_bfs_2d_periodic) {
  check_family(2, true, 7, 25);
}
TEST(steppers, sweep_equals_event_equals_bfs_3d) {
  check_family(3, false, 11, 10);
}
TEST(steppers, sweep_equals_event_equals_bfs_3d_periodic_theta) {
  check_family(3, true, 13, 10);
}
TEST(steppers, sweep_equals_event_equals_bfs_4d) {
  check_family(4, true, 17, 3);
}

// A field big enough that the sweep splits into many blocks and the event stepper
// evaluates large candidate lists in parallel.
TEST(steppers, large_field_parallel_paths_agree) {
  std::mt19937_64 rng(99);
  const random_case c = walled_case(rng, {300, 257}, {false, true}, 2, 0.2, 150 * 257 + 3);
  const outcome ref = simulate(c, stepper_mode::sweep, 1);
  expect_equals_bfs(c, ref);
  for (const auto mode : {stepper_mode::sweep, stepper_mode::event})
    for (const int threads : {1, 2}) {
      const outcome o = simulate(c, mode, threads);
      ASSERT_NO_FATAL_FAILURE(assert_same_run(o, ref));
    }
}

// The event stepper's parallel search with serial seams, on 2 and 3 threads against 1
// and the BFS: the longest wavefront must reach `longest` neurons.
static void check_parallel_search(std::mt19937_64& rng, const std::vector<parallel_case>& cases,
                                  std::size_t longest_at_least) {
  for (const auto& sc : cases) {
    index_t n = 1;
    for (auto d : sc.dims) n *= d;
    // The goal near the middle: the longest wavefronts.
    const random_case c =
        walled_case(rng, sc.dims, sc.periodic, sc.k, 0.1, n / 2 + sc.dims.back() / 3);
    SCOPED_TRACE(::testing::Message() << c.dims.size() << "-D K=" << c.k << " first axis "
                                      << (sc.periodic[0] ? "periodic" : "bounded"));
    const outcome ref = simulate(c, stepper_mode::event, 1);
    expect_equals_bfs(c, ref);
    std::size_t longest = 0;
    for (std::size_t q = 0; q + 1 < ref.offsets.size(); ++q)
      longest = std::max<std::size_t>(
          longest, static_cast<std::size_t>(ref.offsets[q + 1] - ref.offsets[q]));
    ASSERT_GE(longest, longest_at_least) << "the case does not reach the parallel search";
    for (const int threads : {2, 3}) {
      const outcome o = simulate(c, stepper_mode::event, threads);
      ASSERT_NO_FATAL_FAILURE(assert_same_run(o, ref));
      ASSERT_EQ(o.result.neuron_updates, ref.result.neuron_updates);
    }
  }
}

// Wavefronts long enough (>= 2048 neurons) that the event stepper searches them in
// parallel blocks with serial seams: 2 and 3 threads against 1 and the BFS, in 2-D
// (K = 1, 2; with and without a periodic axis) and 3-D with a periodic theta.
TEST(steppers, event_parallel_search_equals_serial_and_bfs) {
  std::mt19937_64 rng(2024);
  check_parallel_search(rng,
                        {{{1600, 1500}, {false, false}, 1},
                         {{1000, 1100}, {false, false}, 2},
                         {{1500, 1501}, {true, false}, 1},
                         {{150, 160, 18}, {false, false, true}, 1},
                         {{80, 90, 18}, {false, false, true}, 2}},
                        2048);
}

// The same on fields a tenth the size, whose longest wavefronts still split into three
// blocks on three threads (>= 1152 neurons: 384 a block): what the ThreadSanitizer stage
// runs (.ci/tsan), where the large ones would take minutes.
TEST(steppers, event_parallel_search_on_small_fields) {
  std::mt19937_64 rng(2025);
  check_parallel_search(rng,
                        {{{800, 780}, {false, false}, 1},
                         {{460, 480}, {false, false}, 2},
                         {{760, 761}, {true, false}, 1},
                         {{80, 84, 18}, {false, false, true}, 1}},
                        1152);
}

// The event stepper with 64-bit indices in its lists, as run() takes it for fields of 2^32
// neurons and more, against run()'s 32-bit lists and the BFS: the same run, bit for bit,
// on one thread and on parallel blocks with seams (2-D, 3-D with a periodic theta).
TEST(steppers, event_with_wide_list_indices_equals_narrow_and_bfs) {
  std::mt19937_64 rng(2026);
  const std::vector<parallel_case> cases = {{{800, 780}, {false, false}, 1},
                                            {{460, 480}, {true, false}, 2},
                                            {{60, 64, 18}, {false, false, true}, 2}};
  for (const auto& sc : cases) {
    index_t n = 1;
    for (auto d : sc.dims) n *= d;
    const random_case c =
        walled_case(rng, sc.dims, sc.periodic, sc.k, 0.1, n / 2 + sc.dims.back() / 3);
    SCOPED_TRACE(c.name);
    const outcome ref = simulate(c, stepper_mode::event, 1);
    expect_equals_bfs(c, ref);
    for (const int threads : {1, 3}) {
      sapf::sapf_field f = field_of(c);
      const execution_context ctx(threads);
      wavefront_log log;
      run_options opt;
      opt.sink = &log;
      detail::event_stepper<sapf::model, index_t> s(f, ctx);
      const run_result r = detail::run_cycles(s, s.active_at_start(), opt);
      s.finish();
      ASSERT_NO_FATAL_FAILURE(assert_same_run(outcome_of(f, log, r), ref));
    }
  }
}

// Long rows: the run kernel's chunks (256 neurons) and tails, rows shorter than a chunk,
// periodic last and outer axes, against the scalar update and the BFS.
TEST(steppers, run_kernel_equals_scalar_update_on_long_rows) {
  std::mt19937_64 rng(31);
  const std::vector<std::vector<index_t>> shapes = {
      {5, 700}, {3, 257}, {9, 513}, {4, 3, 600}, {6, 5, 300}};
  for (const auto& dims : shapes)
    for (int k = 1; k <= static_cast<int>(dims.size()); ++k)
      for (const bool periodic : {false, true}) {
        random_case c;
        c.dims = dims;
        c.periodic.assign(dims.size(), false);
        if (periodic) c.periodic.front() = c.periodic.back() = true;
        c.k = k;
        index_t n = 1;
        for (auto d : dims) n *= d;
        c.occupancy.resize(static_cast<std::size_t>(n));
        std::bernoulli_distribution wall(0.15);
        for (auto& o : c.occupancy) o = wall(rng) ? 1 : 0;
        c.goal = std::uniform_int_distribution<index_t>(0, n - 1)(rng);
        c.occupancy[static_cast<std::size_t>(c.goal)] = 0;
        SCOPED_TRACE(::testing::Message() << "dims " << dims.size() << "-D last " << dims.back()
                                          << " K=" << k << (periodic ? " periodic" : ""));
        const outcome scalar = simulate(c, stepper_mode::sweep, 1, -1, kernel_choice::scalar);
        expect_equals_bfs(c, scalar);
        for (const int threads : {1, 2}) {
          const outcome kern = simulate(c, stepper_mode::sweep, threads);
          ASSERT_NO_FATAL_FAILURE(assert_same_run(kern, scalar));
        }
      }
}

TEST(steppers, cycle_budget_stops_early_with_the_same_prefix) {
  std::mt19937_64 rng(5);
  const random_case c = make_case(rng, 2, false, 1);
  const outcome full = simulate(c, stepper_mode::sweep, 2);
  ASSERT_GT(full.result.wavefronts, 3);
  for (const auto mode : {stepper_mode::sweep, stepper_mode::event}) {
    const outcome part = simulate(c, mode, 2, 3);
    EXPECT_EQ(part.result.status, run_status::cycle_budget);
    EXPECT_EQ(part.result.wavefronts, 3);
    ASSERT_EQ(part.offsets.size(), 4u);
    EXPECT_TRUE(std::equal(part.offsets.begin(), part.offsets.end(), full.offsets.begin()));
    for (std::size_t i = 0; i < part.x.size(); ++i)
      EXPECT_EQ(part.x[i], full.x[i] <= 3 ? full.x[i] : 0);
  }
}

TEST(steppers, goal_walled_in_gives_one_wavefront) {
  random_case c;
  c.dims = {5, 5};
  c.periodic = {false, false};
  c.k = 2;
  c.occupancy.assign(25, 1);
  c.goal = 12;
  c.occupancy[12] = 0;
  for (const auto mode : {stepper_mode::sweep, stepper_mode::event}) {
    const outcome o = simulate(c, mode, 1);
    EXPECT_EQ(o.result.wavefronts, 1);
    EXPECT_EQ(o.result.cycles_run, 2); // the goal's cycle, then equilibrium
    EXPECT_EQ(o.x[12], 1);
  }
}

TEST(steppers, cancelled_run_reports_cancelled) {
  std::mt19937_64 rng(3);
  const random_case c = make_case(rng, 2, false, 1);
  sapf::sapf_field f = field_of(c);
  const execution_context ctx(1);
  run_options opt;
  opt.on_cycle = [](const cycle_report& r) { return r.wavefronts < 2; };
  const auto r = run(f, ctx, opt);
  EXPECT_EQ(r.status, run_status::cancelled);
  EXPECT_EQ(r.wavefronts, 2);
}

// A one-hot field holds one connection a neuron, 1 byte wide while n + 1 <= 256 and 2
// beyond: random connections read back as set, through connection, adapted_slot,
// adapted_connections and the raw bytes, for neighbourhoods of 4 to 728 slots.
TEST(steppers, one_hot_field_holds_each_connection) {
  std::mt19937_64 rng(77);
  const std::vector<std::pair<std::vector<index_t>, int>> cases = {{{40, 37}, 1},
                                                                   {{9, 10, 11}, 3},
                                                                   {{4, 5, 4, 3}, 4},
                                                                   {{3, 4, 3, 3, 3}, 5},
                                                                   {{3, 3, 3, 3, 3, 3}, 6}};
  for (const auto& [dims, k] : cases) {
    sapf::sapf_field f(shape(dims), k);
    const int n = f.connectivity();
    ASSERT_EQ(f.connection_width(), n + 1 <= 256 ? 1 : 2) << "n " << n;
    ASSERT_EQ(f.weight_bytes().size(),
              static_cast<std::size_t>(f.size()) * static_cast<std::size_t>(f.connection_width()));
    std::uniform_int_distribution<int> pick(0, n);
    std::vector<std::uint16_t> want(static_cast<std::size_t>(f.size()));
    for (index_t i = 0; i < f.size(); ++i) {
      want[static_cast<std::size_t>(i)] = static_cast<std::uint16_t>(pick(rng));
      f.set_connection(i, want[static_cast<std::size_t>(i)]);
    }
    for (index_t i = 0; i < f.size(); ++i) {
      ASSERT_EQ(f.connection(i), want[static_cast<std::size_t>(i)]) << "n " << n;
      ASSERT_EQ(f.adapted_slot(i), want[static_cast<std::size_t>(i)] - 1) << "n " << n;
    }
    EXPECT_EQ(adapted_connections(f), want) << "n " << n;
    if (f.connection_width() == 1) {
      const auto c = f.connections<std::uint8_t>();
      EXPECT_TRUE(std::equal(c.begin(), c.end(), want.begin())) << "n " << n;
      EXPECT_THROW((void)f.connections<std::uint16_t>(), logic_error);
    } else {
      const auto c = f.connections<std::uint16_t>();
      EXPECT_TRUE(std::equal(c.begin(), c.end(), want.begin())) << "n " << n;
      EXPECT_THROW((void)f.connections<std::uint8_t>(), logic_error);
    }
    f.reset_state();
    EXPECT_TRUE(std::all_of(f.weight_bytes().begin(), f.weight_bytes().end(),
                            [](std::uint8_t v) { return v == 0; }));
  }
}

namespace {

// SAPF's learning but for one thing: every active neighbour's weight becomes 1, not only
// the first one's. It declares one-hot weights all the same, which every neuron next to
// two active ones breaks.
struct two_hot_model {
  using activation_type = std::int32_t;
  using weight_type = std::uint8_t;
  using input_type = std::uint8_t;
  static constexpr bool wavefront_local = true;
  static constexpr bool turns_active_at_once = true;
  static constexpr weight_encoding weight_layout = weight_encoding::adapted_slot;
  static constexpr bool is_active(std::int32_t x) { return x > 0; }
  static constexpr bool frozen(std::int32_t x, std::uint8_t alpha) { return x + alpha > 0; }
  static std::int32_t update(std::int32_t x, std::uint8_t* w, std::span<const std::int32_t> X,
                             std::uint8_t alpha, std::uint8_t beta) {
    if (frozen(x, alpha)) return x;
    std::int32_t best = 0;
    for (std::size_t s = 0; s < X.size(); ++s)
      if (X[s] > 0) {
        w[s] = 1;
        best = std::max(best, X[s] + 1);
      }
    return x + beta + best;
  }
};

} // namespace

// A model that declares one-hot weights and breaks the promise is refused, by the scalar
// update and by both steppers, with a logic_error (our bug, not the user's input): the
// field could not hold its weights.
TEST(steppers, a_model_that_breaks_one_hot_is_refused) {
  for (const auto mode : {stepper_mode::sweep, stepper_mode::event}) {
    field<two_hot_model> f(shape({12, 12}), 2);
    f.excitatory()[static_cast<std::size_t>(5 * 12 + 5)] = 1;
    const execution_context ctx(1);
    run_options opt;
    opt.mode = mode;
    EXPECT_THROW(run(f, ctx, opt), logic_error)
        << (mode == stepper_mode::sweep ? "sweep" : "event");
  }
  // One neighbour active: one weight, which a connection holds.
  field<two_hot_model> g(shape({3, 3}), 1);
  std::array<std::int32_t, 4> X{0, 3, 0, 0};
  EXPECT_EQ(update_neuron(g, 4, 0, std::span<const std::int32_t>(X), 0, 0), 4);
  EXPECT_EQ(g.connection(4), 2);
  std::array<std::int32_t, 4> Y{2, 3, 0, 0};
  EXPECT_THROW(update_neuron(g, 1, 0, std::span<const std::int32_t>(Y), 0, 0), logic_error);
}

// Inputs other than 0 and 1: obstacles and some free neurons inhibited by 1 .. 255, the
// goal and two more neurons excited by 1 .. 200. The event stepper reads an input only
// where its one-byte cell says it is non-zero; the sweep reads every input. Both must
// give the same run, bit for bit, in 2-D and 3-D at every K (n up to 26, where most
// adapted slots are past what a weight code holds).
TEST(steppers, event_equals_sweep_with_non_unit_inputs) {
  std::mt19937_64 rng(4242);
  for (const int rank : {2, 3})
    for (int t = 0; t < 6; ++t)
      for (int k = 1; k <= rank; ++k) {
        const random_case c = make_case(rng, rank, t % 2 == 1, k);
        SCOPED_TRACE(c.name);
        const std::uint64_t seed = rng();
        auto prepare = [&](sapf::sapf_field& f) {
          std::mt19937_64 r(seed);
          auto alpha = f.inhibitory();
          auto beta = f.excitatory();
          for (std::size_t i = 0; i < alpha.size(); ++i)
            if (alpha[i] != 0 || r() % 20 == 0) alpha[i] = static_cast<sapf::input>(1 + r() % 255);
          alpha[static_cast<std::size_t>(c.goal)] = 0;
          beta[static_cast<std::size_t>(c.goal)] = static_cast<sapf::input>(1 + r() % 200);
          for (int e = 0; e < 2; ++e) {
            const std::size_t i = r() % beta.size();
            if (alpha[i] == 0) beta[i] = static_cast<sapf::input>(1 + r() % 200);
          }
        };
        const outcome ref = simulate(c, stepper_mode::sweep, 1, -1, kernel_choice::scalar, prepare);
        for (const int threads : {1, 2}) {
          const outcome o =
              simulate(c, stepper_mode::event, threads, -1, kernel_choice::automatic, prepare);
          ASSERT_NO_FATAL_FAILURE(assert_same_run(o, ref));
        }
      }
}

// A run stopped by its cycle budget and then run again to equilibrium on the same field
// ends as one uninterrupted run, and the two runs' wavefronts are its wavefronts. The
// second run starts where the first stopped: with neurons active, and the neighbours
// of the last wavefront still to evaluate.
TEST(steppers, resumed_run_equals_one_run) {
  std::mt19937_64 rng(808);
  for (const int rank : {2, 3})
    for (int t = 0; t < 8; ++t) {
      const random_case c = make_case(rng, rank, t % 2 == 1, 1 + t % rank);
      SCOPED_TRACE(c.name);
      const outcome whole = simulate(c, stepper_mode::sweep, 1);
      const index_t budget = 1 + static_cast<index_t>(rng() % 6);
      for (const auto mode : {stepper_mode::sweep, stepper_mode::event})
        for (const int threads : {1, 2}) {
          SCOPED_TRACE(std::string(to_string(mode)) + " threads=" + std::to_string(threads) +
                       " budget=" + std::to_string(budget));
          sapf::sapf_field f = field_of(c);
          const execution_context ctx(threads);
          wavefront_log first, second;
          run_options opt;
          opt.mode = mode;
          opt.sink = &first;
          opt.max_cycles = budget;
          const run_result r1 = run(f, ctx, opt);
          opt.sink = &second;
          opt.max_cycles = -1;
          const run_result r2 = run(f, ctx, opt);
          EXPECT_EQ(r2.status, run_status::equilibrium);
          EXPECT_EQ(r1.wavefronts + r2.wavefronts, whole.result.wavefronts);
          EXPECT_EQ(r2.active, whole.result.active);
          ASSERT_TRUE(std::equal(f.activation().begin(), f.activation().end(), whole.x.begin()));
          ASSERT_TRUE(
              std::equal(f.weight_bytes().begin(), f.weight_bytes().end(), whole.w.begin()));
          std::vector<index_t> neurons(first.neurons().begin(), first.neurons().end());
          neurons.insert(neurons.end(), second.neurons().begin(), second.neurons().end());
          ASSERT_EQ(neurons, whole.neurons);
        }
    }
}

using test::spreading_model;

// The event stepper equals the sweep on spreading_model from random weights: on small
// random fields, and on one whose wavefronts are long enough for the parallel search.
TEST(steppers, event_equals_sweep_for_a_model_with_many_weights) {
  std::mt19937_64 rng(31337);
  auto one = [&](const random_case& c, std::initializer_list<int> threads,
                 std::size_t longest_at_least) {
    SCOPED_TRACE(c.name);
    const std::uint64_t seed = rng();
    auto go = [&](stepper_mode mode, int th, std::vector<std::int32_t>& x,
                  std::vector<std::uint8_t>& w, std::vector<index_t>& wave, std::size_t& longest) {
      field<spreading_model> f(shape(c.dims, c.periodic), c.k);
      std::mt19937_64 r(seed);
      auto alpha = f.inhibitory();
      for (std::size_t i = 0; i < alpha.size(); ++i)
        alpha[i] = static_cast<std::uint8_t>(c.occupancy[i] ? 200 + r() % 56
                                                            : (r() % 3 == 0 ? r() % 200 : 0));
      f.excitatory()[static_cast<std::size_t>(c.goal)] = static_cast<std::uint8_t>(1 + r() % 9);
      for (auto& v : f.weights()) v = r() % 4 == 0 ? static_cast<std::uint8_t>(1 + r() % 3) : 0;
      const execution_context ctx(th);
      wavefront_log log;
      run_options opt;
      opt.mode = mode;
      opt.sink = &log;
      const run_result res = run(f, ctx, opt);
      EXPECT_EQ(res.status, run_status::equilibrium);
      x.assign(f.activation().begin(), f.activation().end());
      w.assign(f.weights().begin(), f.weights().end());
      wave.assign(log.neurons().begin(), log.neurons().end());
      const auto off = log.offsets();
      longest = 0;
      for (std::size_t q = 0; q + 1 < off.size(); ++q)
        longest = std::max(longest, static_cast<std::size_t>(off[q + 1] - off[q]));
    };
    std::vector<std::int32_t> rx, x;
    std::vector<std::uint8_t> rw, w;
    std::vector<index_t> rwave, wave;
    std::size_t longest = 0;
    go(stepper_mode::sweep, 1, rx, rw, rwave, longest);
    ASSERT_GT(rwave.size(), 1u);
    ASSERT_GE(longest, longest_at_least) << "the case does not reach the parallel search";
    for (const int th : threads) {
      go(stepper_mode::event, th, x, w, wave, longest);
      ASSERT_EQ(x, rx) << "threads " << th;
      ASSERT_EQ(w, rw) << "threads " << th;
      ASSERT_EQ(wave, rwave) << "threads " << th;
    }
  };
  for (const int rank : {2, 3})
    for (int t = 0; t < 6; ++t) one(make_case(rng, rank, t % 2 == 1, 1 + t % rank), {1, 2}, 0);
  random_case big = walled_case(rng, {700, 650}, {false, false}, 2, 0.1, 350 * 650 + 300);
  big.name = "2-D 700 650 K=2";
  one(big, {1, 2, 3}, 2048);
}

// The sweep counts the updates it makes (the run kernel's rows and the scalar path's
// neurons): every neuron in every cycle, for either kernel and any thread count. The
// event stepper evaluates every neuron that turns active at least once, and fewer in
// all than the sweep.
TEST(steppers, sweep_counts_every_neuron_in_every_cycle) {
  std::mt19937_64 rng(17);
  for (const int rank : {2, 3}) {
    const random_case c = make_case(rng, rank, rank == 3, 1);
    SCOPED_TRACE(c.name);
    index_t n = 1;
    for (const auto d : c.dims) n *= d;
    for (const auto kernel : {kernel_choice::automatic, kernel_choice::scalar})
      for (const int threads : {1, 2}) {
        const outcome o = simulate(c, stepper_mode::sweep, threads, -1, kernel);
        EXPECT_EQ(o.result.neuron_updates, o.result.cycles_run * n) << "threads " << threads;
      }
    const outcome e = simulate(c, stepper_mode::event, 2);
    EXPECT_GE(e.result.neuron_updates, e.result.active);
    EXPECT_LT(e.result.neuron_updates, e.result.cycles_run * n);
  }
}

// A sink that throws mid-run: run() passes the exception on, and the event stepper's
// destructor has written the weights its cells held into the field, so the field is the
// state after the cycles that ran, as if a cycle budget had stopped the run there.
TEST(steppers, event_field_is_complete_when_a_sink_throws) {
  std::mt19937_64 rng(11);
  const random_case c = walled_case(rng, {60, 50}, {false, false}, 1, 0.2, 25 * 50 + 25);
  struct throwing_sink : wavefront_sink {
    int seen = 0;
    void on_wavefront(std::span<const index_t>) override {
      if (++seen == 4) throw std::runtime_error("disk full");
    }
  };
  const outcome full = simulate(c, stepper_mode::sweep, 1);
  ASSERT_GT(full.result.wavefronts, 5);
  const outcome want = simulate(c, stepper_mode::sweep, 1, 4); // the cycles that ran
  ASSERT_GT(std::count(want.w.begin(), want.w.end(), 1), 0) << "no weight to lose";
  for (const int threads : {1, 2}) {
    sapf::sapf_field f = field_of(c);
    const execution_context ctx(threads);
    throwing_sink sink;
    run_options opt;
    opt.mode = stepper_mode::event;
    opt.sink = &sink;
    EXPECT_THROW(run(f, ctx, opt), std::runtime_error);
    EXPECT_EQ(std::vector<sapf::activation>(f.activation().begin(), f.activation().end()), want.x);
    EXPECT_EQ(std::vector<std::uint8_t>(f.weight_bytes().begin(), f.weight_bytes().end()), want.w);
  }
}

namespace {

// A neuron model but for one property: its excited neuron counts up for `ramp` cycles
// before it is active, so cycles pass in which no neuron turns active and yet one
// changes. run()'s equilibrium test, the event stepper's first-cycle-only evaluation of
// excited neurons and replay would all be wrong for it; it says so, and the concept
// refuses it.
struct ramping_model {
  using activation_type = std::int32_t;
  using weight_type = std::uint8_t;
  using input_type = std::uint8_t;
  static constexpr std::int32_t ramp = 3;
  static constexpr bool wavefront_local = true;
  static constexpr bool turns_active_at_once = false;
  static constexpr weight_encoding weight_layout = weight_encoding::dense;
  static constexpr bool is_active(std::int32_t x) { return x >= ramp; }
  static constexpr bool frozen(std::int32_t x, std::uint8_t alpha) { return x >= ramp || alpha; }
  static std::int32_t update(std::int32_t x, std::uint8_t*, std::span<const std::int32_t> X,
                             std::uint8_t alpha, std::uint8_t beta) {
    if (frozen(x, alpha)) return x;
    if (beta) return x + 1;
    for (const auto v : X)
      if (is_active(v)) return ramp;
    return x;
  }
};

// The same model, declaring what it is not.
struct ramping_model_claiming_at_once : ramping_model {
  static constexpr bool turns_active_at_once = true;
};

} // namespace

// The contract is checked where the engine is used: neither field nor run() accepts a
// model that does not turn neurons active at once (a compile-time error naming the
// concept), and its twin that claims to is accepted, so the refusal is the flag's, not
// the model's shape.
TEST(steppers, a_model_that_ramps_up_is_refused) {
  static_assert(!neuron_model<ramping_model>);
  static_assert(!wavefront_local_model<ramping_model>);
  static_assert(neuron_model<ramping_model_claiming_at_once>);
  static_assert(wavefront_local_model<ramping_model_claiming_at_once>);
  static_assert(neuron_model<sapf::model> && wavefront_local_model<spreading_model>);
}
