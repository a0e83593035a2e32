#include "wenn/tools/replay.hpp"

#include "wenn/engine/errors.hpp"
#include "wenn/runfile/run_file.hpp"

#include <algorithm>
#include <vector>

namespace wenn::tools {
std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) {
    if (!s.empty()) s += ", ";
    s += x;
  }
  return s;
}

std::string choose_field(const std::string& file, const std::string& asked, const char* how) {
  const auto names = run_file_reader(file).field_names();
  std::string msg = file;
  if (!asked.empty()) {
    if (std::find(names.begin(), names.end(), asked) != names.end()) return asked;
    msg += ": no field '";
    msg += asked;
    msg += "'; the file has: ";
    msg += names.empty() ? "none" : join(names);
    throw input_error(msg);
  }
  if (names.size() == 1) return names.front();
  if (names.empty()) {
    msg += ": the run file holds no field";
    throw input_error(msg);
  }
  msg += ": ";
  msg += std::to_string(names.size());
  msg += " fields (";
  msg += join(names);
  msg += "), choose one with ";
  msg += how;
  throw input_error(msg);
}

void check_cycle(const std::string& file, const std::string& name, index_t cycles, index_t k,
                 const char* what) {
  if (k >= 0 && k <= cycles) return;
  std::string msg = what;
  msg += ' ';
  msg += std::to_string(k);
  msg += ": field '";
  msg += name;
  msg += "' of ";
  msg += file;
  msg += " has ";
  msg += std::to_string(cycles);
  msg += " wavefronts, expected 0 <= K <= ";
  msg += std::to_string(cycles);
  throw input_error(msg);
}

} // namespace wenn::tools
