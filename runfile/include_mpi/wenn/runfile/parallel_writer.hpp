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

/// One rank's part of a field: the rows it owns, which are the neurons [first, first +
/// count) of the whole, and its part of every wavefront.
struct field_part {
  index_t first = 0;
  index_t count = 0;
  std::span<const std::uint8_t> occupancy; ///< count values
  std::span<const std::byte> activation;   ///< count values of the encoding's activation type
  std::span<const std::byte> weights;      ///< count neurons' weights in the encoding's type
  /// Its parts of the wavefronts one after the other, whole-field indices: uint32 when
  /// the field has at most 2^32 neurons (what the file stores), else int64.
  std::span<const std::byte> neurons;
  /// For each wavefront k, where its part lies in the whole log, and how long it is.
  std::span<const index_t> placed, lengths;
  /// The whole log's offsets (C + 1 of them), the same on every rank.
  std::span<const index_t> offsets;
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

  /// Field `name`: its group, attributes (meta, cycles included) and datasets, every
  /// rank's part written where it belongs.
  void write_field(const std::string& name, const field_meta& meta, const field_part& part);

  /// Closes the file and renames it to the path asked for.
  void commit();

  const std::filesystem::path& temporary_path() const;

private:
  struct impl;
  std::unique_ptr<impl> impl_;
};

/// Whether a field of `neurons` neurons stores its wavefront indices as uint32.
bool narrow_wavefront_indices(index_t neurons);

} // namespace wenn
