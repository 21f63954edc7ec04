//! `sph study FILE.toml`: run the cases a study names (a list of scenarios, or a base scenario with
//! keys changed, or a parameter sweep) and write, into `out/studies/<name>/`:
//! - `report.md`: a Markdown table per group (measures, errors against the reference and against
//!   the finest case, energy drift, steps, pair interactions, wall time, time per step), the
//!   observed orders of convergence, comparison tables, and the plots;
//! - `results.csv`: every column of every case, SI units, errors as fractions;
//! - one PNG per `[[plot]]`;
//! - one directory per case (`<group>/<label>/`, see [`spec::slug`]) with the case's `scenario.toml` as run and its
//!   `summary.json`, `energy.csv` and `particles.csv`.
//!
//! A case whose directory already holds the same `scenario.toml` and a `summary.json` is not run
//! again (its timings are those of the earlier run) unless `--force` is given; so a report can be
//! regenerated, or a study extended, without rerunning what has not changed. The file format is
//! documented in docs/accuracy-cost.md.

mod case;
mod edit;
mod spec;
mod table;

use crate::{EXIT_BAD_INPUT, EXIT_FAILED, EXIT_OK};
use anyhow::Context;
use clap::Args;
use serde_json::Value;
use spec::{load_study, slug, CaseSpec, Study};
use sph_core::output;
use sph_core::scenario::{parse_scenario, Scenario};
use sph_core::solver::Solver;
use sph_io::render::{render_xy, XyChart, XySeries};
use std::path::{Path, PathBuf};
use std::time::Instant;
use table::{label, CaseResult, Table};

/// Options of `sph study`.
#[derive(Args, Debug)]
pub struct StudyArgs {
    /// Study file (see studies/).
    pub file: PathBuf,
    /// Output directory (default out/studies/<name>/).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Run every case again, even those whose results are already in the output directory.
    #[arg(long)]
    pub force: bool,
    /// Only check the study and every case's scenario, and list the cases; run nothing.
    #[arg(long)]
    pub check: bool,
    /// Only the cases of this group (repeatable).
    #[arg(long = "group", value_name = "NAME")]
    pub groups: Vec<String>,
    /// Worker threads (default: RAYON_NUM_THREADS or all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Less output on stderr.
    #[arg(long, short)]
    pub quiet: bool,
}

/// A case's scenario text after its changes, and the scenario the parser makes of it.
fn case_text(study: &Study, c: &CaseSpec) -> Result<(String, Scenario), sph_core::ConfigError> {
    let base = std::fs::read_to_string(&c.scenario)
        .map_err(|e| study.err(&c.key, format!("{}: {e}", c.scenario.display())))?;
    let text = edit::apply(&base, &c.set, &c.unset)
        .map_err(|m| study.err(&c.key, format!("case `{}/{}` on {}: {m}", c.group, c.label, c.scenario.display())))?;
    let header = format!(
        "# Case `{}/{}` of the study {}: {} with{}{}.\n",
        c.group,
        c.label,
        study.path.display(),
        c.scenario.display(),
        if c.set.is_empty() { " nothing set".to_string() } else { format!(" {} set", keys(&c.set)) },
        if c.unset.is_empty() { String::new() } else { format!(", {} removed", c.unset.join(", ")) },
    );
    let text = header + &text;
    let sc = parse_scenario(&text, &format!("{} (case {}/{})", study.path.display(), c.group, c.label))?;
    Ok((text, sc))
}

fn keys(set: &[(String, toml::Value)]) -> String {
    set.iter().map(|(k, v)| format!("{k} = {v}")).collect::<Vec<_>>().join(", ")
}

/// Entry point of `sph study`.
pub fn study(args: StudyArgs) -> u8 {
    let study = match load_study(&args.file) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            return EXIT_BAD_INPUT;
        }
    };
    for g in &args.groups {
        if !study.file.groups.iter().any(|x| &x.name == g) {
            eprintln!("error: {}: no group `{g}`", args.file.display());
            return EXIT_BAD_INPUT;
        }
    }
    let mut texts = Vec::new();
    for c in &study.cases {
        match case_text(&study, c) {
            Ok(t) => texts.push(t),
            Err(e) => {
                eprintln!("error: {e}");
                return EXIT_BAD_INPUT;
            }
        }
    }
    if args.check {
        for (c, (_, sc)) in study.cases.iter().zip(&texts) {
            let n = crate::lattice_particles(sc);
            println!("{}/{}: {} particles, to t = {:e} s", c.group, c.label, n, sc.end_time);
        }
        println!("{}: ok ({} cases)", args.file.display(), study.cases.len());
        return EXIT_OK;
    }
    if let Err(code) = crate::start_threads(args.threads) {
        return code;
    }
    let out = args.out.clone().unwrap_or_else(|| PathBuf::from("out/studies").join(&study.file.name));
    match execute(&study, &texts, &out, &args) {
        Ok(failed) => {
            if failed > 0 {
                eprintln!("warning: {failed} case(s) stopped unstable; the report gives their errors");
            }
            EXIT_OK
        }
        Err(e) => {
            eprintln!("error: {e:#}");
            EXIT_FAILED
        }
    }
}

/// Run (or reuse) every selected case and write the report; returns the number of failed cases.
fn execute(study: &Study, texts: &[(String, Scenario)], out: &Path, args: &StudyArgs) -> anyhow::Result<usize> {
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let threads = rayon::current_num_threads();
    let machine = machine();
    let selected: Vec<usize> = (0..study.cases.len())
        .filter(|&k| args.groups.is_empty() || args.groups.contains(&study.cases[k].group))
        .collect();
    let mut results = Vec::new();
    for (n, &k) in selected.iter().enumerate() {
        let c = &study.cases[k];
        let dir = out.join(slug(&c.group)).join(slug(&c.label));
        let tag = format!("[{}/{}] {}/{}", n + 1, selected.len(), c.group, c.label);
        let (text, sc) = &texts[k];
        let summary = match (args.force, cached(&dir, text)) {
            (false, Some(s)) => {
                if !args.quiet {
                    eprintln!("{tag}: results of an earlier run reused ({})", dir.display());
                }
                s
            }
            _ => run_case(&dir, text, sc.clone(), &tag, threads, args.quiet)?,
        };
        results.push(CaseResult { group: c.group.clone(), label: c.label.clone(), value: c.value, summary });
    }
    // Cases of groups not selected are reported from earlier runs when their results exist.
    let mut all = Vec::new();
    for (k, c) in study.cases.iter().enumerate() {
        if let Some(r) = results.iter().find(|r| r.group == c.group && r.label == c.label) {
            all.push(r.clone());
        } else if let Some(s) = cached(&out.join(slug(&c.group)).join(slug(&c.label)), &texts[k].0) {
            all.push(CaseResult { group: c.group.clone(), label: c.label.clone(), value: c.value, summary: s });
        }
    }
    let failed = all.iter().filter(|r| r.status() != "completed").count();
    let table = Table::new(study, all);
    let mut report = format!("# {}\n\n", study.file.title.as_deref().unwrap_or(&study.file.name));
    if let Some(d) = &study.file.description {
        report.push_str(&format!("{}\n\n", d.trim()));
    }
    report.push_str(&format!(
        "Generated by `sph study {}` ({} threads; {}; {}). SI units; lengths of the impact measures in \
         mm. Every number below is a measurement of that run. Wall times depend on the machine's load; \
         pair interactions do not.\n\n",
        study.path.display(),
        threads,
        machine,
        load_range(&table.results)
    ));
    report.push_str(&table.markdown());
    for p in &study.file.plots {
        let path = out.join(&p.file);
        draw(&table, p, &path).with_context(|| format!("drawing {}", path.display()))?;
        report.push_str(&format!("![{}]({})\n\n", p.title, p.file));
    }
    output::write_atomic(&out.join("report.md"), report.as_bytes())?;
    output::write_atomic(&out.join("results.csv"), table.csv().as_bytes())?;
    if !args.quiet {
        eprintln!(
            "study {}: {} cases; report in {}",
            study.file.name,
            table.results.len(),
            out.join("report.md").display()
        );
    }
    Ok(failed)
}

/// The summary of an earlier run of exactly this scenario text, if any.
fn cached(dir: &Path, text: &str) -> Option<Value> {
    let old = std::fs::read_to_string(dir.join("scenario.toml")).ok()?;
    if old != text {
        return None;
    }
    let s: Value = serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).ok()?).ok()?;
    matches!(s["status"].as_str(), Some("completed" | "failed")).then_some(s)
}

/// Run one case in this process and write its results into `dir`.
fn run_case(dir: &Path, text: &str, sc: Scenario, tag: &str, threads: usize, quiet: bool) -> anyhow::Result<Value> {
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    // A stale summary must not pass for this scenario's if the run is killed.
    let _ = std::fs::remove_file(dir.join("summary.json"));
    output::write_atomic(&dir.join("scenario.toml"), text.as_bytes())?;
    let mut solver = Solver::new(sc);
    if !quiet {
        eprintln!("{tag}: {} particles to t = {:e} s", solver.n_particles(), solver.scenario.end_time);
    }
    let load_start = load_average();
    let started = Instant::now();
    let mut last = Instant::now();
    let end = solver.scenario.end_time;
    let result = solver.run(|s| {
        if !quiet && last.elapsed().as_secs_f64() > 15.0 {
            last = Instant::now();
            eprintln!("{tag}: t = {:.3e} s ({:.0} %), step {}", s.clock.time, 100.0 * s.clock.time / end, s.clock.step);
        }
        true
    });
    let wall = started.elapsed().as_secs_f64();
    let (status, err) = match &result {
        Ok(()) => ("completed", None),
        Err(e) => ("failed", Some(e.to_string())),
    };
    let mut summary = output::summary(&solver, wall, threads, status, err.as_deref());
    summary["load_average"] = serde_json::json!({ "start": load_start, "end": load_average() });
    output::write_run(dir, &solver, &summary)?;
    if !quiet {
        let m = serde_json::to_string(&summary["measures"]).unwrap_or_default();
        match &err {
            None => eprintln!(
                "{tag}: {} steps in {wall:.1} s, energy drift {:+.2e}, {m}",
                solver.clock.step,
                solver.energy_drift()
            ),
            Some(e) => eprintln!("{tag}: {e}"),
        }
    }
    Ok(summary)
}

/// Draw one `[[plot]]`: a series per group and y column, over completed cases.
fn draw(t: &Table, p: &spec::PlotFile, path: &Path) -> anyhow::Result<()> {
    let groups: Vec<&spec::GroupFile> =
        t.file.groups.iter().filter(|g| p.groups.as_ref().is_none_or(|gs| gs.contains(&g.name))).collect();
    let mut series = Vec::new();
    let mut references = Vec::new();
    for g in &groups {
        for y in &p.y {
            let points = t
                .results
                .iter()
                .filter(|r| r.group == g.name && r.status() == "completed")
                .filter_map(|r| {
                    let yv = t.value(r, y)?;
                    Some((t.value(r, &p.x)?, if p.absolute { yv.abs() } else { yv }))
                })
                .collect();
            let name = match (groups.len(), p.y.len()) {
                (1, _) => label(y),
                (_, 1) => g.name.clone(),
                _ => format!("{}: {}", g.name, label(y)),
            };
            series.push(XySeries { name, points, markers_only: p.markers_only });
            if p.references {
                if let Some(v) = g.reference.get(y) {
                    let what = g.reference_name.as_deref().unwrap_or("reference");
                    let name = if groups.len() == 1 {
                        format!("{what}, {}", label(y))
                    } else {
                        format!("{}: {what}, {}", g.name, label(y))
                    };
                    references.push((name, *v));
                }
            }
        }
    }
    let chart = XyChart {
        title: p.title.clone(),
        x_label: p.x_label.clone().unwrap_or_else(|| label(&p.x)),
        y_label: p.y_label.clone().unwrap_or_else(|| p.y.iter().map(|y| label(y)).collect::<Vec<_>>().join(", ")),
        log_x: p.log_x,
        log_y: p.log_y,
        series,
        references,
    };
    render_xy(&chart, path, (1100, 650))?;
    Ok(())
}

/// The processor model, core count and load, for the report.
fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .map(|l| l.split(':').nth(1).unwrap_or("").trim().to_string())
        })
        .unwrap_or_else(|| "unknown processor".into());
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    format!("{cpu}, {cores} cores")
}

/// The one-minute load average, if the system tells it.
fn load_average() -> Option<f64> {
    std::fs::read_to_string("/proc/loadavg").ok()?.split_whitespace().next()?.parse().ok()
}

/// The range of load averages the cases ran at, for the report.
fn load_range(results: &[CaseResult]) -> String {
    let loads: Vec<f64> = results
        .iter()
        .flat_map(|r| [&r.summary["load_average"]["start"], &r.summary["load_average"]["end"]])
        .filter_map(|v| v.as_f64())
        .collect();
    if loads.is_empty() {
        return "load not recorded".into();
    }
    let (lo, hi) = loads.iter().fold((f64::INFINITY, 0.0f64), |(a, b), &x| (a.min(x), b.max(x)));
    format!("one-minute load average {lo:.1}-{hi:.1} while the cases ran")
}
