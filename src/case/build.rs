//! From a validated [`CaseSpec`] to a ready simulation. Nothing is checked here: the spec
//! comes from `study::validate`, which has built the mesh and resolved every zone once.

use crate::material::elasticity::Elastic;
use crate::material::split::EnergySplit;
use crate::mesh::{Mesh, MeshError};
use crate::model::boundary::Fluid;
use crate::model::hm::{HmProblem, HmSetup, PoroMaterial};
use crate::model::phase_field::{Criterion, PhaseFieldProblem, PhaseFieldSetup, RankineStress, ReactionMass};
use crate::solver::simulation::Simulation;
use crate::spec::{CaseSpec, ZoneKind};

/// A case's simulation and the element and node sets its metrics read.
pub struct Built {
    pub sim: Simulation,
    pub probes: Probes,
}

/// Where a case's metrics are read.
#[derive(Clone, Debug, PartialEq)]
pub struct Probes {
    /// (name, nearest node) of each monitor point.
    pub monitors: Vec<(String, usize)>,
    /// Elements of the injection zones (their mean pressure is `p_inj`).
    pub injection_elems: Vec<usize>,
    /// Elements of injection zones and initial damage, sorted, excluded from fracture metrics.
    pub source_elems: Vec<usize>,
}

/// Builds the simulation of a case. The error is the mesh's, and cannot occur for a spec
/// from `study::validate`.
pub fn build(spec: &CaseSpec) -> Result<Built, MeshError> {
    let mesh = spec.build_mesh()?;
    let materials = spec
        .materials
        .iter()
        .map(|m| PoroMaterial {
            elastic: Elastic::from_young_poisson(m.young, m.poisson),
            porosity: m.porosity,
            permeability: m.permeability,
            viscosity: spec.fluid.viscosity,
            fluid_bulk: spec.fluid.bulk_modulus,
            fluid_density: spec.fluid.density,
            biot_intact: m.biot_intact,
            entry_value: m.entry_value,
        })
        .collect();
    let mut elem_material = vec![spec.default_material; mesh.n_elems()];
    let mut elem_source = vec![0.0; mesh.n_elems()];
    let mut elem_gas_source = vec![0.0; mesh.n_elems()];
    let (mut fixed_pressure, mut damage) = (Vec::new(), Vec::new());
    let (mut injection_elems, mut source_elems) = (Vec::new(), Vec::new());
    for z in &spec.zones {
        let elems = mesh.elems_in(&z.rect)?;
        match z.kind {
            ZoneKind::Injection { rate, fluid } => {
                let source = match fluid {
                    Fluid::Water => &mut elem_source,
                    Fluid::Gas => &mut elem_gas_source,
                };
                for &e in &elems {
                    source[e] += rate;
                }
                injection_elems.extend(&elems);
                source_elems.extend(&elems);
            }
            ZoneKind::Material(m) => {
                for &e in &elems {
                    elem_material[e] = m;
                }
            }
            ZoneKind::Damage => {
                damage.push(z.rect);
                source_elems.extend(&elems);
            }
            ZoneKind::FixedPressure(p) => fixed_pressure.push((z.rect, p)),
        }
    }
    source_elems.sort_unstable();
    source_elems.dedup();

    // Without crack growth the phase field keeps its initial value: a Rankine threshold
    // that is never reached.
    let (pf_setup, split, degradation_k) = match &spec.fracture {
        None => (
            PhaseFieldSetup {
                length: 1.0,
                criterion: Criterion::Rankine {
                    sigma_cr: f64::INFINITY,
                    zeta: 0.0,
                    stress: RankineStress::Undegraded,
                },
                initial_damage: damage,
                mass: ReactionMass::Lumped,
                viscosity: 0.0,
            },
            EnergySplit::Spectral,
            1e-6,
        ),
        Some(f) => (
            PhaseFieldSetup {
                length: f.length,
                criterion: f.criterion,
                initial_damage: damage,
                mass: f.mass,
                viscosity: f.viscosity,
            },
            f.split,
            f.degradation_k,
        ),
    };
    let monitors = spec
        .outputs
        .monitors
        .iter()
        .map(|(name, at)| (name.clone(), nearest_node(&mesh, *at)))
        .collect();
    let hm = HmSetup {
        hydraulics: spec.hydraulics,
        flow: spec.flow,
        elem_material,
        elem_source,
        elem_gas_source,
        initial_gas_pressure: spec.initial.pg,
        two_phase: spec.two_phase,
        materials,
        sigma0: spec.initial.sigma0(),
        boundaries: spec.boundaries.clone(),
        fixed_pressure,
        nodal: vec![],
        stabilisation: spec.stabilisation,
        degradation_k,
        split,
        crack_pressure: 0.0,
        mesh: mesh.clone(),
    };
    let pf = PhaseFieldProblem::new(&mesh, pf_setup)?;
    Ok(Built {
        sim: Simulation::new(HmProblem::new(hm), pf, spec.solver, spec.pw0()),
        probes: Probes {
            monitors,
            injection_elems,
            source_elems,
        },
    })
}

fn nearest_node(mesh: &Mesh, [x, y]: [f64; 2]) -> usize {
    (0..mesh.n_nodes())
        .min_by(|&a, &b| {
            let da = (mesh.nodes()[a][0] - x).hypot(mesh.nodes()[a][1] - y);
            let db = (mesh.nodes()[b][0] - x).hypot(mesh.nodes()[b][1] - y);
            da.total_cmp(&db)
        })
        .expect("a mesh has nodes")
}
