#pragma once
// Large scratch memory for the engine: the event stepper's per-neuron cells and the
// run-file writer's buffers. Large buffers are mapped on 2 MiB-aligned transparent huge
// pages: on a VM a page fault is dear (about 2.8 ms per MB of fresh 4 KiB pages here,
// bench/SCALING.md), and a huge page costs one fault instead of 512.
#include <cstddef>
#include <cstdint>
#include <new>

namespace wenn {

/// bytes of fresh, zero-filled memory on 2 MiB-aligned huge pages (rounded up); throws
/// std::bad_alloc. Give it back with unmap_huge(p, the same bytes).
std::byte* map_huge(std::size_t bytes);
void unmap_huge(std::byte* p, std::size_t bytes) noexcept;

/// A std::allocator that puts allocations of byte_buffer::mapped_from bytes or more on
/// huge pages: the field's arrays, 10 B/neuron, cost a page fault per 4 KiB otherwise.
template <class T>
struct huge_allocator {
  using value_type = T;
  huge_allocator() = default;
  template <class U>
  huge_allocator(const huge_allocator<U>&) noexcept {}
  T* allocate(std::size_t n);
  void deallocate(T* p, std::size_t n) noexcept;
  template <class U>
  bool operator==(const huge_allocator<U>&) const noexcept {
    return true;
  }
};

class byte_buffer {
public:
  /// From this size on a buffer is a fresh mapping on huge pages, hence zero-filled;
  /// smaller ones come from operator new, uninitialised. Zeroing one 2 MiB page costs
  /// less than faulting in 64 small ones.
  static constexpr std::size_t mapped_from = std::size_t{256} << 10;

  byte_buffer() = default;
  explicit byte_buffer(std::size_t bytes);
  byte_buffer(byte_buffer&& o) noexcept;
  byte_buffer& operator=(byte_buffer&& o) noexcept;
  byte_buffer(const byte_buffer&) = delete;
  byte_buffer& operator=(const byte_buffer&) = delete;
  ~byte_buffer() { reset(); }

  void reset() noexcept;
  std::byte* data() const { return p_; }
  std::size_t size() const { return size_; }
  explicit operator bool() const { return p_ != nullptr; }

  /// Faults the pages in, here rather than where the buffer is first filled. A write per
  /// page: fresh anonymous memory is zero already, and a read would map the zero page.
  void fault_in();

private:
  std::byte* p_ = nullptr;
  std::size_t size_ = 0, mapped_ = 0;
};

template <class T>
T* huge_allocator<T>::allocate(std::size_t n) {
  if (n > std::size_t(-1) / sizeof(T)) throw std::bad_alloc();
  const std::size_t bytes = n * sizeof(T);
  if (bytes < byte_buffer::mapped_from) return static_cast<T*>(::operator new(bytes));
  return reinterpret_cast<T*>(map_huge(bytes));
}

template <class T>
void huge_allocator<T>::deallocate(T* p, std::size_t n) noexcept {
  const std::size_t bytes = n * sizeof(T);
  if (bytes < byte_buffer::mapped_from)
    ::operator delete(p);
  else
    unmap_huge(reinterpret_cast<std::byte*>(p), bytes);
}

} // namespace wenn
