// A field for the MPI tests (tests/mpi/CMakeLists.txt): random, from a spec, or one field
// of a run file (case 8's coordination field), run as one process (tools::simulate, the
// run-file writer of every other run) or, under mpirun, over the ranks
// (tools::simulate_slabs), into a run file. The tests compare the two files.
//
//   field_case --dims 30,20,5 --periodic 0,1,0 --k 2 --mode event --density 0.3 --seed 5
//              --threads 1 --out F.h5
//   field_case --from RUN.h5 --field coordination --mode event --out F.h5
#include "wenn/mpi/communicator.hpp"
#include "wenn/runfile/run_file.hpp"
#include "wenn/tools/simulate.hpp"
#include "wenn/tools/simulate_mpi.hpp"

#include <cstdio>
#include <cstdlib>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

using namespace wenn;

namespace {

std::vector<std::int64_t> numbers(const std::string& text) {
  std::vector<std::int64_t> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(std::stoll(item));
  return out;
}

} // namespace

int main(int argc, char** argv) {
  std::optional<mpi::session> session;
  if (mpi::launched_by_mpirun()) session.emplace(argc, argv);
  std::string dims_text, periodic_text, from, field_name = "map", mode = "event", out;
  int k = 1, threads = 1;
  double density = 0.2;
  std::uint64_t seed = 1;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--dims")
      dims_text = v;
    else if (a == "--periodic")
      periodic_text = v;
    else if (a == "--k")
      k = std::stoi(v);
    else if (a == "--mode")
      mode = v;
    else if (a == "--density")
      density = std::stod(v);
    else if (a == "--seed")
      seed = std::stoull(v);
    else if (a == "--threads")
      threads = std::stoi(v);
    else if (a == "--from")
      from = v;
    else if (a == "--field")
      field_name = v;
    else if (a == "--out")
      out = v;
    else {
      std::fprintf(stderr, "field_case: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  try {
    std::vector<index_t> dims;
    std::vector<bool> periodic;
    std::vector<std::uint8_t> occupancy;
    std::vector<std::int64_t> goal;
    if (!from.empty()) {
      const run_file_reader r(from);
      const field_data d = r.read_field(field_name);
      dims.assign(d.meta.dims.begin(), d.meta.dims.end());
      for (const auto p : d.meta.periodic) periodic.push_back(p != 0);
      k = static_cast<int>(d.meta.neighbourhood_order);
      occupancy = d.occupancy;
      goal = d.meta.goal;
    } else {
      for (const auto d : numbers(dims_text)) dims.push_back(d);
      for (const auto p : numbers(periodic_text)) periodic.push_back(p != 0);
      index_t n = 1;
      for (const auto d : dims) n *= d;
      std::mt19937_64 rng(seed);
      std::bernoulli_distribution wall(density);
      occupancy.resize(static_cast<std::size_t>(n));
      for (auto& o : occupancy) o = wall(rng) ? 1 : 0;
      const index_t g = std::uniform_int_distribution<index_t>(0, n - 1)(rng);
      occupancy[static_cast<std::size_t>(g)] = 0;
      const shape sh(dims, periodic);
      goal.resize(dims.size());
      sh.coords(g, goal);
    }
    tools::simulation_request rq;
    rq.grid = shape(dims, periodic);
    rq.occupancy = occupancy;
    rq.goal = goal;
    rq.neighbourhood = k;
    rq.mode = mode == "sweep" ? stepper_mode::sweep : stepper_mode::event;
    rq.threads = threads;
    rq.out = out;
    rq.command_line = "field_case"; // the same in every run compared
    rq.source = "field_case";
    if (session && mpi::communicator().size() > 1) {
      const auto sim = tools::simulate_slabs(rq, nullptr, mpi::communicator(), nullptr,
                                             [](const std::exception&) { return 1; });
      if (mpi::communicator().rank() == 0)
        std::printf("%lld wavefronts over %d ranks; rank 0: %lld halo messages, %lld bytes\n",
                    static_cast<long long>(sim->result.wavefronts), mpi::communicator().size(),
                    static_cast<long long>(sim->stats.messages),
                    static_cast<long long>(sim->stats.bytes));
    } else {
      const auto sim = tools::simulate(rq);
      std::printf("%lld wavefronts in one process\n",
                  static_cast<long long>(sim->result.wavefronts));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "field_case: %s\n", e.what());
    return 2;
  }
  return 0;
}
