#pragma once
// `wenn plan`'s last phase for several robots (section 4.6.3): tools::coordinate (the
// coordination field, its schedule, both in the run file) and its summary.
#include "wenn/engine/execution.hpp"
#include "wenn/engine/stepper.hpp"
#include "wenn/runfile/run_file.hpp"
#include "wenn/tools/coordinate.hpp"

#include <string>
#include <vector>

namespace wenn::cli {

/// Prints the summary of the coordination `c` of sc's robots. Returns exit_ok or
/// exit_no_path (no schedule: the robots named on stderr).
int print_coordination(const tools::coordination_plan& c, const planning::problem& pr,
                       stepper_mode mode);

} // namespace wenn::cli
