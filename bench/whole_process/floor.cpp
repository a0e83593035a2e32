// The floor of `wenn simulate` as a whole process: a plain program that reads the same
// PGM, runs a queue BFS from the goal and writes the same information raw (the visit
// order as uint32, the wavefront offsets as int64, the activations as int32, where
// activation = distance + 1 and 0 = unreached). No library, no threads, no checks beyond
// what reading the file needs: what is left of wenn's time above this is its own.
//
//   wenn_floor MAP.pgm GX GY OUT.raw     the floor, as timed by run.py
//   wenn_floor --no-output MAP.pgm GX GY the same without writing (the BFS and the read)
//   wenn_floor --ceiling                 the machine's 2-thread compute ceiling: the same
//                                        xorshift work on 1 thread, then split over 2
#include <cctype>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace {

[[noreturn]] void die(const std::string& what) {
  std::fprintf(stderr, "wenn_floor: %s\n", what.c_str());
  std::exit(1);
}

std::vector<unsigned char> read_file(const char* path) {
  const int fd = ::open(path, O_RDONLY);
  if (fd < 0) die(std::string(path) + ": cannot open");
  struct stat st {};
  if (::fstat(fd, &st) != 0) die("stat");
  std::vector<unsigned char> data(static_cast<std::size_t>(st.st_size));
  std::size_t got = 0;
  while (got < data.size()) {
    const ssize_t n = ::read(fd, data.data() + got, data.size() - got);
    if (n <= 0) die(std::string(path) + ": read failed");
    got += static_cast<std::size_t>(n);
  }
  ::close(fd);
  return data;
}

// The next header number of a binary PGM, skipping whitespace and comments.
std::uint64_t header_number(const std::vector<unsigned char>& d, std::size_t& pos) {
  while (pos < d.size() && (std::isspace(d[pos]) || d[pos] == '#')) {
    if (d[pos] == '#')
      while (pos < d.size() && d[pos] != '\n') ++pos;
    else
      ++pos;
  }
  std::uint64_t v = 0;
  if (pos >= d.size() || d[pos] < '0' || d[pos] > '9') die("bad PGM header");
  while (pos < d.size() && d[pos] >= '0' && d[pos] <= '9') v = v * 10 + (d[pos++] - '0');
  return v;
}

void write_all(int fd, const void* p, std::size_t bytes) {
  const auto* c = static_cast<const char*>(p);
  while (bytes > 0) {
    const ssize_t n = ::write(fd, c, bytes);
    if (n <= 0) die("write failed");
    c += n;
    bytes -= static_cast<std::size_t>(n);
  }
}

// xorshift64 steps: the compute probe of bench/threads.hpp, kept local so that this
// program links nothing.
std::uint64_t spin(std::uint64_t seed, std::int64_t steps) {
  std::uint64_t x = seed | 1;
  for (std::int64_t i = 0; i < steps; ++i) {
    x ^= x << 13;
    x ^= x >> 7;
    x ^= x << 17;
  }
  return x;
}

int ceiling() {
  constexpr std::int64_t steps = std::int64_t{1} << 28;
  auto time = [](auto f) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  volatile std::uint64_t sink = 0;
  const double one = time([&] { sink = spin(1, steps); });
  const double two = time([&] {
    std::uint64_t a = 0;
    std::thread t([&] { a = spin(2, steps / 2); });
    const std::uint64_t b = spin(3, steps / 2);
    t.join();
    sink = a ^ b;
  });
  std::printf("ceiling 1 thread %.3f s, 2 threads %.3f s, speedup %.3f\n", one, two, one / two);
  return 0;
}

} // namespace

int main(int argc, char** argv) {
  if (argc == 2 && std::strcmp(argv[1], "--ceiling") == 0) return ceiling();
  bool output = true;
  int a = 1;
  if (argc > 1 && std::strcmp(argv[1], "--no-output") == 0) {
    output = false;
    ++a;
  }
  if (argc != a + (output ? 4 : 3))
    die("usage: wenn_floor [--no-output] MAP.pgm GX GY [OUT.raw] | --ceiling");

  const std::vector<unsigned char> d = read_file(argv[a]);
  if (d.size() < 2 || d[0] != 'P' || d[1] != '5') die("not a binary PGM (P5)");
  std::size_t pos = 2;
  const std::uint64_t w = header_number(d, pos), h = header_number(d, pos);
  const std::uint64_t maxval = header_number(d, pos);
  ++pos; // the one whitespace byte before the raster
  if (maxval > 255 || d.size() - pos != w * h) die("expected an 8-bit raster of W x H bytes");
  const unsigned char* raster = d.data() + pos;
  const std::int64_t gx = std::atoll(argv[a + 1]), gy = std::atoll(argv[a + 2]);
  const std::int64_t W = static_cast<std::int64_t>(w), H = static_cast<std::int64_t>(h);
  const std::int64_t n = W * H;

  // Row-major as in the file: the floor does not pay for wenn's [x][y] layout.
  std::vector<std::uint8_t> blocked(static_cast<std::size_t>(n));
  for (std::int64_t i = 0; i < n; ++i) blocked[i] = raster[i] * 2u < maxval;
  const std::int64_t goal = gy * W + gx;
  if (gx < 0 || gy < 0 || gx >= W || gy >= H || blocked[goal]) die("goal off the map or blocked");

  std::vector<std::int32_t> act(static_cast<std::size_t>(n), 0);
  std::vector<std::uint32_t> order(static_cast<std::size_t>(n));
  std::vector<std::int64_t> offsets{0};
  std::size_t head = 0, tail = 0;
  order[tail++] = static_cast<std::uint32_t>(goal);
  act[goal] = 1;
  while (head < tail) {
    const std::int64_t i = order[head];
    // A new wavefront starts where the activation steps up.
    if (head > 0 && act[i] != act[order[head - 1]])
      offsets.push_back(static_cast<std::int64_t>(head));
    ++head;
    const std::int64_t y = i / W, x = i - y * W;
    const std::int32_t next = act[i] + 1;
    auto visit = [&](std::int64_t j) {
      if (!blocked[j] && act[j] == 0) {
        act[j] = next;
        order[tail++] = static_cast<std::uint32_t>(j);
      }
    };
    if (y > 0) visit(i - W);
    if (x > 0) visit(i - 1);
    if (x < W - 1) visit(i + 1);
    if (y < H - 1) visit(i + W);
  }
  offsets.push_back(static_cast<std::int64_t>(tail));

  if (output) {
    const int fd = ::open(argv[a + 3], O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0) die(std::string(argv[a + 3]) + ": cannot create");
    write_all(fd, order.data(), tail * sizeof(std::uint32_t));
    write_all(fd, offsets.data(), offsets.size() * sizeof(std::int64_t));
    write_all(fd, act.data(), act.size() * sizeof(std::int32_t));
    if (::close(fd) != 0) die("close failed");
  }
  std::printf("wenn_floor: %lld x %lld, %zu wavefronts, %zu neurons reached\n",
              static_cast<long long>(W), static_cast<long long>(H), offsets.size() - 1, tail);
  return 0;
}
