// The coordination phase of `wenn plan` (section 4.6.3, docs/PLANNING.md "Coordination"):
// what tools::coordinate did, as the summary prints it.
#include "coordinate.hpp"

#include "commands.hpp"
#include "progress.hpp"
#include "wenn/tools/memory.hpp"

#include <cstdio>

namespace wenn::cli {

int coordinate(run_file_writer& writer, const scenario::scenario& sc,
               std::vector<coordination::robot_path> paths, stepper_mode mode,
               const execution_context& ctx, const std::string& max_memory) {
  const int k = static_cast<int>(paths.size());
  const tools::coordination_plan c = tools::coordinate(sc, std::move(paths), mode, ctx, &writer,
                                                       run_with_progress, nullptr, max_memory);
  if (c.result.status == run_status::cancelled) return exit_interrupted;

  std::printf("wenn plan: %s, coordination of %d robots (section 4.6.3)\n", sc.source.c_str(), k);
  std::printf("  samples  every %.3g world units of travel at most (%s); %s samples\n", c.spacing,
              sc.settings.coordination_spacing > 0 ? "coordination_spacing"
                                                   : "a tenth of the smallest robot's side",
              c.dims.c_str());
  std::printf("  cells    free only if every pair is apart over the cell's whole box (%s); "
              "%lld of %.0f free\n",
              c.test == coordination::collision_test::polygons ? "exact polygons"
                                                               : "bounding circles",
              static_cast<long long>(c.free_neurons), c.cells);
  std::printf("  field    %lld wavefronts, %s stepper, neighbourhood k<=%d (%d neighbours: %s "
              "in one step); diagram %.3f s, field %.3f s\n",
              static_cast<long long>(c.result.wavefronts), std::string(to_string(mode)).c_str(),
              c.order, tools::neighbourhood_slots(k, c.order),
              c.order == 1 ? "one robot advances"
                           : ("up to " + std::to_string(c.order) + " robots advance").c_str(),
              c.build_seconds, c.field_seconds);
  const coordination::schedule_result& s = c.schedule;
  if (s.status != coordination::outcome::found) {
    std::printf("  schedule none: %s\n", s.why.c_str());
    std::fprintf(stderr, "wenn: no coordinated schedule: %s\n", s.why.c_str());
    return exit_no_path;
  }

  const index_t T = s.length();
  for (int a = 0; a < k; ++a) {
    // Waiting: steps before its arrival at which the robot stays where it is.
    index_t arrival = 0, waits = 0;
    const index_t last = c.paths[static_cast<std::size_t>(a)].size() - 1;
    for (index_t t = 1; t < T; ++t) {
      const index_t prev = s.steps[static_cast<std::size_t>((t - 1) * k + a)];
      const index_t now = s.steps[static_cast<std::size_t>(t * k + a)];
      if (prev == last) break;
      arrival = t;
      if (now == prev) ++waits;
    }
    std::printf("  %-8s path %.4g world units, %lld samples; waits %lld steps, arrives at step "
                "%lld\n",
                coordination::robot_name(a).c_str(), c.paths[static_cast<std::size_t>(a)].length(),
                static_cast<long long>(last + 1), static_cast<long long>(waits),
                static_cast<long long>(arrival));
  }
  std::printf("  makespan %lld steps, each moving a robot at most one sample along its path\n",
              static_cast<long long>(T - 1));
  return exit_ok;
}

} // namespace wenn::cli
