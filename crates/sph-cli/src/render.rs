//! `sph render RUN_DIR`: PNG pictures of a run's snapshots (top, side and 3D views, coloured by
//! material or by a field), of its energy history and, when the run has `fragments.csv`, of its
//! fragment mass distribution, written into `RUN_DIR/pictures/` unless `--out` says otherwise.

use crate::{EXIT_BAD_INPUT, EXIT_FAILED, EXIT_OK};
use clap::Args;
use sph_io::render::{self, Bounds, Colouring, Picture, View};
use sph_io::{list_snapshots, read_header, read_snapshot, Snapshot};
use std::path::{Path, PathBuf};

/// Options of `sph render`.
#[derive(Args, Debug)]
pub struct RenderArgs {
    /// Run directory (the output directory of `sph run`, holding snap_*.h5 and energy.csv).
    pub run_dir: PathBuf,
    /// Simulated times to draw, in seconds, comma-separated (the nearest snapshot to each).
    /// Default: the last snapshot.
    #[arg(long, value_delimiter = ',', value_name = "SECONDS")]
    pub time: Vec<f64>,
    /// Snapshot numbers to draw, comma-separated (snap_00003.h5 is 3).
    #[arg(long, value_delimiter = ',', value_name = "N")]
    pub snapshot: Vec<usize>,
    /// Draw every snapshot.
    #[arg(long, conflicts_with_all = ["time", "snapshot"])]
    pub all: bool,
    /// Colouring: material, body, speed, velocity_x|y|z, density, pressure, internal_energy,
    /// smoothing_length, sound_speed, von_mises_stress, plastic_strain, temperature,
    /// deviatoric_stress_xx|yy|zz|xy|xz|yz (those the run has).
    #[arg(long, default_value = "material")]
    pub field: String,
    /// Views, comma-separated: top (x-y), side (x-z), 3d.
    #[arg(long, value_delimiter = ',', default_value = "top,side,3d")]
    pub view: Vec<String>,
    /// Output directory (default RUN_DIR/pictures).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Picture size in pixels, WIDTHxHEIGHT.
    #[arg(long, default_value = "1200x900")]
    pub size: String,
    /// Colour range of the field in SI units, MIN,MAX (default: the range over the snapshots drawn).
    #[arg(long, value_delimiter = ',', num_args = 2, value_name = "MIN,MAX", allow_negative_numbers = true)]
    pub range: Vec<f64>,
    /// Do not draw the energy history.
    #[arg(long)]
    pub no_energy: bool,
}

/// Why `sph render` could not draw: the message (printed after `error: `) and the exit code,
/// [`EXIT_BAD_INPUT`] for bad options or an unreadable run, [`EXIT_FAILED`] for a picture that
/// could not be written.
#[derive(Debug, Clone)]
pub struct RenderError {
    /// The exit code of `sph render` for this error.
    pub code: u8,
    /// What went wrong.
    pub message: String,
}

impl std::fmt::Display for RenderError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for RenderError {}

fn bad(msg: impl std::fmt::Display) -> RenderError {
    RenderError { code: EXIT_BAD_INPUT, message: msg.to_string() }
}

fn failed(msg: impl std::fmt::Display) -> RenderError {
    RenderError { code: EXIT_FAILED, message: msg.to_string() }
}

fn parse_size(s: &str) -> Option<(u32, u32)> {
    let (w, h) = s.split_once(['x', 'X'])?;
    let (w, h) = (w.trim().parse().ok()?, h.trim().parse().ok()?);
    (200..=8000).contains(&w).then_some(())?;
    (150..=8000).contains(&h).then_some((w, h))
}

/// Run `sph render`: the pictures, each path printed on stdout as it is written.
pub fn render(args: RenderArgs) -> u8 {
    match render_pictures(&args, &mut |p| println!("{}", p.display())) {
        Ok(()) => EXIT_OK,
        Err(e) => {
            eprintln!("error: {e}");
            e.code
        }
    }
}

/// Draw the pictures `args` ask for (those of `sph render`), calling `written` with each path as
/// it is written; the first error stops the drawing.
pub fn render_pictures(args: &RenderArgs, written: &mut dyn FnMut(&Path)) -> Result<(), RenderError> {
    let dir = &args.run_dir;
    if !dir.is_dir() {
        return Err(bad(format!("{}: no such run directory", dir.display())));
    }
    let Some(size) = parse_size(&args.size) else {
        return Err(bad(format!(
            "--size `{}`: expected WIDTHxHEIGHT, e.g. 1200x900 (200x150 to 8000x8000)",
            args.size
        )));
    };
    let views = parse_views(&args.view)?;
    let range = match args.range.as_slice() {
        [] => None,
        [lo, hi] if lo.is_finite() && hi.is_finite() && lo < hi => Some((*lo, *hi)),
        _ => return Err(bad("--range: expected MIN,MAX with MIN < MAX")),
    };
    let files = list_snapshots(dir).map_err(failed)?;
    let out = args.out.clone().unwrap_or_else(|| dir.join("pictures"));
    let selected = select(args, &files)?;
    let snaps: Vec<Snapshot> = selected.iter().map(|f| read_snapshot(f)).collect::<Result<_, _>>().map_err(failed)?;
    let colouring = Colouring::parse(&args.field);
    // One scale and one colour range for all pictures of a series, so frames compare.
    let refs: Vec<&Snapshot> = snaps.iter().collect();
    let bounds = (!refs.is_empty()).then(|| Bounds::of(&refs));
    let shared_range = shared_range(&colouring, range, &snaps)?;
    if let Err(e) = std::fs::create_dir_all(&out) {
        return Err(failed(format!("{}: {e}", out.display())));
    }
    for s in &snaps {
        // The snapshot's name: `snap_00003` for its file, or for its pieces (`snap_00003_r0000`).
        let stem = s.path.file_stem().and_then(|n| n.to_str()).unwrap_or("snap");
        let stem = stem.split_once("_r").map_or(stem, |(name, _)| name).to_string();
        for &view in &views {
            let pic = Picture { view, colouring: colouring.clone(), size, range: shared_range, bounds };
            let path = out.join(format!("{stem}_{}_{}.png", view.name(), colouring.name()));
            if let Err(e) = render::render_snapshot(s, &pic, &path) {
                return Err(match e {
                    sph_io::Error::Format { .. } => bad(e),
                    _ => failed(e),
                });
            }
            written(&path);
        }
    }
    let name = snaps
        .first()
        .map(|s| s.scenario_name.clone())
        .unwrap_or_else(|| dir.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default());
    let csv = dir.join("energy.csv");
    if !args.no_energy && csv.exists() {
        let rows = render::read_energy_csv(&csv).map_err(failed)?;
        let path = out.join("energy.png");
        render::render_energy(&rows, &format!("{name}: energy history"), &path, size).map_err(failed)?;
        written(&path);
    }
    let csv = dir.join("fragments.csv");
    if csv.exists() {
        let path = out.join("fragments.png");
        render_fragments(&csv, &path, &name, size).map_err(failed)?;
        written(&path);
    }
    Ok(())
}

/// The `--view` list, each view once.
fn parse_views(names: &[String]) -> Result<Vec<View>, RenderError> {
    let mut views = Vec::new();
    for v in names {
        match View::parse(v) {
            Some(view) if !views.contains(&view) => views.push(view),
            Some(_) => {}
            None => return Err(bad(format!("--view `{v}`: expected top, side or 3d"))),
        }
    }
    Ok(views)
}

/// The snapshots to draw: all, the last, or those of `--snapshot` and the nearest to each
/// `--time`, in order; none when only the energy history can be drawn.
fn select<'a>(args: &RenderArgs, files: &'a [PathBuf]) -> Result<Vec<&'a Path>, RenderError> {
    let dir = &args.run_dir;
    let mut selected: Vec<&Path> = Vec::new();
    if files.is_empty() {
        if args.no_energy || !dir.join("energy.csv").exists() {
            return Err(bad(format!(
                "{}: no snapshots (snap_*.h5) to draw; `sph run` writes them (set [output] every for a series)",
                dir.display()
            )));
        }
    } else if args.all {
        selected = files.iter().map(PathBuf::as_path).collect();
    } else if args.time.is_empty() && args.snapshot.is_empty() {
        selected.push(files.last().expect("non-empty"));
    } else {
        for &k in &args.snapshot {
            let name = sph_io::snapshot::snapshot_name(k);
            match files.iter().find(|f| f.file_name().and_then(|n| n.to_str()) == Some(name.as_str())) {
                Some(f) => selected.push(f),
                None => {
                    return Err(bad(format!(
                        "--snapshot {k}: no {name} in {} ({} snapshots)",
                        dir.display(),
                        files.len()
                    )))
                }
            }
        }
        if !args.time.is_empty() {
            let mut times = Vec::new();
            for f in files {
                match read_header(f) {
                    Ok(h) => times.push(h.time),
                    Err(e) => return Err(failed(e)),
                }
            }
            for &t in &args.time {
                if !t.is_finite() {
                    return Err(bad(format!("--time {t}: not a time")));
                }
                let k = (0..times.len())
                    .min_by(|&a, &b| (times[a] - t).abs().total_cmp(&(times[b] - t).abs()))
                    .expect("non-empty");
                selected.push(&files[k]);
            }
        }
        selected.sort();
        selected.dedup();
    }
    Ok(selected)
}

/// The colour range shared by every picture of a field: `--range`, or the range over all the
/// snapshots drawn.
fn shared_range(
    colouring: &Colouring,
    range: Option<(f64, f64)>,
    snaps: &[Snapshot],
) -> Result<Option<(f64, f64)>, RenderError> {
    let mut shared = range;
    if let (Colouring::Field(name), None) = (colouring, range) {
        let mut all = Vec::new();
        for s in snaps {
            match render::field_values(s, name) {
                Ok((v, _)) => all.extend(v),
                Err(e) => return Err(bad(e)),
            }
        }
        if !snaps.is_empty() {
            shared = Some(render::value_range(&all));
        }
    }
    Ok(shared)
}

/// Draw `fragments.csv` (the run's fragments, `[measures] fragments`) as the cumulative mass
/// distribution `N(>=m)` against `m`, log-log, to `path`.
fn render_fragments(csv: &Path, path: &Path, name: &str, size: (u32, u32)) -> sph_io::Result<()> {
    let rows = render::read_fragments_csv(csv)?;
    render::render_fragments(&rows, &format!("{name}: fragment mass distribution"), path, size)
}

#[cfg(test)]
mod tests {
    use super::parse_size;

    #[test]
    fn sizes_parse() {
        assert_eq!(parse_size("1200x900"), Some((1200, 900)));
        assert_eq!(parse_size("640X480"), Some((640, 480)));
        assert_eq!(parse_size("100x900"), None);
        assert_eq!(parse_size("1200"), None);
        assert_eq!(parse_size("axb"), None);
    }
}
