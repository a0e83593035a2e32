#pragma once
// The memory guard of `wenn simulate`, `wenn plan` and the Python module: before a
// field or a C-space is allocated, its size is estimated and a run that would not fit
// in the machine's available memory, or under --max-memory, is refused with both
// figures (input_error: exit 2, ValueError).
#include "wenn/engine/errors.hpp"
#include "wenn/engine/field.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <optional>
#include <string>

namespace wenn::tools {

/// Bytes of SIZE as a memory limit takes it; input_error naming it (`name`, as
/// memory_limit) when it is not one.
inline double parse_size(const std::string& text, const std::string& name) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  double scale = 1;
  if (used + 1 == text.size()) {
    switch (text.back()) {
    case 'K':
    case 'k':
      scale = 1024.0;
      break;
    case 'M':
    case 'm':
      scale = 1024.0 * 1024;
      break;
    case 'G':
    case 'g':
      scale = 1024.0 * 1024 * 1024;
      break;
    case 'T':
    case 't':
      scale = 1024.0 * 1024 * 1024 * 1024;
      break;
    default:
      used = 0;
    }
    if (used != 0) ++used;
  }
  if (used == 0 || used != text.size() || !std::isfinite(v) || !(v > 0))
    throw input_error(name + " " + text +
                      ": expected a size in bytes, or with K, M, G or T (such as 8G)");
  return v * scale;
}

/// MemAvailable of /proc/meminfo in bytes, when the kernel says.
inline std::optional<double> available_memory() {
  std::ifstream in("/proc/meminfo");
  for (std::string key; in >> key;) {
    double kib = 0;
    std::string unit;
    in >> kib >> unit;
    if (key == "MemAvailable:") return kib * 1024;
  }
  return std::nullopt;
}

/// The memory a run may take, as the user gave it: `text` ("8G", bytes, or empty for the
/// available memory) and `name`, what the front end calls it in messages ("--max-memory"
/// at the command line, "max_memory" in Python). tools/common knows no option names: the
/// front end sets both. The text is read when a check needs it, so its own mistakes are
/// reported where they always were.
struct memory_limit {
  std::string text;
  std::string name;
};

/// Throws input_error naming `what` (file or map) when `cells` at `bytes_per_cell` would
/// not fit under the limit (when given) or the available memory.
inline void check_memory(const std::string& what, double cells, double bytes_per_cell,
                         const memory_limit& max_memory) {
  const double need = cells * bytes_per_cell;
  std::optional<double> limit = available_memory();
  std::string source = "the available memory";
  if (!max_memory.text.empty()) {
    limit = parse_size(max_memory.text, max_memory.name);
    source = max_memory.name;
  }
  if (!limit || need <= *limit) return;
  auto size = [](double bytes) {
    char b[32];
    if (bytes >= 1024.0 * 1024 * 1024)
      std::snprintf(b, sizeof b, "%.3g GiB", bytes / (1024.0 * 1024 * 1024));
    else
      std::snprintf(b, sizeof b, "%.3g MiB", bytes / (1024.0 * 1024));
    return std::string(b);
  };
  char buf[160];
  // Whole counts while they are exact in a double; past that, a figure's digits.
  std::snprintf(buf, sizeof buf,
                cells < 1e15
                    ? ": expected a field that fits in memory, got %.0f cells at about %.0f bytes "
                      "each = "
                    : ": expected a field that fits in memory, got %.4g cells at about %.0f bytes "
                      "each = ",
                cells, bytes_per_cell);
  throw input_error(what + buf + size(need) + ", over " + source + " (" + size(*limit) + ")");
}

/// What a SAPF field costs per neuron with `slots` weights: activation and its sweep
/// copy (8), the inputs (2), the one-hot weights as a connection (1, or 2 from 255
/// slots: connection_bytes), occupancy and marks (2), the wavefront log on its way to
/// the file (8): more than any stepper uses (bench/README.md, "Bytes per neuron"), so a
/// refusal is never a run that would have fitted.
inline double field_bytes_per_cell(int slots) {
  return 8.0 + 2.0 + connection_bytes(slots) + 2.0 + 8.0;
}

/// Neighbourhood slots of a rank-r field of order K (section 3.1): sum over k <= K of
/// C(r, k) 2^k.
inline int neighbourhood_slots(int rank, int order) {
  int total = 0;
  for (int k = 1; k <= order && k <= rank; ++k) {
    int c = 1;
    for (int i = 0; i < k; ++i) c = c * (rank - i) / (i + 1);
    total += c * (1 << k);
  }
  return total;
}

} // namespace wenn::tools
