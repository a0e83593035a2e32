#pragma once
// Private to runfile/src: the HDF5 pieces the run-file writer, its reader and replay
// share. Nothing here is installed or seen outside the run file's sources.
#include "wenn/runfile/run_file.hpp"

#include "vlen_text.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace wenn::h5 {

/// One owned HDF5 identifier, closed with the function that matches its kind.
class handle {
public:
  handle() = default;
  handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  handle(handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  handle& operator=(handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = o.id_;
      close_ = o.close_;
      o.id_ = -1;
    }
    return *this;
  }
  handle(const handle&) = delete;
  handle& operator=(const handle&) = delete;
  ~handle() { reset(); }
  void reset() {
    if (id_ >= 0 && close_) close_(id_);
    id_ = -1;
  }
  hid_t get() const { return id_; }
  /// Gives up ownership, for a caller that closes the id itself and checks the result.
  hid_t release() {
    const hid_t id = id_;
    id_ = -1;
    return id;
  }
  explicit operator bool() const { return id_ >= 0; }

private:
  hid_t id_ = -1;
  herr_t (*close_)(hid_t) = nullptr;
};

/// HDF5's own error stack goes to stderr by default; we report our own one-line errors.
inline void quiet() {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

/// UTF-8 text of a fixed `bytes` (at least 1), NUL-terminated. Not variable-length:
/// reading a variable-length string from a damaged file can overflow the heap inside
/// libhdf5 1.10 (H5HG_read trusts the global heap), so we write none, and read those of
/// older files with our own checked parser (vlen_text.hpp).
inline handle string_type(std::size_t bytes) {
  handle t(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(t.get(), std::max<std::size_t>(bytes, 1));
  H5Tset_strpad(t.get(), H5T_STR_NULLTERM);
  H5Tset_cset(t.get(), H5T_CSET_UTF8);
  return t;
}

/// The size of the file that obj is in, 0 when unknown: no text in it can be longer.
inline hsize_t file_size_of(hid_t obj) {
  handle f(H5Iget_file_id(obj), H5Fclose);
  hsize_t n = 0;
  if (!f || H5Fget_filesize(f.get(), &n) < 0) return 0;
  return n;
}

/// Why the text of type t in dataspace sp, in a file of file_bytes, cannot be read, or
/// nullptr when it is one string: variable-length (then `variable` is set) or of a fixed
/// length that fits the file.
inline const char* text_refusal(hid_t t, hid_t sp, hsize_t file_bytes, bool& variable) {
  if (H5Tget_class(t) != H5T_STRING) return "is not text";
  if (H5Sget_simple_extent_npoints(sp) != 1) return "is not one string";
  variable = H5Tis_variable_str(t) != 0;
  if (variable) return nullptr;
  const std::size_t n = H5Tget_size(t);
  if (n == 0 || n > file_bytes) return "is longer than the file";
  return nullptr;
}

template <class T>
hid_t native();
template <>
inline hid_t native<std::int64_t>() {
  return H5T_NATIVE_INT64;
}
template <>
inline hid_t native<std::int32_t>() {
  return H5T_NATIVE_INT32;
}
template <>
inline hid_t native<std::int8_t>() {
  return H5T_NATIVE_INT8;
}
template <>
inline hid_t native<std::uint8_t>() {
  return H5T_NATIVE_UINT8;
}
template <>
inline hid_t native<double>() {
  return H5T_NATIVE_DOUBLE;
}

/// The native type of a run-file number type (the file holds it little-endian as is).
inline hid_t native(number_type t) {
  switch (t) {
  case number_type::int8:
    return H5T_NATIVE_INT8;
  case number_type::uint8:
    return H5T_NATIVE_UINT8;
  case number_type::int16:
    return H5T_NATIVE_INT16;
  case number_type::uint16:
    return H5T_NATIVE_UINT16;
  case number_type::int32:
    return H5T_NATIVE_INT32;
  case number_type::uint32:
    return H5T_NATIVE_UINT32;
  case number_type::int64:
    return H5T_NATIVE_INT64;
  case number_type::uint64:
    return H5T_NATIVE_UINT64;
  case number_type::float32:
    return H5T_NATIVE_FLOAT;
  case number_type::float64:
    return H5T_NATIVE_DOUBLE;
  }
  return H5T_NATIVE_INT8; // unreachable
}

/// Bytes per value of a number type; no HDF5 call, so any thread may ask.
inline std::size_t size_of(number_type t) {
  switch (t) {
  case number_type::int8:
  case number_type::uint8:
    return 1;
  case number_type::int16:
  case number_type::uint16:
    return 2;
  case number_type::int32:
  case number_type::uint32:
  case number_type::float32:
    return 4;
  default:
    return 8;
  }
}

/// HDF5's registered id of the LZ4 filter (a plugin: Debian's hdf5-filter-plugin).
inline constexpr H5Z_filter_t lz4_filter = 32004;

/// A filter's name for messages: the ones a reader may meet by name, others by id.
inline std::string filter_name(H5Z_filter_t id) {
  switch (id) {
  case H5Z_FILTER_DEFLATE:
    return "deflate";
  case H5Z_FILTER_SHUFFLE:
    return "shuffle";
  case lz4_filter:
    return "LZ4 (filter 32004)";
  default:
    return "filter " + std::to_string(id);
  }
}

/// Whether a path exists below obj, walked link by link (H5Lexists fails on a missing
/// intermediate group).
inline bool exists(hid_t obj, const std::string& path) {
  std::size_t pos = 0;
  while (true) {
    const auto next = path.find('/', pos);
    if (H5Lexists(obj, path.substr(0, next).c_str(), H5P_DEFAULT) <= 0) return false;
    if (next == std::string::npos) return true;
    pos = next + 1;
  }
}

/// Reads the attributes of one object; a missing or malformed one throws
/// run_file_error("<where>: attribute 'NAME' ...") where `where` names file and object.
class attributes {
public:
  attributes(hid_t obj, std::string where) : obj_(obj), where_(std::move(where)) {}

  bool has(const char* a) const { return H5Aexists(obj_, a) > 0; }

  std::string text(const char* a) const {
    handle h = open(a);
    handle t(H5Aget_type(h.get()), H5Tclose);
    handle sp(H5Aget_space(h.get()), H5Sclose);
    if (!t || !sp) fail(a, "cannot be read");
    bool variable = false;
    if (const char* why = text_refusal(t.get(), sp.get(), file_size_of(obj_), variable))
      fail(a, why);
    if (variable) {
      if (auto s = read_vlen_attribute(obj_, a)) return *s;
      fail(a, "is a damaged variable-length string");
    }
    std::string s(H5Tget_size(t.get()), '\0');
    if (H5Aread(h.get(), t.get(), s.data()) < 0) fail(a, "cannot be read");
    return s.substr(0, s.find('\0'));
  }

  template <class T>
  std::vector<T> array(const char* a) const {
    handle h = open(a);
    handle sp(H5Aget_space(h.get()), H5Sclose);
    const hssize_t n = H5Sget_simple_extent_npoints(sp.get());
    std::vector<T> v(static_cast<std::size_t>(std::max<hssize_t>(n, 0)));
    if (H5Aread(h.get(), native<T>(), v.data()) < 0) fail(a, "cannot be read");
    return v;
  }

  template <class T>
  T scalar(const char* a) const {
    const auto v = array<T>(a);
    if (v.size() != 1) fail(a, "is not a scalar");
    return v[0];
  }

  /// The attributes of a /fields/<name> group (docs/RUN_FILE.md).
  field_meta field() const {
    field_meta m;
    m.dims = array<std::int64_t>("dims");
    m.periodic = array<std::uint8_t>("periodic");
    m.neighbourhood = text("neighbourhood");
    m.neighbourhood_order = scalar<std::int64_t>("neighbourhood_order");
    m.mode = text("mode");
    m.threads = scalar<std::int64_t>("threads");
    m.goal = array<std::int64_t>("goal");
    if (has("start")) m.start = array<std::int64_t>("start");
    m.cycles = scalar<std::int64_t>("cycles");
    m.axes = text("axes");
    m.cell_size = array<double>("cell_size");
    m.first_centre = array<double>("first_centre");
    if (has("fixed_theta")) m.fixed_theta = scalar<double>("fixed_theta");
    return m;
  }

private:
  handle open(const char* a) const {
    if (!has(a)) fail(a, "is missing");
    handle h(H5Aopen(obj_, a, H5P_DEFAULT), H5Aclose);
    if (!h) fail(a, "cannot be opened");
    return h;
  }
  [[noreturn]] void fail(const char* a, const char* what) const {
    std::string msg = where_;
    msg += ": attribute '";
    msg += a;
    msg += "' ";
    msg += what;
    throw run_file_error(msg);
  }

  hid_t obj_;
  std::string where_;
};

} // namespace wenn::h5
