#pragma once
// Occupancy grids from image maps: PGM (P2 and P5) and the Moving AI .map format.
// The grid is indexed [x][y] (x the column, y the row from the top, both from 0), C-order
// over dims = [width, height]: cell (x, y) is cells[x * height + y].
#include <cstdint>
#include <filesystem>
#include <vector>

namespace wenn::maps {

struct occupancy_grid {
  std::int64_t width = 0;
  std::int64_t height = 0;
  /// 1 = blocked, 0 = free; size width * height, index x * height + y.
  std::vector<std::uint8_t> cells;

  bool blocked(std::int64_t x, std::int64_t y) const {
    return cells[static_cast<std::size_t>(x * height + y)] != 0;
  }
};

/// Reads a map, choosing the format by content: "P2"/"P5" magic for PGM, "type" header
/// for Moving AI. PGM: a pixel darker than half of maxval (value * 2 < maxval) is
/// blocked. Moving AI: '.' and 'G' free; '@', 'O', 'T', 'W', 'S' blocked.
/// Throws wenn::input_error with one line "FILE:LINE: what was expected" (line omitted
/// where it does not apply, e.g. binary pixel data).
occupancy_grid read_map(const std::filesystem::path& path);

} // namespace wenn::maps
