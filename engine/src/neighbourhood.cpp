#include "wenn/engine/neighbourhood.hpp"

#include "wenn/engine/errors.hpp"

#include <algorithm>
#include <bit>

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
    std::uint32_t down = 0, up = 0;
    for (int a = 0; a < rank_; ++a) {
      d += v[static_cast<std::size_t>(a)] * s.stride(a);
      down |= v[static_cast<std::size_t>(a)] < 0 ? 1u << a : 0u;
      up |= v[static_cast<std::size_t>(a)] > 0 ? 1u << a : 0u;
    }
    offsets_.insert(offsets_.end(), v.begin(), v.end());
    deltas_.push_back(d);
    down_.push_back(down);
    up_.push_back(up);
  }
}

void neighbourhood::neighbours(const shape& sh, std::span<const index_t> c, index_t i,
                               index_t* out) const {
  // The axes where the neuron sits on the first or the last cell, and those that wrap.
  std::uint32_t first = 0, last = 0, wrap = 0;
  for (int a = 0; a < rank_; ++a) {
    const index_t v = c[static_cast<std::size_t>(a)];
    first |= v == 0 ? 1u << a : 0u;
    last |= v == sh.dim(a) - 1 ? 1u << a : 0u;
    wrap |= sh.periodic(a) ? 1u << a : 0u;
  }
  const int n = size();
  for (int s = 0; s < n; ++s) {
    const auto us = static_cast<std::size_t>(s);
    const std::uint32_t below = down_[us] & first, above = up_[us] & last;
    if ((below | above) & ~wrap) {
      out[s] = -1; // off a border that does not wrap
      continue;
    }
    index_t j = i + deltas_[us];
    for (std::uint32_t m = below; m; m &= m - 1) {
      const int a = std::countr_zero(m);
      j += sh.dim(a) * sh.stride(a);
    }
    for (std::uint32_t m = above; m; m &= m - 1) {
      const int a = std::countr_zero(m);
      j -= sh.dim(a) * sh.stride(a);
    }
    out[s] = j;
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
