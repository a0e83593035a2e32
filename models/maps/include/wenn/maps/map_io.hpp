#pragma once
// Occupancy grids from image maps: PGM (P2 and P5) and the Moving AI .map format.
// The grid is indexed [x][y] (x the column, y the row from the top, both from 0), C-order
// over dims = [width, height]: cell (x, y) is cells[x * height + y].
#include <cstdint>
#include <filesystem>
#include <functional>
#include <utility>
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

/// A map read for a process that holds some of its columns only (`wenn simulate` over MPI
/// ranks, each a slab of columns): width, height and each column's free cells, every
/// cell's check as read_map makes it (the same errors), the blocked flag at each of the
/// `probes` (x, y) that lies on the map, and the cells of the columns [x0, x1) that
/// `choose(free_per_column)` names, indexed (x - x0) * height + y.
struct map_strip {
  std::int64_t width = 0;
  std::int64_t height = 0;
  std::vector<std::int64_t> free_per_column;
  std::vector<std::uint8_t> probes; ///< 1 blocked, 0 free, 2 off the map
  std::int64_t first_column = 0;
  std::int64_t columns = 0;
  std::vector<std::uint8_t> cells;
};

/// An 8-bit P5 PGM, the format of large maps, is streamed twice through a small buffer:
/// its memory is the strip and a count per column, never the whole map. Other files are
/// read whole (read_map) and then cut.
using column_choice =
    std::function<std::pair<std::int64_t, std::int64_t>(const std::vector<std::int64_t>& free)>;
map_strip read_map_strip(const std::filesystem::path& path,
                         const std::vector<std::pair<std::int64_t, std::int64_t>>& probes,
                         const column_choice& choose);

} // namespace wenn::maps
