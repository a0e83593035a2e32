#pragma once
// The HDF5 run file (docs/RUN_FILE.md): a public format. The writer streams wavefronts
// into the file while the field runs and writes under a temporary name in the target's
// folder, renamed only by commit(): a run that fails or is killed leaves no file under
// the name asked for. The reader is what tests and replay use.
// No HDF5 type appears here.
//
// Threads: a run_file_writer owns one thread that makes all its HDF5 calls (compression
// and disk writes included) once the file is open. The calls below copy what they are
// given and queue it, so nothing handed over needs to outlive the call; an HDF5 or disk
// failure on that thread is thrown by the caller's next on_wavefront, finish, begin_field,
// write_scenario, write_path or commit. A writer and its field writers are used from one
// thread at a time.
#include "wenn/engine/field.hpp"
#include "wenn/engine/recorder.hpp"

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace wenn {

inline constexpr std::int64_t run_file_format_version = 1;

/// A problem with a run file being read: missing, not ours, of another version, or
/// truncated. The message names the file.
class run_file_error : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// A run file that could not be written: the system refused a write (a full disk, a file
/// size limit). The message is "cannot write PATH: REASON", REASON the system's own
/// words ("No space left on device", "File too large"). Thrown by the writer's calls as
/// any writer failure is; the temporary file is removed with the writer.
class run_file_write_error : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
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
};

/// The attributes of a field on grid s with neighbourhood order k, run by stepper `mode`
/// ("sweep" or "event") on `threads` threads from the goal neuron `goal` (a linear
/// index): dims, periodic, neighbourhood (text and order), mode, threads, goal (as
/// coordinates) and axes (comma separated, one name per axis). World units are left as
/// unit cells (cell_size 1, first_centre 0.5); start, cycles and fixed_theta unset.
field_meta make_field_meta(const shape& s, int k, const std::string& mode, int threads,
                           index_t goal, const std::string& axes);

/// The names of m.axes, or a0, a1, ... when they do not fit the rank of m.dims.
std::vector<std::string> axis_names(const field_meta& m);

/// The dims as text, e.g. "61 x 47".
std::string dims_text(const field_meta& m);

class run_file_writer {
public:
  /// Opens <folder of path>/.<name>.<pid>.tmp for writing and records the root
  /// attributes (format_version, wenn_version, command_line).
  run_file_writer(const std::filesystem::path& path, const std::string& command_line);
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
    /// Equilibrium arrays (one value per neuron) and the cycles attribute; meta.cycles is
    /// taken from the number of wavefronts received. The arrays are copied block by block
    /// as the writer thread writes them, and need not outlive the call.
    void finish(std::span<const std::int32_t> activation, std::span<const std::int8_t> weights);
    /// The same with the weights made block by block: weights(first, n, out) writes
    /// values [first, first + n) to out. No array of N weights need exist: finish_field
    /// computes a field's adapted slots straight into the writer's buffers.
    using slot_fill = std::function<void(index_t first, index_t n, std::int8_t* out)>;
    void finish(std::span<const std::int32_t> activation, const slot_fill& weights);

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

  /// /paths/<robot>/<kind>: K x `columns` rows (x, y, theta, then any more columns, such
  /// as a car's direction of travel), with text attributes (name, value) on the dataset,
  /// such as the motion model a planner guarantees between rows.
  void write_path(const std::string& robot, const std::string& kind,
                  std::span<const double> xyz_rows,
                  std::vector<std::pair<std::string, std::string>> text_attributes = {},
                  std::size_t columns = 3);

  /// A float64 array at `path` (e.g. "schedule": a dataset at the root) of extents
  /// `dims` (C-order, their product = values.size()), with text and number attributes.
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
};

/// Finishes a field's run-file entry from the field itself: its activations and its
/// adapted slots (adapted_slots), computed block by block into the writer's buffers.
template <neuron_model M>
void finish_field(run_file_writer::field_writer& fw, const field<M>& f) {
  static_assert(std::is_same_v<typename M::activation_type, std::int32_t>,
                "the run file stores int32 activations");
  fw.finish(f.activation(),
            [&f](index_t first, index_t n, std::int8_t* out) { adapted_slots(f, first, n, out); });
}

/// One field as read back.
struct field_data {
  field_meta meta;
  std::vector<std::uint8_t> occupancy;
  std::vector<std::int32_t> activation;
  std::vector<std::int8_t> weights;
  std::vector<index_t> wavefront_neurons;
  std::vector<index_t> wavefront_offsets;
};

class run_file_reader {
public:
  /// Throws run_file_error for a missing, foreign, truncated or newer-version file.
  explicit run_file_reader(const std::filesystem::path& path);
  ~run_file_reader();
  run_file_reader(const run_file_reader&) = delete;
  run_file_reader& operator=(const run_file_reader&) = delete;

  std::int64_t format_version() const;
  std::string wenn_version() const;
  std::string command_line() const;
  std::optional<std::string> scenario() const;
  std::vector<std::string> field_names() const;
  field_data read_field(const std::string& name) const;
  /// The rows of /paths/<robot>/<kind> (K x 3, or K x 4 for `carlike`), if present.
  std::optional<std::vector<double>> read_path(const std::string& robot,
                                               const std::string& kind) const;
  /// The float64 array at `path` and its extents, if present (see write_array).
  std::optional<std::pair<std::vector<double>, std::vector<std::uint64_t>>>
  read_array(const std::string& path) const;

private:
  struct impl;
  std::unique_ptr<impl> impl_;
};

} // namespace wenn
