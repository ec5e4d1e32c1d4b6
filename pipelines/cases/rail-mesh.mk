# Shared by the 3D rail presets (rail-quick.mk, rail-paper.mk): what they have in common and how the
# mesher's arguments are composed from their variables (deferred with `=`, so a preset sets its values
# after including this file).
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
