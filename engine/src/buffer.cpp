#include "wenn/engine/buffer.hpp"

#include <sys/mman.h>

namespace wenn {
namespace {

constexpr std::size_t huge_page = std::size_t{2} << 20;

std::size_t rounded(std::size_t bytes) {
  return (bytes + huge_page - 1) / huge_page * huge_page;
}

} // namespace

std::byte* map_huge(std::size_t bytes) {
  // Map one huge page more than needed and trim both ends to a 2 MiB boundary.
  const std::size_t mapped = rounded(bytes);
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
  ::munmap(p, rounded(bytes));
}

} // namespace wenn
