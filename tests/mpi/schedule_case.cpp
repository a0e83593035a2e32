// `wenn plan`'s coordination solver over MPI ranks (tools::slab_solver) against one
// process, on random diagrams (fixed seeds): every rank makes the same random diagram,
// solves it over the ranks with each stepper and with backing up on and off, and compares
// the schedule over cells with schedule() over the whole diagram in this process, every
// field of it, and the field's wavefront count and free cells with a run of the whole.
// Exit 0 when all agree; otherwise rank 0 names the first seed that differs and exits 1.
//
//   mpirun -np K schedule_case [FIRST_SEED] [CASES]
#include "../models/coordination/random_diagrams.hpp"
#include "wenn/engine/execution.hpp"
#include "wenn/engine/run.hpp"
#include "wenn/mpi/communicator.hpp"
#include "wenn/sapf/setup.hpp"
#include "wenn/tools/simulate_mpi.hpp"

#include <spdlog/spdlog.h>

#include <cstdio>
#include <cstdlib>
#include <string>

using namespace wenn;

namespace {

std::string differs(const coordination::schedule_result& a,
                    const coordination::schedule_result& b) {
  if (a.status != b.status) return "status";
  if (a.robots != b.robots) return "robots";
  if (a.why != b.why) return "why";
  if (a.steps != b.steps) return "steps";
  if (a.backs != b.backs) return "backs";
  if (a.robots_count != b.robots_count) return "robots_count";
  return {};
}

} // namespace

int main(int argc, char** argv) {
  mpi::session session(argc, argv);
  spdlog::set_level(spdlog::level::warn); // the solver's info lines, a case at a time
  const mpi::communicator comm;
  const std::uint64_t first = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 1;
  const int cases = argc > 2 ? std::atoi(argv[2]) : 200;
  const execution_context ctx(1);
  const auto solver = tools::slab_solver(comm, nullptr, [](const std::exception&) { return 4; });
  int outcomes[5] = {};
  index_t backs = 0;
  for (int c = 0; c < cases; ++c) {
    const std::uint64_t seed = first + static_cast<std::uint64_t>(c);
    std::mt19937_64 rng(seed);
    const int k = 2 + static_cast<int>(seed % 3);
    const coordination::diagram_plan plan = test::random_plan(k, rng);
    const int order =
        1 + static_cast<int>(rng() % static_cast<std::uint64_t>(coordination::field_order(k)));
    // One process: the whole diagram, its field and schedule().
    coordination::diagram whole = coordination::build_diagram(plan, order);
    sapf::sapf_field f(whole.grid, whole.order);
    sapf::map_cspace(f, whole.occupancy, whole.grid.size() - 1);
    const run_result one = run(f, ctx, run_options{});
    for (const bool back_up : {false, true})
      for (const stepper_mode mode : {stepper_mode::event, stepper_mode::sweep}) {
        const auto reference = coordination::schedule(whole, f.activation(), back_up);
        coordination::diagram frame = coordination::diagram_frame(plan, order);
        tools::coordination_group G;
        G.axes = "case";
        G.field_name = "coordination";
        G.meta = make_field_meta(frame.grid, frame.order, std::string(to_string(mode)), 1,
                                 frame.grid.size() - 1, "case");
        tools::group_field_options o;
        o.mode = mode;
        o.ctx = &ctx;
        o.back_up = back_up;
        o.space = "case " + std::to_string(seed);
        const auto got = solver.solve(G, frame, o);
        std::string what = differs(got, reference);
        if (what.empty() && G.result.wavefronts != one.wavefronts) what = "wavefronts";
        if (what.empty() && G.free_neurons != tools::free_cells(whole.occupancy))
          what = "free cells";
        if (!what.empty()) {
          if (comm.rank() == 0)
            std::fprintf(
                stderr, "schedule_case: seed %llu, %s, back_up %s, %d ranks: the %s differ\n",
                static_cast<unsigned long long>(seed), std::string(to_string(mode)).c_str(),
                back_up ? "on" : "off", comm.size(), what.c_str());
          return 1;
        }
        ++outcomes[static_cast<int>(reference.status)];
        backs += reference.backs > 0;
      }
  }
  if (comm.rank() == 0)
    std::printf("schedule_case: %d diagrams x 4 over %d ranks agree: %d found, %d start "
                "collides, %d goal collides, %d blocked, %d must back up; %lld backing up\n",
                cases, comm.size(), outcomes[0], outcomes[1], outcomes[2], outcomes[3], outcomes[4],
                static_cast<long long>(backs));
  return 0;
}
