#pragma once
// Private to runfile/src: the HDF5 metadata of a run file checked from its bytes, by a
// parser of our own, before libhdf5 opens it. libhdf5 1.10's decoders trust the sizes a
// damaged file states (an attribute message's name, datatype and dataspace sizes, for
// one: a heap overflow under H5Aexists, docs/RELIABILITY.md), and its API offers no way
// to check first; so every structure the reader will make libhdf5 decode is walked here,
// each address and size checked against the file and against the bytes that hold it.
//
// Only the subset of the format wenn's writer produces is accepted: superblock version
// 0 or 1 with 8-byte offsets and lengths, version 1 object headers (and continuation
// blocks), symbol-table groups (v1 B-trees, local heaps, symbol nodes), contiguous,
// compact and v1-B-tree chunked datasets with the deflate, shuffle and LZ4 filters, and
// the datatypes wenn writes (little-endian integers, IEEE floats, fixed- and
// variable-length strings). Anything else is refused, even if valid HDF5.
#include <filesystem>
#include <string>

namespace wenn::h5 {

/// Throws run_file_error "NAME: ..." (one line: what is wrong and where) unless the HDF5
/// metadata of the file at path checks out.
void check_run_file(const std::filesystem::path& path, const std::string& name);

} // namespace wenn::h5
