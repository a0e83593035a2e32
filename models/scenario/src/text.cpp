#include "text.hpp"

#include <algorithm>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdio>
#include <system_error>

namespace wenn::scenario::detail {

std::string number_text(double value) {
  char buf[32];
  const auto result = std::to_chars(buf, buf + sizeof buf, value);
  return std::string(buf, result.ptr);
}

std::string whole_text(double value) {
  char buf[400];
  std::snprintf(buf, sizeof buf, "%.0f", value);
  return buf;
}

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f' || c == '\n';
}

std::optional<double> parse_number(std::string_view word) {
  if (word.size() > 1 && word[0] == '+' && word[1] != '-' && word[1] != '+') word.remove_prefix(1);
  if (word.empty()) return std::nullopt;
  double value = 0;
  const auto [ptr, ec] =
      std::from_chars(word.data(), word.data() + word.size(), value, std::chars_format::general);
  if (ec != std::errc() || ptr != word.data() + word.size() || !std::isfinite(value)) {
    return std::nullopt;
  }
  return value;
}

std::optional<long long> parse_whole(std::string_view word) {
  if (word.empty()) return std::nullopt;
  long long value = 0;
  for (char c : word) {
    if (c < '0' || c > '9') return std::nullopt;
    value = std::min<long long>(value * 10 + (c - '0'), static_cast<long long>(INT_MAX) + 1);
  }
  return value;
}

void drop_annotation(std::vector<std::string_view>& words) {
  for (std::size_t i = 1; i + 1 < words.size(); ++i) {
    if (words[i] == "-") {
      words.resize(i);
      return;
    }
  }
}

} // namespace wenn::scenario::detail
