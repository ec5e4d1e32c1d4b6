# End-to-end runs: each stage tool turns artifact files into the next artifact, so make re-runs only
# what is stale. Usage (docs/usage.md):
#   make -C pipelines beam1d                 # 1D moving-element rail, the three solutions, figure + summary
#   make -C pipelines beam1d BUILD_DIR=... OUT=...
#   make -C pipelines rail-mesh [CASE=quick|paper|paper-density] [PROFILE=<rail profile file>]   # 3D rail mesh + .msh
#   make -C pipelines rail [CASE=quick|paper|paper-density] [PROFILE=<rail profile file>]  # + FE, modes, static, summary
#   make -C pipelines -j2 rail-study [CASE=quick|paper|paper-density] [STUDY_MODES="40 80"]  # + the scheme/mode sweep
#   make -C pipelines wheelset [CASE=quick|paper] [WHEELSET=<wheelset file>]  # mesh, FE, modes, static, summary
#   make -C pipelines contact-geometry [WHEEL=<wheel profile>] [PROFILE=<rail profile>]  # Δr, angles, figure
#   make -C pipelines wheelset-track [CASE=quick|paper]  # the coupled wheelset on two rails: FOH, Newmark, reference
#   make -C pipelines -j2 wheelset-track-study [CASE=quick|paper] [WT_STUDY_WHEELSET_MODES="12 60"] \
#        [WT_STUDY_RAIL_MODES="40 200"] [WT_STUDY_DORMAND_PRINCE=yes|no]  # + the sweep over the mode counts
#   make -C pipelines wheelset-track-linear [CASE=quick|paper]  # the linearised model: receptances, stability,
#        analytic response against the non-linear run, figures
# A stage also re-runs when its arguments change: each stage's arguments are kept in a .args file that
# is rewritten only when they differ.

ROOT      := $(abspath $(dir $(lastword $(MAKEFILE_LIST)))..)
BUILD_DIR ?= $(ROOT)/build
OUT       ?= $(ROOT)/pipelines/runs
BIN       := $(abspath $(BUILD_DIR))/bin
PYTHON    ?= /usr/bin/python3
PIPE      := $(ROOT)/pipelines

.PHONY: all beam1d rail-mesh rail rail-study wheelset wheelset-track wheelset-track-study wheelset-track-linear \
        contact-geometry clean
all: beam1d

# $(call args_file,path,arguments): path of a file holding `arguments`, rewritten only when they change.
# An existing file is brought up to date while the makefile is read; a missing one is written by its own
# rule (run under -n and -q too, `+`) only when a goal needs it, so that `make rail` creates no study/args/
# and `make beam1d` no rail directory.
args_file = $(eval $1: ; +@mkdir -p $$(@D) && printf '%s\n' '$2' > $$@)$(shell [ ! -f $1 ] || printf '%s\n' '$2' | cmp -s - $1 || printf '%s\n' '$2' > $1)$1

# ---------------------------------------------------------------------------------------------------------
# beam1d
include $(PIPE)/cases/beam1d.mk
B1 := $(abspath $(OUT))/beam1d
B1_SCENARIO := $(PIPE)/$(SCENARIO)
B1_SCENARIO_rk-tight := $(PIPE)/$(WINDOW_SCENARIO)

B1_MESH_ARGS   := --length $(BEAM_LENGTH) --elements $(BEAM_ELEMENTS)
B1_FE_ARGS     := --young $(YOUNG) --second-moment $(SECOND_MOMENT) --mass-per-length $(MASS_PER_LENGTH) \
                  --bed-stiffness $(BED_STIFFNESS) --bed-damping $(BED_DAMPING)
B1_EIGS_ARGS   := --modes $(STORED_MODES) --modal-damping $(MODAL_DAMPING)
B1_STATIC_ARGS := --modes $(REDUCED_MODES) --speed $(SPEED)

$(B1)/beam.mesh.h5: $(BIN)/railmodal-mesh-beam $(call args_file,$(B1)/args/mesh,$(B1_MESH_ARGS))
	$< $(B1_MESH_ARGS) --overwrite --quiet -o $@
$(B1)/beam.fe.h5: $(BIN)/railmodal-assemble $(B1)/beam.mesh.h5 $(call args_file,$(B1)/args/fe,$(B1_FE_ARGS))
	$< --mesh $(B1)/beam.mesh.h5 $(B1_FE_ARGS) --overwrite --quiet -o $@
$(B1)/beam.modes.h5: $(BIN)/railmodal-eigs $(B1)/beam.fe.h5 $(call args_file,$(B1)/args/eigs,$(B1_EIGS_ARGS))
	$< --fe $(B1)/beam.fe.h5 $(B1_EIGS_ARGS) --overwrite --quiet -o $@
$(B1)/beam.static.h5: $(BIN)/railmodal-static $(B1)/beam.fe.h5 $(B1)/beam.modes.h5 \
                      $(call args_file,$(B1)/args/static,$(B1_STATIC_ARGS))
	$< --fe $(B1)/beam.fe.h5 --modes-file $(B1)/beam.modes.h5 $(B1_STATIC_ARGS) --overwrite --quiet -o $@
$(B1)/analytic.h5: $(BIN)/railmodal-beam-analytic $(B1)/beam.fe.h5 \
                   $(call args_file,$(B1)/args/analytic,--speed $(SPEED) --load $(FORCE))
	$< --fe $(B1)/beam.fe.h5 --speed $(SPEED) --load $(FORCE) --overwrite --quiet -o $@

# Solutions: physical coordinates, REDUCED_MODES modes, REDUCED_MODES modes + static correction, and all
# modes; schemes: decoupled FOH/ZOH, Newmark, Dormand-Prince with ode45's defaults and at RelTol 1e-10.
B1_MODEL_physical  := --fe $(B1)/beam.fe.h5
B1_MODEL_modal     := --modes-file $(B1)/beam.modes.h5 --modes $(REDUCED_MODES)
B1_MODEL_corrected := --modes-file $(B1)/beam.modes.h5 --modes $(REDUCED_MODES) --static $(B1)/beam.static.h5
B1_MODEL_allmodes  := --modes-file $(B1)/beam.modes.h5
B1_SCHEME_decoupled-foh := --scheme decoupled --hold foh
B1_SCHEME_decoupled-zoh := --scheme decoupled --hold zoh
B1_SCHEME_newmark       := --scheme newmark
B1_SCHEME_ode45         := --scheme dormand-prince
B1_SCHEME_rk-tight      := --scheme dormand-prince --rel-tol 1e-10 --abs-tol 1e-16

B1_RUNS := $(foreach m,physical modal corrected,$(foreach s,decoupled-foh decoupled-zoh newmark ode45,$m.$s)) \
           physical.rk-tight allmodes.decoupled-foh

# $(call b1_run,model,scheme): the scheme's own scenario if it has one (B1_SCENARIO_<scheme>).
b1_scenario = $(or $(B1_SCENARIO_$1),$(B1_SCENARIO))
define b1_run
$(B1)/$1.$2.result.h5: $(BIN)/railmodal-solve $(call b1_scenario,$2) $(if $(filter physical,$1),$(B1)/beam.fe.h5,$(B1)/beam.modes.h5) \
                       $(if $(filter corrected,$1),$(B1)/beam.static.h5) \
                       $$(call args_file,$(B1)/args/$1.$2,$(B1_MODEL_$1) $(B1_SCHEME_$2))
	$$< --scenario $(call b1_scenario,$2) $(B1_MODEL_$1) $(B1_SCHEME_$2) --overwrite --quiet -o $$@
endef
$(foreach r,$(B1_RUNS),$(eval $(call b1_run,$(basename $r),$(subst .,,$(suffix $r)))))

B1_RESULTS := $(foreach r,$(B1_RUNS),$(B1)/$r.result.h5)
$(B1)/summary.json: $(PIPE)/plot/beam1d_summary.py $(B1_RESULTS) $(B1)/analytic.h5 $(PIPE)/cases/beam1d.mk
	$(PYTHON) $< --dir $(B1) --reduced-modes $(REDUCED_MODES) --figure $(B1)/contact_displacement.png -o $@
	@echo "beam1d: wrote $@ and $(B1)/contact_displacement.png"

# No recipe of its own, so `make -q beam1d` tells whether anything is stale.
beam1d: $(B1)/summary.json

# ---------------------------------------------------------------------------------------------------------
# 3D rail: CASE selects the preset (cases/rail-$(CASE).mk), PROFILE another rail profile than UIC60.
CASE ?= quick
include $(PIPE)/cases/rail-$(CASE).mk
PROFILE ?= $(RAIL_PROFILE)
RAIL := $(abspath $(OUT))/rail-$(CASE)-$(basename $(notdir $(PROFILE)))

$(RAIL)/rail.mesh.h5: $(BIN)/railmodal-mesh-rail $(PROFILE) \
                      $(call args_file,$(RAIL)/args/mesh,-p $(abspath $(PROFILE)) $(RAIL_MESH_ARGS))
	$< -p $(PROFILE) $(RAIL_MESH_ARGS) --overwrite --quiet -o $@
# No recipe of its own, so `make -q rail-mesh` tells whether anything is stale.
rail-mesh: $(RAIL)/rail.mesh.h5

# The modal stage of the same rail: FE matrices, base modes and reduced model, static correction at V
# (arguments composed in cases/rail-mesh.mk from the preset's variables).
$(RAIL)/rail.fe.h5: $(BIN)/railmodal-assemble $(RAIL)/rail.mesh.h5 \
                    $(call args_file,$(RAIL)/args/fe,$(RAIL_FE_ARGS))
	$< --mesh $(RAIL)/rail.mesh.h5 $(RAIL_FE_ARGS) --overwrite --quiet -o $@
$(RAIL)/rail.modes.h5: $(BIN)/railmodal-eigs $(RAIL)/rail.fe.h5 \
                       $(call args_file,$(RAIL)/args/eigs,$(RAIL_EIGS_ARGS))
	$< --fe $(RAIL)/rail.fe.h5 $(RAIL_EIGS_ARGS) --overwrite -o $@  # progress per slice on the terminal
$(RAIL)/rail.static.h5: $(BIN)/railmodal-static $(RAIL)/rail.fe.h5 $(RAIL)/rail.modes.h5 \
                        $(call args_file,$(RAIL)/args/static,$(RAIL_STATIC_ARGS))
	$< --fe $(RAIL)/rail.fe.h5 --modes-file $(RAIL)/rail.modes.h5 $(RAIL_STATIC_ARGS) --overwrite --quiet -o $@
$(RAIL)/summary.json: $(PIPE)/plot/rail_summary.py $(RAIL)/rail.modes.h5 $(RAIL)/rail.static.h5
	$(PYTHON) $< --dir $(RAIL) -o $@
# No recipe of its own, so `make -q rail` tells whether anything is stale.
rail: $(RAIL)/summary.json

# The rail study (cases/rail-study.mk): roughness, the contact force of a rigid wheel on all stored modes,
# then every scheme on the first m modes (+ STUDY_STATIC) for each m of STUDY_MODES under that force.
STUDY := $(RAIL)/study
STUDY_LARGEST := $(shell printf "%s\n" $(STUDY_MODES) | sort -n | tail -n 1)
$(STUDY)/rail.roughness.h5: $(BIN)/railmodal-roughness \
                            $(call args_file,$(STUDY)/args/roughness,$(RAIL_LENGTH) $(RAIL_SPEED) $(STUDY_STEP) $(STUDY_SEED))
	$< --length $(RAIL_LENGTH) --speed $(RAIL_SPEED) --time-step $(STUDY_STEP) --seed $(STUDY_SEED) \
	   --overwrite --quiet -o $@
$(STUDY)/contact.h5: $(BIN)/railmodal-contact-force $(RAIL)/rail.modes.h5 $(RAIL)/rail.static.h5 \
                     $(STUDY)/rail.roughness.h5 $(call args_file,$(STUDY)/args/contact,$(STUDY_FORCE_ARGS))
	$< --modes-file $(RAIL)/rail.modes.h5 --static $(RAIL)/rail.static.h5 --roughness $(STUDY)/rail.roughness.h5 \
	   $(STUDY_FORCE_ARGS) --overwrite --quiet -o $@
# Scenarios: the dynamic contact force pushing the contact node down (its x, y, z DOFs), from rest.
study_scenario = printf 'speed = %s\n[load]\ntype = "series"\nfile = "contact.h5"\ndirection = [0.0, 0.0, -1.0]\n[time]\nend = %s\nstep = %s\n' $(RAIL_SPEED) $1 $(STUDY_STEP) > $@
$(STUDY)/study.toml: $(call args_file,$(STUDY)/args/scenario,$(RAIL_SPEED) $(STUDY_DURATION) $(STUDY_STEP))
	$(call study_scenario,$(STUDY_DURATION))
$(STUDY)/check.toml: $(call args_file,$(STUDY)/args/check,$(RAIL_SPEED) $(STUDY_CHECK_DURATION) $(STUDY_STEP))
	$(call study_scenario,$(STUDY_CHECK_DURATION))

STUDY_SCHEME_decoupled-foh := --scheme decoupled --hold foh
STUDY_SCHEME_decoupled-zoh := --scheme decoupled --hold zoh
STUDY_SCHEME_newmark       := --scheme newmark
STUDY_SCHEME_ode45         := --scheme dormand-prince
STUDY_SCHEME_rk-tight      := --scheme dormand-prince --rel-tol 1e-9 --abs-tol 1e-15
# $(call study_run,name,modes,scheme,scenario); one thread per run: make -j spreads the runs over the cores.
define study_run
$(STUDY)/$1.result.h5: $(BIN)/railmodal-solve $(STUDY)/$4.toml $(STUDY)/contact.h5 $(RAIL)/rail.modes.h5 \
                       $(RAIL)/rail.static.h5 $$(call args_file,$(STUDY)/args/$1,$2 $(STUDY_STATIC) $(STUDY_SCHEME_$3))
	OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 $$< --scenario $(STUDY)/$4.toml --modes-file $(RAIL)/rail.modes.h5 \
	   --modes $2 $(STUDY_STATIC) $(STUDY_SCHEME_$3) --overwrite --quiet -o $$@
endef
$(foreach m,$(STUDY_MODES),$(foreach s,$(STUDY_SCHEMES),$(eval $(call study_run,m$m.$s,$m,$s,study))))
$(eval $(call study_run,check.decoupled-foh,$(STUDY_CHECK_MODES),decoupled-foh,check))
$(eval $(call study_run,check.rk-tight,$(STUDY_CHECK_MODES),rk-tight,check))

STUDY_RESULTS := $(foreach m,$(STUDY_MODES),$(foreach s,$(STUDY_SCHEMES),$(STUDY)/m$m.$s.result.h5)) \
                 $(STUDY)/check.decoupled-foh.result.h5 $(STUDY)/check.rk-tight.result.h5
$(STUDY)/study.csv: $(PIPE)/plot/rail_study.py $(PIPE)/plot/mode_study.py $(STUDY_RESULTS) \
                    $(call args_file,$(STUDY)/args/table,$(STUDY_MODES) $(STUDY_SCHEMES))
	$(PYTHON) $< --dir $(STUDY) --modes $(STUDY_MODES) --schemes $(STUDY_SCHEMES) -o $@
# No recipe of its own, so `make -q rail-study` tells whether anything is stale.
rail-study: $(STUDY)/study.csv

# ---------------------------------------------------------------------------------------------------------
# Flexible rotating wheelset: CASE selects the preset (cases/wheelset-$(CASE).mk: quick or paper), WHEELSET
# another wheelset description than the S1002 trailer wheelset.
WHEELSET_CASE_FILE := $(wildcard $(PIPE)/cases/wheelset-$(CASE).mk)
ifneq ($(WHEELSET_CASE_FILE),)
include $(WHEELSET_CASE_FILE)
endif
WS := $(abspath $(OUT))/wheelset-$(CASE)-$(basename $(notdir $(WHEELSET)))
$(WS)/wheelset.mesh.h5: $(BIN)/railmodal-mesh-wheelset $(WHEELSET) \
                        $(call args_file,$(WS)/args/mesh,-w $(abspath $(WHEELSET)) $(WHEELSET_MESH_ARGS))
	$< -w $(WHEELSET) $(WHEELSET_MESH_ARGS) --overwrite --quiet -o $@
$(WS)/wheelset.fe.h5: $(BIN)/railmodal-assemble $(WS)/wheelset.mesh.h5 \
                      $(call args_file,$(WS)/args/fe,$(WHEELSET_FE_ARGS))
	$< --mesh $(WS)/wheelset.mesh.h5 $(WHEELSET_FE_ARGS) --overwrite --quiet -o $@
$(WS)/wheelset.modes.h5: $(BIN)/railmodal-eigs $(WS)/wheelset.fe.h5 \
                         $(call args_file,$(WS)/args/eigs,$(WHEELSET_EIGS_ARGS))
	$< --fe $(WS)/wheelset.fe.h5 $(WHEELSET_EIGS_ARGS) --overwrite -o $@  # progress per slice on the terminal
$(WS)/wheelset.static.h5: $(BIN)/railmodal-static $(WS)/wheelset.fe.h5 $(WS)/wheelset.modes.h5 \
                          $(call args_file,$(WS)/args/static,$(WHEELSET_STATIC_ARGS))
	$< --fe $(WS)/wheelset.fe.h5 --modes-file $(WS)/wheelset.modes.h5 $(WHEELSET_STATIC_ARGS) --overwrite --quiet -o $@
$(WS)/summary.json: $(PIPE)/plot/wheelset_summary.py $(WS)/wheelset.mesh.h5 $(WS)/wheelset.modes.h5 \
                    $(WS)/wheelset.static.h5
	$(PYTHON) $< --dir $(WS) --modes-csv $(WS)/modes.csv -o $@
# No recipe of its own, so `make -q wheelset` tells whether anything is stale.
ifneq ($(WHEELSET_CASE_FILE),)
wheelset: $(WS)/summary.json
else
wheelset:
	@echo "wheelset: no preset pipelines/cases/wheelset-$(CASE).mk (CASE=quick or paper)" >&2; exit 2
endif

# ---------------------------------------------------------------------------------------------------------
# The coupled wheelset on two rails (cases/wheelset-track.mk): the preset's wheelset and rail, both corrected,
# two roughness profiles, the scenario, the decoupled FOH and Newmark runs, FOH with the exact non-steady
# theory, a Dormand–Prince reference over WT_REFERENCE_DURATION, and the summary
# (pipelines/plot/wheelset_track_summary.py).
WT := $(WS)-on-$(notdir $(RAIL))
$(WT)/%.roughness.h5: $(BIN)/railmodal-roughness $(call args_file,$(WT)/args/roughness,$(RAIL_LENGTH) $(VEHICLE_SPEED) $(WT_STEP) $(WT_SEEDS))
	$< --length $(RAIL_LENGTH) --speed $(VEHICLE_SPEED) --time-step $(WT_STEP) \
	   --seed $(word $(if $(filter left,$*),1,2),$(WT_SEEDS)) --overwrite --quiet -o $@
# $(call wt_scenario,duration,wheelset modes,rail modes,roughness folder,creep): the coupled scenario
# (docs/usage.md) into $@; without mode counts all stored modes, the roughness beside the scenario unless a
# folder is given, the creep model WT_CREEP unless given.
wt_scenario = printf 'speed = %s\n[wheelset]\nmodes = "%s"\nstatic = "%s"\n$(if $2,mode_count = $2\n)[rail]\nmodes = "%s"\nstatic = "%s"\n$(if $3,mode_count = $3\n)[roughness]\nleft = "$4left.roughness.h5"\nright = "$4right.roughness.h5"\n[contact]\nwheel_profile = "%s"\nrail_profile = "%s"\ncreep = "%s"\n[time]\nend = %s\nstep = %s\n' \
  $(VEHICLE_SPEED) $(WS)/wheelset.modes.h5 $(WS)/wheelset.static.h5 $(RAIL)/rail.modes.h5 $(RAIL)/rail.static.h5 \
  $(ROOT)/mesher/profiles/s1002.toml $(PROFILE) $(or $5,$(WT_CREEP)) $1 $(WT_STEP) > $@
# $(call wt_scenario_args,duration,creep): what the scenario is made from, for its args file.
wt_scenario_args = $(VEHICLE_SPEED) $1 $(WT_STEP) $(or $2,$(WT_CREEP)) $(WS) $(RAIL)
$(WT)/scenario.toml: $(call args_file,$(WT)/args/scenario,$(call wt_scenario_args,$(WT_DURATION)))
	$(call wt_scenario,$(WT_DURATION))
$(WT)/exact.toml: $(call args_file,$(WT)/args/exact,$(call wt_scenario_args,$(WT_DURATION),exact))
	$(call wt_scenario,$(WT_DURATION),,,,exact)
$(WT)/reference.toml: $(call args_file,$(WT)/args/reference-scenario,$(call wt_scenario_args,$(WT_REFERENCE_DURATION)))
	$(call wt_scenario,$(WT_REFERENCE_DURATION))
# What every coupled run reads besides its scenario.
WT_BODIES := $(WT)/left.roughness.h5 $(WT)/right.roughness.h5 $(WS)/wheelset.modes.h5 $(WS)/wheelset.static.h5 \
             $(RAIL)/rail.modes.h5 $(RAIL)/rail.static.h5
WT_INPUTS := $(BIN)/railmodal-wheelset-track $(WT)/scenario.toml $(WT_BODIES)
$(WT)/foh.coupled.h5: $(WT_INPUTS)
	$< -s $(WT)/scenario.toml --scheme decoupled --hold foh --overwrite --quiet -o $@
$(WT)/newmark.coupled.h5: $(WT_INPUTS)
	$< -s $(WT)/scenario.toml --scheme newmark --overwrite --quiet -o $@
$(WT)/exact.coupled.h5: $(BIN)/railmodal-wheelset-track $(WT)/exact.toml $(WT_BODIES)
	$< -s $(WT)/exact.toml --scheme decoupled --hold foh --overwrite --quiet -o $@
$(WT)/reference.coupled.h5: $(BIN)/railmodal-wheelset-track $(WT)/reference.toml $(WT_BODIES) \
                            $(call args_file,$(WT)/args/reference,$(WT_REFERENCE_ARGS))
	$< -s $(WT)/reference.toml --scheme dormand-prince $(WT_REFERENCE_ARGS) --overwrite --quiet -o $@
$(WT)/summary.json: $(PIPE)/plot/wheelset_track_summary.py $(PIPE)/plot/mode_study.py $(WT)/foh.coupled.h5 \
                    $(WT)/newmark.coupled.h5 $(WT)/exact.coupled.h5 $(WT)/reference.coupled.h5
	$(PYTHON) $< --dir $(WT) -o $@

# The study sweep (cases/wheelset-track.mk): for each pair k of WT_STUDY_WHEELSET_MODES and WT_STUDY_RAIL_MODES,
# w<wheelset modes>-r<rail modes>.<scheme>.coupled.h5 on the first modes of each body (+ the static corrections
# re-derived for them) over WT_STUDY_DURATION, one thread per run and its whole wall time and peak memory kept
# in <run>.time; with WT_STUDY_DORMAND_PRINCE=yes a Dormand–Prince run at the largest pair (most modes in all).
WT_STUDY := $(WT)/study
WT_STUDY_PAIRS := $(join $(addprefix w,$(WT_STUDY_WHEELSET_MODES)),$(addprefix -r,$(WT_STUDY_RAIL_MODES)))
WT_STUDY_LARGEST := $(shell printf '%s\n' $(WT_STUDY_PAIRS) | awk -F'[wr-]+' '{print $$2 + 2 * $$3, $$0}' | \
                      sort -n | tail -n 1 | cut -d' ' -f2)
# The Dormand–Prince run, the longest, first: make -j starts it at once beside the others.
WT_STUDY_RUNS := $(if $(filter yes,$(WT_STUDY_DORMAND_PRINCE)),$(WT_STUDY_LARGEST).dormand-prince) \
                 $(foreach p,$(WT_STUDY_PAIRS),$p.decoupled-foh $p.newmark)
WT_STUDY_SCHEME_decoupled-foh := --scheme decoupled --hold foh
WT_STUDY_SCHEME_newmark := --scheme newmark
WT_STUDY_SCHEME_dormand-prince := --scheme dormand-prince $(WT_REFERENCE_ARGS)
# $(call wt_study_pair,wheelset modes,rail modes): the pair's scenario.
define wt_study_pair
$(WT_STUDY)/w$1-r$2.toml: $$(call args_file,$(WT_STUDY)/args/w$1-r$2,$(call wt_scenario_args,$(WT_STUDY_DURATION)) $1 $2)
	$$(call wt_scenario,$(WT_STUDY_DURATION),$1,$2,$(WT)/)
endef
# $(call wt_study_run,pair,scheme): one run, timed end to end by /usr/bin/time (elapsed s, peak resident KiB).
define wt_study_run
$(WT_STUDY)/$1.$2.coupled.h5: $(BIN)/railmodal-wheelset-track $(WT_STUDY)/$1.toml $(WT_BODIES) \
                              $$(call args_file,$(WT_STUDY)/args/$1.$2,$(WT_STUDY_SCHEME_$2))
	OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 /usr/bin/time -f '%e %M' -o $(WT_STUDY)/$1.$2.time \
	  $$< -s $(WT_STUDY)/$1.toml $(WT_STUDY_SCHEME_$2) --overwrite --quiet -o $$@
endef
$(foreach p,$(WT_STUDY_PAIRS),$(eval $(call wt_study_pair,$(patsubst w%,%,$(firstword $(subst -r, ,$p))),$(lastword $(subst -r, ,$p)))))
$(foreach r,$(WT_STUDY_RUNS),$(eval $(call wt_study_run,$(basename $r),$(subst .,,$(suffix $r)))))
# The table re-made when the sweep changes, a subset of runs already made included.
WT_STUDY_TABLE_ARGS := --wheelset-modes $(WT_STUDY_WHEELSET_MODES) --rail-modes $(WT_STUDY_RAIL_MODES) \
                       $(if $(filter yes,$(WT_STUDY_DORMAND_PRINCE)),--dormand-prince)
$(WT_STUDY)/study.csv: $(PIPE)/plot/wheelset_track_study.py $(PIPE)/plot/wheelset_track_summary.py \
                       $(PIPE)/plot/mode_study.py $(foreach r,$(WT_STUDY_RUNS),$(WT_STUDY)/$r.coupled.h5) \
                       $(call args_file,$(WT_STUDY)/args/table,$(WT_STUDY_TABLE_ARGS))
	$(PYTHON) $< --dir $(WT_STUDY) $(WT_STUDY_TABLE_ARGS) -o $@

# The linearised model (cases/wheelset-track.mk; formulation §6.8): on the coupled run's scenario, the
# receptances, the stability eigenvalues over WT_LINEAR_SPEEDS and, at the run's speed, over the mode pairs of
# WT_LINEAR_WHEELSET_MODES / WT_LINEAR_RAIL_MODES (the convergence in the number of modes), the analytic
# response without friction against the non-linear FOH run, and their figures (pipelines/plot/linear_*.py).
WTL := $(WT)/linear
WTL_OPTIONS := --attack-angle $(WT_ATTACK_ANGLE)
WTL_PAIRS := $(join $(addprefix w,$(WT_LINEAR_WHEELSET_MODES)),$(addprefix -r,$(WT_LINEAR_RAIL_MODES)))
WTL_INPUTS := $(BIN)/railmodal-linear $(WT)/scenario.toml $(WT_BODIES) $(call args_file,$(WTL)/args/options,$(WTL_OPTIONS))
$(WTL)/receptance.csv: $(WTL_INPUTS)
	$< receptance -s $(WT)/scenario.toml $(WTL_OPTIONS) --overwrite --quiet -o $@
$(WTL)/stability.csv: $(WTL_INPUTS) $(call args_file,$(WTL)/args/speeds,$(WT_LINEAR_SPEEDS))
	$< stability -s $(WT)/scenario.toml $(WTL_OPTIONS) --speeds $(subst $(eval) ,$(comma),$(strip $(WT_LINEAR_SPEEDS))) \
	   --overwrite --quiet -o $@
$(WTL)/response.linear_response.h5: $(WTL_INPUTS)
	$< response -s $(WT)/scenario.toml $(WTL_OPTIONS) --friction 0 --overwrite --quiet -o $@
# $(call wtl_pair,wheelset modes,rail modes): the stability at the run's speed on the first modes of each body.
define wtl_pair
$(WTL)/w$1-r$2.toml: $$(call args_file,$(WTL)/args/w$1-r$2,$(call wt_scenario_args,$(WT_DURATION)) $1 $2)
	$$(call wt_scenario,$(WT_DURATION),$1,$2,$(WT)/)
$(WTL)/w$1-r$2.stability.csv: $(WTL_INPUTS) $(WTL)/w$1-r$2.toml
	$$< stability -s $(WTL)/w$1-r$2.toml $(WTL_OPTIONS) --overwrite --quiet -o $$@
endef
$(foreach p,$(WTL_PAIRS),$(eval $(call wtl_pair,$(patsubst w%,%,$(firstword $(subst -r, ,$p))),$(lastword $(subst -r, ,$p)))))
$(WTL)/receptance.png: $(PIPE)/plot/linear_receptances.py $(WTL)/receptance.csv
	$(PYTHON) $< $(WTL)/receptance.csv -o $(WTL)/receptance
	@touch $@
$(WTL)/stability.png: $(PIPE)/plot/linear_stability.py $(WTL)/stability.csv $(foreach p,$(WTL_PAIRS),$(WTL)/$p.stability.csv)
	$(PYTHON) $< $(WTL)/stability.csv -o $(WTL)/stability
	@touch $@
$(WTL)/response.png: $(PIPE)/plot/linear_response.py $(WTL)/response.linear_response.h5 $(WT)/foh.coupled.h5
	$(PYTHON) $< $(WTL)/response.linear_response.h5 $(WT)/foh.coupled.h5 -o $(WTL)/response
	@touch $@
comma := ,

ifneq ($(WHEELSET_CASE_FILE),)
wheelset-track-linear: $(WTL)/receptance.png $(WTL)/stability.png $(WTL)/response.png
wheelset-track: $(WT)/summary.json
ifneq ($(words $(WT_STUDY_WHEELSET_MODES)),$(words $(WT_STUDY_RAIL_MODES)))
wheelset-track-study:
	@echo "wheelset-track-study: WT_STUDY_WHEELSET_MODES and WT_STUDY_RAIL_MODES pair up: as many of each" >&2; exit 2
else
wheelset-track-study: $(WT_STUDY)/study.csv
endif
else
wheelset-track wheelset-track-study wheelset-track-linear:
	@echo "$@: no preset pipelines/cases/wheelset-$(CASE).mk (CASE=quick or paper)" >&2; exit 2
endif

# ---------------------------------------------------------------------------------------------------------
# Rigid contact geometry of a wheelset on its rails (docs/usage.md): WHEEL on PROFILE, the default placement.
WHEEL ?= $(ROOT)/mesher/profiles/s1002.toml
CG := $(abspath $(OUT))/contact-geometry-$(basename $(notdir $(WHEEL)))-$(basename $(notdir $(PROFILE)))
$(CG)/geometry.csv: $(BIN)/railmodal-contact $(WHEEL) $(PROFILE)
	@mkdir -p $(@D)
	$< geometry --wheel $(WHEEL) --rail $(PROFILE) -o $@ --h5 $(CG)/geometry.contact_geometry.h5 --overwrite
$(CG)/contact_geometry.png: $(PIPE)/plot/contact_geometry.py $(CG)/geometry.csv
	$(PYTHON) $< $(CG)/geometry.csv $@
contact-geometry: $(CG)/contact_geometry.png

clean:
	rm -rf $(abspath $(OUT))
