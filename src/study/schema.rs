//! The case file format: one complete case as written in a study's `base` (and, after
//! sweeps and profiles are applied, in each case's `case.yaml`). Every struct rejects
//! unknown keys; quantities are kept as written (`"5 MPa"`) and converted, with checks
//! that name the key, by `study::validate`.
//!
//! Stresses and confining pressures are compressive-positive magnitudes, as the paper
//! writes them.

use crate::units::RawQuantity;
use serde::de::{self, IntoDeserializer, MapAccess, Visitor};
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::collections::BTreeMap;
use std::marker::PhantomData;

/// One case.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct CaseConfig {
    pub geometry: Geometry,
    pub mesh: MeshConfig,
    /// Named materials; `default_material` fills every element not in a material zone.
    pub materials: BTreeMap<String, MaterialConfig>,
    pub default_material: String,
    #[serde(default)]
    pub fluid: FluidConfig,
    pub flow: FlowModel,
    /// Gas, retention and relative permeabilities of `flow: two_phase`.
    #[serde(default)]
    pub two_phase: Option<TwoPhaseConfig>,
    #[serde(default)]
    pub zones: BTreeMap<String, ZoneConfig>,
    pub initial: InitialConfig,
    pub boundaries: BoundariesConfig,
    /// Absent: no crack growth (the phase field stays at its initial value).
    #[serde(default)]
    pub fracture: Option<FractureConfig>,
    pub time: TimeConfig,
    #[serde(default)]
    pub hydraulics: HydraulicsConfig,
    #[serde(default)]
    pub solver: SolverConfig,
    #[serde(default)]
    pub outputs: OutputsConfig,
}

#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Geometry {
    pub width: RawQuantity,
    pub height: RawQuantity,
}

#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct MeshConfig {
    /// Segments along x (their lengths add up to the width).
    pub x: Vec<SegmentConfig>,
    /// Segments along y (their lengths add up to the height).
    pub y: Vec<SegmentConfig>,
    /// Divides every segment's `size` and `grade_to` by this whole number (1 if absent),
    /// so that one study can sweep the mesh at fixed segments (mesh convergence).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub refine: Option<u32>,
}

#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SegmentConfig {
    pub length: RawQuantity,
    pub size: RawQuantity,
    #[serde(default)]
    pub grade_to: Option<RawQuantity>,
}

#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialConfig {
    pub young: RawQuantity,
    pub poisson: f64,
    pub porosity: f64,
    pub permeability: RawQuantity,
    /// Biot coefficient of the intact material (default 1, the paper's model); the
    /// fractured material's is 1, blended through Z(d).
    #[serde(default = "one")]
    pub biot_intact: f64,
    /// Gas entry value P_e of Eq. 58 (`flow: two_phase`; default 18 MPa).
    #[serde(default)]
    pub entry_value: Option<RawQuantity>,
}

/// The two-phase model's gas and hydraulic laws (Sect. 4.2); every key has a default.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct TwoPhaseConfig {
    /// Ideal gas molar mass (default helium, 4e-3 kg/mol).
    #[serde(default = "molar_mass")]
    pub molar_mass: RawQuantity,
    #[serde(default = "gas_viscosity")]
    pub gas_viscosity: RawQuantity,
    #[serde(default = "temperature")]
    pub temperature: RawQuantity,
    /// van Genuchten m (default 0.45).
    #[serde(default = "vg_m")]
    pub m: f64,
    /// Entry value of a developed fracture (default 5 Pa).
    #[serde(default = "fracture_entry")]
    pub fracture_entry_value: RawQuantity,
    #[serde(default)]
    pub retention_blend: RetentionBlendWord,
    #[serde(default)]
    pub gas_relperm: GasRelPermWord,
    /// n_r of the power law, Eq. 61 (default 3).
    #[serde(default = "gas_exponent")]
    pub gas_relperm_exponent: f64,
    /// Floor added to the power law (default 1e-4).
    #[serde(default = "gas_floor")]
    pub gas_relperm_floor: f64,
    /// How the storage counts a saturation change (default conservative).
    #[serde(default)]
    pub saturation_storage: SaturationStorageWord,
}

fn molar_mass() -> RawQuantity {
    RawQuantity::Text("4e-3 kg/mol".into())
}
fn gas_viscosity() -> RawQuantity {
    RawQuantity::Text("1.96e-5 Pa s".into())
}
fn temperature() -> RawQuantity {
    RawQuantity::Text("293.15 K".into())
}
fn vg_m() -> f64 {
    crate::material::retention::VG_M
}
fn fracture_entry() -> RawQuantity {
    RawQuantity::Text("5 Pa".into())
}
fn gas_exponent() -> f64 {
    crate::material::relperm::GAS_POWER_EXPONENT
}
fn gas_floor() -> f64 {
    crate::material::relperm::GAS_POWER_FLOOR
}

impl Default for TwoPhaseConfig {
    fn default() -> Self {
        Self {
            molar_mass: molar_mass(),
            gas_viscosity: gas_viscosity(),
            temperature: temperature(),
            m: vg_m(),
            fracture_entry_value: fracture_entry(),
            retention_blend: RetentionBlendWord::default(),
            gas_relperm: GasRelPermWord::default(),
            gas_relperm_exponent: gas_exponent(),
            gas_relperm_floor: gas_floor(),
            saturation_storage: SaturationStorageWord::default(),
        }
    }
}

/// How the transition zone gets its retention curve.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RetentionBlendWord {
    /// One curve with the blended entry value.
    #[default]
    EntryValue,
    /// The matrix and fracture saturations blended.
    Saturation,
}

/// How the two-phase storage counts a saturation change.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SaturationStorageWord {
    /// The exact change of each fluid's content (mass-conservative).
    #[default]
    Conservative,
    /// The paper's φ ∂S/∂p_c ṗ_c: the change of S through d is not stored.
    ChainRule,
}

/// The matrix gas relative permeability.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum GasRelPermWord {
    /// Eq. 61 with a floor.
    #[default]
    PowerLaw,
    /// Eq. 60.
    Mualem,
}

#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct FluidConfig {
    #[serde(default = "default_bulk")]
    pub bulk_modulus: RawQuantity,
    #[serde(default = "default_density")]
    pub density: RawQuantity,
    #[serde(default = "default_viscosity")]
    pub viscosity: RawQuantity,
}

fn default_bulk() -> RawQuantity {
    RawQuantity::Text("2.2 GPa".into())
}
fn default_density() -> RawQuantity {
    RawQuantity::Text("1000 kg/m^3".into())
}
fn default_viscosity() -> RawQuantity {
    RawQuantity::Text("1e-3 Pa s".into())
}

impl Default for FluidConfig {
    fn default() -> Self {
        Self {
            bulk_modulus: default_bulk(),
            density: default_density(),
            viscosity: default_viscosity(),
        }
    }
}

/// An axis-aligned rectangle and what it does.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ZoneConfig {
    pub kind: ZoneKind,
    /// [x0, x1].
    pub x: [RawQuantity; 2],
    /// [y0, y1].
    pub y: [RawQuantity; 2],
    /// Mass source of an injection zone, kg/(m³ s).
    #[serde(default)]
    pub rate: Option<RawQuantity>,
    /// The fluid an injection zone injects (default water).
    #[serde(default)]
    pub fluid: Option<FluidName>,
    /// Material of a material zone.
    #[serde(default)]
    pub material: Option<String>,
    /// Pressure of a fixed-pressure zone.
    #[serde(default)]
    pub pressure: Option<RawQuantity>,
}

/// Initial state: pore pressure and the initial effective stress (compressive magnitudes).
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct InitialConfig {
    #[serde(default = "zero")]
    pub pw: RawQuantity,
    /// Initial gas pressure (`flow: two_phase` only, where it is required).
    #[serde(default)]
    pub pg: Option<RawQuantity>,
    pub sigma_v: RawQuantity,
    pub sigma_h: RawQuantity,
    #[serde(default = "zero")]
    pub shear: RawQuantity,
}

fn zero() -> RawQuantity {
    RawQuantity::Number(0.0)
}

#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct BoundariesConfig {
    pub left: SideConfig,
    pub right: SideConfig,
    pub bottom: SideConfig,
    pub top: SideConfig,
    #[serde(default)]
    pub fixed_points: Vec<FixedPointConfig>,
}

#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SideConfig {
    pub mechanical: MechanicalConfig,
    /// `no_flow`, `drained` (p = pw0), or `{ kind: pressure, pressure: "1 MPa" }`.
    #[serde(default = "no_flow")]
    pub flow: FlowConfig,
    /// The gas condition (`flow: two_phase`): the same forms, `drained` meaning p_g = p_g0.
    #[serde(default = "no_flow")]
    pub gas: FlowConfig,
}

/// A pore fluid by name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FluidName {
    Water,
    Gas,
}

fn no_flow() -> FlowConfig {
    WordOr::Word(FlowWord::NoFlow)
}

/// `symmetry`, `free`, `confining` (pressure σ0·n + pw0 that holds the initial state), or
/// the long form `{ kind: pressure|spring|confining|displacement, ... }`.
pub type MechanicalConfig = WordOr<MechanicalWord, MechanicalFull>;

/// The short forms of a side's mechanical condition.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum MechanicalWord {
    Symmetry,
    Free,
    Confining,
}

/// The kinds of the long form of a side's mechanical condition.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum MechanicalKind {
    Pressure,
    Spring,
    Confining,
    Displacement,
}

#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct MechanicalFull {
    pub kind: MechanicalKind,
    #[serde(default)]
    pub pressure: Option<RawQuantity>,
    /// Normal spring stiffness (Pa/m or `infinite`).
    #[serde(default)]
    pub stiffness: Option<RawQuantity>,
    /// Prescribed normal displacement rate (displacement kind), m/s.
    #[serde(default)]
    pub rate: Option<RawQuantity>,
}

pub type FlowConfig = WordOr<FlowWord, FlowFull>;

/// The short forms of a side's flow condition.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FlowWord {
    NoFlow,
    /// p = the fluid's initial pressure.
    Drained,
    /// Eq. 69 with p_cr = initial pressure + 1 kPa and l_q = 1 mm.
    Outflow,
}

/// The kinds of the long form of a side's flow condition.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FlowKind {
    Pressure,
    Outflow,
}

#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct FlowFull {
    pub kind: FlowKind,
    /// The held pressure (kind `pressure`).
    #[serde(default)]
    pub pressure: Option<RawQuantity>,
    /// p_cr of kind `outflow` (default the initial pressure + 1 kPa).
    #[serde(default)]
    pub critical: Option<RawQuantity>,
    /// l_q of kind `outflow` (default 1 mm).
    #[serde(default)]
    pub length: Option<RawQuantity>,
}

#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct FixedPointConfig {
    pub corner: CornerName,
    /// The displacement component held at zero.
    pub direction: Axis,
}

#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct FractureConfig {
    pub criterion: CriterionKind,
    /// Regularisation length l.
    pub length: RawQuantity,
    /// Critical energy release rate (GFC).
    #[serde(default)]
    pub gc: Option<RawQuantity>,
    /// Critical tensile stress (RFC).
    #[serde(default)]
    pub sigma_cr: Option<RawQuantity>,
    /// RFC slope ζ after the threshold.
    #[serde(default = "one")]
    pub zeta: f64,
    /// Principal stresses the RFC looks at: `undegraded` (σ̃ = C:ε̃) or `degraded`.
    #[serde(default)]
    pub rankine_stress: RankineStressWord,
    /// Residual stiffness k of Eq. 26.
    #[serde(default = "default_k")]
    pub degradation_k: f64,
    #[serde(default)]
    pub split: SplitWord,
    /// Reaction-term mass of the phase-field equation.
    #[serde(default)]
    pub mass: MassWord,
    /// Phase-field viscosity η (a time, default 0: the paper's rate-independent model).
    #[serde(default)]
    pub viscosity: Option<RawQuantity>,
}

fn one() -> f64 {
    1.0
}
fn default_k() -> f64 {
    1e-6
}

#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct TimeConfig {
    pub end: RawQuantity,
    #[serde(default = "dt0")]
    pub dt0: RawQuantity,
    #[serde(default = "dt_min")]
    pub dt_min: RawQuantity,
    #[serde(default = "dt_max")]
    pub dt_max: RawQuantity,
    #[serde(default = "growth")]
    pub growth: f64,
    #[serde(default = "cut")]
    pub cut: f64,
    #[serde(default = "easy")]
    pub easy_iterations: usize,
    #[serde(default = "max_dd")]
    pub max_dd: f64,
    /// A pressure, or absent for no limit (`TimeStepping::max_pressure_turn`).
    #[serde(default)]
    pub max_pressure_turn: Option<RawQuantity>,
    /// A time, or absent for none (`TimeStepping::min_turn_step`); needs a turn limit.
    #[serde(default)]
    pub min_turn_step: Option<RawQuantity>,
}

fn dt0() -> RawQuantity {
    RawQuantity::Text("1 s".into())
}
fn dt_min() -> RawQuantity {
    RawQuantity::Text("1e-3 s".into())
}
fn dt_max() -> RawQuantity {
    RawQuantity::Text("50 s".into())
}
/// The solver's own defaults, so that a study file's defaults are stated once.
fn solver_defaults() -> crate::solver::simulation::SolverSettings {
    Default::default()
}
fn growth() -> f64 {
    solver_defaults().time.growth
}
fn cut() -> f64 {
    solver_defaults().time.cut
}
fn easy() -> usize {
    solver_defaults().time.easy_iterations
}
fn max_dd() -> f64 {
    solver_defaults().time.max_dd
}

/// How permeability and storage follow deformation and damage (Sect. 4.2).
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct HydraulicsConfig {
    /// φ = φ0 + ε_v (true) or φ = φ0.
    #[serde(default = "yes")]
    pub porosity_update: bool,
    #[serde(default)]
    pub permeability: PermeabilityLaw,
    #[serde(default)]
    pub fracture: FractureFlow,
    /// f of k_f = f k_p with `fracture: multiplier`.
    #[serde(default)]
    pub multiplier: Option<f64>,
    /// Residual hydraulic aperture w_r of a shut crack with `fracture: cubic_law`:
    /// k_f = (w² + w_r²)/12 (I − n⊗n). Absent: 0, as in the paper.
    #[serde(default)]
    pub residual_aperture: Option<RawQuantity>,
    #[serde(default = "theta_t")]
    pub theta_t: f64,
    #[serde(default = "d_cr")]
    pub d_cr: f64,
}

fn yes() -> bool {
    true
}
fn theta_t() -> f64 {
    50.0
}
fn d_cr() -> f64 {
    0.9
}

impl Default for HydraulicsConfig {
    fn default() -> Self {
        Self {
            porosity_update: true,
            permeability: PermeabilityLaw::default(),
            fracture: FractureFlow::default(),
            multiplier: None,
            residual_aperture: None,
            theta_t: theta_t(),
            d_cr: d_cr(),
        }
    }
}

#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SolverConfig {
    #[serde(default = "rtol")]
    pub rtol: f64,
    /// Cap on Newton iterations with a fresh factorisation, per HM solve.
    #[serde(default = "max_newton")]
    pub max_newton: usize,
    /// Modified Newton across solves: chord steps also with an LU of an earlier solve
    /// (`newton::Chord::AcrossSolves`). Off by default: it speeds up smooth runs (the
    /// paper mesh's gas case to 900 s: 150 s against 208 s, the same steps and p_inj
    /// within 3e-6 MPa), but through crack jumps it takes other paths to the same
    /// tolerance and the coarse Sect. 6.1 cases then needed 2–3× the steps. With
    /// checkpoints (`outputs.checkpoint_every` not `none`) the LU is reused only within a
    /// step, so that a resumed run takes the same path (`Simulation::set_clean_step_boundaries`).
    #[serde(default)]
    pub reuse_factorisation: bool,
    /// Chord steps within a Newton solve, with the LU of that solve's first correction
    /// (`newton::Chord::WithinSolve`, implied by `reuse_factorisation`, so false with it
    /// is rejected). On by default; false gives plain Newton.
    #[serde(default = "yes")]
    pub chord_within_solve: bool,
    /// HM linear solver. `ldlt_gmres` keeps its preconditioner across solves; with
    /// checkpoints only within a step, as `reuse_factorisation`.
    #[serde(default)]
    pub linear: LinearWord,
    /// Cap on staggered iterations per step; 6× this at the minimum step, where a crack
    /// jump cannot be made smaller by a shorter step.
    #[serde(default = "max_staggered")]
    pub max_staggered: usize,
    #[serde(default = "d_tol")]
    pub d_tol: f64,
    /// At the minimum step, accept a capped step whose last max|Δd| < stall_factor · d_tol.
    #[serde(default = "stall_factor")]
    pub stall_factor: f64,
    /// Anderson acceleration depth of the staggered iteration (0: off, the default). It
    /// pays where a crack grows stably and the plain iteration contracts slowly
    /// (`verify_kregime`: depth 3, 20× fewer iterations, same results); on the gas cases'
    /// ci meshes it cost more steps and time, and on the water RFC cases it was slower.
    #[serde(default = "anderson_depth")]
    pub anderson_depth: usize,
    /// Extrapolate the staggered passes of d to their limit once they converge linearly
    /// with one dominant mode (`solver::extrapolate`). Off by default; not with
    /// `anderson_depth` > 0.
    #[serde(default)]
    pub extrapolation: bool,
    /// Keep the history monotone over every staggered iteration of a step, not only at
    /// the minimum step (see `SolverSettings::monotone_history`). Off by default.
    #[serde(default)]
    pub monotone_history: bool,
    #[serde(default)]
    pub stabilisation: StabilisationWord,
    /// How a step is solved: `staggered` (Sect. 5.1, the default) or `monolithic` (one
    /// Newton iteration on d with the HM unknowns solved at each trial d, every flow; a
    /// step it does not converge is solved staggered, and counted in `fallback_steps`).
    #[serde(default)]
    pub scheme: SchemeWord,
}

/// How each time step is solved (`solver::simulation::Scheme`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SchemeWord {
    #[default]
    Staggered,
    Monolithic,
}

fn rtol() -> f64 {
    solver_defaults().newton.rtol
}
fn max_newton() -> usize {
    solver_defaults().newton.max_iterations
}
fn max_staggered() -> usize {
    solver_defaults().max_iterations
}
fn d_tol() -> f64 {
    solver_defaults().d_tol
}
fn anderson_depth() -> usize {
    solver_defaults().anderson_depth
}
fn stall_factor() -> f64 {
    solver_defaults().stall_factor
}

impl Default for SolverConfig {
    fn default() -> Self {
        Self {
            rtol: rtol(),
            max_newton: max_newton(),
            reuse_factorisation: false,
            chord_within_solve: true,
            linear: LinearWord::default(),
            max_staggered: max_staggered(),
            d_tol: d_tol(),
            stall_factor: stall_factor(),
            anderson_depth: anderson_depth(),
            extrapolation: false,
            monotone_history: false,
            stabilisation: StabilisationWord::default(),
            scheme: SchemeWord::default(),
        }
    }
}

#[derive(Clone, Debug, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct OutputsConfig {
    /// Times at which fields (VTU) are written; the end state is always written.
    #[serde(default)]
    pub fields_at: Vec<RawQuantity>,
    /// Named monitor points [x, y]; their nearest node's pw and u_y go into the time series.
    #[serde(default)]
    pub monitors: BTreeMap<String, [RawQuantity; 2]>,
    /// Named cut lines sampled into `profiles.csv` at every `fields_at` time and at the end.
    #[serde(default)]
    pub profiles: BTreeMap<String, ProfileConfig>,
    /// Draw field maps mirrored about the symmetry axis x = 0 (default true).
    #[serde(default)]
    pub mirror: Option<bool>,
    /// Wall time between a running case's checkpoints (`"5 min"`, `"0 s"`: after every
    /// step), or `none`; absent: `spec::DEFAULT_CHECKPOINT_EVERY_S`.
    #[serde(default)]
    pub checkpoint_every: Option<RawQuantity>,
}

/// A straight cut line from `from` to `to` ([x, y] each), sampled at `points` points.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ProfileConfig {
    pub from: [RawQuantity; 2],
    pub to: [RawQuantity; 2],
    #[serde(default = "profile_points")]
    pub points: usize,
}

fn profile_points() -> usize {
    101
}

/// A choice written either as one word (`drained`) or as a mapping whose `kind` names it
/// and whose other keys give its values (`{ kind: pressure, pressure: "1 MPa" }`). An
/// unknown word is serde's unknown-variant error, so it carries the words allowed.
#[derive(Clone, Debug, PartialEq)]
pub enum WordOr<W, F> {
    Word(W),
    Full(F),
}

impl<'de, W: Deserialize<'de>, F: Deserialize<'de>> Deserialize<'de> for WordOr<W, F> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct WordOrVisitor<W, F>(PhantomData<(W, F)>);
        impl<'de, W: Deserialize<'de>, F: Deserialize<'de>> Visitor<'de> for WordOrVisitor<W, F> {
            type Value = WordOr<W, F>;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a word or a mapping with `kind`")
            }
            fn visit_str<E: de::Error>(self, s: &str) -> Result<Self::Value, E> {
                W::deserialize(s.into_deserializer()).map(WordOr::Word)
            }
            fn visit_map<A: MapAccess<'de>>(self, m: A) -> Result<Self::Value, A::Error> {
                F::deserialize(de::value::MapAccessDeserializer::new(m)).map(WordOr::Full)
            }
        }
        d.deserialize_any(WordOrVisitor(PhantomData))
    }
}

impl<W: Serialize, F: Serialize> Serialize for WordOr<W, F> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            WordOr::Word(w) => w.serialize(s),
            WordOr::Full(f) => f.serialize(s),
        }
    }
}

/// Which fluids are solved for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FlowModel {
    /// Single-phase water (Sect. 6.1).
    Water,
    /// Water and gas (Sects. 4, 6.2).
    TwoPhase,
    /// Pure mechanics.
    None,
}

/// What a zone does.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ZoneKind {
    /// A water mass source (`rate`).
    Injection,
    /// Elements of another material (`material`).
    Material,
    /// Initial damage d = 1 on its nodes.
    Damage,
    /// Nodes held at a pore pressure (`pressure`).
    FixedPressure,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CornerName {
    BottomLeft,
    BottomRight,
    TopLeft,
    TopRight,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Axis {
    X,
    Y,
}

/// The crack driving force.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CriterionKind {
    /// GFC, Eq. 40 (needs `gc`).
    Griffith,
    /// RFC, Eq. 49 (needs `sigma_cr`).
    Rankine,
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RankineStressWord {
    /// σ̃ = C : ε̃.
    #[default]
    Undegraded,
    Degraded,
}

/// Which energy is degraded.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SplitWord {
    /// Eqs. 27–29.
    #[default]
    Spectral,
    Isotropic,
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum MassWord {
    #[default]
    Lumped,
    Consistent,
}

/// Matrix permeability law.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PermeabilityLaw {
    /// Eq. 56.
    #[default]
    KozenyCarman,
    Constant,
}

/// Fracture permeability law.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FractureFlow {
    /// Eq. 57.
    #[default]
    CubicLaw,
    /// k_f = f k_p (`multiplier`).
    Multiplier,
    None,
}

/// HM linear solver.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum LinearWord {
    /// GMRES preconditioned by a kept LDLᵀ of the Jacobian's symmetric part, LU where it
    /// does not converge.
    LdltGmres,
    /// The multifrontal LU every Newton iteration (`solver::newton::LinearSolver::Lu`).
    #[default]
    Lu,
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum StabilisationWord {
    /// Eq. 68.
    #[default]
    Ppp,
    None,
}
