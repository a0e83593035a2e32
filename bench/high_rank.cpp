// The engine at high rank against its floor (issue 24): on a field of k dimensions with
// the full neighbourhood (3^k - 1 neighbours), the event stepper's run() against a plain
// one-thread queue BFS over the same occupancy that builds its own padded grid, in one
// process, median of R rounds; and the sweep's neuron updates per second at rank 2 and 3.
// The BFS's distances + 1 are checked against the stepper's activations, so both did the
// same work.
//
//   bench_high_rank [--rounds R] [--run-file RUN.h5 --field NAME]
//
// Fields: a random 3-D field (26 neighbours) and a random 4-D field (80 neighbours) of
// about 1e7 neurons, 20 % obstacles, goal at the first free cell; with --run-file, also
// the named field's occupancy and goal from a run file (case 8's coordination field:
// `wenn plan scenarios/case8.ws --mode event --out case8.h5`, field coordination).
#include "wenn/engine/run.hpp"
#include "wenn/runfile/run_file.hpp"
#include "wenn/sapf/setup.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

namespace {

using namespace wenn;
using clock_type = std::chrono::steady_clock;

double seconds_since(clock_type::time_point t) {
  return std::chrono::duration<double>(clock_type::now() - t).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct problem {
  std::string name;
  std::vector<index_t> dims;
  std::vector<std::uint8_t> occupancy; // 1 = obstacle, C order
  index_t goal = 0;
};

problem random_problem(const std::string& name, std::vector<index_t> dims, unsigned seed) {
  problem p{name, dims, {}, 0};
  index_t n = 1;
  for (const auto d : dims) n *= d;
  std::mt19937_64 rng(seed);
  std::bernoulli_distribution blocked(0.2);
  p.occupancy.resize(static_cast<std::size_t>(n));
  for (auto& o : p.occupancy) o = blocked(rng) ? 1 : 0;
  p.occupancy[0] = 0;
  return p;
}

// The floor: distances from the goal over every neighbour within one step on each axis,
// on a grid padded by one blocked cell a side (so no bounds checks), one thread, a
// plain FIFO of 32-bit indices. Returns distance + 1 per neuron of the unpadded grid, 0
// for unreached. Building the padded grid and reading the result back are timed too,
// as the stepper's run() includes its own first pass over the field.
std::vector<std::int32_t> bfs_floor(const problem& p) {
  const int k = static_cast<int>(p.dims.size());
  std::vector<index_t> stride(p.dims.size());
  index_t np = 1;
  for (int a = k - 1; a >= 0; --a) {
    stride[static_cast<std::size_t>(a)] = np;
    np *= p.dims[static_cast<std::size_t>(a)] + 2;
  }
  if (np >= (index_t{1} << 32)) {
    std::fprintf(stderr, "bench_high_rank: %s: too large for 32-bit indices\n", p.name.c_str());
    std::exit(2);
  }
  // Unpadded neuron i in C order sits at padded index base + (the last axis's run):
  // walk the rows of the last axis, each a contiguous run in both grids.
  const index_t row = p.dims.back();
  auto for_each_row = [&](auto f) {
    std::vector<index_t> c(p.dims.size(), 0);
    for (index_t i = 0; i < static_cast<index_t>(p.occupancy.size()); i += row) {
      index_t q = 1; // the last axis's padding
      for (int a = 0; a + 1 < k; ++a)
        q += (c[static_cast<std::size_t>(a)] + 1) * stride[static_cast<std::size_t>(a)];
      f(i, q);
      for (int a = k - 2; a >= 0; --a) {
        if (++c[static_cast<std::size_t>(a)] < p.dims[static_cast<std::size_t>(a)]) break;
        c[static_cast<std::size_t>(a)] = 0;
      }
    }
  };
  // dist: 0 unreached and free, -1 blocked (the padding too), else distance + 1.
  std::vector<std::int32_t> dist(static_cast<std::size_t>(np), -1);
  for_each_row([&](index_t i, index_t q) {
    for (index_t x = 0; x < row; ++x)
      dist[static_cast<std::size_t>(q + x)] = p.occupancy[static_cast<std::size_t>(i + x)] ? -1 : 0;
  });
  std::vector<std::int64_t> offsets;
  int total = 1;
  for (int a = 0; a < k; ++a) total *= 3;
  for (int m = 0; m < total; ++m) {
    std::int64_t off = 0;
    int r = m;
    for (int a = 0; a < k; ++a) {
      off += (r % 3 - 1) * stride[static_cast<std::size_t>(a)];
      r /= 3;
    }
    if (off != 0) offsets.push_back(off);
  }
  std::vector<std::uint32_t> queue;
  queue.reserve(p.occupancy.size());
  index_t g = 0;
  for_each_row([&](index_t i, index_t q) {
    if (p.goal >= i && p.goal < i + row) g = q + (p.goal - i);
  });
  dist[static_cast<std::size_t>(g)] = 1;
  queue.push_back(static_cast<std::uint32_t>(g));
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const std::int64_t i = queue[head];
    const std::int32_t next = dist[static_cast<std::size_t>(i)] + 1;
    for (const std::int64_t off : offsets) {
      const auto j = static_cast<std::size_t>(i + off);
      if (dist[j] != 0) continue;
      dist[j] = next;
      queue.push_back(static_cast<std::uint32_t>(j));
    }
  }
  std::vector<std::int32_t> out(p.occupancy.size());
  for_each_row([&](index_t i, index_t q) {
    for (index_t x = 0; x < row; ++x)
      out[static_cast<std::size_t>(i + x)] = std::max(0, dist[static_cast<std::size_t>(q + x)]);
  });
  return out;
}

// One event run over the whole neighbourhood: the seconds of run() alone, and the field's
// activations.
double event_run(const problem& p, int threads, std::vector<std::int32_t>* activation) {
  sapf::sapf_field f(shape(p.dims), static_cast<int>(p.dims.size()));
  sapf::map_cspace(f, p.occupancy, p.goal);
  const execution_context ctx(threads);
  run_options opt;
  opt.mode = stepper_mode::event;
  const auto t0 = clock_type::now();
  run(f, ctx, opt);
  const double s = seconds_since(t0);
  if (activation) activation->assign(f.activation().begin(), f.activation().end());
  return s;
}

void compare(const problem& p, int rounds) {
  index_t free = 0;
  for (const auto o : p.occupancy) free += o == 0;
  std::vector<double> floor_s, e1, e2;
  std::vector<std::int32_t> expect, got;
  for (int r = 0; r < rounds; ++r) {
    auto t0 = clock_type::now();
    expect = bfs_floor(p);
    floor_s.push_back(seconds_since(t0));
    e1.push_back(event_run(p, 1, r == 0 ? &got : nullptr));
    e2.push_back(event_run(p, 2, nullptr));
    if (r == 0 && got != expect) {
      std::fprintf(stderr, "bench_high_rank: %s: the event stepper's field differs from the BFS\n",
                   p.name.c_str());
      std::exit(1);
    }
  }
  std::string dims;
  for (const auto d : p.dims) dims += (dims.empty() ? "" : " x ") + std::to_string(d);
  const double fl = median(floor_s), a = median(e1), b = median(e2);
  std::printf("| %s | %s | %lld | %.3f | %.3f (%.2fx) | %.3f (%.2fx) |\n", p.name.c_str(),
              dims.c_str(), static_cast<long long>(free), fl, a, a / fl, b, b / fl);
}

// Sweep cycles over an open field: updates per second (every neuron every cycle).
void sweep_rate(const std::string& name, std::vector<index_t> dims, int order, index_t cycles,
                int rounds) {
  problem p = random_problem(name, dims, 5);
  std::fill(p.occupancy.begin(), p.occupancy.end(), 0);
  for (const int threads : {1, 2}) {
    std::vector<double> rate;
    for (int r = 0; r < rounds; ++r) {
      sapf::sapf_field f(shape(p.dims), order);
      sapf::map_cspace(f, p.occupancy, p.goal);
      const execution_context ctx(threads);
      run_options opt;
      opt.mode = stepper_mode::sweep;
      opt.max_cycles = cycles;
      const auto t0 = clock_type::now();
      const run_result res = run(f, ctx, opt);
      rate.push_back(static_cast<double>(res.neuron_updates) / seconds_since(t0));
    }
    std::printf("| %s | %d | %d | %.1f M updates/s |\n", name.c_str(), order, threads,
                median(rate) / 1e6);
  }
}

} // namespace

int main(int argc, char** argv) {
  int rounds = 3;
  std::string run_file, field_name;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--rounds" && i + 1 < argc) {
      rounds = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--run-file" && i + 1 < argc) {
      run_file = argv[++i];
    } else if (a == "--field" && i + 1 < argc) {
      field_name = argv[++i];
    } else {
      std::fprintf(stderr,
                   "usage: bench_high_rank [--rounds R] [--run-file RUN.h5 --field NAME]\n");
      return 2;
    }
  }
  std::printf("| field | dims | free neurons | BFS floor, 1 thread (s) | event run(), 1 thread "
              "(s, x floor) | event run(), 2 threads (s, x floor) |\n|---|---|---|---|---|---|\n");
  if (!run_file.empty()) {
    const run_file_reader rd(run_file);
    const field_data d = rd.read_field(field_name.empty() ? "coordination" : field_name);
    problem p{run_file + ":" + (field_name.empty() ? "coordination" : field_name), {}, {}, 0};
    p.dims.assign(d.meta.dims.begin(), d.meta.dims.end());
    p.occupancy.assign(d.occupancy.begin(), d.occupancy.end());
    p.goal = shape(p.dims).linear(d.meta.goal);
    compare(p, rounds);
  }
  compare(random_problem("random 3-D", {215, 215, 216}, 1), rounds);
  compare(random_problem("random 4-D", {56, 56, 56, 56}, 2), rounds);
  std::printf("\n| sweep field | order | threads | rate |\n|---|---|---|---|\n");
  sweep_rate("2-D 2048 x 2048", {2048, 2048}, 1, 40, rounds);
  sweep_rate("3-D 160 x 160 x 160", {160, 160, 160}, 3, 20, rounds);
  return 0;
}
