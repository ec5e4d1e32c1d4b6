//                     railmodal-mesh-beam: 1D cyclic rail mesh
//
// Sample runs:
//   railmodal-mesh-beam -o beam.mesh.h5
//   railmodal-mesh-beam --length 42 --elements 100 --output-x -1 1 -o beam.mesh.h5
//   railmodal-mesh-beam -L 10 -n 20 -o small.mesh.h5 --force
//
// Description: a uniform mesh of Hermite beam elements for the moving-element
// rail of docs/formulation.md §1–§2. The rail of length L closes on itself
// (cyclic: x = +L/2 is x = −L/2), standing for an infinite track; nodes run
// from −L/2 and the contact node, under the wheel, sits at x = 0. Output
// positions are snapped to the nearest nodes. Writes railmodal.beam_mesh
// (docs/artifacts.md).
#include <string>
#include <vector>

#include "common/log.hpp"
#include "common/option_checks.hpp"
#include "common/stage_tool.hpp"
#include "mesher/beam_mesh.hpp"

int main(int argc, char** argv) {
  railmodal::StageTool tool("mesh-beam", "Uniform cyclic 1D beam mesh of the moving-element rail.");

  // 1. Options: the cyclic period, the number of elements (even: a node at
  //    x = 0), where to record the response, the output file.
  double length = 42.0;
  int elements = 100;
  std::vector<double> output_x;
  std::string out_path = "beam.mesh.h5";
  tool.app()
      .add_option("-L,--length", length, "rail length L of the cyclic model (m)")
      ->check(railmodal::checks::positive());
  tool.app()
      .add_option("-n,--elements", elements, "number of elements (even, >= 2)")
      ->check(railmodal::checks::positive_integer());
  tool.app()
      .add_option("--output-x", output_x, "output positions (m), snapped to the nearest nodes")
      ->check(railmodal::checks::finite());
  tool.app().add_option("-o,--out", out_path, "mesh artifact to write (railmodal.beam_mesh)");

  return tool.run(argc, argv, [&] {
    // 2. Fail early on an output that cannot be written.
    railmodal::io::check_destination(out_path, tool.overwrite());

    // 3. The uniform cyclic mesh and its output nodes.
    tool.step("meshing the beam");
    railmodal::mesher::BeamMesh mesh = railmodal::mesher::uniform_cyclic_mesh(length, elements);
    mesh.output_nodes = railmodal::mesher::nearest_nodes(mesh, output_x);
    for (Eigen::Index i = 0; i < mesh.output_nodes.size(); ++i) {
      railmodal::log::info("output x = ", output_x[static_cast<std::size_t>(i)], " m -> node ",
                           mesh.output_nodes(i), " at x = ", mesh.x(mesh.output_nodes(i)), " m");
    }

    // 4. Write the artifact (checked as its readers check it).
    railmodal::mesher::validate_geometry(mesh, "railmodal-mesh-beam output");
    tool.step("writing " + out_path);
    auto out = tool.create_artifact(out_path, railmodal::mesher::kBeamMeshSchema,
                                    railmodal::mesher::kBeamMeshSchemaVersion, {});
    railmodal::mesher::write_beam_mesh(mesh, out);
    out.commit();
    railmodal::log::info("wrote ", out_path, ": ", mesh.element_count(), " elements of ", length / elements,
                         " m, contact node ", mesh.contact_node, ", ", mesh.output_nodes.size(),
                         " output nodes");
  });
}
