# The coupled wheelset/two-rail run (docs/usage.md, "Coupled wheelset/track runs"; formulation §6.7): the
# preset's wheelset (cases/wheelset-$(CASE).mk) on the preset's rail (cases/rail-$(CASE).mk), both with their
# static corrections at VEHICLE_SPEED, independent ISO 3095 limit roughness on the two rails (seeds 1, 2),
# S1002 on UIC60, μ = 0.4, FASTSIM, 5 µs steps; the decoupled FOH and Newmark runs, FOH with the exact
# non-steady theory (20 x 20 elements) over WT_DURATION (set by the preset that includes this file), and one
# Dormand–Prince reference at tight tolerance (RelTol 1e-8, AbsTol 1e-14) over WT_REFERENCE_DURATION (default
# the whole run; the paper preset's first 5 ms: its step is bound by the stability of the highest mode, 0.3 µs
# on average at 4400 modes, each step O(m²): 6 min for 5 ms, ~19 h for 1 s).
WT_STEP := 5e-6
WT_SEEDS := 1 2
WT_CREEP := fastsim
WT_REFERENCE_ARGS := --rel-tol 1e-8 --abs-tol 1e-14
WT_REFERENCE_DURATION = $(WT_DURATION)
# The study sweep (make wheelset-track-study, docs/usage.md): FOH and Newmark for each pair k of the preset's
# WT_STUDY_WHEELSET_MODES and WT_STUDY_RAIL_MODES (the k-th of each: the study's pairs (8k, 40k)), over
# WT_STUDY_DURATION (default the run's WT_DURATION); WT_STUDY_DORMAND_PRINCE=yes adds a Dormand–Prince run at
# WT_REFERENCE_ARGS on the largest pair, against which the decoupled runs' own time-discretisation error is
# measured (the paper preset turns it off: hours at 4400 modes).
WT_STUDY_DURATION = $(WT_DURATION)
WT_STUDY_DORMAND_PRINCE := yes
# The linearised model (make wheelset-track-linear, docs/usage.md): the angle of attack that gives the saturated
# creep force its direction (5 mrad: a wheelset in a curve of a few hundred metres), the speeds of the stability
# sweep, and the mode pairs of its convergence check (set by the preset).
WT_ATTACK_ANGLE := 0.005
WT_LINEAR_SPEEDS := 20 40 60 83.333333333333
