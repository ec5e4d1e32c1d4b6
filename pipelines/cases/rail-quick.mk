# Case rail-quick: the 3D moving-element UIC60 rail at a size for tests and the default pipeline
# (docs/mesher.md, "Presets"): 42 m cyclic rail, 72-quadrilateral section, elements of 1 cm at the
# contact section growing linearly to 2.1 m at 60 % of the half-length, uniform beyond.
# Measured (railmodal-mesh-rail 0.1.0): 2304 hexahedra in 32 layers, 11 584 nodes, 34 752 DOFs,
# min scaled Jacobian 0.100, 0.25 s.
# Profile of the rail (docs/profile-format.md); the pipeline's PROFILE=<file> replaces it.
RAIL_PROFILE := $(ROOT)/mesher/profiles/uic60.toml
# Section mesh: target edge length of the quadrilaterals (m); edge length at the crown top and radius of
# the refined zone around it (m; 0: no local refinement).
RAIL_SECTION_SIZE := 0.025
RAIL_CONTACT_SIZE := 0
RAIL_CONTACT_RADIUS := 0
# Along x: cyclic period L (m), element length at the contact section x = 0 (m), share of the half-length
# over which the element length grows linearly, element length over the uniform rest (m).
RAIL_LENGTH := 42
RAIL_H0 := 0.01
RAIL_GRADED_FRACTION := 0.6
RAIL_H_OUTER := 2.1
RAIL_MESH_ARGS := --section-size $(RAIL_SECTION_SIZE) --contact-size $(RAIL_CONTACT_SIZE) \
                  --contact-radius $(RAIL_CONTACT_RADIUS) --length $(RAIL_LENGTH) --h0 $(RAIL_H0) \
                  --graded-fraction $(RAIL_GRADED_FRACTION) --h-outer $(RAIL_H_OUTER)
