// The wheelset mesh on disk: the railmodal.wheelset_mesh artifact (schema in docs/artifacts.md) and a gmsh
// .msh or VTK .vtu file of the same mesh, with nodal fields (mode shapes), for viewing.
#pragma once

#include <filesystem>
#include <string>

#include "mesher/rail_mesh_io.hpp"
#include "mesher/wheelset_description.hpp"
#include "mesher/wheelset_mesh.hpp"

namespace railmodal::io {
class ArtifactWriter;
}

namespace railmodal::mesher {

inline constexpr const char* kWheelsetMeshSchema = "railmodal.wheelset_mesh";
inline constexpr int kWheelsetMeshSchemaVersion = 1;

// Everything the stage reports about the mesh: written as root attributes and printed.
struct WheelsetMeshReport {
  MassProperties exact;    // eqs. (3.1)–(3.5): the description's section, revolved
  MassProperties section;  // eq. (3.7): the meridian mesh's section, revolved exactly
  MassProperties fe;       // eq. (3.6): the finite elements
  WheelsetMeshQuality quality;
};

// Writes every dataset and root attribute of railmodal.wheelset_mesh.
void write_wheelset_mesh(const WheelsetMesh& mesh, const WheelsetDescription& description,
                         const WheelsetMeshReport& report, io::ArtifactWriter& writer);

// Writes the mesh as gmsh MSH 4.1 ASCII: 20-node hexahedra and 15-node wedges in the physical volume
// "wheelset" (element tags: the hexahedra, then the wedges, in the artifact's order), the journal and
// tread faces in the physical surfaces "journal_left", "journal_right", "tread_left", "tread_right", the
// contact nodes as the physical points "contact_left", "contact_right", then the fields (nodal vectors of
// the mesh's nodes, such as mode shapes) as $NodeData blocks of one view if there are any. Node tags are
// 1 + node. Atomic (a temporary renamed into place; the caller checks the destination first).
void write_wheelset_msh(const WheelsetMesh& mesh, const std::filesystem::path& path,
                        const NodalVectorFields& fields = {});

// Writes the mesh as a VTK XML unstructured grid (ParaView): the hexahedra as VTK_QUADRATIC_HEXAHEDRON,
// then the wedges as VTK_QUADRATIC_WEDGE, their nodes in VTK's order, with one point-data array per field,
// the first one active as the vectors to warp by. ASCII, full double precision; atomic like
// write_wheelset_msh.
void write_wheelset_vtu(const WheelsetMesh& mesh, const std::filesystem::path& path,
                        const NodalVectorFields& fields = {});

// The mesh's nodes with its hexahedra and wedges in VTK's order (the cells write_wheelset_vtu writes).
VtkGrid wheelset_vtk_grid(const WheelsetMesh& mesh);

// A railmodal.wheelset_mesh artifact as read back: the mesh and the material and geometry facts the
// assembly needs from the description it was made from.
struct StoredWheelsetMesh {
  WheelsetMesh mesh;
  double density = 0;             // ρ of the description (kg/m³)
  double taping_line_radius = 0;  // r0 (m): the spin is Ω = V / r0
};

// Reads and validates (validate_wheelset_mesh) a railmodal.wheelset_mesh artifact; the meridian's outline
// and axis nodes are recovered from its quadrilaterals. InputError naming the file and dataset for a wrong
// schema, a size mismatch, an index out of range or a defect of the mesh.
StoredWheelsetMesh read_wheelset_mesh(const std::filesystem::path& path);

}  // namespace railmodal::mesher
