#pragma once
// What diagram.cpp and schedule.cpp share and nobody else sees.
#include "wenn/coordination/coordination.hpp"

#include <cstdint>
#include <vector>

namespace wenn::coordination::detail {

/// Whether the pair table t (na x nb) has a route from (0, 0) to the far corner: over
/// the 8-neighbourhood when `forward_only` is false, else advancing a, b or both.
bool pair_route(const std::vector<std::uint8_t>& t, index_t na, index_t nb, bool forward_only);

} // namespace wenn::coordination::detail
