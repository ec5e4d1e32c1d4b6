// Chosen mode shapes of a railmodal.modes artifact on their rail or wheelset mesh, for gmsh and ParaView.
#include "modal/mode_export.hpp"

#include <algorithm>
#include <charconv>
#include <iomanip>
#include <numbers>
#include <optional>
#include <sstream>
#include <string_view>
#include <utility>

#include "common/artifact.hpp"
#include "common/error.hpp"
#include "mesher/rail_mesh_io.hpp"
#include "mesher/wheelset_mesh_io.hpp"
#include "modal/fe_model.hpp"
#include "modal/reduced_model.hpp"

namespace railmodal::modal {

namespace {

std::string quoted(const std::filesystem::path& path) {
  return "'" + path.string() + "'";
}

// A whole item of the list as a number, or nullopt.
std::optional<Eigen::Index> number_in(std::string_view text) {
  Eigen::Index value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

std::string_view trimmed(std::string_view text) {
  const auto first = text.find_first_not_of(' ');
  if (first == std::string_view::npos) return {};
  return text.substr(first, text.find_last_not_of(' ') - first + 1);
}

// The closed range [first, last] of one item "a" or "a-b".
std::pair<Eigen::Index, Eigen::Index> range_of(std::string_view item, const std::string& list) {
  const auto dash = item.find('-', 1);
  const auto first = number_in(trimmed(item.substr(0, dash)));
  const auto last = dash == std::string_view::npos ? first : number_in(trimmed(item.substr(dash + 1)));
  if (!first || !last)
    throw InputError("mode selection '" + list + "': '" + std::string(item) +
                     "' is neither a mode number nor a range a-b");
  if (*last < *first)
    throw InputError("mode selection '" + list + "': range '" + std::string(item) + "' runs backwards");
  return {*first, *last};
}

// Runs of consecutive numbers in an ascending list, as (first, count).
std::vector<std::pair<Eigen::Index, Eigen::Index>> runs_of(const std::vector<Eigen::Index>& numbers) {
  std::vector<std::pair<Eigen::Index, Eigen::Index>> runs;
  for (const Eigen::Index number : numbers) {
    if (!runs.empty() && number == runs.back().first + runs.back().second)
      ++runs.back().second;
    else
      runs.emplace_back(number, 1);
  }
  return runs;
}

std::string frequency_text(double hz) {
  std::ostringstream text;
  text << std::fixed << std::setprecision(1) << hz;
  return text.str();
}

}  // namespace

std::vector<Eigen::Index> parse_mode_numbers(const std::string& list, Eigen::Index stored,
                                             const std::filesystem::path& modes_path) {
  std::vector<Eigen::Index> numbers;
  std::string_view rest = list;
  while (true) {
    const auto comma = rest.find(',');
    const auto [first, last] = range_of(trimmed(rest.substr(0, comma)), list);
    // Checked before the range is expanded, so "1-1000000000" cannot exhaust memory.
    for (const Eigen::Index number : {first, last})
      if (number < 1 || number > stored)
        throw InputError("mode selection '" + list + "': mode " + std::to_string(number) +
                         " is out of range, file " + quoted(modes_path) + " holds modes 1.." +
                         std::to_string(stored));
    for (Eigen::Index number = first; number <= last; ++number) numbers.push_back(number);
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  std::sort(numbers.begin(), numbers.end());
  numbers.erase(std::unique(numbers.begin(), numbers.end()), numbers.end());
  return numbers;
}

std::string mode_numbers_text(const std::vector<Eigen::Index>& numbers) {
  std::ostringstream text;
  for (const auto& [first, count] : runs_of(numbers)) {
    if (text.tellp() > 0) text << ',';
    text << first;
    if (count > 1) text << '-' << first + count - 1;
  }
  return text.str();
}

ChosenModes read_chosen_modes(const std::filesystem::path& modes_path,
                              const std::vector<Eigen::Index>& numbers) {
  const io::ArtifactReader reader = open_modes_artifact(modes_path);
  const Eigen::VectorXd omega = reader.read_vector("omega");
  ChosenModes chosen{numbers, Eigen::VectorXd(numbers.size()), {}};
  chosen.shapes.resize(reader.read_columns("shapes", 0, 0).rows(), static_cast<Eigen::Index>(numbers.size()));
  // Consecutive numbers are read as one column range (the chunks hold up to 32 columns each).
  Eigen::Index column = 0;
  for (const auto& [first, count] : runs_of(numbers)) {
    if (first < 1 || first + count - 1 > omega.size())
      throw InputError("file " + quoted(modes_path) + ", dataset 'omega': mode " +
                       std::to_string(first < 1 ? first : first + count - 1) +
                       " requested, the file holds modes 1.." + std::to_string(omega.size()));
    chosen.shapes.middleCols(column, count) = reader.read_columns("shapes", first - 1, count);
    chosen.frequency_hz.segment(column, count) = omega.segment(first - 1, count) / (2.0 * std::numbers::pi);
    column += count;
  }
  return chosen;
}

bool require_modes_on_mesh(const std::filesystem::path& modes_path, const std::filesystem::path& mesh_path,
                           Eigen::Index mesh_nodes) {
  const io::ArtifactReader modes = open_modes_artifact(modes_path);
  const Eigen::Index dofs = modes.read_columns("shapes", 0, 0).rows();
  if (dofs != 3 * mesh_nodes)
    throw InputError("file " + quoted(modes_path) + " holds modes of " + std::to_string(dofs) +
                     " DOFs, but the mesh " + quoted(mesh_path) + " has " + std::to_string(mesh_nodes) +
                     " nodes (" + std::to_string(3 * mesh_nodes) + " DOFs): not the mesh of these modes");
  const std::string mesh_sha256 = io::sha256_of_file(mesh_path);
  for (const io::InputRecord& input : modes.header().inputs) {
    const std::filesystem::path recorded = input.path;
    for (const std::filesystem::path& fe_path : {recorded, modes_path.parent_path() / recorded.filename()}) {
      if (!std::filesystem::is_regular_file(fe_path) || io::sha256_of_file(fe_path) != input.sha256) continue;
      const io::ArtifactReader fe = open_fe_artifact(fe_path);
      for (const io::InputRecord& fe_input : fe.header().inputs)
        if (fe_input.sha256 == mesh_sha256) return true;
      throw InputError("file " + quoted(modes_path) + ": its FE artifact " + quoted(fe_path) +
                       " was not assembled from the mesh " + quoted(mesh_path) +
                       " (no input with its SHA-256)");
    }
  }
  return false;
}

std::string require_mesh_schema(const std::filesystem::path& mesh_path, const std::string& what) {
  const std::string schema = io::ArtifactReader::schema_of(mesh_path);
  if (schema != mesher::kRailMeshSchema && schema != mesher::kWheelsetMeshSchema)
    throw InputError("file " + quoted(mesh_path) + " is a " + schema + " artifact; " + what + " expects " +
                     mesher::kRailMeshSchema + " or " + mesher::kWheelsetMeshSchema);
  return schema;
}

void require_view_format(const std::filesystem::path& path) {
  const std::string extension = path.extension().string();
  if (extension != ".msh" && extension != ".vtu")
    throw InputError("output " + quoted(path) +
                     ": the extension picks the format, .msh (gmsh) or .vtu (ParaView)");
}

namespace {

// The modes as the viewer files' fields: the view and the arrays named by mode number and frequency.
mesher::NodalVectorFields mode_fields(const ChosenModes& modes) {
  mesher::NodalVectorFields fields{modes.shapes,
                                   {},
                                   "modes " + mode_numbers_text(modes.numbers) + " (time = frequency, Hz)",
                                   modes.frequency_hz};
  for (std::size_t k = 0; k < modes.numbers.size(); ++k)
    fields.names.push_back("mode " + std::to_string(modes.numbers[k]) + ": " +
                           frequency_text(modes.frequency_hz[static_cast<Eigen::Index>(k)]) + " Hz");
  return fields;
}

// The mesh and modes by the extension of `path`, through the mesh's .msh or .vtu writer.
template <class Mesh>
using ViewWriter = void (*)(const Mesh&, const std::filesystem::path&, const mesher::NodalVectorFields&);
template <class Mesh>
void write_view(const Mesh& mesh, const ChosenModes& modes, const std::filesystem::path& path,
                ViewWriter<Mesh> msh, ViewWriter<Mesh> vtu) {
  require_view_format(path);
  (path.extension() == ".msh" ? msh : vtu)(mesh, path, mode_fields(modes));
}

}  // namespace

void write_mode_view(const mesher::RailMesh& mesh, const ChosenModes& modes,
                     const std::filesystem::path& path) {
  write_view(mesh, modes, path, mesher::write_rail_msh, mesher::write_rail_vtu);
}

void write_mode_view(const mesher::WheelsetMesh& mesh, const ChosenModes& modes,
                     const std::filesystem::path& path) {
  write_view(mesh, modes, path, mesher::write_wheelset_msh, mesher::write_wheelset_vtu);
}

}  // namespace railmodal::modal
