// `wenn verify` and RunFile.verify(): see verify.hpp.
#include "wenn/tools/verify.hpp"

#include "wenn/engine/errors.hpp"
#include "wenn/runfile/run_file.hpp"

#include <algorithm>
#include <cstdio>
#include <optional>
#include <vector>

namespace wenn::tools {
namespace {

// Where a neuron is: "neuron 1234 (x=26, y=12)".
class locator {
public:
  explicit locator(const field_meta& m) : grid_(m.dims), axes_(axis_names(m)) {}
  std::string operator()(index_t i) const {
    std::vector<index_t> c(axes_.size());
    grid_.coords(i, c);
    std::string s = "neuron ";
    s += std::to_string(i);
    s += " (";
    for (std::size_t a = 0; a < c.size(); ++a) {
      if (a) s += ", ";
      s += axes_[a];
      s += '=';
      s += std::to_string(c[a]);
    }
    s += ')';
    return s;
  }

private:
  shape grid_;
  std::vector<std::string> axes_;
};

// The file's field is broken (not merely different): exit 2, naming file and field.
[[noreturn]] void bad_field(const std::string& file, const std::string& name,
                            const std::string& what) {
  std::string msg = file;
  msg += ": /fields/";
  msg += name;
  msg += ": ";
  msg += what;
  throw run_file_error(msg);
}

// The first difference between the re-simulation (expected) and the file (found).
std::optional<std::string> first_difference(const field_data& d, const wavefront_log& sim,
                                            std::span<const std::int32_t> x,
                                            std::span<const std::uint16_t> w, const locator& at) {
  const index_t C = d.meta.cycles;
  for (index_t k = 0; k < C; ++k) {
    const auto b = static_cast<std::size_t>(d.wavefront_offsets[static_cast<std::size_t>(k)]);
    const auto e = static_cast<std::size_t>(d.wavefront_offsets[static_cast<std::size_t>(k) + 1]);
    const std::span<const index_t> found(d.wavefront_neurons.data() + b, e - b);
    std::string msg = "wavefront ";
    msg += std::to_string(k);
    msg += " (cycle ";
    msg += std::to_string(k + 1);
    msg += ")";
    if (k >= sim.size()) {
      msg += ": expected none (the simulation reaches equilibrium after ";
      msg += std::to_string(sim.size());
      msg += " wavefronts), found ";
      msg += std::to_string(found.size());
      msg += " neurons";
      if (!found.empty()) {
        msg += ", the first ";
        msg += at(found[0]);
      }
      return msg;
    }
    const auto expected = sim.wavefront(k);
    const std::size_t n = std::max(expected.size(), found.size());
    for (std::size_t p = 0; p < n; ++p) {
      if (p < expected.size() && p < found.size() && expected[p] == found[p]) continue;
      msg += ", entry ";
      msg += std::to_string(p);
      msg += " (neurons[";
      msg += std::to_string(b + p);
      msg += "]): expected ";
      msg += p < expected.size() ? at(expected[p]) : "the end of the wavefront";
      msg += ", found ";
      msg += p < found.size() ? at(found[p]) : "the end of the wavefront";
      if (expected.size() != found.size()) {
        msg += "; the wavefront has ";
        msg += std::to_string(found.size());
        msg += " neurons, expected ";
        msg += std::to_string(expected.size());
      }
      return msg;
    }
  }
  // The first neuron where an equilibrium array differs, as "<what> of <neuron>: ...".
  auto array_difference = [&](const char* what, const auto& expected,
                              const auto& found) -> std::optional<std::string> {
    for (std::size_t i = 0; i < expected.size(); ++i)
      if (expected[i] != found[i]) {
        std::string msg = what;
        msg += " of ";
        msg += at(static_cast<index_t>(i));
        msg += ": expected ";
        msg += std::to_string(expected[i]);
        msg += ", found ";
        msg += std::to_string(found[i]);
        return msg;
      }
    return std::nullopt;
  };
  if (auto diff = array_difference("activation", x, d.activation)) return diff;
  return array_difference("weights (connection)", w, d.weights);
}

// Simulates one field again and compares.
field_verdict verify_field(const std::string& file, const std::string& name, const field_data& d,
                           const field_runner& runner) {
  field_verdict v;
  v.field = name;
  const field_meta& m = d.meta;
  const auto rank = m.dims.size();
  if (m.periodic.size() != rank) bad_field(file, name, "attribute 'periodic' does not fit 'dims'");
  if (m.goal.size() != rank) bad_field(file, name, "attribute 'goal' does not fit 'dims'");
  const std::optional<stepper_mode> mode = parse_stepper_mode(m.mode);
  if (!mode) bad_field(file, name, "attribute 'mode' is '" + m.mode + "', expected sweep or event");
  if (m.threads < 1 || m.threads > 4096)
    bad_field(file, name, "attribute 'threads' is out of range");
  std::optional<sapf::sapf_field> f;
  index_t goal = 0;
  try {
    const shape grid = grid_of(m);
    if (!grid.contains(m.goal)) bad_field(file, name, "the goal is outside the field");
    goal = grid.linear(m.goal);
    f.emplace(grid, static_cast<int>(
                        std::clamp<std::int64_t>(m.neighbourhood_order, -1, max_neighbours)));
  } catch (const input_error& e) {
    bad_field(file, name, e.what());
  }
  const locator at(m);
  const execution_context ctx(static_cast<int>(m.threads));

  sapf::map_cspace(*f, d.occupancy, goal);
  wavefront_log sim;
  run_options opt;
  opt.mode = *mode;
  opt.max_cycles = m.cycles; // see the file comment
  opt.sink = &sim;
  const run_result r = runner(*f, ctx, opt, free_cells(d.occupancy));
  if (r.status == run_status::cancelled) {
    v.cancelled = true;
    return v;
  }

  std::optional<std::string> diff;
  if (m.neighbourhood != f->hood().describe()) {
    diff = "attribute 'neighbourhood': expected '";
    *diff += f->hood().describe();
    *diff += "' (order ";
    *diff += std::to_string(m.neighbourhood_order);
    *diff += "), found '";
    *diff += m.neighbourhood;
    *diff += "'";
  } else {
    diff = first_difference(d, sim, f->activation(), adapted_connections(*f), at);
  }
  if (diff) {
    v.difference = file + ": field " + name + " differs from its re-simulation: " + *diff;
    return v;
  }

  // Equilibrium or a state before it: one more cycle (the sweep stepper is right from
  // any state; the event stepper's candidates start at the excited neurons).
  wavefront_log next;
  run_options more;
  more.mode = stepper_mode::sweep;
  more.max_cycles = 1;
  more.sink = &next;
  run(*f, ctx, more);
  std::string state = "equilibrium";
  if (next.size() > 0) {
    state = "state at cycle ";
    state += std::to_string(m.cycles);
    state += ", before equilibrium (the next wavefront has ";
    state += std::to_string(next.wavefront(0).size());
    state += " neurons)";
  }
  char counts[160];
  std::snprintf(counts, sizeof counts, "%lld thread%s, %lld wavefronts, %lld neurons active",
                static_cast<long long>(m.threads), m.threads == 1 ? "" : "s",
                static_cast<long long>(m.cycles), static_cast<long long>(r.active));
  v.summary = name + " (" + dims_text(m) + ", neighbourhood " + m.neighbourhood + ", " + m.mode +
              " stepper, " + counts + "; " + state + ")";
  return v;
}

} // namespace

std::vector<field_verdict> verify_file(const std::string& file, const field_runner& runner,
                                       const std::function<void(const field_verdict&)>& each) {
  const run_file_reader rd(file);
  const auto names = rd.field_names();
  if (names.empty()) {
    std::string msg = file;
    msg += ": the run file holds no field to verify";
    throw run_file_error(msg);
  }
  std::vector<field_verdict> out;
  for (const auto& name : names) {
    out.push_back(verify_field(file, name, rd.read_field(name), runner));
    if (each) each(out.back());
    if (!out.back().verified()) break;
  }
  return out;
}

} // namespace wenn::tools
