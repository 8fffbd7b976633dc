# Verification of the coupled chain injection → crack pressure → opening → propagation
# (issue #5): a toughness-dominated, volume-controlled fracture. A pre-existing crack of
# half-length a0 = 5 mm (an initial-damage band) in an impermeable elastic matrix is
# filled at a constant rate; the fluid spreads through the crack at once (fracture
# permeability 1e14 × the matrix's). Quarter domain: the crack lies on the bottom
# symmetry line, the left side is the other symmetry line, the far sides (20 a0 away)
# are free.
#
# The closed forms are for an elastic solid with fluid in the crack only. With the
# paper's Biot coefficient of 1 an impermeable matrix responds undrained (its pore fluid
# stiffens it) and the elements at the crack tip, damaged but not yet permeable, resist
# opening through their pore fluid; so the intact material here has a Biot coefficient of
# nearly 0 (`biot_intact: 0.001`, α = 0.001 + 0.999 Z(d): 1 in the crack). Exactly 0
# leaves the matrix's pressure held by its tiny storage alone, and the first
# factorisation's residual (1.6e-6) then misses the 1e-6 acceptance.
#
# Closed forms (plane strain, K_I = p√(πa) = √(E'Gc), V the volume of the whole crack):
#   V < V_c:  p = E'V/(2π a²)       V_c = √(4π Gc a0³/E')
#   V > V_c:  p = [2E'Gc²/(πV)]^(1/3),  a = [E'V²/(4πGc)]^(1/3)
# with E' = E/(1 − ν²) = 1.0417 GPa, Gc → Gc(1 + h/(2l)) = 1.25 J/m² (AT2 on a mesh of
# size h, l = 2h) and, below V_c, the AT2 crack's effective half-length
# a_eff = a0[1 + πl/(4a0(h/(2l) + 1))] (5.314 mm; 5.628 mm on the ci mesh).
# Then V_c = 4.3416e-8 m² (p_c = 0.2879 MPa); the rate 6.9466 kg/(m³ s) into the
# 0.25 × 0.25 mm quarter injection zone gives V = 4 V_c t/(100 s) (the quarter holds
# V/4), so V = V_c at 25 s and 2 V_c at 50 s. Closed-form values used below:
#   t = 12.5 s (V = 0.5 V_c): p = 0.1274 MPa (a_eff = 5.314 mm), 0.1136 MPa (5.628 mm)
#   t = 60 s  (2.4 V_c): p = 0.2150 MPa, a = 8.963 mm
#   t = 80 s  (3.2 V_c): p = 0.1954 MPa, a = 10.858 mm
#   t = 100 s (4.0 V_c): p = 0.1814 MPa, a = 12.599 mm
# The reported fracture length is measured from the injection-zone centre (0.125 mm from
# the axis) to the centroid of the farthest cracked element (h/2 inside the tip), so
# a ≈ fracture_length + 0.125 mm + h/2.
name: verify_kregime
description: Toughness-dominated volume-controlled propagation of a pressurised crack against the closed forms.
base:
  geometry: { width: "100 mm", height: "100 mm" }
  mesh:
    x:
      - { length: "16 mm", size: "0.25 mm" }
      - { length: "84 mm", size: "0.25 mm", grade_to: "10 mm" }
    y:
      - { length: "2 mm", size: "0.25 mm" }
      - { length: "98 mm", size: "0.25 mm", grade_to: "10 mm" }
  materials:
    solid: { young: "1 GPa", poisson: 0.2, porosity: 0.044, permeability: "1e-24 m^2", biot_intact: 0.001 }
  default_material: solid
  flow: water
  zones:
    crack: { kind: damage, x: ["0 mm", "5 mm"], y: ["0 mm", "0.25 mm"] }
    injection: { kind: injection, x: ["0 mm", "0.25 mm"], y: ["0 mm", "0.25 mm"], rate: "6.9466 kg/(m^3 s)" }
  initial: { pw: "0 MPa", sigma_v: "0 MPa", sigma_h: "0 MPa" }
  boundaries:
    left: { mechanical: symmetry, flow: no_flow }
    bottom: { mechanical: symmetry, flow: no_flow }
    right: { mechanical: free, flow: no_flow }
    top: { mechanical: free, flow: no_flow }
  fracture: { criterion: griffith, gc: "1 J/m^2", length: "0.5 mm", split: isotropic }
  hydraulics: { porosity_update: false, permeability: constant, fracture: multiplier, multiplier: 1e14 }
  time: { end: "100 s", dt0: "0.5 s", dt_min: "1e-4 s", dt_max: "2.5 s" }
  # The 1e14 permeability contrast puts the round-off floor of the relative flow residual
  # near 1e-8, so Newton is converged to 1e-6.
  solver: { rtol: 1e-6 }
metrics:
  times: ["12.5 s", "60 s", "80 s", "100 s"]
sweep:
  cases:
    - { label: isotropic, set: { fracture.split: isotropic } }
    - { label: spectral, set: { fracture.split: spectral } }
profiles:
  ci:
    "mesh.x[0].size": "0.5 mm"
    "mesh.x[1].size": "0.5 mm"
    "mesh.y[0].size": "0.5 mm"
    "mesh.y[1].size": "0.5 mm"
    fracture.length: "1 mm"
    zones.crack.y: ["0 mm", "0.5 mm"]
    zones.injection.x: ["0 mm", "0.5 mm"]
    zones.injection.y: ["0 mm", "0.5 mm"]
    # Four times the zone area: the same volume rate.
    zones.injection.rate: "1.7366 kg/(m^3 s)"
checks:
  - name: "below V_c (V = 0.5 V_c): p = E'V/(2π a_eff²) within 10 %"
    kind: bounds
    expr: "p_inj_mpa_at_12p5s / 0.1274 - 1"
    min: -0.1
    max: 0.1
    cases: [isotropic]
    profiles: { ci: { expr: "p_inj_mpa_at_12p5s / 0.1136 - 1" } }
  - name: "V = 2.4 V_c: p = [2E'Gc²/(πV)]^(1/3) within 10 %"
    kind: bounds
    expr: "p_inj_mpa_at_60s / 0.2150 - 1"
    min: -0.1
    max: 0.1
    cases: [isotropic]
  - name: "V = 3.2 V_c: p within 10 %"
    kind: bounds
    expr: "p_inj_mpa_at_80s / 0.1954 - 1"
    min: -0.1
    max: 0.1
    cases: [isotropic]
  - name: "V = 4 V_c: p within 10 %"
    kind: bounds
    expr: "p_inj_mpa_at_100s / 0.1814 - 1"
    min: -0.1
    max: 0.1
    cases: [isotropic]
  - name: "V = 2.4 V_c: a = [E'V²/(4πGc)]^(1/3) within 15 %"
    kind: bounds
    expr: "(fracture_length_mm_at_60s + 0.25) / 8.963 - 1"
    min: -0.15
    max: 0.15
    cases: [isotropic]
    profiles: { ci: { expr: "(fracture_length_mm_at_60s + 0.375) / 8.963 - 1" } }
  - name: "V = 4 V_c: a within 15 %"
    kind: bounds
    expr: "(fracture_length_mm_at_100s + 0.25) / 12.599 - 1"
    min: -0.15
    max: 0.15
    cases: [isotropic]
    profiles: { ci: { expr: "(fracture_length_mm_at_100s + 0.375) / 12.599 - 1" } }
