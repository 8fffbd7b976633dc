//! A running case's checkpoint, `checkpoint.bin` in its folder: everything the next step
//! and the remaining outputs depend on (the solver's [`Carried`] state, the case's
//! [`Record`], the VTU fields written and how far `log.txt` had got), so that a case
//! stopped by Ctrl-C, SIGTERM or a crash continues from it with `--resume` and writes
//! byte for byte what an uninterrupted run writes.
//!
//! The file, little-endian: the magic `BFRCCKPT`, the format version (u32), the
//! fingerprint of the case file it belongs to (u64, FNV-1a of its YAML), the payload's
//! length (u64), the payload ([`codec`]), and the FNV-1a checksum of all bytes before it
//! (u64). A file that is not one, of another format version, corrupt or of another case
//! file is refused with a [`CheckpointError`] and the case starts from t = 0.

mod codec;

use super::inventory::Inventory;
use super::record::{MassTally, Record};
use super::series::{GasValue, MonitorValue, Sample};
use crate::linsolve::SolveStats;
use crate::model::hm::FluidBalance;
use crate::output::atomic::write_atomic;
use crate::solver::simulation::{Carried, State, Timings};
use crate::study::sweep::fnv1a;
use codec::{DecodeError, Decoder, Encoder};
use std::io;
use std::path::{Path, PathBuf};

/// The checkpoint's file name in a case's folder.
pub const FILE: &str = "checkpoint.bin";

/// Where a checkpoint that was refused on resuming is kept, so that a run started over
/// does not destroy it.
pub const REFUSED_FILE: &str = "checkpoint.refused.bin";

/// The fewest bytes a [`Sample`] takes: four numbers, two option tags and the monitors'
/// count (a case without monitors).
const SAMPLE_MIN_LEN: usize = 4 * 8 + 2 + 8;

/// The fewest bytes a [`MonitorValue`] takes: three numbers and two option tags.
const MONITOR_MIN_LEN: usize = 3 * 8 + 2;

const MAGIC: [u8; 8] = *b"BFRCCKPT";

/// Raised whenever the payload's layout or meaning changes.
pub const FORMAT_VERSION: u32 = 2;

/// Magic, version, fingerprint, payload length.
const HEADER_LEN: usize = 8 + 4 + 8 + 8;

/// The fingerprint of a case file: a checkpoint is used only by the case it came from.
pub fn fingerprint(case_yaml: &str) -> u64 {
    fnv1a(case_yaml.as_bytes())
}

/// A case as a checkpoint left it.
#[derive(Clone, Debug, PartialEq)]
pub struct Checkpoint {
    pub carried: Carried,
    pub record: Record,
    /// Times of the VTU fields written so far (`fields/step_NNNN.vtu`, in order).
    pub field_times: Vec<f64>,
    /// Length of `log.txt` at the checkpoint, bytes.
    pub log_len: u64,
    /// Wall time of the runs before, s.
    pub wall_s: f64,
    /// Version and commit of the program that wrote it.
    pub written_by: String,
}

/// Why a checkpoint was not used.
#[derive(Debug, thiserror::Error)]
pub enum CheckpointError {
    #[error("{}: cannot read: {source}", path.display())]
    Read { path: PathBuf, source: io::Error },
    #[error("{}: not a bentofrac checkpoint", path.display())]
    NotACheckpoint { path: PathBuf },
    #[error("{}: checkpoint format version {found}, this program reads version {FORMAT_VERSION}", path.display())]
    Version { path: PathBuf, found: u32 },
    #[error("{}: corrupt (checksum mismatch or cut short)", path.display())]
    Corrupt { path: PathBuf },
    #[error("{}: written for another case.yaml than this case's", path.display())]
    OtherCase { path: PathBuf },
    #[error("{}: {message}", path.display())]
    Content { path: PathBuf, message: String },
}

/// The program as a checkpoint records it.
fn this_program() -> String {
    format!(
        "bentofrac {} ({})",
        env!("CARGO_PKG_VERSION"),
        env!("BENTOFRAC_GIT_COMMIT")
    )
}

/// What [`write`] stores, borrowed from the running case.
pub struct Parts<'a> {
    pub carried: &'a Carried,
    pub record: &'a Record,
    pub field_times: &'a [f64],
    pub log_len: u64,
    pub wall_s: f64,
}

/// Writes `dir/checkpoint.bin` atomically.
pub fn write(dir: &Path, fingerprint: u64, parts: &Parts) -> io::Result<()> {
    let mut e = Encoder::default();
    e.str(&this_program());
    e.f64(parts.wall_s);
    e.u64(parts.log_len);
    e.f64s(parts.field_times);
    put_carried(&mut e, parts.carried);
    put_record(&mut e, parts.record);
    let payload = e.bytes;
    let mut bytes = Vec::with_capacity(HEADER_LEN + payload.len() + 8);
    bytes.extend_from_slice(&MAGIC);
    bytes.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    bytes.extend_from_slice(&fingerprint.to_le_bytes());
    bytes.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    bytes.extend_from_slice(&payload);
    let sum = fnv1a(&bytes);
    bytes.extend_from_slice(&sum.to_le_bytes());
    write_atomic(&dir.join(FILE), &bytes)
}

/// Reads `dir/checkpoint.bin` if there is one, refusing one that is not of the case file
/// with this `fingerprint`.
pub fn read(dir: &Path, fingerprint: u64) -> Result<Option<Checkpoint>, CheckpointError> {
    let path = dir.join(FILE);
    let bytes = match std::fs::read(&path) {
        Ok(b) => b,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(None),
        Err(source) => return Err(CheckpointError::Read { path, source }),
    };
    decode(&bytes, fingerprint).map(Some).map_err(|e| e.at(path))
}

/// Removes `dir/checkpoint.bin` (nothing to do without one).
pub fn remove(dir: &Path) -> io::Result<()> {
    match std::fs::remove_file(dir.join(FILE)) {
        Err(e) if e.kind() != io::ErrorKind::NotFound => Err(e),
        _ => Ok(()),
    }
}

/// Renames `dir/checkpoint.bin` to [`REFUSED_FILE`] (replacing an older one).
pub fn set_aside(dir: &Path) -> io::Result<()> {
    std::fs::rename(dir.join(FILE), dir.join(REFUSED_FILE))
}

/// A [`CheckpointError`] before it knows its file.
enum Refusal {
    NotACheckpoint,
    Version(u32),
    Corrupt,
    OtherCase,
    Content(String),
}

impl Refusal {
    fn at(self, path: PathBuf) -> CheckpointError {
        match self {
            Refusal::NotACheckpoint => CheckpointError::NotACheckpoint { path },
            Refusal::Version(found) => CheckpointError::Version { path, found },
            Refusal::Corrupt => CheckpointError::Corrupt { path },
            Refusal::OtherCase => CheckpointError::OtherCase { path },
            Refusal::Content(message) => CheckpointError::Content { path, message },
        }
    }
}

fn decode(bytes: &[u8], fingerprint: u64) -> Result<Checkpoint, Refusal> {
    if bytes.len() < MAGIC.len() || bytes[..MAGIC.len()] != MAGIC {
        return Err(Refusal::NotACheckpoint);
    }
    if bytes.len() < HEADER_LEN + 8 {
        return Err(Refusal::Corrupt);
    }
    let word = |at: usize| u64::from_le_bytes(bytes[at..at + 8].try_into().expect("8 bytes"));
    let version = u32::from_le_bytes(bytes[8..12].try_into().expect("4 bytes"));
    if version != FORMAT_VERSION {
        return Err(Refusal::Version(version));
    }
    let end = bytes.len() - 8;
    if word(20) != (end - HEADER_LEN) as u64 || fnv1a(&bytes[..end]) != word(end) {
        return Err(Refusal::Corrupt);
    }
    if word(12) != fingerprint {
        return Err(Refusal::OtherCase);
    }
    let mut d = Decoder::new(&bytes[HEADER_LEN..end]);
    let c = get_checkpoint(&mut d).map_err(Refusal::Content)?;
    if !d.is_done() {
        return Err(Refusal::Content("bytes left after the payload".into()));
    }
    Ok(c)
}

fn get_checkpoint(d: &mut Decoder) -> Result<Checkpoint, DecodeError> {
    Ok(Checkpoint {
        written_by: d.string()?,
        wall_s: d.f64()?,
        log_len: d.u64()?,
        field_times: d.f64s()?,
        carried: get_carried(d)?,
        record: get_record(d)?,
    })
}

fn put_carried(e: &mut Encoder, c: &Carried) {
    let Carried {
        state,
        next_dt,
        x_rate,
        have_rate,
        pressure_trend,
        timings,
    } = c;
    e.f64(state.t);
    e.f64s(&state.x);
    e.f64s(&state.d);
    e.seq(&state.history, |e, h| h.iter().for_each(|&v| e.f64(v)));
    e.f64(*next_dt);
    e.f64s(x_rate);
    e.bool(*have_rate);
    e.option(pressure_trend.as_ref(), |e, &(p, rate)| {
        e.f64(p);
        e.f64(rate);
    });
    put_timings(e, timings);
}

fn get_carried(d: &mut Decoder) -> Result<Carried, DecodeError> {
    let state = State {
        t: d.f64()?,
        x: d.f64s()?,
        d: d.f64s()?,
        history: d.seq(32, |d| Ok([d.f64()?, d.f64()?, d.f64()?, d.f64()?]))?,
    };
    Ok(Carried {
        state,
        next_dt: d.f64()?,
        x_rate: d.f64s()?,
        have_rate: d.bool()?,
        pressure_trend: d.option(|d| Ok((d.f64()?, d.f64()?)))?,
        timings: get_timings(d)?,
    })
}

fn put_timings(e: &mut Encoder, t: &Timings) {
    let Timings {
        hm_newton_s,
        pf_total_s,
        driving_force_s,
        hm_solver,
        pf_solver,
        staggered_iterations,
        newton_iterations,
        newton_at_floor,
        plain_newton_retries,
        accepted_steps,
        rejected_steps,
        monolithic_s,
        fallback_steps,
        monolithic_iterations,
        monolithic_solver,
    } = *t;
    for v in [hm_newton_s, pf_total_s, driving_force_s, monolithic_s] {
        e.f64(v);
    }
    put_stats(e, &hm_solver);
    put_stats(e, &pf_solver);
    put_stats(e, &monolithic_solver);
    for n in [
        staggered_iterations,
        newton_iterations,
        newton_at_floor,
        plain_newton_retries,
        accepted_steps,
        rejected_steps,
        fallback_steps,
        monolithic_iterations,
    ] {
        e.usize(n);
    }
}

fn get_timings(d: &mut Decoder) -> Result<Timings, DecodeError> {
    // Fields in the order `put_timings` writes them.
    let (hm_newton_s, pf_total_s, driving_force_s, monolithic_s) = (d.f64()?, d.f64()?, d.f64()?, d.f64()?);
    let (hm_solver, pf_solver, monolithic_solver) = (get_stats(d)?, get_stats(d)?, get_stats(d)?);
    Ok(Timings {
        hm_newton_s,
        pf_total_s,
        driving_force_s,
        monolithic_s,
        hm_solver,
        pf_solver,
        monolithic_solver,
        staggered_iterations: d.usize()?,
        newton_iterations: d.usize()?,
        newton_at_floor: d.usize()?,
        plain_newton_retries: d.usize()?,
        accepted_steps: d.usize()?,
        rejected_steps: d.usize()?,
        fallback_steps: d.usize()?,
        monolithic_iterations: d.usize()?,
    })
}

fn put_stats(e: &mut Encoder, s: &SolveStats) {
    let SolveStats {
        symbolic_s,
        numeric_s,
        solve_s,
        n_symbolic,
        n_numeric,
        n_reused,
        krylov_iterations,
        n_fallback,
    } = *s;
    for v in [symbolic_s, numeric_s, solve_s] {
        e.f64(v);
    }
    for n in [n_symbolic, n_numeric, n_reused, krylov_iterations, n_fallback] {
        e.usize(n);
    }
}

fn get_stats(d: &mut Decoder) -> Result<SolveStats, DecodeError> {
    Ok(SolveStats {
        symbolic_s: d.f64()?,
        numeric_s: d.f64()?,
        solve_s: d.f64()?,
        n_symbolic: d.usize()?,
        n_numeric: d.usize()?,
        n_reused: d.usize()?,
        krylov_iterations: d.usize()?,
        n_fallback: d.usize()?,
    })
}

fn put_record(e: &mut Encoder, r: &Record) {
    let Record {
        samples,
        profile_rows,
        next_field,
        steps,
        rejected,
        water,
        gas,
        inventories,
        pg_min,
        pg_max,
        boundary_reached,
    } = r;
    e.seq(samples, put_sample);
    e.seq(profile_rows, |e, row| e.seq(row, |e, cell| e.str(cell)));
    e.usize(*next_field);
    e.usize(*steps);
    e.usize(*rejected);
    put_tally(e, water);
    put_tally(e, gas);
    e.option(inventories.as_ref(), |e, (w, g)| {
        put_inventory(e, w);
        put_inventory(e, g);
    });
    for v in [pg_min, pg_max, boundary_reached] {
        e.opt_f64(*v);
    }
}

fn get_record(d: &mut Decoder) -> Result<Record, DecodeError> {
    Ok(Record {
        samples: d.seq(SAMPLE_MIN_LEN, get_sample)?,
        profile_rows: d.seq(8, |d| d.seq(8, Decoder::string))?,
        next_field: d.usize()?,
        steps: d.usize()?,
        rejected: d.usize()?,
        water: get_tally(d)?,
        gas: get_tally(d)?,
        inventories: d.option(|d| Ok((get_inventory(d)?, get_inventory(d)?)))?,
        pg_min: d.opt_f64()?,
        pg_max: d.opt_f64()?,
        boundary_reached: d.opt_f64()?,
    })
}

fn put_sample(e: &mut Encoder, s: &Sample) {
    let Sample {
        t,
        p_inj,
        pg_inj,
        pi_inj,
        max_d,
        fracture_length,
        monitors,
    } = s;
    for v in [t, p_inj, max_d, fracture_length] {
        e.f64(*v);
    }
    e.opt_f64(*pg_inj);
    e.opt_f64(*pi_inj);
    e.seq(monitors, |e, m| {
        let MonitorValue {
            pw,
            uy,
            d,
            gas,
            sigma_v,
        } = *m;
        for v in [pw, uy, d] {
            e.f64(v);
        }
        e.option(gas.as_ref(), |e, g| {
            e.f64(g.pg);
            e.f64(g.s_w);
        });
        e.opt_f64(sigma_v);
    });
}

fn get_sample(d: &mut Decoder) -> Result<Sample, DecodeError> {
    let (t, p_inj, max_d, fracture_length) = (d.f64()?, d.f64()?, d.f64()?, d.f64()?);
    Ok(Sample {
        t,
        p_inj,
        max_d,
        fracture_length,
        pg_inj: d.opt_f64()?,
        pi_inj: d.opt_f64()?,
        monitors: d.seq(MONITOR_MIN_LEN, |d| {
            Ok(MonitorValue {
                pw: d.f64()?,
                uy: d.f64()?,
                d: d.f64()?,
                gas: d.option(|d| {
                    Ok(GasValue {
                        pg: d.f64()?,
                        s_w: d.f64()?,
                    })
                })?,
                sigma_v: d.opt_f64()?,
            })
        })?,
    })
}

fn put_tally(e: &mut Encoder, t: &MassTally) {
    let FluidBalance {
        injected,
        stored,
        outflow,
        moved,
    } = t.total;
    for v in [injected, stored, outflow, moved] {
        e.f64(v);
    }
    e.opt_f64(t.max_relative_error);
}

fn get_tally(d: &mut Decoder) -> Result<MassTally, DecodeError> {
    Ok(MassTally {
        total: FluidBalance {
            injected: d.f64()?,
            stored: d.f64()?,
            outflow: d.f64()?,
            moved: d.f64()?,
        },
        max_relative_error: d.opt_f64()?,
    })
}

fn put_inventory(e: &mut Encoder, i: &Inventory) {
    let Inventory {
        initial,
        initial_mass,
        gap,
        max_relative_error,
    } = i;
    e.f64s(initial);
    e.f64(*initial_mass);
    e.f64(*gap);
    e.opt_f64(*max_relative_error);
}

fn get_inventory(d: &mut Decoder) -> Result<Inventory, DecodeError> {
    Ok(Inventory {
        initial: d.f64s()?,
        initial_mass: d.f64()?,
        gap: d.f64()?,
        max_relative_error: d.opt_f64()?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn example() -> (Carried, Record) {
        let carried = Carried {
            state: State {
                t: 12.5,
                x: vec![1.0, -2.0, 3.5],
                d: vec![0.0, 0.25],
                history: vec![[1.0, 2.0, 3.0, 4.0]],
            },
            next_dt: 0.75,
            x_rate: vec![0.1, 0.2, 0.3],
            have_rate: true,
            pressure_trend: Some((6.7e6, -1e3)),
            timings: Timings {
                accepted_steps: 7,
                ..Timings::default()
            },
        };
        let record = Record {
            samples: vec![Sample {
                t: 12.5,
                p_inj: 1.1e6,
                pg_inj: None,
                pi_inj: None,
                max_d: 0.25,
                fracture_length: 0.0,
                monitors: vec![MonitorValue {
                    pw: 1.0,
                    uy: -1e-4,
                    d: 0.0,
                    gas: Some(GasValue { pg: 2.0, s_w: 0.9 }),
                    sigma_v: None,
                }],
            }],
            profile_rows: vec![vec!["a".into(), "1.5".into()]],
            next_field: 1,
            steps: 7,
            rejected: 2,
            inventories: Some((Inventory::default(), Inventory::default())),
            pg_max: Some(1.2e6),
            ..Record::default()
        };
        (carried, record)
    }

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("bentofrac-checkpoint-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn save(dir: &Path, carried: &Carried, record: &Record) {
        let parts = Parts {
            carried,
            record,
            field_times: &[0.0, 10.0],
            log_len: 1234,
            wall_s: 3.0,
        };
        write(dir, 42, &parts).unwrap();
    }

    #[test]
    fn a_checkpoint_reads_back_as_written() {
        let dir = scratch("round");
        let (carried, record) = example();
        save(&dir, &carried, &record);
        let c = read(&dir, 42).unwrap().unwrap();
        assert_eq!((c.carried, c.record), (carried, record));
        assert_eq!((c.field_times, c.log_len, c.wall_s), (vec![0.0, 10.0], 1234, 3.0));
        assert_eq!(c.written_by, this_program());
        remove(&dir).unwrap();
        assert!(read(&dir, 42).unwrap().is_none(), "none without a file");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// A long record of a case without monitors or gas (each sample at its fewest bytes)
    /// reads back: the decoder's bound on a sequence's length must not exceed what such a
    /// payload holds.
    #[test]
    fn a_long_record_of_smallest_samples_reads_back() {
        let dir = scratch("smallest");
        let (carried, mut record) = example();
        let s = Sample {
            monitors: vec![],
            pg_inj: None,
            pi_inj: None,
            ..record.samples[0].clone()
        };
        record.samples = vec![s; 200];
        record.profile_rows.clear();
        record.inventories = None;
        save(&dir, &carried, &record);
        assert_eq!(read(&dir, 42).unwrap().unwrap().record, record);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// Every kind of bad file is refused with its own message, naming the file.
    #[test]
    fn corrupt_foreign_and_other_version_checkpoints_are_refused() {
        let dir = scratch("refused");
        let (carried, record) = example();
        save(&dir, &carried, &record);
        let path = dir.join(FILE);
        let good = std::fs::read(&path).unwrap();
        let refused = |bytes: &[u8], fp: u64| {
            std::fs::write(&path, bytes).unwrap();
            let e = read(&dir, fp).unwrap_err().to_string();
            assert!(e.contains(FILE), "{e}");
            e
        };
        assert!(refused(&good, 43).contains("another case.yaml"));
        let mut flipped = good.clone();
        flipped[HEADER_LEN + 20] ^= 1;
        assert!(refused(&flipped, 42).contains("corrupt"));
        assert!(refused(&good[..good.len() - 3], 42).contains("corrupt"));
        let mut other = good.clone();
        other[8..12].copy_from_slice(&(FORMAT_VERSION + 1).to_le_bytes());
        assert!(refused(&other, 42).contains(&format!("version {}", FORMAT_VERSION + 1)));
        assert!(refused(b"step t = 1 s", 42).contains("not a bentofrac checkpoint"));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
