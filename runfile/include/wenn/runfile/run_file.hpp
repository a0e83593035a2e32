#pragma once
// The HDF5 run file (docs/RUN_FILE.md): a public format. The writer streams wavefronts
// into the file while the field runs and writes under a temporary name in the target's
// folder, renamed only by commit(): a run that fails or is killed leaves no file under
// the name asked for. The reader is what tests and replay use.
// No HDF5 type appears here.
//
// Threads: a run_file_writer owns one thread that makes all its HDF5 calls (compression
// and disk writes included) once the file is open. The calls below copy what they are
// given and queue it, so nothing handed over needs to outlive the call (but for
// on_wavefront_in_place, which says what it needs); an HDF5 or disk
// failure on that thread is thrown by the caller's next on_wavefront, finish, begin_field,
// write_scenario, write_array or commit. A writer and its field writers are used from one
// thread at a time.
#include "wenn/engine/errors.hpp"
#include "wenn/engine/field.hpp"
#include "wenn/engine/recorder.hpp"
#include "wenn/runfile/storage.hpp"

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace wenn {

/// The version the writer writes: 3 stores a one-hot field's weights as its connections
/// (uint8 or uint16: 0 for none, k for neighbour i_k); 2 declared each field's weight
/// encoding, stored activations in the model's type and wavefront indices as uint32
/// when they fit.
inline constexpr std::int64_t run_file_format_version = 3;

/// Whether a field of `neurons` neurons stores its wavefront indices as uint32 (every
/// index fits: half the bytes of the log, which is most of a large file; docs/RUN_FILE.md)
/// rather than int64. The writers and the in-memory log (tools::reserved_log) all follow it.
constexpr bool narrow_wavefront_indices(std::int64_t neurons) {
  return neurons <= std::int64_t{1} << 32;
}
/// The oldest version the readers still read (1: SAPF's encoding, int64 indices).
inline constexpr std::int64_t run_file_oldest_version = 1;

/// The number types of the run file's arrays, by their names in docs/RUN_FILE.md.
enum class number_type {
  int8,
  uint8,
  int16,
  uint16,
  int32,
  uint32,
  int64,
  uint64,
  float32,
  float64
};
const char* to_string(number_type t);
const char* to_string(weight_encoding e);

/// The number type of a value `bytes` wide, floating point or integer (signed or not);
/// nothing for a width no number type has. The one mapping both the writer (from a C++
/// type) and the reader (from a stored HDF5 type) use.
constexpr std::optional<number_type> number_type_for(bool floating, bool is_signed,
                                                     std::size_t bytes) {
  if (floating) {
    if (bytes == 4) return number_type::float32;
    if (bytes == 8) return number_type::float64;
    return std::nullopt;
  }
  switch (bytes) {
  case 1:
    return is_signed ? number_type::int8 : number_type::uint8;
  case 2:
    return is_signed ? number_type::int16 : number_type::uint16;
  case 4:
    return is_signed ? number_type::int32 : number_type::uint32;
  case 8:
    return is_signed ? number_type::int64 : number_type::uint64;
  default:
    return std::nullopt;
  }
}

template <run_file_number T>
constexpr number_type number_type_of() {
  return *number_type_for(std::is_floating_point_v<T>, std::is_signed_v<T>, sizeof(T));
}

/// How a field's activations and weights are stored: what a model declares
/// (encoding_of), or what a reader found in the file.
struct field_encoding {
  weight_encoding weights = weight_encoding::adapted_slot;
  number_type activation = number_type::int32;
  /// For adapted slots the connections' type: uint8 or uint16 by the connectivity
  /// (connection_bytes), int8 slots in files of version 1 and 2; for dense weights the
  /// model's weight_type.
  number_type weight = number_type::uint8;
  /// Dense weights per neuron, the weights array's last axis; 0 for adapted slots.
  int connectivity = 0;
  bool operator==(const field_encoding&) const = default;
};
/// E.g. "int32 activations and dense weights (uint8, 4 per neuron)", for messages.
std::string to_string(const field_encoding& e);

/// Model M's encoding for a field of n weights per neuron. The default field_encoding
/// is SAPF's: int32 activations, adapted slots.
template <recordable_model M>
field_encoding encoding_of(int n) {
  using S = run_file_storage<M>;
  field_encoding e;
  e.weights = S::weights;
  e.activation = number_type_of<typename S::activation_type>();
  if constexpr (S::weights == weight_encoding::dense) {
    e.weight = number_type_of<typename S::weight_type>();
    e.connectivity = n;
  } else {
    e.weight = connection_bytes(n) == 1 ? number_type::uint8 : number_type::uint16;
  }
  return e;
}
template <recordable_model M>
field_encoding encoding_of(const field<M>& f) {
  return encoding_of<M>(f.connectivity());
}

/// A problem with a run file being read: missing, not ours, of another version, or
/// truncated. The message names the file.
class run_file_error : public error {
public:
  explicit run_file_error(const std::string& what) : error(error_kind::run_file, what) {}
};

/// A run file that could not be written: the system refused a write (a full disk, a file
/// size limit). The message is "cannot write PATH: REASON", REASON the system's own
/// words ("No space left on device", "File too large"). Thrown by the writer's calls as
/// any writer failure is; the temporary file is removed with the writer.
class run_file_write_error : public error {
public:
  explicit run_file_write_error(const std::string& what) : error(error_kind::write, what) {}
};

/// The attributes of /fields/<name>.
struct field_meta {
  std::vector<std::int64_t> dims;
  std::vector<std::uint8_t> periodic;
  std::string neighbourhood; ///< text, e.g. "k<=1"
  std::int64_t neighbourhood_order = 1;
  std::string mode; ///< "sweep" or "event"
  std::int64_t threads = 1;
  std::vector<std::int64_t> goal;
  std::optional<std::vector<std::int64_t>> start;
  std::int64_t cycles = 0; ///< number of wavefronts
  std::string axes;        ///< e.g. "x,y" or "x,y,theta"
  std::vector<double> cell_size;
  std::vector<double> first_centre;
  /// The one orientation of a 2-D planning field (radians), when it has one.
  std::optional<double> fixed_theta;
  /// How activation and weights are stored (the attribute weight_encoding and the two
  /// arrays' types); the default is SAPF's.
  field_encoding encoding;
};

/// The attributes of a field on grid s with neighbourhood order k, run by stepper `mode`
/// ("sweep" or "event") on `threads` threads from the goal neuron `goal` (a linear
/// index): dims, periodic, neighbourhood (text and order), mode, threads, goal (as
/// coordinates) and axes (comma separated, one name per axis). World units are left as
/// unit cells (cell_size 1, first_centre 0.5); start, cycles and fixed_theta unset; the
/// encoding SAPF's (set meta.encoding = encoding_of(f) for another model).
field_meta make_field_meta(const shape& s, int k, const std::string& mode, int threads,
                           index_t goal, const std::string& axes);

/// The grid a field's attributes describe: its dims, with the axes `periodic` marks
/// wrapping (what shape's constructor refuses, it refuses).
shape grid_of(const field_meta& m);
/// n, the weights per neuron of that grid at the field's neighbourhood_order.
int connectivity_of(const field_meta& m);

/// The axes attribute from one name per axis: "x,y,theta". axis_names is its inverse.
std::string axes_text(const std::vector<std::string>& names);

/// "a0,a1,...": the axes of a field whose axes have no names of their own.
std::string numbered_axes(int rank);

/// The axes of a field over a grid of `rank` axes: "x,y" in 2-D (a map's columns and
/// rows, or a planner's fixed-orientation field), "x,y,theta" in 3-D when `theta` (a
/// planner's C-space), numbered_axes otherwise.
std::string grid_axes(int rank, bool theta = false);

/// The names of m.axes, or numbered_axes when they do not fit the rank of m.dims.
std::vector<std::string> axis_names(const field_meta& m);

/// The extents as text, e.g. "61 x 47".
std::string dims_text(std::span<const std::int64_t> dims);
/// m.dims as text.
std::string dims_text(const field_meta& m);

/// How the writer stores each field's wavefront log (wavefronts/neurons and offsets):
/// raw, or chunked through HDF5's byte shuffle and the LZ4 filter (32004), a plugin that
/// Debian's hdf5-filter-plugin installs where libhdf5 looks by default. The datasets'
/// own filter pipelines say what was applied, so readers need the plugin and nothing
/// else (docs/RUN_FILE.md, "Compression").
enum class wavefront_compression { none, lz4 };
const char* to_string(wavefront_compression c);
/// "none" or "lz4".
std::optional<wavefront_compression> parse_wavefront_compression(const std::string& s);
/// Whether this process's HDF5 can apply c, loading its plugin if need be (none: always).
bool compression_available(wavefront_compression c);

/// How a run file is written (not what it holds: a reader sees the same data).
struct run_file_options {
  wavefront_compression compression = wavefront_compression::none;
};

/// The name a run file `path` is written under until it is complete, by process `pid`:
/// `.NAME.PID.tmp` in the same folder.
std::filesystem::path temporary_path_for(const std::filesystem::path& path, std::int64_t pid);

class run_file_writer {
public:
  /// Opens <folder of path>/.<name>.<pid>.tmp for writing and records the root
  /// attributes (format_version, wenn_version, command_line). A compression whose HDF5
  /// plugin cannot be loaded is an input_error (one line, naming the package), before any
  /// file is made.
  run_file_writer(const std::filesystem::path& path, const std::string& command_line,
                  run_file_options options = {});
  /// Without commit(): stops the writer thread, closes and deletes the temporary file.
  /// Never throws.
  ~run_file_writer();
  run_file_writer(const run_file_writer&) = delete;
  run_file_writer& operator=(const run_file_writer&) = delete;

  /// /scenario, the scenario text verbatim.
  void write_scenario(const std::string& text);

  /// A field being written: take it as the run's wavefront sink, then finish() it.
  class field_writer : public wavefront_sink {
  public:
    ~field_writer() override;
    /// Copies the wavefront into a buffer; full buffers (4 MiB) go to the writer thread.
    /// Waits only when that thread is far behind (32 to 64 MiB queued for it).
    void on_wavefront(std::span<const index_t> neurons) override;
    /// The same without the copy, for a caller that keeps the run's wavefronts in memory
    /// anyway (a log of its own): the writer thread reads `neurons` where they are, so
    /// they must stay valid and unchanged until commit() or the writer's destruction.
    /// Wavefronts adjacent in memory are written in batches of the same size as copied
    /// ones, so the file is the same.
    void on_wavefront_in_place(std::span<const index_t> neurons);
    /// The same for a log that keeps them as uint32, as the file stores them in a field of
    /// at most 2^32 neurons (logic_error for a larger field): written as they are. One
    /// field's wavefronts come one way or the other, not both.
    void on_wavefront_in_place(std::span<const std::uint32_t> neurons);
    /// The equilibrium arrays and the cycles attribute; meta.cycles is taken from the
    /// number of wavefronts received. Each array is made block by block into the writer's
    /// buffers: fill(first, n, out) writes the values of neurons [first, first + n) to
    /// out, in the types of the field's encoding (dense weights: n * connectivity values,
    /// neuron-major as field::weights()). No whole array need exist: finish_field
    /// computes a field's adapted slots straight into the buffers.
    using array_fill = std::function<void(index_t first, index_t n, void* out)>;
    void finish(const array_fill& activation, const array_fill& weights);
    /// The same from whole arrays (one value per neuron), for SAPF's encoding only: int32
    /// activations and connections (0 for none, k for i_k; each must fit the field's
    /// connection type). They are copied as the writer thread writes them, and need not
    /// outlive the call.
    void finish(std::span<const std::int32_t> activation,
                std::span<const std::uint16_t> connections);
    /// The encoding the field was begun with (its meta.encoding).
    const field_encoding& encoding() const;

  private:
    friend class run_file_writer;
    struct impl;
    explicit field_writer(std::unique_ptr<impl> p);
    std::unique_ptr<impl> impl_;
  };

  /// Creates /fields/<name> with its attributes and occupancy (C-order over meta.dims,
  /// one value per neuron; copied, and compressed by the writer thread during the run).
  field_writer& begin_field(const std::string& name, const field_meta& meta,
                            std::span<const std::uint8_t> occupancy);
  /// The same with the occupancy made block by block, here on the caller's thread, by
  /// fill(first, n, out) (n bytes, each 0 or 1: a logic_error otherwise), for a caller
  /// that holds no whole occupancy: the writer keeps it at a bit a neuron.
  field_writer& begin_field(const std::string& name, const field_meta& meta,
                            const field_writer::array_fill& occupancy);

  /// A float64 array at `path` of extents `dims` (C-order, their product =
  /// values.size()), with text and number attributes: "name" a dataset at the root,
  /// "a/b/name" one in group a/b, made as needed. The library's own layout is /fields and
  /// /scenario; what else a file holds where (a plan's /paths, a /schedule) is its caller's.
  void write_array(const std::string& path, std::span<const double> values,
                   std::vector<std::uint64_t> dims,
                   std::vector<std::pair<std::string, std::string>> text_attributes = {},
                   std::vector<std::pair<std::string, double>> number_attributes = {});

  /// Waits for the writer thread to write everything, closes the file and renames it to
  /// its final name. Every field must be finished.
  void commit();

  const std::filesystem::path& temporary_path() const;

private:
  struct impl;
  std::unique_ptr<impl> impl_;
  field_writer& begin(const std::string& name, const field_meta& meta,
                      std::span<const std::uint8_t> occupancy,
                      const field_writer::array_fill* fill);
};

/// Finishes a field's run-file entry from the field itself, in its model's encoding
/// (which the field must have been begun with): its activations, and its connections
/// or weight vectors, block by block into the writer's buffers, as the field holds them.
template <recordable_model M>
void finish_field(run_file_writer::field_writer& fw, const field<M>& f) {
  if (fw.encoding() != encoding_of(f))
    throw logic_error("finish_field: the run file field was begun with another encoding "
                      "than its model's (set meta.encoding = encoding_of(f))");
  const auto* x = f.activation().data();
  const auto activation = [x](index_t first, index_t n, void* out) {
    std::memcpy(out, x + first, static_cast<std::size_t>(n) * sizeof *x);
  };
  if constexpr (run_file_storage<M>::weights == weight_encoding::adapted_slot) {
    const auto* k = f.weight_bytes().data();
    const auto width = static_cast<std::size_t>(f.connection_width());
    fw.finish(activation, [k, width](index_t first, index_t n, void* out) {
      std::memcpy(out, k + static_cast<std::size_t>(first) * width,
                  static_cast<std::size_t>(n) * width);
    });
  } else {
    const auto* w = f.weights().data();
    const auto c = static_cast<std::size_t>(f.connectivity());
    fw.finish(activation, [w, c](index_t first, index_t n, void* out) {
      std::memcpy(out, w + static_cast<std::size_t>(first) * c,
                  static_cast<std::size_t>(n) * c * sizeof *w);
    });
  }
}

/// One field as read back, activations of type A and weights of type W.
template <class A, class W>
struct basic_field_data {
  field_meta meta;
  std::vector<std::uint8_t> occupancy;
  std::vector<A> activation;
  /// One connection per neuron (0 for none, k for i_k, whatever the file stores), or
  /// connectivity dense values per neuron, neuron-major.
  std::vector<W> weights;
  std::vector<index_t> wavefront_neurons;
  std::vector<index_t> wavefront_offsets;
};
/// A field in SAPF's encoding: int32 activations, adapted slots.
using field_data = basic_field_data<std::int32_t, std::uint16_t>;

/// What a reader gives per weight for model M: a connection (uint16, of any stored
/// width or version), or its weight_type.
template <recordable_model M>
using stored_weight_t =
    std::conditional_t<run_file_storage<M>::weights == weight_encoding::adapted_slot, std::uint16_t,
                       typename run_file_storage<M>::weight_type>;
template <recordable_model M>
using model_field_data =
    basic_field_data<typename run_file_storage<M>::activation_type, stored_weight_t<M>>;

/// Where a reader puts an array of a caller's type: resizes it to n values and returns
/// their storage.
using array_sink = std::function<void*(std::size_t n)>;
template <class T>
array_sink sink_into(std::vector<T>& v) {
  return [&v](std::size_t n) -> void* {
    v.resize(n);
    return v.data();
  };
}

class run_file_reader {
public:
  /// Throws run_file_error for a missing, foreign or truncated file, and for a format
  /// version outside [run_file_oldest_version, run_file_format_version].
  explicit run_file_reader(const std::filesystem::path& path);
  ~run_file_reader();
  run_file_reader(const run_file_reader&) = delete;
  run_file_reader& operator=(const run_file_reader&) = delete;

  std::int64_t format_version() const;
  std::string wenn_version() const;
  std::string command_line() const;
  std::optional<std::string> scenario() const;
  std::vector<std::string> field_names() const;
  /// A field in SAPF's encoding (int32 activations, adapted slots): every field wenn's
  /// tools write, and every field of a version 1 file. Another encoding is a
  /// run_file_error naming it.
  field_data read_field(const std::string& name) const;
  /// A field in model M's encoding (encoding_of<M>); another is a run_file_error naming
  /// both. meta.encoding says what was found (for dense weights, the connectivity).
  template <recordable_model M>
  model_field_data<M> read_field_of(const std::string& name) const {
    model_field_data<M> d;
    read_into(name, encoding_of<M>(0), d, sink_into(d.activation), sink_into(d.weights));
    return d;
  }
  /// The float64 array at `path` and its extents, if present (see write_array).
  std::optional<std::pair<std::vector<double>, std::vector<std::uint64_t>>>
  read_array(const std::string& path) const;

private:
  // Reads field `name` into d (all but its activation and weights, which go to the two
  // sinks), refusing a field not stored as `want` (its connectivity: any when 0).
  template <class A, class W>
  void read_into(const std::string& name, const field_encoding& want, basic_field_data<A, W>& d,
                 const array_sink& activation, const array_sink& weights) const {
    read_into(name, want, d.meta, d.occupancy, activation, weights, d.wavefront_neurons,
              d.wavefront_offsets);
  }
  void read_into(const std::string& name, const field_encoding& want, field_meta& meta,
                 std::vector<std::uint8_t>& occupancy, const array_sink& activation,
                 const array_sink& weights, std::vector<index_t>& neurons,
                 std::vector<index_t>& offsets) const;

  struct impl;
  std::unique_ptr<impl> impl_;
};

} // namespace wenn
