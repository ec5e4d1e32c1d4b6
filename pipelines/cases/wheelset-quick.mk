# Case wheelset-quick: the S1002 trailer wheelset (mesher/profiles/wheelset_s1002.toml) at a size for tests
# and the quick pipeline (docs/mesher.md, "Wheelset presets"): meridian 531 quadrilaterals (60 mm, 10 mm at
# the tread), 6 angular layers (3 cm at the contact points, arc length at r0).
# Measured (railmodal-mesh-wheelset 0.1.0): 2892 hexahedra + 294 wedges, 14 373 nodes, 43 119 DOFs, 1.0 s.
include $(ROOT)/pipelines/cases/wheelset-modal.mk
WHEELSET_MESH_ARGS := --section-size 0.06 --tread-size 0.01 --tread-depth 0.02 \
  --h0 0.03 --h-outer 0.6 --graded-fraction 0.5
# Base modes stored and corrected for.
WHEELSET_MODES := 60
# The coupled run on the rail-quick preset (cases/wheelset-track.mk): 50 ms.
include $(ROOT)/pipelines/cases/wheelset-track.mk
WT_DURATION := 0.05
# The study sweep on the quick bodies: five pairs up to all stored modes (60 + 2 x 200).
WT_STUDY_WHEELSET_MODES := 12 24 36 48 60
WT_STUDY_RAIL_MODES := 40 80 120 160 200
# The linearised model's convergence in the number of modes (make wheelset-track-linear).
WT_LINEAR_WHEELSET_MODES := 24 48
WT_LINEAR_RAIL_MODES := 80 160
