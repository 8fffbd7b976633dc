//! Checkpoints and restart: a case stopped between steps, or killed with a checkpoint
//! older than its last step, and then resumed writes byte for byte what the same case
//! run in one go writes (`timeseries.csv`, `final_state.csv`, `profiles.csv`) and ends
//! with the same outcome (the summary row's source) apart from wall time; for a water
//! case whose fracture grows (under both schemes) and for a two-phase gas injection. A
//! checkpoint that is corrupt or of another case file is refused, kept aside, and the
//! case starts from t = 0.
//! Run: `cargo test --release --test checkpoint`.

mod common;

use bentofrac::case::{self, checkpoint, CaseOutcome, Checkpointing, Status};
use bentofrac::spec::CaseSpec;
use bentofrac::study::schema::CaseConfig;
use bentofrac::study::validate::validate;
use common::GAS_INJECTION;
use std::cell::Cell;
use std::path::{Path, PathBuf};

/// The paper's domain on a 1.25 mm mesh (2.5 mm outside the band) with water injected
/// at 1 kg/(m³ s) and a GFC phase field: the fracture starts at 44 s (step 14 of 56) and
/// grows to 9 mm by 120 s.
const WATER: &str = r#"
geometry: { width: "25 mm", height: "50 mm" }
mesh:
  x: [{ length: "25 mm", size: "1.25 mm" }]
  y:
    - { length: "20 mm", size: "2.5 mm" }
    - { length: "10 mm", size: "1.25 mm" }
    - { length: "20 mm", size: "2.5 mm" }
materials:
  clay: { young: "307 MPa", poisson: 0.4, porosity: 0.044, permeability: "3.4e-21 m^2" }
default_material: clay
flow: water
zones:
  injection: { kind: injection, x: ["0 mm", "3.75 mm"], y: ["23.75 mm", "26.25 mm"], rate: "1 kg/(m^3 s)" }
initial: { pw: "1 MPa", sigma_v: "5 MPa", sigma_h: "5 MPa" }
boundaries:
  left: { mechanical: symmetry }
  right: { mechanical: confining, flow: drained }
  top: { mechanical: confining, flow: drained }
  bottom: { mechanical: confining, flow: drained }
  fixed_points: [{ corner: bottom_left, direction: y }]
fracture: { criterion: griffith, gc: "1 J/m^2", length: "2.5 mm" }
time: { end: "120 s", dt0: "5 s", dt_max: "20 s" }
outputs:
  fields_at: ["40 s", "80 s"]
  monitors: { mid: ["10 mm", "25 mm"] }
  profiles: { axis: { from: ["0 mm", "25 mm"], to: ["25 mm", "25 mm"], points: 21 } }
  checkpoint_every: "0 s"
"#;

/// The Sect. 6.2 gas injection of `common::GAS_INJECTION` to 1000 s, with outputs and a
/// checkpoint after every step.
fn gas() -> String {
    let case = GAS_INJECTION.replace(r#"end: "2000 s""#, r#"end: "1000 s""#);
    assert_ne!(case, GAS_INJECTION);
    case + r#"outputs:
  fields_at: ["500 s"]
  monitors: { slot: ["2 mm", "25 mm"] }
  profiles: { axis: { from: ["0 mm", "25 mm"], to: ["25 mm", "25 mm"], points: 21 } }
  checkpoint_every: "0 s"
"#
}

/// A case file checked, and the fingerprint of its YAML as the runner writes it.
fn case(yaml: &str) -> (CaseSpec, u64) {
    let config: CaseConfig = serde_yaml::from_str(yaml).expect("case file");
    let spec = validate(&config).unwrap_or_else(|e| panic!("{e}"));
    let fp = checkpoint::fingerprint(&serde_yaml::to_string(&config).unwrap());
    (spec, fp)
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("bentofrac-checkpoint-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs the case into `dir`; `before_step(k)` is asked before step k + 1 (k steps done)
/// and returns whether to stop there.
fn run(spec: &CaseSpec, fp: u64, dir: &Path, resume: bool, before_step: impl Fn(usize) -> bool) -> CaseOutcome {
    let asked = Cell::new(0);
    let stop = || {
        let k = asked.get();
        asked.set(k + 1);
        before_step(k)
    };
    case::run(spec, dir, &[], Some(Checkpointing::new(dir, fp, resume)), |_| {}, &stop)
}

/// What must not differ between a run in one go and a resumed one: everything but the
/// wall times (and the symbolic factorisations, which a resumed run computes again).
fn comparable(mut o: CaseOutcome) -> CaseOutcome {
    o.wall_s = 0.0;
    let t = &mut o.timings;
    (t.hm_newton_s, t.pf_total_s, t.driving_force_s, t.monolithic_s) = (0.0, 0.0, 0.0, 0.0);
    for s in [&mut t.hm_solver, &mut t.pf_solver, &mut t.monolithic_solver] {
        (s.symbolic_s, s.numeric_s, s.solve_s, s.n_symbolic) = (0.0, 0.0, 0.0, 0);
    }
    o
}

fn assert_same_files(a: &Path, b: &Path) {
    for f in ["timeseries.csv", "final_state.csv", "profiles.csv"] {
        let (x, y) = (std::fs::read(a.join(f)).unwrap(), std::fs::read(b.join(f)).unwrap());
        assert!(x == y, "{f} differs between {} and {}", a.display(), b.display());
    }
}

/// Runs `yaml` in one go, then stopped after `stop_at` steps and resumed (with the
/// checkpoint of step `older` put back when given: a kill mid-step after it), and
/// compares. Returns the outcome of the run in one go.
fn stop_and_resume(name: &str, yaml: &str, stop_at: usize, older: Option<usize>) -> CaseOutcome {
    let (spec, fp) = case(yaml);
    let whole = scratch(&format!("{name}-whole"));
    let once = run(&spec, fp, &whole, false, |_| false);
    assert_eq!(once.status, Status::Ok);
    assert!(once.steps > stop_at + 2, "{} steps", once.steps);

    let parted = scratch(&format!("{name}-parted"));
    let kept = parted.join("older.bin");
    let first = run(&spec, fp, &parted, false, |k| {
        if Some(k) == older {
            std::fs::copy(parted.join(checkpoint::FILE), &kept).unwrap();
        }
        k == stop_at
    });
    assert_eq!(first.status, Status::Interrupted);
    assert_eq!(first.steps, stop_at);
    let from = match older {
        Some(k) => {
            std::fs::rename(&kept, parted.join(checkpoint::FILE)).unwrap();
            k
        }
        None => stop_at,
    };
    let resumed = run(&spec, fp, &parted, true, |_| false);
    assert_eq!(resumed.status, Status::Ok);
    let log = std::fs::read_to_string(parted.join("log.txt")).unwrap();
    assert_eq!(log.matches("resumed from the checkpoint at t = ").count(), 1, "{log}");
    assert!(log.contains(&format!("after {from} steps")), "{log}");
    assert_eq!(
        log.matches("\nend: t = ").count(),
        1,
        "the stopped run's end is cut off: {log}"
    );
    assert_same_files(&whole, &parted);
    assert_eq!(comparable(resumed), comparable(once.clone()));
    let _ = std::fs::remove_dir_all(&whole);
    let _ = std::fs::remove_dir_all(&parted);
    once
}

/// The fracture of `once` exists at step `stop` and is longer at the end.
fn assert_grows_across(once: &CaseOutcome, stop: usize) {
    let (at_stop, end) = (
        once.samples[stop].fracture_length,
        once.samples.last().unwrap().fracture_length,
    );
    assert!(
        0.0 < at_stop && at_stop < end,
        "the fracture grows across the stop: {at_stop} → {end} m"
    );
}

#[test]
fn a_water_case_stopped_between_steps_and_resumed_is_bit_identical() {
    let once = stop_and_resume("water-stop", WATER, 30, None);
    assert_grows_across(&once, 30);
}

#[test]
fn a_water_case_killed_after_an_older_checkpoint_and_resumed_is_bit_identical() {
    stop_and_resume("water-kill", WATER, 40, Some(33));
}

/// The monolithic scheme resumes as it runs: its coupled LU's numbers are dropped at
/// step boundaries like the HM one's, and its counters come back with the checkpoint.
#[test]
fn a_monolithic_water_case_stopped_between_steps_and_resumed_is_bit_identical() {
    let once = stop_and_resume(
        "water-mono",
        &(WATER.to_string() + "solver: { scheme: monolithic }\n"),
        30,
        None,
    );
    assert!(once.timings.monolithic_iterations > 0, "coupled Newton was used");
    assert_grows_across(&once, 30);
}

#[test]
fn a_two_phase_case_stopped_and_resumed_is_bit_identical() {
    let once = stop_and_resume("gas-stop", &gas(), 5, None);
    assert!(once.two_phase && once.inventory_gas.is_some());
}

#[test]
fn a_two_phase_case_killed_after_an_older_checkpoint_and_resumed_is_bit_identical() {
    stop_and_resume("gas-kill", &gas(), 7, Some(3));
}

/// A corrupt checkpoint and one of another case file are refused with the reason in the
/// log, and the case runs from t = 0 to the result of a run in one go; a finished case
/// resumed takes no step.
#[test]
fn refused_checkpoints_start_from_zero_and_a_finished_case_takes_no_step() {
    let short = WATER
        .replace("end: \"120 s\"", "end: \"30 s\"")
        .replace("fields_at: [\"40 s\", \"80 s\"]", "fields_at: [\"10 s\"]");
    let (spec, fp) = case(&short);
    let dir = scratch("refused");
    let once = run(&spec, fp, &dir, false, |_| false);
    assert_eq!(once.status, Status::Ok);
    let whole = dir.join("whole");
    std::fs::create_dir_all(&whole).unwrap();
    for f in ["timeseries.csv", "final_state.csv", "profiles.csv"] {
        std::fs::copy(dir.join(f), whole.join(f)).unwrap();
    }
    // Finished: the final checkpoint is at the end time; resuming takes no step.
    let again = run(&spec, fp, &dir, true, |_| false);
    let log = std::fs::read_to_string(dir.join("log.txt")).unwrap();
    assert!(log.contains(&format!("after {} steps", once.steps)), "{log}");
    assert_eq!(comparable(again), comparable(once.clone()));
    assert_same_files(&whole, &dir);

    let stopped = |dir: &Path| {
        let o = run(&spec, fp, dir, false, |k| k == 3);
        assert_eq!(o.status, Status::Interrupted);
    };
    stopped(&dir);
    let path = dir.join(checkpoint::FILE);
    let mut bytes = std::fs::read(&path).unwrap();
    let mid = bytes.len() / 2;
    bytes[mid] ^= 0xff;
    std::fs::write(&path, &bytes).unwrap();
    let c = Checkpointing::new(&dir, fp, true);
    let said = c.describe().unwrap();
    assert!(
        said.contains("checkpoint not used") && said.contains("corrupt") && said.contains("t = 0"),
        "{said}"
    );
    let o = case::run(&spec, &dir, &[], Some(c), |_| {}, &|| false);
    let log = std::fs::read_to_string(dir.join("log.txt")).unwrap();
    assert!(log.contains("checkpoint not used") && log.contains("corrupt"), "{log}");
    assert!(!log.contains("resumed from"), "{log}");
    assert!(log.contains(checkpoint::REFUSED_FILE), "{log}");
    // The refused file is kept as it was, not removed.
    assert_eq!(std::fs::read(dir.join(checkpoint::REFUSED_FILE)).unwrap(), bytes);
    assert_eq!(comparable(o), comparable(once.clone()));
    assert_same_files(&whole, &dir);

    stopped(&dir);
    let other = Checkpointing::new(&dir, fp ^ 1, true);
    let said = other.describe().unwrap();
    assert!(said.contains("another case.yaml"), "{said}");
    let _ = std::fs::remove_dir_all(&dir);
}
