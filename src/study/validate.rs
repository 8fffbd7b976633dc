//! From a case file to a [`CaseSpec`]: units converted to SI and every value checked
//! (positive where it must be, in range, consistent with the choices around it, zones
//! inside the domain and on mesh lines, mesh lengths adding up). Every error found is
//! collected, each naming the key path and the value written. Unknown keys and words
//! have already been rejected by serde when the file was read (see `schema`).

use super::schema::{self, *};
use crate::material::relperm::MatrixGasRelPerm;
use crate::material::retention::{van_genuchten, RetentionBlend, PE_MATRIX};
use crate::material::split::EnergySplit;
use crate::mesh::{AxisSegment, Corner, Mesh, MeshSpec, Rect, Side};
use crate::model::boundary::{
    Boundaries, FixedPoint, FlowBc, Fluid as FluidKind, MechanicalBc, Outflow, SideBc, Stiffness,
};
use crate::model::hm::{Flow, FracturePermeability, Hydraulics, Stabilisation};
use crate::model::phase_field::{Criterion, RankineStress, ReactionMass};
use crate::model::two_phase::{Gas, SaturationStorage, TwoPhaseParams};
use crate::solver::newton::{Chord, LinearSolver, NewtonSettings};
use crate::solver::simulation::{Scheme, SolverSettings, TimeStepping};
use crate::spec::{self, CaseSpec, Fluid, Fracture, Initial, Outputs, Zone, DEFAULT_CHECKPOINT_EVERY_S};
use crate::units::{Dimension, RawQuantity, Value};
use std::fmt;

/// A value in a case file that cannot be used.
#[derive(Clone, Debug, PartialEq)]
pub struct CaseError {
    /// Dotted key path, e.g. `materials.clay.young`.
    pub key: String,
    /// The value as written (empty where the key is missing or the value is a whole section).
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

/// Every error found in one case, in the order of the case file's sections.
#[derive(Clone, Debug, PartialEq)]
pub struct CaseErrors(pub Vec<CaseError>);

impl fmt::Display for CaseErrors {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, e) in self.0.iter().enumerate() {
            if i > 0 {
                f.write_str("\n")?;
            }
            write!(f, "{e}")?;
        }
        Ok(())
    }
}

impl std::error::Error for CaseErrors {}

fn shown(q: &RawQuantity) -> String {
    match q {
        RawQuantity::Number(v) => format!("{v}"),
        RawQuantity::Text(s) => format!("{s:?}"),
    }
}

/// Collects errors; each check returns a usable value or, after recording what is wrong,
/// NaN (a spec with errors is never returned, so the placeholder goes nowhere).
#[derive(Default)]
struct Checker {
    errors: Vec<CaseError>,
}

impl Checker {
    fn fail(&mut self, key: &str, value: impl fmt::Display, message: impl Into<String>) {
        self.errors.push(CaseError {
            key: key.to_string(),
            value: value.to_string(),
            message: message.into(),
        });
    }

    /// A finite SI value of the given dimension.
    fn si(&mut self, key: &str, q: &RawQuantity, dim: Dimension) -> f64 {
        q.finite_si(dim).unwrap_or_else(|e| {
            self.fail(key, shown(q), e.reason);
            f64::NAN
        })
    }

    fn positive(&mut self, key: &str, q: &RawQuantity, dim: Dimension) -> f64 {
        let v = self.si(key, q, dim);
        if v.is_nan() || v > 0.0 {
            return v;
        }
        self.fail(key, shown(q), format!("must be positive (in {})", dim.si_unit()));
        f64::NAN
    }

    fn non_negative(&mut self, key: &str, q: &RawQuantity, dim: Dimension) -> f64 {
        let v = self.si(key, q, dim);
        if v.is_nan() || v >= 0.0 {
            return v;
        }
        self.fail(
            key,
            shown(q),
            "must not be negative (stresses and pressures are compressive magnitudes)",
        );
        f64::NAN
    }

    /// A plain number in the open interval (lo, hi).
    fn number_in(&mut self, key: &str, v: f64, lo: f64, hi: f64, what: &str) -> f64 {
        if v.is_finite() && v > lo && v < hi {
            return v;
        }
        self.fail(key, v, format!("must be {what}"));
        f64::NAN
    }

    /// An optional key that the surrounding choice does not use.
    fn unused(&mut self, key: &str, present: bool, why: impl fmt::Display) {
        if present {
            self.fail(key, "", format!("does not apply to {why}"));
        }
    }

    /// A key that the surrounding choice needs.
    fn needed<'a, T>(&mut self, key: &str, v: Option<&'a T>, message: &str) -> Option<&'a T> {
        if v.is_none() {
            self.fail(key, "", message);
        }
        v
    }
}

/// Most elements a case's mesh may have: far beyond what the solver can run, and small
/// enough that a mistyped size is an error rather than an allocation that fails.
pub const MAX_ELEMENTS: f64 = 2e6;

/// Largest ratio of a graded segment's end sizes (beyond it the element sizes along the
/// segment cannot be computed in double precision).
pub const MAX_GRADING: f64 = 1e6;

/// Most points of one cut line in `outputs.profiles`.
pub const MAX_PROFILE_POINTS: usize = 100_000;

/// Elements along an axis, as the mesh builder will place them (without the few extra
/// ones that zone edges add).
fn axis_elements(segs: &[AxisSegment]) -> f64 {
    segs.iter()
        .map(|s| {
            let (ha, hb) = (s.size, s.grade_to.unwrap_or(s.size));
            let n = if ((hb - ha) / ha).abs() < 1e-9 {
                s.length / ha
            } else {
                s.length / (hb - ha) * (hb / ha).ln()
            };
            n.max(1.0)
        })
        .sum()
}

/// Validates one case file.
pub fn validate(c: &CaseConfig) -> Result<CaseSpec, CaseErrors> {
    let mut ck = Checker::default();
    let width = ck.positive("geometry.width", &c.geometry.width, Dimension::Length);
    let height = ck.positive("geometry.height", &c.geometry.height, Dimension::Length);
    let before_mesh = ck.errors.len();

    let mut rects = Vec::new();
    for (name, z) in &c.zones {
        rects.push(zone_rect(&mut ck, &format!("zones.{name}"), z, width, height));
    }
    let refine = match c.mesh.refine {
        Some(0) => {
            ck.fail("mesh.refine", "0", "must be a whole number of at least 1");
            1.0
        }
        r => f64::from(r.unwrap_or(1)),
    };
    let mesh_spec = MeshSpec {
        x: axis(&mut ck, "x", &c.mesh.x, width, refine),
        y: axis(&mut ck, "y", &c.mesh.y, height, refine),
        zones: rects.clone(),
    };
    // Only a mesh whose values are all usable is built; it then checks that every zone
    // lies on mesh lines.
    let elements = axis_elements(&mesh_spec.x) * axis_elements(&mesh_spec.y);
    if ck.errors.len() == before_mesh && (elements.is_nan() || elements > MAX_ELEMENTS) {
        ck.fail(
            "mesh",
            format!("{elements:.3e} elements"),
            format!("more than the limit of {MAX_ELEMENTS:.0} elements (is a size mistyped?)"),
        );
    }
    let mesh = if ck.errors.len() == before_mesh {
        match Mesh::build(&mesh_spec) {
            Ok(m) => Some(m),
            Err(e) => {
                ck.fail("mesh", "", e.to_string());
                None
            }
        }
    } else {
        None
    };

    let fluid = Fluid {
        bulk_modulus: ck.positive("fluid.bulk_modulus", &c.fluid.bulk_modulus, Dimension::Pressure),
        density: ck.positive("fluid.density", &c.fluid.density, Dimension::Density),
        viscosity: ck.positive("fluid.viscosity", &c.fluid.viscosity, Dimension::Viscosity),
    };
    let materials: Vec<spec::Material> = c.materials.iter().map(|(name, m)| material(&mut ck, name, m)).collect();
    let names: Vec<&str> = c.materials.keys().map(String::as_str).collect();
    let default_material = material_index(&mut ck, "default_material", &c.default_material, &names);
    let flow = match c.flow {
        FlowModel::Water => Flow::Water,
        FlowModel::TwoPhase => Flow::TwoPhase,
        FlowModel::None => Flow::None,
    };
    let two_phase = two_phase(&mut ck, c.two_phase.as_ref(), flow);
    if flow == Flow::TwoPhase {
        for (name, m) in &c.materials {
            if m.biot_intact != 1.0 {
                ck.fail(
                    &format!("materials.{name}.biot_intact"),
                    m.biot_intact,
                    "must be 1 with `flow: two_phase` (the two-phase model has Biot coefficient 1)",
                );
            }
        }
    } else {
        for (name, m) in &c.materials {
            ck.unused(
                &format!("materials.{name}.entry_value"),
                m.entry_value.is_some(),
                "a single-phase run (`flow: two_phase` only)",
            );
        }
    }

    let pg = match (flow, &c.initial.pg) {
        (Flow::TwoPhase, Some(q)) => ck.si("initial.pg", q, Dimension::Pressure),
        (Flow::TwoPhase, None) => {
            ck.fail("initial.pg", "", "`flow: two_phase` needs the initial gas pressure");
            f64::NAN
        }
        (_, q) => {
            ck.unused("initial.pg", q.is_some(), "a single-phase run (`flow: two_phase` only)");
            0.0
        }
    };
    let initial = Initial {
        pg,
        pw: ck.si("initial.pw", &c.initial.pw, Dimension::Pressure),
        sigma_v: ck.non_negative("initial.sigma_v", &c.initial.sigma_v, Dimension::Pressure),
        sigma_h: ck.non_negative("initial.sigma_h", &c.initial.sigma_h, Dimension::Pressure),
        shear: ck.si("initial.shear", &c.initial.shear, Dimension::Pressure),
    };
    if flow == Flow::None && initial.pw != 0.0 && !initial.pw.is_nan() {
        ck.fail("initial.pw", shown(&c.initial.pw), "must be 0 with `flow: none`");
    }

    let mut zones = Vec::new();
    for ((name, z), rect) in c.zones.iter().zip(&rects) {
        let kind = zone_kind(&mut ck, &format!("zones.{name}"), z, flow, &names);
        if let Some(m) = &mesh {
            if let Err(e) = m.elems_in(rect) {
                ck.fail(&format!("zones.{name}"), "", e.to_string());
            }
        }
        zones.push(Zone {
            name: name.clone(),
            rect: *rect,
            kind,
        });
    }

    let b = &c.boundaries;
    // The average pore pressure π0 that the confining pressures add to σ0 (Sect. 6.2):
    // S_w(p_g0 − p_w0) of the default material's entry value.
    let pi0 = match flow {
        Flow::TwoPhase => {
            let pe = materials.get(default_material).map_or(f64::NAN, |m| m.entry_value);
            let s = van_genuchten(initial.pg - initial.pw, pe, two_phase.m).s_w;
            s * initial.pw + (1.0 - s) * initial.pg
        }
        _ => initial.pw,
    };
    let mut side = |side: Side, s: &SideConfig| side_bc(&mut ck, side, s, &initial, pi0, flow);
    let (left, right, bottom, top) = (
        side(Side::Left, &b.left),
        side(Side::Right, &b.right),
        side(Side::Bottom, &b.bottom),
        side(Side::Top, &b.top),
    );
    let points = b
        .fixed_points
        .iter()
        .map(|p| FixedPoint {
            corner: match p.corner {
                CornerName::BottomLeft => Corner::BottomLeft,
                CornerName::BottomRight => Corner::BottomRight,
                CornerName::TopLeft => Corner::TopLeft,
                CornerName::TopRight => Corner::TopRight,
            },
            component: match p.direction {
                schema::Axis::X => 0,
                schema::Axis::Y => 1,
            },
            value: 0.0,
        })
        .collect();
    let boundaries = Boundaries {
        left,
        right,
        bottom,
        top,
        points,
    };

    let fracture = c.fracture.as_ref().map(|f| fracture(&mut ck, f));
    let (solver, end) = solver_settings(&mut ck, &c.time, &c.solver);
    let stabilisation = match c.solver.stabilisation {
        StabilisationWord::Ppp => Stabilisation::Ppp,
        StabilisationWord::None => Stabilisation::None,
    };
    let outputs = outputs(&mut ck, &c.outputs, end, width, height);
    let hydraulics = hydraulics(&mut ck, &c.hydraulics);

    if ck.errors.is_empty() {
        Ok(CaseSpec {
            mesh: mesh_spec,
            fluid,
            materials,
            default_material,
            flow,
            two_phase,
            zones,
            initial,
            boundaries,
            fracture,
            hydraulics,
            stabilisation,
            solver,
            end,
            outputs,
        })
    } else {
        Err(CaseErrors(ck.errors))
    }
}

fn zone_rect(ck: &mut Checker, key: &str, z: &ZoneConfig, width: f64, height: f64) -> Rect {
    let x0 = ck.si(&format!("{key}.x[0]"), &z.x[0], Dimension::Length);
    let x1 = ck.si(&format!("{key}.x[1]"), &z.x[1], Dimension::Length);
    let y0 = ck.si(&format!("{key}.y[0]"), &z.y[0], Dimension::Length);
    let y1 = ck.si(&format!("{key}.y[1]"), &z.y[1], Dimension::Length);
    if [x0, x1, y0, y1, width, height].iter().all(|v| v.is_finite()) {
        let tol = 1e-9 * width.max(height);
        if !(x0 >= -tol && x0 < x1 && x1 <= width + tol) {
            ck.fail(
                &format!("{key}.x"),
                format!("[{x0}, {x1}] m"),
                format!("must satisfy 0 ≤ x0 < x1 ≤ width = {width} m"),
            );
        }
        if !(y0 >= -tol && y0 < y1 && y1 <= height + tol) {
            ck.fail(
                &format!("{key}.y"),
                format!("[{y0}, {y1}] m"),
                format!("must satisfy 0 ≤ y0 < y1 ≤ height = {height} m"),
            );
        }
    }
    Rect::new(x0, x1, y0, y1)
}

/// The segments of axis `name`, their sizes divided by `refine` (`mesh.refine`).
fn axis(ck: &mut Checker, name: &str, segs: &[SegmentConfig], total: f64, refine: f64) -> Vec<AxisSegment> {
    if segs.is_empty() {
        ck.fail(&format!("mesh.{name}"), "[]", "needs at least one segment");
    }
    let mut out = Vec::new();
    for (i, s) in segs.iter().enumerate() {
        let k = format!("mesh.{name}[{i}]");
        let length = ck.positive(&format!("{k}.length"), &s.length, Dimension::Length);
        let size = ck.positive(&format!("{k}.size"), &s.size, Dimension::Length);
        let grade_to = s
            .grade_to
            .as_ref()
            .map(|g| ck.positive(&format!("{k}.grade_to"), g, Dimension::Length));
        if let Some(g) = grade_to.filter(|g| g / size > MAX_GRADING || size / g > MAX_GRADING) {
            ck.fail(
                &format!("{k}.grade_to"),
                format!("{g} m from size {size} m"),
                format!("grades by more than a factor of {MAX_GRADING:.0e}"),
            );
        }
        out.push(AxisSegment {
            length,
            size: size / refine,
            grade_to: grade_to.map(|g| g / refine),
        });
    }
    let sum: f64 = out.iter().map(|s| s.length).sum();
    if sum.is_finite() && total.is_finite() && !segs.is_empty() && (sum - total).abs() > 1e-9 * total {
        let side = if name == "x" { "width" } else { "height" };
        ck.fail(
            &format!("mesh.{name}"),
            format!("{sum} m in all"),
            format!("segment lengths must add up to geometry.{side} = {total} m"),
        );
    }
    out
}

fn material(ck: &mut Checker, name: &str, m: &MaterialConfig) -> spec::Material {
    let k = format!("materials.{name}");
    let biot_intact = if (0.0..=1.0).contains(&m.biot_intact) {
        m.biot_intact
    } else {
        ck.fail(&format!("{k}.biot_intact"), m.biot_intact, "must be in [0, 1]");
        f64::NAN
    };
    spec::Material {
        name: name.to_string(),
        young: ck.positive(&format!("{k}.young"), &m.young, Dimension::Pressure),
        poisson: ck.number_in(&format!("{k}.poisson"), m.poisson, -1.0, 0.5, "in (-1, 0.5)"),
        porosity: ck.number_in(&format!("{k}.porosity"), m.porosity, 0.0, 1.0, "in (0, 1)"),
        permeability: ck.positive(&format!("{k}.permeability"), &m.permeability, Dimension::Permeability),
        biot_intact,
        entry_value: m.entry_value.as_ref().map_or(PE_MATRIX, |q| {
            ck.positive(&format!("{k}.entry_value"), q, Dimension::Pressure)
        }),
    }
}

/// The two-phase laws; a `two_phase` section without `flow: two_phase` is an error.
fn two_phase(ck: &mut Checker, c: Option<&TwoPhaseConfig>, flow: Flow) -> TwoPhaseParams {
    if flow != Flow::TwoPhase {
        ck.unused("two_phase", c.is_some(), "a single-phase run (`flow: two_phase` only)");
        return TwoPhaseParams::default();
    }
    let d = TwoPhaseConfig::default();
    let c = c.unwrap_or(&d);
    let k = |f: &str| format!("two_phase.{f}");
    let gas = Gas {
        molar_mass: ck.positive(&k("molar_mass"), &c.molar_mass, Dimension::MolarMass),
        viscosity: ck.positive(&k("gas_viscosity"), &c.gas_viscosity, Dimension::Viscosity),
        temperature: ck.positive(&k("temperature"), &c.temperature, Dimension::Temperature),
    };
    let matrix_gas = match c.gas_relperm {
        GasRelPermWord::PowerLaw => MatrixGasRelPerm::PowerLaw {
            exponent: ck.number_in(
                &k("gas_relperm_exponent"),
                c.gas_relperm_exponent,
                1.0,
                f64::INFINITY,
                "above 1 (a slope that vanishes at full saturation)",
            ),
            floor: if c.gas_relperm_floor >= 0.0 && c.gas_relperm_floor.is_finite() {
                c.gas_relperm_floor
            } else {
                ck.fail(&k("gas_relperm_floor"), c.gas_relperm_floor, "must be ≥ 0");
                f64::NAN
            },
        },
        GasRelPermWord::Mualem => {
            for (key, given, default) in [
                ("gas_relperm_exponent", c.gas_relperm_exponent, d.gas_relperm_exponent),
                ("gas_relperm_floor", c.gas_relperm_floor, d.gas_relperm_floor),
            ] {
                if given != default {
                    ck.fail(&k(key), given, "applies only to `gas_relperm: power_law`");
                }
            }
            MatrixGasRelPerm::Mualem
        }
    };
    TwoPhaseParams {
        gas,
        m: ck.number_in(&k("m"), c.m, 0.0, 1.0, "in (0, 1)"),
        fracture_entry_value: ck.positive(&k("fracture_entry_value"), &c.fracture_entry_value, Dimension::Pressure),
        blend: match c.retention_blend {
            RetentionBlendWord::EntryValue => RetentionBlend::EntryValue,
            RetentionBlendWord::Saturation => RetentionBlend::Saturation,
        },
        matrix_gas,
        storage: match c.saturation_storage {
            SaturationStorageWord::Conservative => SaturationStorage::Conservative,
            SaturationStorageWord::ChainRule => SaturationStorage::ChainRule,
        },
    }
}

/// The index of a material named at `key`, or an error suggesting the nearest name.
fn material_index(ck: &mut Checker, key: &str, name: &str, names: &[&str]) -> usize {
    if let Some(i) = names.iter().position(|n| *n == name) {
        return i;
    }
    let hint = crate::suggest::hint(names.iter().copied(), name);
    ck.fail(
        key,
        format!("{name:?}"),
        format!("expected one of {}{hint}", names.join(", ")),
    );
    0
}

fn zone_kind(ck: &mut Checker, key: &str, z: &ZoneConfig, flow: Flow, names: &[&str]) -> spec::ZoneKind {
    let what = match z.kind {
        ZoneKind::Injection => "an `injection` zone",
        ZoneKind::Material => "a `material` zone",
        ZoneKind::Damage => "a `damage` zone",
        ZoneKind::FixedPressure => "a `fixed_pressure` zone",
    };
    let field = |f: &str| format!("{key}.{f}");
    if z.kind != ZoneKind::Injection {
        ck.unused(&field("rate"), z.rate.is_some(), what);
        ck.unused(&field("fluid"), z.fluid.is_some(), what);
    }
    if z.kind != ZoneKind::Material {
        ck.unused(&field("material"), z.material.is_some(), what);
    }
    if z.kind != ZoneKind::FixedPressure {
        ck.unused(&field("pressure"), z.pressure.is_some(), what);
    }
    if flow == Flow::None && matches!(z.kind, ZoneKind::Injection | ZoneKind::FixedPressure) {
        ck.fail(key, "", format!("{what} needs `flow: water`"));
    }
    match z.kind {
        ZoneKind::Injection => {
            let rate = ck
                .needed(&field("rate"), z.rate.as_ref(), "an injection zone needs a rate")
                .map_or(f64::NAN, |r| ck.positive(&field("rate"), r, Dimension::MassSourceRate));
            let fluid = match z.fluid {
                None | Some(FluidName::Water) => FluidKind::Water,
                Some(FluidName::Gas) => {
                    if flow != Flow::TwoPhase {
                        ck.fail(&field("fluid"), "\"gas\"", "gas injection needs `flow: two_phase`");
                    }
                    FluidKind::Gas
                }
            };
            spec::ZoneKind::Injection { rate, fluid }
        }
        ZoneKind::Material => {
            let m = ck.needed(
                &field("material"),
                z.material.as_ref(),
                "a material zone needs a material",
            );
            spec::ZoneKind::Material(m.map_or(0, |m| material_index(ck, &field("material"), m, names)))
        }
        ZoneKind::Damage => spec::ZoneKind::Damage,
        ZoneKind::FixedPressure => {
            let p = ck
                .needed(
                    &field("pressure"),
                    z.pressure.as_ref(),
                    "a fixed-pressure zone needs a pressure",
                )
                .map_or(f64::NAN, |p| ck.si(&field("pressure"), p, Dimension::Pressure));
            spec::ZoneKind::FixedPressure(p)
        }
    }
}

fn side_bc(ck: &mut Checker, side: Side, s: &SideConfig, initial: &Initial, pi0: f64, flow: Flow) -> SideBc {
    let key = format!("boundaries.{}", side.name());
    let normal_stress = match side {
        Side::Left | Side::Right => initial.sigma_h,
        Side::Bottom | Side::Top => initial.sigma_v,
    };
    let confining = normal_stress + pi0;
    let mk = format!("{key}.mechanical");
    let mechanical = match &s.mechanical {
        WordOr::Word(MechanicalWord::Symmetry) => MechanicalBc::Symmetry,
        WordOr::Word(MechanicalWord::Free) => MechanicalBc::Free,
        WordOr::Word(MechanicalWord::Confining) => MechanicalBc::Pressure(confining),
        WordOr::Full(f) => mechanical_full(ck, &mk, f, confining),
    };
    let fk = format!("{key}.flow");
    let flow_bc = flow_condition(ck, &fk, &s.flow, initial.pw);
    if flow == Flow::None && flow_bc != FlowBc::NoFlow {
        ck.fail(&fk, "", "must be `no_flow` with `flow: none`");
    }
    let gk = format!("{key}.gas");
    let gas = flow_condition(ck, &gk, &s.gas, initial.pg);
    if flow != Flow::TwoPhase && gas != FlowBc::NoFlow {
        ck.fail(&gk, "", "a gas condition needs `flow: two_phase`");
    }
    SideBc {
        mechanical,
        flow: flow_bc,
        gas,
    }
}

/// One fluid's condition on a side at `key`; `p0` is that fluid's initial pressure.
fn flow_condition(ck: &mut Checker, key: &str, c: &FlowConfig, p0: f64) -> FlowBc {
    let field = |f: &str| format!("{key}.{f}");
    let outflow_defaults = Outflow {
        critical: p0 + OUTFLOW_MARGIN,
        length: OUTFLOW_LENGTH,
    };
    match c {
        WordOr::Word(FlowWord::NoFlow) => FlowBc::NoFlow,
        WordOr::Word(FlowWord::Drained) => FlowBc::Pressure(p0),
        WordOr::Word(FlowWord::Outflow) => FlowBc::Outflow(outflow_defaults),
        WordOr::Full(f) => match f.kind {
            FlowKind::Pressure => {
                ck.unused(&field("critical"), f.critical.is_some(), "kind `pressure`");
                ck.unused(&field("length"), f.length.is_some(), "kind `pressure`");
                let p = ck
                    .needed(&field("pressure"), f.pressure.as_ref(), "kind `pressure` needs it")
                    .map_or(f64::NAN, |q| ck.si(&field("pressure"), q, Dimension::Pressure));
                FlowBc::Pressure(p)
            }
            FlowKind::Outflow => {
                ck.unused(&field("pressure"), f.pressure.is_some(), "kind `outflow`");
                FlowBc::Outflow(Outflow {
                    critical: f.critical.as_ref().map_or(outflow_defaults.critical, |q| {
                        ck.si(&field("critical"), q, Dimension::Pressure)
                    }),
                    length: f.length.as_ref().map_or(outflow_defaults.length, |q| {
                        ck.positive(&field("length"), q, Dimension::Length)
                    }),
                })
            }
        },
    }
}

/// Default margin of the outflow's critical pressure over the initial pressure (MODEL.md:
/// "just higher than the initial pressure", 1 kPa), Pa.
pub const OUTFLOW_MARGIN: f64 = 1e3;
/// Default characteristic length l_q of Eq. 69 (1 mm in Sect. 6.2), m.
pub const OUTFLOW_LENGTH: f64 = 1e-3;

fn mechanical_full(ck: &mut Checker, mk: &str, f: &MechanicalFull, confining: f64) -> MechanicalBc {
    let field = |name: &str| format!("{mk}.{name}");
    let kind = match f.kind {
        MechanicalKind::Pressure => "kind `pressure`",
        MechanicalKind::Spring => "kind `spring`",
        MechanicalKind::Confining => "kind `confining`",
        MechanicalKind::Displacement => "kind `displacement`",
    };
    if f.kind != MechanicalKind::Displacement {
        ck.unused(&field("rate"), f.rate.is_some(), kind);
    }
    if matches!(f.kind, MechanicalKind::Pressure | MechanicalKind::Displacement) {
        ck.unused(&field("stiffness"), f.stiffness.is_some(), kind);
    }
    if f.kind == MechanicalKind::Displacement {
        ck.unused(&field("pressure"), f.pressure.is_some(), kind);
    }
    let pressure = |ck: &mut Checker| {
        ck.needed(&field("pressure"), f.pressure.as_ref(), "needed")
            .map_or(f64::NAN, |p| {
                ck.non_negative(&field("pressure"), p, Dimension::Pressure)
            })
    };
    let stiffness = |ck: &mut Checker| -> Stiffness {
        let Some(q) = ck.needed(&field("stiffness"), f.stiffness.as_ref(), "needed") else {
            return Stiffness::Finite(f64::NAN);
        };
        match q.to_si(Dimension::StiffnessPerLength) {
            Ok(Value::Infinite) => Stiffness::Infinite,
            Ok(Value::Finite(k)) if k >= 0.0 => Stiffness::Finite(k),
            Ok(Value::Finite(_)) => {
                ck.fail(&field("stiffness"), shown(q), "must not be negative");
                Stiffness::Finite(f64::NAN)
            }
            Err(e) => {
                ck.fail(&field("stiffness"), shown(q), e.reason);
                Stiffness::Finite(f64::NAN)
            }
        }
    };
    match f.kind {
        MechanicalKind::Pressure => MechanicalBc::Pressure(pressure(ck)),
        MechanicalKind::Spring => MechanicalBc::Spring {
            pressure: pressure(ck),
            stiffness: stiffness(ck),
        },
        MechanicalKind::Confining => {
            if f.pressure.is_some() {
                ck.fail(
                    &field("pressure"),
                    "",
                    "a confining side takes σ0 + p0 (pw0, or π0 in a two-phase run); use kind `spring` to set a pressure",
                );
            }
            MechanicalBc::Spring {
                pressure: confining,
                stiffness: stiffness(ck),
            }
        }
        MechanicalKind::Displacement => {
            let rate = ck
                .needed(&field("rate"), f.rate.as_ref(), "needed")
                .map_or(f64::NAN, |r| ck.si(&field("rate"), r, Dimension::Length));
            MechanicalBc::Displacement { value: 0.0, rate }
        }
    }
}

fn fracture(ck: &mut Checker, f: &FractureConfig) -> Fracture {
    let criterion = match f.criterion {
        CriterionKind::Griffith => {
            ck.unused("fracture.sigma_cr", f.sigma_cr.is_some(), "the griffith criterion");
            let gc = ck
                .needed("fracture.gc", f.gc.as_ref(), "the griffith criterion needs gc")
                .map_or(f64::NAN, |g| ck.positive("fracture.gc", g, Dimension::FractureEnergy));
            Criterion::Griffith { gc }
        }
        CriterionKind::Rankine => {
            ck.unused("fracture.gc", f.gc.is_some(), "the rankine criterion");
            let sigma_cr = ck
                .needed(
                    "fracture.sigma_cr",
                    f.sigma_cr.as_ref(),
                    "the rankine criterion needs sigma_cr",
                )
                .map_or(f64::NAN, |s| ck.positive("fracture.sigma_cr", s, Dimension::Pressure));
            Criterion::Rankine {
                sigma_cr,
                zeta: ck.number_in("fracture.zeta", f.zeta, 0.0, f64::INFINITY, "positive"),
                stress: match f.rankine_stress {
                    RankineStressWord::Undegraded => RankineStress::Undegraded,
                    RankineStressWord::Degraded => RankineStress::Degraded,
                },
            }
        }
    };
    Fracture {
        length: ck.positive("fracture.length", &f.length, Dimension::Length),
        criterion,
        split: match f.split {
            SplitWord::Spectral => EnergySplit::Spectral,
            SplitWord::Isotropic => EnergySplit::Isotropic,
        },
        mass: match f.mass {
            MassWord::Lumped => ReactionMass::Lumped,
            MassWord::Consistent => ReactionMass::Consistent,
        },
        degradation_k: ck.number_in("fracture.degradation_k", f.degradation_k, 0.0, 1.0, "in (0, 1)"),
        viscosity: f
            .viscosity
            .as_ref()
            .map_or(0.0, |q| ck.non_negative("fracture.viscosity", q, Dimension::Time)),
    }
}

/// The solver settings and the end time.
fn solver_settings(ck: &mut Checker, t: &TimeConfig, s: &SolverConfig) -> (SolverSettings, f64) {
    let end = ck.positive("time.end", &t.end, Dimension::Time);
    let dt0 = ck.positive("time.dt0", &t.dt0, Dimension::Time);
    let dt_min = ck.positive("time.dt_min", &t.dt_min, Dimension::Time);
    let dt_max = ck.positive("time.dt_max", &t.dt_max, Dimension::Time);
    if [dt0, dt_min, dt_max].iter().all(|v| v.is_finite()) && !(dt_min <= dt0 && dt0 <= dt_max) {
        ck.fail(
            "time",
            format!("dt_min = {dt_min} s, dt0 = {dt0} s, dt_max = {dt_max} s"),
            "need dt_min ≤ dt0 ≤ dt_max",
        );
    }
    if s.max_newton == 0 || s.max_staggered == 0 {
        ck.fail("solver", "", "max_newton and max_staggered must be at least 1");
    }
    let stall_factor = if s.stall_factor >= 0.0 && s.stall_factor.is_finite() {
        s.stall_factor
    } else {
        ck.fail("solver.stall_factor", s.stall_factor, "must be 0 or positive");
        f64::NAN
    };
    if s.reuse_factorisation && !s.chord_within_solve {
        ck.fail(
            "solver.chord_within_solve",
            "false",
            "reuse_factorisation: true reuses LUs across solves, which includes within one; drop one of the two",
        );
    }
    if s.extrapolation && s.anderson_depth > 0 {
        ck.fail(
            "solver.extrapolation",
            "true",
            format!(
                "extrapolation and Anderson acceleration (anderson_depth: {}) both rewrite the next d; use one of the two",
                s.anderson_depth
            ),
        );
    }
    let settings = SolverSettings {
        newton: NewtonSettings {
            rtol: ck.number_in("solver.rtol", s.rtol, 0.0, 1.0, "in (0, 1)"),
            max_iterations: s.max_newton,
            chord: if s.reuse_factorisation {
                Chord::AcrossSolves
            } else if s.chord_within_solve {
                Chord::WithinSolve
            } else {
                Chord::Off
            },
            linear: match s.linear {
                LinearWord::LdltGmres => LinearSolver::LdltGmres,
                LinearWord::Lu => LinearSolver::Lu,
            },
        },
        max_iterations: s.max_staggered,
        d_tol: ck.number_in("solver.d_tol", s.d_tol, 0.0, 1.0, "in (0, 1)"),
        anderson_depth: s.anderson_depth,
        extrapolation: s.extrapolation,
        monotone_history: s.monotone_history,
        scheme: match s.scheme {
            SchemeWord::Staggered => Scheme::Staggered,
            SchemeWord::Monolithic => Scheme::Monolithic,
        },
        stall_factor,
        time: TimeStepping {
            dt0,
            dt_min,
            dt_max,
            growth: ck.number_in("time.growth", t.growth, 1.0 - 1e-12, f64::INFINITY, "at least 1"),
            cut: ck.number_in("time.cut", t.cut, 0.0, 1.0, "in (0, 1)"),
            easy_iterations: t.easy_iterations,
            max_dd: ck.number_in("time.max_dd", t.max_dd, 0.0, 1.0 + 1e-12, "in (0, 1]"),
            max_pressure_turn: t.max_pressure_turn.as_ref().map_or(f64::INFINITY, |q| {
                ck.positive("time.max_pressure_turn", q, Dimension::Pressure)
            }),
            min_turn_step: t.min_turn_step.as_ref().map_or(0.0, |q| {
                let key = "time.min_turn_step";
                let v = ck.positive(key, q, Dimension::Time);
                if t.max_pressure_turn.is_none() {
                    ck.fail(
                        key,
                        shown(q),
                        "needs time.max_pressure_turn (it floors that limit's steps)",
                    );
                } else if !(dt_min..=dt_max).contains(&v) {
                    ck.fail(
                        key,
                        shown(q),
                        format!("must lie within [time.dt_min, time.dt_max] = [{dt_min}, {dt_max}] s"),
                    );
                }
                v
            }),
        },
    };
    (settings, end)
}

/// A point [x, y] that must lie in the domain.
fn point_in_domain(ck: &mut Checker, key: &str, p: &[RawQuantity; 2], width: f64, height: f64) -> [f64; 2] {
    let x = ck.si(&format!("{key}[0]"), &p[0], Dimension::Length);
    let y = ck.si(&format!("{key}[1]"), &p[1], Dimension::Length);
    let known = [x, y, width, height].iter().all(|v| v.is_finite());
    if known && !((0.0..=width).contains(&x) && (0.0..=height).contains(&y)) {
        ck.fail(key, format!("[{x}, {y}] m"), "lies outside the domain");
    }
    [x, y]
}

fn outputs(ck: &mut Checker, o: &OutputsConfig, end: f64, width: f64, height: f64) -> Outputs {
    let mut fields_at = Vec::new();
    for (i, q) in o.fields_at.iter().enumerate() {
        let key = format!("outputs.fields_at[{i}]");
        let v = ck.positive(&key, q, Dimension::Time);
        if v > end {
            ck.fail(&key, shown(q), format!("is after time.end = {end} s"));
        }
        fields_at.push(v);
    }
    fields_at.sort_by(f64::total_cmp);
    let monitors = o
        .monitors
        .iter()
        .map(|(name, p)| {
            let at = point_in_domain(ck, &format!("outputs.monitors.{name}"), p, width, height);
            (name.clone(), at)
        })
        .collect();
    let mut profiles = Vec::new();
    for (name, p) in &o.profiles {
        let k = format!("outputs.profiles.{name}");
        let from = point_in_domain(ck, &format!("{k}.from"), &p.from, width, height);
        let to = point_in_domain(ck, &format!("{k}.to"), &p.to, width, height);
        if p.points < 2 {
            ck.fail(&format!("{k}.points"), p.points, "needs at least 2 points");
        }
        if p.points > MAX_PROFILE_POINTS {
            ck.fail(
                &format!("{k}.points"),
                p.points,
                format!("more than the limit of {MAX_PROFILE_POINTS} points"),
            );
        }
        let n = p.points.clamp(2, MAX_PROFILE_POINTS);
        let pts = (0..n)
            .map(|i| {
                let s = i as f64 / (n - 1) as f64;
                [from[0] + s * (to[0] - from[0]), from[1] + s * (to[1] - from[1])]
            })
            .collect();
        profiles.push((name.clone(), pts));
    }
    Outputs {
        fields_at,
        monitors,
        profiles,
        mirror: o.mirror.unwrap_or(true),
        checkpoint_every: checkpoint_every(ck, o.checkpoint_every.as_ref()),
    }
}

/// `outputs.checkpoint_every`: a wall time of 0 or more, or `none` (no checkpoints).
fn checkpoint_every(ck: &mut Checker, q: Option<&RawQuantity>) -> Option<f64> {
    const KEY: &str = "outputs.checkpoint_every";
    let q = match q {
        None => return Some(DEFAULT_CHECKPOINT_EVERY_S),
        Some(RawQuantity::Text(t)) if t.trim() == "none" => return None,
        Some(q) => q,
    };
    match q.finite_si(Dimension::Time) {
        Ok(v) if v >= 0.0 => Some(v),
        Ok(_) => {
            ck.fail(
                KEY,
                shown(q),
                "must be 0 or positive (a wall time such as \"5 min\"), or none",
            );
            None
        }
        Err(e) => {
            ck.fail(KEY, shown(q), format!("{}; or none for no checkpoints", e.reason));
            None
        }
    }
}

fn hydraulics(ck: &mut Checker, hy: &HydraulicsConfig) -> Hydraulics {
    let what = match hy.fracture {
        FractureFlow::CubicLaw => "`fracture: cubic_law`",
        FractureFlow::Multiplier => "`fracture: multiplier`",
        FractureFlow::None => "`fracture: none`",
    };
    if hy.fracture != FractureFlow::Multiplier && hy.multiplier.is_some() {
        ck.fail("hydraulics.multiplier", "", "applies only to `fracture: multiplier`");
    }
    if hy.fracture != FractureFlow::CubicLaw && hy.residual_aperture.is_some() {
        ck.fail(
            "hydraulics.residual_aperture",
            "",
            format!("applies only to `fracture: cubic_law`, not {what}"),
        );
    }
    let fracture = match hy.fracture {
        FractureFlow::CubicLaw => FracturePermeability::CubicLaw {
            residual_aperture: hy.residual_aperture.as_ref().map_or(0.0, |q| {
                ck.non_negative("hydraulics.residual_aperture", q, Dimension::Length)
            }),
        },
        FractureFlow::None => FracturePermeability::None,
        FractureFlow::Multiplier => {
            let f = ck
                .needed(
                    "hydraulics.multiplier",
                    hy.multiplier.as_ref(),
                    "`fracture: multiplier` needs it",
                )
                .map_or(f64::NAN, |&f| {
                    ck.number_in("hydraulics.multiplier", f, 0.0, f64::INFINITY, "positive")
                });
            FracturePermeability::Multiplier(f)
        }
    };
    let kozeny_carman = hy.permeability == PermeabilityLaw::KozenyCarman;
    if kozeny_carman && !hy.porosity_update {
        ck.fail(
            "hydraulics.permeability",
            "\"kozeny_carman\"",
            "needs `porosity_update: true`",
        );
    }
    Hydraulics {
        porosity_update: hy.porosity_update,
        kozeny_carman,
        fracture,
        theta_t: ck.number_in("hydraulics.theta_t", hy.theta_t, 0.0, f64::INFINITY, "positive"),
        d_cr: ck.number_in("hydraulics.d_cr", hy.d_cr, 0.0, 1.0, "in (0, 1)"),
    }
}
