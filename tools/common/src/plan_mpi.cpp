// `wenn plan`'s fields over MPI ranks (simulate_mpi.hpp): each rank makes, runs and
// descends only its slab of rows of each robot's field (robot_slab_solver, section 4.6.1)
// and of the coordination space (slab_solver, section 4.6.3), so a plan's fields are
// shared out in memory as well as in cycles.
#include "wenn/tools/simulate_mpi.hpp"

#include "slab_parts.hpp"
#include "wenn/engine/slab.hpp"
#include "wenn/engine/stop_point.hpp"
#include "wenn/mpi/run.hpp"

#include <spdlog/spdlog.h>

#include <array>
#include <chrono>
#include <cstring>
#include <optional>

namespace wenn::tools {
namespace {

using clock = std::chrono::steady_clock;

double seconds_since(clock::time_point t) {
  return std::chrono::duration<double>(clock::now() - t).count();
}

// The tags of the schedule's two passes between slabs (the halo exchange has 1 and 2).
constexpr int from_tag = 11, to_tag = 12;

// The arrays rank 0's writer asks the ranks for.
constexpr std::int64_t give_occupancy = 0, give_activation = 1, give_weights = 2;

auto u(index_t i) {
  return static_cast<std::size_t>(i);
}

// The slab that owns a cell: the one whose rows hold it.
int owner_of(std::span<const index_t> bounds, index_t row_size, index_t cell) {
  const index_t r = cell / row_size;
  for (std::size_t p = 0; p + 1 < bounds.size(); ++p)
    if (r >= bounds[p] && r < bounds[p + 1]) return static_cast<int>(p);
  throw logic_error("over ranks: a cell no slab owns");
}

// Values in a byte message, and back.
std::vector<std::byte> bytes_of(std::span<const std::int64_t> v) {
  std::vector<std::byte> b(v.size() * sizeof(std::int64_t));
  std::memcpy(b.data(), v.data(), b.size());
  return b;
}

std::vector<std::int64_t> values_of(std::span<const std::byte> b) {
  std::vector<std::int64_t> v(b.size() / sizeof(std::int64_t));
  std::memcpy(v.data(), b.data(), v.size() * sizeof(std::int64_t));
  return v;
}

// The descent's state as values, for the rank that continues it.
std::vector<std::int64_t> pack(const coordination::descent& st) {
  std::vector<std::int64_t> v{st.cell, st.last, st.result.backs, st.result.robots_count};
  for (const auto* xs : {&st.coords, &st.pos, &st.result.steps}) {
    v.push_back(static_cast<std::int64_t>(xs->size()));
    v.insert(v.end(), xs->begin(), xs->end());
  }
  return v;
}

coordination::descent unpack(const std::vector<std::int64_t>& v) {
  coordination::descent st;
  st.cell = v[0];
  st.last = static_cast<std::uint32_t>(v[1]);
  st.result.backs = v[2];
  st.result.robots_count = static_cast<int>(v[3]);
  std::size_t at = 4;
  for (auto* xs : {&st.coords, &st.pos, &st.result.steps}) {
    const auto n = static_cast<std::size_t>(v[at++]);
    xs->assign(v.begin() + static_cast<std::ptrdiff_t>(at),
               v.begin() + static_cast<std::ptrdiff_t>(at + n));
    at += n;
  }
  return st;
}

struct slab_solver_state {
  const mpi::communicator& comm;
  std::function<std::function<bool(const cycle_report&)>(index_t)> progress;
  std::function<int(const std::exception&)> exit_code_of;
};

// A slab's arrays for rank 0's writer, which asks for them block by block (the
// occupancy, and after the run the activations and weights): rank 0 says which block of
// which array, every rank gives its owned neurons of it (MPI_Gatherv), and no rank holds
// a whole array.
class arrays_to_root {
public:
  arrays_to_root(const mpi::communicator& comm, std::span<const index_t> bounds, index_t row,
                 const slab& s, const sapf::sapf_field* f, std::span<const std::uint8_t> occ,
                 bool writer_here)
      : comm_(comm), bounds_(bounds), row_(row), s_(s), f_(f), occ_(occ),
        width_(comm.max(f ? f->connection_width() : 0)),
        writing_(comm.broadcast(writer_here ? 1 : 0) != 0) {}

  /// Rank 0's fill of one array for its writer.
  run_file_writer::field_writer::array_fill ask(std::int64_t which) const {
    return [this, which](index_t first, index_t n, void* out) {
      std::vector<std::byte> b = bytes_of(std::array<std::int64_t, 3>{which, first, n});
      comm_.broadcast_bytes(b, 0);
      give(which, first, n, out);
    };
  }
  /// Rank 0 writes (`write`, asking through ask()); the others give until it is done.
  void collectively(const std::function<void()>& write) const {
    if (!writing_) return;
    if (comm_.rank() == 0) {
      write();
      std::vector<std::byte> done = bytes_of(std::array<std::int64_t, 3>{-1, 0, 0});
      comm_.broadcast_bytes(done, 0);
      return;
    }
    for (;;) {
      std::vector<std::byte> b;
      comm_.broadcast_bytes(b, 0);
      const auto v = values_of(b);
      if (v[0] < 0) return;
      give(v[0], v[1], v[2], nullptr);
    }
  }

private:
  void give(std::int64_t which, index_t first, index_t n, void* out) const {
    const std::int64_t per = which == give_activation
                                 ? static_cast<std::int64_t>(sizeof(sapf::activation))
                             : which == give_weights ? width_
                                                     : 1;
    std::vector<std::int64_t> counts;
    for (std::size_t p = 0; p + 1 < bounds_.size(); ++p) {
      const index_t a = std::max(first, bounds_[p] * row_);
      const index_t b = std::min(first + n, bounds_[p + 1] * row_);
      counts.push_back(std::max<index_t>(0, b - a) * per);
    }
    std::span<const std::byte> mine;
    if (f_ && counts[u(comm_.rank())] > 0) {
      const index_t a = std::max(first, s_.first_row() * row_);
      const auto all = which == give_activation ? std::as_bytes(f_->activation())
                       : which == give_weights  ? std::as_bytes(f_->weight_bytes())
                                                : std::as_bytes(occ_);
      mine = all.subspan(u(s_.to_local(a) * per), u(counts[u(comm_.rank())]));
    }
    comm_.gather_bytes(mine, std::span(static_cast<std::byte*>(out), out ? u(n * per) : 0), counts,
                       0);
  }

  const mpi::communicator& comm_;
  std::span<const index_t> bounds_;
  index_t row_;
  const slab& s_;
  const sapf::sapf_field* f_;
  std::span<const std::uint8_t> occ_;
  std::int64_t width_;
  bool writing_;
};

// The occupancy a slab's field holds as its inhibitory inputs (slab_field), which the
// planner reads back as such rather than keeping a second copy.
std::span<const std::uint8_t> occupancy_of(const std::optional<sapf::sapf_field>& f) {
  if (!f) return {};
  const auto alpha = f->inhibitory();
  static_assert(sizeof(alpha[0]) == 1);
  return {reinterpret_cast<const std::uint8_t*>(alpha.data()), alpha.size()};
}

// Every row's free cells: each rank makes the rows of an even split and counts them.
std::vector<index_t> free_per_row(const mpi::communicator& comm, const coordination::diagram& d) {
  const index_t rows = d.grid.dim(0), row = d.grid.size() / rows;
  const int P = comm.size(), me = comm.rank();
  const auto even = partition_rows(std::vector<index_t>(u(rows), 1), P);
  const auto up = static_cast<std::size_t>(me);
  const auto occ = coordination::diagram_rows(d, even[up], even[up + 1]);
  std::vector<index_t> mine(u(even[up + 1] - even[up]));
  for (std::size_t r = 0; r < mine.size(); ++r)
    mine[r] = free_cells(std::span(occ).subspan(r * u(row), u(row)));
  std::vector<std::int64_t> counts;
  for (int p = 0; p < P; ++p)
    counts.push_back((even[static_cast<std::size_t>(p) + 1] - even[static_cast<std::size_t>(p)]) *
                     static_cast<std::int64_t>(sizeof(index_t)));
  std::vector<index_t> all(u(rows));
  comm.allgather_bytes(std::as_bytes(std::span<const index_t>(mine)),
                       std::as_writable_bytes(std::span<index_t>(all)), counts);
  return all;
}

coordination::schedule_result solve(const slab_solver_state& env, coordination_group& G,
                                    coordination::diagram& d, const group_field_options& o) {
  const mpi::communicator& comm = env.comm;
  if (o.keep_logs) throw logic_error("coordination over ranks keeps no log");
  const shape& grid = d.grid;
  const int me = comm.rank();
  const index_t rows = grid.dim(0), row = grid.size() / rows, goal = grid.size() - 1;
  const int k = grid.rank();
  const auto t0 = clock::now();
  // A rank that fails alone here (its memory) says so and ends every rank.
  const auto or_end = [&](auto f) {
    try {
      return f();
    } catch (const std::exception& e) {
      fail_alone(comm, e, env.exit_code_of(e));
    }
  };
  const std::vector<index_t> free = or_end([&] { return free_per_row(comm, d); });
  G.free_neurons = 0;
  for (const index_t n : free) G.free_neurons += n;
  const std::vector<index_t> bounds = slab_bounds(grid, o.mode, free, comm.size());
  const slab s(grid, bounds, me);
  // Each rank guards what it holds: its slab with its halos.
  agree(comm, env.exit_code_of, [&] {
    check_coordination_space(o.space + " (this rank's slab)",
                             s.empty() ? 0.0 : static_cast<double>(s.local_shape().size()), k,
                             o.max_memory);
  });
  try {
    const auto [lo, hi] = held_rows(grid, bounds, me); // axis 0 is no periodic axis here
    G.build_seconds += seconds_since(t0);

    spdlog::info("plan: coordination: simulating the field of {} over {} ranks", G.axes,
                 comm.size());
    stop_point("coordination_field");
    const auto t1 = clock::now();
    // The slab's rows of the diagram, held once: as its field's inhibitory inputs.
    std::optional<sapf::sapf_field> f =
        slab_field(s, d.order, goal,
                   s.empty() ? std::vector<std::uint8_t>() : coordination::diagram_rows(d, lo, hi));
    const std::span<const std::uint8_t> occ = occupancy_of(f);
    const arrays_to_root out(comm, bounds, row, s, f ? &*f : nullptr, occ, o.writer != nullptr);
    run_file_writer::field_writer* fw = nullptr;
    out.collectively(
        [&] { fw = &o.writer->begin_field(G.field_name, G.meta, out.ask(give_occupancy)); });
    wavefronts_at_root sink(comm, fw);
    mpi::slab_run_options so;
    so.run.mode = o.mode;
    if (env.progress) so.run.on_cycle = env.progress(G.free_neurons);
    so.sink = &sink;
    mpi::exchange_stats stats;
    G.result = mpi::run_slab(f ? &*f : nullptr, s, bounds, false, *o.ctx, so, comm, stats);
    G.meta.cycles = G.result.wavefronts;
    if (G.result.status == run_status::cancelled) return {};
    spdlog::debug("rank {}: coordination rows [{}, {}), {} cycles, {} halo bytes", me,
                  s.first_row(), s.end_row(), stats.cycles, stats.bytes);

    out.collectively([&] { fw->finish(out.ask(give_activation), out.ask(give_weights)); });
    G.field_seconds = seconds_since(t1);

    // The schedule (section 4.6.3) pass by pass: the cells reachable from the start, from
    // the first slab up; those that also reach the goal, from the last slab down; then
    // the descent, from slab to slab as it goes.
    const index_t held_first = lo * row;
    coordination::schedule_rows sr;
    sr.first = held_first;
    sr.lo = s.first_row() * row;
    sr.hi = s.end_row() * row;
    sr.occupancy = occ;
    if (f) sr.activation = f->activation();
    std::vector<std::uint8_t> from(occ.size(), 0), to(occ.size(), 0);
    if (!s.empty()) {
      const halo_peers peers = peers_of(bounds, me, false);
      std::vector<std::byte> b;
      const auto row_bytes = [&](std::vector<std::uint8_t>& v, index_t at) {
        return std::as_writable_bytes(std::span(v)).subspan(u(at - held_first), u(row));
      };
      if (peers.below >= 0) {
        comm.receive(peers.below, from_tag, b);
        std::memcpy(row_bytes(from, sr.lo - row).data(), b.data(), u(row));
      }
      coordination::reach_from(d, sr, from);
      if (peers.above >= 0) comm.send(peers.above, from_tag, row_bytes(from, sr.hi - row));
      if (peers.above >= 0) {
        comm.receive(peers.above, to_tag, b);
        std::memcpy(row_bytes(to, sr.hi).data(), b.data(), u(row));
      }
      coordination::reach_to(d, sr, from, to);
      if (peers.below >= 0) comm.send(peers.below, to_tag, row_bytes(to, sr.lo));
    }
    // What the ends' owners know, on every rank.
    const auto at = [&](index_t cell, auto value) -> std::int64_t {
      const int owner = owner_of(bounds, row, cell);
      return comm.broadcast(owner == me ? static_cast<std::int64_t>(value(cell - held_first)) : 0,
                            owner);
    };
    const bool start_blocked = at(0, [&](index_t i) { return occ[u(i)]; }) != 0;
    const bool goal_blocked = at(goal, [&](index_t i) { return occ[u(i)]; }) != 0;
    const auto start_activation =
        static_cast<std::int32_t>(at(0, [&](index_t i) { return sr.activation[u(i)]; }));
    if (auto failed =
            coordination::failure_at_ends(d, start_blocked, goal_blocked, start_activation))
      return *failed;
    const bool forward = at(0, [&](index_t i) { return to[u(i)]; }) != 0;
    if (!forward && !o.back_up) return coordination::must_back_up(d);
    coordination::descent st = coordination::start_descent(d);
    while (st.cell != goal) {
      const int owner = owner_of(bounds, row, st.cell);
      std::vector<std::byte> b;
      if (owner == me) {
        if (forward)
          coordination::descend(d, sr, to, st);
        else
          coordination::descend_backing_up(d, sr, st);
        b = bytes_of(pack(st));
      }
      comm.broadcast_bytes(b, owner);
      if (owner != me) st = unpack(values_of(b));
    }
    return st.result;
  } catch (const std::exception& e) {
    fail_alone(comm, e, env.exit_code_of(e)); // this rank alone may be here
  }
}

// A robot's field over the ranks (robot_slab_solver): what `run` leaves for `descend`.
struct robot_slab {
  std::vector<index_t> bounds;
  std::optional<slab> s;
  std::optional<sapf::sapf_field> f;
  index_t held_first = 0;
};

} // namespace

group_solver slab_solver(const mpi::communicator& comm,
                         std::function<std::function<bool(const cycle_report&)>(index_t)> progress,
                         std::function<int(const std::exception&)> exit_code_of) {
  group_solver g;
  const int ranks = comm.size();
  g.solve = [env = slab_solver_state{comm, std::move(progress), exit_code_of}](
                coordination_group& G, coordination::diagram& d, const group_field_options& o) {
    return solve(env, G, d, o);
  };
  // About a rank's share, every rank agreeing; its exact slab is guarded once the slabs
  // are known.
  g.guard = [&comm, ranks, exit_code_of](const std::string& what, double cells, int k,
                                         const memory_limit& max_memory) {
    agree(comm, exit_code_of,
          [&] { check_coordination_space(what, cells / ranks, k, max_memory); });
  };
  return g;
}

robot_solver
robot_slab_solver(const mpi::communicator& comm,
                  std::function<std::function<bool(const cycle_report&)>(index_t)> progress,
                  std::function<int(const std::exception&)> exit_code_of) {
  auto held = std::make_shared<robot_slab>();
  robot_solver r;
  r.run = [&comm, held, progress, exit_code_of](
              robot_plan& p, const execution_context& ctx, stepper_mode mode,
              run_file_writer* writer, const field_runner&, reserved_log* log) -> std::int32_t {
    try {
      if (log) throw logic_error("a robot's field over ranks keeps no log");
      const auto t0 = clock::now();
      const planning::cspace& cs = p.cs;
      const shape& grid = cs.field_shape;
      if (grid.periodic(0)) throw logic_error("a C-space periodic along x");
      const int me = comm.rank();
      const index_t row = grid.size() / grid.dim(0);
      // Every rank has the whole C-space (the planner builds it alike): the field alone
      // is shared out.
      const std::vector<index_t> free = free_cells_per_row(grid, cs.occupancy);
      held->bounds = slab_bounds(grid, mode, free, comm.size());
      held->s.emplace(grid, held->bounds, me);
      const slab& s = *held->s;
      const auto [lo, hi] = held_rows(grid, held->bounds, me);
      held->held_first = lo * row;
      held->f = slab_field(s, cs.neighbourhood, cs.goal.cell,
                           std::span(cs.occupancy).subspan(u(lo * row), u((hi - lo) * row)));
      p.meta = robot_field_meta(cs, mode, ctx.threads());
      p.free_neurons = 0;
      for (const index_t n : free) p.free_neurons += n;
      sapf::sapf_field* f = held->f ? &*held->f : nullptr;
      const arrays_to_root out(comm, held->bounds, row, s, f, occupancy_of(held->f),
                               writer != nullptr);
      // Rank 0 has the whole occupancy, as every rank: its writer copies it.
      run_file_writer::field_writer* fw =
          writer ? &writer->begin_field(p.name, p.meta, cs.occupancy) : nullptr;
      wavefronts_at_root sink(comm, fw);
      mpi::slab_run_options so;
      so.run.mode = mode;
      if (progress) so.run.on_cycle = progress(p.free_neurons);
      so.sink = &sink;
      mpi::exchange_stats stats;
      p.result = mpi::run_slab(f, s, held->bounds, false, ctx, so, comm, stats);
      p.meta.cycles = p.result.wavefronts;
      if (p.result.status == run_status::cancelled) return 0;
      out.collectively([&] { fw->finish(out.ask(give_activation), out.ask(give_weights)); });
      p.field_seconds = seconds_since(t0);
      spdlog::debug("rank {}: {} rows [{}, {}), {} cycles, {} halo bytes", me, p.name,
                    s.first_row(), s.end_row(), stats.cycles, stats.bytes);
      const int owner = owner_of(held->bounds, row, cs.start.cell);
      return static_cast<std::int32_t>(comm.broadcast(
          owner == me ? f->activation()[u(cs.start.cell - held->held_first)] : 0, owner));
    } catch (const std::exception& e) {
      fail_alone(comm, e, exit_code_of(e));
    }
  };
  // Steepest descent (section 3.3) from slab to slab: the slab that holds the path's last
  // cell goes on, then every rank has the path so far.
  r.descend = [&comm, held](robot_plan& p) {
    const shape& grid = p.cs.field_shape;
    const index_t row = grid.size() / grid.dim(0);
    std::vector<index_t> path{p.cs.start.cell};
    for (bool done = false; !done;) {
      const int owner = owner_of(held->bounds, row, path.back());
      std::vector<std::byte> b;
      if (owner == comm.rank()) {
        const slab& s = *held->s;
        planning::descend_rows(grid, held->held_first, held->f->activation(), s.first_row() * row,
                               s.end_row() * row, p.cs.neighbourhood, path);
        const index_t last = path.back();
        const bool owned = last >= s.first_row() * row && last < s.end_row() * row;
        std::vector<std::int64_t> v(path.begin(), path.end());
        v.push_back(owned ? 1 : 0); // ended on the goal, in this slab
        b = bytes_of(v);
      }
      comm.broadcast_bytes(b, owner);
      auto v = values_of(b);
      done = v.back() != 0;
      v.pop_back();
      path.assign(v.begin(), v.end());
    }
    *held = robot_slab(); // the next robot's
    return path;
  };
  return r;
}

} // namespace wenn::tools
