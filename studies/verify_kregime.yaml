# Verification of the coupled chain injection → crack pressure → opening → propagation
# (issue #5): a toughness-dominated, volume-controlled fracture. A pre-existing crack of
# half-length a0 = 20 mm (an initial-damage band) in an impermeable elastic matrix is
# filled at a constant rate; the fluid spreads through the crack at once (fracture
# permeability 1e14 × the matrix's). Quarter domain: the crack lies on the bottom
# symmetry line, the left side is the other symmetry line, the far sides (20 a0 away)
# are free.
#
# Closed forms (plane strain, K_I = p√(πa) = √(E'Gc), V the volume of the whole crack):
#   V < V_c:  p = E'V/(2π a²)       V_c = √(4π Gc a0³/E')
#   V > V_c:  p = [2E'Gc²/(πV)]^(1/3),  a = [E'V²/(4πGc)]^(1/3)
# with E' = E/(1 − ν²) = 1.0417 GPa, Gc → Gc(1 + h/(2l)) = 1.25 J/m² (AT2 on a mesh of
# size h, l = 2h) and, below V_c, the AT2 crack's effective half-length
# a_eff = a0[1 + πl/(4a0(h/(2l) + 1))] (20.314 mm; 20.628 mm on the ci mesh).
# Then V_c = 3.4733e-7 m² (p_c = 0.1440 MPa); the injection zone (h × h/2 at the
# origin, a quarter of the full zone) takes a quarter of the volume rate 4 V_c/(100 s),
# so V = V_c at 25 s and 2 V_c at 50 s. Closed-form values used below:
#   t = 12.5 s (V = 0.5 V_c): p = 0.06977 MPa (a_eff = 20.314 mm), 0.06766 MPa (20.628)
#   t = 60 s  (2.4 V_c): p = 0.10752 MPa, a = 35.851 mm
#   t = 100 s (4.0 V_c): p = 0.09069 MPa, a = 50.397 mm
# The reported fracture length runs from the origin to the centroid of the farthest
# cracked element, h/2 inside the tip, so a ≈ fracture_length + h/2.
#
# What the set-up needs, each measured on the ci mesh:
# - An elastic matrix: the closed forms have fluid in the crack only. With the paper's
#   Biot coefficient of 1 an impermeable matrix responds undrained (its pore fluid
#   stiffens it) and the damaged but not yet permeable elements at the tip resist
#   opening; so α = 0.001 + 0.999 Z(d) (`biot_intact`; exactly 0 leaves the matrix's
#   pressure held by its tiny storage alone and the first linear solve misses 1e-6).
# - The crack band one element thick in the full domain, as both corrections above
#   assume: the first row of elements on the symmetry line is h/2 high. With a full row
#   there, the broken band is 2h wide in the full domain and the crack grew with an
#   effective toughness of about 1.73 J/m² instead of 1.25 (p 24 % high, a 17 % short).
# - The fluid region reaching into the diffuse crack: the transition of Eq. 55 at
#   d_cr = 0.5 (the paper's 0.9 is for the bentonite cases). At 0.9 the fluid fills only
#   the core of the band and presses on a cavity inside the softened shell around it:
#   below V_c the crack is then as compliant as one about 2l longer (p 23 % and 33 %
#   low at l/a0 = 0.1 and 0.2).
# - a0 ≫ l: the errors of the regularised crack scale with l/a0 (here 0.025; 0.05 on
#   the ci mesh).
# - A small phase-field viscosity (η = 0.1 s against the 100 s of the test) through the
#   onset, where the staggered iteration otherwise crawls at steps of 0.01 s.
# - Anderson acceleration of the staggered iteration (depth 3). Plain alternate
#   minimisation contracts slowly during stable growth (increments falling by about 0.9
#   per pass): on the ci mesh it took 30-45 passes per step, capped attempts cut the steps
#   to 0.1-0.2 s, and 25-60 s cost 10 000 passes (1483 s). With depth 3 the steps stay at
#   2.5 s with 6-18 passes; to 40 s, 143 passes against about 3 100 (24 s against about
#   450 s), the injection pressure at 40 s 0.135434 MPa against 0.135445 and the same
#   length (24.25 mm).
name: verify_kregime
description: Toughness-dominated volume-controlled propagation of a pressurised crack against the closed forms.
base:
  geometry: { width: "400 mm", height: "400 mm" }
  mesh:
    x:
      - { length: "60 mm", size: "0.25 mm" }
      - { length: "340 mm", size: "0.25 mm", grade_to: "40 mm" }
    y:
      - { length: "0.125 mm", size: "0.125 mm" }
      - { length: "1.75 mm", size: "0.25 mm" }
      - { length: "398.125 mm", size: "0.25 mm", grade_to: "40 mm" }
  materials:
    solid: { young: "1 GPa", poisson: 0.2, porosity: 0.044, permeability: "1e-24 m^2", biot_intact: 0.001 }
  default_material: solid
  flow: water
  zones:
    crack: { kind: damage, x: ["0 mm", "20 mm"], y: ["0 mm", "0.125 mm"] }
    # 1000 kg/m³ × V_c/(100 s) over the 0.25 × 0.125 mm zone.
    injection: { kind: injection, x: ["0 mm", "0.25 mm"], y: ["0 mm", "0.125 mm"], rate: "111.15 kg/(m^3 s)" }
  initial: { pw: "0 MPa", sigma_v: "0 MPa", sigma_h: "0 MPa" }
  boundaries:
    left: { mechanical: symmetry, flow: no_flow }
    bottom: { mechanical: symmetry, flow: no_flow }
    right: { mechanical: free, flow: no_flow }
    top: { mechanical: free, flow: no_flow }
  fracture: { criterion: griffith, gc: "1 J/m^2", length: "0.5 mm", split: isotropic, viscosity: "0.1 s" }
  hydraulics: { d_cr: 0.5, porosity_update: false, permeability: constant, fracture: multiplier, multiplier: 1e14 }
  # Stable growth takes up to about 20 staggered iterations per step whatever the step,
  # so steps grow up to 30 (the default of 4 held them at the onset's 0.08 s).
  time: { end: "100 s", dt0: "0.5 s", dt_min: "1e-4 s", dt_max: "2.5 s", easy_iterations: 30 }
  # The 1e14 permeability contrast puts the round-off floor of the relative flow residual
  # near 1e-8, so Newton is converged to 1e-6.
  solver: { rtol: 1e-6, anderson_depth: 3 }
metrics:
  times: ["12.5 s", "60 s", "100 s"]
profiles:
  ci:
    "mesh.x[0].size": "0.5 mm"
    "mesh.x[1].size": "0.5 mm"
    "mesh.y[0].length": "0.25 mm"
    "mesh.y[0].size": "0.25 mm"
    "mesh.y[1].length": "1.5 mm"
    "mesh.y[1].size": "0.5 mm"
    "mesh.y[2].length": "398.25 mm"
    "mesh.y[2].size": "0.5 mm"
    fracture.length: "1 mm"
    zones.crack.y: ["0 mm", "0.25 mm"]
    zones.injection.x: ["0 mm", "0.5 mm"]
    zones.injection.y: ["0 mm", "0.25 mm"]
    # Four times the zone area: the same volume rate.
    zones.injection.rate: "27.787 kg/(m^3 s)"
checks:
  - name: "below V_c (V = 0.5 V_c): p = E'V/(2π a_eff²) within 10 %"
    kind: bounds
    expr: "p_inj_mpa_at_12p5s / 0.06977 - 1"
    min: -0.1
    max: 0.1
    profiles: { ci: { expr: "p_inj_mpa_at_12p5s / 0.06766 - 1" } }
  - name: "V = 2.4 V_c: p = [2E'Gc²/(πV)]^(1/3) within 10 %"
    kind: bounds
    expr: "p_inj_mpa_at_60s / 0.10752 - 1"
    min: -0.1
    max: 0.1
  - name: "V = 4 V_c: p within 10 %"
    kind: bounds
    expr: "p_inj_mpa_at_100s / 0.09069 - 1"
    min: -0.1
    max: 0.1
  - name: "V = 2.4 V_c: a = [E'V²/(4πGc)]^(1/3) within 15 %"
    kind: bounds
    expr: "(fracture_length_mm_at_60s + 0.125) / 35.851 - 1"
    min: -0.15
    max: 0.15
    profiles: { ci: { expr: "(fracture_length_mm_at_60s + 0.25) / 35.851 - 1" } }
  - name: "V = 4 V_c: a within 15 %"
    kind: bounds
    expr: "(fracture_length_mm_at_100s + 0.125) / 50.397 - 1"
    min: -0.15
    max: 0.15
    profiles: { ci: { expr: "(fracture_length_mm_at_100s + 0.25) / 50.397 - 1" } }
