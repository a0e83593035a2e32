// Issue 5: the scaling study. Time against N for both steppers (1 and 2 threads) on
// 2-D square fields and 3-D fields with a periodic last axis (theta), three obstacle
// densities, against a plain queue BFS; the run file's writing cost for the event
// stepper; the machine's 2-thread ceilings (compute and memory streaming) measured in
// the same process, at the start and at the end. Writes one CSV (see write_header).
//
//   bench_scaling [--quick] [--out scaling.csv] [--limit-s 60] [--deadline-s S] [--theta 18] [--tmp
//   DIR] [--point SIDE DENSITY] [--no-sweep]
//   bench_scaling --memory event|sweep|bfs|field SIDE DENSITY [threads]
//
// --point measures one 2-D SIDE x SIDE field at one density (BFS, event, sweep, write)
// and skips the 3-D series: the quick loop for working on one size. --no-sweep leaves
// the sweep out.
//
// The second form is one fresh-process peak-RSS measurement on a SIDE x SIDE field, the
// same method as bench_memory (which is fixed at 1024 x 1024): reset VmHWM, allocate and
// run only the named thing, print (VmHWM - VmRSS before) / N. The sweep is stopped by a
// cycle budget of 64 cycles there: its buffers are all allocated in the first cycle, only
// the (small) wavefront lists grow after.
//
// Timing: run() alone (map_cspace before each repetition, untimed); the BFS includes its
// distance reset. Every stepper result is checked against the BFS (activation = d + 1 on
// reachable neurons, 0 elsewhere), outside the timed region.
#include "grid.hpp"
#include "rss.hpp"
#include "threads.hpp"

#include "wenn/engine/execution.hpp"
#include "wenn/engine/run.hpp"
#include "wenn/runfile/run_file.hpp"
#include "wenn/sapf/setup.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <numeric>
#include <random>
#include <string>
#include <thread>
#include <unistd.h>
#include <vector>

namespace {

using clock_type = std::chrono::steady_clock;
using i64 = std::int64_t;

double seconds(clock_type::duration d) {
  return std::chrono::duration<double>(d).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

template <class T>
void keep(const T* p) {
  asm volatile("" : : "r"(p) : "memory");
}

// ---------------------------------------------------------------------------------------
// Problems: dims = {a, b} (2-D) or {a, b, theta} (3-D, last axis periodic), C-order.

struct problem {
  std::vector<i64> dims;
  bool three_d = false;
  double density = 0;
  i64 n = 0;
  std::vector<std::uint8_t> occ;
  i64 goal = -1;
  std::vector<i64> goal_coords;
  std::string dims_text() const {
    std::string s;
    for (std::size_t k = 0; k < dims.size(); ++k) {
      if (k) s.push_back('x');
      s.append(std::to_string(dims[k]));
    }
    return s;
  }
};

/// Uniform random obstacles (std::mt19937_64(seed), 53-bit uniforms as grid.hpp), goal
/// at the centre, the 3x3 (3x3x3 in 3-D, theta wrapping) around it cleared.
problem make_problem(std::vector<i64> dims, bool three_d, double density, std::uint64_t seed = 1) {
  problem p;
  p.dims = std::move(dims);
  p.three_d = three_d;
  p.density = density;
  p.n = 1;
  for (auto d : p.dims) p.n *= d;
  p.occ.resize(static_cast<std::size_t>(p.n));
  std::mt19937_64 rng(seed);
  for (auto& o : p.occ) {
    const double u = static_cast<double>(rng() >> 11) * 0x1p-53;
    o = u < density ? 1 : 0;
  }
  const i64 A = p.dims[0], B = p.dims[1], T = three_d ? p.dims[2] : 1;
  const i64 ca = A / 2, cb = B / 2, ct = T / 2;
  for (i64 da = -1; da <= 1; ++da)
    for (i64 db = -1; db <= 1; ++db)
      for (i64 dt = three_d ? -1 : 0; dt <= (three_d ? 1 : 0); ++dt) {
        const i64 a = ca + da, b = cb + db, t = ((ct + dt) % T + T) % T;
        if (a < 0 || a >= A || b < 0 || b >= B) continue;
        p.occ[static_cast<std::size_t>((a * B + b) * T + t)] = 0;
      }
  p.goal = (ca * B + cb) * T + ct;
  p.goal_coords = three_d ? std::vector<i64>{ca, cb, ct} : std::vector<i64>{ca, cb};
  return p;
}

/// The 2-D floor is bench::bfs_grid (grid.hpp) with this study's sides.
i64 bfs2d(const std::uint8_t* occ, std::int32_t* dist, std::vector<i64>& q, i64 A, i64 B,
          i64 goal) {
  return bench::bfs_grid(occ, dist, q, A, B, goal);
}

/// The same in 3-D with 6-neighbours, the last axis (theta, T >= 3) wrapping.
i64 bfs3d(const std::uint8_t* occ, std::int32_t* dist, std::vector<i64>& q, i64 A, i64 B, i64 T,
          i64 goal) {
  const i64 cells = A * B * T;
  const i64 BT = B * T;
  for (i64 i = 0; i < cells; ++i) dist[i] = -1;
  q.clear();
  q.push_back(goal);
  dist[goal] = 0;
  std::size_t head = 0;
  while (head < q.size()) {
    const i64 i = q[head++];
    const i64 a = i / BT;
    const i64 r = i % BT;
    const i64 b = r / T;
    const i64 t = r % T;
    const std::int32_t nd = dist[i] + 1;
    auto visit = [&](i64 j) {
      if (!occ[j] && dist[j] < 0) {
        dist[j] = nd;
        q.push_back(j);
      }
    };
    if (a > 0) visit(i - BT);
    if (b > 0) visit(i - T);
    visit(t > 0 ? i - 1 : i + T - 1);
    visit(t < T - 1 ? i + 1 : i - T + 1);
    if (b < B - 1) visit(i + T);
    if (a < A - 1) visit(i + BT);
  }
  return static_cast<i64>(q.size());
}

i64 run_bfs(const problem& p, std::vector<std::int32_t>& dist, std::vector<i64>& q) {
  return p.three_d ? bfs3d(p.occ.data(), dist.data(), q, p.dims[0], p.dims[1], p.dims[2], p.goal)
                   : bfs2d(p.occ.data(), dist.data(), q, p.dims[0], p.dims[1], p.goal);
}

wenn::shape shape_of(const problem& p) {
  if (p.three_d) return wenn::shape({p.dims[0], p.dims[1], p.dims[2]}, {false, false, true});
  return wenn::shape({p.dims[0], p.dims[1]});
}

bool matches(const wenn::sapf::sapf_field& f, const std::vector<std::int32_t>& d) {
  const auto x = f.activation();
  for (std::size_t i = 0; i < d.size(); ++i)
    if (x[i] != (d[i] < 0 ? 0 : d[i] + 1)) return false;
  return true;
}

// ---------------------------------------------------------------------------------------
// Ceiling probes (as bench_field.cpp): the same total work on 1 thread, or in halves over
// the calling thread and one std::thread.

using bench::split_run;

[[gnu::noinline]] std::uint64_t xorshift_loop(std::uint64_t x, i64 n) {
  x |= 1;
  for (i64 i = 0; i < n; ++i) {
    x ^= x << 13;
    x ^= x >> 7;
    x ^= x << 17;
  }
  return x;
}

[[gnu::noinline]] std::uint64_t sum_range(const std::uint64_t* p, i64 n) {
  std::uint64_t s = 0;
  for (i64 i = 0; i < n; ++i) s += p[i];
  return s;
}

// ---------------------------------------------------------------------------------------

FILE* csv = nullptr;

void write_header() {
  // record: run | write | ceiling | stop | check
  //   run     one series point: time_s = median of reps (min_s the fastest)
  //   write   event stepper, 1 thread, with a run_file_writer: time_s = run() with the
  //           field_writer as sink + finish + commit (writer construction and begin_field
  //           included), field_s = the same run() without a sink (median of its own reps,
  //           measured back to back), extra = finish+commit alone
  //   ceiling method compute|stream, threads 1|2, time_s = median; extra = GB/s (stream)
  //   stop    the sweep series stopped before this N: extra = the estimated seconds
  std::fprintf(csv, "record,dim,dims,N,density,method,threads,reps,time_s,min_s,field_s,cycles,"
                    "updates,active,reachable,extra,phase\n");
}

void row(const char* record, const problem* p, i64 N, const std::string& method, int threads,
         int reps, double t, double tmin, double field_s, i64 cycles, i64 updates, i64 active,
         i64 reachable, double extra, const char* phase = "") {
  std::fprintf(csv, "%s,%s,%s,%lld,%.2f,%s,%d,%d,%.6g,%.6g,%.6g,%lld,%lld,%lld,%lld,%.6g,%s\n",
               record, p ? (p->three_d ? "3d" : "2d") : "", p ? p->dims_text().c_str() : "",
               static_cast<long long>(N), p ? p->density : 0.0, method.c_str(), threads, reps, t,
               tmin, field_s, static_cast<long long>(cycles), static_cast<long long>(updates),
               static_cast<long long>(active), static_cast<long long>(reachable), extra, phase);
  std::fflush(csv);
}

void ceilings(const char* phase, bool quick) {
  const i64 compute_iters = (i64{1} << 25) * (quick ? 4 : 16); // ~0.25 / 1 s on 1 thread
  const i64 stream_words = (i64{256} << 20) / 8;               // 256 MiB
  static std::vector<std::uint64_t> a;
  if (a.empty()) {
    a.resize(static_cast<std::size_t>(stream_words));
    std::iota(a.begin(), a.end(), std::uint64_t{1});
  }
  const int reps = quick ? 3 : 5;
  for (int threads : {1, 2}) {
    std::vector<double> t;
    for (int r = 0; r < reps; ++r) {
      const auto t0 = clock_type::now();
      auto out = split_run(threads, compute_iters, [](i64 b, i64 e) {
        return xorshift_loop(static_cast<std::uint64_t>(b) + 0x9e3779b97f4a7c15ULL, e - b);
      });
      keep(out.data());
      t.push_back(seconds(clock_type::now() - t0));
    }
    const double m = median(t);
    row("ceiling", nullptr, 0, "compute", threads, reps, m, *std::min_element(t.begin(), t.end()),
        0, 0, compute_iters, 0, 0, 0, phase);
    std::printf("ceiling %-6s compute %d thread%s: %.3f s\n", phase, threads,
                threads == 1 ? " " : "s", m);
  }
  for (int threads : {1, 2}) {
    std::vector<double> t;
    for (int r = 0; r < reps * 2; ++r) {
      const auto t0 = clock_type::now();
      auto out = split_run(threads, stream_words,
                           [](i64 b, i64 e) { return sum_range(a.data() + b, e - b); });
      keep(out.data());
      t.push_back(seconds(clock_type::now() - t0));
    }
    const double m = median(t);
    const double gbs = static_cast<double>(stream_words) * 8 / m * 1e-9;
    row("ceiling", nullptr, 0, "stream", threads, reps * 2, m,
        *std::min_element(t.begin(), t.end()), 0, 0, stream_words * 8, 0, 0, gbs, phase);
    std::printf("ceiling %-6s stream  %d thread%s: %.4f s, %.2f GB/s\n", phase, threads,
                threads == 1 ? " " : "s", m, gbs);
  }
  std::fflush(stdout);
}

int reps_for(i64 n, bool quick) {
  if (quick) return n <= 100000 ? 3 : 1;
  return n <= 100000 ? 5 : (n <= 1000000 ? 3 : 1);
}

/// The BFS, event and write series take at least 3 repetitions (medians) outside --quick:
/// at the largest sizes, where the targets are read, one run on this VM can be 50 % off.
/// Their runs are seconds; the sweep's are minutes there.
int reps_fast(i64 n, bool quick) {
  return quick ? reps_for(n, quick) : std::max(3, reps_for(n, quick));
}

struct options {
  bool quick = false;
  double limit_s = 60;   ///< the sweep series stop when the next run is estimated above this
  double deadline_s = 0; ///< > 0: start no sweep run after this many seconds of the study
  i64 theta = 18;
  std::filesystem::path tmp = std::filesystem::temp_directory_path();
  i64 point_side = 0; ///< > 0: only this 2-D side (--point)
  double point_density = 0;
  bool sweep = true; ///< --no-sweep: false
};

struct series_state {
  double last_t = -1;
  i64 last_n = 0;
  bool stopped = false;
};

const auto study_start = clock_type::now();

void fail(const std::string& what) {
  std::fprintf(stderr, "bench_scaling: %s\n", what.c_str());
  std::exit(1);
}

/// One size of one density: BFS, event and sweep on 1 and 2 threads, the write cost.
void measure(const problem& p, const options& o, const wenn::execution_context& ctx1,
             const wenn::execution_context& ctx2, std::map<std::string, series_state>& sweeps) {
  const int reps = reps_fast(p.n, o.quick);
  const int sweep_reps = reps_for(p.n, o.quick);
  std::vector<std::int32_t> ref(static_cast<std::size_t>(p.n)), dist(static_cast<std::size_t>(p.n));
  std::vector<i64> q;
  q.reserve(static_cast<std::size_t>(p.n));
  const i64 reachable = run_bfs(p, ref, q);
  std::int32_t maxd = 0;
  for (auto d : ref) maxd = std::max(maxd, d);
  std::printf("%s %-14s N=%-9lld density=%.2f reachable=%lld diameter(max BFS dist)=%d reps=%d\n",
              p.three_d ? "3d" : "2d", p.dims_text().c_str(), static_cast<long long>(p.n),
              p.density, static_cast<long long>(reachable), maxd, reps);

  {
    std::vector<double> t;
    for (int r = 0; r < reps; ++r) {
      const auto t0 = clock_type::now();
      const i64 n = run_bfs(p, dist, q);
      keep(dist.data());
      t.push_back(seconds(clock_type::now() - t0));
      if (n != reachable) fail("BFS not repeatable");
    }
    const double m = median(t);
    row("run", &p, p.n, "bfs", 1, reps, m, *std::min_element(t.begin(), t.end()), 0, maxd + 1,
        reachable, reachable, reachable, 0);
    std::printf("   bfs     1t  %10.4f s  %7.2f ns/neuron\n", m,
                m * 1e9 / static_cast<double>(p.n));
  }

  wenn::sapf::sapf_field f(shape_of(p), 1);
  auto one_run = [&](wenn::stepper_mode mode, const wenn::execution_context& ctx,
                     wenn::wavefront_sink* sink, wenn::run_result& r) {
    wenn::sapf::map_cspace(f, p.occ, p.goal);
    wenn::run_options opt;
    opt.mode = mode;
    opt.sink = sink;
    const auto t0 = clock_type::now();
    r = wenn::run(f, ctx, opt);
    keep(f.activation().data());
    return seconds(clock_type::now() - t0);
  };
  auto check = [&](const wenn::run_result& r, const char* what) {
    if (r.status != wenn::run_status::equilibrium || r.active != reachable ||
        r.wavefronts != maxd + 1 || !matches(f, ref))
      fail(std::string(what) + " differs from the BFS at " + p.dims_text());
  };

  for (const auto mode : {wenn::stepper_mode::event, wenn::stepper_mode::sweep})
    for (const int threads : {1, 2}) {
      const auto& ctx = threads == 1 ? ctx1 : ctx2;
      const std::string name(wenn::to_string(mode));
      if (mode == wenn::stepper_mode::sweep && !o.sweep) continue;
      if (mode == wenn::stepper_mode::sweep) {
        auto& st = sweeps[std::string(p.three_d ? "3d" : "2d") + std::to_string(threads) + "/" +
                          std::to_string(p.density)];
        if (st.stopped) continue;
        const double est =
            st.last_t < 0
                ? 0
                : st.last_t *
                      std::pow(static_cast<double>(p.n) / static_cast<double>(st.last_n), 1.5);
        const double elapsed = seconds(clock_type::now() - study_start);
        if (est > o.limit_s || (o.deadline_s > 0 && elapsed > o.deadline_s)) {
          st.stopped = true;
          row("stop", &p, p.n, name, threads, 0, 0, 0, 0, 0, 0, 0, reachable, est,
              est > o.limit_s ? "estimate" : "deadline");
          std::printf("   %-5s   %dt  stopped: estimated %.1f s > %.0f s%s\n", name.c_str(),
                      threads, est, o.limit_s, est > o.limit_s ? "" : " (study deadline)");
          continue;
        }
      }
      std::vector<double> t;
      wenn::run_result r;
      const int mreps = mode == wenn::stepper_mode::sweep ? sweep_reps : reps;
      for (int k = 0; k < mreps; ++k) {
        t.push_back(one_run(mode, ctx, nullptr, r));
        if (k == 0) check(r, name.c_str());
      }
      const double m = median(t);
      row("run", &p, p.n, name, threads, mreps, m, *std::min_element(t.begin(), t.end()), 0,
          r.cycles_run, r.neuron_updates, r.active, reachable, 0);
      std::printf("   %-5s   %dt  %10.4f s  %7.2f ns/neuron  %6.3f ns/update  %lld cycles\n",
                  name.c_str(), threads, m, m * 1e9 / static_cast<double>(p.n),
                  m * 1e9 / static_cast<double>(r.neuron_updates),
                  static_cast<long long>(r.cycles_run));
      if (mode == wenn::stepper_mode::sweep) {
        auto& st = sweeps[std::string(p.three_d ? "3d" : "2d") + std::to_string(threads) + "/" +
                          std::to_string(p.density)];
        st.last_t = m;
        st.last_n = p.n;
      }
      std::fflush(stdout);
    }

  if (p.three_d) return;
  // The run file's cost: event stepper, 1 thread, without and with the writer, back to
  // back in every repetition (order alternating) so both see the same moment.
  const auto path = o.tmp / ("bench_scaling_" + std::to_string(::getpid()) + ".h5");
  std::vector<double> tf, tw, tc;
  for (int k = 0; k < reps; ++k) {
    auto plain = [&] {
      wenn::run_result r;
      tf.push_back(one_run(wenn::stepper_mode::event, ctx1, nullptr, r));
    };
    auto written = [&] {
      wenn::run_result r;
      const auto t0 = clock_type::now();
      {
        wenn::field_meta meta;
        meta.dims = p.dims;
        meta.periodic = {0, 0};
        meta.neighbourhood = f.hood().describe();
        meta.neighbourhood_order = 1;
        meta.mode = "event";
        meta.threads = 1;
        meta.goal = p.goal_coords;
        meta.axes = "x,y";
        meta.cell_size = {1.0, 1.0};
        meta.first_centre = {0.5, 0.5};
        wenn::run_file_writer w(path, "bench_scaling");
        auto& fw = w.begin_field("map", meta, p.occ);
        // map_cspace is untimed in the plain run: taken out here too.
        const auto ms = clock_type::now();
        wenn::sapf::map_cspace(f, p.occ, p.goal);
        const auto m0 = clock_type::now();
        wenn::run_options opt;
        opt.mode = wenn::stepper_mode::event;
        opt.sink = &fw;
        r = wenn::run(f, ctx1, opt);
        const auto c0 = clock_type::now();
        wenn::finish_field(fw, f);
        w.commit();
        const auto c1 = clock_type::now();
        tc.push_back(seconds(c1 - c0));
        tw.push_back(seconds(c1 - t0) - seconds(m0 - ms));
      }
      if (k == 0) check(r, "event with writer");
      std::error_code ec;
      if (!std::filesystem::exists(path)) fail("run file not written");
      std::filesystem::remove(path, ec);
    };
    if (k % 2 == 0) {
      plain();
      written();
    } else {
      written();
      plain();
    }
  }
  const double mf = median(tf), mw = median(tw), mc = median(tc);
  row("write", &p, p.n, "event", 1, reps, mw, *std::min_element(tw.begin(), tw.end()), mf, 0, 0, 0,
      reachable, mc);
  std::printf("   write   1t  %10.4f s with the run file vs %.4f s without: +%.1f %% "
              "(finish+commit %.4f s)\n",
              mw, mf, (mw / mf - 1) * 100, mc);
  std::fflush(stdout);
}

// ---------------------------------------------------------------------------------------
// Fresh-process peak RSS (as bench_memory, at any side).

using bench::status_bytes;

int memory_main(const std::string& mode, i64 side, double density, int threads) {
  if (mode != "field" && mode != "event" && mode != "sweep" && mode != "bfs")
    fail("unknown mode " + mode);
  const problem p = make_problem({side, side}, false, density);
  const wenn::execution_context ctx(threads);
  if (!bench::reset_peak()) fail("cannot reset the peak RSS (/proc/self/clear_refs)");
  const long long before = status_bytes("VmRSS");
  if (status_bytes("VmHWM") > before + (1 << 20)) fail("peak RSS was not reset");
  long long cycles = 0, active = 0;
  if (mode == "bfs") {
    std::vector<std::int32_t> dist(static_cast<std::size_t>(p.n));
    std::vector<i64> q;
    active = run_bfs(p, dist, q);
  } else {
    wenn::sapf::sapf_field f(shape_of(p), 1);
    wenn::sapf::map_cspace(f, p.occ, p.goal);
    if (mode != "field") {
      wenn::run_options opt;
      opt.mode = mode == "event" ? wenn::stepper_mode::event : wenn::stepper_mode::sweep;
      if (mode == "sweep") opt.max_cycles = 64;
      const auto r = wenn::run(f, ctx, opt);
      cycles = r.cycles_run;
      active = r.active;
    }
  }
  const long long peak = status_bytes("VmHWM");
  std::printf("%s threads=%d N=%lld density=%.2f rss_before=%lld peak=%lld delta=%lld "
              "bytes_per_neuron=%.2f "
              "cycles=%lld active=%lld\n",
              mode.c_str(), threads, static_cast<long long>(p.n), density, before, peak,
              peak - before, static_cast<double>(peak - before) / static_cast<double>(p.n), cycles,
              active);
  return 0;
}

} // namespace

int main(int argc, char** argv) {
  options o;
  std::string out = "scaling.csv";
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    auto next = [&]() -> std::string {
      if (k + 1 >= argc) fail("missing value after " + a);
      return argv[++k];
    };
    if (a == "--memory") {
      if (argc - k < 4)
        fail("usage: bench_scaling --memory field|event|sweep|bfs SIDE DENSITY [threads]");
      const std::string mode = argv[k + 1];
      const i64 side = std::atoll(argv[k + 2]);
      const double density = std::atof(argv[k + 3]);
      const int threads = argc - k > 4 ? std::atoi(argv[k + 4]) : 1;
      return memory_main(mode, side, density, threads);
    }
    if (a == "--quick")
      o.quick = true;
    else if (a == "--out")
      out = next();
    else if (a == "--limit-s")
      o.limit_s = std::atof(next().c_str());
    else if (a == "--deadline-s")
      o.deadline_s = std::atof(next().c_str());
    else if (a == "--theta")
      o.theta = std::atoll(next().c_str());
    else if (a == "--tmp")
      o.tmp = next();
    else if (a == "--no-sweep")
      o.sweep = false;
    else if (a == "--point") {
      o.point_side = std::atoll(next().c_str());
      o.point_density = std::atof(next().c_str());
      if (o.point_side < 3) fail("--point needs a side of at least 3");
    } else
      fail("unknown argument " + a);
  }
  csv = std::fopen(out.c_str(), "w");
  if (!csv) fail("cannot write " + out);
  write_header();

  // The generalised BFS is bench::plain_bfs at grid.hpp's 1024 x 1024.
  {
    const bench::grid g = bench::make_grid();
    std::vector<std::int32_t> d1(static_cast<std::size_t>(bench::cells)), d2(d1.size());
    std::vector<i64> q;
    const i64 n1 = bench::plain_bfs(g.occupancy.data(), d1.data(), q, g.goal);
    const i64 n2 = bfs2d(g.occupancy.data(), d2.data(), q, bench::side, bench::side, g.goal);
    if (n1 != n2 || d1 != d2) fail("bfs2d differs from bench::plain_bfs");
    row("check", nullptr, bench::cells, "bfs2d=plain_bfs", 1, 1, 0, 0, 0, 0, 0, n1, n1, 0);
  }

  const wenn::execution_context ctx1(1), ctx2(2);
  if (o.point_side > 0) { // no ceilings: a point is for comparing versions, not speedups
    std::map<std::string, series_state> sweeps;
    measure(make_problem({o.point_side, o.point_side}, false, o.point_density), o, ctx1, ctx2,
            sweeps);
    std::fclose(csv);
    return 0;
  }
  ceilings("start", o.quick);

  std::vector<i64> sides2 = {32, 100, 316, 1000, 2000, 4000};
  std::vector<double> n3 = {1e3, 1e4, 1e5, 1e6, 1e7};
  if (o.quick) {
    sides2 = {32, 100, 316, 1000};
    n3 = {1e3, 1e4, 1e5, 1e6};
  }
  std::map<std::string, series_state> sweeps;
  for (const double density : {0.0, 0.2, 0.35})
    for (const i64 s : sides2) measure(make_problem({s, s}, false, density), o, ctx1, ctx2, sweeps);
  for (const double density : {0.0, 0.2, 0.35})
    for (const double n : n3) {
      const i64 s = std::max<i64>(3, std::llround(std::sqrt(n / static_cast<double>(o.theta))));
      measure(make_problem({s, s, o.theta}, true, density), o, ctx1, ctx2, sweeps);
    }

  ceilings("end", o.quick);
  std::printf("study took %.1f s; CSV in %s\n", seconds(clock_type::now() - study_start),
              out.c_str());
  std::fclose(csv);
  return 0;
}
