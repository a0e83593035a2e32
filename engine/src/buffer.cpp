#include "wenn/engine/buffer.hpp"

#include <algorithm>
#include <new>
#include <utility>

#include <sys/mman.h>

namespace wenn {
namespace {

constexpr std::size_t huge_page = std::size_t{2} << 20;

} // namespace

std::byte* map_huge(std::size_t bytes) {
  // Map one huge page more than needed and trim both ends to a 2 MiB boundary.
  const std::size_t mapped = (bytes + huge_page - 1) / huge_page * huge_page;
  void* m = ::mmap(nullptr, mapped + huge_page, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS,
                   -1, 0);
  if (m == MAP_FAILED) throw std::bad_alloc();
  auto* base = static_cast<std::byte*>(m);
  const auto misalign = reinterpret_cast<std::uintptr_t>(base) % huge_page;
  const std::size_t head = misalign ? huge_page - misalign : 0;
  if (head) ::munmap(base, head);
  ::munmap(base + head + mapped, huge_page - head);
  ::madvise(base + head, mapped, MADV_HUGEPAGE); // a hint: without it, ordinary pages
  return base + head;
}

void unmap_huge(std::byte* p, std::size_t bytes) noexcept {
  ::munmap(p, (bytes + huge_page - 1) / huge_page * huge_page);
}

byte_buffer::byte_buffer(std::size_t bytes) : size_(bytes) {
  if (bytes < mapped_from) {
    p_ = static_cast<std::byte*>(::operator new(std::max<std::size_t>(bytes, 1)));
    return;
  }
  mapped_ = (bytes + huge_page - 1) / huge_page * huge_page;
  p_ = map_huge(bytes);
}

byte_buffer::byte_buffer(byte_buffer&& o) noexcept
    : p_(std::exchange(o.p_, nullptr)), size_(std::exchange(o.size_, 0)),
      mapped_(std::exchange(o.mapped_, 0)) {}

byte_buffer& byte_buffer::operator=(byte_buffer&& o) noexcept {
  if (this != &o) {
    reset();
    p_ = std::exchange(o.p_, nullptr);
    size_ = std::exchange(o.size_, 0);
    mapped_ = std::exchange(o.mapped_, 0);
  }
  return *this;
}

void byte_buffer::reset() noexcept {
  if (!p_) return;
  if (mapped_)
    unmap_huge(p_, size_);
  else
    ::operator delete(p_);
  p_ = nullptr;
  size_ = mapped_ = 0;
}

void byte_buffer::fault_in() {
  for (std::size_t off = 0; off < size_; off += 4096) p_[off] = std::byte{0};
}

} // namespace wenn
