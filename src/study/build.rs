//! From a case file to a ready simulation: units converted to SI, every value checked
//! (positive where it must be, known words, zones inside the domain, mesh lengths
//! adding up), errors naming the key path and the value found.

use super::schema::*;
use crate::material::elasticity::{Elastic, Sym2};
use crate::material::split::EnergySplit;
use crate::mesh::{AxisSegment, Corner, Mesh, MeshSpec, Rect, Side};
use crate::model::boundary::{Boundaries, FixedPoint, FlowBc, MechanicalBc, SideBc, Stiffness};
use crate::model::hm::{Flow, FracturePermeability, HmProblem, HmSetup, Hydraulics, PoroMaterial, Stabilisation};
use crate::model::phase_field::{Criterion, PhaseFieldProblem, PhaseFieldSetup, RankineStress, ReactionMass};
use crate::solver::newton::{LinearSolver, NewtonSettings};
use crate::solver::staggered::{Simulation, StaggeredSettings, TimeStepping};
use crate::units::{Dimension, RawQuantity, Value};
use std::fmt;

/// A value in a case file that cannot be used.
#[derive(Clone, Debug, PartialEq)]
pub struct CaseError {
    /// Dotted key path, e.g. `materials.clay.young`.
    pub key: String,
    /// The value as written.
    pub value: String,
    pub message: String,
}

impl fmt::Display for CaseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.value.is_empty() {
            write!(f, "{}: {}", self.key, self.message)
        } else {
            write!(f, "{} = {}: {}", self.key, self.value, self.message)
        }
    }
}

impl std::error::Error for CaseError {}

fn err(key: &str, value: impl fmt::Display, message: impl Into<String>) -> CaseError {
    CaseError {
        key: key.to_string(),
        value: value.to_string(),
        message: message.into(),
    }
}

fn shown(q: &RawQuantity) -> String {
    match q {
        RawQuantity::Number(v) => format!("{v}"),
        RawQuantity::Text(s) => format!("{s:?}"),
    }
}

/// A finite SI value of the given dimension.
fn si(key: &str, q: &RawQuantity, dim: Dimension) -> Result<f64, CaseError> {
    q.finite_si(dim).map_err(|e| err(key, shown(q), e.reason))
}

fn positive(key: &str, q: &RawQuantity, dim: Dimension) -> Result<f64, CaseError> {
    let v = si(key, q, dim)?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err(err(key, shown(q), format!("must be positive (in {})", dim.si_unit())))
    }
}

fn non_negative(key: &str, q: &RawQuantity, dim: Dimension) -> Result<f64, CaseError> {
    let v = si(key, q, dim)?;
    if v >= 0.0 {
        Ok(v)
    } else {
        Err(err(
            key,
            shown(q),
            "must not be negative (stresses and pressures are compressive magnitudes)",
        ))
    }
}

fn number_in(key: &str, v: f64, lo: f64, hi: f64, what: &str) -> Result<f64, CaseError> {
    if v.is_finite() && v > lo && v < hi {
        Ok(v)
    } else {
        Err(err(key, v, format!("must be {what}")))
    }
}

/// One of the allowed words, or an error suggesting the nearest.
fn word<'a>(key: &str, got: &str, allowed: &[&'a str]) -> Result<&'a str, CaseError> {
    if let Some(w) = allowed.iter().find(|w| **w == got) {
        return Ok(w);
    }
    let hint = super::sweep::nearest(allowed.iter().copied(), got)
        .map(|s| format!(" (did you mean `{s}`?)"))
        .unwrap_or_default();
    Err(err(
        key,
        format!("{got:?}"),
        format!("expected one of {}{hint}", allowed.join(", ")),
    ))
}

/// Everything a run needs besides the simulation itself.
#[derive(Clone, Debug)]
pub struct CaseSetup {
    pub end: f64,
    pub pw0: f64,
    /// Least initial compressive stress (for the excess-pressure metric), Pa.
    pub least_stress: f64,
    pub fields_at: Vec<f64>,
    /// (name, node) of each monitor point.
    pub monitors: Vec<(String, usize)>,
    /// (name, sample points) of each cut line.
    pub profiles: Vec<(String, Vec<[f64; 2]>)>,
    /// Elements of the injection zones (their mean pressure is `p_inj`).
    pub injection_elems: Vec<usize>,
    /// Elements of injection zones and initial damage, excluded from fracture metrics.
    pub source_elems: Vec<usize>,
}

/// Builds the simulation of a case.
pub fn build(c: &CaseConfig) -> Result<(Simulation, CaseSetup), CaseError> {
    let width = positive("geometry.width", &c.geometry.width, Dimension::Length)?;
    let height = positive("geometry.height", &c.geometry.height, Dimension::Length)?;

    // Zones first: their edges become mesh lines.
    let mut zones = Vec::new();
    for (name, z) in &c.zones {
        let key = format!("zones.{name}");
        let kind = word(
            &format!("{key}.kind"),
            &z.kind,
            &["injection", "material", "damage", "fixed_pressure"],
        )?;
        let x0 = si(&format!("{key}.x[0]"), &z.x[0], Dimension::Length)?;
        let x1 = si(&format!("{key}.x[1]"), &z.x[1], Dimension::Length)?;
        let y0 = si(&format!("{key}.y[0]"), &z.y[0], Dimension::Length)?;
        let y1 = si(&format!("{key}.y[1]"), &z.y[1], Dimension::Length)?;
        let tol = 1e-9 * width.max(height);
        if !(x0 >= -tol && x0 < x1 && x1 <= width + tol) {
            return Err(err(
                &format!("{key}.x"),
                format!("[{x0}, {x1}] m"),
                format!("must satisfy 0 ≤ x0 < x1 ≤ width = {width} m"),
            ));
        }
        if !(y0 >= -tol && y0 < y1 && y1 <= height + tol) {
            return Err(err(
                &format!("{key}.y"),
                format!("[{y0}, {y1}] m"),
                format!("must satisfy 0 ≤ y0 < y1 ≤ height = {height} m"),
            ));
        }
        zones.push((name.clone(), kind, Rect::new(x0, x1, y0, y1), z));
    }

    let axis = |name: &str, segs: &[SegmentConfig], total: f64| -> Result<Vec<AxisSegment>, CaseError> {
        if segs.is_empty() {
            return Err(err(&format!("mesh.{name}"), "[]", "needs at least one segment"));
        }
        let mut out = Vec::new();
        for (i, s) in segs.iter().enumerate() {
            let k = format!("mesh.{name}[{i}]");
            let length = positive(&format!("{k}.length"), &s.length, Dimension::Length)?;
            let size = positive(&format!("{k}.size"), &s.size, Dimension::Length)?;
            let grade_to = s
                .grade_to
                .as_ref()
                .map(|g| positive(&format!("{k}.grade_to"), g, Dimension::Length))
                .transpose()?;
            out.push(AxisSegment { length, size, grade_to });
        }
        let sum: f64 = out.iter().map(|s| s.length).sum();
        if (sum - total).abs() > 1e-9 * total {
            let side = if name == "x" { "width" } else { "height" };
            return Err(err(
                &format!("mesh.{name}"),
                format!("{sum} m in all"),
                format!("segment lengths must add up to geometry.{side} = {total} m"),
            ));
        }
        Ok(out)
    };
    let mesh = Mesh::build(&MeshSpec {
        x: axis("x", &c.mesh.x, width)?,
        y: axis("y", &c.mesh.y, height)?,
        zones: zones.iter().map(|z| z.2).collect(),
    })
    .map_err(|e| err("mesh", "", e.to_string()))?;

    // Materials.
    let fl = &c.fluid;
    let bulk = positive("fluid.bulk_modulus", &fl.bulk_modulus, Dimension::Pressure)?;
    let density = positive("fluid.density", &fl.density, Dimension::Density)?;
    let viscosity = positive("fluid.viscosity", &fl.viscosity, Dimension::Viscosity)?;
    let names: Vec<&String> = c.materials.keys().collect();
    let mut materials = Vec::new();
    for (name, m) in &c.materials {
        let k = format!("materials.{name}");
        let young = positive(&format!("{k}.young"), &m.young, Dimension::Pressure)?;
        let nu = number_in(&format!("{k}.poisson"), m.poisson, -1.0, 0.5, "in (-1, 0.5)")?;
        let porosity = number_in(&format!("{k}.porosity"), m.porosity, 0.0, 1.0, "in (0, 1)")?;
        let permeability = positive(&format!("{k}.permeability"), &m.permeability, Dimension::Permeability)?;
        let biot_intact = if (0.0..=1.0).contains(&m.biot_intact) {
            m.biot_intact
        } else {
            return Err(err(&format!("{k}.biot_intact"), m.biot_intact, "must be in [0, 1]"));
        };
        materials.push(PoroMaterial {
            elastic: Elastic::from_young_poisson(young, nu),
            porosity,
            permeability,
            viscosity,
            fluid_bulk: bulk,
            fluid_density: density,
            biot_intact,
        });
    }
    let material_index = |key: &str, name: &str| -> Result<usize, CaseError> {
        let all: Vec<&str> = names.iter().map(|s| s.as_str()).collect();
        word(key, name, &all).map(|w| all.iter().position(|n| *n == w).unwrap())
    };
    let default_material = material_index("default_material", &c.default_material)?;
    let flow = match word("flow", &c.flow, &["water", "none"])? {
        "water" => Flow::Water,
        _ => Flow::None,
    };

    // Initial state.
    let pw0 = si("initial.pw", &c.initial.pw, Dimension::Pressure)?;
    let sv = non_negative("initial.sigma_v", &c.initial.sigma_v, Dimension::Pressure)?;
    let sh = non_negative("initial.sigma_h", &c.initial.sigma_h, Dimension::Pressure)?;
    let shear = si("initial.shear", &c.initial.shear, Dimension::Pressure)?;
    if flow == Flow::None && pw0 != 0.0 {
        return Err(err("initial.pw", shown(&c.initial.pw), "must be 0 with `flow: none`"));
    }

    // Zones → element data.
    let mut elem_material = vec![default_material; mesh.n_elems()];
    let mut elem_source = vec![0.0; mesh.n_elems()];
    let mut fixed_pressure = Vec::new();
    let mut damage = Vec::new();
    let mut injection_elems = Vec::new();
    let mut source_elems = Vec::new();
    for (name, kind, rect, z) in &zones {
        let key = format!("zones.{name}");
        let elems = mesh.elems_in(rect).map_err(|e| err(&key, "", e.to_string()))?;
        let extra = |field: &str, present: bool| -> Result<(), CaseError> {
            if present {
                Err(err(
                    &format!("{key}.{field}"),
                    "",
                    format!("does not apply to a `{kind}` zone"),
                ))
            } else {
                Ok(())
            }
        };
        match *kind {
            "injection" => {
                extra("material", z.material.is_some())?;
                extra("pressure", z.pressure.is_some())?;
                let rate = z
                    .rate
                    .as_ref()
                    .ok_or_else(|| err(&format!("{key}.rate"), "", "an injection zone needs a rate"))?;
                let rate = positive(&format!("{key}.rate"), rate, Dimension::MassSourceRate)?;
                if flow == Flow::None {
                    return Err(err(&key, "", "an injection zone needs `flow: water`"));
                }
                for &e in &elems {
                    elem_source[e] += rate;
                }
                injection_elems.extend(&elems);
                source_elems.extend(&elems);
            }
            "material" => {
                extra("rate", z.rate.is_some())?;
                extra("pressure", z.pressure.is_some())?;
                let m = z
                    .material
                    .as_deref()
                    .ok_or_else(|| err(&format!("{key}.material"), "", "a material zone needs a material"))?;
                let mi = material_index(&format!("{key}.material"), m)?;
                for &e in &elems {
                    elem_material[e] = mi;
                }
            }
            "damage" => {
                extra("rate", z.rate.is_some())?;
                extra("material", z.material.is_some())?;
                extra("pressure", z.pressure.is_some())?;
                damage.push(*rect);
                source_elems.extend(&elems);
            }
            _ => {
                extra("rate", z.rate.is_some())?;
                extra("material", z.material.is_some())?;
                let p = z
                    .pressure
                    .as_ref()
                    .ok_or_else(|| err(&format!("{key}.pressure"), "", "a fixed-pressure zone needs a pressure"))?;
                if flow == Flow::None {
                    return Err(err(&key, "", "a fixed-pressure zone needs `flow: water`"));
                }
                fixed_pressure.push((*rect, si(&format!("{key}.pressure"), p, Dimension::Pressure)?));
            }
        }
    }

    // Boundaries.
    let b = &c.boundaries;
    let side_bc = |side: Side, s: &SideConfig| -> Result<SideBc, CaseError> {
        let key = format!("boundaries.{}", side.name());
        let normal_stress = match side {
            Side::Left | Side::Right => sh,
            Side::Bottom | Side::Top => sv,
        };
        let confining = normal_stress + pw0;
        let mk = format!("{key}.mechanical");
        let mechanical = match &s.mechanical {
            MechanicalConfig::Word(w) => match word(&mk, w, &["symmetry", "free", "confining"])? {
                "symmetry" => MechanicalBc::Symmetry,
                "free" => MechanicalBc::Free,
                _ => MechanicalBc::Pressure(confining),
            },
            MechanicalConfig::Full(f) => {
                let kind = word(
                    &format!("{mk}.kind"),
                    &f.kind,
                    &["pressure", "spring", "confining", "displacement"],
                )?;
                let only = |field: &str, present: bool| -> Result<(), CaseError> {
                    if present {
                        Err(err(
                            &format!("{mk}.{field}"),
                            "",
                            format!("does not apply to kind `{kind}`"),
                        ))
                    } else {
                        Ok(())
                    }
                };
                let stiffness = |q: &RawQuantity| -> Result<Stiffness, CaseError> {
                    match q
                        .to_si(Dimension::StiffnessPerLength)
                        .map_err(|e| err(&format!("{mk}.stiffness"), shown(q), e.reason))?
                    {
                        Value::Infinite => Ok(Stiffness::Infinite),
                        Value::Finite(k) if k >= 0.0 => Ok(Stiffness::Finite(k)),
                        Value::Finite(_) => Err(err(&format!("{mk}.stiffness"), shown(q), "must not be negative")),
                    }
                };
                match kind {
                    "pressure" => {
                        only("stiffness", f.stiffness.is_some())?;
                        only("rate", f.rate.is_some())?;
                        let p = f
                            .pressure
                            .as_ref()
                            .ok_or_else(|| err(&format!("{mk}.pressure"), "", "needed"))?;
                        MechanicalBc::Pressure(non_negative(&format!("{mk}.pressure"), p, Dimension::Pressure)?)
                    }
                    "spring" | "confining" => {
                        only("rate", f.rate.is_some())?;
                        let pressure = match (kind, &f.pressure) {
                            ("confining", Some(_)) => {
                                return Err(err(
                                    &format!("{mk}.pressure"),
                                    "",
                                    "a confining side takes σ0 + pw0; use kind `spring` to set a pressure",
                                ))
                            }
                            ("confining", None) => confining,
                            (_, Some(p)) => non_negative(&format!("{mk}.pressure"), p, Dimension::Pressure)?,
                            (_, None) => return Err(err(&format!("{mk}.pressure"), "", "needed")),
                        };
                        let st = f
                            .stiffness
                            .as_ref()
                            .ok_or_else(|| err(&format!("{mk}.stiffness"), "", "needed"))?;
                        MechanicalBc::Spring {
                            pressure,
                            stiffness: stiffness(st)?,
                        }
                    }
                    _ => {
                        only("pressure", f.pressure.is_some())?;
                        only("stiffness", f.stiffness.is_some())?;
                        let r = f
                            .rate
                            .as_ref()
                            .ok_or_else(|| err(&format!("{mk}.rate"), "", "needed"))?;
                        let rate = si(&format!("{mk}.rate"), r, Dimension::Length)?;
                        MechanicalBc::Displacement { value: 0.0, rate }
                    }
                }
            }
        };
        let fk = format!("{key}.flow");
        let flow_bc = match &s.flow {
            FlowConfig::Word(w) => match word(&fk, w, &["no_flow", "drained"])? {
                "no_flow" => FlowBc::NoFlow,
                _ => FlowBc::Pressure(pw0),
            },
            FlowConfig::Full(f) => {
                word(&format!("{fk}.kind"), &f.kind, &["pressure"])?;
                FlowBc::Pressure(si(&format!("{fk}.pressure"), &f.pressure, Dimension::Pressure)?)
            }
        };
        if flow == Flow::None && flow_bc != FlowBc::NoFlow {
            return Err(err(&fk, "", "must be `no_flow` with `flow: none`"));
        }
        Ok(SideBc::new(mechanical, flow_bc))
    };
    let mut points = Vec::new();
    for (i, p) in b.fixed_points.iter().enumerate() {
        let k = format!("boundaries.fixed_points[{i}]");
        let corner = match word(
            &format!("{k}.corner"),
            &p.corner,
            &["bottom_left", "bottom_right", "top_left", "top_right"],
        )? {
            "bottom_left" => Corner::BottomLeft,
            "bottom_right" => Corner::BottomRight,
            "top_left" => Corner::TopLeft,
            _ => Corner::TopRight,
        };
        let component = usize::from(word(&format!("{k}.direction"), &p.direction, &["x", "y"])? == "y");
        points.push(FixedPoint {
            corner,
            component,
            value: 0.0,
        });
    }
    let boundaries = Boundaries {
        left: side_bc(Side::Left, &b.left)?,
        right: side_bc(Side::Right, &b.right)?,
        bottom: side_bc(Side::Bottom, &b.bottom)?,
        top: side_bc(Side::Top, &b.top)?,
        points,
    };

    // Fracture.
    let (pf_setup, split, k) = match &c.fracture {
        None => (
            PhaseFieldSetup {
                length: 1.0,
                criterion: Criterion::Rankine {
                    sigma_cr: f64::INFINITY,
                    zeta: 0.0,
                    stress: RankineStress::Undegraded,
                },
                initial_damage: damage.clone(),
                mass: ReactionMass::Lumped,
                viscosity: 0.0,
            },
            EnergySplit::Spectral,
            1e-6,
        ),
        Some(f) => {
            let length = positive("fracture.length", &f.length, Dimension::Length)?;
            let criterion = match word("fracture.criterion", &f.criterion, &["griffith", "rankine"])? {
                "griffith" => {
                    if f.sigma_cr.is_some() {
                        return Err(err("fracture.sigma_cr", "", "does not apply to the griffith criterion"));
                    }
                    let gc =
                        f.gc.as_ref()
                            .ok_or_else(|| err("fracture.gc", "", "the griffith criterion needs gc"))?;
                    Criterion::Griffith {
                        gc: positive("fracture.gc", gc, Dimension::FractureEnergy)?,
                    }
                }
                _ => {
                    if f.gc.is_some() {
                        return Err(err("fracture.gc", "", "does not apply to the rankine criterion"));
                    }
                    let s = f
                        .sigma_cr
                        .as_ref()
                        .ok_or_else(|| err("fracture.sigma_cr", "", "the rankine criterion needs sigma_cr"))?;
                    let stress = match word(
                        "fracture.rankine_stress",
                        &f.rankine_stress,
                        &["undegraded", "degraded"],
                    )? {
                        "undegraded" => RankineStress::Undegraded,
                        _ => RankineStress::Degraded,
                    };
                    Criterion::Rankine {
                        sigma_cr: positive("fracture.sigma_cr", s, Dimension::Pressure)?,
                        zeta: number_in("fracture.zeta", f.zeta, 0.0, f64::INFINITY, "positive")?,
                        stress,
                    }
                }
            };
            let split = match word("fracture.split", &f.split, &["spectral", "isotropic"])? {
                "spectral" => EnergySplit::Spectral,
                _ => EnergySplit::Isotropic,
            };
            let mass = match word("fracture.mass", &f.mass, &["lumped", "consistent"])? {
                "lumped" => ReactionMass::Lumped,
                _ => ReactionMass::Consistent,
            };
            let k = number_in("fracture.degradation_k", f.degradation_k, 0.0, 1.0, "in (0, 1)")?;
            (
                PhaseFieldSetup {
                    length,
                    criterion,
                    initial_damage: damage.clone(),
                    mass,
                    viscosity: match &f.viscosity {
                        Some(q) => non_negative("fracture.viscosity", q, Dimension::Time)?,
                        None => 0.0,
                    },
                },
                split,
                k,
            )
        }
    };

    // Time stepping and solver.
    let t = &c.time;
    let end = positive("time.end", &t.end, Dimension::Time)?;
    let dt0 = positive("time.dt0", &t.dt0, Dimension::Time)?;
    let dt_min = positive("time.dt_min", &t.dt_min, Dimension::Time)?;
    let dt_max = positive("time.dt_max", &t.dt_max, Dimension::Time)?;
    if !(dt_min <= dt0 && dt0 <= dt_max) {
        return Err(err(
            "time",
            format!("dt_min = {dt_min} s, dt0 = {dt0} s, dt_max = {dt_max} s"),
            "need dt_min ≤ dt0 ≤ dt_max",
        ));
    }
    let s = &c.solver;
    let stabilisation = match word("solver.stabilisation", &s.stabilisation, &["ppp", "none"])? {
        "ppp" => Stabilisation::Ppp,
        _ => Stabilisation::None,
    };
    let settings = StaggeredSettings {
        newton: NewtonSettings {
            rtol: number_in("solver.rtol", s.rtol, 0.0, 1.0, "in (0, 1)")?,
            max_iterations: s.max_newton,
            reuse_factorisation: s.reuse_factorisation,
            linear: match word("solver.linear", &s.linear, &["ldlt_gmres", "lu"])? {
                "lu" => LinearSolver::Lu,
                _ => LinearSolver::LdltGmres,
            },
        },
        max_iterations: s.max_staggered,
        d_tol: number_in("solver.d_tol", s.d_tol, 0.0, 1.0, "in (0, 1)")?,
        anderson_depth: s.anderson_depth,
        monotone_history: s.monotone_history,
        stall_factor: if s.stall_factor >= 0.0 && s.stall_factor.is_finite() {
            s.stall_factor
        } else {
            return Err(err("solver.stall_factor", s.stall_factor, "must be 0 or positive"));
        },
        time: TimeStepping {
            dt0,
            dt_min,
            dt_max,
            growth: number_in("time.growth", t.growth, 1.0 - 1e-12, f64::INFINITY, "at least 1")?,
            cut: number_in("time.cut", t.cut, 0.0, 1.0, "in (0, 1)")?,
            easy_iterations: t.easy_iterations,
            max_dd: number_in("time.max_dd", t.max_dd, 0.0, 1.0 + 1e-12, "in (0, 1]")?,
        },
    };
    if s.max_newton == 0 || s.max_staggered == 0 {
        return Err(err("solver", "", "max_newton and max_staggered must be at least 1"));
    }

    // Outputs.
    let mut fields_at = Vec::new();
    for (i, q) in c.outputs.fields_at.iter().enumerate() {
        let v = positive(&format!("outputs.fields_at[{i}]"), q, Dimension::Time)?;
        if v > end {
            return Err(err(
                &format!("outputs.fields_at[{i}]"),
                shown(q),
                format!("is after time.end = {end} s"),
            ));
        }
        fields_at.push(v);
    }
    fields_at.sort_by(f64::total_cmp);
    let mut monitors = Vec::new();
    for (name, [x, y]) in &c.outputs.monitors {
        let k = format!("outputs.monitors.{name}");
        let (x, y) = (
            si(&format!("{k}[0]"), x, Dimension::Length)?,
            si(&format!("{k}[1]"), y, Dimension::Length)?,
        );
        if !(0.0..=width).contains(&x) || !(0.0..=height).contains(&y) {
            return Err(err(&k, format!("[{x}, {y}] m"), "lies outside the domain"));
        }
        let node = (0..mesh.n_nodes())
            .min_by(|&a, &b| {
                let da = (mesh.nodes()[a][0] - x).hypot(mesh.nodes()[a][1] - y);
                let db = (mesh.nodes()[b][0] - x).hypot(mesh.nodes()[b][1] - y);
                da.total_cmp(&db)
            })
            .expect("mesh has nodes");
        monitors.push((name.clone(), node));
    }
    let mut profiles = Vec::new();
    for (name, p) in &c.outputs.profiles {
        let k = format!("outputs.profiles.{name}");
        let mut ends = [[0.0; 2]; 2];
        for (i, (end, key)) in [(&p.from, "from"), (&p.to, "to")].into_iter().enumerate() {
            let x = si(&format!("{k}.{key}[0]"), &end[0], Dimension::Length)?;
            let y = si(&format!("{k}.{key}[1]"), &end[1], Dimension::Length)?;
            if !(0.0..=width).contains(&x) || !(0.0..=height).contains(&y) {
                return Err(err(
                    &format!("{k}.{key}"),
                    format!("[{x}, {y}] m"),
                    "lies outside the domain",
                ));
            }
            ends[i] = [x, y];
        }
        if p.points < 2 {
            return Err(err(&format!("{k}.points"), p.points, "needs at least 2 points"));
        }
        let pts = (0..p.points)
            .map(|i| {
                let s = i as f64 / (p.points - 1) as f64;
                [
                    ends[0][0] + s * (ends[1][0] - ends[0][0]),
                    ends[0][1] + s * (ends[1][1] - ends[0][1]),
                ]
            })
            .collect();
        profiles.push((name.clone(), pts));
    }

    let hy = &c.hydraulics;
    let fracture_perm = match word(
        "hydraulics.fracture",
        &hy.fracture,
        &["cubic_law", "multiplier", "none"],
    )? {
        "cubic_law" | "none" if hy.multiplier.is_some() => {
            return Err(err(
                "hydraulics.multiplier",
                "",
                "applies only to `fracture: multiplier`",
            ))
        }
        "multiplier" | "none" if hy.residual_aperture.is_some() => {
            return Err(err(
                "hydraulics.residual_aperture",
                "",
                "applies only to `fracture: cubic_law`",
            ))
        }
        "cubic_law" => FracturePermeability::CubicLaw {
            residual_aperture: match &hy.residual_aperture {
                Some(q) => non_negative("hydraulics.residual_aperture", q, Dimension::Length)?,
                None => 0.0,
            },
        },
        "none" => FracturePermeability::None,
        _ => {
            let f = hy
                .multiplier
                .ok_or_else(|| err("hydraulics.multiplier", "", "`fracture: multiplier` needs it"))?;
            FracturePermeability::Multiplier(number_in("hydraulics.multiplier", f, 0.0, f64::INFINITY, "positive")?)
        }
    };
    let hydraulics = Hydraulics {
        porosity_update: hy.porosity_update,
        kozeny_carman: word(
            "hydraulics.permeability",
            &hy.permeability,
            &["kozeny_carman", "constant"],
        )? == "kozeny_carman",
        fracture: fracture_perm,
        theta_t: number_in("hydraulics.theta_t", hy.theta_t, 0.0, f64::INFINITY, "positive")?,
        d_cr: number_in("hydraulics.d_cr", hy.d_cr, 0.0, 1.0, "in (0, 1)")?,
    };
    if hydraulics.kozeny_carman && !hydraulics.porosity_update {
        return Err(err(
            "hydraulics.permeability",
            "\"kozeny_carman\"",
            "needs `porosity_update: true`",
        ));
    }
    let hm = HmSetup {
        hydraulics,
        flow,
        elem_material,
        elem_source,
        materials,
        sigma0: Sym2::new(-sh, -sv, -shear),
        boundaries,
        fixed_pressure,
        nodal: vec![],
        stabilisation,
        degradation_k: k,
        split,
        crack_pressure: 0.0,
        mesh: mesh.clone(),
    };
    let pf = PhaseFieldProblem::new(&mesh, pf_setup).map_err(|e| err("zones", "", e.to_string()))?;
    let sim = Simulation::new(HmProblem::new(hm), pf, settings, pw0);
    source_elems.sort_unstable();
    source_elems.dedup();
    Ok((
        sim,
        CaseSetup {
            end,
            pw0,
            least_stress: sv.min(sh),
            fields_at,
            monitors,
            profiles,
            injection_elems,
            source_elems,
        },
    ))
}
