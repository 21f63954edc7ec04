//! `sph run` writes snapshots and `sph render` draws them: the files, their names, and the errors
//! for bad options. (The pictures' content is checked in sph-io's tests.)

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const SCENE: &str = r#"
name = "render_scene"
end_time = 0.6e-6
[[material]]
name = "iron"
eos = { type = "mie_gruneisen", rho0 = 7890.0, c0 = 3630.0, s = 1.8, gamma0 = 1.81 }
strength = { type = "elastic_perfectly_plastic", shear_modulus = 80e9, yield_stress = 300e6 }
[[material]]
name = "water"
eos = { type = "mie_gruneisen", rho0 = 1000.0, c0 = 1480.0, s = 1.92, gamma0 = 0.1 }
[[body]]
name = "plate"
material = "iron"
shape = { type = "box", min = [-2e-3, -2e-3, -1e-3], max = [2e-3, 2e-3, 0.0] }
spacing = 0.5e-3
[[body]]
name = "drop"
material = "water"
shape = { type = "sphere", center = [0.3e-3, 0.1e-3, 1.3e-3], radius = 1.0e-3 }
spacing = 0.5e-3
velocity = [150.0, -80.0, -2000.0]
[output]
every = 0.2e-6
"#;

fn sph(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sph")).args(args).output().expect("sph runs")
}

fn tmp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sph-cli-render-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Run the scene into `dir/run` and return that directory.
fn run(dir: &Path) -> PathBuf {
    run_scene(dir, SCENE)
}

/// Run the scenario `text` into `dir/run` and return that directory.
fn run_scene(dir: &Path, text: &str) -> PathBuf {
    let file = dir.join("scene.toml");
    std::fs::write(&file, text).unwrap();
    let out = dir.join("run");
    let o = sph(&["run", file.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    out
}

/// Width and height from a PNG's IHDR chunk, after checking the signature.
fn png_size(path: &Path) -> (u32, u32) {
    let b = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!(&b[..8], b"\x89PNG\r\n\x1a\n", "{} is not a PNG", path.display());
    assert_eq!(&b[12..16], b"IHDR");
    let be = |k: usize| u32::from_be_bytes([b[k], b[k + 1], b[k + 2], b[k + 3]]);
    (be(16), be(20))
}

fn stdout_lines(o: &Output) -> Vec<String> {
    String::from_utf8_lossy(&o.stdout).lines().map(String::from).collect()
}

#[test]
fn run_writes_snapshots_and_render_draws_them() {
    let dir = tmp_dir("draw");
    let out = run(&dir);
    // t = 0, the first steps past 0.2 and 0.4 us, and the end.
    for k in 0..4 {
        assert!(out.join(format!("snap_{k:05}.h5")).exists(), "snapshot {k}");
    }
    assert!(!out.join("snap_00004.h5").exists());
    assert!(out.join("snapshots.xdmf").exists());

    // Default: the last snapshot in three views, by material, and the energy history.
    let o = sph(&["render", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let pictures = out.join("pictures");
    let want: Vec<PathBuf> =
        ["snap_00003_top_material.png", "snap_00003_side_material.png", "snap_00003_3d_material.png", "energy.png"]
            .iter()
            .map(|n| pictures.join(n))
            .collect();
    assert_eq!(stdout_lines(&o), want.iter().map(|p| p.display().to_string()).collect::<Vec<_>>());
    for p in &want {
        assert_eq!(png_size(p), (1200, 900), "{}", p.display());
    }

    // Every snapshot, one view, a field, a size, another directory.
    let other = dir.join("frames");
    let o = sph(&[
        "render",
        out.to_str().unwrap(),
        "--all",
        "--field",
        "von_mises_stress",
        "--view",
        "side",
        "--size",
        "640x400",
        "--out",
        other.to_str().unwrap(),
        "--no-energy",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(stdout_lines(&o).len(), 4);
    for k in 0..4 {
        assert_eq!(png_size(&other.join(format!("snap_{k:05}_side_von_mises_stress.png"))), (640, 400));
    }

    // --time picks the nearest snapshot; --snapshot by number.
    let o = sph(&[
        "render",
        out.to_str().unwrap(),
        "--time",
        "0.19e-6,0",
        "--view",
        "top",
        "--no-energy",
        "--out",
        other.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let lines = stdout_lines(&o);
    assert_eq!(lines.len(), 2, "{lines:?}");
    assert!(
        lines[0].ends_with("snap_00000_top_material.png") && lines[1].ends_with("snap_00001_top_material.png"),
        "{lines:?}"
    );
    let o = sph(&[
        "render",
        out.to_str().unwrap(),
        "--snapshot",
        "2",
        "--view",
        "3d",
        "--no-energy",
        "--out",
        other.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    assert!(stdout_lines(&o)[0].ends_with("snap_00002_3d_material.png"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_render_options_are_errors_with_exit_code_2() {
    let dir = tmp_dir("bad");
    let out = run(&dir);
    let run_dir = out.to_str().unwrap();
    for (args, says) in [
        (vec!["render", run_dir, "--field", "colour"], "available: material, body, speed"),
        (vec!["render", run_dir, "--view", "front"], "expected top, side or 3d"),
        (vec!["render", run_dir, "--snapshot", "9"], "no snap_00009.h5"),
        (vec!["render", run_dir, "--size", "10x10"], "--size"),
        (vec!["render", run_dir, "--field", "pressure", "--range", "5,1"], "--range"),
    ] {
        let o = sph(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(says), "{args:?}: {err}");
    }
    let missing = dir.join("missing");
    let o = sph(&["render", missing.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("no such run directory"));
    let empty = dir.join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    let o = sph(&["render", empty.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("no snapshots"));
    // Nothing was drawn by the failed calls.
    assert!(!out.join("pictures").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

/// A run with `[measures] fragments` writes `fragments.csv`, and `sph render` draws it as
/// `fragments.png`: a picture of the requested size with the markers of the distribution in it.
#[test]
fn render_draws_the_fragment_distribution_when_the_run_has_one() {
    let dir = tmp_dir("fragments");
    let out = run_scene(&dir, &format!("{SCENE}\n[measures]\nfragments = {{}}\n"));
    let csv = std::fs::read_to_string(out.join("fragments.csv")).expect("fragments.csv written");
    assert!(csv.starts_with("rank,mass_kg,particles,n_at_least,"), "{csv}");
    assert!(csv.lines().count() >= 2, "at least one fragment: {csv}");
    let o = sph(&["render", out.to_str().unwrap(), "--view", "top", "--size", "900x600"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let png = out.join("pictures").join("fragments.png");
    assert_eq!(stdout_lines(&o).last(), Some(&png.display().to_string()));
    assert_eq!(png_size(&png), (900, 600));
    // Non-trivial: decoded, the picture has dark text and axes and the series' blue markers.
    let decoder = png::Decoder::new(std::fs::File::open(&png).unwrap());
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    let pixels: Vec<&[u8]> = buf[..info.buffer_size()].chunks(3).collect();
    let dark = pixels.iter().filter(|p| p.iter().all(|&c| c < 80)).count();
    let blue = pixels.iter().filter(|p| p[0] < 60 && (100..140).contains(&p[1]) && p[2] > 160).count();
    assert!(dark > 1000, "{dark} dark pixels");
    assert!(blue > 50, "{blue} marker pixels");
    // Without fragments.csv there is no fragments picture.
    let plain = run(&tmp_dir("no-fragments"));
    let o = sph(&["render", plain.to_str().unwrap(), "--view", "top"]);
    assert!(o.status.success());
    assert!(!plain.join("pictures").join("fragments.png").exists());
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_dir_all(plain.parent().unwrap());
}
