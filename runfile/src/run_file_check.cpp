// The run file's HDF5 metadata checked from its bytes (run_file_check.hpp): the walk,
// reading the file, and the superblock. The other sections are in run_file_check_*.cpp
// (run_file_check_detail.hpp lists them).
#include "run_file_check.hpp"

#include "run_file_check_detail.hpp"

#include <cstring>

namespace wenn::h5::metadata {

void checker::read_into(bytes& b, u64 addr, u64 n, const char* what) const {
  if (addr == undefined || addr > eof_ || n > eof_ - addr)
    damaged(std::string(what) + " at " + hex(addr) + " of " + std::to_string(n) +
            " bytes lies outside the file's " + std::to_string(eof_) + " bytes");
  b.resize(static_cast<std::size_t>(n));
  std::size_t got = 0;
  while (got < b.size()) {
    const ssize_t r = ::pread(fd_, b.data() + got, b.size() - got, static_cast<off_t>(addr + got));
    if (r <= 0) damaged(std::string("cannot read ") + what + " at " + hex(addr));
    got += static_cast<std::size_t>(r);
  }
}

void checker::superblock() {
  static constexpr std::uint8_t signature[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
  bytes b(std::min<u64>(size_, 8));
  if (size_ >= 8) b = read(0, 8, "signature");
  if (b.size() < 8 || std::memcmp(b.data(), signature, 8) != 0) {
    // libhdf5 also looks after a user block (512, 1024, ... bytes); wenn writes none.
    for (u64 at = 512; at <= size_ - std::min<u64>(size_, 8); at *= 2)
      if (read(at, 8, "signature") == bytes(signature, signature + 8))
        foreign("a user block of " + std::to_string(at) + " bytes before the superblock");
    throw run_file_error(name_ + ": not an HDF5 file (or truncated)");
  }
  if (size_ < 24) throw run_file_error(name_ + ": not an HDF5 file (or truncated)");
  b = read(0, 24, "superblock");
  const unsigned version = b[8];
  if (version > 1)
    foreign("superblock version " + std::to_string(version) + " (wenn writes version 0)");
  if (b[9] != 0 || b[10] != 0 || b[12] != 0)
    foreign("superblock free-space, root entry or shared-message version not 0");
  if (b[13] != O || b[14] != L)
    foreign("offsets of " + std::to_string(b[13]) + " and lengths of " + std::to_string(b[14]) +
            " bytes (wenn writes 8 and 8)");
  leaf_k_ = le(&b[16], 2);
  group_k_ = le(&b[18], 2);
  u64 p = 24;
  if (version == 1) {
    if (size_ < 28) throw run_file_error(name_ + ": not an HDF5 file (or truncated)");
    chunk_k_ = le(read(24, 4, "superblock").data(), 2);
    p = 28;
  }
  // Base address, free space, end of file, driver block; then the root's entry.
  const u64 rest = 4 * O + entry_size;
  if (size_ - std::min(size_, p) < rest)
    throw run_file_error(name_ + ": not an HDF5 file (or truncated)");
  b = read(p, rest, "superblock");
  if (leaf_k_ == 0 || group_k_ == 0 || chunk_k_ == 0 || leaf_k_ > 1024 || group_k_ > 1024 ||
      chunk_k_ > 1024)
    damaged("B-tree K values " + std::to_string(leaf_k_) + ", " + std::to_string(group_k_) + ", " +
            std::to_string(chunk_k_) + " (each 1 to 1024)");
  if (le(&b[0], O) != 0) foreign("a base address of " + hex(le(&b[0], O)));
  if (le(&b[O], O) != undefined) foreign("a free-space block");
  const u64 eof = le(&b[2 * O], O);
  if (le(&b[3 * O], O) != undefined) foreign("a file driver information block");
  if (eof > size_)
    throw run_file_error(name_ + ": truncated: its superblock says " + std::to_string(eof) +
                         " bytes, the file has " + std::to_string(size_) +
                         " (cannot open as HDF5)");
  eof_ = eof;
  entry(&b[4 * O], p + 4 * O, nullptr, 0);
}

} // namespace wenn::h5::metadata

namespace wenn::h5 {

void check_run_file(const std::filesystem::path& path, const std::string& name) {
  metadata::checker c(path, name);
  c.run();
}

} // namespace wenn::h5
