// Time per shortest Reeds-Shepp query (sections 4.6.2, 5.2: the non-holonomic planner
// asks for one per sub-path it tries), ours against OMPL's ReedsSheppStateSpace in the
// same run. Both answer the same 4096 random queries (fixed seed) in turn.
#include "wenn/kinematics/reeds_shepp.hpp"

#include <benchmark/benchmark.h>
#ifdef WENN_HAVE_OMPL
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#endif

#include <chrono>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

namespace {

namespace ks = wenn::kinematics;

constexpr double radius = 1.5;

// Poses in a 20 x 20 square (about 13 R across), headings uniform.
const std::vector<ks::pose>& poses() {
  static const std::vector<ks::pose> v = [] {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> xy(-10, 10), th(-std::numbers::pi, std::numbers::pi);
    std::vector<ks::pose> p(2 * 4096);
    for (auto& q : p) {
      q.position = {xy(rng), xy(rng)};
      q.theta = th(rng);
    }
    return p;
  }();
  return v;
}

void BM_wenn_shortest(benchmark::State& state) {
  const auto& p = poses();
  std::size_t i = 0;
  double sum = 0;
  for (auto _ : state) {
    const ks::curve c = ks::shortest(p[i], p[i + 1], radius);
    benchmark::DoNotOptimize(c);
    sum += c.length();
    i = (i + 2) % p.size();
  }
  benchmark::DoNotOptimize(sum);
}
BENCHMARK(BM_wenn_shortest);

#ifdef WENN_HAVE_OMPL
// The poses as OMPL states of `space`, allocated by it.
std::vector<ompl::base::State*> ompl_states(ompl::base::ReedsSheppStateSpace& space,
                                            const std::vector<ks::pose>& p) {
  std::vector<ompl::base::State*> s;
  for (const auto& q : p) {
    auto* st = space.allocState()->as<ompl::base::SE2StateSpace::StateType>();
    st->setXY(q.position.x(), q.position.y());
    st->setYaw(q.theta);
    s.push_back(st);
  }
  return s;
}

// The length alone is what OMPL's reedsShepp returns (lengths and types, no poses), so
// this also times our curve without its knots' poses: shortest() minus the curve.
void BM_ompl_reeds_shepp(benchmark::State& state) {
  const auto& p = poses();
  ompl::base::ReedsSheppStateSpace space(radius);
  std::vector<ompl::base::State*> s = ompl_states(space, p);
  std::size_t i = 0;
  double sum = 0;
  for (auto _ : state) {
    const auto path = space.reedsShepp(s[i], s[i + 1]);
    benchmark::DoNotOptimize(path);
    sum += path.length();
    i = (i + 2) % s.size();
  }
  benchmark::DoNotOptimize(sum);
  for (auto* st : s) space.freeState(st);
}
BENCHMARK(BM_ompl_reeds_shepp);

// The machine is shared, so the two benchmarks above may see different loads. This
// one times all 4096 queries of each side back to back in every iteration, the order
// reversed on every other one, and reports each side's time per query and their ratio.
void BM_paired(benchmark::State& state) {
  using clock = std::chrono::steady_clock;
  const auto& p = poses();
  ompl::base::ReedsSheppStateSpace space(radius);
  std::vector<ompl::base::State*> s = ompl_states(space, p);
  const std::size_t n = p.size() / 2;
  double ours = 0, theirs = 0, sum = 0;
  bool flip = false;
  auto run_ours = [&] {
    const auto t0 = clock::now();
    for (std::size_t i = 0; i < p.size(); i += 2)
      sum += ks::shortest(p[i], p[i + 1], radius).length();
    ours += std::chrono::duration<double, std::nano>(clock::now() - t0).count();
  };
  auto run_theirs = [&] {
    const auto t0 = clock::now();
    for (std::size_t i = 0; i < s.size(); i += 2) sum += space.reedsShepp(s[i], s[i + 1]).length();
    theirs += std::chrono::duration<double, std::nano>(clock::now() - t0).count();
  };
  for (auto _ : state) {
    if (flip) {
      run_theirs();
      run_ours();
    } else {
      run_ours();
      run_theirs();
    }
    flip = !flip;
  }
  benchmark::DoNotOptimize(sum);
  const double queries = static_cast<double>(n) * static_cast<double>(state.iterations());
  state.counters["ns_wenn"] = ours / queries;
  state.counters["ns_ompl"] = theirs / queries;
  state.counters["ompl_over_wenn"] = theirs / ours;
  for (auto* st : s) space.freeState(st);
}
BENCHMARK(BM_paired)->UseRealTime();
#endif

} // namespace

BENCHMARK_MAIN();
