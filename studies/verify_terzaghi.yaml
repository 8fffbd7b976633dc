# Terzaghi consolidation as a study: a 1 m column (two elements wide, rollers on the
# sides and bottom) under a sudden load on its drained top. Closed form (MODEL.md,
# "Verification notes"): c = (k/μ_w)/(φ/K_w + 1/M), p0 = P (1/M)/(φ/K_w + 1/M) with
# M = λ + 2μ = 12 MPa here, so p0/P = 0.99837 and, for k = 1e-12 m², c = 0.011980 m²/s;
# at the bottom (z = H) p/p0 = Σ 4/((2m+1)π) (−1)^m exp(−(2m+1)²π² c t/(4H²)).
# The sweep varies the load and the permeability; the checks assert the closed form's
# trends: undrained pressure proportional to the load, faster drainage for a more
# permeable soil, and the bottom pressure at 40 s (T = 0.479: p/p0 = 0.39049).
# Run: cargo run --release -- run studies/verify_terzaghi.yaml
name: verify_terzaghi
description: Terzaghi consolidation under three permeabilities and two loads.
base:
  geometry: { width: "0.1 m", height: "1 m" }
  mesh:
    x: [{ length: "0.1 m", size: "0.05 m" }]
    y: [{ length: "1 m", size: "0.025 m" }]
  materials:
    soil: { young: "10 MPa", poisson: 0.25, porosity: 0.3, permeability: "1e-12 m^2" }
  default_material: soil
  flow: water
  initial: { pw: "0 Pa", sigma_v: "0 Pa", sigma_h: "0 Pa" }
  boundaries:
    left: { mechanical: symmetry }
    right: { mechanical: symmetry }
    bottom: { mechanical: symmetry }
    top:
      mechanical: { kind: pressure, pressure: "100 kPa" }
      flow: { kind: pressure, pressure: "0 Pa" }
  hydraulics: { porosity_update: false, permeability: constant, fracture: none }   # Terzaghi's assumptions
  time: { end: "40 s", dt0: "1e-3 s", dt_min: "1e-6 s", dt_max: "0.25 s", growth: 1.2 }
  outputs:
    fields_at: ["4 s"]
    monitors:
      bottom: ["0 m", "0 m"]
      middle: ["0 m", "0.5 m"]
    profiles:
      axis: { from: ["0 m", "0 m"], to: ["0 m", "1 m"], points: 41 }
metrics:
  times: ["0.01 s", "4 s", "40 s"]
sweep:
  grid:
    materials.soil.permeability: ["1e-12 m^2", "2e-12 m^2", "4e-12 m^2"]
    boundaries.top.mechanical.pressure: ["100 kPa", "200 kPa"]
profiles:
  # Coarser mesh and larger steps; the closed-form comparison below still holds to 1 %.
  ci:
    mesh.y[0].size: "0.05 m"
    time.dt_max: "0.5 s"
checks:
  - name: undrained pressure rises with the load as p0/P = 0.99837 (MPa per kPa)
    kind: slope
    x: pressure_kpa
    y: bottom_pw_mpa_at_0p01s
    expected: 0.00099837
    tolerance: 0.000005
    where: { permeability_m2: 1e-12 }
  - name: a more permeable soil drains faster (bottom pressure at 4 s)
    kind: monotonic
    x: permeability_m2
    y: bottom_pw_mpa_at_4s
    direction: decreasing
    where: { pressure_kpa: 100 }
  - name: bottom pressure at 40 s matches the closed form p/P = 0.38985 within 1 % of P
    kind: bounds
    expr: "bottom_pw_mpa_at_40s / (0.001 * pressure_kpa) - 0.38985"
    min: -0.01
    max: 0.01
    where: { permeability_m2: 1e-12 }
