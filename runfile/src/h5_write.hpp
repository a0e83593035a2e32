#pragma once
// Private to runfile/src: the HDF5 calls the run-file writer makes, each checked: a
// failure throws std::runtime_error("HDF5: <what>"), or system_failure when a system call
// failed under it, which the writer thread keeps for the caller's next call.
#include "hdf5_detail.hpp"

#include <hdf5.h>

#include <cstddef>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace wenn::h5 {

/// A failed HDF5 call whose cause was a failed system call, such as a write refused by a
/// full disk (ENOSPC) or a file size limit (EFBIG); the writer names the file and says
/// why in the system's words.
class system_failure : public std::runtime_error {
public:
  system_failure(const std::string& what, int error_number);
  int error_number() const { return errno_; }

private:
  int errno_;
};

hid_t check(hid_t id, const std::string& what);
void check(herr_t e, const std::string& what);

/// The group at path below parent, intermediate groups created.
handle group(hid_t parent, const std::string& path);
handle open_or_create_group(hid_t parent, const std::string& path);

void attr_string(hid_t obj, const char* name, const std::string& value);

template <class T>
void attr_array(hid_t obj, const char* name, std::span<const T> v) {
  const hsize_t n = v.size();
  handle sp(H5Screate_simple(1, &n, nullptr), H5Sclose);
  handle a(check(H5Acreate2(obj, name, native<T>(), sp.get(), H5P_DEFAULT, H5P_DEFAULT), name),
           H5Aclose);
  check(H5Awrite(a.get(), native<T>(), v.data()), name);
}

template <class T>
void attr_scalar(hid_t obj, const char* name, T v) {
  handle sp(H5Screate(H5S_SCALAR), H5Sclose);
  handle a(check(H5Acreate2(obj, name, native<T>(), sp.get(), H5P_DEFAULT, H5P_DEFAULT), name),
           H5Aclose);
  check(H5Awrite(a.get(), native<T>(), &v), name);
}

hsize_t product(std::span<const hsize_t> dims);

/// Chunks of about 1 MiB along the leading axes; occupancy, mostly runs of 0 and 1,
/// compresses well.
std::vector<hsize_t> compressed_chunk(std::span<const hsize_t> dims, std::size_t elem_size);

/// Compression pays only above this many elements; smaller arrays are stored contiguous.
inline constexpr hsize_t compress_above = 4096;

handle create_dataset(hid_t parent, const char* name, hid_t type, std::span<const hsize_t> dims,
                      hid_t dcpl);

/// A small array written whole, contiguous (large ones go block by block, the occupancy
/// compressed: see the writer's create_field).
template <class T>
handle dataset(hid_t parent, const char* name, std::span<const hsize_t> dims, const T* data) {
  handle ds = create_dataset(parent, name, native<T>(), dims, H5P_DEFAULT);
  if (product(dims) > 0)
    check(H5Dwrite(ds.get(), native<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data), name);
  return ds;
}

/// Closes a dataset and reports a failure: closing is where HDF5 flushes what it cached
/// (the last compressed chunk), so a full disk may show only here.
void close_checked(handle& h, const char* what);

} // namespace wenn::h5
