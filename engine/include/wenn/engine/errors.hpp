#pragma once
// Two error families, kept apart on purpose: input_error is the user's mistake (bad map,
// bad option, bad run file) and maps to exit code 2 at the command line; logic_error is
// a bug of ours and should never be caught to be hidden.
#include <stdexcept>
#include <string>

namespace wenn {

/// A problem with what the user gave us. The message is one line, ready to print,
/// naming the file and line where that applies.
class input_error : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// Something our own code got wrong (a broken invariant).
class logic_error : public std::logic_error {
public:
  using std::logic_error::logic_error;
};

} // namespace wenn
