// The coordination phase of `wenn plan` (section 4.6.3, docs/PLANNING.md "Coordination").
#include "coordinate.hpp"

#include "commands.hpp"
#include "progress.hpp"
#include "wenn/tools/memory.hpp"

#include "wenn/sapf/setup.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace wenn::cli {
namespace {

using clock = std::chrono::steady_clock;

double seconds_since(clock::time_point t) {
  return std::chrono::duration<double>(clock::now() - t).count();
}

double wrapped(double theta) {
  const double two_pi = 2 * std::numbers::pi;
  double t = std::fmod(theta, two_pi);
  if (t < 0) t += two_pi;
  return t >= two_pi ? 0.0 : t;
}

constexpr const char* coordination_motion =
    "each robot along its own path (the motion of its holonomic or carlike path), from its "
    "sample at one step to its sample at the next at a uniform rate; all robots at once";

} // namespace

double coordination_spacing(const scenario::scenario& sc) {
  if (sc.settings.coordination_spacing > 0) return sc.settings.coordination_spacing;
  std::vector<geometry::polygon> robots;
  for (const auto& r : sc.robots) {
    geometry::polygon p;
    for (const auto& v : r.vertices) p.emplace_back(v.x, v.y);
    robots.push_back(std::move(p));
  }
  return coordination::default_spacing(robots);
}

int coordinate(run_file_writer& writer, const scenario::scenario& sc,
               const std::vector<coordination::robot_path>& paths, stepper_mode mode,
               const execution_context& ctx, const std::string& max_memory) {
  const int k = static_cast<int>(paths.size());
  const auto test = sc.settings.coordination == "polygons" ? coordination::collision_test::polygons
                                                           : coordination::collision_test::circles;
  const double spacing = coordination_spacing(sc);
  std::vector<std::int64_t> path_samples;
  for (const auto& p : paths) path_samples.push_back(static_cast<std::int64_t>(p.size()));
  const std::string dims = dims_text(path_samples);
  // The dense k-dimensional field, refused before anything is allocated when it would
  // not fit: its neurons with every neighbour of the full neighbourhood, the diagram and
  // the schedule's two bytes of reachability a cell.
  const double cells = coordination::diagram_cells(paths);
  try {
    tools::check_memory(
        sc.source + ": the coordination space of " + std::to_string(k) + " robots (" + dims + ")",
        cells,
        tools::field_bytes_per_cell(tools::neighbourhood_slots(k, coordination::field_order(k))) +
            3,
        max_memory);
  } catch (const input_error& e) {
    throw input_error(std::string(e.what()) +
                      "; a larger coordination_spacing gives fewer samples a path");
  }

  spdlog::info("plan: coordination: building the diagram of {} robots ({})", k, dims);
  const auto t0 = clock::now();
  const coordination::diagram d = coordination::build_diagram(paths, test);
  const double build_s = seconds_since(t0);
  const index_t goal = d.grid.size() - 1;

  std::vector<std::string> names;
  for (int a = 0; a < k; ++a) names.push_back(coordination::robot_name(a));
  const std::string axes = axes_text(names);
  field_meta meta =
      make_field_meta(d.grid, d.order, std::string(to_string(mode)), ctx.threads(), goal, axes);
  meta.start = std::vector<std::int64_t>(static_cast<std::size_t>(k), 0);
  meta.first_centre.assign(static_cast<std::size_t>(k), 0.0); // an axis counts samples

  spdlog::info("plan: coordination: simulating the field");
  const auto t1 = clock::now();
  sapf::sapf_field f(d.grid, d.order); // any d.order robots may advance at once
  const auto ran = run_into_file(f, writer, "coordination", meta, d.occupancy, goal, mode, ctx);
  if (!ran) return exit_interrupted;
  const run_result& res = *ran;
  const index_t free = free_cells(d.occupancy);
  const double field_s = seconds_since(t1);
  const coordination::schedule_result s = coordination::schedule(d, f.activation());

  for (int a = 0; a < k; ++a) {
    const auto& p = paths[static_cast<std::size_t>(a)];
    std::vector<double> rows;
    for (index_t i = 0; i < p.size(); ++i) {
      const auto& q = p.sample(i);
      rows.insert(rows.end(), {q.position.x(), q.position.y(), wrapped(q.theta)});
    }
    writer.write_path(coordination::robot_name(a), "coordination", rows,
                      {{"motion", "along the robot's path, the samples of the coordination "
                                  "space's axis for this robot"},
                       {"reference_step", std::to_string(p.reference_step())},
                       {"point_step", std::to_string(p.point_step())}});
  }

  std::printf("wenn plan: %s, coordination of %d robots (section 4.6.3)\n", sc.source.c_str(), k);
  std::printf("  samples  every %.3g world units of travel at most (%s); %s samples\n", spacing,
              sc.settings.coordination_spacing > 0 ? "coordination_spacing"
                                                   : "a tenth of the smallest robot's side",
              dims.c_str());
  std::printf("  cells    free only if every pair is apart over the cell's whole box (%s); "
              "%lld of %.0f free\n",
              test == coordination::collision_test::polygons ? "exact polygons"
                                                             : "bounding circles",
              static_cast<long long>(free), cells);
  std::printf("  field    %lld wavefronts, %s stepper, neighbourhood k<=%d (%d neighbours: up to "
              "%d robots advance in one step); diagram %.3f s, field %.3f s\n",
              static_cast<long long>(res.wavefronts), std::string(to_string(mode)).c_str(), d.order,
              tools::neighbourhood_slots(k, d.order), d.order, build_s, field_s);
  if (s.status != coordination::outcome::found) {
    std::printf("  schedule none: %s\n", s.why.c_str());
    std::fprintf(stderr, "wenn: no coordinated schedule: %s\n", s.why.c_str());
    return exit_no_path;
  }

  const index_t T = s.length();
  std::vector<double> poses, samples;
  for (index_t t = 0; t < T; ++t)
    for (int a = 0; a < k; ++a) {
      const index_t i = s.steps[static_cast<std::size_t>(t * k + a)];
      const auto& q = paths[static_cast<std::size_t>(a)].sample(i);
      poses.insert(poses.end(), {q.position.x(), q.position.y(), wrapped(q.theta)});
      samples.push_back(static_cast<double>(i));
    }
  const auto T64 = static_cast<std::uint64_t>(T), k64 = static_cast<std::uint64_t>(k);
  writer.write_array("schedule", poses, {T64, k64, 3},
                     {{"robots", axes}, {"motion", coordination_motion}}, {{"spacing", spacing}});
  writer.write_array("schedule_samples", samples, {T64, k64}, {{"robots", axes}});

  for (int a = 0; a < k; ++a) {
    // Waiting: steps before its arrival at which the robot stays where it is.
    index_t arrival = 0, waits = 0;
    const index_t last = paths[static_cast<std::size_t>(a)].size() - 1;
    for (index_t t = 1; t < T; ++t) {
      const index_t prev = s.steps[static_cast<std::size_t>((t - 1) * k + a)];
      const index_t now = s.steps[static_cast<std::size_t>(t * k + a)];
      if (prev == last) break;
      arrival = t;
      if (now == prev) ++waits;
    }
    std::printf("  %-8s path %.4g world units, %lld samples; waits %lld steps, arrives at step "
                "%lld\n",
                coordination::robot_name(a).c_str(), paths[static_cast<std::size_t>(a)].length(),
                static_cast<long long>(last + 1), static_cast<long long>(waits),
                static_cast<long long>(arrival));
  }
  std::printf("  makespan %lld steps, each moving a robot at most one sample along its path\n",
              static_cast<long long>(T - 1));
  return exit_ok;
}

} // namespace wenn::cli
