#pragma once
// The scenario parser's text pieces (scenario.cpp): numbers read and written in the C
// locale, lines with their numbers and words, and the thesis's annotations dropped.
#include "wenn/engine/messages.hpp"

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace wenn::scenario::detail {

// Messages quote at most 60 characters of the file.
inline std::string in_quotes(std::string_view text) {
  return wenn::quoted(text, 60);
}

// Concatenates strings, characters and string_views by appending (see in_quotes()).
template <typename... Parts>
std::string cat(const Parts&... parts) {
  std::string out;
  (out += ... += parts);
  return out;
}

// Shortest text that reads back as the same double ("28", not "28.000000").
std::string number_text(double value);
// A whole number held in a double, in digits ("2000000", not "2e+06").
std::string whole_text(double value);
bool is_space(char c);
// A C-locale decimal number: from_chars (which never looks at the locale) plus an
// optional leading '+', as strtod allows. Hex, inf and nan are refused.
std::optional<double> parse_number(std::string_view word);
// A whole number written with digits only. Saturates just past INT_MAX, which every
// caller rejects, so that huge counts cannot overflow.
std::optional<long long> parse_whole(std::string_view word);

// One line with content. text is the line without its comment and outer blanks (shown
// in errors); words are its whitespace-separated tokens without the annotation.
struct line {
  int number = 0;
  std::string_view text;
  std::vector<std::string_view> words;
};

// The thesis annotates data lines as "2 - Number of obstacles": a word that is exactly
// "-", after at least one word and followed by at least one more, starts free text.
// Because words are split at whitespace, "-.48" or "1 -2" never qualify.
void drop_annotation(std::vector<std::string_view>& words);

} // namespace wenn::scenario::detail
