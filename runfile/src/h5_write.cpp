#include "h5_write.hpp"

#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <system_error>

namespace wenn::h5 {
namespace {

// HDF5 records a failed system call on its error stack as "..., errno = N, error
// message = '...'", a format its H5Eprivate.h promises to keep for callers that read it.
herr_t find_errno(unsigned, const H5E_error2_t* e, void* found) {
  const char* p = e->desc ? std::strstr(e->desc, ", errno = ") : nullptr;
  if (!p) return 0;
  const int n = std::atoi(p + std::strlen(", errno = "));
  if (n <= 0) return 0;
  *static_cast<int*>(found) = n;
  return 1;
}

[[noreturn]] void fail(const std::string& what) {
  int err = 0;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, find_errno, &err);
  // Read, the stack is emptied: its entries are heap strings that no later call may
  // clear (a failed write is often the writer thread's last HDF5 call but for closes).
  H5Eclear2(H5E_DEFAULT);
  if (err != 0) throw system_failure(what, err);
  throw std::runtime_error("HDF5: " + what);
}

} // namespace

system_failure::system_failure(const std::string& what, int error_number)
    : std::runtime_error("HDF5: " + what + ": " + std::system_category().message(error_number)),
      errno_(error_number) {}

hid_t check(hid_t id, const std::string& what) {
  if (id < 0) fail(what);
  return id;
}

void check(herr_t e, const std::string& what) {
  if (e < 0) fail(what);
}

handle group(hid_t parent, const std::string& path) {
  handle lcpl(check(H5Pcreate(H5P_LINK_CREATE), "lcpl"), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  return {check(H5Gcreate2(parent, path.c_str(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT),
                "create group " + path),
          H5Gclose};
}

handle open_or_create_group(hid_t parent, const std::string& path) {
  if (exists(parent, path))
    return {check(H5Gopen2(parent, path.c_str(), H5P_DEFAULT), "open group " + path), H5Gclose};
  return group(parent, path);
}

void attr_string(hid_t obj, const char* name, const std::string& value) {
  handle t = string_type(value.size() + 1);
  handle sp(H5Screate(H5S_SCALAR), H5Sclose);
  handle a(check(H5Acreate2(obj, name, t.get(), sp.get(), H5P_DEFAULT, H5P_DEFAULT), name),
           H5Aclose);
  check(H5Awrite(a.get(), t.get(), value.c_str()), name);
}

hsize_t product(std::span<const hsize_t> dims) {
  hsize_t n = 1;
  for (auto d : dims) n *= d;
  return n;
}

std::vector<hsize_t> compressed_chunk(std::span<const hsize_t> dims, std::size_t elem_size) {
  std::vector<hsize_t> chunk(dims.begin(), dims.end());
  hsize_t sz = product(dims) * elem_size;
  for (std::size_t a = 0; a < chunk.size() && sz > (1u << 20); ++a) {
    while (chunk[a] > 1 && sz > (1u << 20)) {
      const hsize_t before = chunk[a];
      chunk[a] = (chunk[a] + 1) / 2;
      sz = sz / before * chunk[a];
    }
  }
  return chunk;
}

handle create_dataset(hid_t parent, const char* name, hid_t type, std::span<const hsize_t> dims,
                      hid_t dcpl) {
  handle sp(check(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), "space"),
            H5Sclose);
  return {check(H5Dcreate2(parent, name, type, sp.get(), H5P_DEFAULT, dcpl, H5P_DEFAULT), name),
          H5Dclose};
}

void close_checked(handle& h, const char* what) {
  if (h) check(H5Dclose(h.release()), what);
}

} // namespace wenn::h5
