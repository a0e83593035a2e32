// A field split into slabs along axis 0 (slab.hpp, part.hpp), every slab stepped in this
// one process with the halos moved between them as the MPI runner moves them, against
// run() on the whole field: every wavefront, and every neuron's activation and weights.
// Random fields of rank 2 to 5 with fixed seeds, periodic axes (axis 0 among them),
// neighbourhoods 1 and 2, both steppers, 1 to 7 slabs (more slabs than rows too).
#include "wenn/engine/part.hpp"
#include "wenn/sapf/setup.hpp"

#include "spreading_model.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

using namespace wenn;

namespace {

struct split_case {
  shape grid{{1}};
  int k = 1;
  std::vector<std::uint8_t> occupancy;
  index_t goal = 0;
  std::string name;
};

split_case random_split_case(std::mt19937_64& rng, int rank) {
  std::uniform_int_distribution<int> ext(1, rank == 2 ? 30 : (rank == 3 ? 10 : 5));
  std::bernoulli_distribution coin(0.3);
  std::vector<index_t> dims;
  std::vector<bool> periodic;
  for (int a = 0; a < rank; ++a) {
    dims.push_back(ext(rng));
    periodic.push_back(coin(rng));
    if (periodic.back()) dims.back() = std::max<index_t>(dims.back(), 3);
  }
  split_case c;
  c.grid = shape(dims, periodic);
  c.k = std::uniform_int_distribution<int>(1, 2)(rng);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double density = 0.4 * u(rng);
  c.occupancy.resize(static_cast<std::size_t>(c.grid.size()));
  for (auto& o : c.occupancy) o = u(rng) < density ? 1 : 0;
  c.goal = std::uniform_int_distribution<index_t>(0, c.grid.size() - 1)(rng);
  c.occupancy[static_cast<std::size_t>(c.goal)] = 0;
  std::ostringstream name;
  name << rank << "-D";
  for (int a = 0; a < rank; ++a)
    name << ' ' << dims[static_cast<std::size_t>(a)]
         << (periodic[static_cast<std::size_t>(a)] ? "p" : "");
  name << " K=" << c.k;
  c.name = name.str();
  return c;
}

template <neuron_model M>
struct whole_run {
  std::vector<std::vector<index_t>> waves;
  std::vector<typename M::activation_type> x;
  std::vector<std::uint8_t> w;
};

template <neuron_model M>
whole_run<M> run_whole(field<M>& f, stepper_mode mode) {
  struct log : wavefront_sink {
    std::vector<std::vector<index_t>>* to;
    void on_wavefront(std::span<const index_t> w) override { to->emplace_back(w.begin(), w.end()); }
  } sink;
  whole_run<M> out;
  sink.to = &out.waves;
  const execution_context ctx(1);
  run_options opt;
  opt.mode = mode;
  opt.sink = &sink;
  run(f, ctx, opt);
  out.x.assign(f.activation().begin(), f.activation().end());
  out.w.assign(f.weight_bytes().begin(), f.weight_bytes().end());
  return out;
}

// The slabs of `whole` (in its initial state) stepped together, halos moved by hand.
template <neuron_model M>
whole_run<M> run_split(const field<M>& whole, int parts, int order, stepper_mode mode,
                       std::span<const index_t> bounds, int threads) {
  using A = typename M::activation_type;
  const shape& sh = whole.grid_shape();
  std::vector<slab> slabs;
  std::vector<std::unique_ptr<field<M>>> fields;
  std::vector<std::unique_ptr<part_stepper<M>>> steppers;
  const execution_context ctx(threads);
  for (int p = 0; p < parts; ++p) {
    slabs.emplace_back(sh, bounds, p);
    const slab& s = slabs.back();
    if (s.empty()) {
      fields.emplace_back();
      steppers.emplace_back();
      continue;
    }
    fields.push_back(std::make_unique<field<M>>(s.local_shape(), order));
    copy_slab(whole, s, *fields.back());
    steppers.push_back(std::make_unique<part_stepper<M>>(
        *fields.back(), ctx, mode, owned_range{s.owned_lo(), s.owned_hi(), sh.size()}));
  }
  whole_run<M> out;
  std::vector<std::vector<halo_entry<A>>> below(parts), above(parts);
  std::vector<index_t> local;
  std::vector<A> xs;
  while (true) {
    std::vector<index_t> wave;
    for (int p = 0; p < parts; ++p) {
      below[p].clear();
      above[p].clear();
      if (!steppers[p]) continue;
      const auto& w = steppers[p]->cycle();
      for (const index_t j : w) wave.push_back(slabs[p].to_global(j));
      outgoing_halo<A>(slabs[p], w, fields[p]->activation(), below[p], above[p]);
    }
    if (wave.empty()) break;
    out.waves.push_back(wave);
    for (int p = 0; p < parts; ++p) {
      if (!steppers[p]) continue;
      const halo_peers peers = peers_of(bounds, p, sh.periodic(0));
      // From the peer below its last row (sent "above"), from the peer above its first.
      const std::span<const halo_entry<A>> none;
      incoming_halo<A>(
          slabs[p], peers.below >= 0 ? std::span<const halo_entry<A>>(above[peers.below]) : none,
          peers.above >= 0 ? std::span<const halo_entry<A>>(below[peers.above]) : none, local, xs);
      steppers[p]->inject(local, xs);
    }
  }
  out.x.assign(static_cast<std::size_t>(sh.size()), A{});
  const auto wb = whole.weight_bytes().size() / static_cast<std::size_t>(sh.size());
  out.w.assign(whole.weight_bytes().size(), 0);
  for (int p = 0; p < parts; ++p) {
    if (!steppers[p]) continue;
    steppers[p]->finish();
    const slab& s = slabs[p];
    for (index_t j = s.owned_lo(); j < s.owned_hi(); ++j) {
      const auto g = static_cast<std::size_t>(s.to_global(j));
      out.x[g] = fields[p]->activation()[static_cast<std::size_t>(j)];
      std::copy_n(fields[p]->weight_bytes().begin() +
                      static_cast<std::ptrdiff_t>(static_cast<std::size_t>(j) * wb),
                  wb, out.w.begin() + static_cast<std::ptrdiff_t>(g * wb));
    }
  }
  return out;
}

template <neuron_model M>
void check_split(const field<M>& start, int order, const std::string& name, int parts, bool by_free,
                 int threads) {
  std::vector<index_t> weights(static_cast<std::size_t>(start.grid_shape().dim(0)), 1);
  if (by_free) {
    const index_t row = start.size() / start.grid_shape().dim(0);
    for (std::size_t r = 0; r < weights.size(); ++r) {
      weights[r] = 0;
      for (index_t i = 0; i < row; ++i)
        weights[r] +=
            start.inhibitory()[r * static_cast<std::size_t>(row) + static_cast<std::size_t>(i)] ==
            0;
    }
  }
  const auto bounds = partition_rows(weights, parts);
  for (const auto mode : {stepper_mode::sweep, stepper_mode::event}) {
    field<M> f = start;
    const auto want = run_whole(f, mode);
    const auto got = run_split(start, parts, order, mode, bounds, threads);
    SCOPED_TRACE(name + ", " + std::to_string(parts) + " slabs, " + std::string(to_string(mode)));
    ASSERT_EQ(got.waves, want.waves);
    ASSERT_EQ(got.x, want.x);
    ASSERT_EQ(got.w, want.w);
  }
}

} // namespace

TEST(parts, partition_rows_balances_weights) {
  const std::vector<index_t> even(10, 1);
  EXPECT_EQ(partition_rows(even, 2), (std::vector<index_t>{0, 5, 10}));
  EXPECT_EQ(partition_rows(even, 3), (std::vector<index_t>{0, 3, 7, 10}));
  // More parts than rows: some own none, none owns a row twice.
  const std::vector<index_t> two(2, 1);
  const auto b = partition_rows(two, 4);
  ASSERT_EQ(b.size(), 5u);
  EXPECT_EQ(b.front(), 0);
  EXPECT_EQ(b.back(), 2);
  for (std::size_t p = 1; p < b.size(); ++p) EXPECT_LE(b[p - 1], b[p]);
  // Most of the weight in the first rows: the first slab is narrow.
  const std::vector<index_t> skewed{100, 100, 1, 1, 1, 1, 1, 1, 1, 1};
  EXPECT_EQ(partition_rows(skewed, 2)[1], 1);
  // No weight at all: equal widths.
  EXPECT_EQ(partition_rows(std::vector<index_t>(6, 0), 3), (std::vector<index_t>{0, 2, 4, 6}));
}

TEST(parts, slab_rows_and_halos) {
  const shape sh({7, 3}, {true, false});
  const std::vector<index_t> bounds{0, 2, 7};
  const slab s0(sh, bounds, 0), s1(sh, bounds, 1);
  EXPECT_TRUE(s0.low_halo() && s0.high_halo());
  EXPECT_EQ(s0.local_shape().dim(0), 4);
  EXPECT_FALSE(s0.local_shape().periodic(0));
  EXPECT_EQ(s0.global_row(0), 6);
  EXPECT_EQ(s0.global_row(3), 2);
  EXPECT_EQ(s0.to_global(s0.owned_lo()), 0);
  EXPECT_EQ(s1.to_global(s1.owned_lo()), 6);
  EXPECT_EQ(s1.to_local(6), 3);
  const auto p0 = peers_of(bounds, 0, true);
  EXPECT_EQ(p0.below, 1);
  EXPECT_EQ(p0.above, 1);
  const auto q0 = peers_of(bounds, 0, false);
  EXPECT_EQ(q0.below, -1);
  EXPECT_EQ(q0.above, 1);
  // One slab holds all: the field itself, periodic as it was.
  const std::vector<index_t> all{0, 7, 7};
  const slab w(sh, all, 0);
  EXPECT_TRUE(w.whole());
  EXPECT_TRUE(w.local_shape().periodic(0));
  EXPECT_TRUE(slab(sh, all, 1).empty());
}

TEST(parts, slabs_equal_the_whole_field_on_random_fields) {
  std::mt19937_64 rng(20261222);
  int checked = 0;
  for (int rank = 2; rank <= 5; ++rank)
    for (int t = 0; t < (rank == 5 ? 6 : 25); ++t) {
      const split_case c = random_split_case(rng, rank);
      sapf::sapf_field f(c.grid, c.k);
      sapf::map_cspace(f, c.occupancy, c.goal);
      const int parts = std::uniform_int_distribution<int>(1, 7)(rng);
      const bool by_free = std::bernoulli_distribution(0.5)(rng);
      const int threads = std::uniform_int_distribution<int>(1, 3)(rng);
      check_split(f, c.k, c.name, parts, by_free, threads);
      ++checked;
    }
  EXPECT_EQ(checked, 81);
}

TEST(parts, slabs_thinner_than_their_halos) {
  // One row a slab and fewer: every halo row is another slab's only row, or two halos
  // hold the same row (periodic axis 0 of three rows over two slabs).
  std::mt19937_64 rng(7);
  for (const auto& [dims, periodic] :
       std::vector<std::pair<std::vector<index_t>, std::vector<bool>>>{
           {{3, 9}, {true, false}},
           {{4, 5, 5}, {true, true, false}},
           {{2, 11}, {false, false}},
           {{5, 3, 3, 3}, {false, true, false, false}}}) {
    split_case c;
    c.grid = shape(dims, periodic);
    c.occupancy.resize(static_cast<std::size_t>(c.grid.size()));
    std::bernoulli_distribution wall(0.2);
    for (auto& o : c.occupancy) o = wall(rng);
    c.goal = c.grid.size() / 2;
    c.occupancy[static_cast<std::size_t>(c.goal)] = 0;
    for (const int k : {1, 2}) {
      sapf::sapf_field f(c.grid, k);
      sapf::map_cspace(f, c.occupancy, c.goal);
      for (int parts = 2; parts <= dims[0] + 2; ++parts)
        check_split(f, k, "thin " + std::to_string(dims[0]) + " rows K=" + std::to_string(k), parts,
                    false, 1);
    }
  }
}

TEST(parts, slabs_equal_the_whole_for_a_model_with_dense_weights) {
  // The spreading test model keeps n weights a neuron (weight_encoding::dense).
  std::mt19937_64 rng(99);
  for (int t = 0; t < 20; ++t) {
    const split_case c = random_split_case(rng, 2 + t % 3);
    field<test::spreading_model> f(c.grid, c.k);
    test::spreading_inputs(f, c.occupancy, c.goal, 1000 + static_cast<std::uint64_t>(t));
    check_split(f, c.k, c.name + " dense", 1 + t % 5, false, 2);
  }
}
