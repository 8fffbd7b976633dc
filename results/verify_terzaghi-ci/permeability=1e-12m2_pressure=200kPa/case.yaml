geometry:
  width: 0.1 m
  height: 1 m
mesh:
  x:
  - length: 0.1 m
    size: 0.05 m
    grade_to: null
  y:
  - length: 1 m
    size: 0.05 m
    grade_to: null
materials:
  soil:
    young: 10 MPa
    poisson: 0.25
    porosity: 0.3
    permeability: 1e-12 m^2
default_material: soil
fluid:
  bulk_modulus: 2.2 GPa
  density: 1000 kg/m^3
  viscosity: 1e-3 Pa s
flow: water
zones: {}
initial:
  pw: 0 Pa
  sigma_v: 0 Pa
  sigma_h: 0 Pa
  shear: 0.0
boundaries:
  left:
    mechanical: symmetry
    flow: no_flow
  right:
    mechanical: symmetry
    flow: no_flow
  bottom:
    mechanical: symmetry
    flow: no_flow
  top:
    mechanical:
      kind: pressure
      pressure: 200 kPa
      stiffness: null
      rate: null
    flow:
      kind: pressure
      pressure: 0 Pa
  fixed_points: []
fracture: null
time:
  end: 40 s
  dt0: 1e-3 s
  dt_min: 1e-6 s
  dt_max: 0.5 s
  growth: 1.2
  cut: 0.5
  easy_iterations: 4
  max_dd: 0.5
solver:
  rtol: 1e-8
  max_newton: 25
  max_staggered: 50
  d_tol: 0.0001
  stabilisation: ppp
outputs:
  fields_at:
  - 4 s
  monitors:
    bottom:
    - 0 m
    - 0 m
    middle:
    - 0 m
    - 0.5 m
  profiles:
    axis:
      from:
      - 0 m
      - 0 m
      to:
      - 0 m
      - 1 m
      points: 41
