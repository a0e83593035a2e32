// Tests for wenn::scenario::parse and read (docs/SCENARIO_FORMAT.md): a full file, the
// thesis's own example with its " - annotation" tails, comments, defaults, and a table
// of malformed files, each of which must fail with one line "FILE:LINE: expected ...".
#include "wenn/scenario/scenario.hpp"

#include "wenn/engine/errors.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace {

using wenn::scenario::parse;
using wenn::scenario::scenario;
namespace fs = std::filesystem;

// Case 2 of section 5.1 with three obstacles (the last one concave). The line numbers
// matter: the malformed cases below are edits of this text at given lines.
const std::string case2 = R"(# Case 2 of section 5.1: a rectangular robot at a fixed orientation.
Workspace:
0.0 28.0        # xmin xmax
0.0 28.0        # ymin ymax
Obstacles:
3               # count
Rectangle
10 10
14 10
14 16
10 16
Triangle
4 18
8 18
6 22
Polygon 5
18 4
24 4
24 10
21 7
18 10
Robot:
1
Rectangle
.98 -.48
.98 .48
-.98 .48
-.98 -.48
Start:
2.75 4.25 20        # x y theta_degrees
Goal:
23.75 25.25 20
Settings:
resolution 0.5
orientations 18
neighbourhood 2
protective_layer 1
turning_radius 1.0
kinematics holonomic
)";

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

std::string join_lines(const std::vector<std::string>& lines) {
  std::string text;
  for (const auto& l : lines) {
    text += l;
    text += '\n';
  }
  return text;
}

// base (case2 unless given) with lines first..last (1-based, inclusive) replaced by
// `with` (any number of lines, none when empty).
std::string edit(int first, int last, const std::string& with, const std::string& base = case2) {
  auto lines = split_lines(base);
  auto begin = lines.begin() + (first - 1);
  lines.erase(begin, lines.begin() + last);
  const auto added = split_lines(with);
  lines.insert(lines.begin() + (first - 1), added.begin(), added.end());
  return join_lines(lines);
}
std::string replace(int line, const std::string& with, const std::string& base = case2) {
  return edit(line, line, with, base);
}
std::string append(const std::string& with) {
  return case2 + with;
}

// A settings line appended to the example (line 40) is refused with an input_error
// whose message holds every one of `parts`.
void expect_setting_refused(const std::string& text, const std::vector<std::string>& parts) {
  try {
    parse(append(text + "\n"), "x.scn");
    ADD_FAILURE() << "accepted";
  } catch (const wenn::input_error& e) {
    const std::string m = e.what();
    for (const auto& part : parts) EXPECT_NE(m.find(part), std::string::npos) << m;
  }
}

// The input_error message of parsing text, or "" when it parses.
std::string error_of(const std::string& text, const std::string& source = "case.scn") {
  try {
    parse(text, source);
  } catch (const wenn::input_error& e) {
    return e.what();
  }
  return "";
}

TEST(scenario, full_file_parses_to_its_values) {
  const scenario sc = parse(case2, "case2.scn");
  EXPECT_EQ(sc.source, "case2.scn");
  EXPECT_EQ(sc.text, case2);
  EXPECT_EQ(sc.xmin, 0.0);
  EXPECT_EQ(sc.xmax, 28.0);
  EXPECT_EQ(sc.ymin, 0.0);
  EXPECT_EQ(sc.ymax, 28.0);

  ASSERT_EQ(sc.obstacles.size(), 3u);
  EXPECT_EQ(sc.obstacles[0].type, "Rectangle");
  EXPECT_EQ(sc.obstacles[0].line, 7);
  ASSERT_EQ(sc.obstacles[0].vertices.size(), 4u);
  EXPECT_EQ(sc.obstacles[0].vertices[2].x, 14.0);
  EXPECT_EQ(sc.obstacles[0].vertices[2].y, 16.0);
  EXPECT_EQ(sc.obstacles[1].type, "Triangle");
  EXPECT_EQ(sc.obstacles[1].line, 12);
  ASSERT_EQ(sc.obstacles[1].vertices.size(), 3u);
  EXPECT_EQ(sc.obstacles[1].vertices[2].x, 6.0);
  EXPECT_EQ(sc.obstacles[1].vertices[2].y, 22.0);
  EXPECT_EQ(sc.obstacles[2].type, "Polygon");
  EXPECT_EQ(sc.obstacles[2].line, 16);
  ASSERT_EQ(sc.obstacles[2].vertices.size(), 5u);
  EXPECT_EQ(sc.obstacles[2].vertices[3].x, 21.0);
  EXPECT_EQ(sc.obstacles[2].vertices[3].y, 7.0);

  ASSERT_EQ(sc.robots.size(), 1u);
  EXPECT_EQ(sc.robots[0].type, "Rectangle");
  EXPECT_EQ(sc.robots[0].line, 24);
  ASSERT_EQ(sc.robots[0].vertices.size(), 4u);
  EXPECT_EQ(sc.robots[0].vertices[0].x, 0.98);
  EXPECT_EQ(sc.robots[0].vertices[0].y, -0.48);
  EXPECT_EQ(sc.robots[0].vertices[3].x, -0.98);
  EXPECT_EQ(sc.robots[0].vertices[3].y, -0.48);

  ASSERT_EQ(sc.starts.size(), 1u);
  EXPECT_EQ(sc.starts[0].x, 2.75);
  EXPECT_EQ(sc.starts[0].y, 4.25);
  EXPECT_EQ(sc.starts[0].theta_degrees, 20.0);
  EXPECT_EQ(sc.starts[0].line, 30);
  ASSERT_EQ(sc.goals.size(), 1u);
  EXPECT_EQ(sc.goals[0].x, 23.75);
  EXPECT_EQ(sc.goals[0].y, 25.25);
  EXPECT_EQ(sc.goals[0].theta_degrees, 20.0);
  EXPECT_EQ(sc.goals[0].line, 32);

  const auto& st = sc.settings;
  EXPECT_EQ(st.resolution, 0.5);
  EXPECT_EQ(st.orientations, 18);
  EXPECT_EQ(st.neighbourhood, 2);
  EXPECT_EQ(st.protective_layer, 1);
  EXPECT_EQ(st.turning_radius, 1.0);
  EXPECT_EQ(st.kinematics, "holonomic");
  EXPECT_EQ(st.shortcut_iterations, 200);
  EXPECT_EQ(st.seed, 1);
  EXPECT_EQ(st.lines.at("resolution"), 34);
  EXPECT_EQ(st.lines.at("kinematics"), 39);
}

// Section 5.1's example, as printed: "Workspace:" with colons, "2 - Number of obstacles",
// "x1 y1 - Vertex 1" (with numbers in place of the symbols), a "Type of obstacle" tail.
TEST(scenario, thesis_example_annotations_parse) {
  const std::string text = "Workspace:\n"
                           "0.0 28.0\n"
                           "0.0 28.0\n"
                           "Obstacles:\n"
                           "2 - Number of obstacles\n"
                           "Triangle - Type of obstacle\n"
                           "1 1 - Vertex 1\n"
                           "3 1 - Vertex2\n"
                           "2 3 -  Vertex3\n"
                           "Rectangle - Type of obstacle\n"
                           "10 10 - Vertexl\n"
                           "14 10 - Vertex2\n"
                           "14 16 - Vertex3\n"
                           "10 16 - Vertex4\n"
                           "Robot:\n"
                           "1 - Number of robots\n"
                           "Rectangle - Type of robot\n"
                           ".98 -.48 - Vertex1\n"
                           ".98 .48\t-\tVertex2\n"
                           "-.98 .48 - Vertex3\n"
                           "-.98 -.48 - Vertex4\n"
                           "Start: - one pose per robot\n"
                           "2.75 4.25 20 - x y theta\n"
                           "Goal:\n"
                           "23.75 25.25 -20 - theta may be negative\n"
                           "Settings:\n"
                           "orientations 36 - every 10 degrees\n";
  const scenario sc = parse(text, "thesis.scn");
  ASSERT_EQ(sc.obstacles.size(), 2u);
  EXPECT_EQ(sc.obstacles[0].type, "Triangle");
  EXPECT_EQ(sc.obstacles[0].vertices[2].x, 2.0);
  EXPECT_EQ(sc.obstacles[0].vertices[2].y, 3.0);
  EXPECT_EQ(sc.obstacles[1].type, "Rectangle");
  ASSERT_EQ(sc.robots.size(), 1u);
  EXPECT_EQ(sc.robots[0].vertices[1].x, 0.98);
  EXPECT_EQ(sc.robots[0].vertices[1].y, 0.48);
  EXPECT_EQ(sc.robots[0].vertices[3].x, -0.98);
  EXPECT_EQ(sc.robots[0].vertices[3].y, -0.48);
  EXPECT_EQ(sc.starts[0].theta_degrees, 20.0);
  EXPECT_EQ(sc.goals[0].theta_degrees, -20.0);
  EXPECT_EQ(sc.settings.orientations, 36);
}

// The second printing in the thesis: headers without colons, point robot as a tiny
// rectangle, and "Robots" as an alternative name.
TEST(scenario, headers_without_colons_parse) {
  const std::string text = "Workspace\n0.0 28.0\n0.0 28.0\nObstacles\n0\nRobots\n1\nRectangle\n"
                           ".01 -.01\n.01 .01\n-.01 .01\n-.01 -.01\nGoal\n27 27 0\nStart\n"
                           "1 1 0\n";
  const scenario sc = parse(text, "point.scn");
  EXPECT_TRUE(sc.obstacles.empty());
  ASSERT_EQ(sc.robots.size(), 1u);
  EXPECT_EQ(sc.robots[0].vertices[0].x, 0.01);
  EXPECT_EQ(sc.starts[0].x, 1.0);
  EXPECT_EQ(sc.goals[0].x, 27.0);
}

TEST(scenario, comments_and_blank_lines_are_ignored) {
  const std::string text = "\xEF\xBB\xBF# a BOM, then a comment line\r\n"
                           "\r\n"
                           "   \t\n"
                           "Workspace:# no space before the comment\n"
                           "  -1e1 1E1   # scientific notation\r\n"
                           "\n"
                           "-10 +10\n"
                           "Obstacles:\n"
                           "# none here\n"
                           "0\n"
                           "Robot:\n"
                           "1\n"
                           "Triangle\n"
                           "0 0\n"
                           "1 0   #\n"
                           "0 1#\n"
                           "Start:\n"
                           "10 -10 1e3 # on the boundary, any theta\n"
                           "Goal:\n"
                           "\t0   0  280\t\n"
                           "# trailing comment, no newline at the end";
  const scenario sc = parse(text, "comments.scn");
  EXPECT_EQ(sc.text, text);
  EXPECT_EQ(sc.xmin, -10.0);
  EXPECT_EQ(sc.xmax, 10.0);
  EXPECT_EQ(sc.ymax, 10.0);
  ASSERT_EQ(sc.robots.size(), 1u);
  EXPECT_EQ(sc.robots[0].line, 13);
  EXPECT_EQ(sc.robots[0].vertices[1].x, 1.0);
  EXPECT_EQ(sc.starts[0].x, 10.0);
  EXPECT_EQ(sc.starts[0].y, -10.0);
  EXPECT_EQ(sc.starts[0].theta_degrees, 1000.0);
  EXPECT_EQ(sc.starts[0].line, 18);
  EXPECT_EQ(sc.goals[0].line, 20);
}

TEST(scenario, settings_default_when_absent) {
  const scenario sc = parse(edit(33, 39, ""), "defaults.scn");
  const auto& st = sc.settings;
  EXPECT_EQ(st.resolution, 0.5);
  EXPECT_EQ(st.orientations, 1);
  EXPECT_EQ(st.neighbourhood, 2);
  EXPECT_EQ(st.protective_layer, 1);
  EXPECT_EQ(st.turning_radius, 1.0);
  EXPECT_EQ(st.kinematics, "holonomic");
  EXPECT_EQ(st.shortcut_iterations, 200);
  EXPECT_EQ(st.seed, 1);
  EXPECT_TRUE(st.lines.empty());

  // An empty Settings section and a partial one keep the other defaults too.
  EXPECT_EQ(parse(edit(34, 39, ""), "empty.scn").settings.orientations, 1);
  // (A car needs orientation layers: kinematics carlike with orientations 1 is an error.)
  const scenario partial =
      parse(edit(34, 39, "kinematics carlike\nturning_radius 2.5\norientations 12"), "p.scn");
  EXPECT_EQ(partial.settings.kinematics, "carlike");
  EXPECT_EQ(partial.settings.turning_radius, 2.5);
  EXPECT_EQ(partial.settings.resolution, 0.5);
  EXPECT_EQ(partial.settings.protective_layer, 1);
}

TEST(scenario, car_like_settings_are_read) {
  const scenario sc = parse(append("shortcut_iterations 0\nseed 2147483647\n"), "c.scn");
  EXPECT_EQ(sc.settings.shortcut_iterations, 0);
  EXPECT_EQ(sc.settings.seed, 2147483647);
  EXPECT_EQ(sc.settings.lines.at("seed"), 41);
  EXPECT_EQ(sc.settings.reverse_cost, 1);
  EXPECT_EQ(sc.settings.reversal_cost, 0);
  const scenario costly = parse(append("reverse_cost 2.5\nreversal_cost 0\n"), "c.scn");
  EXPECT_EQ(costly.settings.reverse_cost, 2.5);
  EXPECT_EQ(costly.settings.reversal_cost, 0);
}

TEST(scenario, coordination_axes_and_cells_are_read_and_checked) {
  const scenario plain = parse(append(""), "c.scn");
  EXPECT_EQ(plain.settings.coordination_axes, "conflicts");
  EXPECT_EQ(plain.settings.coordination_cells, 1e7);
  const scenario fine = parse(append("coordination_axes fine\ncoordination_cells 5e4\n"), "c.scn");
  EXPECT_EQ(fine.settings.coordination_axes, "fine");
  EXPECT_EQ(fine.settings.coordination_cells, 5e4);
  EXPECT_EQ(plain.settings.coordination_back_up, "on");
  EXPECT_EQ(parse(append("coordination_back_up off\n"), "c.scn").settings.coordination_back_up,
            "off");
  for (const auto& [text, expect] : std::vector<std::pair<std::string, std::string>>{
           {"coordination_axes coarse", "expected 'coordination_axes' followed by 'conflicts'"},
           {"coordination_cells 0", "expected 'coordination_cells' followed by a number > 0"},
           {"coordination_cells 0.5", "a number from 1 to 1e15"},
           {"coordination_cells 1e16", "a number from 1 to 1e15"},
           {"coordination_back_up yes", "expected 'coordination_back_up' followed by 'on'"},
       }) {
    SCOPED_TRACE(text);
    expect_setting_refused(text, {"x.scn:40: ", expect});
  }
}

TEST(scenario, unknown_settings_are_errors_naming_the_nearest_key) {
  // A misspelt key used to leave its setting at the default without a word.
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"orientation 18", "did you mean 'orientations'?"},
      {"protective_layers 0", "did you mean 'protective_layer'?"},
      {"neighborhood 2", "did you mean 'neighbourhood'?"},
      {"warp_drive on", "got 'warp_drive'"},
  };
  for (const auto& [text, expect] : cases) {
    SCOPED_TRACE(text);
    expect_setting_refused(
        text, {"x.scn:40: expected a known setting (resolution, orientations", expect});
  }
  try {
    parse(append("warp_drive on\n"), "x.scn");
  } catch (const wenn::input_error& e) {
    EXPECT_EQ(std::string(e.what()).find("did you mean"), std::string::npos) << e.what();
  }
}

TEST(scenario, sections_after_robot_come_in_any_order) {
  // Settings first, then Goal, then Start.
  const std::string text = edit(29, 39,
                                "Settings:\nresolution 0.25\nprotective_layer 0\n"
                                "Goal:\n23.75 25.25 20\nStart:\n2.75 4.25 20");
  const scenario sc = parse(text, "order.scn");
  EXPECT_EQ(sc.settings.resolution, 0.25);
  EXPECT_EQ(sc.settings.protective_layer, 0);
  EXPECT_EQ(sc.starts[0].line, 35);
  EXPECT_EQ(sc.goals[0].line, 33);
}

TEST(scenario, several_robots_take_one_pose_each_in_order) {
  const std::string text =
      edit(23, 32,
           "2\nRectangle\n.98 -.48\n.98 .48\n-.98 .48\n-.98 -.48\nTriangle\n0 0\n1 0\n"
           "0 1\nStart:\n1 1 0\n2 2 90\nGoal:\n3 3 0\n4 4 180");
  const scenario sc = parse(text, "two.scn");
  ASSERT_EQ(sc.robots.size(), 2u);
  EXPECT_EQ(sc.robots[1].type, "Triangle");
  ASSERT_EQ(sc.starts.size(), 2u);
  ASSERT_EQ(sc.goals.size(), 2u);
  EXPECT_EQ(sc.starts[1].theta_degrees, 90.0);
  EXPECT_EQ(sc.goals[1].x, 4.0);
  EXPECT_EQ(sc.goals[1].theta_degrees, 180.0);
}

TEST(scenario, rotated_rectangles_and_concave_polygons_are_valid) {
  // A rectangle at 45 degrees written clockwise, and a concave "L" hexagon.
  const std::string text =
      edit(7, 21,
           "Rectangle\n5 1\n4 2\n6 4\n7 3\nPolygon 6\n10 10\n16 10\n16 12\n12 12\n"
           "12 16\n10 16\nTriangle\n20 20\n22 20\n20 22");
  const scenario sc = parse(text, "shapes.scn");
  EXPECT_EQ(sc.obstacles[0].type, "Rectangle");
  EXPECT_EQ(sc.obstacles[1].vertices.size(), 6u);
}

TEST(scenario, grid_checks_allow_rounding_and_the_cell_limit) {
  // 0.6 / 0.2 is 2.9999999999999996 in doubles: still three cells.
  const scenario sc = parse(edit(3, 4, "0.1 0.7\n0 28",
                                 edit(33, 39, "Settings:\nresolution 0.2",
                                      edit(29, 32,
                                           "Start:\n0.2 1 0\nGoal:\n"
                                           "0.5 1 0"))),
                            "round.scn");
  EXPECT_EQ(sc.settings.resolution, 0.2);
  // 28 / 0.1 is not exactly 280 either.
  EXPECT_EQ(error_of(replace(34, "resolution 0.1")), "");
  // Exactly 2^31 cells (65536 x 32768 x 1) is allowed, one orientation more is not.
  const std::string big =
      edit(3, 4, "0 65536\n0 32768", edit(34, 35, "resolution 1\norientations 1"));
  EXPECT_EQ(error_of(big), "");
  EXPECT_NE(error_of(replace(35, "orientations 3", big)).find("case.scn:35: expected at most"),
            std::string::npos);
  // With orientations > 1 the grid is 3-D, so K = 3 is allowed and 4 is not.
  EXPECT_EQ(error_of(replace(36, "neighbourhood 3")), "");
  EXPECT_NE(error_of(replace(36, "neighbourhood 4"))
                .find("case.scn:36: expected 'neighbourhood' "
                      "at most 3 (the grid is 3-D)"),
            std::string::npos);
}

// The example of docs/SCENARIO_FORMAT.md, found from this file's own path, parses.
TEST(scenario, documented_example_parses) {
  const fs::path doc = fs::path(__FILE__).parent_path().parent_path().parent_path().parent_path() /
                       "docs" / "SCENARIO_FORMAT.md";
  std::ifstream in(doc);
  ASSERT_TRUE(in) << doc;
  std::stringstream content;
  content << in.rdbuf();
  const std::string text = content.str();
  const auto section = text.find("## Example");
  ASSERT_NE(section, std::string::npos);
  const auto begin = text.find("```text\n", section);
  ASSERT_NE(begin, std::string::npos);
  const auto end = text.find("```", begin + 8);
  ASSERT_NE(end, std::string::npos);
  const scenario sc = parse(text.substr(begin + 8, end - begin - 8), doc.string());
  EXPECT_EQ(sc.obstacles.size(), 3u);
  EXPECT_EQ(sc.robots.size(), 1u);
  EXPECT_EQ(sc.settings.orientations, 1);
  EXPECT_EQ(sc.starts[0].theta_degrees, 20.0);
}

TEST(scenario, read_reads_a_file_and_names_it) {
  std::random_device entropy;
  const fs::path dir =
      fs::temp_directory_path() / ("wenn_scenario_read_" + std::to_string(entropy()));
  fs::create_directories(dir);
  const fs::path file = dir / "case2.scn";
  {
    std::ofstream out(file, std::ios::binary);
    out << case2;
  }
  const scenario sc = wenn::scenario::read(file);
  EXPECT_EQ(sc.source, file.string());
  EXPECT_EQ(sc.text, case2);
  EXPECT_EQ(sc.obstacles.size(), 3u);

  std::ofstream(dir / "bad.scn") << "Workspace:\n0 28\n";
  try {
    wenn::scenario::read(dir / "bad.scn");
    ADD_FAILURE() << "bad.scn parsed";
  } catch (const wenn::input_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind((dir / "bad.scn").string() + ":2: expected", 0), 0u)
        << e.what();
  }
  for (const fs::path& missing : {dir / "missing.scn", dir}) {
    try {
      wenn::scenario::read(missing);
      ADD_FAILURE() << missing << " was read";
    } catch (const wenn::input_error& e) {
      EXPECT_EQ(std::string(e.what()).rfind(missing.string() + ": cannot open", 0), 0u) << e.what();
    }
  }
  fs::remove_all(dir);
}

TEST(scenario, error_message_reads_as_documented) {
  EXPECT_EQ(error_of(replace(3, "28 0"), "case.scn"),
            "case.scn:3: expected xmin < xmax, got '28 0'");
  EXPECT_EQ(error_of(replace(34, "resolution 0.3"), "case.scn"),
            "case.scn:34: expected (xmax - xmin) / resolution to be a whole number of cells "
            "(>= 1), got (28 - 0) / 0.3 = 93.33333333333334");
  // A newline or control byte in the file or its name cannot split the message.
  EXPECT_EQ(error_of(replace(3, "0\x01 28"), "a\nb.scn"),
            "a\\x0Ab.scn:3: expected the workspace's x range 'xmin xmax' (two numbers), got "
            "'0\\x01 28'");
}

struct bad_case {
  const char* name;
  std::string text;
  int line;
  const char* contains; // a part of the message after "FILE:LINE: "
};

TEST(scenario, malformed_files_fail_at_their_line) {
  // The unedited file must parse, or every case below would pass for the wrong reason.
  ASSERT_EQ(error_of(case2), "");
  const std::vector<bad_case> cases = {
      {"empty file", "", 1, "expected section header 'Workspace:' first, got end of file"},
      {"only comments", "# nothing\n\n# here\n", 3, "got end of file"},
      {"misspelt header", replace(2, "Workspce:"), 2, "got 'Workspce:'"},
      {"lower-case header", replace(2, "workspace:"), 2, "got 'workspace:'"},
      {"Obstacles first", replace(2, "Obstacles:"), 2, "'Workspace:' first"},
      {"one workspace number", replace(3, "0.0"), 3, "x range"},
      {"three workspace numbers", replace(4, "0 28 5"), 4, "y range"},
      {"comma decimal", replace(3, "0,0 28"), 3, "got '0,0 28'"},
      {"hex number", replace(3, "0x1 28"), 3, "got '0x1 28'"},
      {"empty y range", replace(4, "5 5"), 4, "expected ymin < ymax"},
      {"workspace cut short", edit(4, 39, ""), 3, "y range"},
      {"negative count", replace(6, "-1"), 6, "number of obstacles (a whole number >= 0)"},
      {"fractional count", replace(6, "3.0"), 6, "got '3.0'"},
      {"count too large", replace(6, "4"), 22, "type of obstacle 4 of 4"},
      {"count too small", replace(6, "2"), 16, "'Robot:' after 2 obstacles, got 'Polygon 5'"},
      {"unknown type", replace(7, "Square"), 7, "got 'Square'"},
      {"polygon of two", replace(16, "Polygon 2"), 16, "whole number from 3 to"},
      {"polygon without N", replace(16, "Polygon"), 16, "'Polygon N'"},
      {"polygon too large", replace(16, "Polygon 10001"), 16, "from 3 to 10000"},
      {"vertex of three numbers", replace(9, "14 10 3"), 9, "vertex 2 of 4 of obstacle 1"},
      {"vertex not a number", replace(9, "14 abc"), 9, "got '14 abc'"},
      {"infinite vertex", replace(25, "inf -.48"), 25, "vertex 1 of 4 of robot 1"},
      {"vertices cut short", edit(11, 11, ""), 11,
       "vertex 4 of 4 of obstacle 1 of 3 as 'x y', got "
       "'Triangle'"},
      {"rectangle not square", replace(10, "15 16"), 7, "to be a rectangle"},
      {"rectangle with repeat", replace(9, "10 10"), 7, "repeating its neighbour"},
      {"collinear triangle", edit(13, 15, "4 18\n6 18\n8 18"), 12, "simple polygon"},
      {"repeated polygon vertex", replace(18, "18 4"), 16, "being the same point"},
      {"bowtie", edit(16, 21, "Polygon 4\n18 4\n24 10\n24 4\n18 10"), 16,
       "edge 1-2 (lines 17-18) and edge 3-4 (lines 19-20) meeting"},
      {"spike", edit(16, 21, "Polygon 4\n18 4\n24 4\n21 4\n21 10"), 16, "overlapping"},
      {"dangling annotation", replace(6, "3 -"), 6, "got '3 -'"},
      {"no robots", replace(23, "0"), 23, "number of robots (a whole number >= 1)"},
      {"robot missing", replace(23, "2"), 29, "type of robot 2 of 2"},
      {"start outside", replace(30, "30 4.25 20"), 30,
       "start position inside the workspace [0, "
       "28] x [0, 28]"},
      {"start without theta", replace(30, "2.75 4.25"), 30, "'x y theta_degrees'"},
      {"extra start pose", edit(30, 30, "2.75 4.25 20\n3 4 5"), 31, "after 1 start pose"},
      {"start missing", edit(29, 30, ""), 37, "expected section 'Start:' (it is required)"},
      {"goal pose missing", edit(32, 32, ""), 32,
       "goal pose of robot 1 of 1 as 'x y theta_degrees', got 'Settings:'"},
      {"goal outside", replace(32, "23.75 -0.1 20"), 32, "goal position inside"},
      {"second goal section", append("Goal:\n1 1 0\n"), 40,
       "a second 'Goal:' (the first is on "
       "line 31)"},
      {"workspace again", append("Workspace:\n"), 40, "come once, first"},
      {"unknown section", replace(33, "Options:"), 33, "got 'Options:'"},
      {"resolution zero", replace(34, "resolution 0"), 34, "number > 0"},
      {"resolution missing value", replace(34, "resolution"), 34, "'key value'"},
      {"resolution two values", replace(34, "resolution 0.5 0.5"), 34, "'resolution'"},
      {"resolution not tiling", replace(34, "resolution 0.3"), 34, "whole number of cells"},
      {"default resolution not tiling", edit(3, 3, "0.0 28.3", edit(33, 39, "")), 3,
       "(resolution is the default)"},
      {"orientations zero", replace(35, "orientations 0"), 35, "whole number >= 1"},
      {"orientations two", replace(35, "orientations 2"), 35, "at least 3"},
      {"orientations fraction", replace(35, "orientations 1.5"), 35, "got 'orientations 1.5'"},
      {"neighbourhood zero", replace(36, "neighbourhood 0"), 36, "whole number >= 1"},
      {"neighbourhood above 2-D", edit(35, 36, "orientations 1\nneighbourhood 3"), 36,
       "at most 2 (the grid is 2-D with orientations 1), got 'neighbourhood 3'"},
      {"negative layer", replace(37, "protective_layer -1"), 37, "whole number >= 0"},
      {"negative radius", replace(38, "turning_radius -1"), 38, "number > 0"},
      {"unknown kinematics", replace(39, "kinematics diffdrive"), 39, "'holonomic' or 'carlike'"},
      {"car with a fixed orientation", edit(35, 39, "orientations 1\nkinematics carlike"), 35,
       "'orientations' >= 3 with 'kinematics carlike' (a car must turn), got 'orientations 1'"},
      {"car with the default orientations", edit(35, 39, "kinematics carlike"), 35,
       "got the default 'orientations 1'"},
      {"negative shortcut iterations", append("shortcut_iterations -1\n"), 40,
       "'shortcut_iterations' followed by a whole number >= 0"},
      {"zero reverse cost", append("reverse_cost 0\n"), 40,
       "'reverse_cost' followed by a number > 0"},
      {"negative reversal cost", append("reversal_cost -1\n"), 40,
       "'reversal_cost' followed by a number >= 0"},
      {"fractional seed", append("seed 1.5\n"), 40, "'seed' followed by a whole number >= 0"},
      {"capitalised key", replace(34, "Resolution 0.5"), 34, "lowercase letters"},
      {"duplicate key", append("resolution 0.25\n"), 40,
       "a second 'resolution' (the first is "
       "on line 34)"},
      {"too many cells", edit(3, 4, "0 1e6\n0 1e6"), 35,
       "at most 2147483648 cells (x * y * orientations), got 2000000 x 2000000 x 18"},
      {"huge workspace", edit(3, 4, "-1e308 1e308\n0 28"), 3, "with every number within +-1e9"},
      {"overflowing vertex", replace(17, "1e154 1e154"), 17, "within +-1e9, got '1e154 1e154'"},
      {"overflowing theta", edit(30, 30, "2.75 4.25 1e308"), 30, "within +-1e9"},
      {"fixed orientation, other goal theta",
       replace(35, "orientations 1", replace(32, "23.75 25.25 65")), 32,
       "goal theta to equal its start theta with orientations 1 (one fixed orientation), got "
       "start 20 degrees and goal 65 degrees"},
  };
  ASSERT_GE(cases.size(), 25u);
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string message = error_of(c.text, "case.scn");
    const std::string prefix = "case.scn:" + std::to_string(c.line) + ": expected ";
    EXPECT_EQ(message.rfind(prefix, 0), 0u) << message;
    EXPECT_NE(message.find(c.contains), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

} // namespace

// The parser finds meeting edges by a sweep over their bounding boxes (fast enough for
// 10000-vertex combs); on random polygons, mostly self-intersecting, it must name the
// same first pair (in the order of the first edge, then the second) as testing every
// pair does here, with exact signs (random coordinates are never near collinear).
TEST(scenario, meeting_edges_are_the_first_pair_every_pair_testing_finds) {
  struct pt {
    double x, y;
  };
  auto turn = [](pt p, pt q, pt r) {
    const double c = (q.x - p.x) * (r.y - p.y) - (q.y - p.y) * (r.x - p.x);
    return (c > 0) - (c < 0);
  };
  auto within = [](pt p, pt q, pt r) {
    return std::min(p.x, r.x) <= q.x && q.x <= std::max(p.x, r.x) && std::min(p.y, r.y) <= q.y &&
           q.y <= std::max(p.y, r.y);
  };
  auto meet = [&](pt a, pt b, pt c, pt d) {
    const int o1 = turn(a, b, c), o2 = turn(a, b, d), o3 = turn(c, d, a), o4 = turn(c, d, b);
    return (o1 * o2 < 0 && o3 * o4 < 0) || (o1 == 0 && within(a, c, b)) ||
           (o2 == 0 && within(a, d, b)) || (o3 == 0 && within(c, a, d)) ||
           (o4 == 0 && within(c, b, d));
  };
  std::mt19937 rng(14);
  int crossed = 0;
  for (int t = 0; t < 300; ++t) {
    const int n = std::uniform_int_distribution<int>(4, 60)(rng);
    std::uniform_real_distribution<double> coord(16.5, 27.5);
    std::vector<pt> p(static_cast<std::size_t>(n));
    for (auto& v : p) v = {coord(rng), coord(rng)};
    // Long thin shapes as well, where the boxes overlap little.
    if (t % 3 == 0)
      for (auto& v : p) v.y = 16.5 + (v.y - 16.5) * 0.05;
    std::string poly = "Polygon " + std::to_string(n);
    for (const auto& v : p) { // += piece by piece: GCC 12 warns falsely (-Wrestrict) on "\n" + s
      poly += '\n';
      poly += std::to_string(v.x);
      poly += ' ';
      poly += std::to_string(v.y);
    }
    // The text rounds to 6 decimals: test those coordinates.
    for (auto& v : p) {
      v.x = std::stod(std::to_string(v.x));
      v.y = std::stod(std::to_string(v.y));
    }
    auto at = [&](int i) { return p[static_cast<std::size_t>(i % n)]; };
    std::string expected;
    for (int i = 0; i < n && expected.empty(); ++i)
      for (int j = i + 2; j < n && expected.empty(); ++j) {
        if (i == 0 && j == n - 1) continue;
        if (!meet(at(i), at(i + 1), at(j), at(j + 1))) continue;
        auto edge = [&](int k) {
          const int k1 = (k + 1) % n;
          return "edge " + std::to_string(k + 1) + "-" + std::to_string(k1 + 1) + " (lines " +
                 std::to_string(17 + k) + "-" + std::to_string(17 + k1) + ")";
        };
        expected = edge(i) + " and " + edge(j) + " meeting";
      }
    const std::string err = error_of(edit(16, 21, poly));
    SCOPED_TRACE(poly);
    if (expected.empty()) {
      EXPECT_EQ(err.find("meeting"), std::string::npos) << err;
    } else {
      ++crossed;
      EXPECT_NE(err.find(expected), std::string::npos) << "expected " << expected << "\n" << err;
    }
  }
  EXPECT_GT(crossed, 200);
}
