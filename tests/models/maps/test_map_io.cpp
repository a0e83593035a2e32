// Tests for wenn::maps::read_map: PGM (P2, P5 8/16-bit) and Moving AI .map files,
// the [x][y] cell convention, the blocked threshold, and one-line errors for bad input.
#include "wenn/maps/map_io.hpp"

#include "wenn/engine/errors.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

namespace {

using namespace std::string_literals;
using wenn::maps::occupancy_grid;
using wenn::maps::read_map;
namespace fs = std::filesystem;

// A fresh directory per test, removed afterwards, so tests can run in parallel.
class temp_dir {
public:
  temp_dir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::random_device entropy;
    path_ = fs::temp_directory_path() /
            ("wenn_map_io_" + std::string(info->name()) + "_" + std::to_string(entropy()));
    fs::create_directories(path_);
  }
  ~temp_dir() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  temp_dir(const temp_dir&) = delete;
  temp_dir& operator=(const temp_dir&) = delete;

  const fs::path& path() const { return path_; }

  fs::path write(const std::string& name, const std::string& bytes) const {
    const fs::path file = path_ / name;
    std::ofstream out(file, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return file;
  }

private:
  fs::path path_;
};

// The 3 wide x 2 high pattern used by the format tests (1 = blocked):
//   row y=0:  1 1 0
//   row y=1:  0 0 1
// Reading it transposed, or flipped, gives a different cells vector.
const std::vector<std::uint8_t> pattern_cells = {
    1, 0, // x = 0: y = 0, 1
    1, 0, // x = 1
    0, 1, // x = 2
};

void expect_pattern(const occupancy_grid& grid) {
  EXPECT_EQ(grid.width, 3);
  EXPECT_EQ(grid.height, 2);
  EXPECT_EQ(grid.cells, pattern_cells);
  EXPECT_TRUE(grid.blocked(0, 0));
  EXPECT_TRUE(grid.blocked(1, 0));
  EXPECT_FALSE(grid.blocked(2, 0));
  EXPECT_FALSE(grid.blocked(0, 1));
  EXPECT_TRUE(grid.blocked(2, 1));
}

std::string big_endian16(unsigned value) {
  return {static_cast<char>(value >> 8), static_cast<char>(value & 0xFF)};
}

TEST(map_io, p2_uses_x_column_y_row_indexing) {
  temp_dir dir;
  expect_pattern(read_map(dir.write("a.pgm", "P2\n3 2\n255\n0 0 255\n255 255 0\n")));
}

TEST(map_io, p5_8bit_uses_x_column_y_row_indexing) {
  temp_dir dir;
  expect_pattern(read_map(dir.write("a.pgm", "P5\n3 2\n255\n\x00\x00\xFF\xFF\xFF\x00"s)));
}

TEST(map_io, p5_16bit_is_big_endian) {
  temp_dir dir;
  // maxval 1000: 499 is blocked (998 < 1000), 500 free. Read little-endian, 499 (0x01F3)
  // would be 0xF301, over maxval.
  const std::string pixels = big_endian16(0) + big_endian16(499) + big_endian16(1000) +
                             big_endian16(500) + big_endian16(999) + big_endian16(1);
  expect_pattern(read_map(dir.write("a.pgm", "P5 3 2 1000\n" + pixels)));
}

TEST(map_io, pixel_at_exactly_half_is_free) {
  temp_dir dir;
  // Even maxval 10: 4 blocked, 5 (exactly half) free. Odd maxval 255: 127 blocked, 128 free.
  const auto even = read_map(dir.write("even.pgm", "P2 4 1 10\n0 4 5 10\n"));
  EXPECT_EQ(even.cells, (std::vector<std::uint8_t>{1, 1, 0, 0}));
  const auto odd = read_map(dir.write("odd.pgm", "P5 4 1 255\n\x00\x7F\x80\xFF"s));
  EXPECT_EQ(odd.cells, (std::vector<std::uint8_t>{1, 1, 0, 0}));
  const auto wide =
      read_map(dir.write("wide.pgm", "P5 2 1 65535\n" + big_endian16(32767) + big_endian16(32768)));
  EXPECT_EQ(wide.cells, (std::vector<std::uint8_t>{1, 0}));
}

TEST(map_io, pgm_header_allows_comments) {
  temp_dir dir;
  expect_pattern(read_map(
      dir.write("p2.pgm", "P2 # made by hand\n# a whole comment line\n3# width\n  2 #height\n"
                          "# before maxval\n255\n0 0 255\n255 255 0\n")));
  // A comment straight after maxval ends with its newline, which is then the single
  // whitespace byte before the raster (as netpbm reads it).
  expect_pattern(read_map(dir.write("p5.pgm", "P5\n#c\n3 2 255#note\n\x00\x00\xFF\xFF\xFF\x00"s)));
}

TEST(map_io, moving_ai_reads_every_char_kind) {
  temp_dir dir;
  const auto grid = read_map(dir.write("all.map", "type octile\nheight 2\nwidth 7\nmap\n"
                                                  ".G@OTWS\n"
                                                  "SWTO@G.\n"));
  ASSERT_EQ(grid.width, 7);
  ASSERT_EQ(grid.height, 2);
  const std::vector<int> row0 = {0, 0, 1, 1, 1, 1, 1};
  const std::vector<int> row1 = {1, 1, 1, 1, 1, 0, 0};
  for (int x = 0; x < 7; ++x) {
    EXPECT_EQ(grid.blocked(x, 0), row0[x] == 1) << "x " << x;
    EXPECT_EQ(grid.blocked(x, 1), row1[x] == 1) << "x " << x;
  }
}

TEST(map_io, moving_ai_uses_x_column_y_row_indexing) {
  temp_dir dir;
  expect_pattern(read_map(dir.write("a.map", "type octile\nheight 2\nwidth 3\nmap\n@@.\n..@\n")));
}

TEST(map_io, moving_ai_accepts_crlf_any_type_word_and_trailing_blank_lines) {
  temp_dir dir;
  expect_pattern(read_map(
      dir.write("crlf.map", "type tile\r\nheight 2\r\nwidth 3\r\nmap\r\n@@.\r\n..@\r\n\r\n")));
  expect_pattern(read_map(dir.write("noeol.map", "type octile\nheight 2\nwidth 3\nmap\n@@.\n..@")));
  expect_pattern(read_map(dir.write("crlf.pgm", "P2\r\n3 2\r\n255\r\n0 0 255\r\n255 255 0\r\n")));
}

TEST(map_io, missing_file_or_directory_cannot_be_opened) {
  temp_dir dir;
  const fs::path missing = dir.path() / "nope.map";
  for (const fs::path& path : {missing, dir.path()}) {
    try {
      read_map(path);
      ADD_FAILURE() << "no error for " << path;
    } catch (const wenn::input_error& error) {
      const std::string message = error.what();
      EXPECT_EQ(message.rfind(path.string() + ": cannot open", 0), 0u) << message;
    }
  }
}

struct bad_input {
  std::string name; // file name, also identifies the case
  std::string content;
  std::string location; // ":LINE:" expected after the name, or "" for no line number
  std::string mentions; // a piece of the message that says what was wrong
};

TEST(map_io, malformed_inputs_give_one_line_errors) {
  const std::string map_header = "type octile\nheight 2\nwidth 3\nmap\n";
  const std::vector<bad_input> cases = {
      {"empty.map", "", "", "empty file"},
      {"garbage.txt", "hello world\n", ":1:", "'hello world'"},
      {"ppm.pgm", "P6 3 2 255\n", ":1:", "'P6 3 2 255'"},
      {"control_chars.txt", "\x01\x02\nsecond"s, ":1:", "\\x01"},
      // PGM header
      {"zero_width.pgm", "P2 0 2 255\n", ":1:", "width W >= 1"},
      {"zero_height.pgm", "P2\n3\n0\n255\n", ":3:", "height H >= 1"},
      {"word_width.pgm", "P2\nabc 2 255\n", ":2:", "'abc'"},
      {"negative_width.pgm", "P2 -3 2 255\n", ":1:", "'-3'"},
      {"zero_maxval.pgm", "P2 3 2 0\n0 0 0 0 0 0\n", ":1:", "maxval 1..65535"},
      {"big_maxval.pgm", "P2 3 2 65536\n0 0 0 0 0 0\n", ":1:", "'65536'"},
      {"truncated_header.pgm", "P2 3", ":1:", "end of file"},
      {"huge_width.pgm", "P2 99999999999 5 255\n0\n", ":1:", "99999999999"},
      {"huge_both.pgm", "P5 4294967296 4294967296 255\n", ":1:", "<= 4294967296 cells"},
      {"just_over_cap.pgm", "P2 65537 65536 255\n", ":1:", "<= 4294967296 cells"},
      // P2 pixels
      {"p2_too_few.pgm", "P2 3 2 255\n0 0 0\n0 0\n", ":3:", "expected 6 pixel values, got 5"},
      {"p2_too_many.pgm", "P2 3 2 255\n0 0 0\n0 0 0\n0\n", ":4:", "end of file after 6"},
      {"p2_over_maxval.pgm", "P2 3 2 100\n0 0 0\n0 101 0\n", ":3:", "'101'"},
      {"p2_word.pgm", "P2 3 2 255\n0 0 x\n0 0 0\n", ":2:", "'x'"},
      {"p2_negative.pgm", "P2 3 2 255\n0 0 -1\n0 0 0\n", ":2:", "'-1'"},
      {"p2_comment_in_pixels.pgm", "P2 3 2 255\n0 0 0 # no\n0 0 0\n", ":2:", "'#'"},
      // P5 pixels (binary: no line numbers)
      {"p5_too_few.pgm", "P5 3 2 255\n\x00\x00"s, "", "P5 pixel data: expected 6 bytes, got 2"},
      {"p5_too_many.pgm", "P5 3 2 255\n\x00\x00\x00\x00\x00\x00\x00"s, "", "got 7"},
      {"p5_no_data.pgm", "P5 3 2 255", "", "got 0"},
      {"p5_16bit_odd.pgm", "P5 3 2 1000\n\x00\x00\x00\x00\x00\x00\x00"s, "", "expected 12 bytes"},
      {"p5_over_maxval.pgm", "P5 3 2 200\n\x00\x00\x00\x00\xC9\x00"s, "", "got 201 at x 1, y 1"},
      {"p5_16bit_over_maxval.pgm", "P5 1 1 1000\n\x03\xE9"s, "", "got 1001"},
      {"p5_huge.pgm", "P5 99999999999 99999999999 255\n\x00"s, ":1:", "99999999999"},
      // Moving AI header
      {"type_alone.map", "type\nheight 2\nwidth 3\nmap\n@@.\n..@\n", ":1:", "'type T'"},
      {"no_height.map", "type octile\n", ":2:", "end of file"},
      {"misspelt_width.map", "type octile\nheight 2\nwidht 3\nmap\n",
       ":3:", "expected 'width W' with W >= 1, got 'widht 3'"},
      {"zero_height.map", "type octile\nheight 0\nwidth 3\nmap\n", ":2:", "'height H'"},
      {"word_width.map", "type octile\nheight 2\nwidth three\nmap\n", ":3:", "'width three'"},
      {"width_first.map", "type octile\nwidth 3\nheight 2\nmap\n", ":2:", "'width 3'"},
      {"huge.map", "type octile\nheight 99999999999\nwidth 99999999999\nmap\n",
       ":3:", "<= 4294967296 cells"},
      {"no_map_line.map", "type octile\nheight 2\nwidth 3\n@@.\n..@\n", ":4:", "expected 'map'"},
      // Moving AI rows
      {"short_row.map", map_header + "@@.\n..\n", ":6:", "3 characters, got 2"},
      {"long_row.map", map_header + "@@..\n..@\n", ":5:", "3 characters, got 4"},
      {"bad_char.map", map_header + "@@.\n.x@\n", ":6:2:", "got 'x'"},
      {"tab_char.map", map_header + "@\t.\n..@\n", ":5:2:", "'\\x09'"},
      {"missing_row.map", map_header + "@@.\n", ":6:", "map row 2 of 2"},
      {"huge_height.map", "type octile\nheight 4000000\nwidth 1000\nmap\n...\n",
       ":5:", "1000 characters"},
      {"extra_row.map", map_header + "@@.\n..@\n\n...\n", ":8:", "end of file after 2 map rows"},
  };

  temp_dir dir;
  for (const auto& bad : cases) {
    SCOPED_TRACE(bad.name);
    const fs::path file = dir.write(bad.name, bad.content);
    try {
      read_map(file);
      ADD_FAILURE() << "no error";
    } catch (const wenn::input_error& error) {
      const std::string message = error.what();
      const std::string prefix = file.string() + (bad.location.empty() ? ": " : bad.location);
      EXPECT_EQ(message.rfind(prefix, 0), 0u) << message;
      EXPECT_NE(message.find(bad.mentions), std::string::npos) << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
      EXPECT_EQ(message.find('\r'), std::string::npos) << message;
    }
  }
}

// Writers for the round trip, independent of the reader.
std::string to_p5(const occupancy_grid& grid, unsigned maxval, std::mt19937& rng) {
  std::string out = "P5\n" + std::to_string(grid.width) + " " + std::to_string(grid.height) + "\n" +
                    std::to_string(maxval) + "\n";
  // Any value on the right side of the threshold will do; pick one at random.
  std::uniform_int_distribution<unsigned> dark(0, (maxval - 1) / 2);
  std::uniform_int_distribution<unsigned> light((maxval + 1) / 2, maxval);
  for (std::int64_t y = 0; y < grid.height; ++y) {
    for (std::int64_t x = 0; x < grid.width; ++x) {
      const unsigned value = grid.blocked(x, y) ? dark(rng) : light(rng);
      if (maxval < 256) {
        out += static_cast<char>(value);
      } else {
        out += big_endian16(value);
      }
    }
  }
  return out;
}

std::string to_moving_ai(const occupancy_grid& grid, std::mt19937& rng) {
  const std::string free_chars = ".G";
  const std::string blocked_chars = "@OTWS";
  std::string out = "type octile\nheight " + std::to_string(grid.height) + "\nwidth " +
                    std::to_string(grid.width) + "\nmap\n";
  for (std::int64_t y = 0; y < grid.height; ++y) {
    for (std::int64_t x = 0; x < grid.width; ++x) {
      const std::string& chars = grid.blocked(x, y) ? blocked_chars : free_chars;
      out += chars[std::uniform_int_distribution<std::size_t>(0, chars.size() - 1)(rng)];
    }
    out += '\n';
  }
  return out;
}

TEST(map_io, random_grids_round_trip_through_p5_and_moving_ai) {
  temp_dir dir;
  std::mt19937 rng(20240611);
  const std::vector<unsigned> maxvals = {1, 2, 3, 255, 256, 1000, 65535};
  for (int trial = 0; trial < 66; ++trial) {
    occupancy_grid grid;
    // The last trials span several of the reader's 64 x 64 transpose tiles, with partial
    // tiles at both edges.
    const bool large = trial >= 60;
    grid.width = std::uniform_int_distribution<std::int64_t>(large ? 65 : 1, large ? 300 : 17)(rng);
    grid.height =
        std::uniform_int_distribution<std::int64_t>(large ? 65 : 1, large ? 200 : 13)(rng);
    std::bernoulli_distribution wall(std::uniform_real_distribution<double>(0.0, 1.0)(rng));
    for (std::int64_t i = 0; i < grid.width * grid.height; ++i) grid.cells.push_back(wall(rng));

    const unsigned maxval = maxvals[static_cast<std::size_t>(trial) % maxvals.size()];
    SCOPED_TRACE("trial " + std::to_string(trial) + ", maxval " + std::to_string(maxval));
    const auto from_pgm = read_map(dir.write("t.pgm", to_p5(grid, maxval, rng)));
    EXPECT_EQ(from_pgm.width, grid.width);
    EXPECT_EQ(from_pgm.height, grid.height);
    EXPECT_EQ(from_pgm.cells, grid.cells);
    const auto from_map = read_map(dir.write("t.map", to_moving_ai(grid, rng)));
    EXPECT_EQ(from_map.width, grid.width);
    EXPECT_EQ(from_map.height, grid.height);
    EXPECT_EQ(from_map.cells, grid.cells);
  }
}

} // namespace

namespace {

// A random map of each format, fixed seed: P5 8-bit (streamed), P5 16-bit, P2, Moving AI.
std::string random_map(std::mt19937_64& rng, int format, int w, int h) {
  std::bernoulli_distribution wall(0.3);
  std::string out;
  if (format == 3) {
    out = "type octile\nheight " + std::to_string(h) + "\nwidth " + std::to_string(w) + "\nmap\n";
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) out += wall(rng) ? '@' : '.';
      out += '\n';
    }
    return out;
  }
  const int maxval = format == 1 ? 1000 : (rng() % 2 ? 255 : 200);
  out = (format == 2 ? "P2\n"s : "P5\n"s) + "# a comment\n" + std::to_string(w) + " " +
        std::to_string(h) + "\n" + std::to_string(maxval) + "\n";
  for (int i = 0; i < w * h; ++i) {
    const unsigned v = wall(rng) ? static_cast<unsigned>(rng() % (maxval / 2))
                                 : static_cast<unsigned>(maxval / 2 + rng() % (maxval / 2 + 1));
    if (format == 2)
      out += std::to_string(v) + (i % 17 == 16 ? "\n" : " ");
    else if (format == 1)
      out += big_endian16(v);
    else
      out += static_cast<char>(v);
  }
  return out;
}

} // namespace

TEST(map_io, a_strip_of_columns_equals_those_of_the_whole_map) {
  // read_map_strip against read_map: the same free cells per column, the same probes and
  // the columns chosen, for every format (the streamed 8-bit P5 and the others).
  temp_dir dir;
  std::mt19937_64 rng(2212);
  for (int t = 0; t < 40; ++t) {
    const int format = t % 4, w = 1 + static_cast<int>(rng() % 70),
              h = 1 + static_cast<int>(rng() % 50);
    const auto file = dir.write("m" + std::to_string(t), random_map(rng, format, w, h));
    const occupancy_grid whole = read_map(file);
    std::vector<std::pair<std::int64_t, std::int64_t>> probes;
    for (int p = 0; p < 5; ++p)
      probes.emplace_back(static_cast<std::int64_t>(rng() % (w + 2)) - 1,
                          static_cast<std::int64_t>(rng() % (h + 2)) - 1);
    const std::int64_t x0 = static_cast<std::int64_t>(rng() % static_cast<unsigned>(w));
    const std::int64_t x1 =
        x0 + static_cast<std::int64_t>(rng() % static_cast<unsigned>(w - x0 + 1));
    std::vector<std::int64_t> seen;
    const auto strip =
        wenn::maps::read_map_strip(file, probes, [&](const std::vector<std::int64_t>& f) {
          seen = f;
          return std::pair{x0, x1};
        });
    SCOPED_TRACE("format " + std::to_string(format) + ", " + std::to_string(w) + " x " +
                 std::to_string(h));
    ASSERT_EQ(strip.width, whole.width);
    ASSERT_EQ(strip.height, whole.height);
    std::vector<std::int64_t> free(static_cast<std::size_t>(w), 0);
    for (int x = 0; x < w; ++x)
      for (int y = 0; y < h; ++y) free[static_cast<std::size_t>(x)] += whole.blocked(x, y) ? 0 : 1;
    EXPECT_EQ(strip.free_per_column, free);
    EXPECT_EQ(seen, free);
    for (std::size_t p = 0; p < probes.size(); ++p) {
      const auto [x, y] = probes[p];
      const int want = x < 0 || y < 0 || x >= w || y >= h ? 2 : whole.blocked(x, y);
      EXPECT_EQ(strip.probes[p], want);
    }
    EXPECT_EQ(strip.first_column, x0);
    EXPECT_EQ(strip.columns, x1 - x0);
    const std::vector<std::uint8_t> cut(whole.cells.begin() + x0 * h, whole.cells.begin() + x1 * h);
    EXPECT_EQ(strip.cells, cut);
  }
}

TEST(map_io, a_strip_of_a_bad_map_is_refused_as_the_whole_map_is) {
  temp_dir dir;
  const auto none = [](const std::vector<std::int64_t>&) {
    return std::pair<std::int64_t, std::int64_t>{0, 0};
  };
  for (const std::string& bytes :
       {"P5\n3 2\n200\n\x01\x02\xff\x03\x04\x05"s, "P5\n3 2\n255\n\x01\x02"s,
        "P5\n3 2\n255\n\x01\x02\x03\x04\x05\x06\x07"s, "P2\n2 1\n9\n1 99\n"s}) {
    const auto file = dir.write("bad", bytes);
    std::string whole, strip;
    try {
      read_map(file);
    } catch (const wenn::input_error& e) {
      whole = e.what();
    }
    try {
      wenn::maps::read_map_strip(file, {}, none);
    } catch (const wenn::input_error& e) {
      strip = e.what();
    }
    EXPECT_FALSE(whole.empty());
    EXPECT_EQ(strip, whole);
  }
}
