//! Snapshots of a Biot state as VTU files gathered in a PVD time collection.

use super::vtu::{write_vtu, FieldData, NamedField, PvdCollection, VtuMesh};
use crate::model::hm::HmProblem;
use std::io;
use std::path::{Path, PathBuf};

/// Writes `fields/step_NNNN.vtu` under a folder and keeps `fields/fields.pvd` current.
pub struct FieldWriter {
    dir: PathBuf,
    pvd: PvdCollection,
    count: usize,
}

impl FieldWriter {
    pub fn new(out: &Path) -> io::Result<Self> {
        let dir = out.join("fields");
        std::fs::create_dir_all(&dir)?;
        Ok(Self {
            pvd: PvdCollection::new(dir.join("fields.pvd")),
            dir,
            count: 0,
        })
    }

    /// A writer that continues a run whose fields were written at `times` (in order):
    /// the next file follows theirs, and the collection lists them.
    pub fn resume(out: &Path, times: &[f64]) -> io::Result<Self> {
        let mut w = Self::new(out)?;
        let files = times.iter().enumerate().map(|(i, &t)| (t, w.file(i)));
        let steps: Vec<(f64, PathBuf)> = files.collect();
        w.pvd.restore(steps);
        w.count = times.len();
        Ok(w)
    }

    /// The times of the fields written, in order.
    pub fn times(&self) -> Vec<f64> {
        self.pvd.times()
    }

    fn file(&self, index: usize) -> PathBuf {
        self.dir.join(format!("step_{index:04}.vtu"))
    }

    /// Nodal u, pw and d (two-phase runs add pg and S_w, "sw"); element σ'xx, σ'yy,
    /// σ'xy (Pa, tension positive) and in two-phase runs the gas's Darcy flux "gas_flux"
    /// (m/s).
    pub fn write(&mut self, problem: &HmProblem, x: &[f64], d: &[f64], t: f64) -> io::Result<()> {
        let mesh = &problem.setup.mesh;
        let (u, p) = problem.split_state(x);
        let s = problem.element_stress(x, d);
        let sxx: Vec<f64> = s.iter().map(|s| s.xx).collect();
        let syy: Vec<f64> = s.iter().map(|s| s.yy).collect();
        let sxy: Vec<f64> = s.iter().map(|s| s.xy).collect();
        let file = self.file(self.count);
        let (pg, sw) = (problem.gas_pressure(x), problem.saturation(x, d));
        let mut points = vec![
            NamedField {
                name: "u",
                data: FieldData::Vector2(&u),
            },
            scalar("pw", &p),
            scalar("d", d),
        ];
        for (name, v) in [("pg", &pg), ("sw", &sw)] {
            if let Some(v) = v {
                points.push(scalar(name, v));
            }
        }
        let mut cells = vec![
            scalar("sigma_eff_xx", &sxx),
            scalar("sigma_eff_yy", &syy),
            scalar("sigma_eff_xy", &sxy),
        ];
        let gas_flux = problem.element_gas_flux(x, d);
        if let Some(q) = &gas_flux {
            cells.push(NamedField {
                name: "gas_flux",
                data: FieldData::Vector2(q),
            });
        }
        write_vtu(
            &file,
            &VtuMesh {
                points: mesh.nodes(),
                cells: mesh.elems(),
            },
            &points,
            &cells,
        )?;
        self.count += 1;
        self.pvd.add(t, &file)
    }
}

fn scalar<'a>(name: &'static str, v: &'a [f64]) -> NamedField<'a> {
    NamedField {
        name,
        data: FieldData::Scalar(v),
    }
}
