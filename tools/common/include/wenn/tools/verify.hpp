#pragma once
// Verifying a run file, as `wenn verify` and Python's `RunFile.verify()` do: every field
// simulated again from what the file stores (occupancy -> unit inhibitory input, goal ->
// unit excitatory input, dims, periodic axes, neighbourhood order, stepper, threads)
// with the SAPF model, and compared bit for bit: every wavefront in order, then the
// activations, then the adapted weight slots. The first difference is reported.
//
// The re-simulation gets a budget of C cycles (the file's wavefront count), so a file
// that is a faithful state at cycle C short of the equilibrium (`wenn replay --export`)
// verifies too; one more sweep cycle then tells which of the two the file holds, and
// the summary says so.
#include "wenn/tools/simulate.hpp"

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace wenn::tools {

struct field_verdict {
  std::string field;
  bool cancelled = false; ///< the runner's run was cancelled (Ctrl-C)
  /// When the field differs: "FILE: field NAME differs from its re-simulation: ...",
  /// naming the first difference.
  std::optional<std::string> difference;
  /// When it does not: "NAME (dims, neighbourhood, ...; equilibrium)", what follows
  /// "verified: " on the command line.
  std::string summary;
  bool verified() const { return !cancelled && !difference; }
};

/// Verifies the fields of `file` in order and stops after the first that is not
/// verified; `each` (if set) hears of every verdict as soon as it is known. Throws
/// run_file_error for a damaged file or one without fields.
std::vector<field_verdict> verify_file(const std::string& file, const field_runner& runner,
                                       const std::function<void(const field_verdict&)>& each = {});

} // namespace wenn::tools
