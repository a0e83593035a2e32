#include "wenn/engine/stop_point.hpp"

#include <atomic>
#include <csignal>
#include <cstdlib>
#include <string>

namespace wenn {

namespace {

// WENN_STOP_AT as read once: the moment's name and, after '=', its number.
struct target {
  std::string name;
  bool numbered = false;
  std::int64_t k = 0;
};

const target& armed() {
  static const target t = [] {
    target r;
    const char* v = std::getenv("WENN_STOP_AT");
    if (v == nullptr) return r;
    const std::string s = v;
    const auto eq = s.find('=');
    r.name = s.substr(0, eq);
    if (eq != std::string::npos) {
      r.numbered = true;
      r.k = std::strtoll(s.c_str() + eq + 1, nullptr, 10);
    }
    return r;
  }();
  return t;
}

std::atomic<bool> fired{false};

void stop_once() {
  // SIGSTOP stops every thread of the process, the run-file writer's too.
  if (!fired.exchange(true)) ::raise(SIGSTOP);
}

} // namespace

void stop_point(std::string_view moment) {
  const target& t = armed();
  if (!t.numbered && !t.name.empty() && t.name == moment) stop_once();
}

void stop_point(std::string_view moment, std::int64_t k) {
  const target& t = armed();
  if (t.numbered && t.k == k && t.name == moment) stop_once();
}

} // namespace wenn
