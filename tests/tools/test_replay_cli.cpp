// `wenn replay` and `wenn verify` end to end: verify passes on fresh `wenn simulate`
// files and names the first difference (exit 4) in copies with one activation flipped or
// one wavefront entry moved; replay's table, --cycle, --csv and --export agree with the
// run file read whole; damaged and foreign files get one line and exit 2.
#include "wenn/engine/run.hpp"
#include "wenn/runfile/run_file.hpp"

#include "../engine/spreading_model.hpp"
#include "cli_harness.hpp"

#include <gtest/gtest.h>

#include <hdf5.h>

#include <algorithm>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>

using namespace wenn;
namespace fs = std::filesystem;

namespace {

using wenn::testing::random_map;
using wenn::testing::slurp;

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> v;
  std::stringstream ss(text);
  for (std::string l; std::getline(ss, l);) v.push_back(l);
  return v;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// Re-writes every field of a run file through run_file_writer, changed by `edit`.
void rewrite(const fs::path& from, const fs::path& to,
             const std::function<void(const std::string&, field_data&)>& edit,
             const std::vector<std::string>& names_out = {}) {
  const run_file_reader rd(from);
  run_file_writer w(to, rd.command_line());
  const auto names = rd.field_names();
  for (std::size_t q = 0; q < std::max(names.size(), names_out.size()); ++q) {
    field_data d = rd.read_field(names[std::min(q, names.size() - 1)]);
    const std::string name = names_out.empty() ? names[q] : names_out[q];
    edit(name, d);
    auto& fw = w.begin_field(name, d.meta, d.occupancy);
    for (std::size_t k = 0; k + 1 < d.wavefront_offsets.size(); ++k)
      fw.on_wavefront(std::span<const index_t>(d.wavefront_neurons)
                          .subspan(static_cast<std::size_t>(d.wavefront_offsets[k]),
                                   static_cast<std::size_t>(d.wavefront_offsets[k + 1] -
                                                            d.wavefront_offsets[k])));
    fw.finish(d.activation, d.weights);
  }
  w.commit();
}

// "neuron 1234 (x=26, y=12)" for a 2-D field, as verify names neurons.
std::string neuron_text(const field_data& d, index_t i) {
  const auto h = d.meta.dims[1];
  std::ostringstream s;
  s << "neuron " << i << " (x=" << i / h << ", y=" << i % h << ")";
  return s.str();
}

class replay_cli : public wenn::testing::cli_test {
protected:
  // A fresh `wenn simulate` run file over a random map.
  fs::path simulate(const std::string& mode, int order, int w = 61, int h = 47,
                    unsigned seed = 3) const {
    const fs::path map = dir / ("in_" + std::to_string(seed) + ".map");
    std::ofstream(map) << random_map(w, h, seed);
    const fs::path out = dir / ("run_" + mode + "_" + std::to_string(order) + ".h5");
    const auto r =
        wenn("simulate --map " + map.string() + " --goal 1 1 --mode " + mode +
             " --threads 2 --neighbourhood " + std::to_string(order) + " --out " + out.string());
    EXPECT_EQ(r.code, 0) << r.err;
    return out;
  }
};

} // namespace

TEST_F(replay_cli, verify_passes_on_fresh_simulate_files) {
  for (const std::string mode : {"sweep", "event"})
    for (const int order : {1, 2}) {
      SCOPED_TRACE(mode + " " + std::to_string(order));
      const fs::path run = simulate(mode, order);
      const auto r = wenn("verify " + run.string());
      EXPECT_EQ(r.code, 0) << r.err;
      EXPECT_TRUE(r.err.empty()) << r.err;
      EXPECT_TRUE(contains(r.out, "verified: map (61 x 47, neighbourhood k<=" +
                                      std::to_string(order) + ", " + mode + " stepper"))
          << r.out;
      EXPECT_TRUE(contains(r.out, "; equilibrium)")) << r.out;
    }
}

TEST_F(replay_cli, verify_names_a_flipped_activation) {
  const fs::path run = simulate("event", 2);
  const field_data d = run_file_reader(run).read_field("map");
  // The first neuron of wavefront 10, whose activation is 11.
  const index_t i = d.wavefront_neurons[static_cast<std::size_t>(d.wavefront_offsets[10])];
  ASSERT_EQ(d.activation[static_cast<std::size_t>(i)], 11);
  rewrite(run, dir / "flipped.h5", [&](const std::string&, field_data& f) {
    f.activation[static_cast<std::size_t>(i)] ^= 1;
  });
  const auto r = wenn("verify " + (dir / "flipped.h5").string());
  EXPECT_EQ(r.code, 4) << r.out << r.err;
  EXPECT_EQ(lines(r.err).size(), 1u) << r.err;
  EXPECT_TRUE(contains(r.err, "flipped.h5: field map differs from its re-simulation: "
                              "activation of " +
                                  neuron_text(d, i) + ": expected 11, found 10"))
      << r.err;
  EXPECT_FALSE(contains(r.out, "verified")) << r.out;

  // And a flipped weight slot, in a sweep file.
  const fs::path sweep = simulate("sweep", 1);
  const field_data s = run_file_reader(sweep).read_field("map");
  const index_t j = s.wavefront_neurons[5];
  const int slot = s.weights[static_cast<std::size_t>(j)];
  ASSERT_GE(slot, 1);
  rewrite(sweep, dir / "weight.h5", [&](const std::string&, field_data& f) {
    f.weights[static_cast<std::size_t>(j)] = static_cast<std::uint16_t>(slot % 4 + 1);
  });
  const auto rw = wenn("verify " + (dir / "weight.h5").string());
  EXPECT_EQ(rw.code, 4) << rw.out << rw.err;
  EXPECT_TRUE(contains(rw.err, "weights (connection) of " + neuron_text(s, j) + ": expected " +
                                   std::to_string(slot) + ", found " +
                                   std::to_string(slot % 4 + 1)))
      << rw.err;
}

TEST_F(replay_cli, verify_names_a_moved_wavefront_entry) {
  for (const std::string mode : {"sweep", "event"}) {
    SCOPED_TRACE(mode);
    const fs::path run = simulate(mode, 1);
    const field_data d = run_file_reader(run).read_field("map");
    // The last neuron of wavefront 12 becomes the first of wavefront 13.
    const auto& off = d.wavefront_offsets;
    const index_t size = off[13] - off[12];
    ASSERT_GE(size, 2);
    const index_t moved = d.wavefront_neurons[static_cast<std::size_t>(off[13] - 1)];
    rewrite(run, dir / "moved.h5",
            [&](const std::string&, field_data& f) { --f.wavefront_offsets[13]; });
    const auto r = wenn("verify " + (dir / "moved.h5").string());
    EXPECT_EQ(r.code, 4) << r.out << r.err;
    EXPECT_EQ(lines(r.err).size(), 1u) << r.err;
    EXPECT_TRUE(contains(r.err, "field map differs from its re-simulation: wavefront 12 (cycle "
                                "13), entry " +
                                    std::to_string(size - 1) + " (neurons[" +
                                    std::to_string(off[13] - 1) + "]): expected " +
                                    neuron_text(d, moved) + ", found the end of the wavefront"))
        << r.err;
  }
}

TEST_F(replay_cli, replay_table_and_csv_agree_with_the_log) {
  const fs::path run = simulate("sweep", 2);
  const field_data d = run_file_reader(run).read_field("map");
  const index_t C = d.meta.cycles;
  ASSERT_GT(C, 40); // long enough for the shortened table
  const auto h = d.meta.dims[1];
  // Expected rows, from the arrays read whole.
  std::vector<std::string> want = {"cycle,wavefront,size,active,x_min,x_max,y_min,y_max"};
  for (index_t k = 0; k < C; ++k) {
    const auto b = d.wavefront_offsets[static_cast<std::size_t>(k)];
    const auto e = d.wavefront_offsets[static_cast<std::size_t>(k) + 1];
    index_t x0 = 1 << 30, x1 = -1, y0 = 1 << 30, y1 = -1;
    for (auto q = b; q < e; ++q) {
      const auto i = d.wavefront_neurons[static_cast<std::size_t>(q)];
      x0 = std::min(x0, i / h), x1 = std::max(x1, i / h);
      y0 = std::min(y0, i % h), y1 = std::max(y1, i % h);
    }
    std::ostringstream s;
    s << k + 1 << ',' << k << ',' << e - b << ',' << e << ',' << x0 << ',' << x1 << ',' << y0 << ','
      << y1;
    want.push_back(s.str());
  }
  const auto r = wenn("replay " + run.string() + " --csv " + (dir / "table.csv").string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(lines(slurp(dir / "table.csv")), want);
  const auto out = lines(r.out);
  // Header, summary, column names, 10 + 1 + 10 rows.
  EXPECT_EQ(out.size(), 24u) << r.out;
  EXPECT_TRUE(contains(r.out, std::to_string(C) + " wavefronts")) << r.out;
  EXPECT_TRUE(contains(r.out, std::to_string(C - 20) + " more wavefronts (every row is in "))
      << r.out;
  EXPECT_TRUE(contains(r.out, std::to_string(d.wavefront_neurons.size()) + " of 2867 neurons"))
      << r.out;

  // A short run is printed whole.
  const fs::path small = simulate("event", 1, 9, 7, 8);
  const field_data ds = run_file_reader(small).read_field("map");
  ASSERT_LE(ds.meta.cycles, 40);
  const auto rs = wenn("replay " + small.string());
  ASSERT_EQ(rs.code, 0) << rs.err;
  EXPECT_EQ(lines(rs.out).size(), static_cast<std::size_t>(ds.meta.cycles) + 3) << rs.out;
  EXPECT_TRUE(contains(lines(rs.out).back(), " " + std::to_string(ds.wavefront_neurons.size())))
      << rs.out;
}

TEST_F(replay_cli, replay_cycle_prints_the_state_at_k) {
  const fs::path run = simulate("event", 1);
  const field_data d = run_file_reader(run).read_field("map");
  const index_t C = d.meta.cycles;
  const auto h = d.meta.dims[1];
  for (const index_t K : {index_t{7}, C / 2, C}) {
    SCOPED_TRACE(K);
    index_t x0 = 1 << 30, x1 = -1, y0 = 1 << 30, y1 = -1;
    const auto active = d.wavefront_offsets[static_cast<std::size_t>(K)];
    for (index_t q = 0; q < active; ++q) {
      const auto i = d.wavefront_neurons[static_cast<std::size_t>(q)];
      x0 = std::min(x0, i / h), x1 = std::max(x1, i / h);
      y0 = std::min(y0, i % h), y1 = std::max(y1, i % h);
    }
    const fs::path csv = dir / "k.csv";
    const auto r =
        wenn("replay " + run.string() + " --cycle " + std::to_string(K) + " --csv " + csv.string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(contains(r.out, "cycle        " + std::to_string(K) + " of " + std::to_string(C)))
        << r.out;
    EXPECT_TRUE(contains(r.out, "active       " + std::to_string(active) + " of 2867 neurons"))
        << r.out;
    EXPECT_TRUE(contains(r.out, "activation   1.." + std::to_string(K) + " on the active"))
        << r.out;
    EXPECT_TRUE(contains(r.out, "bounding box x " + std::to_string(x0) + ".." + std::to_string(x1) +
                                    ", y " + std::to_string(y0) + ".." + std::to_string(y1)))
        << r.out;
    EXPECT_EQ(lines(slurp(csv)).size(), static_cast<std::size_t>(K) + 1);
  }
  const auto r0 = wenn("replay " + run.string() + " --cycle 0");
  EXPECT_EQ(r0.code, 0) << r0.err;
  EXPECT_TRUE(contains(r0.out, "active       0 neurons")) << r0.out;
  const auto past = wenn("replay " + run.string() + " --cycle " + std::to_string(C + 1));
  EXPECT_EQ(past.code, 2);
  EXPECT_EQ(lines(past.err).size(), 1u) << past.err;
  EXPECT_TRUE(contains(past.err, "expected 0 <= K <= " + std::to_string(C))) << past.err;
}

TEST_F(replay_cli, replay_export_writes_the_state_at_k) {
  const fs::path run = simulate("sweep", 2);
  const run_file_reader rd(run);
  const field_data d = rd.read_field("map");
  const index_t C = d.meta.cycles;
  for (const index_t K : {index_t{9}, C}) {
    SCOPED_TRACE(K);
    const fs::path out = dir / ("export_" + std::to_string(K) + ".h5");
    const auto r = wenn("replay " + run.string() + " --cycle " + std::to_string(K) + " --export " +
                        out.string());
    ASSERT_EQ(r.code, 0) << r.err;
    const run_file_reader er(out);
    EXPECT_EQ(er.field_names(), std::vector<std::string>{"map"});
    EXPECT_TRUE(contains(er.command_line(), "replay")) << er.command_line();
    const field_data e = er.read_field("map");
    EXPECT_EQ(e.meta.cycles, K);
    EXPECT_EQ(e.meta.dims, d.meta.dims);
    EXPECT_EQ(e.meta.periodic, d.meta.periodic);
    EXPECT_EQ(e.meta.goal, d.meta.goal);
    EXPECT_EQ(e.meta.mode, d.meta.mode);
    EXPECT_EQ(e.meta.threads, d.meta.threads);
    EXPECT_EQ(e.meta.neighbourhood, d.meta.neighbourhood);
    EXPECT_EQ(e.meta.neighbourhood_order, d.meta.neighbourhood_order);
    EXPECT_EQ(e.meta.axes, d.meta.axes);
    EXPECT_EQ(e.meta.cell_size, d.meta.cell_size);
    EXPECT_EQ(e.meta.first_centre, d.meta.first_centre);
    EXPECT_EQ(e.occupancy, d.occupancy);
    // The original masked at K: active are the neurons of wavefronts 0..K-1.
    const auto end = d.wavefront_offsets[static_cast<std::size_t>(K)];
    std::vector<bool> active(d.activation.size(), false);
    for (index_t q = 0; q < end; ++q)
      active[static_cast<std::size_t>(d.wavefront_neurons[q])] = true;
    for (std::size_t i = 0; i < active.size(); ++i) {
      ASSERT_EQ(e.activation[i], active[i] ? d.activation[i] : 0) << "neuron " << i;
      ASSERT_EQ(e.weights[i], active[i] ? d.weights[i] : 0) << "neuron " << i;
    }
    EXPECT_EQ(e.wavefront_offsets, std::vector<index_t>(d.wavefront_offsets.begin(),
                                                        d.wavefront_offsets.begin() + K + 1));
    EXPECT_EQ(e.wavefront_neurons,
              std::vector<index_t>(d.wavefront_neurons.begin(), d.wavefront_neurons.begin() + end));
    // And it is a faithful run of K cycles.
    const auto v = wenn("verify " + out.string());
    EXPECT_EQ(v.code, 0) << v.err;
    EXPECT_TRUE(contains(v.out, K == C ? "; equilibrium)" : "before equilibrium")) << v.out;
  }
  // Nothing but the files asked for.
  for (const auto& f : fs::directory_iterator(dir))
    EXPECT_NE(f.path().filename().string()[0], '.') << f.path();
}

TEST_F(replay_cli, several_fields_need_field_and_all_are_verified) {
  const fs::path run = simulate("event", 1);
  const fs::path two = dir / "two.h5";
  rewrite(run, two, [](const std::string&, field_data&) {}, {"robot_1", "robot_2"});
  const auto r = wenn("replay " + two.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(lines(r.err).size(), 1u) << r.err;
  EXPECT_TRUE(contains(r.err, "2 fields (robot_1, robot_2), choose one with --field")) << r.err;
  const auto bad = wenn("replay " + two.string() + " --field map");
  EXPECT_EQ(bad.code, 2);
  EXPECT_TRUE(contains(bad.err, "no field 'map'; the file has: robot_1, robot_2")) << bad.err;
  const auto ok = wenn("replay " + two.string() + " --field robot_2 --cycle 3");
  EXPECT_EQ(ok.code, 0) << ok.err;
  EXPECT_TRUE(contains(ok.out, "field robot_2")) << ok.out;

  const auto v = wenn("verify " + two.string());
  EXPECT_EQ(v.code, 0) << v.err;
  EXPECT_TRUE(contains(v.out, "verified: robot_1 (")) << v.out;
  EXPECT_TRUE(contains(v.out, "verified: robot_2 (")) << v.out;
  // The first field that differs stops it, after the ones that passed.
  rewrite(run, dir / "second_bad.h5",
          [](const std::string& name, field_data& f) {
            if (name == "robot_2") f.activation[f.wavefront_neurons[0]] = 2;
          },
          {"robot_1", "robot_2"});
  const auto v2 = wenn("verify " + (dir / "second_bad.h5").string());
  EXPECT_EQ(v2.code, 4) << v2.err;
  EXPECT_TRUE(contains(v2.out, "verified: robot_1 (")) << v2.out;
  EXPECT_TRUE(contains(v2.err, "field robot_2 differs")) << v2.err;
}

TEST_F(replay_cli, damaged_and_foreign_files_get_one_line_and_exit_2) {
  const fs::path run = simulate("sweep", 1);
  const fs::path cut = dir / "cut.h5", text = dir / "text.h5", version = dir / "version.h5",
                 foreign = dir / "foreign.h5";
  fs::copy_file(run, cut);
  fs::resize_file(cut, fs::file_size(run) / 2);
  std::ofstream(text) << "not hdf5 at all\n";
  fs::copy_file(run, version);
  {
    // Another format version, and an HDF5 file that is not ours.
    const hid_t f = H5Fopen(version.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    const hid_t a = H5Aopen(f, "format_version", H5P_DEFAULT);
    const std::int64_t v = run_file_format_version + 1;
    ASSERT_GE(H5Awrite(a, H5T_NATIVE_INT64, &v), 0);
    H5Aclose(a);
    H5Fclose(f);
    const hid_t g = H5Fcreate(foreign.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    ASSERT_GE(g, 0);
    H5Fclose(g);
  }
  struct bad {
    fs::path file;
    std::string expect;
  };
  const std::vector<bad> cases = {
      {cut, "truncated"},
      {text, "not an HDF5 file"},
      {dir / "missing.h5", "no such run file"},
      {version, "format version " + std::to_string(run_file_format_version + 1)},
      {foreign, "not a wenn run file"}};
  for (const auto& c : cases)
    for (const std::string cmd : {"verify ", "replay ", "replay --cycle 2 "}) {
      SCOPED_TRACE(cmd + c.file.string());
      const auto r = wenn(cmd + c.file.string());
      EXPECT_EQ(r.code, 2);
      EXPECT_EQ(lines(r.err).size(), 1u) << r.err;
      EXPECT_TRUE(contains(r.err, c.file.filename().string())) << r.err;
      EXPECT_TRUE(contains(r.err, c.expect)) << r.err;
      EXPECT_TRUE(r.out.empty()) << r.out;
    }
}

// A field of a model that is not SAPF (dense weights): verify, which re-simulates SAPF,
// refuses it naming what it holds, and so do replay's --cycle and --export, which print
// and write SAPF's types; replay's wavefront table, which holds for any model, reads it.
TEST_F(replay_cli, a_field_of_another_model_is_refused_where_sapf_is_assumed) {
  const fs::path file = dir / "dense.h5";
  {
    const shape s({20, 15});
    field<wenn::test::spreading_model> f(s, 1);
    const std::vector<std::uint8_t> occ(300, 0);
    wenn::test::spreading_inputs(f, occ, 0, 1);
    field_meta m = make_field_meta(s, 1, "sweep", 1, 0, "x,y");
    m.encoding = encoding_of(f);
    run_file_writer w(file, "wenn test");
    auto& fw = w.begin_field("map", m, occ);
    run_options opt;
    opt.sink = &fw;
    run(f, execution_context(1), opt);
    finish_field(fw, f);
    w.commit();
  }
  const std::string export_to = "replay --export " + (dir / "x.h5").string() + " ";
  for (const std::string& cmd :
       {std::string("verify "), std::string("replay --cycle 2 "), export_to}) {
    SCOPED_TRACE(cmd);
    const auto r = wenn(cmd + file.string());
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(lines(r.err).size(), 1u) << r.err;
    EXPECT_TRUE(contains(r.err, "dense.h5")) << r.err;
    EXPECT_TRUE(contains(r.err, "dense weights (uint8, 4 per neuron)")) << r.err;
  }
  EXPECT_FALSE(fs::exists(dir / "x.h5"));
  const auto r = wenn("replay " + file.string());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "34 wavefronts")) << r.out;
}
