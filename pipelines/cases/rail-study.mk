# The rail study (issue 5, docs/validation.md "Rail study"), shared by the 3D rail presets: the contact force
# of a rigid wheel rolling over ISO 3095 limit roughness at V (DATA.md §1), prescribed to the modal rail and
# integrated with every scheme for each mode count of the preset's STUDY_MODES.
# Time grid of the study: step and simulated time (DATA.md §1: 5e-6 s, 1 s).
STUDY_STEP := 5e-6
STUDY_DURATION := 1.0
# Seed of the roughness phases (the band levels do not depend on it).
STUDY_SEED := 1
# Rigid wheel (DATA.md §1: half the wheelset's 1375 kg and half the 120 kN axle load) and Hertz contact
# (docs/formulation.md §6.1: the default radii). The force generator runs on all stored modes.
STUDY_WHEEL_MASS := 687.5
STUDY_PRELOAD := 60e3
STUDY_FORCE_ARGS = --speed $(RAIL_SPEED) --time-step $(STUDY_STEP) --duration $(STUDY_DURATION) \
                   --wheel-mass $(STUDY_WHEEL_MASS) --preload $(STUDY_PRELOAD)
# The static correction of the runs (docs/formulation.md §5.3: derived for each m from the one artifact);
# empty: modes alone.
STUDY_STATIC = --static $(RAIL)/rail.static.h5
# Schemes of the sweep, each run an independent make target (make -j runs them side by side).
STUDY_SCHEMES := decoupled-zoh decoupled-foh newmark ode45
# The accuracy check of the reference (decoupled FOH at the largest m, exact for the piecewise-linear force
# at any m): Dormand-Prince at a tight tolerance over the first STUDY_CHECK_DURATION seconds, on
# STUDY_CHECK_MODES modes (default: the largest of the sweep).
STUDY_CHECK_DURATION := 0.05
STUDY_CHECK_MODES = $(STUDY_LARGEST)
