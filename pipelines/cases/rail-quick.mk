# Case rail-quick: the 3D moving-element UIC60 rail at a size for tests and the default pipeline
# (docs/mesher.md, "Presets"): 42 m cyclic rail, 72-quadrilateral section, elements of 1 cm at the
# contact section growing linearly to 2.1 m at 60 % of the half-length, uniform beyond.
# Measured (railmodal-mesh-rail 0.1.0): 2304 hexahedra in 32 layers, 11 584 nodes, 34 752 DOFs,
# min scaled Jacobian 0.100, 0.25 s.
include $(ROOT)/pipelines/cases/rail-mesh.mk
# Target edge length of the section quadrilaterals (m); element length over the uniform outer part (m).
RAIL_SECTION_SIZE := 0.025
RAIL_H_OUTER := 2.1
# Modes computed and stored, and those the static correction is for.
RAIL_STORED_MODES := 200
RAIL_REDUCED_MODES := 200
# Rail study (cases/rail-study.mk): the mode counts of the sweep.
include $(ROOT)/pipelines/cases/rail-study.mk
STUDY_MODES := 40 80 120 160 200
