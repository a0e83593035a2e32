#include "wenn/tools/outputs.hpp"

#include "wenn/engine/errors.hpp"

#include <system_error>

namespace wenn::tools {
namespace {

namespace fs = std::filesystem;

bool same_file(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  const bool same = fs::equivalent(a, b, ec);
  return !ec && same;
}

} // namespace

void refuse_writing_over(const named_file& out, std::initializer_list<named_file> inputs) {
  if (out.path.empty()) return;
  for (const auto& in : inputs) {
    if (in.path.empty() || !same_file(out.path, in.path)) continue;
    throw input_error(out.path + ": expected " + out.option + " to name a file other than the " +
                      in.option + " it reads (" + in.path +
                      "), got the same file; the input is left as it was");
  }
}

void refuse_figures_over(const named_file& folder, std::initializer_list<named_file> inputs) {
  if (folder.path.empty()) return;
  refuse_writing_over(folder, inputs);
  for (const auto& in : inputs) {
    if (in.path.empty()) continue;
    const fs::path p(in.path);
    const auto ext = p.extension();
    if (ext != ".png" && ext != ".gif") continue;
    const fs::path parent = p.has_parent_path() ? p.parent_path() : fs::path(".");
    if (!same_file(parent, folder.path)) continue;
    throw input_error(folder.path + ": expected " + folder.option +
                      " to name a folder that holds none of the command's files, got the one " +
                      in.option + " names (" + in.path +
                      "), which a figure could replace; the input is left as it was");
  }
}

} // namespace wenn::tools
