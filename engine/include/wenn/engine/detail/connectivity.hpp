#pragma once
// The one place the steppers turn a field's neighbourhood size into a compile-time
// constant: with n known, the model's loops and the weight flush unroll and vectorise.
#include <type_traits>

namespace wenn::detail {

/// body(std::integral_constant<int, NN>{}) with NN = n for the usual neighbourhoods (4, 6
/// and 8 in 2-D and 3-D at order 1 and 2-D at order 2; 26 and 80 for 3-D and 4-D at order
/// 2, which the coordination space of 3 and 4 robots is), NN = 0 for any other n.
template <class Body>
decltype(auto) with_connectivity(int n, Body&& body) {
  switch (n) {
  case 4:
    return body(std::integral_constant<int, 4>{});
  case 6:
    return body(std::integral_constant<int, 6>{});
  case 8:
    return body(std::integral_constant<int, 8>{});
  case 26:
    return body(std::integral_constant<int, 26>{});
  case 80:
    return body(std::integral_constant<int, 80>{});
  default:
    return body(std::integral_constant<int, 0>{});
  }
}

} // namespace wenn::detail
