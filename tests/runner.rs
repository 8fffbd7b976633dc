//! The study runner on tiny, fast cases: validation errors that name the key, a failing
//! case that does not stop the others, resume after an interruption, the same summary
//! for one and two jobs, and checks that fail on results built to violate them.
//! Run: `cargo test --release --test runner`.

use bentofrac::chain::Chain;
use bentofrac::report::checks::{self, Check};
use bentofrac::report::compare::compare;
use bentofrac::run::{self, summary, RunOptions};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// A 2 × 4 element consolidation column; `broken` cannot converge (rtol below round-off).
const STUDY: &str = r#"
name: tiny
base:
  geometry: { width: "0.1 m", height: "1 m" }
  mesh:
    x: [{ length: "0.1 m", size: "0.05 m" }]
    y: [{ length: "1 m", size: "0.25 m" }]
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
  hydraulics: { porosity_update: false, permeability: constant, fracture: none }
  time: { end: "2 s", dt0: "0.1 s", dt_min: "0.025 s", dt_max: "0.5 s" }
  solver: { rtol: 1e-8 }
  outputs:
    monitors: { bottom: ["0 m", "0 m"] }
metrics:
  times: ["0.1 s", "2 s"]
sweep:
  cases:
    - { label: soft, set: { materials.soil.young: "10 MPa" } }
    - { label: stiff, set: { materials.soil.young: "20 MPa" } }
    - { label: broken, set: { solver.rtol: 1e-30 } }
  grid:
    boundaries.top.mechanical.pressure: ["100 kPa", "200 kPa"]
checks:
  - { name: load steps, kind: slope, x: pressure_kpa, y: bottom_pw_mpa_at_0p1s, expected: 0.001, tolerance: 0.0001, where: { label: soft } }
"#;

/// A fresh folder under the system temp dir, removed when the test passes and kept (its
/// path printed) when it fails, for inspection.
struct TempDir(PathBuf);

impl std::ops::Deref for TempDir {
    type Target = Path;
    fn deref(&self) -> &Path {
        &self.0
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        if std::thread::panicking() {
            eprintln!("kept {}", self.0.display());
        } else {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }
}

/// A fresh folder per call: tests run in parallel and some helpers (`load_err`) are shared.
fn tmp(name: &str) -> TempDir {
    static NEXT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let n = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let d = std::env::temp_dir().join(format!("bentofrac-runner-{name}-{}-{n}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    TempDir(d)
}

fn write_study(dir: &Path, text: &str) -> PathBuf {
    let p = dir.join("study.yaml");
    std::fs::write(&p, text).unwrap();
    p
}

fn opts(out: &Path, jobs: usize) -> RunOptions {
    RunOptions {
        jobs,
        out: Some(out.to_path_buf()),
        quiet: true,
        ..Default::default()
    }
}

/// `STUDY` without its `broken` case, with `outputs` lines appended after the monitor.
fn converging_with_outputs(lines: &str) -> String {
    STUDY
        .replace("    - { label: broken, set: { solver.rtol: 1e-30 } }\n", "")
        .replace(
            "    monitors: { bottom: [\"0 m\", \"0 m\"] }",
            &format!("    monitors: {{ bottom: [\"0 m\", \"0 m\"] }}\n{lines}"),
        )
}

fn load_err(text: &str) -> String {
    let dir = tmp("err");
    match run::load(&write_study(&dir, text), None) {
        Ok(_) => panic!("study should not load"),
        Err(e) => Chain(&e).to_string(),
    }
}

#[test]
fn a_misspelt_choice_is_rejected_with_the_nearest_word() {
    // In the base: serde's unknown variant, with the key path, the line and the suggestion.
    let e = load_err(&STUDY.replace("permeability: constant", "permeability: konstant"));
    assert!(
        e.contains("base.hydraulics.permeability") && e.contains("konstant") && e.contains("line"),
        "{e}"
    );
    assert!(e.contains("did you mean `constant`?"), "{e}");
    // In the short form of a boundary condition.
    let e = load_err(&STUDY.replace("left: { mechanical: symmetry }", "left: { mechanical: symetry }"));
    assert!(
        e.contains("boundaries.left.mechanical") && e.contains("did you mean `symmetry`?"),
        "{e}"
    );
    // In a swept value, which is only checked once the case is expanded: the case is named.
    let e = load_err(
        &STUDY
            .replace("solver: { rtol: 1e-8 }", "solver: { rtol: 1e-8, linear: lu }")
            .replace(
                "    - { label: broken, set: { solver.rtol: 1e-30 } }",
                "    - { label: broken, set: { solver.linear: ldlt_gmers } }",
            ),
    );
    assert!(
        e.contains("broken") && e.contains("ldlt_gmers") && e.contains("did you mean `ldlt_gmres`?"),
        "{e}"
    );
}

#[test]
fn a_turn_floor_needs_a_turn_limit_and_a_step_within_the_bounds() {
    let with = |time: &str| {
        load_err(&STUDY.replace(
            "time: { end: \"2 s\", dt0: \"0.1 s\", dt_min: \"0.025 s\", dt_max: \"0.5 s\" }",
            time,
        ))
    };
    let e = with(r#"time: { end: "2 s", dt0: "0.1 s", dt_min: "0.025 s", dt_max: "0.5 s", min_turn_step: "0.1 s" }"#);
    assert!(
        e.contains("time.min_turn_step") && e.contains("needs time.max_pressure_turn"),
        "{e}"
    );
    let e = with(
        r#"time: { end: "2 s", dt0: "0.1 s", dt_min: "0.025 s", dt_max: "0.5 s", max_pressure_turn: "1 kPa", min_turn_step: "1 s" }"#,
    );
    assert!(
        e.contains("time.min_turn_step") && e.contains("[time.dt_min, time.dt_max]"),
        "{e}"
    );
    let e = with(
        r#"time: { end: "2 s", dt0: "0.1 s", dt_min: "0.025 s", dt_max: "0.5 s", max_pressure_turn: "1 kPa", min_turn_step: "0.1 kPa" }"#,
    );
    assert!(e.contains("time.min_turn_step"), "wrong unit: {e}");
}

#[test]
fn every_bad_value_of_every_case_is_reported_at_once() {
    let e = load_err(
        &STUDY
            .replace("poisson: 0.25", "poisson: 0.7")
            .replace("dt_max: \"0.5 s\"", "dt_max: \"0.5 kg\""),
    );
    assert!(e.contains("materials.soil.poisson = 0.7"), "{e}");
    assert!(e.contains("time.dt_max"), "{e}");
    // The same error of the six cases is said once, naming them.
    assert_eq!(e.matches("materials.soil.poisson").count(), 1, "{e}");
    assert!(
        e.contains("soft_pressure=100kPa") && e.contains("broken_pressure=200kPa"),
        "{e}"
    );
}

#[test]
fn a_bad_check_is_rejected_before_any_case_runs() {
    let dir = tmp("badcheck");
    let out = dir.join("out");
    let typo = STUDY.replace("y: bottom_pw_mpa_at_0p1s", "y: bottom_pw_mpa_at_0p2s");
    let path = write_study(&dir, &typo);
    let e = match run::load(&path, None) {
        Ok(_) => panic!("study should not load"),
        Err(e) => Chain(&e).to_string(),
    };
    assert!(
        e.contains("checks")
            && e.contains("bottom_pw_mpa_at_0p2s")
            && e.contains("did you mean `bottom_pw_mpa_at_0p1s`?"),
        "{e}"
    );
    // The command line stops there too: exit code 2, nothing run.
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_bentofrac"))
        .args(["run", path.to_str().unwrap(), "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(
        status.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );
    assert!(!out.exists());
}

#[test]
fn bad_input_is_rejected_naming_the_key() {
    // A typo in a key: the path, the location and the nearest valid key.
    let e = load_err(&STUDY.replace("young: \"10 MPa\", poisson", "youngs: \"10 MPa\", poisson"));
    assert!(
        e.contains("base.materials.soil") && e.contains("youngs") && e.contains("did you mean `young`"),
        "{e}"
    );
    assert!(e.contains("line"), "{e}");
    // A wrong unit.
    let e = load_err(&STUDY.replace("young: \"10 MPa\", poisson", "young: \"10 mm\", poisson"));
    assert!(e.contains("materials.soil.young") && e.contains("10 mm"), "{e}");
    // A Biot coefficient outside [0, 1].
    let e = load_err(&STUDY.replace("porosity: 0.3,", "porosity: 0.3, biot_intact: 1.5,"));
    assert!(e.contains("materials.soil.biot_intact") && e.contains("1.5"), "{e}");
    // A negative stiffness on a spring boundary.
    let e = load_err(&STUDY.replace(
        "mechanical: { kind: pressure, pressure: \"100 kPa\" }",
        "mechanical: { kind: spring, pressure: \"100 kPa\", stiffness: \"-60 GPa/m\" }",
    ));
    assert!(
        e.contains("boundaries.top.mechanical.stiffness") && e.contains("negative"),
        "{e}"
    );
    // Chord steps across solves include those within one: switching the latter off
    // beside them is a contradiction.
    let e = load_err(&STUDY.replace(
        "solver: { rtol: 1e-8 }",
        "solver: { rtol: 1e-8, reuse_factorisation: true, chord_within_solve: false }",
    ));
    assert!(
        e.contains("solver.chord_within_solve") && e.contains("reuse_factorisation"),
        "{e}"
    );
    // Extrapolated passes beside Anderson acceleration.
    let e = load_err(&STUDY.replace(
        "solver: { rtol: 1e-8 }",
        "solver: { rtol: 1e-8, extrapolation: true, anderson_depth: 2 }",
    ));
    assert!(
        e.contains("solver.extrapolation") && e.contains("anderson_depth: 2"),
        "{e}"
    );
    // An unknown word, with a suggestion.
    let e = load_err(&STUDY.replace("flow: water", "flow: watr"));
    assert!(e.contains("flow") && e.contains("did you mean `water`"), "{e}");
    // A residual aperture: negative, in the wrong unit, or set without the cubic law.
    for (value, why) in [("\"-1e-6 m\"", "-1e-6 m"), ("\"1e-6 Pa\"", "1e-6 Pa")] {
        let e = load_err(&STUDY.replace(
            "fracture: none }",
            &format!("fracture: cubic_law, residual_aperture: {value} }}"),
        ));
        assert!(e.contains("hydraulics.residual_aperture") && e.contains(why), "{e}");
    }
    let e = load_err(&STUDY.replace("fracture: none }", "fracture: none, residual_aperture: \"1e-6 m\" }"));
    assert!(
        e.contains("hydraulics.residual_aperture") && e.contains("cubic_law"),
        "{e}"
    );
    // A sweep over a key the base does not have.
    let e = load_err(&STUDY.replace("materials.soil.young: \"20 MPa\"", "materials.soil.yung: \"20 MPa\""));
    assert!(
        e.contains("materials.soil.yung") && e.contains("materials.soil.young"),
        "{e}"
    );
    // A zone outside the domain.
    let e = load_err(&STUDY.replace(
        "  default_material: soil",
        "  default_material: soil\n  zones:\n    inj: { kind: injection, x: [\"0 m\", \"0.2 m\"], y: [\"0.5 m\", \"0.75 m\"], rate: \"0.1 kg/(m^3 s)\" }",
    ));
    assert!(e.contains("zones.inj.x"), "{e}");
    // A mesh or a cut line too large to allocate (found by tests/load_fuzz.rs).
    let e = load_err(&STUDY.replace("size: \"0.25 m\"", "size: \"1e-9 m\""));
    assert!(e.contains("mesh") && e.contains("more than the limit"), "{e}");
    let e = load_err(&STUDY.replace("size: \"0.25 m\" }", "size: \"0.25 m\", grade_to: \"1e-9 m\" }"));
    assert!(
        e.contains("mesh.y[0].grade_to") && e.contains("grades by more than"),
        "{e}"
    );
    let e = load_err(&converging_with_outputs(
        "    profiles: { axis: { from: [\"0 m\", \"0 m\"], to: [\"0 m\", \"1 m\"], points: 1000000000000 } }",
    ));
    assert!(e.contains("outputs.profiles.axis.points") && e.contains("limit"), "{e}");
}

/// `mesh.refine` divides every size and grading target by a whole number, so a sweep
/// over it is a mesh-convergence study; 0 and fractions are refused, naming the key.
#[test]
fn mesh_refine_divides_every_size_and_refuses_what_is_not_a_whole_number() {
    let graded = STUDY.replace("size: \"0.25 m\" }", "size: \"0.25 m\", grade_to: \"0.125 m\" }");
    let refined = graded.replace(
        "    y: [{ length: \"1 m\", size: \"0.25 m\", grade_to: \"0.125 m\" }]\n",
        "    y: [{ length: \"1 m\", size: \"0.25 m\", grade_to: \"0.125 m\" }]\n    refine: 2\n",
    );
    assert_ne!(refined, graded);
    let dir = tmp("refine");
    let mesh = |text: &str| {
        run::load(&write_study(&dir, text), None).unwrap().cases[0]
            .spec
            .mesh
            .clone()
    };
    let (m1, m2) = (mesh(&graded), mesh(&refined));
    for (a, b) in m1.x.iter().chain(&m1.y).zip(m2.x.iter().chain(&m2.y)) {
        assert_eq!(b.length, a.length);
        assert_eq!(b.size, a.size / 2.0);
        assert_eq!(b.grade_to, a.grade_to.map(|g| g / 2.0));
    }
    assert_eq!(m2.y[0].grade_to, Some(0.0625));
    let e = load_err(&refined.replace("refine: 2", "refine: 0"));
    assert!(e.contains("mesh.refine") && e.contains("at least 1"), "{e}");
    let e = load_err(&refined.replace("refine: 2", "refine: 1.5"));
    assert!(e.contains("refine"), "{e}");
}

#[test]
fn failing_case_is_reported_and_the_others_finish_and_resume_skips_them() {
    let dir = tmp("fail");
    let study = run::load(&write_study(&dir, STUDY), None).unwrap();
    assert_eq!(study.cases.len(), 6);
    let out = dir.join("out");
    let rows = run::run(&study, &opts(&out, 2)).unwrap();
    assert_eq!(rows.len(), 6);
    let failed: Vec<_> = rows.iter().filter(|r| r.status == "failed").collect();
    assert_eq!(failed.len(), 2, "{rows:?}");
    assert!(failed
        .iter()
        .all(|r| r.case.starts_with("broken") && r.message.contains("minimum step")));
    for r in rows.iter().filter(|r| r.status == "ok") {
        assert!(out.join(&r.case).join("timeseries.csv").exists());
        assert!(out.join(&r.case).join("fields/fields.pvd").exists());
        assert!(out.join(&r.case).join("case.yaml").exists());
    }
    // The failed cases still wrote their last good state and log.
    assert!(out.join(&failed[0].case).join("log.txt").exists());
    let df = summary::frame(&rows).unwrap();
    assert_eq!(df.height(), 6);
    assert!(df.column("status").is_ok() && df.column("pressure_kpa").is_ok() && df.column("peak1_mpa").is_ok());

    // Interrupted run: one finished case lost its result; resume reruns only that one
    // (and the failed ones), keeping the finished ones untouched.
    let victim = rows.iter().find(|r| r.status == "ok").unwrap().case.clone();
    std::fs::remove_file(out.join(&victim).join(run::RESULT_FILE)).unwrap();
    let kept = rows
        .iter()
        .find(|r| r.status == "ok" && r.case != victim)
        .unwrap()
        .case
        .clone();
    let stamp = std::fs::metadata(out.join(&kept).join(run::RESULT_FILE))
        .unwrap()
        .modified()
        .unwrap();
    let resumed = run::run(
        &study,
        &RunOptions {
            resume: true,
            ..opts(&out, 1)
        },
    )
    .unwrap();
    assert_eq!(resumed.len(), 6);
    assert!(resumed.iter().any(|r| r.case == victim && r.status == "ok"));
    assert_eq!(
        std::fs::metadata(out.join(&kept).join(run::RESULT_FILE))
            .unwrap()
            .modified()
            .unwrap(),
        stamp
    );
}

#[test]
fn one_and_two_jobs_give_the_same_summary() {
    let dir = tmp("jobs");
    let text = STUDY.replace("    - { label: broken, set: { solver.rtol: 1e-30 } }\n", "");
    let study = run::load(&write_study(&dir, &text), None).unwrap();
    let frames: Vec<_> = [1, 2]
        .iter()
        .map(|&j| {
            let rows = run::run(&study, &opts(&dir.join(format!("out{j}")), j)).unwrap();
            summary::frame(&rows).unwrap().drop("wall_s").unwrap()
        })
        .collect();
    let report = compare(&frames[0], &frames[1], 0.0);
    assert!(report.within(), "{report}");
}

#[test]
fn collect_rebuilds_the_time_series_metrics_and_keeps_the_rest() {
    let dir = tmp("refresh");
    let text = STUDY.replace("    - { label: broken, set: { solver.rtol: 1e-30 } }\n", "");
    let study = run::load(&write_study(&dir, &text), None).unwrap();
    let out = dir.join("out");
    let rows = run::run(&study, &opts(&out, 1)).unwrap();
    let result = |case: &str| out.join(case).join(run::RESULT_FILE);
    let stored: Vec<summary::CaseRow> = rows
        .iter()
        .map(|r| serde_yaml::from_str(&std::fs::read_to_string(result(&r.case)).unwrap()).unwrap())
        .collect();
    // Rebuilt from timeseries.csv, the rows match those computed from the run's samples.
    let report = compare(
        &summary::frame(&stored).unwrap(),
        &summary::frame(&rows).unwrap(),
        1e-12,
    );
    assert!(report.within(), "{report}");

    // A stored row from an older run: one time-series metric missing, one stale, and a count
    // that only the run knows.
    let mut old = stored[0].clone();
    old.metrics.retain(|(k, _)| k != "bottom_uy_mm_at_0p1s");
    for (k, c) in old.metrics.iter_mut() {
        match k.as_str() {
            "bottom_pw_mpa_at_2s" => *c = summary::Cell::Num(-1.0),
            "steps" => *c = summary::Cell::Num(12345.0),
            _ => {}
        }
    }
    std::fs::write(result(&old.case), serde_yaml::to_string(&old).unwrap()).unwrap();
    let again = run::collect_rows(&study, &out);
    let get = |r: &summary::CaseRow, key: &str| cell(r, key).cloned();
    for key in ["bottom_uy_mm_at_0p1s", "bottom_pw_mpa_at_2s"] {
        assert!(get(&again[0], key).is_some(), "{key}");
        assert_eq!(get(&again[0], key), get(&rows[0], key), "{key}");
    }
    assert_eq!(get(&again[0], "steps"), Some(summary::Cell::Num(12345.0)));
}

#[test]
fn checks_pass_on_the_run_and_fail_on_a_violating_summary() {
    let dir = tmp("checks");
    let text = STUDY.replace("    - { label: broken, set: { solver.rtol: 1e-30 } }\n", "");
    let study = run::load(&write_study(&dir, &text), None).unwrap();
    let rows = run::run(&study, &opts(&dir.join("out"), 2)).unwrap();
    let df = summary::frame(&rows).unwrap();
    let results = checks::evaluate(&study.checks, &df, &HashMap::new()).unwrap();
    assert!(results.iter().all(|r| r.passed()), "{}", checks::print_table(&results));

    // The same summary with the doubled load's pressure halved violates the slope.
    let mut bad = rows.clone();
    for r in bad.iter_mut().filter(|r| r.case.contains("200")) {
        for (k, v) in r.metrics.iter_mut() {
            if k == "bottom_pw_mpa_at_0p1s" {
                if let summary::Cell::Num(x) = v {
                    *x *= 0.5;
                }
            }
        }
    }
    let bad = summary::frame(&bad).unwrap();
    let results = checks::evaluate(&study.checks, &bad, &HashMap::new()).unwrap();
    assert!(results.iter().any(|r| !r.passed()), "{}", checks::print_table(&results));
    let _: Vec<Check> = study.checks.clone();

    // A check naming a case of the matrix without a result (here: left out of the run)
    // fails on its own; the others are still evaluated. A case the matrix lacks is an error.
    let extra = "  - { name: soft above stiff, kind: ordering, series: bottom_pw_mpa, higher: soft_pressure=100kPa, lower: stiff_pressure=100kPa }\n";
    let with_pair = text.clone() + extra;
    let study = run::load(&write_study(&dir, &with_pair), None).unwrap();
    let partial: Vec<_> = rows
        .iter()
        .filter(|r| r.case != "stiff_pressure=100kPa")
        .cloned()
        .collect();
    let results = run::evaluate_checks(&study, &summary::frame(&partial).unwrap(), &HashMap::new()).unwrap();
    assert_eq!(results.len(), 2, "{}", checks::print_table(&results));
    assert!(results[0].passed(), "{}", checks::print_table(&results));
    assert!(!results[1].passed() && results[1].value.contains("no result for case 'stiff_pressure=100kPa'"));
    // A case the matrix lacks is rejected when the study loads, before anything runs.
    let typo = text + &extra.replace("lower: stiff_", "lower: stif_");
    let err = load_err(&typo);
    assert!(err.contains("checks") && err.contains("stif_pressure=100kPa"), "{err}");
}

/// The annotated study of the study-file reference (docs/study-files.md) is a valid study:
/// it loads, expands and every case passes validation (so the documentation cannot drift
/// from the format).
#[test]
fn readme_example_study_is_valid() {
    let doc = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/study-files.md")).unwrap();
    let start = doc.find("```yaml\nname: example").expect("docs/study-files.md example") + 8;
    let end = start + doc[start..].find("```").unwrap();
    let dir = tmp("readme");
    let study = run::load(&write_study(&dir, &doc[start..end]), Some("ci")).unwrap();
    assert_eq!(study.cases.len(), 8);
    assert_eq!(study.checks.len(), 5);
}

/// The README's study at a glance is valid as it is written: its first YAML block (the
/// smallest complete study) loads alone, and with the sweep and the check of the next
/// two blocks appended it expands to their two cases with the check tried on them.
#[test]
fn readme_front_page_study_is_valid() {
    let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    let blocks: Vec<&str> = readme
        .split("```yaml\n")
        .skip(1)
        .map(|b| &b[..b.find("```").expect("a closed yaml block")])
        .collect();
    assert!(blocks.len() >= 3 && blocks[0].starts_with("name: "), "{blocks:?}");
    assert!(
        blocks[1].starts_with("sweep:") && blocks[2].starts_with("checks:"),
        "{blocks:?}"
    );
    let dir = tmp("readme-front");
    let smallest = run::load(&write_study(&dir, blocks[0]), None).unwrap();
    assert_eq!((smallest.cases.len(), smallest.checks.len()), (1, 0));
    let study = run::load(&write_study(&dir, &blocks[..3].concat()), None).unwrap();
    assert_eq!((study.cases.len(), study.checks.len()), (2, 1));
}

/// A check's `profiles:` entry replaces its fields under that profile only, and naming a
/// profile the study does not have is an error that names it.
#[test]
fn checks_take_per_profile_overrides() {
    let dir = tmp("check-profiles");
    let text = STUDY.replace(
        "tolerance: 0.0001, where: { label: soft } }",
        "tolerance: 0.0001, where: { label: soft }, profiles: { ci: { tolerance: 0.0005 } } }",
    ) + "profiles:\n  ci: { time.end: \"1 s\" }\n";
    let tolerance = |profile: Option<&str>| match &run::load(&write_study(&dir, &text), profile).unwrap().checks[0] {
        Check::Slope { tolerance, .. } => *tolerance,
        other => panic!("{other:?}"),
    };
    assert_eq!(tolerance(None), 0.0001);
    assert_eq!(tolerance(Some("ci")), 0.0005);
    let typo = text.replace("profiles: { ci: { tolerance", "profiles: { cl: { tolerance");
    let err = load_err(&typo);
    assert!(err.contains("checks[0]: profiles.cl") && err.contains("`ci`"), "{err}");
    // A profile may skip a check, giving the reason; the base profile still runs it.
    let skipping = text.replace(
        "profiles: { ci: { tolerance: 0.0005 } }",
        "profiles: { ci: { skip: \"ends at 1 s\" } }",
    );
    let ci = run::load(&write_study(&dir, &skipping), Some("ci")).unwrap();
    assert!(ci.checks.is_empty(), "{:?}", ci.checks);
    assert_eq!(ci.skipped_checks, vec!["load steps: ends at 1 s".to_string()]);
    assert_eq!(run::load(&write_study(&dir, &skipping), None).unwrap().checks.len(), 1);
    let no_reason = text.replace(
        "profiles: { ci: { tolerance: 0.0005 } }",
        "profiles: { ci: { skip: true } }",
    );
    let err = match run::load(&write_study(&dir, &no_reason), Some("ci")) {
        Ok(_) => panic!("a skip without a reason should not load"),
        Err(e) => Chain(&e).to_string(),
    };
    assert!(err.contains("checks[0]: profiles.ci.skip"), "{err}");
}

/// The study figures from a real (tiny) run: monitor series, water-pressure maps at the
/// requested time and at the end, and cut-line profiles, each a PNG and an SVG.
#[test]
fn study_figures_cover_fields_at_times_and_profiles() {
    let dir = tmp("figures");
    let text = converging_with_outputs(
        "    fields_at: [\"0.5 s\"]\n    profiles: { axis: { from: [\"0 m\", \"0 m\"], to: [\"0 m\", \"1 m\"], points: 11 } }",
    );
    let study = run::load(&write_study(&dir, &text), None).unwrap();
    let out = dir.join("out");
    run::run(&study, &opts(&out, 2)).unwrap();
    let written = run::plots::study_plots(&out, &study.cases).unwrap();
    for stem in [
        "monitor_bottom_pw",
        "pw_0p5s",
        "pw_end",
        "profile_axis_pw",
        "profile_axis_d",
    ] {
        for ext in ["png", "svg"] {
            let p = out.join("plots").join(format!("{stem}.{ext}"));
            assert!(
                p.metadata().is_ok_and(|m| m.len() > 1000),
                "{} missing; wrote {written:?}",
                p.display()
            );
        }
    }
    // No damage anywhere, so no phase-field maps.
    assert!(!out.join("plots").join("phase_field_end.png").exists());
    assert!(out
        .join(&study.cases[0].expanded.id)
        .join("snapshots")
        .join("state_0p5s.csv")
        .exists());
}

/// The steps land on every `metrics.times` time, so that a value "at t" is the state at
/// t and not the last step before it (without the landing the steps go 0.25 → 0.475 s).
#[test]
fn steps_land_on_metric_times() {
    let dir = tmp("land");
    let text = STUDY.replace(r#"times: ["0.1 s", "2 s"]"#, r#"times: ["0.1 s", "0.37 s", "2 s"]"#);
    let study = run::load(&write_study(&dir, &text), None).unwrap();
    let out = dir.join("out");
    let rows = run::run(
        &study,
        &RunOptions {
            only: Some("soft".into()),
            ..opts(&out, 1)
        },
    )
    .unwrap();
    assert!(!rows.is_empty() && rows.iter().all(|r| r.status == "ok"), "{rows:?}");
    for r in &rows {
        let series = std::fs::read_to_string(out.join(&r.case).join("timeseries.csv")).unwrap();
        let times: Vec<f64> = series
            .lines()
            .skip(1)
            .map(|l| l.split(',').next().unwrap().parse().unwrap())
            .collect();
        for want in [0.1, 0.37, 2.0] {
            assert!(
                times.iter().any(|&t| (t - want).abs() < 1e-9 * want),
                "{}: no step at {want} s in {times:?}",
                r.case
            );
        }
    }
}

/// `profiles.csv` carries the element's effective stress. In the consolidating column
/// (side walls on rollers) each element's mean total stress σ'_yy − pw equals the top
/// load exactly, and σ'_xx = ν/(1 − ν) σ'_yy = σ'_yy / 3 (ν = 0.25). Sampled at element
/// centres, where the interpolated pw is the element mean.
#[test]
fn profiles_carry_the_effective_stress() {
    let dir = tmp("profile-stress");
    let text = converging_with_outputs(
        "    profiles: { axis: { from: [\"0.025 m\", \"0.125 m\"], to: [\"0.025 m\", \"0.875 m\"], points: 4 } }",
    )
    .replace(
        "    - { label: stiff, set: { materials.soil.young: \"20 MPa\" } }\n",
        "",
    )
    .replace(
        "    boundaries.top.mechanical.pressure: [\"100 kPa\", \"200 kPa\"]",
        "    boundaries.top.mechanical.pressure: [\"100 kPa\"]",
    );
    let study = run::load(&write_study(&dir, &text), None).unwrap();
    let out = dir.join("out");
    let rows = run::run(&study, &opts(&out, 1)).unwrap();
    assert!(rows.len() == 1 && rows[0].status == "ok", "{rows:?}");
    let csv = std::fs::read_to_string(out.join(&rows[0].case).join("profiles.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("no {name} in {header:?}"))
    };
    let (pw, sxx, syy, sxy) = (
        col("pw_mpa"),
        col("sxx_eff_mpa"),
        col("syy_eff_mpa"),
        col("sxy_eff_mpa"),
    );
    let (mut n, mut top_syy) = (0, 0.0);
    for line in lines {
        let v: Vec<f64> = line.split(',').skip(1).map(|s| s.parse().unwrap()).collect();
        let at = |c: usize| v[c - 1];
        assert!(
            (at(syy) - at(pw) + 0.1).abs() < 1e-9,
            "total σ_yy {} in {line}",
            at(syy) - at(pw)
        );
        assert!(at(syy) < 0.0, "no effective stress yet in {line}");
        top_syy = at(syy);
        assert!((at(sxx) - at(syy) / 3.0).abs() < 1e-9, "{line}");
        assert!(at(sxy).abs() < 1e-9, "{line}");
        n += 1;
    }
    assert_eq!(n, 4);
    // The element under the drained top has taken over more than half of the load.
    assert!(top_syy < -0.05, "σ'_yy below the top {top_syy}");
}

/// An injection case: a water source in a drained, confined column.
const INJECTION: &str = r#"
name: balance
base:
  geometry: { width: "0.1 m", height: "1 m" }
  mesh:
    x: [{ length: "0.1 m", size: "0.05 m" }]
    y: [{ length: "1 m", size: "0.125 m" }]
  materials:
    soil: { young: "10 MPa", poisson: 0.25, porosity: 0.3, permeability: "1e-14 m^2" }
  default_material: soil
  flow: water
  zones:
    inj: { kind: injection, x: ["0 m", "0.05 m"], y: ["0.25 m", "0.375 m"], rate: "1 kg/(m^3 s)" }
    scar: { kind: damage, x: ["0 m", "0.05 m"], y: ["0.75 m", "0.875 m"] }
  initial: { pw: "1 MPa", sigma_v: "2 MPa", sigma_h: "2 MPa" }
  boundaries:
    left: { mechanical: symmetry }
    right: { mechanical: confining }
    bottom: { mechanical: symmetry }
    top: { mechanical: confining, flow: drained }
  hydraulics: { porosity_update: true, permeability: kozeny_carman, fracture: none }
  fracture: { criterion: rankine, sigma_cr: "50 MPa", length: "0.01 m", mass: lumped }
  time: { end: "20 s", dt0: "0.5 s", dt_min: "0.01 s", dt_max: "5 s" }
  solver: { rtol: 1e-8 }
"#;

/// The water balance of every step closes to the Newton tolerance, and the injected mass
/// is the source's rate × zone area × time (1 kg/(m³ s) × 0.05 m × 0.125 m × 20 s).
#[test]
fn the_water_balance_closes_on_an_injection_case() {
    let dir = tmp("balance");
    let study = run::load(&write_study(&dir, INJECTION), None).unwrap();
    let out = dir.join("out");
    let rows = run::run(&study, &opts(&out, 1)).unwrap();
    assert_eq!(rows[0].status, "ok", "{}", rows[0].message);
    match cell(&rows[0], "mass_error_max_water") {
        Some(summary::Cell::Num(e)) => assert!(*e < 1e-6, "largest relative water-balance error {e}"),
        other => panic!("no mass_error_max_water: {other:?}"),
    }
    let log = std::fs::read_to_string(out.join(&study.cases[0].expanded.id).join("log.txt")).unwrap();
    let last = log
        .lines()
        .rev()
        .find(|l| l.contains("water, kg/m"))
        .expect("water lines");
    let total = |what: &str| -> f64 {
        let tail = last.split("since t = 0:").nth(1).unwrap();
        let field = tail.split(',').find(|f| f.trim().starts_with(what)).unwrap();
        field.trim().trim_start_matches(what).trim().parse().unwrap()
    };
    let (injected, stored, outflow) = (total("injected"), total("stored"), total("outflow"));
    assert!((injected - 0.125).abs() < 1e-9, "{last}");
    assert!((injected - stored - outflow).abs() < 1e-6 * injected, "{last}");
    // Most of what was injected is still in the column after 20 s.
    assert!(stored > 0.9 * injected, "{last}");
}

/// A non-finite residual, a phase field outside [0, 1] and a Newton failure at the
/// minimum step each end their case as failed, naming the step, the time and what
/// failed, with the last good state written; the good case finishes and the exit code is 1.
#[test]
fn diverging_cases_fail_with_their_reason_and_the_others_finish() {
    let dir = tmp("diverge");
    let text = INJECTION.to_string()
        + r#"sweep:
  cases:
    - { label: good, set: { solver.rtol: 1e-8 } }
    - { label: nonfinite, set: { fluid.bulk_modulus: "1e-320 Pa" } }
    - { label: outside, set: { fracture.mass: consistent } }
    - { label: newton, set: { solver.rtol: 1e-30 } }
"#;
    let text = text.replace(
        "  flow: water\n",
        "  fluid: { bulk_modulus: \"2.2 GPa\" }\n  flow: water\n",
    );
    let path = write_study(&dir, &text);
    let out = dir.join("out");
    let run = std::process::Command::new(env!("CARGO_BIN_EXE_bentofrac"))
        .args([
            "run",
            path.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--jobs",
            "2",
        ])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert_eq!(
        run.status.code(),
        Some(1),
        "{stdout}{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let study = run::load(&path, None).unwrap();
    let rows = run::collect_rows(&study, &out);
    let row = |label: &str| rows.iter().find(|r| r.label == label).unwrap();
    assert_eq!(row("good").status, "ok", "{}", row("good").message);
    for (label, why) in [
        ("nonfinite", "non-finite"),
        ("outside", "outside [0, 1]"),
        ("newton", "did not converge"),
    ] {
        let r = row(label);
        assert_eq!(r.status, "failed", "{label}");
        assert!(
            r.message.contains("step 1:") && r.message.contains("t = 0") && r.message.contains(why),
            "{label}: {}",
            r.message
        );
        let case = out.join(&r.case);
        for file in ["fields/fields.pvd", "final_state.csv", "timeseries.csv", "log.txt"] {
            assert!(case.join(file).exists(), "{label}: no {file}");
        }
    }
}

/// `STUDY`'s converging cases: soft and stiff under two loads.
fn converging() -> String {
    STUDY.replace("    - { label: broken, set: { solver.rtol: 1e-30 } }\n", "")
}

/// Runs the `bentofrac` binary with `args`; returns the exit code and stdout + stderr.
fn cli(args: &[&str]) -> (Option<i32>, String) {
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_bentofrac"))
        .args(args)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&o.stdout).to_string() + &String::from_utf8_lossy(&o.stderr);
    (o.status.code(), text)
}

/// The cases of summary.csv in `out` with their status.
fn summary_status(out: &Path) -> Vec<(String, String)> {
    let df = bentofrac::report::read_csv(&out.join("summary.csv")).unwrap();
    let col = |name: &str| -> Vec<String> {
        let c = df.column(name).unwrap().str().unwrap().clone();
        c.into_iter().map(|v| v.unwrap_or_default().to_string()).collect()
    };
    col("case").into_iter().zip(col("status")).collect()
}

fn modified(path: &Path) -> std::time::SystemTime {
    std::fs::metadata(path).unwrap().modified().unwrap()
}

/// A result computed from another case file than the study now gives is not trusted:
/// the summary leaves it out, and `--resume` runs it again.
#[test]
fn a_result_from_another_case_file_is_left_out_and_resume_reruns_it() {
    let dir = tmp("stale");
    let out = dir.join("out");
    let before = run::load(&write_study(&dir, &converging()), None).unwrap();
    run::run(&before, &opts(&out, 2)).unwrap();
    let edited = converging().replace("young: \"20 MPa\" } }", "young: \"30 MPa\" } }");
    let after = run::load(&write_study(&dir, &edited), None).unwrap();
    let rows = run::collect_rows(&after, &out);
    let ids: Vec<&str> = rows.iter().map(|r| r.case.as_str()).collect();
    assert_eq!(ids, ["soft_pressure=100kPa", "soft_pressure=200kPa"]);
    let resume = RunOptions {
        resume: true,
        ..opts(&out, 2)
    };
    let plan = run::plan(&after, &resume, &out);
    assert_eq!(plan.changed, ["stiff_pressure=100kPa", "stiff_pressure=200kPa"]);
    assert_eq!(plan.todo, [2, 3]);
    // A case without case.yaml beside its result is not finished either.
    std::fs::remove_file(out.join("soft_pressure=100kPa").join(run::CASE_FILE)).unwrap();
    assert_eq!(run::plan(&after, &resume, &out).todo, [0, 2, 3]);
    assert_eq!(run::collect_rows(&after, &out).len(), 1);
    assert_eq!(run::run(&after, &resume).unwrap().len(), 4);
    assert!(run::plan(&after, &resume, &out).todo.is_empty());
}

/// The bug of issue #18: a study edited between run and resume. The resume says which
/// cases changed, reruns them (only them), and the summary and the folder's study copy
/// show the new value; a case removed from the study leaves the summary.
#[test]
fn resume_after_an_edit_reruns_the_changed_cases_and_the_summary_shows_the_new_values() {
    let dir = tmp("edit");
    let out = dir.join("out");
    let first = dir.join("first.yaml");
    std::fs::write(&first, converging()).unwrap();
    let (code, text) = cli(&["run", first.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(code, Some(0), "{text}");
    let soft = out.join("soft_pressure=100kPa").join(run::RESULT_FILE);
    let stamp = modified(&soft);
    let young = |out: &Path| {
        let df = bentofrac::report::read_csv(&out.join("summary.csv")).unwrap();
        let v: Vec<Option<f64>> = df.column("young_mpa").unwrap().f64().unwrap().into_iter().collect();
        v
    };
    assert_eq!(young(&out), [Some(10.0), Some(10.0), Some(20.0), Some(20.0)]);
    let result = |case: &str| std::fs::read_to_string(out.join(case).join(run::RESULT_FILE)).unwrap();
    let stiff_before = result("stiff_pressure=100kPa");

    let edited = converging().replace("young: \"20 MPa\" } }", "young: \"40 MPa\" } }");
    let second = dir.join("second.yaml");
    std::fs::write(&second, &edited).unwrap();
    let args = [
        "run",
        second.to_str().unwrap(),
        "--resume",
        "--out",
        out.to_str().unwrap(),
    ];
    let (code, text) = cli(&args);
    assert_eq!(code, Some(0), "{text}");
    assert!(
        text.contains("case stiff_pressure=100kPa: changed since its result")
            && text.contains("case stiff_pressure=200kPa: changed since its result")
            && !text.contains("case soft_pressure=100kPa: changed"),
        "{text}"
    );
    assert!(
        text.contains("resume: 2 finished, running 2: stiff_pressure=100kPa, stiff_pressure=200kPa"),
        "{text}"
    );
    assert_eq!(modified(&soft), stamp, "an unchanged case was rerun");
    assert_eq!(young(&out), [Some(10.0), Some(10.0), Some(40.0), Some(40.0)]);
    assert_ne!(result("stiff_pressure=100kPa"), stiff_before);
    assert_eq!(std::fs::read_to_string(out.join("study.yaml")).unwrap(), edited);
    // Resumed again, nothing is left to run.
    let (code, text) = cli(&args);
    assert_eq!(code, Some(0), "{text}");
    assert!(text.contains("resume: 4 finished, running 0: none"), "{text}");

    // A case removed from the study is left out of the summary (its folder stays).
    let fewer = edited.replace(
        "    - { label: stiff, set: { materials.soil.young: \"40 MPa\" } }\n",
        "",
    );
    std::fs::write(&second, &fewer).unwrap();
    let (code, text) = cli(&args);
    assert_eq!(code, Some(0), "{text}");
    let cases: Vec<String> = summary_status(&out).into_iter().map(|(c, _)| c).collect();
    assert_eq!(cases, ["soft_pressure=100kPa", "soft_pressure=200kPa"]);
    assert!(out.join("stiff_pressure=100kPa").join(run::RESULT_FILE).exists());
}

/// A case's stored result whose case.yaml no longer matches the folder's study copy is
/// reported as stale by `collect` and left out of its summary (exit 1: a case has no result).
#[test]
fn collect_leaves_out_a_case_whose_case_file_differs_from_the_study_copy() {
    let dir = tmp("collect-stale");
    let out = dir.join("out");
    let study = write_study(&dir, &converging());
    let (code, text) = cli(&["run", study.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(code, Some(0), "{text}");
    let case = out.join("soft_pressure=200kPa").join(run::CASE_FILE);
    let yaml = std::fs::read_to_string(&case).unwrap();
    std::fs::write(&case, yaml.replace("porosity: 0.3", "porosity: 0.35")).unwrap();
    let (code, text) = cli(&["collect", out.to_str().unwrap()]);
    assert_eq!(code, Some(1), "{text}");
    assert!(
        text.contains("warning: soft_pressure=200kPa: left out of the summary")
            && text.contains("no result yet for: soft_pressure=200kPa"),
        "{text}"
    );
    let cases: Vec<String> = summary_status(&out).into_iter().map(|(c, _)| c).collect();
    assert!(
        !cases.iter().any(|c| c == "soft_pressure=200kPa") && cases.len() == 3,
        "{cases:?}"
    );
}

/// `STUDY`'s soft cases with its passing `load steps` check and a `paper slope` check of
/// the same pressure step against `expected` (0.001 MPa per kPa passes, 0.002 fails), with
/// `keys` appended to the latter.
fn with_paper_slope(expected: &str, keys: &str) -> String {
    converging().replace(
        "    - { label: stiff, set: { materials.soil.young: \"20 MPa\" } }\n",
        "",
    ) + &format!(
        "  - {{ name: paper slope, kind: slope, x: pressure_kpa, y: bottom_pw_mpa_at_0p1s, \
             expected: {expected}, tolerance: 0.0001, where: {{ label: soft }}{keys} }}\n"
    )
}

/// The mark of `with_paper_slope`'s check, as a study author would write it.
const MARK: &str = ", known_deviation: \"steps by 0.001 MPa per kPa against 0.002 (this test)\"";

/// `run`'s exit code and console for `study`, and its checks.csv as (check, status, value).
fn run_and_read_checks(dir: &Path, study: &str) -> (Option<i32>, String, Vec<(String, String, String)>) {
    let out = dir.join("out");
    let path = write_study(dir, study);
    let (code, text) = cli(&["run", path.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    (code, text, checks_csv(&out))
}

/// checks.csv in `out` as (check, status, value) rows.
fn checks_csv(out: &Path) -> Vec<(String, String, String)> {
    let df = bentofrac::report::read_csv(&out.join("checks.csv")).unwrap();
    let col = |name: &str| -> Vec<String> {
        let c = df.column(name).unwrap().str().unwrap().clone();
        c.into_iter().map(|v| v.unwrap_or_default().to_string()).collect()
    };
    let (check, status, value) = (col("check"), col("status"), col("value"));
    (0..df.height())
        .map(|i| (check[i].clone(), status[i].clone(), value[i].clone()))
        .collect()
}

/// A failing check marked `known_deviation` is a `deviation` in checks.csv, listed apart on
/// the console with its reason, and leaves the exit code 0, under `run` and under `collect`.
#[test]
fn a_failing_check_marked_as_a_known_deviation_leaves_the_exit_code_0() {
    let dir = tmp("deviation");
    let (code, text, rows) = run_and_read_checks(&dir, &with_paper_slope("0.002", MARK));
    assert_eq!(code, Some(0), "{text}");
    let status: Vec<(&str, &str)> = rows.iter().map(|(c, s, _)| (c.as_str(), s.as_str())).collect();
    assert_eq!(status, [("load steps", "pass"), ("paper slope", "deviation")], "{text}");
    assert!(rows[1].2.contains("violated: slope"), "{rows:?}");
    assert!(
        text.contains("checks: 1 passed, 1 known deviation, 0 failed")
            && text.contains(
                "  paper slope (soft_pressure=100kPa, soft_pressure=200kPa): \
                 steps by 0.001 MPa per kPa against 0.002 (this test)"
            ),
        "{text}"
    );
    let (code, text) = cli(&["collect", dir.join("out").to_str().unwrap()]);
    assert_eq!(code, Some(0), "{text}");
    assert!(text.contains("checks: 1 passed, 1 known deviation, 0 failed"), "{text}");
}

/// A marked check that passes fails, saying the deviation is gone (exit code 1); with the
/// mark removed from the folder's study copy, `collect` passes it.
#[test]
fn a_marked_check_that_passes_fails_until_its_mark_is_removed() {
    let dir = tmp("deviation-gone");
    let (code, text, rows) = run_and_read_checks(&dir, &with_paper_slope("0.001", MARK));
    assert_eq!(code, Some(1), "{text}");
    assert_eq!(
        (rows[1].0.as_str(), rows[1].1.as_str()),
        ("paper slope", "fail"),
        "{rows:?}"
    );
    assert!(
        rows[1]
            .2
            .ends_with("; passes: the known deviation is gone, remove the check's known_deviation mark"),
        "{rows:?}"
    );
    assert!(
        text.contains("checks: 1 passed, 0 known deviations, 1 failed"),
        "{text}"
    );
    let out = dir.join("out");
    std::fs::write(out.join("study.yaml"), with_paper_slope("0.001", "")).unwrap();
    let (code, text) = cli(&["collect", out.to_str().unwrap()]);
    assert_eq!(code, Some(0), "{text}");
    let status: Vec<String> = checks_csv(&out).into_iter().map(|(_, s, _)| s).collect();
    assert_eq!(status, ["pass", "pass"], "{text}");
}

/// Without a mark, a failing check fails the run as before.
#[test]
fn an_unmarked_failing_check_still_gives_exit_code_1() {
    let dir = tmp("deviation-unmarked");
    let (code, text, rows) = run_and_read_checks(&dir, &with_paper_slope("0.002", ""));
    assert_eq!(code, Some(1), "{text}");
    let status: Vec<&str> = rows.iter().map(|(_, s, _)| s.as_str()).collect();
    assert_eq!(status, ["pass", "fail"], "{text}");
    assert!(
        text.contains("checks: 1 passed, 0 known deviations, 1 failed") && !text.contains("known deviations ("),
        "{text}"
    );
}

/// An empty or misspelt mark is rejected at load, naming the key; a profile may set the
/// mark for itself or clear it (`~`), and the base mark applies to every other profile.
#[test]
fn a_known_deviation_needs_its_reason_and_a_profile_may_set_or_clear_it() {
    for empty in ["\"\"", "\" \"", "~"] {
        let e = load_err(&with_paper_slope("0.002", &format!(", known_deviation: {empty}")));
        assert!(
            e.contains("checks[1]") && e.contains("known_deviation must give the reason"),
            "{empty}: {e}"
        );
    }
    let e = load_err(&with_paper_slope("0.002", ", known_deviaton: \"x\""));
    assert!(e.contains("checks[1]") && e.contains("known_deviaton"), "{e}");
    let dir = tmp("deviation-profiles");
    let ci = "profiles:\n  ci: { time.end: \"1 s\" }\n";
    let mark = |keys: &str, profile: Option<&str>| {
        let study = run::load(&write_study(&dir, &(with_paper_slope("0.002", keys) + ci)), profile).unwrap();
        study.checks[1].known_deviation().map(str::to_string)
    };
    let on_ci = ", profiles: { ci: { known_deviation: \"ci only\" } }";
    assert_eq!(mark(on_ci, None), None);
    assert_eq!(mark(on_ci, Some("ci")).as_deref(), Some("ci only"));
    let base = "steps by 0.001 MPa per kPa against 0.002 (this test)";
    assert_eq!(mark(MARK, Some("ci")).as_deref(), Some(base));
    let cleared = format!("{MARK}, profiles: {{ ci: {{ known_deviation: ~ }} }}");
    assert_eq!(mark(&cleared, None).as_deref(), Some(base));
    assert_eq!(mark(&cleared, Some("ci")), None);
}

/// A quick case, then two that take about 2.5 s each (50 000 steps), run one at a
/// time: `fast`, `slow1`, `slow2`; no checks.
fn slow_study() -> String {
    let text = converging();
    text[..text.find("checks:").unwrap()]
        .replace(
            "    - { label: soft, set: { materials.soil.young: \"10 MPa\" } }\n    - { label: stiff, set: { materials.soil.young: \"20 MPa\" } }\n",
            "    - { label: fast, set: { time.end: \"0.2 s\", time.dt0: \"0.1 s\", time.dt_max: \"0.1 s\" } }\n    - { label: slow1, set: { materials.soil.young: \"11 MPa\" } }\n    - { label: slow2, set: { materials.soil.young: \"12 MPa\" } }\n",
        )
        .replace("  grid:\n    boundaries.top.mechanical.pressure: [\"100 kPa\", \"200 kPa\"]\n", "")
        .replace(
            "time: { end: \"2 s\", dt0: \"0.1 s\", dt_min: \"0.025 s\", dt_max: \"0.5 s\" }",
            "time: { end: \"5 s\", dt0: \"1e-4 s\", dt_min: \"1e-5 s\", dt_max: \"1e-4 s\" }",
        )
        .replace("times: [\"0.1 s\", \"2 s\"]", "times: [\"0.1 s\"]")
}

/// Starts `run STUDY --jobs 1 --out OUT` and waits until the `fast` case has its result.
fn start_slow_run(dir: &Path, out: &Path) -> (std::process::Child, PathBuf) {
    let study = dir.join("slow.yaml");
    std::fs::write(&study, slow_study()).unwrap();
    let child = std::process::Command::new(env!("CARGO_BIN_EXE_bentofrac"))
        .args([
            "run",
            study.to_str().unwrap(),
            "--jobs",
            "1",
            "--out",
            out.to_str().unwrap(),
        ])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let fast = out.join("fast").join(run::RESULT_FILE);
    let start = std::time::Instant::now();
    while !fast.exists() {
        assert!(start.elapsed().as_secs() < 60, "the fast case did not finish");
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    (child, study)
}

fn signal(child: &std::process::Child, sig: &str) {
    let ok = std::process::Command::new("kill")
        .args([sig, &child.id().to_string()])
        .status()
        .unwrap();
    assert!(ok.success());
}

/// `--resume` after a stop runs exactly `slow1` and `slow2`, keeping `fast`; returns
/// what it printed.
fn resume_runs_exactly_the_unfinished(study: &Path, out: &Path) -> String {
    let fast = out.join("fast").join(run::RESULT_FILE);
    let stamp = modified(&fast);
    let (code, text) = cli(&[
        "run",
        study.to_str().unwrap(),
        "--jobs",
        "2",
        "--resume",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, Some(0), "{text}");
    assert!(text.contains("resume: 1 finished, running 2: slow1, slow2"), "{text}");
    assert_eq!(modified(&fast), stamp);
    let status = summary_status(out);
    assert_eq!(
        status,
        [("fast", "ok"), ("slow1", "ok"), ("slow2", "ok")].map(|(c, s)| (c.to_string(), s.to_string()))
    );
    text
}

/// Ctrl-C: no further case starts, the running one keeps its last good state and is
/// `interrupted` in the summary of what finished, the exit code is 130, and `--resume`
/// runs exactly the unfinished cases.
#[test]
fn sigint_stops_gracefully_and_resume_runs_the_unfinished_cases() {
    let dir = tmp("sigint");
    let out = dir.join("out");
    let (child, study) = start_slow_run(&dir, &out);
    signal(&child, "-INT");
    let o = child.wait_with_output().unwrap();
    let text = String::from_utf8_lossy(&o.stdout).to_string() + &String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(130), "{text}");
    assert!(
        text.contains("interrupted: 2 case(s) unfinished (slow1, slow2)"),
        "{text}"
    );
    assert_eq!(
        summary_status(&out),
        [("fast", "ok"), ("slow1", "interrupted")].map(|(c, s)| (c.to_string(), s.to_string()))
    );
    assert!(out.join("slow1").join("timeseries.csv").exists());
    assert!(out.join("slow1").join("final_state.csv").exists());
    assert!(!out.join("slow2").exists(), "a case started after Ctrl-C");
    assert!(
        out.join("slow1").join("checkpoint.bin").exists(),
        "no checkpoint at the stop"
    );
    let text = resume_runs_exactly_the_unfinished(&study, &out);
    assert!(
        text.contains("case slow1: resuming from its checkpoint at t = "),
        "{text}"
    );
    assert!(!text.contains("case slow2: resuming"), "{text}");
}

/// `kill -9`: nothing is written after it, yet `--resume` runs exactly the unfinished
/// cases (the running one had no result yet) and `collect` already works on what finished.
#[test]
fn sigkill_loses_only_the_running_case_and_resume_runs_the_unfinished_cases() {
    let dir = tmp("sigkill");
    let out = dir.join("out");
    let (mut child, study) = start_slow_run(&dir, &out);
    signal(&child, "-KILL");
    assert_eq!(child.wait().unwrap().code(), None);
    assert!(!out.join("slow1").join(run::RESULT_FILE).exists());
    let (code, text) = cli(&["collect", out.to_str().unwrap()]);
    assert_eq!(code, Some(1), "{text}");
    assert!(text.contains("no result yet for: slow1, slow2"), "{text}");
    resume_runs_exactly_the_unfinished(&study, &out);
}

/// `summary.csv` in `out` without its `wall_s` column.
fn summary_without_wall_time(out: &Path) -> Vec<Vec<String>> {
    let text = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    let rows: Vec<Vec<String>> = text.lines().map(|l| l.split(',').map(String::from).collect()).collect();
    let wall = rows[0].iter().position(|c| c == "wall_s").expect("a wall_s column");
    rows.into_iter()
        .map(|mut r| {
            r.remove(wall);
            r
        })
        .collect()
}

/// `kill -9` in the middle of a case that checkpoints every 0.2 s of wall time: `--resume`
/// continues it from its last checkpoint (older than the step it was killed in), and the
/// summary (apart from `wall_s`) and the time series and final states are byte for byte
/// those of a run that was never stopped.
#[test]
fn a_case_killed_mid_run_resumes_from_its_checkpoint_to_the_uninterrupted_result() {
    let dir = tmp("kill-resume");
    let monitors = "    monitors: { bottom: [\"0 m\", \"0 m\"] }";
    let text = slow_study().replace(monitors, &format!("{monitors}\n    checkpoint_every: \"0.2 s\""));
    assert_ne!(text, slow_study());
    let study = dir.join("ckpt.yaml");
    std::fs::write(&study, text).unwrap();
    let whole = dir.join("whole");
    let (code, log) = cli(&[
        "run",
        study.to_str().unwrap(),
        "--jobs",
        "1",
        "--out",
        whole.to_str().unwrap(),
    ]);
    assert_eq!(code, Some(0), "{log}");

    let out = dir.join("out");
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_bentofrac"))
        .args([
            "run",
            study.to_str().unwrap(),
            "--jobs",
            "1",
            "--out",
            out.to_str().unwrap(),
        ])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let checkpoint = out.join("slow1").join("checkpoint.bin");
    let start = std::time::Instant::now();
    while !checkpoint.exists() {
        assert!(start.elapsed().as_secs() < 60, "slow1 wrote no checkpoint");
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    std::thread::sleep(std::time::Duration::from_millis(300));
    signal(&child, "-KILL");
    assert_eq!(child.wait().unwrap().code(), None);
    assert!(
        !out.join("slow1").join(run::RESULT_FILE).exists(),
        "slow1 finished before the kill"
    );

    let (code, text) = cli(&[
        "run",
        study.to_str().unwrap(),
        "--jobs",
        "1",
        "--resume",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, Some(0), "{text}");
    assert!(
        text.contains("case slow1: resuming from its checkpoint at t = "),
        "{text}"
    );
    let log = std::fs::read_to_string(out.join("slow1").join("log.txt")).unwrap();
    assert_eq!(log.matches("resumed from the checkpoint at t = ").count(), 1, "{log}");
    assert_eq!(summary_without_wall_time(&out), summary_without_wall_time(&whole));
    for case in ["slow1", "slow2"] {
        for f in ["timeseries.csv", "final_state.csv"] {
            let (a, b) = (out.join(case).join(f), whole.join(case).join(f));
            assert!(
                std::fs::read(&a).unwrap() == std::fs::read(&b).unwrap(),
                "{case}/{f} differs"
            );
        }
    }
}

/// `outputs.checkpoint_every` takes a wall time of 0 or more, or `none`; anything else
/// is rejected naming the key.
#[test]
fn a_bad_checkpoint_interval_is_rejected_naming_the_key() {
    for good in ["\"0 s\"", "\"10 min\"", "none"] {
        let dir = tmp("ckpt-ok");
        let text = converging_with_outputs(&format!("    checkpoint_every: {good}"));
        run::load(&write_study(&dir, &text), None).unwrap_or_else(|e| panic!("{good}: {}", Chain(&e)));
    }
    for (bad, why) in [
        ("\"-1 s\"", "must be 0 or positive"),
        ("\"5 MPa\"", "none"),
        ("never", "none"),
    ] {
        let e = load_err(&converging_with_outputs(&format!("    checkpoint_every: {bad}")));
        assert!(e.contains("outputs.checkpoint_every") && e.contains(why), "{bad}: {e}");
    }
}

/// A profile that sets an unknown key fails the study's load, also when another profile
/// (or none) is run.
#[test]
fn every_profile_is_validated_when_the_study_loads() {
    let dir = tmp("profiles");
    let text = format!(
        "{}profiles:\n  ci: {{ time.end: \"1 s\" }}\n  paper: {{ solver.rtoll: 1e-9 }}\n",
        converging()
    );
    let path = write_study(&dir, &text);
    for profile in [None, Some("ci")] {
        let e = match run::load(&path, profile) {
            Ok(_) => panic!("{profile:?}: the study loaded"),
            Err(e) => Chain(&e).to_string(),
        };
        assert!(
            e.contains("profiles.paper.solver.rtoll") && e.contains("did you mean"),
            "{e}"
        );
    }
    let fixed = write_study(&dir, &text.replace("rtoll", "rtol"));
    assert!(run::load(&fixed, Some("ci")).is_ok());
}

/// The draft studies (not run by CI) still load: a key renamed since they were written
/// would otherwise only show when someone runs one.
#[test]
fn every_draft_study_loads() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("studies").join("drafts");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|x| x == "yaml") {
            if let Err(e) = run::load(&path, None) {
                panic!("{}", Chain(&e));
            }
            n += 1;
        }
    }
    assert!(n >= 4, "{n} drafts in {}", dir.display());
}

/// Every results folder says what made it: version, commit, study hash, profile and
/// command line; `compare` prints both sides' and warns when the studies differ.
#[test]
fn provenance_is_recorded_and_compare_warns_about_different_studies() {
    let dir = tmp("provenance");
    let text = converging();
    let study = write_study(&dir, &text);
    let other = dir.join("other.yaml");
    std::fs::write(&other, text.replace("porosity: 0.3", "porosity: 0.31")).unwrap();
    for (s, out) in [(&study, "a"), (&study, "b"), (&other, "c")] {
        let (code, log) = cli(&["run", s.to_str().unwrap(), "--out", dir.join(out).to_str().unwrap()]);
        assert_eq!(code, Some(0), "{log}");
    }
    let p: bentofrac::workflow::provenance::Provenance =
        serde_yaml::from_str(&std::fs::read_to_string(dir.join("a").join("provenance.yaml")).unwrap()).unwrap();
    assert_eq!(p.version, env!("CARGO_PKG_VERSION"));
    assert!(!p.commit.is_empty());
    assert_eq!(
        p.study_hash,
        bentofrac::workflow::provenance::study_hash(text.as_bytes())
    );
    assert_eq!(p.profile, None);
    assert!(p.command.iter().any(|a| a == "run") && p.command.iter().any(|a| a.ends_with("study.yaml")));
    let dir_arg = |n: &str| dir.join(n).to_str().unwrap().to_string();
    let (code, log) = cli(&["compare", &dir_arg("a"), &dir_arg("b")]);
    assert_eq!(code, Some(0), "{log}");
    assert!(log.contains("a: bentofrac ") && log.contains("b: bentofrac "), "{log}");
    assert!(!log.contains("warning"), "{log}");
    let summary_c = dir.join("c").join("summary.csv");
    let (_, log) = cli(&["compare", &dir_arg("a"), summary_c.to_str().unwrap()]);
    assert!(
        log.contains("warning: a and b come from different study files"),
        "{log}"
    );
}

/// `bench` writes its figures to `bench.csv`; with nothing to time, the machine's row alone.
#[test]
fn bench_writes_its_figures_to_a_csv() {
    let dir = tmp("bench");
    let out = dir.join("bench");
    let (code, log) = cli(&[
        "bench",
        "--repeats",
        "0",
        "--steps",
        "0",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, Some(0), "{log}");
    let text = std::fs::read_to_string(out.join("bench.csv")).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "table,case,quantity,value,unit", "{text}");
    assert_eq!(lines.len(), 2, "{text}");
    assert!(
        lines[1].starts_with("machine,") && lines[1].contains(",cores,"),
        "{text}"
    );
}

/// The targets of a page's Markdown images, `![alt](target)`, and links, `[text](target)`,
/// percent-decoded.
fn markdown_targets(md: &str) -> (Vec<String>, Vec<String>) {
    let (mut images, mut links) = (Vec::new(), Vec::new());
    let mut rest = md;
    while let Some(open) = rest.find("](") {
        let close = open + rest[open..].find(')').expect("a link closes");
        let target = bentofrac::report::markdown::unlink(&rest[open + 2..close]);
        let start = rest[..open].rfind('[').expect("a link opens");
        if rest[..start].ends_with('!') {
            images.push(target);
        } else {
            links.push(target);
        }
        rest = &rest[close..];
    }
    (images, links)
}

/// `run` ends by writing report.md: every case of the summary and every check of checks.csv
/// is on the page, and every image it embeds is a figure of plots/ (each of them once);
/// `report` writes the same page again from the folder.
#[test]
fn run_writes_a_report_with_every_case_check_and_figure() {
    let dir = tmp("report");
    let text = converging_with_outputs(
        "    fields_at: [\"0.5 s\"]\n    profiles: { axis: { from: [\"0 m\", \"0 m\"], to: [\"0 m\", \"1 m\"], points: 11 } }",
    );
    let study = write_study(&dir, &text);
    let out = dir.join("out");
    let (code, log) = cli(&["run", study.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(code, Some(0), "{log}");
    assert!(
        log.contains(&format!("report: {}", out.join("report.md").display())),
        "{log}"
    );
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    for (case, status) in summary_status(&out) {
        assert!(md.contains(&format!("| `{case}` |")), "case {case} missing:\n{md}");
        assert_eq!(status, "ok");
    }
    let rows = checks_csv(&out);
    assert!(!rows.is_empty());
    for (check, status, _) in &rows {
        let name = bentofrac::report::markdown::text(check);
        assert!(md.contains(&format!("| {name} |")), "check {check} missing:\n{md}");
        assert_eq!(status, "pass");
    }
    let (images, links) = markdown_targets(&md);
    for target in images.iter().chain(&links) {
        assert!(out.join(target).is_file(), "{target} does not exist:\n{md}");
    }
    let mut pngs: Vec<String> = std::fs::read_dir(out.join("plots"))
        .unwrap()
        .map(|e| format!("plots/{}", e.unwrap().file_name().to_string_lossy()))
        .filter(|n| n.ends_with(".png"))
        .collect();
    pngs.sort();
    let mut embedded = images.clone();
    embedded.sort();
    assert_eq!(embedded, pngs);
    for stem in ["monitor_bottom_pw", "pw_0p5s", "pw_end", "profile_axis_pw"] {
        assert!(images.contains(&format!("plots/{stem}.png")), "{stem}: {images:?}");
    }
    assert!(
        md.contains("- study_hash: `fnv1a64:") && md.contains("- binary: `"),
        "{md}"
    );
    let (code, log) = cli(&["report", out.to_str().unwrap()]);
    assert_eq!(code, Some(0), "{log}");
    assert_eq!(std::fs::read_to_string(out.join("report.md")).unwrap(), md);
}

/// `collect` writes report.md too; with the study copy, the cases without a result are on
/// the page as such.
#[test]
fn collect_writes_a_report_that_names_the_cases_without_a_result() {
    let dir = tmp("report-collect");
    let study = write_study(&dir, &converging());
    let out = dir.join("out");
    let path = study.to_str().unwrap();
    let (code, log) = cli(&["run", path, "--out", out.to_str().unwrap(), "--shard", "0/2"]);
    assert_eq!(code, Some(0), "{log}");
    assert!(!out.join("report.md").exists());
    let (code, log) = cli(&["collect", out.to_str().unwrap()]);
    assert_eq!(code, Some(1), "{log}");
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    let loaded = run::load(&study, None).unwrap();
    let ran: Vec<String> = summary_status(&out).into_iter().map(|(c, _)| c).collect();
    assert_eq!(ran.len(), 2, "{log}");
    for case in loaded.cases.iter().map(|c| &c.expanded.id) {
        let line = md
            .lines()
            .find(|l| l.starts_with(&format!("| `{case}` |")))
            .unwrap_or_else(|| panic!("case {case} missing:\n{md}"));
        assert_eq!(line.contains("*no result*"), !ran.contains(case), "{line}");
    }
    assert!(md.contains("2 without a result"), "{md}");
}

/// `report` needs a summary: without one it fails with exit code 2, naming the file.
#[test]
fn report_without_a_summary_fails_naming_the_missing_file() {
    let dir = tmp("report-missing");
    let (code, log) = cli(&["report", dir.to_str().unwrap()]);
    assert_eq!(code, Some(2), "{log}");
    let file = dir.join("summary.csv");
    assert!(
        log.contains(&format!("bentofrac: {}: no such file", file.display())),
        "{log}"
    );
    assert!(!dir.join("report.md").exists());
}

/// A results folder as older runs committed it: no study copy, and a checks.csv with
/// `pass` only (before `status` and `known_deviation`); the page counts and shows them.
#[test]
fn report_reads_a_committed_folder_with_an_older_checks_file() {
    let dir = tmp("report-old");
    std::fs::write(
        dir.join("summary.csv"),
        "case,label,sigma_v_mpa,status,peak1_mpa,wall_s,message\n\
         sigma_v=3MPa,\"\",3.0,ok,4.6615838748090725,51.797996582,\"\"\n\
         sigma_v=5MPa,\"\",5.0,failed,,1.5,\"Newton diverged\"\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("checks.csv"),
        "check,cases,value,expected,pass\n\
         peak rises,\"sigma_v=3MPa, sigma_v=5MPa\",1.0,≥ 1,true\n\
         peak steps,sigma_v=3MPa,0.5,1 ± 0.1,false\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("provenance.yaml"),
        "version: 0.1.0\ncommit: c3746d4\nstudy: studies/water.yaml\nstudy_hash: fnv1a64:0\nprofile: ci\n\
         command: [/tmp/bf, run, studies/water.yaml]\n",
    )
    .unwrap();
    let (code, log) = cli(&["report", dir.to_str().unwrap()]);
    assert_eq!(code, Some(0), "{log}");
    let md = std::fs::read_to_string(dir.join("report.md")).unwrap();
    assert!(md.starts_with("# water (profile ci)\n"), "{md}");
    assert!(md.contains("| `sigma_v=3MPa` | 3 | ok |"), "{md}");
    assert!(
        md.contains("| `sigma_v=5MPa` | 5 | **failed** | Newton diverged |"),
        "{md}"
    );
    assert!(md.contains("| `sigma_v=3MPa` | 4.662 | 51.8 |"), "{md}");
    assert!(md.contains("checks: 1 passed, 0 known deviations, 1 failed"), "{md}");
    assert!(md.contains("| 1 | peak rises |") && md.contains("| pass |"), "{md}");
    assert!(md.contains("| 2 | peak steps |") && md.contains("| **FAIL** |"), "{md}");
    assert!(
        md.contains("- binary: `/tmp/bf`\n- arguments: `run studies/water.yaml`\n"),
        "{md}"
    );
    assert!(md.contains("No figures in plots/."), "{md}");
}

/// The monolithic scheme with two-phase flow (`gas_cvc_chain_rule`'s ci profile: gas
/// injection into a constant-volume cell to 20 000 s, with the chain-rule storage whose
/// start content depends on d, and `monotone_history`): the staggered gas-pressure peaks
/// to Deliver 4's 0.02 MPa of #34, the fracture within an element, coupled Newton on most
/// of the steps in which d moves. Measured: peaks within 4.7e-5 MPa, the same fracture.
#[test]
fn the_monolithic_scheme_with_two_phase_flow_follows_the_staggered_results() {
    let text = bundled_study("gas_cvc_chain_rule.yaml");
    let mono = text.replace(
        "  solver: { monotone_history: true, rtol: 1e-9 }\n",
        "  solver: { scheme: monolithic, monotone_history: true, rtol: 1e-9 }\n",
    );
    assert_ne!(mono, text);
    let found = run_both_schemes("mono-gas", &text, &mono, ["pg_peak1_mpa", "pg_peak2_mpa"]);
    assert_eq!(found[0].len(), 1);
    assert_schemes_agree(&found, 0.02);
}

/// One case of a study run under both schemes: its id, two peaks (MPa), fracture length
/// (mm) and orientation, and its accepted steps in which d moved by more than 1e-3
/// against those of them solved by coupled Newton.
#[derive(Debug)]
struct SchemeCase {
    case: String,
    peaks: [f64; 2],
    length: f64,
    orientation: String,
    moving: usize,
    coupled: usize,
}

/// Runs the ci profile of `staggered` and of `monolithic` (two study texts) and returns
/// each one's cases, with the summary's `peaks` columns.
fn run_both_schemes(tag: &str, staggered: &str, monolithic: &str, peaks: [&str; 2]) -> [Vec<SchemeCase>; 2] {
    let dir = tmp(tag);
    [("staggered", staggered), ("monolithic", monolithic)].map(|(name, text)| {
        let (out, rows) = run_ci_variant(&dir, name, text, 2);
        rows.iter()
            .map(|row| {
                assert_eq!(row.status, "ok", "{name} {}: {}", row.case, row.message);
                let num = |key: &str| match cell(row, key) {
                    Some(summary::Cell::Num(v)) => *v,
                    other => panic!("{name} {}: {key}: {other:?}", row.case),
                };
                let log = std::fs::read_to_string(out.join(&row.case).join("log.txt")).unwrap();
                let moving: Vec<&str> = log
                    .lines()
                    .filter(|l| l.starts_with("step t = "))
                    .filter(|l| {
                        let dd: f64 = l
                            .rsplit("max|dd| = ")
                            .next()
                            .unwrap()
                            .split_whitespace()
                            .next()
                            .unwrap()
                            .parse()
                            .unwrap();
                        dd > 1e-3
                    })
                    .collect();
                SchemeCase {
                    case: row.case.clone(),
                    peaks: peaks.map(num),
                    length: num("fracture_length_mm"),
                    orientation: format!("{:?}", cell(row, "orientation")),
                    moving: moving.len(),
                    coupled: moving.iter().filter(|l| l.contains(", monolithic, ")).count(),
                }
            })
            .collect()
    })
}

/// Asserts that the monolithic run `found[1]` gives the staggered run's peaks to within
/// `peak_tol` MPa, fractures within one 1 mm element, the same orientations, and solves
/// most of the steps in which d moves by coupled Newton.
fn assert_schemes_agree(found: &[Vec<SchemeCase>; 2], peak_tol: f64) {
    let [stag, mono] = found;
    assert_eq!(stag.len(), mono.len());
    let (mut moving, mut coupled) = (0, 0);
    for (s, m) in stag.iter().zip(mono) {
        assert_eq!(s.case, m.case);
        assert_eq!(s.coupled, 0, "{s:?}");
        assert!(s.moving >= 5, "the crack grows over several steps: {s:?}");
        for (a, b) in m.peaks.iter().zip(&s.peaks) {
            assert!(
                (a - b).abs() <= peak_tol,
                "{}: peaks {:?} against {:?} MPa",
                s.case,
                m.peaks,
                s.peaks
            );
        }
        assert!(
            (m.length - s.length).abs() <= 1.0 + 1e-9,
            "{}: fracture {} against {} mm (1 mm elements)",
            s.case,
            m.length,
            s.length
        );
        assert_eq!(m.orientation, s.orientation, "{}", s.case);
        moving += m.moving;
        coupled += m.coupled;
    }
    assert!(
        stag.iter().any(|s| s.length > 0.0),
        "a fracture leaves the slot: {found:?}"
    );
    assert!(
        2 * coupled > moving,
        "{coupled} of {moving} steps in which d moved were solved by coupled Newton: {found:?}"
    );
}

/// Staggered passes in all of a case's log ("N staggered iterations in all").
fn staggered_passes(log: &Path) -> usize {
    let text = std::fs::read_to_string(log).unwrap();
    let head = text.split(" staggered iterations in all").next().unwrap();
    head.rsplit(' ').next().unwrap().parse().unwrap()
}

/// How many accepted steps of a case log were extrapolated.
fn extrapolated_steps(log: &Path) -> usize {
    std::fs::read_to_string(log)
        .unwrap()
        .matches(" extrapolated), ")
        .count()
}

/// The summary cell `key` of `row`.
fn cell<'a>(row: &'a summary::CaseRow, key: &str) -> Option<&'a summary::Cell> {
    row.metrics.iter().find(|(k, _)| k == key).map(|(_, c)| c)
}

/// Runs study text `study` under its ci profile in `dir/name/out`: that folder and the rows.
fn run_ci_variant(dir: &Path, name: &str, study: &str, jobs: usize) -> (PathBuf, Vec<summary::CaseRow>) {
    let sub = dir.join(name);
    std::fs::create_dir_all(&sub).unwrap();
    let study = run::load(&write_study(&sub, study), Some("ci")).unwrap();
    let out = sub.join("out");
    let rows = run::run(&study, &opts(&out, jobs)).unwrap();
    (out, rows)
}

/// `solver.extrapolation` with `monotone_history` (jumps of `MONOTONE_REACH` passes) on
/// `water_isotropic_gfc` σ0 = 3 MPa, ci mesh, with the paper profile's resolved steps
/// (`max_pressure_turn`), against the plain passes. Measured: failure 4.8988 against
/// 4.8906 MPa, the propagation peak 4.7297 against 4.7287 MPa, 6.5 mm at 1 000 s in both, 1 104
/// passes against 1 586. (On the ci profile's sampled steps the two runs part at
/// 138 s: converged, the 18.75 s step from there is a crack jump; plain, it reaches the
/// cap and is cut, and the failure comes 0.24 MPa higher at 155 s.)
#[test]
fn extrapolated_passes_under_a_monotone_history_follow_the_plain_ones_on_resolved_steps() {
    let full = bundled_study("water_isotropic_gfc.yaml");
    let text = full[..full.find("\nchecks:\n").unwrap() + 1]
        .replace("[\"3 MPa\", \"5 MPa\", \"7 MPa\"]", "[\"3 MPa\"]")
        .replace("    time.max_pressure_turn: null\n", "")
        .replace("    time.min_turn_step: null\n", "");
    let monotone = "  solver: { monotone_history: true }\n";
    assert!(text.contains(monotone) && text.contains("max_pressure_turn"));
    let variants = [
        ("plain", text.clone()),
        (
            "extrapolated",
            text.replace(monotone, "  solver: { monotone_history: true, extrapolation: true }\n"),
        ),
    ];
    let dir = tmp("extrapolation-monotone");
    let keys = ["p_fail_mpa", "p_prop_mpa", "fracture_length_mm_at_1000s"];
    let found = variants.map(|(name, study)| {
        let (out, rows) = run_ci_variant(&dir, name, &study, 1);
        assert_eq!(rows.len(), 1, "{name}");
        let row = &rows[0];
        assert_eq!(row.status, "ok", "{name}: {}", row.message);
        let values = keys.map(|key| match cell(row, key) {
            Some(summary::Cell::Num(v)) => *v,
            other => panic!("{name}: {key}: {other:?}"),
        });
        let log = out.join(&row.case).join("log.txt");
        (values, staggered_passes(&log), extrapolated_steps(&log))
    });
    let [(plain, plain_passes, none), (extra, passes, some)] = found;
    assert_eq!(none, 0);
    assert!(some > 0, "no step was extrapolated");
    assert!(
        5 * passes <= 4 * plain_passes,
        "{passes} passes extrapolated against {plain_passes} plain"
    );
    // #34's bound on peaks (0.02 MPa), and the length within an element (1 mm).
    for (i, bound) in [0.02, 0.02, 1.0].into_iter().enumerate() {
        assert!(
            (extra[i] - plain[i]).abs() <= bound,
            "{}: {} extrapolated against {} plain",
            keys[i],
            extra[i],
            plain[i]
        );
    }
}

/// `solver.extrapolation` (`solver::extrapolate`) on `water_zeta`'s (5,7) cases, ci
/// profile, against the plain staggered passes and the monolithic scheme. There the plain
/// passes crawl (ρ 0.9–0.98) into the 50-pass cap and the steps are cut; extrapolated,
/// the passes reach the fixed point, and the run follows the monolithic scheme's, an
/// independent solver of the same equations. Measured: 699 → 258 and 963 → 296 passes;
/// peaks and the end pressure within 3e-5 MPa of the monolithic run's (33 / 3 and 32 / 3
/// steps in both), where the plain run's differ by 0.014 and 0.031 MPa (42 / 6 and 49 / 7).
#[test]
fn extrapolated_passes_reach_the_monolithic_results_where_plain_passes_crawl() {
    let full = bundled_study("water_zeta.yaml");
    let text = full[..full.find("\nchecks:\n").unwrap() + 1].replace(
        "    - { label: \"3-5\", set: { initial.sigma_v: \"3 MPa\", initial.sigma_h: \"5 MPa\" } }\n",
        "",
    );
    let with = |solver: &str| text.replace("\n  outputs:\n", &format!("\n  solver: {solver}\n  outputs:\n"));
    let variants = [
        ("plain", text.clone()),
        ("extrapolated", with("{ extrapolation: true }")),
        ("monolithic", with("{ scheme: monolithic }")),
    ];
    assert!(variants.iter().skip(1).all(|(_, v)| *v != text));
    let dir = tmp("extrapolation");
    let keys = ["peak1_mpa", "peak2_mpa", "p_inj_mpa_end"];
    let found = variants.map(|(name, study)| {
        let (out, rows) = run_ci_variant(&dir, name, &study, 2);
        assert_eq!(rows.len(), 2, "{name}");
        rows.iter()
            .map(|row| {
                assert_eq!(row.status, "ok", "{name} {}: {}", row.case, row.message);
                // (5,7) at ζ = 0.1 has no second peak.
                let values = keys.map(|key| match cell(row, key) {
                    Some(summary::Cell::Num(v)) => Some(*v),
                    Some(summary::Cell::Empty) if key == "peak2_mpa" => None,
                    other => panic!("{name} {}: {key}: {other:?}", row.case),
                });
                let log = out.join(&row.case).join("log.txt");
                (
                    row.case.clone(),
                    values,
                    staggered_passes(&log),
                    extrapolated_steps(&log),
                )
            })
            .collect::<Vec<_>>()
    });
    let [plain, extra, mono] = &found;
    for ((p, e), m) in plain.iter().zip(extra).zip(mono) {
        assert_eq!((&p.0, &e.0), (&m.0, &m.0));
        assert_eq!(p.3, 0, "plain passes are never extrapolated: {p:?}");
        assert!(e.3 > 0, "{}: no step was extrapolated", e.0);
        assert!(
            4 * e.2 <= 3 * p.2,
            "{}: {} passes extrapolated against {} plain",
            e.0,
            e.2,
            p.2
        );
        assert!(e.1[0].is_some() && e.1[2].is_some(), "{e:?}");
        for ((a, b), key) in e.1.iter().zip(&m.1).zip(keys) {
            let agree = match (a, b) {
                (Some(a), Some(b)) => (a - b).abs() <= 1e-3,
                (a, b) => a == b,
            };
            assert!(agree, "{}: {key} {a:?} extrapolated against {b:?} monolithic", e.0);
        }
    }
}

fn bundled_study(name: &str) -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("studies").join(name)).unwrap()
}

/// The monolithic scheme through crack onset and growth (`water_isotropic_rfc`'s ci
/// profile, σ0 = 3, 5, 7 MPa to 1000 s): the staggered scheme's peaks and fractures to
/// within the solvers' tolerances, and most of the steps in which d moves solved by
/// coupled Newton. (Its first form, Newton on (u, p, d) at once, fell back to the
/// staggered scheme on all but one of σ0 = 5 MPa's: the water rows' linear model fails
/// where Z(d) switches at a tip. Judging convergence by the correction after its cut at
/// [0, 1] accepted σ0 = 3 MPa's healed crack, with peak1 6.32 MPa against 4.66.)
#[test]
fn the_monolithic_scheme_follows_a_growing_crack_with_the_staggered_results() {
    let text = bundled_study("water_isotropic_rfc.yaml");
    let mono = text.replace("\n  outputs:\n", "\n  solver: { scheme: monolithic }\n  outputs:\n");
    assert_ne!(mono, text);
    let found = run_both_schemes("mono-crack", &text, &mono, ["peak1_mpa", "peak2_mpa"]);
    assert_eq!(found[0].len(), 3);
    assert_schemes_agree(&found, 1e-4);
}

/// The monolithic scheme with `monotone_history` (`water_anisotropic_rfc`'s ci profile,
/// (3,5), (5,7) and (7,5) to 1000 s, at steps of at most 25 s): the history's floor
/// holds the forces of an attempt's earlier iterates, which differ between the schemes,
/// so the results agree to Deliver 4's 0.02 MPa of #34 rather than to the solvers'
/// tolerances. Measured: peaks within 4.4e-3 MPa (all five cases). At the study's 50 s
/// steps the (3,5) propagation peak lands on another step (4.670 against 4.695 MPa);
/// halving the step brings both schemes to 4.691–4.692 MPa.
#[test]
fn the_monolithic_scheme_with_a_monotone_history_follows_the_staggered_results() {
    // Three of the five cases, so without the study's checks (which name the others).
    let full = bundled_study("water_anisotropic_rfc.yaml");
    let text = full[..full.find("\nchecks:\n").unwrap() + 1]
        .replace(
            "    - { label: \"4-5\", set: { initial.sigma_v: \"4 MPa\", initial.sigma_h: \"5 MPa\" } }\n",
            "",
        )
        .replace(
            "    - { label: \"5-6\", set: { initial.sigma_v: \"5 MPa\", initial.sigma_h: \"6 MPa\" } }\n",
            "",
        )
        .replace(
            "    time.end: \"1000 s\"\n",
            "    time.end: \"1000 s\"\n    time.dt_max: \"25 s\"\n",
        );
    let mono = text.replace(
        "  solver: { monotone_history: true }\n",
        "  solver: { scheme: monolithic, monotone_history: true }\n",
    );
    assert_ne!(mono, text);
    let found = run_both_schemes("mono-monotone", &text, &mono, ["peak1_mpa", "peak2_mpa"]);
    assert_eq!(found[0].len(), 3, "{found:?}");
    assert_schemes_agree(&found, 0.02);
}
