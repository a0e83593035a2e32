// `wenn rs` end to end: the JSON parses and matches an in-process shortest curve to the
// bit, segment lengths add up to the length, the batch gives the one-shot answers line
// for line, and bad input gets one line on stderr naming the argument or line, exit 2.
#include "wenn/kinematics/reeds_shepp.hpp"

#include "cli_harness.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <charconv>
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>
#include <vector>

namespace ks = wenn::kinematics;

namespace {

class rs_cli : public wenn::testing::cli_test {};

std::string num(double x) {
  char buf[32];
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, x).ptr);
}

struct query {
  std::array<double, 6> v; // X0 Y0 TH0 X1 Y1 TH1, degrees
  std::string text() const {
    std::string s;
    for (double x : v) {
      if (!s.empty()) s += ' ';
      s += num(x);
    }
    return s;
  }
};

std::vector<query> random_queries(int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> xy(-5, 5), th(-180, 180);
  std::vector<query> qs(n);
  for (auto& q : qs) q.v = {xy(rng), xy(rng), th(rng), xy(rng), xy(rng), th(rng)};
  return qs;
}

ks::curve in_process(const query& q, double radius) {
  const double d = std::numbers::pi / 180;
  ks::pose a, b;
  a.position = {q.v[0], q.v[1]};
  a.theta = q.v[2] * d;
  b.position = {q.v[3], q.v[4]};
  b.theta = q.v[5] * d;
  return ks::shortest(a, b, radius);
}

std::vector<std::string> lines(const std::string& s) {
  std::vector<std::string> v;
  std::stringstream ss(s);
  for (std::string l; std::getline(ss, l);) v.push_back(l);
  return v;
}

// The JSON line agrees with the curve computed here, to the bit.
void expect_json_matches(const std::string& line, const ks::curve& c) {
  const auto j = nlohmann::json::parse(line);
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j.size(), 3u);
  EXPECT_EQ(j.at("length").get<double>(), c.length());
  EXPECT_EQ(j.at("word").get<std::string>(), c.word());
  const auto& segs = j.at("segments");
  ASSERT_EQ(segs.size(), c.segments().size());
  double sum = 0;
  std::string word;
  for (std::size_t i = 0; i < segs.size(); ++i) {
    const auto& s = segs[i];
    const std::string type = s.at("type").get<std::string>();
    const int dir = s.at("dir").get<int>();
    const double len = s.at("length").get<double>();
    EXPECT_TRUE(type == "L" || type == "S" || type == "R") << type;
    EXPECT_TRUE(dir == 1 || dir == -1) << dir;
    EXPECT_GT(len, 0);
    EXPECT_EQ(type[0], ks::letter(c.segments()[i].type));
    EXPECT_EQ(dir, c.segments()[i].direction);
    EXPECT_EQ(len, c.segments()[i].length);
    sum += len;
    if (i) word += ' ';
    word += type;
    word += dir > 0 ? '+' : '-';
  }
  EXPECT_NEAR(sum, j.at("length").get<double>(), 1e-12 * (1 + sum));
  EXPECT_EQ(word, j.at("word").get<std::string>());
}

} // namespace

TEST_F(rs_cli, json_parses_and_matches_the_library) {
  const double radius = 1.25;
  for (const query& q : random_queries(20, 1)) {
    const auto r = wenn("rs " + q.text() + " --radius 1.25 --json");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err, "");
    const auto ls = lines(r.out);
    ASSERT_EQ(ls.size(), 1u) << r.out;
    expect_json_matches(ls[0], in_process(q, radius));
  }
}

TEST_F(rs_cli, text_names_word_segments_and_length) {
  // A half turn: length pi R.
  const auto r = wenn("rs 0 0 0 0 4 180 --radius 2");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto ls = lines(r.out);
  ASSERT_EQ(ls.size(), 3u) << r.out;
  EXPECT_EQ(ls[0].rfind("word: L", 0), 0u) << ls[0];
  EXPECT_EQ(ls[1].rfind("segment 1: L ", 0), 0u) << ls[1];
  EXPECT_EQ(ls[2], "length: " + num(in_process({{0, 0, 0, 0, 4, 180}}, 2).length()));
  EXPECT_NEAR(std::stod(ls[2].substr(8)), 2 * std::numbers::pi, 1e-12);
  // A pure reversal, written with the numbers CLI11 would take for options.
  const auto b = wenn("rs -.5 -1 0 -3.5 -1 0 --radius 1 --json");
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_EQ(b.out, "{\"length\": 3, \"word\": \"S-\", \"segments\": [{\"type\": \"S\", \"dir\": "
                   "-1, \"length\": 3}]}\n");
  const auto z = wenn("rs 1 2 30 1 2 390 --radius 1 --json");
  ASSERT_EQ(z.code, 0) << z.err;
  EXPECT_EQ(z.out, "{\"length\": 0, \"word\": \"\", \"segments\": []}\n");
}

TEST_F(rs_cli, batch_matches_the_one_shot_answers) {
  const auto qs = random_queries(40, 2);
  // Blank lines, CRLF, tabs and a '+' sign are accepted; the last line has no newline.
  std::string in;
  for (std::size_t i = 0; i < qs.size(); ++i) {
    std::string t = qs[i].text();
    if (i == 3) in += "\n   \n";
    if (i == 5) t = "+" + t;
    if (i == 7)
      for (auto& ch : t)
        if (ch == ' ') ch = '\t';
    in += t + (i == 9 ? "\r\n" : i + 1 == qs.size() ? "" : "\n");
  }
  write("in_queries.txt", in);
  const auto json = wenn("rs --radius 0.75 --json", dir / "in_queries.txt");
  ASSERT_EQ(json.code, 0) << json.err;
  const auto text = wenn("rs --radius 0.75", dir / "in_queries.txt");
  ASSERT_EQ(text.code, 0) << text.err;
  const auto jl = lines(json.out), tl = lines(text.out);
  ASSERT_EQ(jl.size(), qs.size());
  ASSERT_EQ(tl.size(), qs.size());
  for (std::size_t i = 0; i < qs.size(); ++i) {
    SCOPED_TRACE(i);
    const auto one = wenn("rs " + qs[i].text() + " --radius 0.75 --json");
    ASSERT_EQ(one.code, 0) << one.err;
    EXPECT_EQ(jl[i] + "\n", one.out);
    const ks::curve c = in_process(qs[i], 0.75);
    expect_json_matches(jl[i], c);
    // The text form: the length, then word and length of each segment.
    std::string expect = num(c.length());
    for (const auto& sg : c.segments())
      expect += std::string(" ") + ks::letter(sg.type) + (sg.direction > 0 ? "+ " : "- ") +
                num(sg.length);
    EXPECT_EQ(tl[i], expect);
  }
}

TEST_F(rs_cli, bad_arguments_exit_2_naming_them) {
  struct bad {
    std::string args, names;
  };
  for (const bad& b : std::vector<bad>{
           {"rs 0 0 0 1 1 x --radius 1", "TH1"},
           {"rs 0 nan 0 1 1 1 --radius 1", "Y0"},
           {"rs 0 0 inf 1 1 1 --radius 1", "TH0"},
           {"rs 0 0 0 1e999 1 1 --radius 1", "X1"},
           {"rs 0x1 0 0 1 1 1 --radius 1", "X0"},
           {"rs 0 0 0 1,5 1 1 --radius 1", "X1"},
           {"rs 0 0 0 1 1 --radius 1", "got 5"},
           {"rs 0 0 0 1 1 1 1 --radius 1", "got 7"},
           {"rs 0 0 0 1 1 1 --radius 0", "--radius"},
           {"rs 0 0 0 1 1 1 --radius -2", "--radius"},
           {"rs 0 0 0 1 1 1 --radius nan", "--radius"},
           {"rs 0 0 0 1 1 1 --radius inf", "--radius"},
           {"rs 0 0 0 1 1 1", "--radius"},
           {"rs 0 0 0 1 1 1 --radius 1 --jsn", "unknown option '--jsn'"},
       }) {
    SCOPED_TRACE(b.args);
    const auto r = wenn(b.args);
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(lines(r.err).size(), 1u) << r.err;
    EXPECT_NE(r.err.find(b.names), std::string::npos) << r.err;
  }
}

TEST_F(rs_cli, bad_stdin_line_exits_2_after_the_lines_before_it) {
  struct bad {
    std::string line, names;
  };
  for (const bad& b : std::vector<bad>{
           {"0 0 0 1 1", "expected 6 numbers"},
           {"0 0 0 1 1 1 1", "expected 6 numbers"},
           {"0 0 0 1 y 1", "Y1"},
           {"0 0 0 1 1 nan", "TH1"},
           {"0 0 -inf 1 1 1", "TH0"},
           {"++1 0 0 1 1 1", "X0"},
       }) {
    SCOPED_TRACE(b.line);
    // Line 3 is bad (line 2 is blank), line 4 would be fine.
    write("in_q.txt", "0 0 0 1 2 30\n\n" + b.line + "\n1 1 1 2 2 2\n");
    const auto r = wenn("rs --radius 1 --json", dir / "in_q.txt");
    EXPECT_EQ(r.code, 2);
    const auto ls = lines(r.out);
    ASSERT_EQ(ls.size(), 1u) << r.out; // the first line's answer, complete, and no more
    expect_json_matches(ls[0], in_process({{0, 0, 0, 1, 2, 30}}, 1));
    EXPECT_EQ(lines(r.err).size(), 1u) << r.err;
    EXPECT_NE(r.err.find("stdin:3: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(b.names), std::string::npos) << r.err;
  }
}
