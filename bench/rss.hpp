#pragma once
// Peak resident memory of this process, for bench_memory and the scaling study's
// memory mode: read from /proc/self/status, with the peak mark reset through
// /proc/self/clear_refs so that only what follows is counted.
#include <cstdlib>
#include <fstream>
#include <string>

namespace bench {

/// A "VmXXX:  1234 kB" line of /proc/self/status, in bytes; -1 if absent.
inline long long status_bytes(const std::string& key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(key + ":", 0) == 0) return std::atoll(line.c_str() + key.size() + 1) * 1024;
  return -1;
}

/// Resets VmHWM to the current RSS (writing 5 to clear_refs); false if refused.
inline bool reset_peak() {
  std::ofstream out("/proc/self/clear_refs");
  out << "5";
  out.flush();
  return static_cast<bool>(out);
}

} // namespace bench
