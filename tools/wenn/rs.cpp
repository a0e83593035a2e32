// `wenn rs X0 Y0 TH0 X1 Y1 TH1 --radius R [--json]`: the shortest Reeds-Shepp curve
// between two poses (angles in degrees), the feasible sub-path of sections 4.6.2 and 5.2.
// Without the six numbers, one query per line of standard input and one result per line
// on standard output, in order. Batches run to millions of queries, so the numbers are
// parsed with from_chars and printed with to_chars (shortest text that reads back to the
// same double) into one buffer written in large blocks.
#include "commands.hpp"

#include "wenn/engine/errors.hpp"
#include "wenn/kinematics/reeds_shepp.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <string>
#include <string_view>
#include <vector>

namespace wenn::cli {
namespace {

namespace rs = wenn::kinematics;

constexpr std::array<const char*, 6> names = {"X0", "Y0", "TH0", "X1", "Y1", "TH1"};

// The text as one printable line for an error message, cut at 60 bytes.
std::string shown(std::string_view t) {
  std::string s;
  for (std::size_t i = 0; i < t.size() && i < 60; ++i) {
    const auto c = static_cast<unsigned char>(t[i]);
    if (c >= 0x20 && c < 0x7f) {
      s += static_cast<char>(c);
    } else {
      char hex[5];
      std::snprintf(hex, sizeof hex, "\\x%02X", c);
      s += hex;
    }
  }
  if (t.size() > 60) s += "...";
  return s;
}

// A C-locale decimal (an optional '+' allowed), finite and whole: the token and nothing
// else.
bool parse_number(std::string_view t, double& out) {
  const char* b = t.data();
  const char* e = b + t.size();
  if (b != e && *b == '+') ++b;
  if (b == e || *b == '+') return false;
  const auto [p, ec] = std::from_chars(b, e, out);
  return ec == std::errc() && p == e && std::isfinite(out);
}

double radians(double degrees) {
  return degrees * (std::numbers::pi / 180);
}

rs::curve solve(const std::array<double, 6>& v, double radius) {
  rs::pose a, b;
  a.position = {v[0], v[1]};
  a.theta = radians(v[2]);
  b.position = {v[3], v[4]};
  b.theta = radians(v[5]);
  return rs::shortest(a, b, radius);
}

void put(std::string& out, double x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  out.append(buf, r.ptr);
}

void put_json(std::string& out, const rs::curve& c) {
  out += "{\"length\": ";
  put(out, c.length());
  out += ", \"word\": \"";
  out += c.word();
  out += "\", \"segments\": [";
  bool first = true;
  for (const rs::segment& sg : c.segments()) {
    out += first ? "{\"type\": \"" : ", {\"type\": \"";
    first = false;
    out += rs::letter(sg.type);
    out += sg.direction > 0 ? "\", \"dir\": 1, \"length\": " : "\", \"dir\": -1, \"length\": ";
    put(out, sg.length);
    out += '}';
  }
  out += "]}\n";
}

// The batch's text form: the length, then each segment as its word and length.
void put_line(std::string& out, const rs::curve& c) {
  put(out, c.length());
  for (const rs::segment& sg : c.segments()) {
    out += ' ';
    out += rs::letter(sg.type);
    out += sg.direction > 0 ? "+ " : "- ";
    put(out, sg.length);
  }
  out += '\n';
}

void put_text(std::string& out, const rs::curve& c) {
  const std::string w = c.word();
  out += "word: ";
  out += w.empty() ? "(none: the start is the goal)" : w;
  out += '\n';
  int i = 0;
  for (const rs::segment& sg : c.segments()) {
    out += "segment ";
    out += std::to_string(++i);
    out += ": ";
    out += rs::letter(sg.type);
    out += sg.direction > 0 ? " forward " : " reverse ";
    put(out, sg.length);
    out += '\n';
  }
  out += "length: ";
  put(out, c.length());
  out += '\n';
}

void flush(std::string& out) {
  if (!out.empty()) std::fwrite(out.data(), 1, out.size(), stdout);
  out.clear();
}

bool blank(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}

// One query per line; blank lines are skipped. A bad line stops the batch: every result
// before it is written, then the error names the line.
void batch(double radius, bool json) {
  std::string out;
  out.reserve(1 << 17);
  std::vector<char> in(1 << 16);
  std::size_t have = 0; // bytes of `in` holding the unfinished line
  long line = 0;
  bool eof = false;
  while (!eof) {
    if (have == in.size()) in.resize(in.size() * 2); // a very long line
    const std::size_t got = std::fread(in.data() + have, 1, in.size() - have, stdin);
    if (got == 0) {
      if (std::ferror(stdin)) throw input_error("stdin: read error");
      eof = true;
      if (have == 0) break;
      in.resize(std::max(in.size(), have + 1));
      in[have++] = '\n'; // a last line without its newline
    }
    const char* p = in.data();
    const char* end = in.data() + have + got;
    for (;;) {
      const char* nl = static_cast<const char*>(std::memchr(p, '\n', end - p));
      if (!nl) break;
      ++line;
      std::array<double, 6> v{};
      int n = 0;
      const char* q = p;
      while (true) {
        while (q < nl && blank(*q)) ++q;
        if (q == nl) break;
        const char* t = q;
        while (q < nl && !blank(*q)) ++q;
        const std::string_view tok(t, q - t);
        if (n == 6 || !parse_number(tok, v[n])) {
          std::string what = n == 6 ? "6 numbers X0 Y0 TH0 X1 Y1 TH1"
                                    : std::string("a finite number for ") + names[n];
          flush(out);
          std::fflush(stdout);
          throw input_error("stdin:" + std::to_string(line) + ": expected " + what + ", got '" +
                            shown(std::string_view(p, nl - p)) + "'");
        }
        ++n;
      }
      if (n != 0 && n != 6) {
        flush(out);
        std::fflush(stdout);
        throw input_error("stdin:" + std::to_string(line) +
                          ": expected 6 numbers X0 Y0 TH0 X1 Y1 TH1, got '" +
                          shown(std::string_view(p, nl - p)) + "'");
      }
      if (n == 6) {
        const rs::curve c = solve(v, radius);
        json ? put_json(out, c) : put_line(out, c);
        if (out.size() > (1 << 16)) flush(out);
      }
      p = nl + 1;
    }
    have = static_cast<std::size_t>(end - p);
    std::memmove(in.data(), p, have);
  }
  flush(out);
}

} // namespace

int run_rs(const rs_args& a) {
  double radius = 0;
  if (!parse_number(a.radius, radius) || !(radius > 0))
    throw input_error("--radius: expected a finite number > 0, got '" + shown(a.radius) + "'");
  // Extras hold any unknown option too; name it rather than miscount the numbers.
  for (const std::string& v : a.values)
    if (v.size() > 1 && v[0] == '-' && v[1] == '-')
      throw input_error("rs: unknown option '" + shown(v) + "'");
  if (a.values.empty()) {
    batch(radius, a.json);
    return exit_ok;
  }
  if (a.values.size() != 6)
    throw input_error("expected 6 numbers X0 Y0 TH0 X1 Y1 TH1 (or none, to read queries from "
                      "stdin), got " +
                      std::to_string(a.values.size()));
  std::array<double, 6> v{};
  for (std::size_t i = 0; i < 6; ++i)
    if (!parse_number(a.values[i], v[i]))
      throw input_error(std::string("argument ") + names[i] + ": expected a finite number, got '" +
                        shown(a.values[i]) + "'");
  std::string out;
  const rs::curve c = solve(v, radius);
  a.json ? put_json(out, c) : put_text(out, c);
  flush(out);
  return exit_ok;
}

} // namespace wenn::cli
