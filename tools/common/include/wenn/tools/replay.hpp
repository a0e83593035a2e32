#pragma once
// What `wenn replay` and Python's `RunFile.replay` share: which field of a file is
// meant, and whether a cycle lies in its log; both refuse with the same one line.
#include "wenn/engine/shape.hpp"

#include <string>
#include <vector>

namespace wenn::tools {

/// "a, b, c".
std::string join(const std::vector<std::string>& v);

/// `asked`, or the file's only field when `asked` is empty. input_error (naming the
/// file and the fields it has) otherwise; `how` says how to choose one ("--field").
std::string choose_field(const std::string& file, const std::string& asked, const char* how);

/// input_error when cycle K is not in [0, C] for field `name` of `file`; `what` names
/// the option or argument that gave K ("--cycle").
void check_cycle(const std::string& file, const std::string& name, index_t cycles, index_t k,
                 const char* what);

} // namespace wenn::tools
