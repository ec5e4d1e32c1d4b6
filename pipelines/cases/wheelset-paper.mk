# Case wheelset-paper: the study's wheelset (DATA.md §1: 12 340 hexahedra, 260 145 DOFs) from the S1002
# trailer wheelset file (docs/mesher.md, "Wheelset presets"): meridian 531 quadrilaterals, 36 angular layers
# graded from 5 mm at the contact points to 0.12 m (arc length at r0).
# Measured (railmodal-mesh-wheelset 0.1.0): 17 352 hexahedra + 1764 wedges, 85 743 nodes, 257 229 DOFs
# (−1.1 % of the study's; its 12 340 elements carried 21 DOFs each, a conforming 20-node mesh ~13).
include $(ROOT)/pipelines/cases/wheelset-modal.mk
WHEELSET_MESH_ARGS := --section-size 0.06 --tread-size 0.01 --tread-depth 0.02 \
  --h0 0.005 --h-outer 0.12 --graded-fraction 0.5
# Base modes stored and corrected for.
WHEELSET_MODES := 400
# The coupled run on the rail-paper preset (cases/wheelset-track.mk): the study's 1 s.
include $(ROOT)/pipelines/cases/wheelset-track.mk
WT_DURATION := 1.0
WT_REFERENCE_DURATION := 0.005
# The study's sweep: wheelset modes 8, 16, ..., 400 with rail modes 40, 80, ..., 2000 (50 pairs, up to
# 400 + 2 x 2000 = 4400 modes); a subset by e.g. WT_STUDY_WHEELSET_MODES="8 80 400" WT_STUDY_RAIL_MODES="40 400 2000".
# No Dormand–Prince run by default (its cost per step grows as the square of the modes).
WT_STUDY_WHEELSET_MODES := $(shell seq 8 8 400)
WT_STUDY_RAIL_MODES := $(shell seq 40 40 2000)
# The linearised model's convergence in the number of modes (make wheelset-track-linear).
WT_LINEAR_WHEELSET_MODES := 100 200 300
WT_LINEAR_RAIL_MODES := 500 1000 1500
# Speeds 10 m/s apart or closer: the unstable pair's growth rates vary with speed by up to 30 % between the
# 20 m/s steps of the default (docs/validation.md); 40–100 s a speed.
WT_LINEAR_SPEEDS := 20 30 40 50 60 70 76.666666666667 83.333333333333
WT_STUDY_DORMAND_PRINCE := no
