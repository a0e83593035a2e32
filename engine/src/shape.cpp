#include "wenn/engine/shape.hpp"

#include "wenn/engine/errors.hpp"

#include <string>

namespace wenn {

shape::shape(std::vector<index_t> dims, std::vector<bool> periodic)
    : dims_(std::move(dims)), periodic_(std::move(periodic)) {
  if (dims_.empty()) throw input_error("a field needs at least one axis");
  if (periodic_.empty()) periodic_.assign(dims_.size(), false);
  if (periodic_.size() != dims_.size())
    throw input_error("periodic flags: expected one per axis (" + std::to_string(dims_.size()) +
                      "), got " + std::to_string(periodic_.size()));
  strides_.assign(dims_.size(), 1);
  size_ = 1;
  for (int a = rank() - 1; a >= 0; --a) {
    const auto ua = static_cast<std::size_t>(a);
    if (dims_[ua] < 1)
      throw input_error("axis " + std::to_string(a) + " has extent " + std::to_string(dims_[ua]) +
                        ", expected at least 1");
    if (periodic_[ua] && dims_[ua] < 3)
      throw input_error("periodic axis " + std::to_string(a) + " has extent " +
                        std::to_string(dims_[ua]) + ", expected at least 3");
    strides_[ua] = size_;
    if (size_ > (index_t{1} << 40) / dims_[ua]) throw input_error("field too large");
    size_ *= dims_[ua];
  }
}

bool shape::contains(std::span<const index_t> c) const {
  if (c.size() != dims_.size()) return false;
  for (std::size_t a = 0; a < c.size(); ++a)
    if (c[a] < 0 || c[a] >= dims_[a]) return false;
  return true;
}

index_t shape::linear(std::span<const index_t> c) const {
  index_t i = 0;
  for (std::size_t a = 0; a < c.size(); ++a) i += c[a] * strides_[a];
  return i;
}

void shape::coords(index_t i, std::span<index_t> out) const {
  for (int a = rank() - 1; a >= 0; --a) {
    const auto ua = static_cast<std::size_t>(a);
    const index_t q = i / dims_[ua]; // one division per axis
    out[ua] = i - q * dims_[ua];
    i = q;
  }
}

} // namespace wenn
