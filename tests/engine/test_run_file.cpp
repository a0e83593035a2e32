// The run file writer and reader: a written field reads back to the same arrays, a run
// that is abandoned leaves no file, and foreign or damaged files are refused clearly.
#include "wenn/engine/run_file.hpp"
#include "wenn/engine/stepper.hpp"
#include "wenn/sapf/setup.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <random>

using namespace wenn;
namespace fs = std::filesystem;

namespace {

fs::path temp_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path p =
      fs::temp_directory_path() / ("wenn_test_run_file_" + std::string(info->name()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

field_meta meta_for(const shape& s, const std::string& mode, index_t goal) {
  field_meta m;
  m.dims = s.dims();
  for (int a = 0; a < s.rank(); ++a) m.periodic.push_back(s.periodic(a) ? 1 : 0);
  m.neighbourhood = "k<=1";
  m.neighbourhood_order = 1;
  m.mode = mode;
  m.threads = 2;
  std::vector<index_t> c(static_cast<std::size_t>(s.rank()));
  s.coords(goal, c);
  m.goal = c;
  m.axes = s.rank() == 3 ? "x,y,theta" : "x,y";
  m.cell_size.assign(static_cast<std::size_t>(s.rank()), 0.5);
  m.first_centre.assign(static_cast<std::size_t>(s.rank()), 0.25);
  return m;
}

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
  field_meta meta = meta_for(s, "event", goal);
  meta.start = std::vector<std::int64_t>{1, 2, 3};
  {
    run_file_writer w(dir / "run.h5", "wenn test");
    w.write_scenario("Workspace:\n0 28\n0 28\n");
    auto& fw = w.begin_field("robot_1", meta, occ);
    // Tee: the log for comparison and the writer under test.
    struct tee : wavefront_sink {
      wavefront_sink* a;
      wavefront_sink* b;
      void on_wavefront(std::span<const index_t> n) override {
        a->on_wavefront(n);
        b->on_wavefront(n);
      }
    } t;
    t.a = &log;
    t.b = &fw;
    run_options opt;
    opt.mode = stepper_mode::event;
    opt.sink = &t;
    run(f, ctx, opt);
    fw.finish(f.activation(), adapted_slots(f));
    const std::vector<double> path = {1, 2, 0.5, 3, 4, 0.25};
    w.write_path("robot_1", "holonomic", path);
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
  EXPECT_EQ(d.weights, adapted_slots(f));
  EXPECT_EQ(d.meta.cycles, log.size());
  EXPECT_EQ(d.wavefront_neurons, std::vector<index_t>(log.neurons().begin(), log.neurons().end()));
  EXPECT_EQ(d.wavefront_offsets, std::vector<index_t>(log.offsets().begin(), log.offsets().end()));
  EXPECT_EQ(r.read_path("robot_1", "holonomic").value(),
            (std::vector<double>{1, 2, 0.5, 3, 4, 0.25}));
  EXPECT_FALSE(r.read_path("robot_1", "carlike").has_value());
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
    std::vector<std::int8_t> wts(64 * 64, -1);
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
