// Reading occupancy grids from PGM (P2, P5) and Moving AI .map files.
//
// The whole file is read into memory, then parsed from a string_view with an explicit
// cursor, which keeps line counting for error messages in one place. Cells are appended
// as they are read (file order: row-major, top row first) and transposed into our [x][y]
// layout at the end. So memory follows what the file really contains: a header that
// claims a huge size cannot make us allocate more than the data that is actually there.
#include "wenn/maps/map_io.hpp"

#include "wenn/engine/errors.hpp"
#include "wenn/engine/messages.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>

namespace wenn::maps {
namespace {

// Largest grid we accept; keeps width * height far from overflow and allocation absurdity.
constexpr std::uint64_t max_cells = std::uint64_t{1} << 32;

// Messages quote at most 40 characters of the file.
std::string printable(std::string_view text) {
  return wenn::printable(text, 40);
}
std::string quoted(std::string_view text) {
  return wenn::quoted(text, 40);
}

// Builds the one-line "FILE:LINE: expected ..., got ..." errors for one file.
class reporter {
public:
  explicit reporter(const std::filesystem::path& path)
      : name_(wenn::printable(path.string(), std::string_view::npos)) {}

  [[noreturn]] void fail(const std::string& what) const { throw input_error(name_ + ": " + what); }
  [[noreturn]] void fail(std::int64_t line, const std::string& what) const {
    throw input_error(name_ + ":" + std::to_string(line) + ": " + what);
  }
  [[noreturn]] void fail(std::int64_t line, std::int64_t column, const std::string& what) const {
    throw input_error(name_ + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " +
                      what);
  }

private:
  std::string name_;
};

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

bool is_blank(std::string_view text) {
  for (char c : text) {
    if (!is_space(c)) return false;
  }
  return true;
}

// Parses a decimal number made of digits only (no sign). Values past max_cells saturate
// rather than overflow; every caller rejects numbers that large anyway.
std::optional<std::uint64_t> parse_number(std::string_view text) {
  if (text.empty()) return std::nullopt;
  std::uint64_t value = 0;
  for (char c : text) {
    if (c < '0' || c > '9') return std::nullopt;
    value =
        std::min<std::uint64_t>(value * 10 + static_cast<std::uint64_t>(c - '0'), max_cells + 1);
  }
  return value;
}

// Rejects grids over max_cells, testing with a division so the check itself cannot overflow.
void check_size(const reporter& report, std::int64_t line, std::string_view width_text,
                std::string_view height_text, std::uint64_t width, std::uint64_t height) {
  if (width > max_cells / height) {
    report.fail(line, "expected width * height <= " + std::to_string(max_cells) +
                          " cells, got width " + printable(width_text) + " and height " +
                          printable(height_text));
  }
}

// Turns values in file order (row-major) into blocked flags, f(value), in the grid's
// [x][y] order, in 64 x 64 tiles: both sides of a tile stay in cache, where a plain loop
// misses on every write of a large map (8 % of a whole `wenn simulate` of 4096 x 4096,
// bench/README.md).
template <class T, class F>
occupancy_grid from_rows(std::uint64_t width, std::uint64_t height, const T* in, F f) {
  constexpr std::uint64_t tile = 64;
  occupancy_grid grid;
  grid.width = static_cast<std::int64_t>(width);
  grid.height = static_cast<std::int64_t>(height);
  grid.cells.resize(width * height);
  std::uint8_t* out = grid.cells.data();
  for (std::uint64_t x0 = 0; x0 < width; x0 += tile) {
    const std::uint64_t x1 = std::min(width, x0 + tile);
    for (std::uint64_t y0 = 0; y0 < height; y0 += tile) {
      const std::uint64_t y1 = std::min(height, y0 + tile);
      for (std::uint64_t x = x0; x < x1; ++x)
        for (std::uint64_t y = y0; y < y1; ++y) out[x * height + y] = f(in[y * width + x]);
    }
  }
  return grid;
}

occupancy_grid from_rows(std::uint64_t width, std::uint64_t height,
                         const std::vector<std::uint8_t>& rows) {
  return from_rows(width, height, rows.data(), [](std::uint8_t b) { return b; });
}

std::string read_all(const std::filesystem::path& path, const reporter& report) {
  // A directory opens as a stream on Linux and then reads as empty; reject it up front.
  std::error_code ignored;
  if (std::filesystem::is_directory(path, ignored)) report.fail("cannot open (it is a directory)");
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) report.fail("cannot open");
  // A regular file is read in one go into a string of its size: streaming it into a
  // string stream copies a large map three times over.
  const std::streamoff size = in.tellg();
  if (size > 0 && in.seekg(0)) {
    std::string content(static_cast<std::size_t>(size), '\0');
    in.read(content.data(), size);
    if (in.gcount() != size) report.fail("cannot read");
    return content;
  }
  in.clear();
  in.seekg(0);
  std::ostringstream content; // no size known (a pipe, say): as it comes
  content << in.rdbuf();
  if (in.bad()) report.fail("cannot read");
  return std::move(content).str();
}

// ---- PGM ----------------------------------------------------------------------------

// A position in the PGM text that counts lines as it goes.
struct pgm_cursor {
  std::string_view data;
  std::size_t pos = 0;
  std::int64_t line = 1;
  // Line of the last token read; errors use it so that one at end of file names the
  // last line with content rather than the empty one after the final newline.
  std::int64_t token_line = 1;

  bool at_end() const { return pos >= data.size(); }

  // Comments ('#' to end of line) are only allowed in the header, hence the flag.
  void skip_blanks(bool comments) {
    while (!at_end()) {
      const char c = data[pos];
      if (c == '\n') {
        ++line;
        ++pos;
      } else if (is_space(c)) {
        ++pos;
      } else if (comments && c == '#') {
        while (!at_end() && data[pos] != '\n') ++pos;
      } else {
        break;
      }
    }
  }

  // The next whitespace-separated token, empty at end of file. In the header a '#' also
  // ends a token ("255#note" is maxval 255), as in netpbm.
  std::string_view token(bool comments) {
    skip_blanks(comments);
    const std::size_t start = pos;
    while (!at_end() && !is_space(data[pos]) && !(comments && data[pos] == '#')) ++pos;
    if (pos > start) token_line = line;
    return data.substr(start, pos - start);
  }
};

bool is_pgm(std::string_view data) {
  if (!data.starts_with("P2") && !data.starts_with("P5")) return false;
  return data.size() == 2 || is_space(data[2]) || data[2] == '#';
}

// A PGM's header: magic, width, height and maxval, checked; for P5 the cursor is left at
// the first pixel byte.
struct pgm_header {
  bool binary = false;
  std::uint64_t width = 0, height = 0, maxval = 0;
};

pgm_header read_pgm_header(pgm_cursor& in, const reporter& report) {
  pgm_header h;
  h.binary = in.token(true) == "P5"; // the magic, already checked by is_pgm

  struct header_number {
    std::uint64_t value;
    std::string_view text;
  };
  auto number = [&](const std::string& expected, std::uint64_t low, std::uint64_t high) {
    const std::string_view text = in.token(true);
    const auto value = parse_number(text);
    if (!value || *value < low || *value > high) {
      report.fail(in.token_line, "expected " + expected + ", got " +
                                     (text.empty() ? std::string("end of file") : quoted(text)));
    }
    return header_number{*value, text};
  };
  const header_number width = number("width W >= 1", 1, max_cells + 1);
  const header_number height = number("height H >= 1", 1, max_cells + 1);
  check_size(report, in.token_line, width.text, height.text, width.value, height.value);
  h.width = width.value;
  h.height = height.value;
  h.maxval = number("maxval 1..65535", 1, 65535).value;
  if (h.binary) {
    // Exactly one whitespace byte ends the header. A comment right after maxval ends with
    // its newline, which then serves as that byte (netpbm reads it the same way).
    if (!in.at_end() && in.data[in.pos] == '#') {
      while (!in.at_end() && in.data[in.pos] != '\n') ++in.pos;
    }
    if (!in.at_end()) ++in.pos;
  }
  return h;
}

// Darker than half is blocked; exactly half counts as free.
constexpr std::uint8_t pgm_blocked(std::uint64_t value, std::uint64_t maxval) {
  return value * 2 < maxval;
}

[[noreturn]] void pgm_bad_pixel(const reporter& report, const pgm_header& h, std::uint64_t i,
                                std::uint64_t value) {
  report.fail("P5 pixel data: expected values 0.." + std::to_string(h.maxval) + ", got " +
              std::to_string(value) + " at x " + std::to_string(i % h.width) + ", y " +
              std::to_string(i / h.width));
}

occupancy_grid read_pgm(std::string_view data, const reporter& report) {
  pgm_cursor in{data};
  const pgm_header h = read_pgm_header(in, report);
  const bool binary = h.binary;
  const std::uint64_t maxval = h.maxval;

  const std::uint64_t count = h.width * h.height;
  const std::string range = "0.." + std::to_string(maxval);
  auto blocked = [maxval](std::uint64_t value) -> std::uint8_t {
    return pgm_blocked(value, maxval);
  };
  std::vector<std::uint8_t> rows;

  if (binary) {

    const std::uint64_t bytes_per_pixel = maxval < 256 ? 1 : 2;
    const std::string_view raster = data.substr(std::min(in.pos, data.size()));
    if (raster.size() != count * bytes_per_pixel) {
      report.fail("P5 pixel data: expected " + std::to_string(count * bytes_per_pixel) +
                  " bytes, got " + std::to_string(raster.size()));
    }
    auto fail_at = [&](std::uint64_t i, std::uint64_t value) {
      pgm_bad_pixel(report, h, i, value);
    };
    if (bytes_per_pixel == 1) {
      // 8-bit pixels straight from the file's bytes into the grid: no row-major copy of
      // the map between them (16 MB at 4096 x 4096, and a pass over it).
      const auto* px = reinterpret_cast<const unsigned char*>(raster.data());
      if (maxval < 255)
        for (std::uint64_t i = 0; i < count; ++i)
          if (px[i] > maxval) fail_at(i, px[i]);
      return from_rows(h.width, h.height, px, [&](unsigned char v) { return blocked(v); });
    }
    // 16-bit pixels, big-endian.
    rows.resize(count);
    for (std::uint64_t i = 0; i < count; ++i) {
      auto byte = [&](std::uint64_t k) { return static_cast<unsigned char>(raster[k]); };
      const std::uint64_t value = (std::uint64_t{byte(2 * i)} << 8) | byte(2 * i + 1);
      if (value > maxval) fail_at(i, value);
      rows[i] = blocked(value);
    }
  } else {
    // Every pass either consumes a token or fails, so a bogus count cannot make this spin.
    for (std::uint64_t i = 0; i < count; ++i) {
      const std::string_view text = in.token(false);
      if (text.empty()) {
        report.fail(in.token_line, "expected " + std::to_string(count) + " pixel values, got " +
                                       std::to_string(i));
      }
      const auto value = parse_number(text);
      if (!value || *value > maxval) {
        report.fail(in.token_line, "expected a pixel value " + range + ", got " + quoted(text));
      }
      rows.push_back(blocked(*value));
    }
    const std::string_view extra = in.token(false);
    if (!extra.empty()) {
      report.fail(in.token_line, "expected end of file after " + std::to_string(count) +
                                     " pixel values, got " + quoted(extra));
    }
  }
  return from_rows(h.width, h.height, rows);
}

// ---- Moving AI ----------------------------------------------------------------------

// Hands out lines with their 1-based numbers. A trailing '\r' is dropped so that CRLF
// files read like LF ones.
struct line_reader {
  std::string_view data;
  std::size_t pos = 0;
  std::int64_t number = 0;

  std::optional<std::string_view> next() {
    if (pos >= data.size()) return std::nullopt;
    std::size_t end = data.find('\n', pos);
    if (end == std::string_view::npos) end = data.size();
    std::string_view line = data.substr(pos, end - pos);
    pos = end + 1;
    ++number;
    if (line.ends_with('\r')) line.remove_suffix(1);
    return line;
  }
};

std::vector<std::string_view> split_words(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_space(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !is_space(line[i])) ++i;
    if (i > start) words.push_back(line.substr(start, i - start));
  }
  return words;
}

occupancy_grid read_moving_ai(std::string_view data, const reporter& report) {
  line_reader lines{data};

  // The next header line split into words; end of file is an error naming `expected`.
  std::string_view line;
  auto header_words = [&](const std::string& expected) {
    const auto next = lines.next();
    if (!next) report.fail(lines.number + 1, "expected " + expected + ", got end of file");
    line = *next;
    return split_words(line);
  };
  // A "key N" line with N >= 1; returns N and its text (quoted in the size error).
  auto count_line = [&](const std::string& key, const std::string& var) {
    const std::string expected = "'" + key + " " + var + "' with " + var + " >= 1";
    const auto words = header_words(expected);
    std::optional<std::uint64_t> value;
    if (words.size() == 2 && words[0] == key) value = parse_number(words[1]);
    if (!value || *value < 1)
      report.fail(lines.number, "expected " + expected + ", got " + quoted(line));
    return std::pair{*value, words[1]};
  };

  // Any type word is accepted ("octile" in practice); we only read the grid.
  const auto type = header_words("'type T'");
  if (type.size() != 2 || type[0] != "type") {
    report.fail(lines.number, "expected 'type T', got " + quoted(line));
  }
  const auto [height, height_text] = count_line("height", "H");
  const auto [width, width_text] = count_line("width", "W");
  check_size(report, lines.number, width_text, height_text, width, height);
  const auto map = header_words("'map'");
  if (map.size() != 1 || map[0] != "map")
    report.fail(lines.number, "expected 'map', got " + quoted(line));

  // Every pass consumes a line or fails, so a bogus height cannot make this spin.
  std::vector<std::uint8_t> rows;
  for (std::uint64_t y = 0; y < height; ++y) {
    const auto row = lines.next();
    if (!row) {
      report.fail(lines.number + 1, "expected map row " + std::to_string(y + 1) + " of " +
                                        std::to_string(height) + ", got end of file");
    }
    if (row->size() != width) {
      report.fail(lines.number, "expected a map row of " + std::to_string(width) +
                                    " characters, got " + std::to_string(row->size()));
    }
    for (std::size_t x = 0; x < row->size(); ++x) {
      switch ((*row)[x]) {
      case '.':
      case 'G':
        rows.push_back(0);
        break;
      case '@':
      case 'O':
      case 'T':
      case 'W':
      case 'S':
        rows.push_back(1);
        break;
      default:
        report.fail(lines.number, static_cast<std::int64_t>(x) + 1,
                    "expected a map character ('.', 'G', '@', 'O', 'T', 'W' or 'S'), got " +
                        quoted(row->substr(x, 1)));
      }
    }
  }
  // Blank lines at the end are harmless; anything else means the header's size is wrong.
  while (const auto extra = lines.next()) {
    if (!is_blank(*extra)) {
      report.fail(lines.number, "expected end of file after " + std::to_string(height) +
                                    " map rows, got " + quoted(*extra));
    }
  }
  return from_rows(width, height, rows);
}

} // namespace

occupancy_grid read_map(const std::filesystem::path& path) {
  const reporter report(path);
  const std::string content = read_all(path, report);
  const std::string_view data = content;

  if (is_pgm(data)) return read_pgm(data, report);
  if (data.starts_with("type")) return read_moving_ai(data, report);

  const std::string expected =
      "expected a PGM ('P2' or 'P5') or a Moving AI map (first line 'type ...')";
  if (data.empty()) report.fail(expected + ", got an empty file");
  report.fail(1, expected + ", got " + quoted(data.substr(0, data.find('\n'))));
}

namespace {

// The strip of a map already read whole.
map_strip strip_of(const occupancy_grid& g,
                   const std::vector<std::pair<std::int64_t, std::int64_t>>& probes,
                   const column_choice& choose) {
  map_strip m;
  m.width = g.width;
  m.height = g.height;
  m.free_per_column.assign(static_cast<std::size_t>(g.width), 0);
  for (std::int64_t x = 0; x < g.width; ++x)
    for (std::int64_t y = 0; y < g.height; ++y)
      m.free_per_column[static_cast<std::size_t>(x)] += g.blocked(x, y) ? 0 : 1;
  for (const auto& [x, y] : probes)
    m.probes.push_back(x < 0 || y < 0 || x >= g.width || y >= g.height ? 2 : g.blocked(x, y));
  const auto [x0, x1] = choose(m.free_per_column);
  m.first_column = x0;
  m.columns = x1 - x0;
  m.cells.assign(g.cells.begin() + x0 * g.height, g.cells.begin() + x1 * g.height);
  return m;
}

} // namespace

map_strip read_map_strip(const std::filesystem::path& path,
                         const std::vector<std::pair<std::int64_t, std::int64_t>>& probes,
                         const column_choice& choose) {
  const reporter report(path);
  std::error_code ec;
  const bool regular = std::filesystem::is_regular_file(path, ec);
  std::ifstream in(path, std::ios::binary);
  // The header from the file's first bytes: an 8-bit P5 map is then streamed; anything
  // else (text, 16-bit pixels, a header longer than this) is read whole.
  constexpr std::size_t head_bytes = 1 << 16;
  std::string head(head_bytes, '\0');
  if (regular && in) {
    in.read(head.data(), static_cast<std::streamsize>(head.size()));
    head.resize(static_cast<std::size_t>(in.gcount()));
  } else {
    head.clear();
  }
  const auto file_size = regular ? std::filesystem::file_size(path, ec) : 0;
  pgm_cursor cur{head};
  bool streamed = regular && is_pgm(head) && head.starts_with("P5");
  pgm_header h;
  if (streamed) {
    h = read_pgm_header(cur, report);
    streamed = h.maxval < 256 && cur.pos < head.size();
  }
  if (!streamed) return strip_of(read_map(path), probes, choose);

  const std::uint64_t count = h.width * h.height;
  const std::uint64_t raster = file_size - cur.pos;
  if (raster != count)
    report.fail("P5 pixel data: expected " + std::to_string(count) + " bytes, got " +
                std::to_string(raster));
  map_strip m;
  m.width = static_cast<std::int64_t>(h.width);
  m.height = static_cast<std::int64_t>(h.height);
  m.free_per_column.assign(h.width, 0);
  m.probes.assign(probes.size(), 2);
  std::vector<char> buf(std::size_t{1} << 22);
  // Each pass reads the raster a buffer at a time; f(i, value) for every pixel i in file
  // order (row-major).
  const auto pass = [&](const auto& f) {
    in.clear();
    in.seekg(static_cast<std::streamoff>(cur.pos));
    for (std::uint64_t i = 0; i < count;) {
      const auto n = static_cast<std::size_t>(std::min<std::uint64_t>(buf.size(), count - i));
      in.read(buf.data(), static_cast<std::streamsize>(n));
      if (static_cast<std::size_t>(in.gcount()) != n) report.fail("cannot read");
      f(i, reinterpret_cast<const unsigned char*>(buf.data()), n);
      i += n;
    }
  };
  // First: every pixel checked, as read_pgm checks it, and the free cells counted.
  pass([&](std::uint64_t i0, const unsigned char* px, std::size_t n) {
    std::uint64_t x = i0 % h.width;
    for (std::size_t q = 0; q < n; ++q) {
      if (px[q] > h.maxval) pgm_bad_pixel(report, h, i0 + q, px[q]);
      m.free_per_column[x] += pgm_blocked(px[q], h.maxval) ? 0 : 1;
      if (++x == h.width) x = 0;
    }
  });
  for (std::size_t p = 0; p < probes.size(); ++p) {
    const auto [x, y] = probes[p];
    if (x >= 0 && y >= 0 && x < m.width && y < m.height) {
      in.clear();
      in.seekg(static_cast<std::streamoff>(cur.pos + static_cast<std::uint64_t>(y) * h.width +
                                           static_cast<std::uint64_t>(x)));
      const int v = in.get();
      if (v < 0) report.fail("cannot read");
      m.probes[p] = pgm_blocked(static_cast<std::uint64_t>(v), h.maxval);
    }
  }
  // (Not a structured binding: the pass below captures the bounds, which clang 14 refuses
  // for bindings.)
  const auto chosen = choose(m.free_per_column);
  const std::int64_t x0 = chosen.first, x1 = chosen.second;
  m.first_column = x0;
  m.columns = x1 - x0;
  m.cells.resize(static_cast<std::size_t>(m.columns * m.height));
  // Then the strip's columns, into [x][y] order.
  pass([&](std::uint64_t i0, const unsigned char* px, std::size_t n) {
    auto x = static_cast<std::int64_t>(i0 % h.width), y = static_cast<std::int64_t>(i0 / h.width);
    for (std::size_t q = 0; q < n; ++q) {
      if (x >= x0 && x < x1)
        m.cells[static_cast<std::size_t>((x - x0) * m.height + y)] = pgm_blocked(px[q], h.maxval);
      if (++x == m.width) {
        x = 0;
        ++y;
      }
    }
  });
  return m;
}

} // namespace wenn::maps
