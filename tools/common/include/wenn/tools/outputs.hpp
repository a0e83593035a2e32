#pragma once
// No command writes over a file it reads (docs/RELIABILITY.md): an output that is one
// of the command's inputs, by the same path or through a link (std::filesystem::
// equivalent compares device and inode), is bad input, refused before anything is
// written, so the input stays as it was.
#include <filesystem>
#include <initializer_list>
#include <string>

namespace wenn::tools {

/// A file a command takes, with the option that names it (`--out`, `--map`, `out`).
struct named_file {
  std::string option;
  std::string path;
};

/// Throws input_error when `out` is the same file as one of `inputs` (those that name
/// nothing, empty or missing, are skipped).
void refuse_writing_over(const named_file& out, std::initializer_list<named_file> inputs);

/// The same for a folder that a command fills with pictures (`--figures DIR`): it may
/// not be an input, and no input may lie in it under a picture's extension (.png, .gif),
/// where a figure of that name would replace it.
void refuse_figures_over(const named_file& folder, std::initializer_list<named_file> inputs);

} // namespace wenn::tools
