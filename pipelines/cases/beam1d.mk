# Case beam1d: the 1D moving-element rail of the reference study (docs/validation.md, DATA.md §1).
# 42 m cyclic UIC60 rail (Euler-Bernoulli, vertical bending), 100 Hermite elements, Winkler bed,
# constant moving force at the contact node, V = 300 km/h.
BEAM_LENGTH      := 42
BEAM_ELEMENTS    := 100
YOUNG            := 210e9
SECOND_MOMENT    := 3038.3e-8
MASS_PER_LENGTH  := 60.21
BED_STIFFNESS    := 43.7e6
BED_DAMPING      := 12.6e3
MODAL_DAMPING    := 0
REDUCED_MODES    := 50
STORED_MODES     := 200   # every mode of the 2 x BEAM_ELEMENTS DOFs, so the all-modes run is possible
SPEED            := 83.333333333333
FORCE            := -56.1e3
SCENARIO         := cases/beam1d.toml
WINDOW_SCENARIO  := cases/beam1d-window.toml   # the tight Runge-Kutta reference runs over the first 0.05 s
