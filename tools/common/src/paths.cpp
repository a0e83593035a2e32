#include "wenn/tools/paths.hpp"

#include "wenn/engine/errors.hpp"

namespace wenn::tools {
namespace {

std::string path_of(const std::string& robot, const std::string& kind) {
  return "paths/" + robot + "/" + kind;
}

} // namespace

void write_path(run_file_writer& w, const std::string& robot, const std::string& kind,
                std::span<const double> rows,
                std::vector<std::pair<std::string, std::string>> text_attributes,
                std::size_t columns) {
  if (columns == 0 || rows.size() % columns != 0)
    throw logic_error("path rows do not fill whole rows of the columns given");
  w.write_array(path_of(robot, kind), rows, {rows.size() / columns, columns},
                std::move(text_attributes));
}

std::optional<std::vector<double>> read_path(const run_file_reader& r, const std::string& robot,
                                             const std::string& kind) {
  auto a = r.read_array(path_of(robot, kind));
  if (!a) return std::nullopt;
  return std::move(a->first);
}

} // namespace wenn::tools
