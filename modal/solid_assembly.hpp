// Assembly of the 3D moving-element rail (docs/formulation.md §1, §2, eqs. 1.5–1.8, 2.14): the 20-node
// hexahedra of a railmodal.rail_mesh into M, K, G, A and the Winkler bed on the foot-bottom faces into
// K_w, C_w, K_cw, all sparse CSC over the mesh's DOFs 3n + i (node n, component i = x, y, z). The cyclic
// closure comes with the mesh's connectivity (the closing layer's end nodes are the first section's).
#pragma once

#include <Eigen/Dense>
#include <nlohmann/json.hpp>
#include <string>

#include "mesher/rail_mesh.hpp"
#include "modal/fe_model.hpp"
#include "modal/solid_element.hpp"

namespace railmodal::io {
class ArtifactWriter;
}

namespace railmodal::modal {

inline constexpr const char* kRail3dModel = "rail3d_moving_frame";

// Viscoelastic Winkler bed per unit rail length (eq. 2.14); longitudinal (x) and lateral (y) values are
// fractions of the vertical (z) ones (DATA.md: 10 % and 80 %).
struct WinklerBed {
  double stiffness = 43.7e6;  // vertical k_z per unit rail length (N/m²)
  double damping = 12.6e3;    // vertical c_z per unit rail length (N s/m²)
  double longitudinal_fraction = 0.1;
  double lateral_fraction = 0.8;

  Eigen::Vector3d direction_factors() const { return {longitudinal_fraction, lateral_fraction, 1.0}; }
  Eigen::Vector3d stiffness_per_length() const { return stiffness * direction_factors(); }  // k_x, k_y, k_z
  Eigen::Vector3d damping_per_length() const { return damping * direction_factors(); }      // c_x, c_y, c_z
};

// InputError naming `source` and the field for a negative or non-finite value.
void validate(const WinklerBed& bed, const std::string& source);

// The FE model of eq. (R) for the rail mesh; contact DOFs = x, y, z of the contact node, output DOFs =
// x, y, z of each output node (3 per node, in node order); the mirror map when the nodes are symmetric
// about y = 0. Summed on the node adjacency pattern, layers
// of one colour in parallel (OpenMP; formulation §1.8).
// NumericalError naming the element or face on a non-positive Jacobian; InputError if the mesh has bed
// faces but no positive foot width.
FeModel assemble_rail(const mesher::RailMesh& mesh, const SolidMaterial& material, const WinklerBed& bed);

// Root attributes of a rail3d FE artifact: E, ν, ρ, k_x, k_y, k_z, c_x, c_y, c_z, the foot width b_f and
// the volume and mass of the mesh.
void write_rail_parameters(const mesher::RailMesh& mesh, const SolidMaterial& material, const WinklerBed& bed,
                           const FeModel& fe, io::ArtifactWriter& writer);

}  // namespace railmodal::modal
