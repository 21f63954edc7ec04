//! Inputs found by the fuzz target (`fuzz/`, see docs/fuzzing.md) and hand-made tricky ones: each
//! file in `tests/fuzz_regressions/` goes through the fuzz target's own path (parse, plan, solver
//! setup for small scenes) and must give a scenario or a clear error, never a panic or a hang.
//!
//! A file may state what it expects on a first-line comment: `# expect: ok` (parses) or
//! `# expect: error KEY` (refused, naming KEY; `-` for an error without a key).

#[path = "../support/fuzz_path.rs"]
mod fuzz_path;

use fuzz_path::Outcome;
use std::path::{Path, PathBuf};
use std::time::Duration;

/// Longest time one input may take (the fuzzer's `-timeout` is 10 s; a loaded machine is slower).
const TIME_LIMIT: Duration = Duration::from_secs(30);

/// The corpus directory; `SPH_FUZZ_INPUTS=DIR` checks another one instead (say, the fuzzer's
/// `fuzz/artifacts/scenario`), printing each outcome.
fn inputs() -> Vec<PathBuf> {
    let dir = match std::env::var_os("SPH_FUZZ_INPUTS") {
        Some(d) => PathBuf::from(d),
        None => Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fuzz_regressions"),
    };
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.expect("directory entry").path())
        .filter(|p| p.is_file())
        .collect();
    files.sort();
    files
}

fn panic_text(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "(non-string panic payload)".into())
}

/// Check one input; `Err` says what went wrong.
fn check(path: &Path) -> Result<(), String> {
    let bytes = std::fs::read(path).map_err(|e| format!("cannot read: {e}"))?;
    // The fuzz target skips invalid UTF-8 (the CLI's read_to_string refuses it).
    let Ok(text) = String::from_utf8(bytes) else { return Ok(()) };
    // On a thread of its own, so that a hang (an infinite loop) fails the test instead of
    // stalling it; a panic is caught there and reported with the file name.
    let (tx, rx) = std::sync::mpsc::channel();
    let input = text.clone();
    std::thread::spawn(move || {
        let r = std::panic::catch_unwind(|| fuzz_path::exercise(&input));
        let _ = tx.send(r.map_err(|p| panic_text(p.as_ref())));
    });
    let outcome = match rx.recv_timeout(TIME_LIMIT) {
        Ok(Ok(o)) => o,
        Ok(Err(why)) => return Err(format!("panicked: {why}")),
        Err(_) => return Err(format!("no answer within {TIME_LIMIT:?} (a hang?)")),
    };
    if std::env::var_os("SPH_FUZZ_INPUTS").is_some() {
        let shown = match &outcome {
            Outcome::Refused(e) => e.to_string(),
            o => format!("{o:?}"),
        };
        println!("{}: {}", path.display(), shown.chars().take(200).collect::<String>());
    }
    let expect = text.lines().next().and_then(|l| l.strip_prefix("# expect:")).map(str::trim);
    match (expect, &outcome) {
        (None, _) | (Some("ok"), Outcome::Planned | Outcome::Built(_)) => Ok(()),
        (Some(want), Outcome::Refused(e)) if want.starts_with("error") => {
            let key = want.trim_start_matches("error").trim();
            match (key, e.key.as_deref()) {
                ("-", None) | ("", _) => Ok(()),
                (k, Some(got)) if got == k => Ok(()),
                _ => Err(format!("refused, but not naming `{key}`: {e}")),
            }
        }
        (Some(want), Outcome::Refused(e)) => Err(format!("expected {want}, refused: {e}")),
        (Some(want), o) => Err(format!("expected {want}, got {o:?}")),
    }
}

#[test]
fn every_regression_input_gives_a_scenario_or_a_clear_error() {
    let files = inputs();
    assert!(!files.is_empty(), "no inputs");
    if std::env::var_os("SPH_FUZZ_INPUTS").is_none() {
        assert!(files.len() >= 10, "the regression corpus is missing: {} files", files.len());
    }
    let failures: Vec<String> = files
        .iter()
        .filter_map(|f| check(f).err().map(|why| format!("{}: {why}", f.file_name().unwrap().to_string_lossy())))
        .collect();
    assert!(failures.is_empty(), "{} of {} inputs failed:\n{}", failures.len(), files.len(), failures.join("\n"));
}

#[test]
fn a_panic_is_caught_and_named() {
    // The harness must turn a panic into a failure naming the input, not abort the test binary.
    let r = std::panic::catch_unwind(|| -> Outcome { panic!("boom") });
    assert_eq!(panic_text(r.unwrap_err().as_ref()), "boom");
}

#[test]
fn the_seed_scenarios_still_parse_without_the_ceiling() {
    // The fuzz seeds include every shipped scenario; the limits added for the fuzzer's findings
    // (lattice cells, repulsive patches) must not refuse any of them.
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let mut n = 0;
    for dir in ["taylor", "impact", "verification"] {
        for e in std::fs::read_dir(root.join(dir)).expect("scenarios directory") {
            let p = e.expect("directory entry").path();
            if p.extension().is_some_and(|x| x == "toml") {
                sph_core::scenario::parse_scenario_file(&p).unwrap_or_else(|e| panic!("{e}"));
                n += 1;
            }
        }
    }
    assert!(n >= 14, "found only {n} scenarios");
}
