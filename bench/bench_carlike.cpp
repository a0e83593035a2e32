// The car-like converter (section 4.6.2) on case 4, from the holonomic path over the
// field (computed once, outside the timing): the thesis's splitting and shortcuts
// alone (steps 0), with the cheapest chain (1), with the chain, the refinement and the
// polish as `wenn plan` runs it (2), with the refinement and the polish but no chain
// (3), and as 2 with the refinement at one spacing, half a radius (4); 0 or 200 shortcut
// attempts.
#include "wenn/planning/carlike.hpp"
#include "wenn/sapf/setup.hpp"
#include "wenn/scenario/scenario.hpp"

#include <benchmark/benchmark.h>

#include <numbers>

namespace {

using namespace wenn;

struct case4 {
  scenario::scenario sc = scenario::read(std::string(WENN_SOURCE_DIR) + "/scenarios/case4.ws");
  planning::cspace cs = planning::build_cspace(scenario::load(sc), 0);
  std::vector<double> rows;
  case4() {
    sapf::sapf_field f(cs.field_shape, cs.neighbourhood);
    sapf::map_cspace(f, cs.occupancy, cs.goal.cell);
    const execution_context ctx(1);
    run(f, ctx, run_options{});
    rows = planning::to_world(
        cs, planning::descend(cs.field_shape, f.activation(), cs.start.cell, cs.neighbourhood));
  }
};

kinematics::pose pose_of(const scenario::pose& p) {
  return {Eigen::Vector2d(p.x, p.y), p.theta_degrees * std::numbers::pi / 180.0};
}

void convert(benchmark::State& state) {
  static const case4 c;
  planning::carlike_options opt;
  opt.radius = c.sc.settings.turning_radius;
  opt.shortcut_iterations = static_cast<int>(state.range(0));
  // steps: 0 the thesis's, 1 with the chain, 2 with the chain, the refinement and the
  // polish, 3 with the refinement and the polish alone, 4 as 2 at one spacing.
  const auto steps = state.range(1);
  opt.chain_search = steps == 1 || steps == 2 || steps == 4;
  opt.refine_rounds = steps >= 2 ? opt.refine_rounds : 0;
  if (steps == 4) opt.refine_spacings = {0.5};
  opt.polish = state.range(1) >= 2;
  opt.seed = static_cast<std::uint64_t>(c.sc.settings.seed);
  double length = 0;
  for (auto _ : state) {
    const auto car =
        planning::to_carlike(c.cs, c.rows, pose_of(c.sc.starts[0]), pose_of(c.sc.goals[0]), opt);
    if (!car.found) state.SkipWithError(car.why.c_str());
    length = car.length();
    benchmark::DoNotOptimize(length);
  }
  state.counters["length"] = length;
}
BENCHMARK(convert)
    ->ArgsProduct({{0, 200}, {0, 1, 2, 3, 4}})
    ->ArgNames({"shortcuts", "steps"})
    ->Unit(benchmark::kMillisecond);

} // namespace

BENCHMARK_MAIN();
