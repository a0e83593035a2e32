#include "wenn/engine/neighbourhood.hpp"

#include "wenn/engine/errors.hpp"

#include <algorithm>

namespace wenn {

neighbourhood::neighbourhood(const shape& s, int k) : rank_(s.rank()), k_(k) {
  if (k < 1 || k > rank_)
    throw input_error("neighbourhood " + std::to_string(k) + ": expected 1.." +
                      std::to_string(rank_) + " for a " + std::to_string(rank_) + "-D field");
  // Enumerate {-1,0,1}^d in lexicographic order (axis 0 most significant), keep those
  // with 1 <= k <= K, then order stably by k: the priority order documented above.
  std::vector<std::vector<int>> all;
  std::vector<int> o(static_cast<std::size_t>(rank_), -1);
  while (true) {
    const int nz =
        static_cast<int>(std::count_if(o.begin(), o.end(), [](int v) { return v != 0; }));
    if (nz >= 1 && nz <= k) all.push_back(o);
    int a = rank_ - 1;
    while (a >= 0 && o[static_cast<std::size_t>(a)] == 1) o[static_cast<std::size_t>(a--)] = -1;
    if (a < 0) break;
    ++o[static_cast<std::size_t>(a)];
  }
  std::stable_sort(all.begin(), all.end(), [](const auto& a, const auto& b) {
    auto nz = [](const auto& v) {
      return std::count_if(v.begin(), v.end(), [](int x) { return x != 0; });
    };
    return nz(a) < nz(b);
  });
  if (static_cast<int>(all.size()) > max_neighbours)
    throw input_error("neighbourhood " + std::to_string(k) + " of a " + std::to_string(rank_) +
                      "-D field has " + std::to_string(all.size()) + " neighbours, at most " +
                      std::to_string(max_neighbours) + " supported");
  for (const auto& v : all) {
    index_t d = 0;
    for (int a = 0; a < rank_; ++a) d += v[static_cast<std::size_t>(a)] * s.stride(a);
    offsets_.insert(offsets_.end(), v.begin(), v.end());
    deltas_.push_back(d);
  }
}

index_t neighbourhood::neighbour(const shape& sh, std::span<const index_t> c, int slot) const {
  const auto off = offset(slot);
  index_t i = 0;
  for (int a = 0; a < rank_; ++a) {
    const auto ua = static_cast<std::size_t>(a);
    index_t v = c[ua] + off[ua];
    if (v < 0 || v >= sh.dim(a)) {
      if (!sh.periodic(a)) return -1;
      v = v < 0 ? v + sh.dim(a) : v - sh.dim(a);
    }
    i += v * sh.stride(a);
  }
  return i;
}

} // namespace wenn
