#pragma once
// Private to runfile/src: variable-length strings, as wenn wrote its text before it wrote
// fixed-length strings, read from the file's bytes by a small parser of our own instead
// of by libhdf5. libhdf5 1.10 trusts the global heap a variable-length string points
// into (H5HG_read copies the heap object's stored size into a buffer of the string's
// stored length, and reads objects past the collection's end), so a damaged file can
// overflow its heap; its API gives no way to check first. Here every length and offset
// is checked against the bytes that hold it and against the file before it is used.
//
// Only the layout wenn's writer produced is parsed: version 1 object headers (with
// continuation blocks) holding the attribute messages, a scalar dataset's contiguous
// data, and version 1 global heap collections. Anything else is "not read".
#include <hdf5.h>

#include <optional>
#include <string>

namespace wenn::h5 {

/// The scalar variable-length string attribute `name` of the object obj, or nullopt
/// when the bytes that hold it do not check out (or are laid out as wenn never wrote).
std::optional<std::string> read_vlen_attribute(hid_t obj, const char* name);

/// The value of the scalar variable-length string dataset ds, or nullopt as above.
std::optional<std::string> read_vlen_dataset(hid_t ds);

} // namespace wenn::h5
