//                 railmodal-assemble: moving-frame FE matrices of the 1D rail
//
// Sample runs:
//   railmodal-assemble --mesh beam.mesh.h5 -o beam.fe.h5
//   railmodal-assemble --mesh beam.mesh.h5 -E 210e9 -I 3038.3e-8 --mass-per-length 60.21 -k 43.7e6 -c 12.6e3
//   -o beam.fe.h5
//
// Description: assembles the Hermite Euler–Bernoulli elements of a beam mesh
// into the speed-independent matrices of the rail in the frame moving with
// the vehicle (docs/formulation.md §2, eq. R):
//     M q̈ + (Cw − 2V G) q̇ + (K + Kw − V² A + V Kcw) q = F
// on a viscoelastic Winkler bed (k, c per unit rail length). The loaded DOF
// is the vertical displacement of the contact node. Writes railmodal.fe
// (docs/artifacts.md); its `parameters` hold E, I, ρA, k, c.
#include <string>

#include "common/log.hpp"
#include "common/stage_tool.hpp"
#include "mesher/beam_mesh.hpp"
#include "modal/fe_model.hpp"
#include "modal/tools/beam_property_options.hpp"

int main(int argc, char** argv) {
  railmodal::StageTool tool("assemble", "Moving-frame FE matrices of the 1D rail on a Winkler bed.");

  // 1. Options: the mesh, the section and bed properties, the output file.
  std::string mesh_path, out_path = "beam.fe.h5";
  railmodal::modal::BeamProperties properties;
  tool.app().add_option("--mesh", mesh_path, "beam mesh artifact (railmodal.beam_mesh)")->required();
  railmodal::modal::add_beam_property_options(tool.app(), properties);
  tool.app().add_option("-o,--out", out_path, "FE artifact to write (railmodal.fe)");

  return tool.run(argc, argv, [&] {
    railmodal::modal::validate(properties, "options");
    railmodal::io::check_destination(out_path, tool.overwrite());

    // 2. Read the mesh.
    const railmodal::mesher::BeamMesh mesh = railmodal::mesher::read_beam_mesh(mesh_path);

    // 3. Element matrices by Gauss quadrature, cyclic assembly (eqs. 2.1–2.5).
    const railmodal::modal::FeModel fe = railmodal::modal::assemble_beam(mesh, properties);

    // 4. Write the artifact.
    auto out = tool.create_artifact(out_path, railmodal::modal::kFeSchema, railmodal::modal::kFeSchemaVersion,
                                    {mesh_path});
    railmodal::modal::write_fe_model(fe, out);
    out.commit();
    railmodal::log::info("wrote ", out_path, ": ", fe.dof_count(), " DOFs, ", fe.M.nonZeros(),
                         " non-zeros per matrix, contact DOF ", fe.contact_dofs(0));
  });
}
