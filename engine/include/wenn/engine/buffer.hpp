#pragma once
// Large memory for the engine: the field's arrays, the event stepper's per-neuron cells
// and the run-file writer's buffers. Large allocations are mapped on 2 MiB-aligned
// transparent huge pages: on a VM a page fault is dear (about 2.8 ms per MB of fresh
// 4 KiB pages here, bench/SCALING.md), and a huge page costs one fault instead of 512.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <new>
#include <span>
#include <type_traits>
#include <utility>

namespace wenn {

/// From this size on an allocation is a fresh mapping on huge pages, hence zero-filled;
/// smaller ones come from operator new, uninitialised. Zeroing one 2 MiB page costs less
/// than faulting in 64 small ones.
inline constexpr std::size_t mapped_from = std::size_t{256} << 10;

/// bytes of fresh, zero-filled memory on 2 MiB-aligned huge pages (rounded up); throws
/// std::bad_alloc. Give it back with unmap_huge(p, the same bytes).
std::byte* map_huge(std::size_t bytes);
void unmap_huge(std::byte* p, std::size_t bytes) noexcept;

/// A std::allocator that puts allocations of mapped_from bytes or more on huge pages.
template <class T>
struct huge_allocator {
  using value_type = T;
  huge_allocator() = default;
  template <class U>
  huge_allocator(const huge_allocator<U>&) noexcept {}
  T* allocate(std::size_t n) {
    if (n > std::size_t(-1) / sizeof(T)) throw std::bad_alloc();
    const std::size_t bytes = n * sizeof(T);
    if (bytes < mapped_from) return static_cast<T*>(::operator new(bytes));
    return reinterpret_cast<T*>(map_huge(bytes));
  }
  void deallocate(T* p, std::size_t n) noexcept {
    const std::size_t bytes = n * sizeof(T);
    if (bytes < mapped_from)
      ::operator delete(p);
    else
      unmap_huge(reinterpret_cast<std::byte*>(p), bytes);
  }
  template <class U>
  bool operator==(const huge_allocator<U>&) const noexcept {
    return true;
  }
};

/// A huge_allocator for arrays of trivial T that start as zeros: allocate() returns
/// zero-filled memory (a fresh mapping is zero already, a small block is cleared), and
/// value-initialising an element writes nothing, so vector(n) touches no page and each
/// page is first touched where it is first filled: writing a fresh page twice, once with
/// the zeros it already holds, costs a fifth of a whole `wenn simulate` (bench/README.md).
/// Only for arrays sized once from empty (vector(n), or resize of an empty one):
/// growing one after shrinking it would keep the old values.
template <class T>
struct zeroed_allocator : huge_allocator<T> {
  static_assert(std::is_trivial_v<T>);
  using value_type = T;
  template <class U>
  struct rebind {
    using other = zeroed_allocator<U>;
  };
  zeroed_allocator() = default;
  template <class U>
  zeroed_allocator(const zeroed_allocator<U>&) noexcept {}
  T* allocate(std::size_t n) {
    T* p = huge_allocator<T>::allocate(n);
    if (n * sizeof(T) < mapped_from) std::memset(static_cast<void*>(p), 0, n * sizeof(T));
    return p;
  }
  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U; // default-initialised: the zero is there already
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
  template <class U>
  bool operator==(const zeroed_allocator<U>&) const noexcept {
    return true;
  }
};

/// An owned block of bytes from huge_allocator (at least 1 byte, so that a buffer of 0
/// bytes still tests true).
class byte_buffer {
public:
  byte_buffer() = default;
  explicit byte_buffer(std::size_t bytes)
      : p_(huge_allocator<std::byte>{}.allocate(std::max<std::size_t>(bytes, 1))), size_(bytes) {}
  byte_buffer(byte_buffer&& o) noexcept
      : p_(std::exchange(o.p_, nullptr)), size_(std::exchange(o.size_, 0)) {}
  byte_buffer& operator=(byte_buffer&& o) noexcept {
    if (this != &o) {
      reset();
      p_ = std::exchange(o.p_, nullptr);
      size_ = std::exchange(o.size_, 0);
    }
    return *this;
  }
  byte_buffer(const byte_buffer&) = delete;
  byte_buffer& operator=(const byte_buffer&) = delete;
  ~byte_buffer() { reset(); }

  void reset() noexcept {
    if (p_) huge_allocator<std::byte>{}.deallocate(p_, std::max<std::size_t>(size_, 1));
    p_ = nullptr;
    size_ = 0;
  }
  std::byte* data() const { return p_; }
  std::size_t size() const { return size_; }
  explicit operator bool() const { return p_ != nullptr; }

  /// Faults the pages in, here rather than where the buffer is first filled. A write per
  /// page: fresh anonymous memory is zero already, and a read would map the zero page.
  void fault_in() {
    for (std::size_t off = 0; off < size_; off += 4096) p_[off] = std::byte{0};
  }

private:
  std::byte* p_ = nullptr;
  std::size_t size_ = 0;
};

/// Sets every value of v to T{}, writing only blocks that hold a non-zero one: a page
/// never written since it was mapped (zeroed_allocator) is only read, and the kernel
/// backs it with its shared zero page instead of allocating and zeroing one for it. For
/// arrays that are then only read: a later write to such a page gets ordinary pages, not
/// a huge one.
template <class T>
void clear_nonzero_blocks(std::span<T> v) {
  constexpr std::size_t block = std::size_t{1} << 14;
  for (std::size_t b = 0; b < v.size(); b += block) {
    const std::size_t e = std::min(v.size(), b + block);
    bool any = false;
    for (std::size_t i = b; i < e; ++i) any |= v[i] != T{}; // no early exit: it vectorises
    if (any)
      std::fill(v.begin() + static_cast<std::ptrdiff_t>(b),
                v.begin() + static_cast<std::ptrdiff_t>(e), T{});
  }
}

} // namespace wenn
