#pragma once
// Merging the event stepper's ascending per-slot lists of found neurons (and their new
// values) into one ascending list, without data-dependent branches.
#include "wenn/engine/neighbourhood.hpp"
#include "wenn/engine/shape.hpp"

#include <algorithm>
#include <array>
#include <cstddef>
#include <vector>

namespace wenn::detail {

/// Merges the ranges [a, ae) and [b, be), sorted by key, into out without a
/// data-dependent branch: candidate lists interleave unpredictably, and a mispredicted
/// branch per element costs more than the two selects.
template <class T, class Key>
inline T* merge_branchless(const T* a, const T* ae, const T* b, const T* be, T* out, Key key) {
  while (a < ae && b < be) {
    const bool take_b = key(*b) < key(*a);
    *out++ = *(take_b ? b : a);
    a += !take_b;
    b += take_b;
  }
  out = std::copy(a, ae, out);
  return std::copy(b, be, out);
}

/// The ranges [lo[s], hi[s]), s < n, each sorted by key and with no key in two of them,
/// merged into out (resized), pairwise: each element takes part in log2(n) merges.
/// spare: scratch.
template <class T, class Key>
inline void merge_lists(std::array<const T*, max_neighbours> lo,
                        std::array<const T*, max_neighbours> hi, int n, std::vector<T>& out,
                        std::vector<T>& spare, Key key) {
  std::size_t total = 0;
  for (int s = 0; s < n; ++s)
    total +=
        static_cast<std::size_t>(hi[static_cast<std::size_t>(s)] - lo[static_cast<std::size_t>(s)]);
  out.resize(total);
  if (n == 1) {
    std::copy(lo[0], hi[0], out.begin());
    return;
  }
  if (spare.size() < total) spare.resize(total);
  // Levels alternate between out and spare, arranged so that the last writes out.
  int levels = 0;
  for (int k = n; k > 1; k = (k + 1) / 2) ++levels;
  T* bufs[2] = {out.data(), spare.data()};
  int target = (levels % 2 == 1) ? 0 : 1;
  int k = n;
  while (k > 1) {
    const int pairs = (k + 1) / 2;
    T* o = bufs[target];
    for (int r = 0; r < pairs; ++r) {
      const auto us = static_cast<std::size_t>(2 * r);
      T* at = o;
      if (2 * r + 1 < k)
        o = merge_branchless(lo[us], hi[us], lo[us + 1], hi[us + 1], o, key);
      else
        o = std::copy(lo[us], hi[us], o);
      lo[static_cast<std::size_t>(r)] = at;
      hi[static_cast<std::size_t>(r)] = o;
    }
    k = pairs;
    target ^= 1;
  }
}

} // namespace wenn::detail
