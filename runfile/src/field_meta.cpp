#include "wenn/engine/neighbourhood.hpp"
#include "wenn/runfile/run_file.hpp"

#include <sstream>

namespace wenn {

field_meta make_field_meta(const shape& s, int k, const std::string& mode, int threads,
                           index_t goal, const std::string& axes) {
  field_meta m;
  m.dims = s.dims();
  for (int a = 0; a < s.rank(); ++a) m.periodic.push_back(s.periodic(a) ? 1 : 0);
  const neighbourhood hood(s, k);
  m.neighbourhood = hood.describe();
  m.neighbourhood_order = k;
  // SAPF's encoding, its connections as wide as the neighbourhood needs.
  m.encoding.weight = connection_bytes(hood.size()) == 1 ? number_type::uint8 : number_type::uint16;
  m.mode = mode;
  m.threads = threads;
  m.goal.resize(static_cast<std::size_t>(s.rank()));
  s.coords(goal, m.goal);
  m.axes = axes;
  m.cell_size.assign(static_cast<std::size_t>(s.rank()), 1.0);
  m.first_centre.assign(static_cast<std::size_t>(s.rank()), 0.5);
  return m;
}

shape grid_of(const field_meta& m) {
  std::vector<bool> wrap;
  for (const auto p : m.periodic) wrap.push_back(p != 0);
  return shape(m.dims, wrap);
}

int connectivity_of(const field_meta& m) {
  return neighbourhood(grid_of(m), static_cast<int>(m.neighbourhood_order)).size();
}

std::string axes_text(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) {
    if (!s.empty()) s += ',';
    s += n;
  }
  return s;
}

std::string numbered_axes(int rank) {
  std::string s;
  for (int a = 0; a < rank; ++a) {
    if (a) s += ',';
    s += 'a';
    s += std::to_string(a);
  }
  return s;
}

std::string grid_axes(int rank, bool theta) {
  if (rank == 2) return "x,y";
  if (rank == 3 && theta) return "x,y,theta";
  return numbered_axes(rank);
}

namespace {
std::vector<std::string> split_axes(const std::string& axes) {
  std::vector<std::string> v;
  std::stringstream ss(axes);
  for (std::string a; std::getline(ss, a, ',');) v.push_back(a);
  return v;
}
} // namespace

std::vector<std::string> axis_names(const field_meta& m) {
  std::vector<std::string> v = split_axes(m.axes);
  if (v.size() != m.dims.size()) v = split_axes(numbered_axes(static_cast<int>(m.dims.size())));
  return v;
}

std::string dims_text(std::span<const std::int64_t> dims) {
  std::string s;
  for (const auto d : dims) {
    if (!s.empty()) s += " x ";
    s += std::to_string(d);
  }
  return s;
}

std::string dims_text(const field_meta& m) {
  return dims_text(m.dims);
}

} // namespace wenn

namespace wenn {

const char* to_string(number_type t) {
  switch (t) {
  case number_type::int8:
    return "int8";
  case number_type::uint8:
    return "uint8";
  case number_type::int16:
    return "int16";
  case number_type::uint16:
    return "uint16";
  case number_type::int32:
    return "int32";
  case number_type::uint32:
    return "uint32";
  case number_type::int64:
    return "int64";
  case number_type::uint64:
    return "uint64";
  case number_type::float32:
    return "float32";
  case number_type::float64:
    return "float64";
  }
  return "?";
}

const char* to_string(wavefront_compression c) {
  return c == wavefront_compression::lz4 ? "lz4" : "none";
}

std::optional<wavefront_compression> parse_wavefront_compression(const std::string& s) {
  if (s == "none") return wavefront_compression::none;
  if (s == "lz4") return wavefront_compression::lz4;
  return std::nullopt;
}

const char* to_string(weight_encoding e) {
  return e == weight_encoding::dense ? "dense" : "adapted_slot";
}

std::string to_string(const field_encoding& e) {
  std::string s = to_string(e.activation);
  s += " activations and ";
  if (e.weights == weight_encoding::adapted_slot)
    return s + "adapted slots (" + to_string(e.weight) + ")";
  s += "dense weights (";
  s += to_string(e.weight);
  if (e.connectivity > 0) s += ", " + std::to_string(e.connectivity) + " per neuron";
  return s + ")";
}

} // namespace wenn
