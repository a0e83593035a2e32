// The coordination phase of `wenn plan` (section 4.6.3, docs/PLANNING.md "Coordination"):
// what tools::coordinate did, as the summary prints it.
#include "coordinate.hpp"

#include "commands.hpp"
#include "progress.hpp"
#include "wenn/tools/memory.hpp"

#include <algorithm>
#include <cstdio>

namespace wenn::cli {

int print_coordination(const tools::coordination_plan& c, const planning::problem& pr,
                       stepper_mode mode) {
  const int k = static_cast<int>(c.paths.size());
  std::printf("wenn plan: %s, coordination of %d robots (section 4.6.3)\n", pr.source.c_str(), k);
  // Many robots: the range of the paths' samples, not every count.
  std::string samples = c.samples;
  if (k > 6) {
    index_t lo = c.paths.front().size(), hi = lo;
    for (const auto& p : c.paths) {
      lo = std::min(lo, p.size());
      hi = std::max(hi, p.size());
    }
    samples = std::to_string(lo) + " to " + std::to_string(hi) + " a path,";
  }
  std::printf("  samples  every %.3g world units of travel at most (%s); %s samples\n", c.spacing,
              pr.settings.coordination_spacing > 0 ? "coordination_spacing"
                                                   : "a tenth of the smallest robot's side",
              samples.c_str());
  int alone = 0;
  for (const auto& g : c.groups) alone += g.robots.size() == 1;
  std::printf("  groups   %zu of robots that can meet (exact polygons over the samples' boxes), "
              "%d robot%s meeting no one; %.3f s\n",
              c.groups.size() - static_cast<std::size_t>(alone), alone, alone == 1 ? "" : "s",
              c.groups_seconds);
  for (const auto& g : c.groups) {
    if (g.robots.size() == 1) continue;
    const int gk = static_cast<int>(g.robots.size());
    std::printf("  group    %s: field %s\n", g.axes.c_str(), g.field_name.c_str());
    std::string chunks;
    for (const auto n : g.chunk) {
      if (!chunks.empty()) chunks += ',';
      chunks += std::to_string(n);
    }
    if (c.fine_axes)
      std::printf("  axes     %s cells, one a sample (%s)\n", g.dims.c_str(),
                  pr.settings.coordination_moves == "single" ? "coordination_moves single"
                                                             : "coordination_axes fine");
    else
      std::printf("  axes     %s cells: one for each stretch where a robot meets no one, at "
                  "most %s samples a cell where it can (%.4g cells at one a sample; at most "
                  "coordination_cells %.4g)\n",
                  g.dims.c_str(), chunks.c_str(), g.fine_cells, pr.settings.coordination_cells);
    std::printf("  cells    free only if every pair is apart over the cell's whole box (%s); "
                "%lld of %.0f free\n",
                c.test == coordination::collision_test::polygons ? "exact polygons"
                                                                 : "bounding circles",
                static_cast<long long>(g.free_neurons), g.cells);
    std::printf("  field    %lld wavefronts, %s stepper, neighbourhood k<=%d (%d neighbours: %s "
                "in one step); diagram %.3f s, field %.3f s\n",
                static_cast<long long>(g.result.wavefronts), std::string(to_string(mode)).c_str(),
                g.order, tools::neighbourhood_slots(gk, g.order),
                g.order == 1 ? "one robot crosses into its next cell"
                             : ("up to " + std::to_string(g.order) + " robots cross").c_str(),
                g.build_seconds, g.field_seconds);
  }
  const coordination::schedule_result& s = c.schedule;
  if (!c.status) {
    std::printf("  schedule none: %s\n", c.status.why().c_str());
    // Over MPI ranks every rank finds the same; rank 0 says it.
    if (world_rank() == 0)
      std::fprintf(stderr, "wenn: no coordinated schedule: %s\n", c.status.why().c_str());
    return exit_no_path;
  }

  const index_t T = s.length();
  for (int a = 0; a < k; ++a) {
    // Arrival: the step from which the robot stays at its last sample; waiting: steps
    // before it at which it stays where it is; backing: steps back along its path.
    index_t arrival = 0, waits = 0, backs = 0;
    const index_t last = c.paths[static_cast<std::size_t>(a)].size() - 1;
    auto at = [&](index_t t) { return s.steps[static_cast<std::size_t>(t * k + a)]; };
    for (index_t t = 0; t < T; ++t)
      if (at(t) != last) arrival = t + 1;
    for (index_t t = 1; t <= arrival && t < T; ++t) {
      waits += at(t) == at(t - 1);
      backs += at(t) < at(t - 1);
    }
    std::printf("  %-8s path %.4g world units, %lld samples; waits %lld steps, ",
                coordination::robot_name(a).c_str(), c.paths[static_cast<std::size_t>(a)].length(),
                static_cast<long long>(last + 1), static_cast<long long>(waits));
    if (backs) std::printf("backs up %lld steps, ", static_cast<long long>(backs));
    std::printf("arrives at step %lld\n", static_cast<long long>(arrival));
  }
  std::printf("  makespan %lld steps, each moving a robot at most one sample along its path\n",
              static_cast<long long>(T - 1));
  return exit_ok;
}

} // namespace wenn::cli
