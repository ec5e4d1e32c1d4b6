//          railmodal-export-modes: chosen mode shapes on the rail or wheelset mesh, for gmsh or ParaView
//
// Sample runs:
//   railmodal-export-modes --mesh rail.mesh.h5 --modes-file rail.modes.h5 --select 1,2,10-12 -o modes.msh
//   railmodal-export-modes --mesh rail.mesh.h5 --modes-file rail.modes.h5 --modes 20 -o first20.msh
//   railmodal-export-modes --mesh wheelset.mesh.h5 --modes-file wheelset.modes.h5 --select 7 -o mode7.vtu
//
// Description: draws M-normalised base modes φ of a railmodal.modes artifact (docs/formulation.md §2,
// eq. 2.6; the wheelset's, §3.2) on the mesh they were computed on, a railmodal.rail_mesh or a
// railmodal.wheelset_mesh (the tool dispatches on its schema), to look at: the modes listed by --select
// (1-based, ranges a-b) or the first --modes N. The extension of -o picks the format: .msh, gmsh MSH 4.1
// with the mesh and one view whose time steps are the modes (time value = frequency in Hz; gmsh's time
// slider steps through them), or .vtu, a VTK unstructured grid of quadratic hexahedra (and, for the
// wheelset, the quadratic wedges on the axle's axis) with one point array per mode named
// "mode 12: 345.6 Hz" (ParaView: Warp By Vector). Only the chosen columns of the stored shapes are read.
// The modes must have 3 DOFs per mesh node, and where their FE artifact is found, it must have been
// assembled from this mesh (SHA-256 of the inputs). Not an artifact: no provenance is written.
#include <string>

#include "common/artifact.hpp"
#include "common/error.hpp"
#include "common/log.hpp"
#include "common/option_checks.hpp"
#include "common/stage_tool.hpp"
#include "mesher/rail_mesh_io.hpp"
#include "mesher/wheelset_mesh_io.hpp"
#include "modal/mode_export.hpp"
#include "modal/reduced_model.hpp"

namespace rmod = railmodal::modal;
namespace rm = railmodal::mesher;

int main(int argc, char** argv) {
  railmodal::StageTool tool(
      "export-modes",
      "Chosen mode shapes on the rail or wheelset mesh as a gmsh .msh or ParaView .vtu file.");

  // 1. Options: the mesh and the modes computed on it, which modes, the file to write.
  std::string mesh_path, modes_path, select, out_path = "modes.msh";
  Eigen::Index count = 0;
  CLI::App& app = tool.app();
  app.add_option("--mesh", mesh_path, "mesh artifact (railmodal.rail_mesh or railmodal.wheelset_mesh)")
      ->required();
  app.add_option("--modes-file", modes_path, "modes artifact (railmodal.modes) computed on that mesh")
      ->required();
  auto* select_option = app.add_option("--select", select, "modes to export, 1-based: 1,2,10-12");
  auto* count_option = app.add_option("-m,--modes", count, "export the first N modes")
                           ->default_str("")
                           ->check(railmodal::checks::positive_integer());
  select_option->excludes(count_option);
  app.add_option("-o,--out", out_path, "file to write: .msh (gmsh) or .vtu (ParaView)");

  return tool.run(argc, argv, [&] {
    // 2. Fail early on an output that cannot be written, a file of another kind and a missing selection.
    rmod::require_view_format(out_path);
    railmodal::io::check_destination(out_path, tool.overwrite());
    const std::string schema = rmod::require_mesh_schema(mesh_path, "--mesh");
    railmodal::io::require_schema(modes_path, rmod::kModesSchema, "--modes-file");
    if (!select_option->count() && !count_option->count())
      throw railmodal::InputError("give the modes to export: --select LIST or --modes N");

    // 3. The mode numbers, checked against what the file holds.
    const std::string list = count_option->count() ? "1-" + std::to_string(count) : select;
    const std::vector<Eigen::Index> numbers =
        rmod::parse_mode_numbers(list, rmod::stored_mode_count(modes_path), modes_path);

    // 4. That the modes were computed on the mesh; 5. the chosen columns, written with the mesh.
    auto write_on = [&](const auto& mesh, const std::string& elements) {
      if (!rmod::require_modes_on_mesh(modes_path, mesh_path, mesh.node_count()))
        railmodal::log::warn("the FE artifact recorded in ", modes_path,
                             " was not found unchanged: only the DOF count ties the modes to ", mesh_path);
      const rmod::ChosenModes modes = rmod::read_chosen_modes(modes_path, numbers);
      rmod::write_mode_view(mesh, modes, out_path);
      for (std::size_t k = 0; k < numbers.size(); ++k)
        railmodal::log::info("step ", k, ": mode ", numbers[k], ", ",
                             modes.frequency_hz[static_cast<Eigen::Index>(k)], " Hz");
      railmodal::log::info("wrote ", out_path, ": modes ", rmod::mode_numbers_text(numbers), " on ", elements,
                           ", ", mesh.node_count(), " nodes");
    };
    if (schema == rm::kRailMeshSchema) {
      const rm::RailMesh mesh = rm::read_rail_mesh(mesh_path);
      write_on(mesh, railmodal::log::cat(mesh.element_count(), " hexahedra"));
    } else {
      const rm::WheelsetMesh mesh = rm::read_wheelset_mesh(mesh_path).mesh;
      write_on(mesh,
               railmodal::log::cat(mesh.hexahedra.rows(), " hexahedra and ", mesh.wedges.rows(), " wedges"));
    }
  });
}
