// The run file writer and reader: a written field reads back to the same arrays, a run
// that is abandoned leaves no file, and foreign or damaged files are refused clearly.
#include "wenn/engine/errors.hpp"
#include "wenn/engine/run.hpp"
#include "wenn/runfile/run_file.hpp"
#include "wenn/sapf/setup.hpp"

#include "../engine/spreading_model.hpp"
#include "run_file_test_support.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <algorithm>
#include <csignal>
#include <cstring>
#include <fstream>
#include <iterator>
#include <numeric>
#include <optional>
#include <random>

#include <sys/resource.h>

using namespace wenn;
using wenn::test::meta_for;
using wenn::test::temp_dir;
namespace fs = std::filesystem;

namespace {

std::ptrdiff_t files_in(const fs::path& dir) {
  return std::distance(fs::directory_iterator(dir), fs::directory_iterator{});
}

// The type a dataset of the file is stored as, asked of HDF5 itself (what h5py and
// h5dump see): "int32", "uint8", ..., "other".
std::string stored_type(const fs::path& file, const std::string& dataset) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t d = H5Dopen2(f, dataset.c_str(), H5P_DEFAULT);
  const hid_t t = H5Dget_type(d);
  std::string s = "other";
  if (H5Tget_class(t) == H5T_INTEGER)
    s = (H5Tget_sign(t) == H5T_SGN_2 ? "int" : "uint") + std::to_string(8 * H5Tget_size(t));
  H5Tclose(t);
  H5Dclose(d);
  H5Fclose(f);
  return s;
}

// Extent of a dataset, asked of HDF5 itself.
std::vector<hsize_t> stored_extent(const fs::path& file, const std::string& dataset) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t d = H5Dopen2(f, dataset.c_str(), H5P_DEFAULT);
  const hid_t sp = H5Dget_space(d);
  std::vector<hsize_t> v(static_cast<std::size_t>(H5Sget_simple_extent_ndims(sp)));
  H5Sget_simple_extent_dims(sp, v.data(), nullptr);
  H5Sclose(sp);
  H5Dclose(d);
  H5Fclose(f);
  return v;
}

// Every wavefront to two sinks: a log to compare with and the writer under test.
struct tee : wavefront_sink {
  tee(wavefront_sink& first, wavefront_sink& second) : a(first), b(second) {}
  void on_wavefront(std::span<const index_t> n) override {
    a.on_wavefront(n);
    b.on_wavefront(n);
  }
  wavefront_sink& a;
  wavefront_sink& b;
};

} // namespace

TEST(run_file, field_reads_back_identically) {
  const fs::path dir = temp_dir();
  std::mt19937 rng(1);
  const shape s({37, 23, 9}, {false, false, true});
  std::vector<std::uint8_t> occ(static_cast<std::size_t>(s.size()));
  for (auto& o : occ) o = std::bernoulli_distribution(0.25)(rng);
  const index_t goal = 5 * 23 * 9 + 4 * 9 + 2;
  occ[static_cast<std::size_t>(goal)] = 0;
  sapf::sapf_field f(s, 2);
  sapf::map_cspace(f, occ, goal);
  const execution_context ctx(2);
  wavefront_log log;
  field_meta meta = meta_for(s, "event", goal, 2);
  meta.start = std::vector<std::int64_t>{1, 2, 3};
  {
    run_file_writer w(dir / "run.h5", "wenn test");
    w.write_scenario("Workspace:\n0 28\n0 28\n");
    auto& fw = w.begin_field("robot_1", meta, occ);
    tee t(log, fw);
    run_options opt;
    opt.mode = stepper_mode::event;
    opt.sink = &t;
    run(f, ctx, opt);
    fw.finish(f.activation(), adapted_connections(f));
    // Arrays in groups made as needed (a plan's paths), beside one at the root.
    const std::vector<double> path = {1, 2, 0.5, 3, 4, 0.25};
    w.write_array("paths/robot_1/holonomic", path, {2, 3});
    w.write_array("paths/robot_1/carlike", std::vector<double>{1, 2, 0.5, 1, 3, 4, 0.25, -1},
                  {2, 4}, {{"words", "L+ | S-"}});
    w.write_array("schedule", path, {3, 2});
    EXPECT_THROW(w.write_array("paths/robot_1/odd", path, {4, 2}), wenn::logic_error);
    w.commit();
  }
  ASSERT_TRUE(fs::exists(dir / "run.h5"));
  // Nothing but the committed file is left in the folder.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 1);

  const run_file_reader r(dir / "run.h5");
  EXPECT_EQ(r.format_version(), run_file_format_version);
  EXPECT_EQ(r.command_line(), "wenn test");
  EXPECT_EQ(r.scenario().value(), "Workspace:\n0 28\n0 28\n");
  EXPECT_EQ(r.field_names(), std::vector<std::string>{"robot_1"});
  const field_data d = r.read_field("robot_1");
  EXPECT_EQ(d.meta.dims, meta.dims);
  EXPECT_EQ(d.meta.periodic, meta.periodic);
  EXPECT_EQ(d.meta.mode, "event");
  EXPECT_EQ(d.meta.goal, meta.goal);
  EXPECT_EQ(d.meta.start, meta.start);
  EXPECT_EQ(d.meta.axes, "x,y,theta");
  EXPECT_EQ(d.meta.cell_size, meta.cell_size);
  EXPECT_EQ(d.meta.first_centre, meta.first_centre);
  EXPECT_EQ(d.occupancy, occ);
  EXPECT_EQ(d.activation, std::vector<std::int32_t>(f.activation().begin(), f.activation().end()));
  EXPECT_EQ(d.weights, adapted_connections(f));
  EXPECT_EQ(d.meta.cycles, log.size());
  EXPECT_EQ(d.wavefront_neurons, std::vector<index_t>(log.neurons().begin(), log.neurons().end()));
  EXPECT_EQ(d.wavefront_offsets, std::vector<index_t>(log.offsets().begin(), log.offsets().end()));
  using extents = std::vector<std::uint64_t>;
  EXPECT_EQ(r.read_array("paths/robot_1/holonomic").value(),
            std::make_pair(std::vector<double>{1, 2, 0.5, 3, 4, 0.25}, extents{2, 3}));
  EXPECT_EQ(r.read_array("paths/robot_1/carlike").value(),
            std::make_pair(std::vector<double>{1, 2, 0.5, 1, 3, 4, 0.25, -1}, extents{2, 4}));
  EXPECT_EQ(r.read_array("schedule").value().second, (extents{3, 2}));
  EXPECT_FALSE(r.read_array("paths/robot_1/other").has_value());
  EXPECT_FALSE(r.read_array("paths/robot_2/holonomic").has_value());
}

TEST(run_file, abandoned_writer_leaves_no_file) {
  const fs::path dir = temp_dir();
  {
    run_file_writer w(dir / "run.h5", "wenn test");
    const shape s({4, 4});
    std::vector<std::uint8_t> occ(16, 0);
    auto& fw = w.begin_field("map", meta_for(s, "sweep", 0), occ);
    const std::vector<index_t> wave = {0};
    fw.on_wavefront(wave);
    EXPECT_TRUE(fs::exists(w.temporary_path()));
    // No commit: as when a run fails half way.
  }
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 0);
}

TEST(run_file, refuses_foreign_truncated_and_missing_files) {
  const fs::path dir = temp_dir();
  EXPECT_THROW(run_file_reader(dir / "missing.h5"), run_file_error);
  { std::ofstream(dir / "text.h5") << "not hdf5 at all\n"; }
  EXPECT_THROW(run_file_reader(dir / "text.h5"), run_file_error);
  // A good file cut in half.
  {
    run_file_writer w(dir / "good.h5", "wenn test");
    const shape s({64, 64});
    std::vector<std::uint8_t> occ(64 * 64, 0);
    auto& fw = w.begin_field("map", meta_for(s, "sweep", 0), occ);
    std::vector<std::int32_t> act(64 * 64, 0);
    std::vector<std::uint16_t> wts(64 * 64, 0);
    fw.finish(act, wts);
    w.commit();
  }
  const auto size = fs::file_size(dir / "good.h5");
  fs::copy_file(dir / "good.h5", dir / "cut.h5");
  fs::resize_file(dir / "cut.h5", size / 2);
  try {
    run_file_reader r(dir / "cut.h5");
    (void)r.read_field("map");
    FAIL() << "a truncated file was read";
  } catch (const run_file_error& e) {
    EXPECT_NE(std::string(e.what()).find("cut.h5"), std::string::npos);
  }
}

// A synthetic run over a field of 2.2e6 neurons in 5.6e5 wavefronts: both wavefront
// datasets outgrow the writer's first buffer (2^19 entries) and are written over several
// buffers by the writer thread; the occupancy's compressed chunks start at elements that
// are not multiples of 8 (it is copied packed to bits).
TEST(run_file, many_wavefronts_over_several_buffers_read_back_identically) {
  const fs::path dir = temp_dir();
  const shape s({1601, 1403});
  const auto n = static_cast<std::size_t>(s.size());
  std::mt19937 rng(7);
  std::vector<std::uint8_t> occ(n);
  for (auto& o : occ) o = std::bernoulli_distribution(0.3)(rng);
  std::vector<index_t> order(n);
  std::iota(order.begin(), order.end(), index_t{0});
  std::shuffle(order.begin(), order.end(), rng);
  std::vector<index_t> offsets{0};
  while (offsets.back() < static_cast<index_t>(n))
    offsets.push_back(std::min<index_t>(offsets.back() + std::uniform_int_distribution<>(1, 7)(rng),
                                        static_cast<index_t>(n)));
  for (std::size_t k = 0; k + 1 < offsets.size(); ++k)
    std::sort(order.begin() + offsets[k], order.begin() + offsets[k + 1]);
  ASSERT_GT(offsets.size(), std::size_t{1} << 19);
  std::vector<std::int32_t> act(n);
  std::vector<std::uint16_t> wts(n);
  for (std::size_t i = 0; i < n; ++i) {
    act[i] = static_cast<std::int32_t>(rng());
    wts[i] = static_cast<std::uint16_t>(rng() % 5);
  }
  const field_meta meta = meta_for(s, "event", order.front());
  {
    run_file_writer w(dir / "run.h5", "wenn test");
    auto& fw = w.begin_field("map", meta, occ);
    for (std::size_t k = 0; k + 1 < offsets.size(); ++k)
      fw.on_wavefront(std::span<const index_t>(order).subspan(
          static_cast<std::size_t>(offsets[k]),
          static_cast<std::size_t>(offsets[k + 1] - offsets[k])));
    fw.finish(act, wts);
    w.commit();
  }
  EXPECT_EQ(files_in(dir), 1);
  const field_data d = run_file_reader(dir / "run.h5").read_field("map");
  EXPECT_EQ(d.meta.cycles, static_cast<std::int64_t>(offsets.size()) - 1);
  EXPECT_TRUE(d.wavefront_neurons == order) << "wavefront neurons differ";
  EXPECT_TRUE(d.wavefront_offsets == offsets) << "wavefront offsets differ";
  EXPECT_TRUE(d.occupancy == occ) << "occupancy differs";
  EXPECT_TRUE(d.activation == act) << "activation differs";
  EXPECT_TRUE(d.weights == wts) << "weights differ";
}

// How a dataset is laid out, asked of HDF5 itself: "contiguous", or "chunked" and the
// chunk's extent.
std::string stored_layout(const fs::path& file, const std::string& dataset) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t d = H5Dopen2(f, dataset.c_str(), H5P_DEFAULT);
  const hid_t pl = H5Dget_create_plist(d);
  std::string s = H5Pget_layout(pl) == H5D_CHUNKED ? "chunked" : "contiguous";
  if (s == "chunked") {
    hsize_t chunk = 0;
    H5Pget_chunk(pl, 1, &chunk);
    s += " " + std::to_string(chunk);
  }
  H5Pclose(pl);
  H5Dclose(d);
  H5Fclose(f);
  return s;
}

// Wavefronts handed over in place (read by the writer thread from the caller's memory)
// make the same field as copied ones: the same entries, types and batches (chunks), for
// a stream over several buffers, one within the first, and the two ways mixed.
TEST(run_file, wavefronts_in_place_make_the_same_field_as_copied_ones) {
  const fs::path dir = temp_dir();
  for (const shape& s : {shape({1601, 1403}), shape({30, 20})}) {
    const auto n = static_cast<std::size_t>(s.size());
    std::mt19937 rng(11);
    std::vector<index_t> order(n);
    std::iota(order.begin(), order.end(), index_t{0});
    std::shuffle(order.begin(), order.end(), rng);
    std::vector<index_t> offsets{0};
    while (offsets.back() < static_cast<index_t>(n))
      offsets.push_back(std::min<index_t>(
          offsets.back() + std::uniform_int_distribution<>(1, 9)(rng), static_cast<index_t>(n)));
    for (std::size_t k = 0; k + 1 < offsets.size(); ++k)
      std::sort(order.begin() + offsets[k], order.begin() + offsets[k + 1]);
    const std::vector<std::uint8_t> occ(n, 0);
    const std::vector<std::int32_t> act(n, 3);
    const std::vector<std::uint16_t> wts(n, 2);
    const fs::path file = dir / ("run" + std::to_string(n) + ".h5");
    {
      run_file_writer w(file, "wenn test");
      for (const std::string name : {"copied", "in_place", "mixed"}) {
        auto& fw = w.begin_field(name, meta_for(s, "event", 0), occ);
        for (std::size_t k = 0; k + 1 < offsets.size(); ++k) {
          const auto wave = std::span<const index_t>(order).subspan(
              static_cast<std::size_t>(offsets[k]),
              static_cast<std::size_t>(offsets[k + 1] - offsets[k]));
          // Mixed: in place for stretches of 1000 wavefronts, then copied.
          if (name == "in_place" || (name == "mixed" && k / 1000 % 2 == 0))
            fw.on_wavefront_in_place(wave);
          else
            fw.on_wavefront(wave);
        }
        fw.finish(act, wts);
      }
      w.commit();
    }
    const run_file_reader r(file);
    for (const std::string name : {"copied", "in_place", "mixed"}) {
      const field_data d = r.read_field(name);
      EXPECT_TRUE(d.wavefront_neurons == order) << name << ": wavefront neurons differ";
      EXPECT_TRUE(d.wavefront_offsets == offsets) << name << ": wavefront offsets differ";
      const std::string neurons = "fields/" + name + "/wavefronts/neurons";
      EXPECT_EQ(stored_type(file, neurons), "uint32") << name;
      EXPECT_EQ(stored_layout(file, neurons),
                stored_layout(file, "fields/copied/wavefronts/neurons"))
          << name;
    }
    EXPECT_EQ(stored_layout(file, "fields/copied/wavefronts/neurons"),
              n > (std::size_t{1} << 19) ? "chunked 524288" : "contiguous");
  }
}

// Rows longer than one of the writer's buffers (the equilibrium arrays go in blocks
// along the last axis), an occupancy that is not all 0/1 (copied as bytes), and a large
// field without wavefronts (empty neurons dataset).
TEST(run_file, long_rows_and_any_occupancy_bytes_read_back) {
  const fs::path dir = temp_dir();
  const shape s({2, 1100000});
  const auto n = static_cast<std::size_t>(s.size());
  std::mt19937 rng(3);
  std::vector<std::uint8_t> bits(n), bytes(n);
  for (std::size_t i = 0; i < n; ++i) {
    bits[i] = std::bernoulli_distribution(0.5)(rng);
    bytes[i] = static_cast<std::uint8_t>(rng());
  }
  std::vector<std::int32_t> act(n);
  std::iota(act.begin(), act.end(), -7);
  std::vector<std::uint16_t> wts(n);
  for (std::size_t i = 0; i < n; ++i) wts[i] = static_cast<std::uint16_t>(i % 5);
  {
    run_file_writer w(dir / "run.h5", "wenn test");
    for (const auto* occ : {&bits, &bytes}) {
      auto& fw = w.begin_field(occ == &bits ? "bits" : "bytes", meta_for(s, "sweep", 0), *occ);
      fw.finish(act, wts);
    }
    w.commit();
  }
  const run_file_reader r(dir / "run.h5");
  for (const auto* occ : {&bits, &bytes}) {
    const field_data d = r.read_field(occ == &bits ? "bits" : "bytes");
    EXPECT_TRUE(d.occupancy == *occ) << "occupancy differs";
    EXPECT_TRUE(d.activation == act) << "activation differs";
    EXPECT_TRUE(d.weights == wts) << "weights differ";
    EXPECT_EQ(d.meta.cycles, 0);
    EXPECT_TRUE(d.wavefront_neurons.empty());
    EXPECT_EQ(d.wavefront_offsets, std::vector<index_t>{0});
  }
}

// An occupancy made block by block (wenn plan over MPI ranks, where no rank holds the
// whole) reads back as the one given whole: odd sizes, several blocks, one block, and a
// byte other than 0 or 1 refused. The fill is asked for every neuron once, in order.
TEST(run_file, an_occupancy_filled_in_blocks_reads_back_as_the_one_given_whole) {
  const fs::path dir = temp_dir();
  std::mt19937 rng(27);
  for (const shape& s : {shape({3, 1500001}), shape({7, 13}), shape({1})}) {
    const auto n = static_cast<std::size_t>(s.size());
    std::vector<std::uint8_t> occ(n);
    for (auto& v : occ) v = std::bernoulli_distribution(0.3)(rng);
    const std::vector<std::int32_t> act(n, 4);
    const std::vector<std::uint16_t> wts(n, 1);
    index_t asked = 0;
    {
      run_file_writer w(dir / "run.h5", "wenn test");
      auto& whole = w.begin_field("whole", meta_for(s, "sweep", 0), occ);
      whole.finish(act, wts);
      auto& filled = w.begin_field(
          "filled", meta_for(s, "sweep", 0), [&](index_t first, index_t count, void* out) {
            EXPECT_EQ(first, asked);
            asked += count;
            std::memcpy(out, occ.data() + first, static_cast<std::size_t>(count));
          });
      filled.finish(act, wts);
      w.commit();
    }
    EXPECT_EQ(asked, s.size());
    const run_file_reader r(dir / "run.h5");
    EXPECT_TRUE(r.read_field("filled").occupancy == occ) << s.size() << " neurons";
    EXPECT_TRUE(r.read_field("whole").occupancy == occ);
    fs::remove(dir / "run.h5");
  }
  run_file_writer w(dir / "bad.h5", "wenn test");
  EXPECT_THROW(w.begin_field("map", meta_for(shape({4, 4}), "sweep", 0),
                             [](index_t, index_t count, void* out) {
                               std::memset(out, 2, static_cast<std::size_t>(count));
                             }),
               logic_error);
}

// A run that fits in the writer's first buffer gets exact-size wavefront datasets:
// no chunk of 2^16 entries or more (once at least 1 MiB a file) is left mostly empty.
TEST(run_file, small_run_makes_a_small_file) {
  const fs::path dir = temp_dir();
  const shape s({10, 10});
  std::vector<std::uint8_t> occ(100, 0);
  occ[55] = 1;
  std::vector<std::int32_t> act(100, 0);
  std::vector<std::uint16_t> wts(100, 0);
  {
    run_file_writer w(dir / "run.h5", "wenn test");
    auto& fw = w.begin_field("map", meta_for(s, "event", 0), occ);
    for (index_t k = 0; k < 5; ++k) {
      const std::vector<index_t> wave = {k, 10 + k};
      fw.on_wavefront(wave);
    }
    fw.finish(act, wts);
    // And a field without a single wavefront.
    w.begin_field("empty", meta_for(s, "event", 0), occ).finish(act, wts);
    w.commit();
  }
  EXPECT_LT(fs::file_size(dir / "run.h5"), 64u << 10);
  const run_file_reader r(dir / "run.h5");
  const field_data d = r.read_field("map");
  EXPECT_EQ(d.meta.cycles, 5);
  EXPECT_EQ(d.wavefront_neurons, (std::vector<index_t>{0, 10, 1, 11, 2, 12, 3, 13, 4, 14}));
  EXPECT_EQ(d.wavefront_offsets, (std::vector<index_t>{0, 2, 4, 6, 8, 10}));
  EXPECT_EQ(d.occupancy, occ);
  const field_data e = r.read_field("empty");
  EXPECT_EQ(e.meta.cycles, 0);
  EXPECT_TRUE(e.wavefront_neurons.empty());
  EXPECT_EQ(e.wavefront_offsets, std::vector<index_t>{0});

  // A short run on a large field: its wavefront datasets take no more room than their
  // entries either (no 4 MiB chunk for a handful of them).
  const shape big({2000, 1500});
  const auto n = static_cast<std::size_t>(big.size());
  {
    const std::vector<std::uint8_t> zeros(n, 0);
    const std::vector<std::int32_t> big_act(n, 1);
    const std::vector<std::uint16_t> big_wts(n, 0);
    run_file_writer w(dir / "big.h5", "wenn test");
    auto& fw = w.begin_field("map", meta_for(big, "event", 0), zeros);
    const std::vector<index_t> wave = {0, 1, 2};
    for (int k = 0; k < 3; ++k) fw.on_wavefront(wave);
    fw.finish(big_act, big_wts);
    w.commit();
  }
  // activation, weights and occupancy raw (6 bytes a neuron), the rest small.
  EXPECT_LT(fs::file_size(dir / "big.h5"), n * 6 + (64u << 10));
  EXPECT_EQ(run_file_reader(dir / "big.h5").read_field("map").wavefront_neurons.size(), 9u);
}

// Abandoned with work still queued for the writer thread (large buffers in flight, the
// occupancy not yet compressed), and after finish() without commit(): nothing is left,
// neither the file nor its temporary.
TEST(run_file, abandoned_writer_with_queued_work_leaves_nothing) {
  const fs::path dir = temp_dir();
  const shape s({2000, 1500});
  const auto n = static_cast<std::size_t>(s.size());
  std::vector<std::uint8_t> occ(n, 0);
  std::vector<index_t> wave(1 << 16);
  std::iota(wave.begin(), wave.end(), index_t{0});
  for (const bool finish : {false, true}) {
    {
      run_file_writer w(dir / "run.h5", "wenn test");
      auto& fw = w.begin_field("map", meta_for(s, "event", 0), occ);
      for (int k = 0; k < 40; ++k) fw.on_wavefront(wave);
      if (finish) {
        const std::vector<std::int32_t> act(n, 1);
        const std::vector<std::uint16_t> wts(n, 0);
        fw.finish(act, wts);
      }
      EXPECT_TRUE(fs::exists(w.temporary_path()));
    }
    EXPECT_EQ(files_in(dir), 0) << (finish ? "after finish()" : "during the run");
  }
}

// A write that fails on the writer thread (here: the file may not grow past 1 MiB, as
// on a full disk) is thrown on the caller's thread by a later call, not std::terminate,
// as a run_file_write_error in the system's words; the writer then cleans up as any
// abandoned one.
TEST(run_file, writer_thread_failure_is_thrown_to_the_caller) {
  const fs::path dir = temp_dir();
  const shape s({2000, 2000});
  const auto n = static_cast<std::size_t>(s.size());
  std::vector<std::uint8_t> occ(n, 0);
  std::vector<index_t> wave(4000);
  std::iota(wave.begin(), wave.end(), index_t{0});
  const std::vector<std::int32_t> act(n, 1);
  const std::vector<std::uint16_t> wts(n, 0);

  struct file_size_limit { // RLIMIT_FSIZE for this process; writes past it fail (EFBIG)
    rlimit saved{};
    void (*saved_handler)(int) = SIG_DFL;
    explicit file_size_limit(rlim_t bytes) {
      getrlimit(RLIMIT_FSIZE, &saved);
      saved_handler = std::signal(SIGXFSZ, SIG_IGN);
      rlimit r = saved;
      r.rlim_cur = bytes;
      setrlimit(RLIMIT_FSIZE, &r);
    }
    ~file_size_limit() {
      setrlimit(RLIMIT_FSIZE, &saved);
      std::signal(SIGXFSZ, saved_handler);
    }
  };

  std::string thrown_by, message; // the call that threw, and what it said
  {
    run_file_writer w(dir / "run.h5", "wenn test");
    const file_size_limit limit(1 << 20);
    std::string calling = "begin_field";
    try {
      auto& fw = w.begin_field("map", meta_for(s, "event", 0), occ);
      calling = "on_wavefront";
      for (int k = 0; k < 1000; ++k) fw.on_wavefront(wave);
      calling = "finish";
      fw.finish(act, wts);
      calling = "commit";
      w.commit();
    } catch (const run_file_write_error& e) {
      thrown_by = calling;
      message = e.what();
    }
  }
  ASSERT_FALSE(thrown_by.empty()) << "a file of 8+ MiB was written under a 1 MiB limit";
  // The failure happens on the writer thread once data flows, and comes back from a
  // later call naming the file asked for and the system's reason (EFBIG).
  EXPECT_NE(thrown_by, "begin_field") << message;
  EXPECT_EQ(message, "cannot write " + (dir / "run.h5").string() + ": File too large") << thrown_by;
  EXPECT_EQ(files_in(dir), 0);
}

// Text goes into the file as fixed-length strings; variable-length ones (as wenn wrote
// before) are read by the engine's own parser, which checks them against the file:
// libhdf5 1.10 would overflow its heap on a damaged one (H5HG_read trusting the global
// heap). An attribute holding several strings is refused by name.
TEST(run_file, text_is_fixed_length_and_variable_length_text_is_checked) {
  const fs::path dir = temp_dir();
  const fs::path run = dir / "run.h5";
  const shape s({4, 3});
  const std::vector<std::uint8_t> occ(12, 0);
  {
    run_file_writer w(run, "wenn test --out 'x y'");
    w.write_scenario("Workspace:\n0 28\n");
    auto& fw = w.begin_field("map", meta_for(s, "sweep", 0), occ);
    fw.finish(std::vector<std::int32_t>(12, 1), std::vector<std::uint16_t>(12, 0));
    w.commit();
  }
  {
    const run_file_reader rd(run);
    EXPECT_EQ(rd.command_line(), "wenn test --out 'x y'");
    EXPECT_EQ(rd.scenario().value(), "Workspace:\n0 28\n");
    EXPECT_EQ(rd.read_field("map").meta.mode, "sweep");
  }
  // Runs change(file, /fields/map) on the file, open for writing.
  auto edit = [&](auto&& change) {
    const hid_t f = H5Fopen(run.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    const hid_t g = H5Gopen2(f, "fields/map", H5P_DEFAULT);
    change(f, g);
    H5Gclose(g);
    H5Fclose(f);
  };
  edit([](hid_t f, hid_t g) {
    for (const char* name : {"mode", "neighbourhood", "axes"}) {
      const hid_t a = H5Aopen(g, name, H5P_DEFAULT);
      const hid_t t = H5Aget_type(a);
      EXPECT_EQ(H5Tget_class(t), H5T_STRING) << name;
      EXPECT_EQ(H5Tis_variable_str(t), 0) << name;
      H5Tclose(t);
      H5Aclose(a);
    }
    const hid_t ds = H5Dopen2(f, "scenario", H5P_DEFAULT);
    const hid_t t = H5Dget_type(ds);
    EXPECT_EQ(H5Tis_variable_str(t), 0);
    H5Tclose(t);
    H5Dclose(ds);
  });
  // What reading the file with read(reader) throws; a fresh reader each time, since HDF5
  // will not open a file for writing that this process has open.
  auto refusal = [&](auto&& read) {
    try {
      const run_file_reader rd(run);
      read(rd);
    } catch (const run_file_error& e) {
      return std::string(e.what());
    }
    return std::string("(read)");
  };

  // 'axes' as two fixed-length strings.
  edit([](hid_t, hid_t g) {
    const hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, 4);
    const hsize_t two = 2;
    const hid_t sp = H5Screate_simple(1, &two, nullptr);
    H5Adelete(g, "axes");
    const hid_t a = H5Acreate2(g, "axes", t, sp, H5P_DEFAULT, H5P_DEFAULT);
    EXPECT_GE(H5Awrite(a, t, "x,y\0x,y\0"), 0);
    H5Aclose(a);
    H5Sclose(sp);
    H5Tclose(t);
  });
  EXPECT_EQ(refusal([](const run_file_reader& rd) { rd.read_field("map"); }),
            run.string() + ": /fields/map: attribute 'axes' is not one string");

  // 'axes', 'mode' and /scenario as variable-length strings, as wenn wrote them before.
  edit([](hid_t f, hid_t g) {
    const hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, H5T_VARIABLE);
    const hid_t sp = H5Screate(H5S_SCALAR);
    for (const char* name : {"axes", "mode"}) {
      H5Adelete(g, name);
      const hid_t a = H5Acreate2(g, name, t, sp, H5P_DEFAULT, H5P_DEFAULT);
      const char* value = name[0] == 'a' ? "x,y" : "event";
      EXPECT_GE(H5Awrite(a, t, &value), 0);
      H5Aclose(a);
    }
    H5Ldelete(f, "scenario", H5P_DEFAULT);
    const hid_t ds = H5Dcreate2(f, "scenario", t, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const char* text = "Workspace:";
    EXPECT_GE(H5Dwrite(ds, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, &text), 0);
    H5Dclose(ds);
    H5Sclose(sp);
    H5Tclose(t);
  });
  {
    const run_file_reader rd(run);
    EXPECT_EQ(rd.scenario().value(), "Workspace:");
    const field_meta m = rd.read_field("map").meta;
    EXPECT_EQ(m.mode, "event");
    EXPECT_EQ(m.axes, "x,y");
  }

  // Damaged: the heap objects holding "event" and "Workspace:" claim more bytes than the
  // strings' lengths, which libhdf5 would copy into buffers of those lengths.
  std::string image = [&] {
    std::ifstream in(run, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }();
  int damaged = 0;
  for (std::size_t c = image.find("GCOL"); c != std::string::npos; c = image.find("GCOL", c + 1)) {
    std::uint64_t size = 0;
    std::memcpy(&size, &image[c + 8], 8); // little-endian, as the test machine
    // Objects after the 16-byte header: index (2), references (2), reserved (4), size
    // (8), the bytes padded to 8.
    for (std::size_t p = c + 16; p + 16 <= c + size;) {
      std::uint64_t n = 0;
      std::memcpy(&n, &image[p + 8], 8);
      if (image[p] == 0 && image[p + 1] == 0) break;
      const std::string value = image.substr(p + 16, n);
      if (value == "event" || value == "Workspace:") {
        const std::uint64_t more = n + 6;
        std::memcpy(&image[p + 8], &more, 8);
        ++damaged;
      }
      p += 16 + (n + 7) / 8 * 8;
    }
  }
  ASSERT_EQ(damaged, 2);
  std::ofstream(run, std::ios::binary | std::ios::trunc) << image;
  EXPECT_EQ(refusal([](const run_file_reader& rd) { rd.scenario(); }),
            run.string() + ": /scenario is a damaged variable-length string");
  EXPECT_EQ(refusal([](const run_file_reader& rd) { rd.read_field("map"); }),
            run.string() + ": /fields/map: attribute 'mode' is a damaged variable-length string");
}

// A run file as wenn wrote it before its text was fixed-length reads as it did.
TEST(run_file, files_with_variable_length_text_still_read) {
  const run_file_reader rd(fs::path(WENN_SOURCE_DIR) / "tests/fuzz/corpus/run_file/tiny_vlen.h5");
  EXPECT_EQ(rd.wenn_version(), "0.1.0");
  EXPECT_EQ(rd.command_line(), "/work/main/build/wenn simulate --map corpus/map/tiny.map --goal "
                               "0 0 --out corpus/run_file/tiny.h5");
  const field_data d = rd.read_field("map");
  EXPECT_EQ(d.meta.mode, "sweep");
  EXPECT_EQ(d.meta.neighbourhood, "k<=1");
  EXPECT_EQ(d.meta.axes, "x,y");
  EXPECT_EQ(d.meta.dims, (std::vector<std::int64_t>{4, 3}));
}

namespace {

// A spreading-model field (test::spreading_model, from rest) over random obstacles, run
// to equilibrium by the event stepper on 2 threads into a run file through
// finish_field; returns the field and the wavefronts as the stepper gave them.
template <class M>
field<M> write_spreading(const fs::path& file, const shape& s, int k, unsigned seed,
                         wavefront_log& log) {
  std::mt19937 rng(seed);
  std::vector<std::uint8_t> occ(static_cast<std::size_t>(s.size()));
  for (auto& o : occ) o = std::bernoulli_distribution(0.2)(rng);
  const index_t goal = std::uniform_int_distribution<index_t>(0, s.size() - 1)(rng);
  occ[static_cast<std::size_t>(goal)] = 0;
  field<M> f(s, k);
  test::spreading_inputs(f, occ, goal, seed);
  field_meta meta = make_field_meta(s, k, "event", 2, goal, grid_axes(s.rank(), true));
  meta.encoding = encoding_of(f);
  run_file_writer w(file, "wenn test");
  auto& fw = w.begin_field("map", meta, occ);
  tee t(log, fw);
  run_options opt;
  opt.mode = stepper_mode::event;
  opt.sink = &t;
  const execution_context ctx(2);
  run(f, ctx, opt);
  finish_field(fw, f);
  w.commit();
  return f;
}

// A model whose weights are not one-hot round-trips through a run file: the weight
// vectors, dense, in the model's weight type, and the activations in its activation
// type (int32, and int64 for the twin); the readers of another encoding refuse it. The
// largest field's weights (8.8 MB) span several of the writer's buffers, and its arrays
// are prefilled.
template <class M>
void dense_round_trip(const char* activation_type) {
  const fs::path dir = temp_dir();
  for (const auto& [s, k] :
       {std::pair{shape({41, 37}), 2}, std::pair{shape({13, 11, 8}, {false, false, true}), 1},
        std::pair{shape({1100, 1000}), 2}}) {
    SCOPED_TRACE(std::to_string(s.size()) + " neurons, K = " + std::to_string(k));
    const fs::path file = dir / ("dense_" + std::to_string(s.size()) + ".h5");
    wavefront_log log;
    const field<M> f = write_spreading<M>(file, s, k, 5 + static_cast<unsigned>(s.rank()), log);
    const int n = f.connectivity();
    // The case needs the dense encoding: some neuron holds several non-zero weights,
    // and some weight is neither 0 nor 1.
    int most = 0;
    bool other = false;
    for (index_t i = 0; i < f.size(); ++i) {
      const auto* w = f.weights_of(i);
      most = std::max<int>(
          most, static_cast<int>(std::count_if(w, w + n, [](auto v) { return v != 0; })));
      other = other || std::any_of(w, w + n, [](auto v) { return v > 1; });
    }
    ASSERT_GT(most, 1);
    ASSERT_TRUE(other);
    ASSERT_GT(log.size(), 5);

    EXPECT_EQ(stored_type(file, "fields/map/activation"), activation_type);
    EXPECT_EQ(stored_type(file, "fields/map/weights"), "uint8");
    std::vector<hsize_t> wdims(s.dims().begin(), s.dims().end());
    wdims.push_back(static_cast<hsize_t>(n));
    EXPECT_EQ(stored_extent(file, "fields/map/weights"), wdims);
    EXPECT_EQ(stored_type(file, "fields/map/wavefronts/neurons"), "uint32");

    const run_file_reader r(file);
    const auto d = r.read_field_of<M>("map");
    EXPECT_EQ(d.meta.encoding, encoding_of(f));
    EXPECT_EQ(d.meta.encoding.connectivity, n);
    EXPECT_TRUE(std::equal(d.activation.begin(), d.activation.end(), f.activation().begin(),
                           f.activation().end()))
        << "activation differs";
    EXPECT_TRUE(
        std::equal(d.weights.begin(), d.weights.end(), f.weights().begin(), f.weights().end()))
        << "weights differ";
    EXPECT_EQ(d.wavefront_neurons,
              std::vector<index_t>(log.neurons().begin(), log.neurons().end()));
    EXPECT_EQ(d.wavefront_offsets,
              std::vector<index_t>(log.offsets().begin(), log.offsets().end()));
    try {
      (void)r.read_field("map");
      ADD_FAILURE() << "SAPF's reader read dense weights";
    } catch (const run_file_error& e) {
      EXPECT_NE(
          std::string(e.what()).find("dense weights (uint8, " + std::to_string(n) + " per neuron)"),
          std::string::npos)
          << e.what();
    }
    EXPECT_THROW((void)r.read_field_of<sapf::model>("map"), run_file_error);
  }
}

} // namespace

TEST(run_file, a_model_with_dense_weights_round_trips) {
  dense_round_trip<test::spreading_model>("int32");
  dense_round_trip<test::basic_spreading_model<std::int64_t>>("int64");
}

// The encoding is checked where it could be lost: a field begun in SAPF's encoding
// takes no dense model's field, one begun dense no SAPF arrays, and a SAPF field is
// not read as a dense model's.
TEST(run_file, encodings_are_not_mixed_up) {
  const fs::path dir = temp_dir();
  const shape s({6, 5});
  std::vector<std::uint8_t> occ(30, 0);
  field<test::spreading_model> f(s, 1);
  {
    run_file_writer w(dir / "a.h5", "wenn test");
    auto& fw = w.begin_field("map", make_field_meta(s, 1, "event", 1, 0, "x,y"), occ);
    EXPECT_THROW(finish_field(fw, f), logic_error);
  }
  {
    run_file_writer w(dir / "b.h5", "wenn test");
    field_meta m = make_field_meta(s, 1, "event", 1, 0, "x,y");
    m.encoding = encoding_of(f);
    auto& fw = w.begin_field("map", m, occ);
    const std::vector<std::int32_t> act(30, 0);
    const std::vector<std::uint16_t> wts(30, 0);
    EXPECT_THROW(fw.finish(act, wts), logic_error);
    m.encoding.connectivity = 0; // dense weights of no slots
    EXPECT_THROW(w.begin_field("other", m, occ), logic_error);
  }
  {
    sapf::sapf_field g(s, 1);
    sapf::map_cspace(g, occ, 0);
    run_file_writer w(dir / "c.h5", "wenn test");
    auto& fw = w.begin_field("map", make_field_meta(s, 1, "event", 1, 0, "x,y"), occ);
    run_options opt;
    opt.sink = &fw;
    run(g, execution_context(1), opt);
    finish_field(fw, g);
    w.commit();
  }
  const run_file_reader r(dir / "c.h5");
  EXPECT_EQ(r.read_field("map").meta.encoding, field_encoding{});
  EXPECT_THROW((void)r.read_field_of<test::spreading_model>("map"), run_file_error);
  EXPECT_EQ(stored_type(dir / "c.h5", "fields/map/activation"), "int32");
  EXPECT_EQ(stored_type(dir / "c.h5", "fields/map/weights"), "uint8");
}

namespace {

// Field `name` of a version 1 fixture against the same field simulated again now (SAPF
// on the file's occupancy, goal and neighbourhood, sweep on 1 thread): what the reader
// makes of the old file is what the run was, not merely what this reader writes.
void check_v1_field(const run_file_reader& r, const std::string& name) {
  SCOPED_TRACE(name);
  const field_data d = r.read_field(name);
  // Stored as int8 slots (-1 for none), read as connections (0 for none, slot + 1).
  EXPECT_EQ(d.meta.encoding.weights, weight_encoding::adapted_slot);
  EXPECT_EQ(d.meta.encoding.weight, number_type::int8);
  std::vector<bool> periodic(d.meta.periodic.begin(), d.meta.periodic.end());
  const shape s(d.meta.dims, periodic);
  sapf::sapf_field f(s, static_cast<int>(d.meta.neighbourhood_order));
  std::vector<index_t> goal(d.meta.goal.begin(), d.meta.goal.end());
  sapf::map_cspace(f, d.occupancy, s.linear(goal));
  wavefront_log log;
  run_options opt;
  opt.mode = stepper_mode::sweep;
  opt.sink = &log;
  run(f, execution_context(1), opt);
  EXPECT_EQ(d.meta.cycles, log.size());
  EXPECT_EQ(d.activation, std::vector<std::int32_t>(f.activation().begin(), f.activation().end()));
  EXPECT_EQ(d.weights, adapted_connections(f));
  EXPECT_EQ(d.wavefront_neurons, std::vector<index_t>(log.neurons().begin(), log.neurons().end()));
  EXPECT_EQ(d.wavefront_offsets, std::vector<index_t>(log.offsets().begin(), log.offsets().end()));
}

} // namespace

// The fixtures of format version 1 (tests/runfile/fixtures, written before version 2)
// still read, and hold the runs they record.
TEST(run_file, reads_format_version_1) {
  const fs::path dir = WENN_FIXTURES;
  {
    const run_file_reader r(dir / "format_v1_simulate.h5");
    EXPECT_EQ(r.format_version(), 1);
    ASSERT_EQ(r.field_names(), std::vector<std::string>{"map"});
    EXPECT_EQ(stored_type(dir / "format_v1_simulate.h5", "fields/map/wavefronts/neurons"), "int64");
    check_v1_field(r, "map");
    const field_data d = r.read_field("map");
    EXPECT_EQ(d.meta.dims, (std::vector<std::int64_t>{16, 12}));
    EXPECT_EQ(d.meta.neighbourhood_order, 2);
    EXPECT_EQ(d.meta.cycles, 14);
    EXPECT_EQ(d.meta.start, (std::vector<std::int64_t>{13, 9}));
  }
  {
    const run_file_reader r(dir / "format_v1_plan_3d.h5");
    EXPECT_EQ(r.format_version(), 1);
    ASSERT_EQ(r.field_names(), std::vector<std::string>{"robot_1"});
    check_v1_field(r, "robot_1");
    EXPECT_EQ(r.read_field("robot_1").meta.periodic, (std::vector<std::uint8_t>{0, 0, 1}));
    EXPECT_NE(r.scenario().value().find("orientations 4"), std::string::npos);
    const auto path = r.read_array("paths/robot_1/holonomic").value();
    EXPECT_EQ(path.second, (std::vector<std::uint64_t>{35, 3}));
  }
}

namespace {

// The filter ids and chunk extent of a dataset, asked of HDF5 itself.
std::pair<std::vector<int>, std::vector<hsize_t>> stored_filters(const fs::path& file,
                                                                 const std::string& dataset) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t d = H5Dopen2(f, dataset.c_str(), H5P_DEFAULT);
  const hid_t p = H5Dget_create_plist(d);
  std::vector<int> ids;
  for (int k = 0; k < H5Pget_nfilters(p); ++k) {
    unsigned flags = 0, config = 0;
    std::size_t n = 0;
    ids.push_back(
        H5Pget_filter2(p, static_cast<unsigned>(k), &flags, &n, nullptr, 0, nullptr, &config));
  }
  std::vector<hsize_t> chunk;
  if (H5Pget_layout(p) == H5D_CHUNKED) {
    chunk.resize(1);
    H5Pget_chunk(p, 1, chunk.data());
  }
  H5Pclose(p);
  H5Dclose(d);
  H5Fclose(f);
  return {ids, chunk};
}

} // namespace

// --compress lz4: the log goes through the shuffle and LZ4 filters in chunks of one
// writer batch, and every array reads back as from the raw file. 800 x 800 neurons, 10 %
// blocked, log more than one batch (2^19 entries); 7 x 5 fewer, which a raw file stores contiguous.
TEST(run_file, lz4_log_reads_back_as_the_raw_one) {
  if (!compression_available(wavefront_compression::lz4))
    GTEST_SKIP() << "no LZ4 plugin (hdf5-filter-plugin)";
  const fs::path dir = temp_dir();
  for (const auto& s : {shape({800, 800}), shape({7, 5})}) {
    std::mt19937 rng(3);
    std::vector<std::uint8_t> occ(static_cast<std::size_t>(s.size()));
    for (auto& o : occ) o = std::bernoulli_distribution(0.1)(rng);
    const index_t goal = s.size() / 2;
    occ[static_cast<std::size_t>(goal)] = 0;
    field_data d[2];
    for (const auto c : {wavefront_compression::none, wavefront_compression::lz4}) {
      const fs::path file = dir / (std::string(to_string(c)) + ".h5");
      wenn::test::write_event_run(file, s, occ, goal, c, 2);
      d[c == wavefront_compression::lz4] = run_file_reader(file).read_field("map");
      for (const char* ds : {"neurons", "offsets"}) {
        const auto [ids, chunk] = stored_filters(file, std::string("fields/map/wavefronts/") + ds);
        if (c == wavefront_compression::none) {
          EXPECT_TRUE(ids.empty()) << ds;
          continue;
        }
        EXPECT_EQ(ids, (std::vector<int>{H5Z_FILTER_SHUFFLE, 32004})) << ds;
        ASSERT_EQ(chunk.size(), 1u) << ds;
        EXPECT_EQ(chunk[0],
                  std::min<hsize_t>(hsize_t{1} << 19, std::max<hsize_t>(s.size() + 1, 16)))
            << ds;
      }
      // The occupancy: raw, or through LZ4 alone (its bytes need no shuffle); a field of
      // at most 4096 neurons writes it at once, raw either way.
      const auto [ids, chunk] = stored_filters(file, "fields/map/occupancy");
      if (c == wavefront_compression::lz4 && s.size() > 4096)
        EXPECT_EQ(ids, std::vector<int>{32004});
      else
        EXPECT_TRUE(ids.empty());
      EXPECT_EQ(chunk.empty(), ids.empty());
    }
    EXPECT_GT(d[0].wavefront_neurons.size(), s.size() > 1000 ? std::size_t{1} << 19 : 1);
    EXPECT_EQ(d[0].wavefront_neurons, d[1].wavefront_neurons);
    EXPECT_EQ(d[0].wavefront_offsets, d[1].wavefront_offsets);
    EXPECT_EQ(d[0].activation, d[1].activation);
    EXPECT_EQ(d[0].weights, d[1].weights);
    EXPECT_EQ(d[0].occupancy, d[1].occupancy);
  }
}

// A file of format 2 written before the occupancy went raw (tests/runfile/fixtures) holds
// it deflated, and reads: the occupancy is the one its run saw (no active neuron on an
// obstacle here; replay's format test runs SAPF on it again and meets the stored log).
TEST(run_file, reads_a_deflated_occupancy) {
  const fs::path file = fs::path(WENN_FIXTURES) / "format_v2_deflated_occupancy.h5";
  EXPECT_EQ(stored_filters(file, "fields/map/occupancy").first,
            std::vector<int>{H5Z_FILTER_DEFLATE});
  const run_file_reader r(file);
  EXPECT_EQ(r.format_version(), 2);
  const field_data d = r.read_field("map");
  EXPECT_EQ(d.meta.dims, (std::vector<std::int64_t>{128, 96}));
  ASSERT_EQ(d.occupancy.size(), d.activation.size());
  std::size_t blocked = 0, active = 0;
  for (std::size_t i = 0; i < d.occupancy.size(); ++i) {
    blocked += d.occupancy[i] != 0;
    active += d.activation[i] > 0;
    EXPECT_FALSE(d.occupancy[i] != 0 && d.activation[i] > 0) << i;
  }
  EXPECT_GT(blocked, 0u);
  EXPECT_EQ(active, d.wavefront_neurons.size());
}

TEST(run_file, compression_names_parse_and_print) {
  EXPECT_EQ(parse_wavefront_compression("lz4"), wavefront_compression::lz4);
  EXPECT_EQ(parse_wavefront_compression("none"), wavefront_compression::none);
  EXPECT_FALSE(parse_wavefront_compression("zstd"));
  EXPECT_STREQ(to_string(wavefront_compression::lz4), "lz4");
  EXPECT_TRUE(compression_available(wavefront_compression::none));
}
