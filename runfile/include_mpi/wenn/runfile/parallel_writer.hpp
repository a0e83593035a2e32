#pragma once
// A run file written by every rank of an MPI communicator at once, through parallel HDF5
// (MPI-IO): each rank writes the rows of its slab and its part of every wavefront
// collectively into one file, with the layout, names, types and values of the file one
// process writes for the same field (docs/RUN_FILE.md). Only in the MPI build. Like
// run_file_writer it writes under a temporary name (rank 0's `.NAME.PID.tmp`) that
// commit() renames; a writer destroyed without commit() removes it. Every call is
// collective: all ranks make it, with the same arguments but their own part.
#include "wenn/mpi/communicator.hpp"
#include "wenn/runfile/run_file.hpp"

#include <cstddef>
#include <filesystem>
#include <memory>
#include <span>
#include <string>

namespace wenn {

/// One rank's rows of a field: the neurons [first, first + count) of the whole.
struct field_rows {
  index_t first = 0;
  index_t count = 0;
};

/// A rank's parts of some wavefronts, handed over together: the entries one after the
/// other, whole-field indices, uint32 when the field has at most 2^32 neurons (what the
/// file stores; narrow_wavefront_indices) else int64; and for each part, where it lies
/// in the whole log and how long it is.
struct wavefront_pieces {
  std::span<const std::byte> neurons;
  std::span<const index_t> placed, lengths;
};

class parallel_run_file_writer {
public:
  /// Creates the file (collectively, MPI-IO) with the root attributes; input_error where
  /// rank 0 cannot create it.
  parallel_run_file_writer(const std::filesystem::path& path, const std::string& command_line,
                           const mpi::communicator& comm);
  /// Without commit(): removes the temporary file (no collective call: a rank may be
  /// here alone, on its way to ending the world).
  ~parallel_run_file_writer();
  parallel_run_file_writer(const parallel_run_file_writer&) = delete;
  parallel_run_file_writer& operator=(const parallel_run_file_writer&) = delete;

  /// Field `name` begun (one field at a time): its group, its attributes but `cycles`, and
  /// every rank's rows of its occupancy (`occupancy`, rows.count values).
  void begin_field(const std::string& name, const field_meta& meta, field_rows rows,
                   std::span<const std::uint8_t> occupancy);
  /// The field's wavefront log grows to `total` entries (the same on every rank), each
  /// rank's pieces written where they lie: the log goes to the file as the run goes, so
  /// that no rank holds it.
  void append_wavefronts(const wavefront_pieces& pieces, index_t total);
  /// The field's end: `cycles`, the log's offsets (cycles + 1, the same on every rank)
  /// and every rank's rows of `activation` and `weights` (in the encoding's types).
  void finish_field(index_t cycles, std::span<const index_t> offsets,
                    std::span<const std::byte> activation, std::span<const std::byte> weights);

  /// Closes the file and renames it to the path asked for.
  void commit();

  const std::filesystem::path& temporary_path() const;

private:
  struct impl;
  std::unique_ptr<impl> impl_;
};

} // namespace wenn
