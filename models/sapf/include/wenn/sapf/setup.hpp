#pragma once
// Mapping a C-space onto a SAPF field (section 3.3): obstacle neurons get unit
// inhibitory input, the goal neuron alone unit excitatory input, every state zero.
#include "wenn/engine/errors.hpp"
#include "wenn/engine/field.hpp"
#include "wenn/sapf/sapf.hpp"

#include <span>

namespace wenn::sapf {

using sapf_field = field<model>;

/// occupancy: 1 = C-obstacle, C-order over the field's shape; goal: a free neuron.
inline void map_cspace(sapf_field& f, std::span<const std::uint8_t> occupancy, index_t goal) {
  if (static_cast<index_t>(occupancy.size()) != f.size())
    throw logic_error("occupancy size does not match the field");
  if (goal < 0 || goal >= f.size()) throw logic_error("goal outside the field");
  f.reset_state();
  auto alpha = f.inhibitory();
  auto beta = f.excitatory();
  for (std::size_t i = 0; i < occupancy.size(); ++i) alpha[i] = occupancy[i] ? 1 : 0;
  // A fresh field's excitatory input stays on the kernel's zero page but for the goal's.
  clear_nonzero_blocks(beta);
  beta[static_cast<std::size_t>(goal)] = 1;
}

} // namespace wenn::sapf
