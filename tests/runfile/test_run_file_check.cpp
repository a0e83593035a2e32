// The metadata check before libhdf5 (run_file_check.hpp): every kind of file wenn writes
// passes it, and damaged metadata or LZ4 chunks are read or refused with run_file_error,
// never handed to libhdf5 or the LZ4 plugin to overflow on.
#include "wenn/engine/errors.hpp"
#include "wenn/engine/run.hpp"
#include "wenn/runfile/run_file.hpp"
#include "wenn/sapf/setup.hpp"

#include "../fuzz/read_run_file.hpp"
#include "run_file_test_support.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <utility>
#include <vector>

using namespace wenn;
using wenn::test::meta_for;
using wenn::test::temp_dir;
namespace fs = std::filesystem;

namespace {

// A small event run over random obstacles, its log compressed or not.
void write_small_run(const fs::path& file, wavefront_compression c) {
  const shape s({40, 30});
  std::mt19937 rng(5);
  std::vector<std::uint8_t> occ(static_cast<std::size_t>(s.size()));
  for (auto& o : occ) o = std::bernoulli_distribution(0.1)(rng);
  const index_t goal = s.size() / 2;
  occ[static_cast<std::size_t>(goal)] = 0;
  wenn::test::write_event_run(file, s, occ, goal, c, 1);
}

// The files of every kind this test can reach: the fuzz corpus (fixed- and
// variable-length text, a planning run), the fixtures of older wenn (format 1, a deflated
// occupancy), and runs written now.
std::vector<fs::path> files_wenn_writes(const fs::path& dir) {
  const fs::path src(WENN_SOURCE_DIR);
  std::vector<fs::path> v;
  for (const char* f :
       {"tests/fuzz/corpus/run_file/tiny.h5", "tests/fuzz/corpus/run_file/tiny_vlen.h5",
        "tests/fuzz/corpus/run_file/plan_case1.h5", "tests/runfile/fixtures/format_v1_simulate.h5",
        "tests/runfile/fixtures/format_v1_plan_3d.h5",
        "tests/runfile/fixtures/format_v2_deflated_occupancy.h5"})
    v.push_back(src / f);
  write_small_run(dir / "none.h5", wavefront_compression::none);
  v.push_back(dir / "none.h5");
  if (compression_available(wavefront_compression::lz4)) {
    write_small_run(dir / "lz4.h5", wavefront_compression::lz4);
    v.push_back(dir / "lz4.h5");
  }
  return v;
}

// What the reader offers, each read tried on its own, as the fuzz target reads it:
// throws nothing but run_file_error and input_error, which are counted.
int read_all(const fs::path& file) {
  return wenn::fuzz::read_run_file(file);
}

// The [offset, offset + size) of every dataset's data, contiguous or chunk by chunk: the
// bytes that are not HDF5 metadata. (Damage inside an LZ4 chunk's compressed bytes
// overflows the plugin's decoder, which trusts them: docs/RELIABILITY.md.)
herr_t note_raw(hid_t obj, const char* name, const H5O_info_t* info, void* out) {
  if (info->type != H5O_TYPE_DATASET) return 0;
  auto& raw = *static_cast<std::vector<std::pair<std::uint64_t, std::uint64_t>>*>(out);
  const hid_t ds = H5Dopen2(obj, name, H5P_DEFAULT);
  const haddr_t at = H5Dget_offset(ds);
  if (at != HADDR_UNDEF) raw.emplace_back(at, at + H5Dget_storage_size(ds));
  const hid_t sp = H5Dget_space(ds);
  hsize_t chunks = 0;
  if (at == HADDR_UNDEF && H5Dget_num_chunks(ds, sp, &chunks) >= 0)
    for (hsize_t k = 0; k < chunks; ++k) {
      std::vector<hsize_t> offset(32);
      unsigned mask = 0;
      haddr_t addr = HADDR_UNDEF;
      hsize_t size = 0;
      if (H5Dget_chunk_info(ds, sp, k, offset.data(), &mask, &addr, &size) >= 0)
        raw.emplace_back(addr, addr + size);
    }
  H5Sclose(sp);
  H5Dclose(ds);
  return 0;
}

std::vector<std::size_t> metadata_bytes(const fs::path& file, std::size_t size) {
  std::vector<std::pair<std::uint64_t, std::uint64_t>> raw;
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_GE(H5Ovisit2(f, H5_INDEX_NAME, H5_ITER_INC, note_raw, &raw, H5O_INFO_BASIC), 0);
  H5Fclose(f);
  std::vector<std::size_t> v;
  for (std::size_t i = 0; i < size; ++i)
    if (std::none_of(raw.begin(), raw.end(), [&](auto r) { return r.first <= i && i < r.second; }))
      v.push_back(i);
  return v;
}

std::vector<char> file_bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::vector<char>((std::istreambuf_iterator<char>(in)), {});
}

// `good` with one to four of its bytes at positions `where` changed (a flipped bit, or a
// byte set at random), written to p: the damage both damage tests deal.
void write_damaged(const std::vector<char>& good, const std::vector<std::size_t>& where,
                   std::mt19937& rng, const fs::path& p) {
  std::vector<char> bad = good;
  const int n = std::uniform_int_distribution<int>(1, 4)(rng);
  for (int j = 0; j < n; ++j) {
    const auto at = where[std::uniform_int_distribution<std::size_t>(0, where.size() - 1)(rng)];
    if (rng() % 2)
      bad[at] = static_cast<char>(bad[at] ^ (1 << (rng() % 8)));
    else
      bad[at] = static_cast<char>(rng());
  }
  std::ofstream(p, std::ios::binary | std::ios::trunc)
      .write(bad.data(), static_cast<std::streamsize>(bad.size()));
}

} // namespace

TEST(run_file_check, every_kind_of_file_wenn_writes_passes) {
  const fs::path dir = temp_dir();
  for (const auto& f : files_wenn_writes(dir)) {
    SCOPED_TRACE(f.string());
    const run_file_reader rd(f);
    EXPECT_FALSE(rd.field_names().empty());
  }
}

// The input the run-file fuzzer found (tests/fuzz/regressions/run_file): the attribute
// format_version of the root group states a dataspace of 45320 bytes in its 56-byte
// message, and libhdf5 1.10.8 copies the attribute's data from 45 KB past its buffer.
TEST(run_file_check, attribute_sizes_past_their_message_are_refused) {
  const fs::path f =
      fs::path(WENN_SOURCE_DIR) / "tests/fuzz/regressions/run_file/hdf5_attr_exists_overflow.h5";
  try {
    run_file_reader rd(f);
    FAIL() << "read";
  } catch (const run_file_error& e) {
    EXPECT_EQ(std::string(e.what()),
              f.string() + ": damaged HDF5 metadata: attribute message at 0x340 states a "
                           "dataspace of 45320 bytes in a 56-byte message");
  }
}

namespace {

// `copies` damaged copies of good (write_damaged, with rng): each must be read or refused
// with run_file_error (read_all), never anything else. Returns how many the reader's
// constructor refused.
int damaged_copies_refused(const std::vector<char>& good, const std::vector<std::size_t>& where,
                           std::mt19937& rng, const fs::path& dir, int copies,
                           const std::string& label) {
  int refused = 0;
  for (int k = 0; k < copies; ++k) {
    const fs::path p = dir / "damaged.h5";
    write_damaged(good, where, rng, p);
    SCOPED_TRACE(label + " damage " + std::to_string(k));
    try {
      run_file_reader{p};
    } catch (const run_file_error&) {
      ++refused;
    }
    EXPECT_NO_THROW(read_all(p));
  }
  return refused;
}

} // namespace

// Random damage to the metadata of real run files, with fixed seeds: each damaged file
// is read or refused with run_file_error (or input_error), never anything else; under
// the sanitizers, never a memory error. Without the check, libhdf5 itself overflows
// here (docs/RELIABILITY.md).
TEST(run_file_check, damaged_metadata_is_read_or_refused) {
  const fs::path dir = temp_dir();
  const int per_file = 300;
  std::uint32_t seed = 1;
  int refused_opening = 0, total = 0;
  for (const auto& file : files_wenn_writes(dir)) {
    const std::vector<char> good = file_bytes(file);
    const auto where = metadata_bytes(file, good.size());
    ASSERT_FALSE(where.empty());
    std::mt19937 rng(seed++);
    refused_opening += damaged_copies_refused(good, where, rng, dir, per_file, file.filename());
    total += per_file;
  }
  // Most damage to metadata is seen by the check itself.
  EXPECT_GT(refused_opening, total / 4) << refused_opening << " of " << total;
}

// The LZ4 plugin reads each block's stated size and bytes without comparing them with
// the chunk's: a chunk whose first block claims more bytes than the chunk has is refused
// before libhdf5 hands it to the plugin.
TEST(run_file_check, lz4_blocks_past_their_chunk_are_refused) {
  if (!compression_available(wavefront_compression::lz4))
    GTEST_SKIP() << "no LZ4 plugin (hdf5-filter-plugin)";
  const fs::path dir = temp_dir();
  const fs::path file = dir / "lz4.h5";
  write_small_run(file, wavefront_compression::lz4);
  haddr_t at = HADDR_UNDEF;
  hsize_t size = 0;
  {
    const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    const hid_t ds = H5Dopen2(f, "fields/map/wavefronts/neurons", H5P_DEFAULT);
    const hid_t sp = H5Dget_space(ds);
    hsize_t offset = 0;
    unsigned mask = 0;
    ASSERT_GE(H5Dget_chunk_info(ds, sp, 0, &offset, &mask, &at, &size), 0);
    H5Sclose(sp);
    H5Dclose(ds);
    H5Fclose(f);
  }
  ASSERT_GT(size, 16u);
  {
    std::fstream io(file, std::ios::binary | std::ios::in | std::ios::out);
    io.seekp(static_cast<std::streamoff>(at + 12)); // the first block's compressed size
    const char big[4] = {0x7f, 0, 0, 0};
    io.write(big, 4);
  }
  try {
    run_file_reader rd(file);
    FAIL() << "read";
  } catch (const run_file_error& e) {
    EXPECT_NE(std::string(e.what()).find(": damaged HDF5 metadata: LZ4 chunk at "),
              std::string::npos)
        << e.what();
  }
}

namespace {

// Every byte of the chunks of the LZ4-compressed wavefront log: framing and compressed
// data, as the file holds them.
std::vector<std::size_t> lz4_chunk_bytes(const fs::path& file) {
  std::vector<std::size_t> v;
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  for (const char* name : {"fields/map/wavefronts/neurons", "fields/map/wavefronts/offsets"}) {
    const hid_t ds = H5Dopen2(f, name, H5P_DEFAULT);
    const hid_t sp = H5Dget_space(ds);
    hsize_t chunks = 0;
    EXPECT_GE(H5Dget_num_chunks(ds, sp, &chunks), 0);
    for (hsize_t k = 0; k < chunks; ++k) {
      hsize_t offset = 0, size = 0;
      unsigned mask = 0;
      haddr_t at = HADDR_UNDEF;
      EXPECT_GE(H5Dget_chunk_info(ds, sp, k, &offset, &mask, &at, &size), 0);
      for (hsize_t i = 0; i < size; ++i) v.push_back(static_cast<std::size_t>(at + i));
    }
    H5Sclose(sp);
    H5Dclose(ds);
  }
  H5Fclose(f);
  return v;
}

} // namespace

// Random damage inside the LZ4 chunks of a real run file, fixed seeds: each damaged
// file is read (a changed literal is still a sound block) or refused with
// run_file_error, never a crash; under the sanitizers, never a memory error. Without
// lz4_block_fault the plugin's LZ4_decompress_fast overflows here.
TEST(run_file_check, damaged_lz4_chunks_are_read_or_refused) {
  if (!compression_available(wavefront_compression::lz4))
    GTEST_SKIP() << "no LZ4 plugin (hdf5-filter-plugin)";
  const fs::path dir = temp_dir();
  const fs::path file = dir / "lz4.h5";
  write_small_run(file, wavefront_compression::lz4);
  const std::vector<char> good = file_bytes(file);
  const auto where = lz4_chunk_bytes(file);
  ASSERT_GT(where.size(), 100u);
  int refused = 0, total = 0;
  for (std::uint32_t seed = 1; seed <= 3; ++seed) {
    std::mt19937 rng(seed);
    refused += damaged_copies_refused(good, where, rng, dir, 200, "seed " + std::to_string(seed));
    total += 200;
  }
  // Most damage to compressed bytes breaks the stream, and the check sees it.
  EXPECT_GT(refused, total / 4) << refused << " of " << total;
}
