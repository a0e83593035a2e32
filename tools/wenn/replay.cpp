// `wenn replay RUN.h5 [--field NAME] [--cycle K] [--csv FILE] [--export OUT.h5]`: a
// field's run rebuilt from its run file alone, without simulating (engine/replay.hpp).
//   no --cycle  one row per wavefront (size, active so far, bounding box); all rows when
//               there are few, else the first and last ones: --csv FILE has them all;
//   --cycle K   the state at cycle K (after wavefronts 0..K-1): active count, activation
//               range, bounding box; it reads only the first K wavefronts;
//   --export    a one-field run file of that state (K = C without --cycle).
#include "commands.hpp"

#include "wenn/engine/errors.hpp"
#include "wenn/runfile/replay.hpp"
#include "wenn/runfile/run_file.hpp"
#include "wenn/sapf/sapf.hpp"
#include "wenn/tools/outputs.hpp"
#include "wenn/tools/replay.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <optional>
#include <vector>

namespace wenn::cli {
namespace {

// Tables up to this many rows are printed whole; longer ones show the first and last
// `table_edge` rows (and --csv has every row).
constexpr index_t table_whole = 40;
constexpr index_t table_edge = 10;

// "x 0..57, y 3..46", or "empty".
std::string box_text(const bounding_box& b, const std::vector<std::string>& axes) {
  if (b.empty()) return "empty";
  std::string s;
  for (std::size_t a = 0; a < b.lo.size(); ++a) {
    if (a) s += ", ";
    s += axes[a];
    s += ' ';
    s += std::to_string(b.lo[a]);
    s += "..";
    s += std::to_string(b.hi[a]);
  }
  return s;
}

// One row per wavefront k < K: cycle k + 1 is the one that produced it.
struct table {
  std::vector<std::string> header;
  std::vector<std::vector<index_t>> rows;
};

table wavefront_table(const field_log_reader& log, const replayed_state& s,
                      const std::vector<std::string>& axes) {
  table t;
  t.header = {"cycle", "wavefront", "size", "active"};
  for (const auto& a : axes) {
    t.header.push_back(a + "_min");
    t.header.push_back(a + "_max");
  }
  const shape grid(log.meta().dims);
  for (index_t k = 0; k < s.cycle; ++k) {
    const auto wave = s.wavefront(k);
    std::vector<index_t> row = {k + 1, k, static_cast<index_t>(wave.size()),
                                s.offsets[static_cast<std::size_t>(k) + 1]};
    const bounding_box b = bounds_of(grid, wave);
    for (std::size_t a = 0; a < axes.size(); ++a) {
      row.push_back(b.empty() ? -1 : b.lo[a]);
      row.push_back(b.empty() ? -1 : b.hi[a]);
    }
    t.rows.push_back(std::move(row));
  }
  return t;
}

void write_csv(const table& t, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw input_error(path + ": cannot write the CSV file");
  for (std::size_t c = 0; c < t.header.size(); ++c) out << (c ? "," : "") << t.header[c];
  out << '\n';
  for (const auto& r : t.rows) {
    for (std::size_t c = 0; c < r.size(); ++c) out << (c ? "," : "") << r[c];
    out << '\n';
  }
  out.close();
  if (!out) throw input_error(path + ": cannot write the CSV file");
}

void print_table(const table& t, const std::string& csv) {
  std::vector<int> width;
  for (const auto& h : t.header) width.push_back(static_cast<int>(h.size()));
  for (const auto& r : t.rows)
    for (std::size_t c = 0; c < r.size(); ++c)
      width[c] = std::max(width[c], static_cast<int>(std::to_string(r[c]).size()));
  auto print_row = [&](const std::vector<index_t>& r) {
    std::printf(" ");
    for (std::size_t c = 0; c < r.size(); ++c)
      std::printf(" %*lld", width[c], static_cast<long long>(r[c]));
    std::printf("\n");
  };
  std::printf(" ");
  for (std::size_t c = 0; c < t.header.size(); ++c)
    std::printf(" %*s", width[c], t.header[c].c_str());
  std::printf("\n");
  const auto n = static_cast<index_t>(t.rows.size());
  if (n <= table_whole) {
    for (const auto& r : t.rows) print_row(r);
    return;
  }
  for (index_t k = 0; k < table_edge; ++k) print_row(t.rows[static_cast<std::size_t>(k)]);
  std::string where = "(--csv FILE writes every row)";
  if (!csv.empty()) {
    where = "(every row is in ";
    where += csv;
    where += ')';
  }
  std::printf("  ... %lld more wavefronts %s ...\n", static_cast<long long>(n - 2 * table_edge),
              where.c_str());
  for (index_t k = n - table_edge; k < n; ++k) print_row(t.rows[static_cast<std::size_t>(k)]);
}

// A one-field run file of the state, in the format of any other (docs/RUN_FILE.md).
void export_state(const field_log_reader& log, const replayed_state& s, const std::string& out,
                  const std::string& command_line) {
  const auto occupancy = log.read_occupancy();
  const auto activation = replayed_activation(log, s);
  const auto weights = replayed_weights(log, s);
  run_file_writer w(out, command_line);
  // In this version's encoding (an older file's int8 slots become connections).
  field_meta meta = log.meta();
  meta.encoding = encoding_of<sapf::model>(connectivity_of(meta));
  // The writer takes cycles from the wavefronts it receives: K.
  auto& fw = w.begin_field(log.field_name(), meta, occupancy);
  for (index_t k = 0; k < s.cycle; ++k) fw.on_wavefront(s.wavefront(k));
  fw.finish(activation, weights);
  w.commit();
}

} // namespace

int replay_command(const replay_args& a, const std::string& command_line) {
  tools::refuse_writing_over({"--csv", a.csv}, {{"RUN.h5", a.file}});
  tools::refuse_writing_over({"--export", a.export_path}, {{"RUN.h5", a.file}});
  const std::string name = tools::choose_field(a.file, a.field, "--field");
  const field_log_reader log(a.file, name);
  const field_meta& m = log.meta();
  const auto axes = axis_names(m);
  const index_t C = log.cycles();
  if (a.cycle) tools::check_cycle(a.file, name, C, *a.cycle, "--cycle");
  // The wavefront table holds for any model; the activations printed and the state
  // exported are SAPF's types.
  if ((a.cycle || !a.export_path.empty()) &&
      (log.encoding().weights != weight_encoding::adapted_slot ||
       log.encoding().activation != number_type::int32))
    throw run_file_error(a.file + ": field '" + name + "' holds " + to_string(log.encoding()) +
                         "; --cycle and --export read SAPF's int32 activations and adapted slots"
                         " (without them, wenn replay prints the wavefront table of any model)");
  const index_t K = a.cycle.value_or(C);
  // Only the first K wavefronts are read: the whole log without --cycle.
  const replayed_state s = replay(log, K);

  std::printf("wenn replay: %s, field %s: %s (%s), %s stepper, %lld wavefronts\n", a.file.c_str(),
              name.c_str(), dims_text(m).c_str(), tools::join(axes).c_str(), m.mode.c_str(),
              static_cast<long long>(C));
  if (!a.cycle) {
    const table t = wavefront_table(log, s, axes);
    std::printf(
        "  at cycle %lld, the end of the log: %lld of %lld neurons active, bounding box %s\n",
        static_cast<long long>(C), static_cast<long long>(s.active()),
        static_cast<long long>(log.size()),
        box_text(bounds_of(shape(m.dims), s.neurons), axes).c_str());
    print_table(t, a.csv);
    if (!a.csv.empty()) write_csv(t, a.csv);
  } else {
    const shape grid(m.dims);
    std::printf("  cycle        %lld of %lld%s\n", static_cast<long long>(K),
                static_cast<long long>(C),
                K == C   ? " (the end of the log)"
                : K == 0 ? " (the resting field)"
                         : "");
    if (K == 0)
      std::printf("  active       0 neurons\n");
    else
      std::printf("  active       %lld of %lld neurons (wavefronts 0..%lld; the last has %lld)\n",
                  static_cast<long long>(s.active()), static_cast<long long>(log.size()),
                  static_cast<long long>(K - 1), static_cast<long long>(s.wavefront(K - 1).size()));
    const auto x = log.read_activation_at(s.neurons);
    if (x.empty()) {
      std::printf("  activation   0 everywhere\n");
    } else {
      const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
      std::printf("  activation   %d..%d on the active neurons, 0 elsewhere\n", *lo, *hi);
    }
    std::printf("  bounding box %s\n", box_text(bounds_of(grid, s.neurons), axes).c_str());
    if (!a.csv.empty()) {
      write_csv(wavefront_table(log, s, axes), a.csv);
      std::printf("  table        %lld rows (wavefronts 0..%lld) in %s\n",
                  static_cast<long long>(K), static_cast<long long>(K - 1), a.csv.c_str());
    }
  }
  if (!a.export_path.empty()) {
    export_state(log, s, a.export_path, command_line);
    std::printf("  exported     %s (field %s at cycle %lld)\n", a.export_path.c_str(), name.c_str(),
                static_cast<long long>(K));
  }
  return exit_ok;
}

} // namespace wenn::cli
