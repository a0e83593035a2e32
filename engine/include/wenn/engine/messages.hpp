#pragma once
// Pieces of the one-line error messages that every reader of user files builds.
#include <cstdio>
#include <string>
#include <string_view>

namespace wenn {

/// Text from a user's file made safe for a one-line message: bytes that are not
/// printable ASCII become \xNN, and anything past `limit` characters becomes "...".
inline std::string printable(std::string_view text, std::size_t limit) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (i == limit) {
      out += "...";
      break;
    }
    const auto c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02X", static_cast<unsigned>(c));
      out += hex;
    }
  }
  return out;
}

/// printable(text) in single quotes.
inline std::string quoted(std::string_view text, std::size_t limit) {
  std::string out = "'";
  out += printable(text, limit);
  out += '\'';
  return out;
}

} // namespace wenn
