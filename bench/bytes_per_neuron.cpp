// Peak memory per neuron of a whole simulation as the tools run it (tools::simulate,
// the code of `wenn simulate` and `wenn.simulate`), measured in a fresh process:
//   bench_bytes_per_neuron DIMS ORDER MODE THREADS [--out FILE] [--log]
//     DIMS     extents joined by x (4096x4096, 215x215x215, 56x56x56x56)
//     ORDER    neighbourhood order K (1 .. rank)
//     MODE     event or sweep
//     --out    write the run file there (streamed, as `wenn simulate --out`)
//     --log    keep the whole wavefront log in memory, as wenn.simulate hands it back
// The occupancy (20 % obstacles, seed 1, the goal a free neuron near the middle) is the
// user's input and exists before the mark; then the kernel's peak-RSS mark is reset
// (/proc/self/clear_refs) and one line of JSON is printed: the peak RSS growth over
// the neurons, and what the field's own arrays account for.
#include "rss.hpp"

#include "wenn/engine/field.hpp"
#include "wenn/tools/simulate.hpp"

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  if (argc < 5) {
    std::cerr << "usage: bench_bytes_per_neuron DIMS ORDER event|sweep THREADS [--out FILE] "
                 "[--log]\n";
    return 2;
  }
  std::vector<wenn::index_t> dims;
  {
    std::stringstream ss(argv[1]);
    std::string d;
    while (std::getline(ss, d, 'x')) dims.push_back(std::atoll(d.c_str()));
  }
  const int order = std::atoi(argv[2]);
  const std::string mode = argv[3];
  const int threads = std::atoi(argv[4]);
  std::string out;
  bool keep_log = false;
  for (int a = 5; a < argc; ++a) {
    const std::string s = argv[a];
    if (s == "--out" && a + 1 < argc)
      out = argv[++a];
    else if (s == "--log")
      keep_log = true;
    else {
      std::cerr << "unknown argument " << s << "\n";
      return 2;
    }
  }
  if (mode != "event" && mode != "sweep") {
    std::cerr << "mode: event or sweep\n";
    return 2;
  }
  const wenn::shape grid(dims);
  std::vector<std::uint8_t> occ(static_cast<std::size_t>(grid.size()));
  std::mt19937_64 rng(1);
  std::bernoulli_distribution blocked(0.2);
  for (auto& o : occ) o = blocked(rng) ? 1 : 0;
  std::vector<std::int64_t> goal(dims.size());
  for (std::size_t a = 0; a < dims.size(); ++a) goal[a] = dims[a] / 2;
  occ[static_cast<std::size_t>(grid.linear(goal))] = 0;

  wenn::tools::simulation_request rq;
  rq.grid = grid;
  rq.occupancy = occ;
  rq.goal = goal;
  rq.neighbourhood = order;
  rq.mode = mode == "event" ? wenn::stepper_mode::event : wenn::stepper_mode::sweep;
  rq.threads = threads;
  rq.out = out;
  rq.command_line = "bench_bytes_per_neuron";
  rq.source = "bench";
  wenn::tools::reserved_log log;
  if (keep_log) rq.log = &log;

  if (!bench::reset_peak()) {
    std::cerr << "cannot reset the peak RSS (/proc/self/clear_refs)\n";
    return 1;
  }
  const long long before = bench::status_bytes("VmRSS");
  const auto sim = wenn::tools::simulate(rq);
  const long long peak = bench::status_bytes("VmHWM");
  const double n = static_cast<double>(grid.size());
  const auto& f = sim->field;
  // What the field's arrays are, per neuron: x, the weights (one connection), the inputs.
  const double field_bytes =
      static_cast<double>(sizeof(wenn::sapf::activation) + 2 * sizeof(wenn::sapf::input)) +
      static_cast<double>(f.weight_bytes().size()) / n;
  std::printf("{\"dims\": \"%s\", \"neurons\": %.0f, \"order\": %d, \"neighbours\": %d, "
              "\"mode\": \"%s\", \"threads\": %d, \"out\": %s, \"log\": %s, "
              "\"wavefronts\": %lld, \"bytes_per_neuron\": %.2f, \"field_arrays\": %.2f}\n",
              argv[1], n, order, f.connectivity(), mode.c_str(), threads,
              out.empty() ? "false" : "true", keep_log ? "true" : "false",
              static_cast<long long>(sim->result.wavefronts),
              static_cast<double>(peak - before) / n, field_bytes);
  return 0;
}
