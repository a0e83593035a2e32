// Replay: the state rebuilt from a run file alone equals the simulated one, at the
// equilibrium and at every cycle K in between (a run with a budget of K cycles), for
// both steppers; the slice reads return what the whole arrays hold; and replay at K
// does not touch the log past K.
#include "wenn/engine/run.hpp"
#include "wenn/runfile/replay.hpp"
#include "wenn/runfile/run_file.hpp"
#include "wenn/sapf/setup.hpp"

#include "../engine/spreading_model.hpp"
#include "../test_temp_dir.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <random>

using namespace wenn;
namespace fs = std::filesystem;
using wenn::test::temp_dir;

namespace {

// One random case: a field over random obstacles and where its run file went.
struct run_case {
  shape geometry;
  int order;
  stepper_mode mode;
  std::vector<std::uint8_t> occupancy;
  index_t goal;
  fs::path file;
};

run_case make_case(const fs::path& dir, shape s, int order, stepper_mode mode, unsigned seed) {
  std::mt19937 rng(seed);
  run_case c{std::move(s), order, mode, {}, 0, {}};
  c.occupancy.resize(static_cast<std::size_t>(c.geometry.size()));
  for (auto& o : c.occupancy) o = std::bernoulli_distribution(0.3)(rng);
  c.goal = std::uniform_int_distribution<index_t>(0, c.geometry.size() - 1)(rng);
  c.occupancy[static_cast<std::size_t>(c.goal)] = 0;
  c.file = dir / ("run_" + std::to_string(seed) + "_" + std::string(to_string(mode)) + ".h5");
  return c;
}

sapf::sapf_field simulate(const run_case& c, index_t max_cycles, wavefront_sink* sink) {
  sapf::sapf_field f(c.geometry, c.order);
  sapf::map_cspace(f, c.occupancy, c.goal);
  const execution_context ctx(2);
  run_options opt;
  opt.mode = c.mode;
  opt.max_cycles = max_cycles;
  opt.sink = sink;
  run(f, ctx, opt);
  return f;
}

// Runs the case to equilibrium and writes it through run_file_writer.
void write_case(const run_case& c) {
  const field_meta m = make_field_meta(c.geometry, c.order, std::string(to_string(c.mode)), 2,
                                       c.goal, grid_axes(c.geometry.rank(), true));
  run_file_writer w(c.file, "wenn test");
  auto& fw = w.begin_field("map", m, c.occupancy);
  const auto f = simulate(c, -1, &fw);
  fw.finish(f.activation(), adapted_connections(f));
  w.commit();
}

std::vector<run_case> cases(const fs::path& dir) {
  std::vector<run_case> v;
  unsigned seed = 11;
  for (const auto mode : {stepper_mode::sweep, stepper_mode::event}) {
    v.push_back(make_case(dir, shape({53, 41}), 1, mode, seed++));
    v.push_back(make_case(dir, shape({37, 29}), 2, mode, seed++));
    v.push_back(make_case(dir, shape({15, 11, 9}, {false, false, true}), 1, mode, seed++));
    v.push_back(make_case(dir, shape({13, 12, 8}, {false, false, true}), 3, mode, seed++));
  }
  for (const auto& c : v) write_case(c);
  return v;
}

std::string describe(const run_case& c) {
  std::string s = c.file.filename().string();
  s += ", neighbourhood ";
  s += std::to_string(c.order);
  return s;
}

} // namespace

TEST(replay, last_cycle_rebuilds_the_equilibrium) {
  for (const auto& c : cases(temp_dir())) {
    SCOPED_TRACE(describe(c));
    const field_data d = run_file_reader(c.file).read_field("map");
    const field_log_reader log(c.file, "map");
    ASSERT_EQ(log.cycles(), d.meta.cycles);
    ASSERT_GT(log.cycles(), 3); // the random fields are not trivial
    const replayed_state s = replay(log, log.cycles());
    EXPECT_EQ(s.active(), static_cast<index_t>(d.wavefront_neurons.size()));
    // From the log alone, knowing SAPF (activation = wavefront + 1): the stored state.
    const auto turned = s.turned_active(log.size());
    for (std::size_t i = 0; i < turned.size(); ++i) {
      ASSERT_EQ(turned[i] + 1, d.activation[i]) << "neuron " << i;
    }
    // The replayed arrays against a fresh simulation to equilibrium, not against the
    // file they were read from.
    const auto f = simulate(c, -1, nullptr);
    const auto x = f.activation();
    EXPECT_EQ(replayed_activation(log, s), std::vector<std::int32_t>(x.begin(), x.end()));
    EXPECT_EQ(replayed_weights(log, s), adapted_connections(f));
  }
}

TEST(replay, every_cycle_equals_a_run_with_that_budget) {
  for (const auto& c : cases(temp_dir())) {
    SCOPED_TRACE(describe(c));
    const field_log_reader log(c.file, "map");
    const index_t C = log.cycles();
    for (const index_t K : {index_t{0}, index_t{1}, index_t{2}, C / 3, C / 2, C - 1, C}) {
      SCOPED_TRACE("K = " + std::to_string(K));
      wavefront_log ref;
      const auto f = simulate(c, K, &ref);
      ASSERT_EQ(ref.size(), K);
      const replayed_state s = replay(log, K);
      EXPECT_EQ(s.cycle, K);
      EXPECT_EQ(s.offsets, std::vector<index_t>(ref.offsets().begin(), ref.offsets().end()));
      EXPECT_EQ(s.neurons, std::vector<index_t>(ref.neurons().begin(), ref.neurons().end()));
      const auto turned = s.turned_active(log.size());
      const auto x = f.activation();
      for (std::size_t i = 0; i < turned.size(); ++i)
        ASSERT_EQ(turned[i] >= 0, x[i] > 0) << "neuron " << i;
      EXPECT_EQ(replayed_activation(log, s), std::vector<std::int32_t>(x.begin(), x.end()));
      EXPECT_EQ(replayed_weights(log, s), adapted_connections(f));
    }
  }
}

TEST(replay, slices_read_what_the_whole_arrays_hold) {
  const auto all = cases(temp_dir());
  std::mt19937 rng(5);
  for (const auto& c : {all[2], all[5]}) {
    SCOPED_TRACE(describe(c));
    const field_data d = run_file_reader(c.file).read_field("map");
    const field_log_reader log(c.file, "map");
    EXPECT_EQ(log.meta().dims, d.meta.dims);
    EXPECT_EQ(log.meta().periodic, d.meta.periodic);
    EXPECT_EQ(log.meta().goal, d.meta.goal);
    EXPECT_EQ(log.meta().mode, d.meta.mode);
    EXPECT_EQ(log.meta().axes, d.meta.axes);
    EXPECT_EQ(log.size(), static_cast<index_t>(d.activation.size()));
    EXPECT_EQ(log.logged_neurons(), static_cast<index_t>(d.wavefront_neurons.size()));
    EXPECT_EQ(log.read_occupancy(), d.occupancy);
    const index_t C = log.cycles(), M = log.logged_neurons();
    auto sub = [](const std::vector<index_t>& v, index_t b, index_t e) {
      return std::vector<index_t>(v.begin() + b, v.begin() + e);
    };
    EXPECT_EQ(log.read_offsets(0, C), d.wavefront_offsets);
    EXPECT_EQ(log.read_offsets(C, C), sub(d.wavefront_offsets, C, C + 1));
    EXPECT_EQ(log.read_neurons(0, M), d.wavefront_neurons);
    EXPECT_TRUE(log.read_neurons(M, M).empty());
    for (int t = 0; t < 20; ++t) {
      index_t a = std::uniform_int_distribution<index_t>(0, C)(rng);
      index_t b = std::uniform_int_distribution<index_t>(0, C)(rng);
      if (a > b) std::swap(a, b);
      EXPECT_EQ(log.read_offsets(a, b), sub(d.wavefront_offsets, a, b + 1));
      a = std::uniform_int_distribution<index_t>(0, M)(rng);
      b = std::uniform_int_distribution<index_t>(0, M)(rng);
      if (a > b) std::swap(a, b);
      EXPECT_EQ(log.read_neurons(a, b), sub(d.wavefront_neurons, a, b));
    }
    // Point reads, few (a point selection) and many (one whole read), unsorted and
    // with repeats.
    for (const std::size_t count : {std::size_t{1}, std::size_t{17}, d.activation.size()}) {
      std::vector<index_t> at(count);
      for (auto& i : at) i = std::uniform_int_distribution<index_t>(0, log.size() - 1)(rng);
      at.push_back(at.front());
      std::vector<std::int32_t> want_x;
      std::vector<std::uint16_t> want_w;
      for (const auto i : at) {
        want_x.push_back(d.activation[static_cast<std::size_t>(i)]);
        want_w.push_back(d.weights[static_cast<std::size_t>(i)]);
      }
      EXPECT_EQ(log.read_activation_at(at), want_x) << count << " points";
      EXPECT_EQ(log.read_weights_at(at), want_w) << count << " points";
    }
    EXPECT_THROW(log.read_offsets(0, C + 1), logic_error);
    EXPECT_THROW(log.read_offsets(2, 1), logic_error);
    EXPECT_THROW(log.read_neurons(0, M + 1), logic_error);
    EXPECT_THROW(log.read_neurons(-1, 0), logic_error);
    EXPECT_THROW(replay(log, C + 1), input_error);
    EXPECT_THROW(replay(log, -1), input_error);
    const replayed_state s0 = replay(log, 0);
    EXPECT_EQ(s0.active(), 0);
    EXPECT_EQ(s0.offsets, std::vector<index_t>{0});
    EXPECT_TRUE(bounds_of(shape(log.meta().dims), s0.neurons).empty());
  }
}

TEST(replay, bounding_box_spans_the_active_neurons) {
  const shape s({5, 6, 7});
  const std::vector<index_t> at = {s.linear(std::vector<index_t>{1, 5, 2}),
                                   s.linear(std::vector<index_t>{3, 0, 6}),
                                   s.linear(std::vector<index_t>{2, 2, 3})};
  const bounding_box b = bounds_of(s, at);
  EXPECT_EQ(b.lo, (std::vector<index_t>{1, 0, 2}));
  EXPECT_EQ(b.hi, (std::vector<index_t>{3, 5, 6}));
}

TEST(replay, reads_the_log_only_up_to_k) {
  // A log whose last wavefront names a neuron outside the field: the whole-file reader
  // refuses it, replay before that wavefront never sees it.
  const fs::path dir = temp_dir();
  const shape s({6, 5});
  std::vector<std::uint8_t> occ(30, 0);
  const field_meta m = make_field_meta(s, 1, "sweep", 1, 0, "x,y");
  {
    run_file_writer w(dir / "run.h5", "wenn test");
    auto& fw = w.begin_field("map", m, occ);
    const std::vector<std::vector<index_t>> waves = {{0}, {1, 5}, {2, 6, 13}, {30}};
    for (const auto& wave : waves) fw.on_wavefront(wave);
    std::vector<std::int32_t> act(30, 0);
    std::vector<std::uint16_t> wts(30, 0);
    fw.finish(act, wts);
    w.commit();
  }
  EXPECT_THROW(run_file_reader(dir / "run.h5").read_field("map"), run_file_error);
  const field_log_reader log(dir / "run.h5", "map");
  EXPECT_EQ(log.cycles(), 4);
  const replayed_state k3 = replay(log, 3);
  EXPECT_EQ(k3.neurons, (std::vector<index_t>{0, 1, 5, 2, 6, 13}));
  const auto turned = k3.turned_active(30);
  EXPECT_EQ(turned[0], 0);
  EXPECT_EQ(turned[5], 1);
  EXPECT_EQ(turned[13], 2);
  EXPECT_EQ(turned[11], -1);
  const bounding_box b = bounds_of(s, k3.wavefront(2));
  EXPECT_EQ(b.lo, (std::vector<index_t>{0, 1})); // (0, 2), (1, 1), (2, 3)
  EXPECT_EQ(b.hi, (std::vector<index_t>{2, 3}));
  try {
    (void)replay(log, 4);
    FAIL() << "an index outside the field was accepted";
  } catch (const run_file_error& e) {
    EXPECT_NE(std::string(e.what()).find("outside the field"), std::string::npos) << e.what();
  }
}

TEST(replay, refuses_missing_foreign_and_truncated_files) {
  const fs::path dir = temp_dir();
  EXPECT_THROW(field_log_reader(dir / "missing.h5", "map"), run_file_error);
  { std::ofstream(dir / "text.h5") << "not hdf5 at all\n"; }
  EXPECT_THROW(field_log_reader(dir / "text.h5", "map"), run_file_error);
  const run_case c = make_case(dir, shape({200, 150}), 1, stepper_mode::event, 3);
  write_case(c);
  try {
    field_log_reader(c.file, "robot_1");
    FAIL() << "a missing field was accepted";
  } catch (const run_file_error& e) {
    EXPECT_NE(std::string(e.what()).find("robot_1"), std::string::npos) << e.what();
  }
  // Cut in half: refused on opening or on reading the state, never read as data.
  fs::copy_file(c.file, dir / "cut.h5");
  fs::resize_file(dir / "cut.h5", fs::file_size(c.file) / 2);
  try {
    const field_log_reader log(dir / "cut.h5", "map");
    const replayed_state s = replay(log, log.cycles());
    (void)replayed_activation(log, s);
    FAIL() << "a truncated file was read";
  } catch (const run_file_error& e) {
    EXPECT_NE(std::string(e.what()).find("cut.h5"), std::string::npos) << e.what();
  }
}

namespace {

// A spreading-model field (weights not one-hot, stored dense) from rest over a run
// case's obstacles, run for at most max_cycles cycles.
template <class M>
field<M> spread(const run_case& c, index_t max_cycles, wavefront_sink* sink) {
  field<M> f(c.geometry, c.order);
  test::spreading_inputs(f, c.occupancy, c.goal, 99);
  run_options opt;
  opt.mode = c.mode;
  opt.max_cycles = max_cycles;
  opt.sink = sink;
  run(f, execution_context(2), opt);
  return f;
}

template <class M>
void dense_replay(const fs::path& dir) {
  using A = typename M::activation_type;
  unsigned seed = 40;
  for (const auto mode : {stepper_mode::sweep, stepper_mode::event})
    for (auto c : {make_case(dir, shape({31, 27}), 2, mode, seed++),
                   make_case(dir, shape({11, 9, 8}, {false, false, true}), 1, mode, seed++)}) {
      SCOPED_TRACE(describe(c));
      {
        field_meta m = make_field_meta(c.geometry, c.order, std::string(to_string(mode)), 2, c.goal,
                                       grid_axes(c.geometry.rank(), true));
        m.encoding = encoding_of<M>(neighbourhood(c.geometry, c.order).size());
        run_file_writer w(c.file, "wenn test");
        auto& fw = w.begin_field("map", m, c.occupancy);
        finish_field(fw, spread<M>(c, -1, &fw));
        w.commit();
      }
      const field_log_reader log(c.file, "map");
      ASSERT_EQ(log.encoding().weights, weight_encoding::dense);
      const index_t C = log.cycles();
      ASSERT_GT(C, 4);
      for (const index_t K : {index_t{0}, index_t{1}, index_t{2}, C / 2, C - 1, C}) {
        SCOPED_TRACE("K = " + std::to_string(K));
        const replayed_state s = replay(log, K);
        const field<M> want = spread<M>(c, K, nullptr);
        const auto x = replayed_activation<A>(log, s);
        const auto w = replayed_weights<std::uint8_t>(log, s);
        EXPECT_TRUE(
            std::equal(x.begin(), x.end(), want.activation().begin(), want.activation().end()))
            << "activations at K differ";
        EXPECT_TRUE(std::equal(w.begin(), w.end(), want.weights().begin(), want.weights().end()))
            << "weights at K differ";
      }
      // Asked for SAPF's types, replay refuses rather than convert.
      const replayed_state s = replay(log, C);
      EXPECT_THROW((void)replayed_weights(log, s), run_file_error);
      if constexpr (!std::is_same_v<A, std::int32_t>) {
        EXPECT_THROW((void)replayed_activation(log, s), run_file_error);
      }
    }
}

} // namespace

// A model whose weights are not one-hot replays from its run file: at every K tried, the
// activations (in its own type) and the dense weight vectors equal a run with a budget
// of K cycles.
TEST(replay, a_model_with_dense_weights_replays) {
  const fs::path dir = temp_dir();
  dense_replay<test::spreading_model>(dir);
  dense_replay<test::basic_spreading_model<std::int64_t>>(dir);
}

// The run files of format version 1, and one of version 2 with a deflated occupancy,
// replay: at every K, the state equals SAPF run again now with a budget of K cycles on
// the file's occupancy and goal.
TEST(replay, format_version_1_replays) {
  for (const auto& [file, name] :
       {std::pair{"format_v1_simulate.h5", "map"}, std::pair{"format_v1_plan_3d.h5", "robot_1"},
        std::pair{"format_v2_deflated_occupancy.h5", "map"}}) {
    SCOPED_TRACE(file);
    const field_log_reader log(fs::path(WENN_FIXTURES) / file, name);
    const field_meta& m = log.meta();
    std::vector<bool> periodic(m.periodic.begin(), m.periodic.end());
    run_case c{shape(m.dims, periodic),
               static_cast<int>(m.neighbourhood_order),
               stepper_mode::sweep,
               log.read_occupancy(),
               0,
               {}};
    std::vector<index_t> goal(m.goal.begin(), m.goal.end());
    c.goal = c.geometry.linear(goal);
    ASSERT_GT(log.cycles(), 10);
    for (index_t K = 0; K <= log.cycles(); ++K) {
      const replayed_state s = replay(log, K);
      const auto f = simulate(c, K, nullptr);
      ASSERT_EQ(replayed_activation(log, s),
                std::vector<std::int32_t>(f.activation().begin(), f.activation().end()))
          << "K = " << K;
      ASSERT_EQ(replayed_weights(log, s), adapted_connections(f)) << "K = " << K;
    }
  }
}
