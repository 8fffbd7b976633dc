geometry:
  width: 25 mm
  height: 50 mm
mesh:
  x:
  - length: 25 mm
    size: 0.25 mm
    grade_to: null
  y:
  - length: 19.875 mm
    size: 2 mm
    grade_to: 0.25 mm
  - length: 10.25 mm
    size: 0.25 mm
    grade_to: null
  - length: 19.875 mm
    size: 0.25 mm
    grade_to: 2 mm
  refine: 2
materials:
  clay:
    young: 307 MPa
    poisson: 0.4
    porosity: 0.044
    permeability: 3.4e-21 m^2
    biot_intact: 1.0
    entry_value: null
default_material: clay
fluid:
  bulk_modulus: 2.2 GPa
  density: 1000 kg/m^3
  viscosity: 1e-3 Pa s
flow: water
two_phase: null
zones:
  injection:
    kind: injection
    x:
    - 0 mm
    - 3 mm
    y:
    - 24.875 mm
    - 25.125 mm
    rate: 0.3 kg/(m^3 s)
    fluid: null
    material: null
    pressure: null
initial:
  pw: 1 MPa
  pg: null
  sigma_v: 5 MPa
  sigma_h: 5 MPa
  shear: 0.0
boundaries:
  left:
    mechanical: symmetry
    flow: no_flow
    gas: no_flow
  right:
    mechanical: confining
    flow: drained
    gas: no_flow
  bottom:
    mechanical: confining
    flow: drained
    gas: no_flow
  top:
    mechanical: confining
    flow: drained
    gas: no_flow
  fixed_points:
  - corner: bottom_left
    direction: y
fracture:
  criterion: rankine
  length: 0.5 mm
  gc: null
  sigma_cr: 0.5 MPa
  zeta: 1.0
  rankine_stress: undegraded
  degradation_k: 1e-6
  split: spectral
  mass: lumped
  viscosity: null
time:
  end: 5000 s
  dt0: 1 s
  dt_min: 1e-3 s
  dt_max: 50 s
  growth: 1.5
  cut: 0.5
  easy_iterations: 4
  max_dd: 0.5
  max_pressure_turn: 0.04 MPa
  min_turn_step: 0.1 s
hydraulics:
  porosity_update: true
  permeability: kozeny_carman
  fracture: cubic_law
  multiplier: null
  residual_aperture: 1e-6 m
  theta_t: 50.0
  d_cr: 0.9
solver:
  rtol: 1e-8
  max_newton: 25
  reuse_factorisation: false
  chord_within_solve: true
  linear: lu
  max_staggered: 50
  d_tol: 0.0001
  stall_factor: 10.0
  anderson_depth: 0
  extrapolation: true
  monotone_history: false
  stabilisation: ppp
  scheme: staggered
outputs:
  fields_at:
  - 500 s
  monitors: {}
  profiles: {}
  mirror: null
  checkpoint_every: null
