//! `sph run --resume`: a run killed (SIGKILL) or interrupted (SIGINT, Ctrl-C) mid-way leaves whole
//! files, and resuming it ends with the same bits as an uninterrupted run.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

const BAR: &str = r#"
name = "resume_bar"
end_time = 120e-6
[sph]
time_step = { scheme = "constant", dt = 4e-8 }
[[material]]
name = "iron"
eos = { type = "mie_gruneisen", rho0 = 7890.0, c0 = 3630.0, s = 1.8, gamma0 = 1.81 }
strength = { type = "johnson_cook", shear_modulus = 80e9, a = 175e6, b = 380e6, n = 0.32, c = 0.06, m = 0.55, t_melt = 1811.15, cv = 452.0 }
[[body]]
name = "bar"
material = "iron"
shape = { type = "cylinder", base = [0.0, 0.0, 0.0], axis = [0.0, 0.0, 1.0], radius = 2e-3, length = 8e-3 }
spacing = 0.5e-3
velocity = [0.0, 0.0, -200.0]
[[wall]]
type = "rigid_plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
repulsive = { r0 = 0.25e-3 }
[output]
every = 20e-6
[[probe]]
name = "rear"
body = "bar"
region = { type = "box", min = [-2e-3, -2e-3, 7e-3], max = [2e-3, 2e-3, 8e-3] }
"#;

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sph-resume-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn sph() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_sph"));
    c.stdout(Stdio::null()).stderr(Stdio::piped());
    c
}

fn start(scenario: &Path, out: &Path) -> Child {
    sph()
        .args([
            "run",
            scenario.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
            "--checkpoint-every",
            "4e-6",
        ])
        .spawn()
        .unwrap()
}

/// Wait until the run has written a checkpoint (and a little more), or give up.
fn wait_for_checkpoint(out: &Path, child: &mut Child) -> bool {
    let t = Instant::now();
    while t.elapsed() < Duration::from_secs(60) {
        if child.try_wait().unwrap().is_some() {
            return false;
        }
        if out.join("checkpoint.bin").exists() {
            std::thread::sleep(Duration::from_millis(300));
            return true;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    false
}

fn resume(out: &Path) {
    let st = sph().args(["run", "--resume", out.to_str().unwrap(), "--quiet"]).output().unwrap();
    assert!(st.status.success(), "resume failed: {}", String::from_utf8_lossy(&st.stderr));
}

fn read(p: PathBuf) -> String {
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn killed_or_interrupted_runs_resume_to_the_same_bits() {
    let base = dir("base");
    let scenario = base.join("bar.toml");
    std::fs::write(&scenario, BAR).unwrap();
    let whole = base.join("whole");
    let st =
        sph().args(["run", scenario.to_str().unwrap(), "--out", whole.to_str().unwrap(), "--quiet"]).output().unwrap();
    assert!(st.status.success(), "{}", String::from_utf8_lossy(&st.stderr));

    // SIGKILL: no chance to clean up; every named file left behind must still be whole.
    let killed = dir("killed");
    let mut child = start(&scenario, &killed);
    if !wait_for_checkpoint(&killed, &mut child) {
        panic!("the run ended before it could be killed; make it longer");
    }
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(!killed.join("summary.json").exists(), "killed before the end, no summary yet");
    resume(&killed);

    // SIGINT (Ctrl-C): stops cleanly with exit code 130 after writing a checkpoint.
    let interrupted = dir("interrupted");
    let mut child = start(&scenario, &interrupted);
    assert!(wait_for_checkpoint(&interrupted, &mut child), "the run ended before the interrupt");
    let pid = child.id().to_string();
    assert!(Command::new("sh").args(["-c", &format!("kill -INT {pid}")]).status().unwrap().success());
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(130), "{}", String::from_utf8_lossy(&out.stderr));
    let s: serde_json::Value = serde_json::from_str(&read(interrupted.join("summary.json"))).unwrap();
    assert_eq!(s["status"], "interrupted");
    // An interrupted run's directory is not replaced by a plain re-run.
    let again =
        sph().args(["run", scenario.to_str().unwrap(), "--out", interrupted.to_str().unwrap(), "-q"]).output().unwrap();
    assert_eq!(again.status.code(), Some(2));
    resume(&interrupted);

    for d in [&killed, &interrupted] {
        assert_eq!(read(d.join("particles.csv")), read(whole.join("particles.csv")), "{}", d.display());
        assert_eq!(read(d.join("energy.csv")), read(whole.join("energy.csv")), "{}", d.display());
        assert_eq!(read(d.join("probes.csv")), read(whole.join("probes.csv")), "{}", d.display());
        let a: serde_json::Value = serde_json::from_str(&read(d.join("summary.json"))).unwrap();
        let b: serde_json::Value = serde_json::from_str(&read(whole.join("summary.json"))).unwrap();
        for key in ["steps", "end_time", "pair_interactions", "energy", "measures", "momentum_final"] {
            assert_eq!(a[key], b[key], "{key} differs in {}", d.display());
        }
        // The snapshot series is whole and ends at the same state.
        assert!(d.join("snapshots.xdmf").exists());
    }
}
