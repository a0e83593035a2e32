#pragma once
// Large scratch memory for the engine: the event stepper's per-neuron cells and the
// run-file writer's buffers. Large buffers are mapped on 2 MiB-aligned transparent huge
// pages: on a VM a page fault is dear (about 2.8 ms per MB of fresh 4 KiB pages here,
// bench/SCALING.md), and a huge page costs one fault instead of 512.
#include <cstddef>
#include <cstdint>

namespace wenn {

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

} // namespace wenn
