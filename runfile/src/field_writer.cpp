// One field of a run file being written (run_file.hpp, run_file_writer::field_writer):
// its group and attributes on the writer thread, the wavefront batches from the run, and
// the final arrays block by block.
#include "run_file_writer_detail.hpp"

#include "wenn/engine/stop_point.hpp"

#include <algorithm>
#include <cstring>

namespace wenn {

void writer_detail::field_attributes(hid_t g, const field_meta& meta) {
  attr_array<std::int64_t>(g, "dims", meta.dims);
  attr_array<std::uint8_t>(g, "periodic", meta.periodic);
  attr_string(g, "neighbourhood", meta.neighbourhood);
  attr_scalar<std::int64_t>(g, "neighbourhood_order", meta.neighbourhood_order);
  attr_string(g, "mode", meta.mode);
  attr_scalar<std::int64_t>(g, "threads", meta.threads);
  attr_array<std::int64_t>(g, "goal", meta.goal);
  if (meta.start) attr_array<std::int64_t>(g, "start", *meta.start);
  attr_string(g, "axes", meta.axes);
  attr_array<double>(g, "cell_size", meta.cell_size);
  attr_array<double>(g, "first_centre", meta.first_centre);
  if (meta.fixed_theta) attr_scalar<double>(g, "fixed_theta", *meta.fixed_theta);
  attr_string(g, "weight_encoding", to_string(meta.encoding.weights));
}

void run_file_writer::impl::create_field(field_state& st) {
  st.grp = group(file.get(), "fields/" + st.name);
  const hid_t g = st.grp.get();
  const field_meta& meta = st.meta;
  field_attributes(g, meta);

  // Written raw, contiguous: deflating these two costs more than a whole event run on a
  // large field (bench/README.md). Every element is written (by finish()).
  {
    handle dcpl(check(H5Pcreate(H5P_DATASET_CREATE), "dcpl"), H5Pclose);
    H5Pset_fill_time(dcpl.get(), H5D_FILL_TIME_NEVER);
    st.activation =
        create_dataset(g, "activation", native(meta.encoding.activation), st.dims, dcpl.get());
    st.weights =
        create_dataset(g, "weights", native(meta.encoding.weight), st.weight_dims, dcpl.get());
  }

  if (st.n > compress_above) {
    // Written in blocks as idle work, raw (contiguous) unless the wavefronts are
    // compressed: deflate, even at level 1, took about 0.3 s of a core for a 4096^2 map,
    // the core a 2-thread run's stepper wanted (bench/README.md).
    const auto chunk = compressed_chunk(st.dims, 1);
    handle dcpl(check(H5Pcreate(H5P_DATASET_CREATE), "dcpl"), H5Pclose);
    if (st.compression == wavefront_compression::lz4) {
      check(H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data()), "chunk");
      check(H5Pset_filter(dcpl.get(), lz4_filter, H5Z_FLAG_MANDATORY, 0, nullptr), "lz4");
    } else {
      H5Pset_fill_time(dcpl.get(), H5D_FILL_TIME_NEVER); // every element is written
    }
    handle ds = create_dataset(g, "occupancy", H5T_NATIVE_UINT8, st.dims, dcpl.get());
    // Held by a shared_ptr: std::function wants a copyable target, handles are not.
    auto steps = std::make_shared<occupancy_steps>(
        occupancy_steps{&st, std::move(ds), chunk, std::vector<hsize_t>(st.dims.size(), 0), {}});
    worker.add_idle([steps] { return (*steps)(); });
  } else {
    std::vector<std::uint8_t> scratch;
    dataset<std::uint8_t>(g, "occupancy", st.dims, occupancy_bytes(st, 0, st.n, scratch));
    st.occupancy.reset();
  }
  st.wavefronts = group(g, "wavefronts");

  if (st.n * sizeof(std::int32_t) >= buffer_bytes) {
    st.prefilling = true;
    worker.add_idle(prefill_steps{&st, zero_buffer()});
  }
}

run_file_writer::field_writer::field_writer(std::unique_ptr<impl> p) : impl_(std::move(p)) {}
run_file_writer::field_writer::~field_writer() = default;

void run_file_writer::field_writer::on_wavefront(std::span<const index_t> neurons) {
  auto& m = *impl_;
  m.owner->rethrow_if_failed();
  if (m.finished) throw logic_error("wavefront for a finished run file field");
  if (m.kept_size > 0) m.hand_over_kept(m.kept_size, false); // in order
  m.push(m.neurons, true, neurons.data(), neurons.size());
  m.written += static_cast<std::int64_t>(neurons.size());
  m.push(m.offsets, false, &m.written, 1);
  ++m.cycles;
}

void run_file_writer::field_writer::on_wavefront_in_place(std::span<const index_t> neurons) {
  impl_->keep_in_place(neurons);
}

void run_file_writer::field_writer::on_wavefront_in_place(std::span<const std::uint32_t> neurons) {
  if (!impl_->narrow) throw logic_error("uint32 wavefronts for a field of more than 2^32 neurons");
  impl_->keep_in_place(neurons);
}

const field_encoding& run_file_writer::field_writer::encoding() const {
  return impl_->st->meta.encoding;
}

void run_file_writer::field_writer::finish(std::span<const std::int32_t> activation,
                                           std::span<const std::uint16_t> connections) {
  const field_state& st = *impl_->st;
  const field_encoding& e = st.meta.encoding;
  if (e.weights != weight_encoding::adapted_slot || e.activation != number_type::int32 ||
      (e.weight != number_type::uint8 && e.weight != number_type::uint16))
    throw logic_error("run file field '" + st.name +
                      "': int32 activations and connections for a field of another encoding");
  for (const auto& [size, what] :
       {std::pair{activation.size(), "an activation"}, std::pair{connections.size(), "a weights"}})
    if (size != st.n)
      throw logic_error("run file field '" + st.name + "': " + what + " array of " +
                        std::to_string(size) + " values for " + std::to_string(st.n) + " neurons");
  const bool narrow = e.weight == number_type::uint8;
  if (narrow)
    for (const auto k : connections)
      if (k > 255)
        throw logic_error("run file field '" + st.name + "': connection " + std::to_string(k) +
                          " does not fit its uint8 connections");
  finish(
      [activation](index_t first, index_t n, void* out) {
        std::memcpy(out, activation.data() + first,
                    static_cast<std::size_t>(n) * sizeof(std::int32_t));
      },
      [connections, narrow](index_t first, index_t n, void* out) {
        if (!narrow) {
          std::memcpy(out, connections.data() + first,
                      static_cast<std::size_t>(n) * sizeof(std::uint16_t));
          return;
        }
        auto* o = static_cast<std::uint8_t*>(out);
        for (index_t q = 0; q < n; ++q)
          o[q] = static_cast<std::uint8_t>(connections[static_cast<std::size_t>(first + q)]);
      });
}

void run_file_writer::field_writer::finish(const array_fill& activation,
                                           const array_fill& weights) {
  auto& m = *impl_;
  m.owner->rethrow_if_failed();
  if (m.finished) throw logic_error("run file field finished twice");
  field_state* f = m.st;
  // Ahead of the data in the queue: no zeros may land after it.
  m.worker->submit([f](std::byte*) { f->prefilling = false; });
  if (m.warm > 0) m.worker->submit([w = m.worker, k = m.warm](std::byte*) { w->warm(k); });
  // At most one of the two holds entries; the other's empty batch appends nothing.
  if (m.kept_size > 0) m.hand_over_kept(m.kept_size, true);
  m.hand_over(m.neurons, true, true);
  m.hand_over(m.offsets, false, true);
  m.write_array(activation, f->meta.encoding.activation, f->dims, 1, &field_state::activation,
                "activation");
  m.write_array(weights, f->meta.encoding.weight, f->weight_dims, f->per_neuron,
                &field_state::weights, "weights");
  const std::int64_t cycles = m.cycles;
  m.worker->submit([f, cycles](std::byte*) {
    close_checked(f->activation, "activation");
    close_checked(f->weights, "weights");
    f->neurons.close();
    f->offsets.close();
    attr_scalar<std::int64_t>(f->grp.get(), "cycles", cycles);
    f->wavefronts.reset();
    f->grp.reset();
  });
  m.finished = true;
  stop_point("field_finished");
}
} // namespace wenn
