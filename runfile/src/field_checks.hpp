#pragma once
// Private to runfile/src: the checks every reader of a /fields/<name> group makes before
// it trusts the group (run_file_reader, which reads whole arrays, and field_log_reader,
// which reads the wavefront log in slices), so both refuse a damaged file with the same
// one-line run_file_error naming the file and the field.
#include "hdf5_detail.hpp"

#include "wenn/engine/shape.hpp"
#include "wenn/runfile/run_file.hpp"

#include <hdf5.h>

#include <optional>
#include <span>
#include <string>
#include <vector>

namespace wenn::h5 {

class field_checks {
public:
  /// file: the run file's name; field: the field's name; version: the file's format
  /// version, which says what the group must hold.
  field_checks(std::string file, const std::string& field, std::int64_t version);

  /// "/fields/<name>".
  const std::string& where() const { return where_; }

  /// Throws run_file_error("<file>: /fields/<name><what>").
  [[noreturn]] void fail(const std::string& what) const;

  /// The group's attributes, read with errors naming file and field, and its encoding:
  /// the weight_encoding attribute (version 2; version 1 is SAPF's), the types of
  /// activation and weights, and for dense weights their last axis.
  field_meta read_meta(hid_t group) const;

  /// The field is stored as `want` (its connectivity: any when 0), else a failure naming
  /// both.
  void check_encoding(const field_encoding& want, const field_encoding& got) const;

  /// The run-file number type a dataset holds, if it is one.
  static std::optional<number_type> stored_type(hid_t ds);

  /// The neuron count of m.dims: at least one axis, each >= 1, at most 2^40 neurons.
  index_t size_of(const field_meta& m) const;

  /// Dataset `path` below the group, which must exist and open.
  handle open_dataset(hid_t group, const std::string& path) const;

  /// The extent of a dataset, one entry per axis.
  static std::vector<hsize_t> extent(hid_t ds);

  /// Dataset ds (named what) has the shape of m.dims.
  void check_shape(hid_t ds, const field_meta& m, const char* what) const;

  /// The weights dataset has the shape m.encoding says: dims, with the connectivity as
  /// a last axis for dense weights.
  void check_weights_shape(hid_t ds, const field_meta& m) const;

  /// The wavefront log's datasets: both 1-D integers, offsets of C + 1 entries (C =
  /// m.cycles >= 0). Returns M, the number of logged neurons.
  index_t check_log_extents(hid_t neurons, hid_t offsets, const field_meta& m) const;

  /// offsets[0] = 0 and offsets[C] = M.
  void check_offset_ends(index_t first, index_t last, index_t logged) const;

  /// Offsets first_k, first_k + 1, ... (v) within [0, M] and ascending.
  void check_offsets(std::span<const index_t> v, index_t first_k, index_t logged) const;

  /// Every logged neuron in [0, size).
  void check_neurons(std::span<const index_t> v, index_t size) const;

  /// n, the weights per neuron of the field m describes (its dims, periodic axes and
  /// neighbourhood order), each attribute checked.
  int connectivity_of(const field_meta& m) const;

  /// An adapted-slot field's weights as stored (int8 slots in version 1 and 2,
  /// uint8/uint16 connections since 3), count values at in, as connections into out (0
  /// for none, k for i_k), each checked against the connectivity.
  void to_connections(number_type stored, const void* in, std::size_t count, std::uint16_t* out,
                      int connectivity) const;

private:
  std::string file_, where_;
  std::int64_t version_;
};

} // namespace wenn::h5
