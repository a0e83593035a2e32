// C-space build time (section 4.6.1): the thesis's centre test against the sound box
// test (cspace.hpp), on case 3 (56 x 56 x 18) and on a 400 x 400 x 36 scenario with 24
// obstacles, convex and not. Also the whole build_cspace of a plan (box test, the centre
// test's count for the summary, the protective layer), and the convex decomposition of a
// 10000-vertex comb, the largest polygon a scenario may hold.
#include "wenn/geometry/cspace.hpp"
#include "wenn/planning/holonomic.hpp"
#include "wenn/scenario/scenario.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <random>
#include <sstream>

namespace {

using namespace wenn;

// 200 x 200 at resolution 0.5, 36 orientations: 400 x 400 x 36 cells. Obstacles are
// rectangles, triangles and L shapes of 2 to 12 units at random places and angles.
std::string large_scenario() {
  std::mt19937_64 rng(400);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::ostringstream s;
  s.precision(17);
  s << "Workspace:\n0 200\n0 200\nObstacles:\n24\n";
  for (int i = 0; i < 24; ++i) {
    const double cx = 10 + 180 * u(rng), cy = 10 + 180 * u(rng), a = 2 * std::numbers::pi * u(rng);
    const double w = 2 + 10 * u(rng), h = 2 + 10 * u(rng);
    std::vector<std::pair<double, double>> v;
    if (i % 3 == 0)
      v = {{0, 0}, {w, 0}, {w, h}, {0, h}};
    else if (i % 3 == 1)
      v = {{0, 0}, {w, 0}, {0.3 * w, h}};
    else
      v = {{0, 0}, {w, 0}, {w, 0.3 * h}, {0.3 * w, 0.3 * h}, {0.3 * w, h}, {0, h}};
    s << (v.size() == 4 ? "Rectangle" : v.size() == 3 ? "Triangle" : "Polygon 6") << "\n";
    for (const auto& [px, py] : v)
      s << cx + std::cos(a) * px - std::sin(a) * py << " "
        << cy + std::sin(a) * px + std::cos(a) * py << "\n";
  }
  s << "Robot:\n1\nRectangle\n.98 -.48\n.98 .48\n-.98 .48\n-.98 -.48\n";
  s << "Start:\n5 5 0\nGoal:\n195 195 0\nSettings:\nresolution 0.5\norientations 36\n";
  return s.str();
}

const scenario::scenario& scenario_of(int which) {
  static const scenario::scenario case3 =
      scenario::read(std::string(WENN_SOURCE_DIR) + "/scenarios/case3.ws");
  static const scenario::scenario large = scenario::parse(large_scenario(), "large.ws");
  return which == 0 ? case3 : large;
}

// The comb of tests/bad_inputs/comb_robot_and_obstacle.ws, with 2500 teeth: 10000 vertices.
void BM_convex_pieces_comb(benchmark::State& state) {
  const int teeth = static_cast<int>(state.range(0));
  const double w = 8.0 / (2 * teeth);
  geometry::polygon comb{{1, 1}, {9, 1}};
  double x = 9;
  for (int t = 0; t < teeth; ++t) {
    comb.push_back({x, 1.1});
    comb.push_back({x - w, 1.1});
    if (t + 1 < teeth) comb.push_back({x - w, 1.02}), comb.push_back({x - 2 * w, 1.02});
    x -= 2 * w;
  }
  for (auto _ : state) benchmark::DoNotOptimize(geometry::convex_pieces(comb));
  state.counters["vertices"] = static_cast<double>(comb.size());
}

void rasterise_only(benchmark::State& state, geometry::cell_test test) {
  const auto& sc = scenario_of(static_cast<int>(state.range(0)));
  // The grid, workspace and robot exactly as the planner builds them.
  const planning::cspace cs = planning::build_cspace(scenario::load(sc), 0);
  for (auto _ : state) {
    auto occ = geometry::rasterise(cs.workspace, cs.robot, cs.grid, test);
    benchmark::DoNotOptimize(occ.data());
  }
  state.counters["cells"] = static_cast<double>(cs.occupancy.size());
  state.counters["sub_angles"] = test == geometry::cell_test::box ? cs.cover.sub_angles : 1;
}

void BM_rasterise_centre(benchmark::State& state) {
  rasterise_only(state, geometry::cell_test::centre);
}
void BM_rasterise_box(benchmark::State& state) {
  rasterise_only(state, geometry::cell_test::box);
}
void BM_build_cspace(benchmark::State& state) {
  const auto& sc = scenario_of(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    auto cs = planning::build_cspace(scenario::load(sc), 0);
    benchmark::DoNotOptimize(cs.occupancy.data());
  }
}

void BM_protective_layer(benchmark::State& state) {
  const auto& sc = scenario_of(static_cast<int>(state.range(0)));
  const planning::cspace cs = planning::build_cspace(scenario::load(sc), 0);
  const auto raw = geometry::rasterise(cs.workspace, cs.robot, cs.grid);
  for (auto _ : state) {
    auto occ = raw;
    geometry::add_protective_layer(occ, cs.grid, 1);
    benchmark::DoNotOptimize(occ.data());
  }
}

// Argument 0: case 3; 1: the 400 x 400 x 36 scenario.
BENCHMARK(BM_rasterise_centre)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_rasterise_box)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_protective_layer)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_build_cspace)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_convex_pieces_comb)->Arg(250)->Arg(2500)->Unit(benchmark::kMillisecond);

} // namespace

BENCHMARK_MAIN();
