# Shared by the 3D rail presets (rail-quick.mk, rail-paper.mk): what they have in common and how the
# arguments of the mesher and of the modal stage are composed from their variables (deferred with `=`, so
# a preset sets its values after including this file).
# Profile of the rail (docs/profile-format.md); the pipeline's PROFILE=<file> replaces it.
RAIL_PROFILE := $(ROOT)/mesher/profiles/uic60.toml
# Along x: cyclic period L (m), element length at the contact section x = 0 (m), share of the half-length
# over which the element length grows linearly.
RAIL_LENGTH := 42
RAIL_H0 := 0.01
RAIL_GRADED_FRACTION := 0.6
# Section mesh: edge length at the crown top and radius of the refined zone around it (m; 0: none).
RAIL_CONTACT_SIZE := 0
RAIL_CONTACT_RADIUS := 0
RAIL_MESH_ARGS = --section-size $(RAIL_SECTION_SIZE) --contact-size $(RAIL_CONTACT_SIZE) \
                 --contact-radius $(RAIL_CONTACT_RADIUS) --length $(RAIL_LENGTH) --h0 $(RAIL_H0) \
                 --graded-fraction $(RAIL_GRADED_FRACTION) --h-outer $(RAIL_H_OUTER)

# Modal stage (DATA.md §1, §4): steel; the reference bed per metre of rail, longitudinal and lateral as
# fractions of the vertical; modal damping ratio of every rail mode; the running speed, 300 km/h.
RAIL_YOUNG := 210e9
RAIL_POISSON := 0.3
RAIL_DENSITY := 7850
RAIL_BED_STIFFNESS := 43.7e6
RAIL_BED_DAMPING := 12.6e3
RAIL_BED_LONGITUDINAL_FRACTION := 0.1
RAIL_BED_LATERAL_FRACTION := 0.8
RAIL_MODAL_DAMPING := 0.005
include $(ROOT)/pipelines/cases/vehicle.mk
RAIL_SPEED := $(VEHICLE_SPEED)
# Target modes per slice of the slicing eigensolver (docs/formulation.md §2.6; the tool's default, measured
# in docs/validation.md, "Session 13").
RAIL_SLICE_MODES := 200
RAIL_FE_ARGS = --young $(RAIL_YOUNG) --poisson $(RAIL_POISSON) --density $(RAIL_DENSITY) \
               --bed-stiffness $(RAIL_BED_STIFFNESS) --bed-damping $(RAIL_BED_DAMPING) \
               --bed-longitudinal-fraction $(RAIL_BED_LONGITUDINAL_FRACTION) \
               --bed-lateral-fraction $(RAIL_BED_LATERAL_FRACTION)
# The preset's RAIL_STORED_MODES lowest modes are computed and stored; the static correction is for its
# first RAIL_REDUCED_MODES, the modes a time integration keeps.
RAIL_EIGS_ARGS = --modes $(RAIL_STORED_MODES) --modal-damping $(RAIL_MODAL_DAMPING) --solver slicing \
                 --slice-modes $(RAIL_SLICE_MODES)
RAIL_STATIC_ARGS = --modes $(RAIL_REDUCED_MODES) --speed $(RAIL_SPEED)
