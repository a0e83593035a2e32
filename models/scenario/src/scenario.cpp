// Scenario files (docs/SCENARIO_FORMAT.md).
//
// The text is cut into lines first: comments and the thesis's " - annotation" tails are
// removed and blank lines dropped, each kept line remembering its number. The sections
// are then read by a small recursive descent over those lines, so every error names the
// line it is about (or the last line of the file, for "got end of file") in one place.
#include "wenn/scenario/scenario.hpp"

#include "wenn/engine/errors.hpp"
#include "wenn/engine/messages.hpp"

#include "shapes.hpp"
#include "text.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <optional>
#include <sstream>
#include <system_error>
#include <utility>

namespace wenn::scenario {
using namespace detail;
namespace {

// The C-space grid may hold at most this many cells (x * y * orientations).
constexpr double max_cells = 2147483648.0; // 2^31
// Coordinates, sizes and angles in a scenario file: far inside what double arithmetic
// on them (products of differences) can hold, far beyond any workspace.
constexpr double max_coordinate = 1e9;
// Cap on "Polygon N": the simplicity test is O(N^2), and the thesis's shapes have a few
// vertices, so this only guards against a typo taking minutes.
constexpr long long max_polygon_vertices = 10000;
// Tolerance of the grid tiling test, relative to the number of cells (at least 1).
constexpr double tiling_tolerance = 1e-9;

enum class section { workspace, obstacles, robot, start, goal, settings };

const char* section_name(section s) {
  switch (s) {
  case section::workspace:
    return "Workspace:";
  case section::obstacles:
    return "Obstacles:";
  case section::robot:
    return "Robot:";
  case section::start:
    return "Start:";
  case section::goal:
    return "Goal:";
  case section::settings:
    return "Settings:";
  }
  return "?";
}

// A section header is one word, the name with or without a colon (the thesis prints
// both "Workspace:" and "Workspace").
std::optional<section> header_of(const line& l) {
  if (l.words.size() != 1) return std::nullopt;
  std::string_view w = l.words[0];
  if (w.ends_with(':')) w.remove_suffix(1);
  if (w == "Workspace") return section::workspace;
  if (w == "Obstacles") return section::obstacles;
  if (w == "Robot" || w == "Robots") return section::robot;
  if (w == "Start") return section::start;
  if (w == "Goal") return section::goal;
  if (w == "Settings") return section::settings;
  return std::nullopt;
}

class parser {
public:
  parser(std::string_view text, const std::string& source)
      : source_(wenn::printable(source, std::string_view::npos)) {
    split(text);
  }

  scenario run(std::string_view text, const std::string& source) {
    scenario sc;
    sc.source = source;
    sc.text = std::string(text);
    expect_header(section::workspace, "first");
    read_workspace(sc);
    expect_header(section::obstacles, "after the two Workspace lines");
    read_shapes(sc.obstacles, "obstacle", 0);
    expect_header(section::robot, after_shapes(sc.obstacles.size(), "obstacle"));
    read_shapes(sc.robots, "robot", 1);

    // Start, Goal and Settings follow in any order, each at most once.
    std::array<int, 6> seen{}; // line of each section's header, 0 = not yet
    while (const line* l = peek()) {
      const auto s = header_of(*l);
      if (!s) {
        fail(l->number, cat("expected section header 'Start:', 'Goal:' or 'Settings:' or end "
                            "of file, got ",
                            in_quotes(l->text)));
      }
      if (*s == section::workspace || *s == section::obstacles || *s == section::robot) {
        fail(l->number, cat("expected section header 'Start:', 'Goal:' or 'Settings:' "
                            "(Workspace, Obstacles and Robot come once, first), got ",
                            in_quotes(l->text)));
      }
      int& first = seen[static_cast<std::size_t>(*s)];
      if (first != 0) {
        fail(l->number, cat("expected each section once, got a second ", in_quotes(l->text),
                            " (the first is on line ", std::to_string(first), ")"));
      }
      first = l->number;
      advance();
      if (*s == section::start) read_poses(sc, sc.starts, "start");
      if (*s == section::goal) read_poses(sc, sc.goals, "goal");
      if (*s == section::settings) read_settings(sc.settings);
    }
    for (section s : {section::start, section::goal}) {
      if (seen[static_cast<std::size_t>(s)] == 0) {
        fail(eof_line_,
             cat("expected section '", section_name(s), "' (it is required), got end of file"));
      }
    }
    check_settings(sc);
    return sc;
  }

private:
  std::string source_;
  std::vector<line> lines_;
  std::size_t next_ = 0;
  int eof_line_ = 1; // last line of the file, where "end of file" is reported
  int workspace_y_line_ = 0;

  [[noreturn]] void fail(int line_number, const std::string& what) const {
    throw input_error(cat(source_, ":", std::to_string(line_number), ": ", what));
  }

  void split(std::string_view text) {
    if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3); // a UTF-8 byte order mark
    int number = 0;
    std::size_t pos = 0;
    while (pos < text.size()) {
      if (number == INT_MAX) fail(number, "expected at most 2147483647 lines, got more");
      ++number;
      const std::size_t end = std::min(text.find('\n', pos), text.size());
      std::string_view content = text.substr(pos, end - pos);
      pos = end + 1;
      content = content.substr(0, content.find('#'));
      while (!content.empty() && is_space(content.front())) content.remove_prefix(1);
      while (!content.empty() && is_space(content.back())) content.remove_suffix(1);
      if (content.empty()) continue;
      line l{number, content, {}};
      std::size_t i = 0;
      while (i < content.size()) {
        while (i < content.size() && is_space(content[i])) ++i;
        const std::size_t start = i;
        while (i < content.size() && !is_space(content[i])) ++i;
        if (i > start) l.words.push_back(content.substr(start, i - start));
      }
      drop_annotation(l.words);
      lines_.push_back(std::move(l));
    }
    eof_line_ = std::max(number, 1);
  }

  const line* peek() const { return next_ < lines_.size() ? &lines_[next_] : nullptr; }
  void advance() { ++next_; }

  static std::string got(const line* l) {
    return l ? cat("got ", in_quotes(l->text)) : std::string("got end of file");
  }
  int where(const line* l) const { return l ? l->number : eof_line_; }

  // The next line, which must be data: a section header or the end of the file here
  // means the section is short, reported as "expected WHAT, got ...".
  const line& data_line(const std::string& what) {
    const line* l = peek();
    if (!l || header_of(*l)) fail(where(l), cat("expected ", what, ", ", got(l)));
    advance();
    return *l;
  }

  void expect_header(section s, const std::string& when) {
    const line* l = peek();
    if (!l || header_of(*l) != s) {
      fail(where(l), cat("expected section header '", section_name(s), "' ", when, ", ", got(l)));
    }
    advance();
  }

  static std::string after_shapes(std::size_t count, const std::string& kind) {
    return cat("after ", std::to_string(count), " ", kind, count == 1 ? "" : "s");
  }

  // Exactly count numbers on line l, each within +-max_coordinate, or "expected WHAT,
  // got ...". The range keeps the geometry's products (cross products of coordinate
  // differences, squared lengths) far from overflow.
  template <std::size_t count>
  std::array<double, count> numbers(const line& l, const std::string& what) const {
    std::array<double, count> out{};
    if (l.words.size() != count) fail(l.number, cat("expected ", what, ", ", got(&l)));
    for (std::size_t i = 0; i < count; ++i) {
      const auto v = parse_number(l.words[i]);
      if (!v) fail(l.number, cat("expected ", what, ", ", got(&l)));
      if (!(std::abs(*v) <= max_coordinate)) {
        fail(l.number, cat("expected ", what, " with every number within +-1e9, ", got(&l)));
      }
      out[i] = *v;
    }
    return out;
  }

  void read_workspace(scenario& sc) {
    const std::string x_what = "the workspace's x range 'xmin xmax' (two numbers)";
    const line& lx = data_line(x_what);
    const auto x = numbers<2>(lx, x_what);
    if (!(x[0] < x[1])) fail(lx.number, cat("expected xmin < xmax, ", got(&lx)));
    const std::string y_what = "the workspace's y range 'ymin ymax' (two numbers)";
    const line& ly = data_line(y_what);
    const auto y = numbers<2>(ly, y_what);
    if (!(y[0] < y[1])) fail(ly.number, cat("expected ymin < ymax, ", got(&ly)));
    sc.xmin = x[0];
    sc.xmax = x[1];
    sc.ymin = y[0];
    sc.ymax = y[1];
    workspace_y_line_ = ly.number;
  }

  void read_shapes(std::vector<shape_spec>& shapes, const std::string& kind, int minimum) {
    const std::string count_what =
        cat("the number of ", kind, "s (a whole number >= ", std::to_string(minimum), ")");
    const line& lc = data_line(count_what);
    const auto count = lc.words.size() == 1 ? parse_whole(lc.words[0]) : std::nullopt;
    if (!count || *count < minimum || *count > INT_MAX) {
      fail(lc.number, cat("expected ", count_what, ", ", got(&lc)));
    }
    // No reserve(count): memory follows the shapes really there, not what the count claims.
    for (long long i = 0; i < *count; ++i) {
      shapes.push_back(
          read_shape(cat(kind, " ", std::to_string(i + 1), " of ", std::to_string(*count))));
    }
  }

  shape_spec read_shape(const std::string& name) {
    const std::string type_what =
        cat("the type of ", name, " ('Triangle', 'Rectangle' or 'Polygon N')");
    const line& lt = data_line(type_what);
    shape_spec shape;
    shape.line = lt.number;
    long long n = 0;
    const auto& w = lt.words;
    if (w.size() == 1 && w[0] == "Triangle") {
      n = 3;
    } else if (w.size() == 1 && w[0] == "Rectangle") {
      n = 4;
    } else if (!w.empty() && w[0] == "Polygon") {
      const auto v = w.size() == 2 ? parse_whole(w[1]) : std::nullopt;
      if (!v || *v < 3 || *v > max_polygon_vertices) {
        fail(lt.number, cat("expected 'Polygon N' with N a whole number from 3 to ",
                            std::to_string(max_polygon_vertices), ", ", got(&lt)));
      }
      n = *v;
    } else {
      fail(lt.number, cat("expected ", type_what, ", ", got(&lt)));
    }
    shape.type = std::string(w[0]);

    std::vector<vertex_at> vs;
    for (long long i = 0; i < n; ++i) {
      const std::string what = cat("vertex ", std::to_string(i + 1), " of ", std::to_string(n),
                                   " of ", name, " as 'x y'");
      const line& lv = data_line(what);
      const auto xy = numbers<2>(lv, what);
      vs.push_back({{xy[0], xy[1]}, lv.number});
      shape.vertices.push_back({xy[0], xy[1]});
    }

    // Shape errors name the type line: it is where the shape starts.
    if (shape.type == "Rectangle") {
      if (const std::string problem = rectangle_problem(vs); !problem.empty()) {
        fail(lt.number,
             cat("expected ", name, " to be a rectangle (four right angles), got ", problem));
      }
    }
    if (const std::string problem = simplicity_problem(vs); !problem.empty()) {
      fail(lt.number, cat("expected ", name,
                          " to be a simple polygon (edges meeting only at their shared vertices, "
                          "non-zero area), got ",
                          problem));
    }
    return shape;
  }

  // One pose per robot, in robot order, inside the workspace (boundary included).
  void read_poses(const scenario& sc, std::vector<pose>& poses, const std::string& kind) {
    const std::size_t n = sc.robots.size();
    for (std::size_t i = 0; i < n; ++i) {
      const std::string what = cat("the ", kind, " pose of robot ", std::to_string(i + 1), " of ",
                                   std::to_string(n), " as 'x y theta_degrees'");
      const line& l = data_line(what);
      const auto p = numbers<3>(l, what);
      if (p[0] < sc.xmin || p[0] > sc.xmax || p[1] < sc.ymin || p[1] > sc.ymax) {
        fail(l.number, cat("expected a ", kind, " position inside the workspace [",
                           number_text(sc.xmin), ", ", number_text(sc.xmax), "] x [",
                           number_text(sc.ymin), ", ", number_text(sc.ymax), "], ", got(&l)));
      }
      poses.push_back({p[0], p[1], p[2], l.number});
    }
    if (const line* l = peek(); l && !header_of(*l)) {
      fail(l->number, cat("expected a section header or end of file after ", std::to_string(n), " ",
                          kind, n == 1 ? " pose" : " poses", " (one per robot), ", got(l)));
    }
  }

  static bool is_key(std::string_view key) {
    if (key.empty() || key[0] < 'a' || key[0] > 'z') return false;
    return std::all_of(key.begin(), key.end(), [](char c) {
      return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
    });
  }

  void read_settings(settings& st) {
    while (const line* l = peek()) {
      if (header_of(*l)) return;
      advance();
      if (l->words.size() < 2 || !is_key(l->words[0])) {
        fail(l->number, cat("expected a setting 'key value' (key of lowercase letters, digits "
                            "and '_'), ",
                            got(l)));
      }
      const std::string key(l->words[0]);
      if (const auto it = st.lines.find(key); it != st.lines.end()) {
        fail(l->number, cat("expected each setting once, got a second ", in_quotes(key),
                            " (the first is on line ", std::to_string(it->second), ")"));
      }
      st.lines[key] = l->number;
      read_setting(st, key, *l);
    }
  }

  void read_setting(settings& st, const std::string& key, const line& l) const {
    const bool one_value = l.words.size() == 2;
    const std::string_view value = l.words[1];
    auto positive = [&](double& out, const char* meaning) {
      const auto v = one_value ? parse_number(value) : std::nullopt;
      if (!v || !(*v > 0)) {
        fail(l.number,
             cat("expected '", key, "' followed by a number > 0 (", meaning, "), ", got(&l)));
      }
      out = *v;
    };
    auto whole = [&](int& out, int minimum) {
      const auto v = one_value ? parse_whole(value) : std::nullopt;
      if (!v || *v < minimum || *v > INT_MAX) {
        fail(l.number, cat("expected '", key, "' followed by a whole number >= ",
                           std::to_string(minimum), ", ", got(&l)));
      }
      out = static_cast<int>(*v);
    };
    // One of two words: `first` and `second` say what each means, in the message.
    auto either = [&](std::string& out, std::string_view a, const char* first, std::string_view b,
                      const char* second) {
      if (!one_value || (value != a && value != b)) {
        fail(l.number, cat("expected '", key, "' followed by '", a, "' (", first, ") or '", b,
                           "' (", second, "), ", got(&l)));
      }
      out = std::string(value);
    };
    if (key == "resolution") {
      positive(st.resolution, "world units per cell");
    } else if (key == "turning_radius") {
      positive(st.turning_radius, "world units");
    } else if (key == "orientations") {
      whole(st.orientations, 1);
      // The theta axis wraps, and a wrapping axis needs three cells for its -1 and +1
      // neighbours to differ (engine shape.hpp): refusing 2 here names the line.
      if (st.orientations == 2) {
        fail(l.number,
             cat("expected 'orientations' 1 (fixed) or at least 3 (theta wraps), ", got(&l)));
      }
    } else if (key == "neighbourhood") {
      whole(st.neighbourhood, 1);
    } else if (key == "protective_layer") {
      whole(st.protective_layer, 0);
    } else if (key == "shortcut_iterations") {
      whole(st.shortcut_iterations, 0);
    } else if (key == "reverse_cost") {
      positive(st.reverse_cost, "the cost of a unit of arc length driven in reverse");
    } else if (key == "reversal_cost") {
      const auto v = one_value ? parse_number(value) : std::nullopt;
      if (!v || !(*v >= 0) || *v > 1e9) {
        fail(l.number, cat("expected 'reversal_cost' followed by a number >= 0 (the cost of a "
                           "change of direction, in world units), ",
                           got(&l)));
      }
      st.reversal_cost = *v;
    } else if (key == "seed") {
      int seed = 0;
      whole(seed, 0);
      st.seed = seed;
    } else if (key == "coordination_spacing") {
      positive(st.coordination_spacing, "world units of travel between samples");
    } else if (key == "coordination_axes") {
      either(st.coordination_axes, "conflicts", "fine cells only where robots can meet", "fine",
             "one cell a sample");
    } else if (key == "coordination_back_up") {
      either(st.coordination_back_up, "on",
             "a robot may move back along its path out of another's way", "off", "it may not");
    } else if (key == "coordination_cells") {
      positive(st.coordination_cells, "the most cells of one coordination space");
      if (st.coordination_cells < 1 || st.coordination_cells > 1e15)
        fail(l.number,
             cat("expected 'coordination_cells' followed by a number from 1 to 1e15, ", got(&l)));
    } else if (key == "coordination_moves") {
      either(st.coordination_moves, "together", "any robots advance in one step", "single",
             "one robot a step");
    } else if (key == "coordination") {
      if (!one_value || (value != "circles" && value != "polygons" && value != "off")) {
        fail(l.number,
             cat("expected 'coordination' followed by 'circles', 'polygons' or 'off', ", got(&l)));
      }
      st.coordination = std::string(value);
    } else if (key == "kinematics") {
      if (!one_value || (value != "holonomic" && value != "carlike")) {
        fail(l.number,
             cat("expected 'kinematics' followed by 'holonomic' or 'carlike', ", got(&l)));
      }
      st.kinematics = std::string(value);
    } else {
      // A misspelt key would otherwise leave its setting at the default, silently.
      std::string known;
      for (const char* k : known_keys) known += cat(known.empty() ? "" : ", ", k);
      const std::string near = nearest_key(key);
      fail(l.number, cat("expected a known setting (", known, "), got ", in_quotes(key),
                         near.empty() ? "" : cat(" (did you mean ", in_quotes(near), "?)")));
    }
  }

  static constexpr const char* known_keys[] = {
      "resolution",         "orientations",         "neighbourhood",       "protective_layer",
      "turning_radius",     "kinematics",           "shortcut_iterations", "seed",
      "coordination",       "coordination_spacing", "reverse_cost",        "reversal_cost",
      "coordination_moves", "coordination_axes",    "coordination_cells"};

  // The known key within an edit distance of 2 (or a third of the key's length, if
  // larger) of `key`, the closest first; empty when none is that close.
  static std::string nearest_key(const std::string& key) {
    std::string best;
    std::size_t best_d = std::max<std::size_t>(2, key.size() / 3) + 1;
    for (const char* k : known_keys) {
      const std::string_view b(k);
      std::vector<std::size_t> row(b.size() + 1);
      for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
      for (std::size_t i = 1; i <= key.size(); ++i) {
        std::size_t diag = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
          const std::size_t up = row[j];
          row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (key[i - 1] != b[j - 1])});
          diag = up;
        }
      }
      if (row[b.size()] < best_d) best_d = row[b.size()], best = k;
    }
    return best;
  }

  static int setting_line(const settings& st, const std::string& key) {
    const auto it = st.lines.find(key);
    return it != st.lines.end() ? it->second : 0;
  }

  // Checks that need several settings (or a setting and the workspace) together: the
  // cells tile the workspace exactly, the C-space stays within max_cells, and K is at
  // most the grid's dimension (engine neighbourhood.hpp).
  void check_settings(const scenario& sc) const {
    const settings& st = sc.settings;
    const int res_line = setting_line(st, "resolution");
    double cells[2] = {0, 0};
    for (int axis = 0; axis < 2; ++axis) {
      const double lo = axis == 0 ? sc.xmin : sc.ymin, hi = axis == 0 ? sc.xmax : sc.ymax;
      const double q = (hi - lo) / st.resolution;
      const double n = std::round(q);
      // Relative to the cell count, since the quotient's rounding error grows with it.
      if (!std::isfinite(q) || n < 1 || std::abs(q - n) > tiling_tolerance * std::max(1.0, n)) {
        // Without a resolution line, the workspace line at fault is the one to fix.
        const int at = res_line != 0 ? res_line : workspace_y_line_ - (axis == 0 ? 1 : 0);
        fail(at, cat(axis == 0 ? "expected (xmax - xmin)" : "expected (ymax - ymin)",
                     " / resolution to be a whole number of cells (>= 1), got (", number_text(hi),
                     " - ", number_text(lo), ") / ", number_text(st.resolution), " = ",
                     number_text(q), res_line != 0 ? "" : " (resolution is the default)"));
      }
      cells[axis] = n;
    }
    if (cells[0] * cells[1] * st.orientations > max_cells) {
      // Reported where the last of the numbers that made the grid this large was read.
      const int at = std::max({workspace_y_line_, res_line, setting_line(st, "orientations")});
      fail(at, cat("expected at most 2147483648 cells (x * y * orientations), got ",
                   whole_text(cells[0]), " x ", whole_text(cells[1]), " x ",
                   std::to_string(st.orientations)));
    }
    // A car must turn (section 4.6.2): its curves are certified over theta cells.
    if (st.kinematics == "carlike" && st.orientations == 1) {
      const int at = setting_line(st, "orientations");
      fail(at != 0 ? at : setting_line(st, "kinematics"),
           cat("expected 'orientations' >= 3 with 'kinematics carlike' (a car must turn), got ",
               at != 0 ? "'orientations 1'" : "the default 'orientations 1'"));
    }
    // One fixed orientation is the start's (case 2): a goal at another would be planned
    // at the start's theta without a word.
    if (st.orientations == 1) {
      for (std::size_t r = 0; r < sc.starts.size() && r < sc.goals.size(); ++r) {
        const double turn =
            std::remainder(sc.goals[r].theta_degrees - sc.starts[r].theta_degrees, 360.0);
        if (std::abs(turn) > 1e-9) {
          fail(sc.goals[r].line,
               cat("expected robot ", std::to_string(r + 1),
                   "'s goal theta to equal its start theta with orientations 1 (one fixed "
                   "orientation), got start ",
                   number_text(sc.starts[r].theta_degrees), " degrees and goal ",
                   number_text(sc.goals[r].theta_degrees), " degrees"));
        }
      }
    }
    const int rank = st.orientations == 1 ? 2 : 3;
    if (st.neighbourhood > rank) {
      fail(setting_line(st, "neighbourhood"),
           cat("expected 'neighbourhood' at most ", std::to_string(rank), " (the grid is ",
               std::to_string(rank), "-D", rank == 2 ? " with orientations 1" : "",
               "), got 'neighbourhood ", std::to_string(st.neighbourhood), "'"));
    }
  }
};

} // namespace

scenario parse(std::string_view text, const std::string& source) {
  return parser(text, source).run(text, source);
}

scenario read(const std::filesystem::path& path) {
  const std::string name = path.string();
  auto fail = [&](const char* what) {
    throw input_error(cat(wenn::printable(name, std::string_view::npos), ": ", what));
  };
  // A directory opens as a stream on Linux and then reads as empty; reject it up front.
  std::error_code ignored;
  if (std::filesystem::is_directory(path, ignored)) fail("cannot open (it is a directory)");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("cannot open");
  std::ostringstream content;
  content << in.rdbuf();
  if (in.bad()) fail("cannot read");
  return parse(content.str(), name);
}

} // namespace wenn::scenario
