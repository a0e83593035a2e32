#pragma once
// One error family with a kind, so that each front end maps kinds to what its users see
// (exit codes, Python exception types) in one place: input (the user's mistake: a bad
// map, option or scenario), run file (a run file being read is missing, foreign or
// damaged), write (the system refused a write: a full disk) and internal (a bug of ours,
// never caught to be hidden).
#include <stdexcept>
#include <string>

namespace wenn {

enum class error_kind { input, run_file, write, internal };

/// "input", "run file", "write" or "internal".
constexpr const char* to_string(error_kind k) {
  switch (k) {
  case error_kind::input:
    return "input";
  case error_kind::run_file:
    return "run file";
  case error_kind::write:
    return "write";
  case error_kind::internal:
    return "internal";
  }
  return "?";
}

/// The base of every error wenn throws on purpose. The message is one line, ready to
/// print, naming the file and line where that applies.
class error : public std::runtime_error {
public:
  error(error_kind kind, const std::string& what) : std::runtime_error(what), kind_(kind) {}
  error_kind kind() const noexcept { return kind_; }

private:
  error_kind kind_;
};

/// A problem with what the user gave us (exit code 2 at the command line).
class input_error : public error {
public:
  explicit input_error(const std::string& what) : error(error_kind::input, what) {}
};

/// Something our own code got wrong (a broken invariant).
class logic_error : public error {
public:
  explicit logic_error(const std::string& what) : error(error_kind::internal, what) {}
};

} // namespace wenn
