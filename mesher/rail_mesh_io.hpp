// The rail mesh on disk: the railmodal.rail_mesh artifact (schema in docs/artifacts.md) and a gmsh .msh
// file of the same mesh for viewing.
#pragma once

#include <filesystem>
#include <string>

#include "mesher/rail_mesh.hpp"

namespace railmodal::io {
class ArtifactWriter;
}

namespace railmodal::mesher {

inline constexpr const char* kRailMeshSchema = "railmodal.rail_mesh";
inline constexpr int kRailMeshSchemaVersion = 1;

// Everything the stage reports about the mesh: written as root attributes and printed.
struct RailMeshReport {
  std::string profile_name;
  SectionProperties section;
  RailMeshQuality quality;
};

// Writes every dataset and root attribute of railmodal.rail_mesh.
void write_rail_mesh(const RailMesh& mesh, const RailMeshReport& report, io::ArtifactWriter& writer);

// Reads and validates a railmodal.rail_mesh artifact (InputError naming the file and dataset for a wrong
// schema, a size mismatch or an index out of range).
RailMesh read_rail_mesh(const std::filesystem::path& path);

// Writes the mesh as gmsh MSH 4.1 (20-node hexahedra in the physical volume "rail", the foot-bottom faces
// in the physical surface "foot_bottom", the contact node as the physical point "contact"). For a cyclic
// mesh the seam section is written twice (at −L/2 and at +L/2), so no element is drawn across the whole
// length; the file has the artifact's element count. Atomic: written under a temporary name and renamed.
void write_rail_msh(const RailMesh& mesh, const std::filesystem::path& path);

}  // namespace railmodal::mesher
