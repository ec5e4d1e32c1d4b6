# Case rail-paper: the 3D moving-element UIC60 rail at the size of the reference study (DATA.md §1:
# 8452 quadratic solids, 170 175 DOFs; docs/mesher.md, "Presets"): 42 m cyclic rail, 86-quadrilateral
# section, elements of 1 cm at the contact section growing linearly to about 0.55 m at 60 % of the
# half-length, uniform (0.56 m) beyond.
# Measured (railmodal-mesh-rail 0.1.0): 10 320 hexahedra in 120 layers, 51 600 nodes, 154 800 DOFs
# (-9 % of 170 175), min scaled Jacobian 0.126, 0.4 s. An extruded 20-node mesh carries
# 3 (4 + (1.5 B + 2) / n_quads) DOFs per element for a section of n_quads with B outline edges, about 15
# for any section fine enough for a rail; the reference's 20.1 is out of reach, so its element count and
# its DOF count cannot both be met. This case holds the DOFs, the size of the eigenproblem, within 10 %.
include $(ROOT)/pipelines/cases/rail-mesh.mk
# Target edge length of the section quadrilaterals (m); element length over the uniform outer part (m).
RAIL_SECTION_SIZE := 0.02
RAIL_H_OUTER := 0.55
# Modes computed and stored (DATA.md §1: up to about 8.5 kHz), and those the static correction is for.
RAIL_STORED_MODES := 2000
RAIL_REDUCED_MODES := 2000
# Rail study (cases/rail-study.mk): the mode counts of the sweep, m = 40, 80, ..., 2000. The whole sweep
# costs ~30 CPU hours (Newmark and ode45 grow as m² per step: 62 and > 80 min at m = 2000 on the loaded 2-core
# machine); a subset runs
# with e.g. STUDY_MODES="40 200 500 1000 2000".
include $(ROOT)/pipelines/cases/rail-study.mk
STUDY_MODES := $(shell seq 40 40 2000)
# The tight Dormand-Prince check on 500 modes: on 2000 it would cost ~25 min for 0.05 s (7 dense m² products
# per step at ~10x ode45's step count).
STUDY_CHECK_MODES := 500
