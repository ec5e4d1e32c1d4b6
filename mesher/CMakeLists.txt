# railmodal_mesher: 1D beam meshes; rail profiles, section meshes and extruded 3D rail meshes (gmsh SDK).
add_library(railmodal_mesher
  beam_mesh.cpp
  profile.cpp
  section_mesh.cpp
  section_properties.cpp
  rail_mesh.cpp
  rail_mesh_io.cpp
  rail_mesh_quality.cpp
)
target_include_directories(railmodal_mesher PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(railmodal_mesher PUBLIC railmodal_common)
# Rail profiles (TOML), section meshes (gmsh SDK).
target_link_libraries(railmodal_mesher PRIVATE tomlplusplus::tomlplusplus railmodal::gmsh)

# Stage tool: uniform cyclic 1D beam mesh -> railmodal.beam_mesh.
add_executable(railmodal-mesh-beam tools/railmodal-mesh-beam.cpp)
target_link_libraries(railmodal-mesh-beam PRIVATE railmodal_mesher)

# Stage tool: rail profile -> section mesh -> graded 20-node hexahedra -> railmodal.rail_mesh (+ .msh).
add_executable(railmodal-mesh-rail tools/railmodal-mesh-rail.cpp)
target_link_libraries(railmodal-mesh-rail PRIVATE railmodal_mesher)
