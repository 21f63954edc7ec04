//! The study file (`studies/*.toml`, documented in docs/accuracy-cost.md): groups of cases, each
//! case a scenario file or a base scenario with keys set or removed, optional sweeps, reference
//! values to compute errors against, comparison tables and plots.
//!
//! Parsing is strict (unknown keys are refused with a suggestion) and every error names the file,
//! the line and the key, like the scenario parser's.

use serde::Deserialize;
use sph_core::scenario::deserialize_located;
use sph_core::scenario::locate::{KeyPath, Locator};
use sph_core::ConfigError;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// A study file as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyFile {
    /// Name: the output directory `out/studies/<name>/`.
    pub name: String,
    /// Title of the report.
    pub title: Option<String>,
    /// A paragraph placed under the title.
    pub description: Option<String>,
    /// Measure columns of the table, in order (default: every measure any case reports).
    pub columns: Option<Vec<String>>,
    /// Groups of cases.
    #[serde(rename = "group", default)]
    pub groups: Vec<GroupFile>,
    /// Comparison tables (one case beside published values).
    #[serde(rename = "compare", default)]
    pub compares: Vec<CompareFile>,
    /// Plots.
    #[serde(rename = "plot", default)]
    pub plots: Vec<PlotFile>,
}

/// A group of cases sharing a base scenario and reference values.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GroupFile {
    /// Name (unique in the study).
    pub name: String,
    /// Base scenario, relative to the study file.
    pub base: Option<String>,
    /// Keys set in every case of the group (dotted paths, see [`crate::study::edit`]).
    #[serde(default)]
    pub set: BTreeMap<String, toml::Value>,
    /// Keys removed from every case of the group.
    #[serde(default)]
    pub unset: Vec<String>,
    /// Name of the case value (the x of a sweep), e.g. `spacing (mm)`.
    pub value_name: Option<String>,
    /// Explicit cases.
    #[serde(rename = "case", default)]
    pub cases: Vec<CaseFile>,
    /// A parameter sweep: one case per value.
    pub sweep: Option<SweepFile>,
    /// Values the measures are compared against (`error_<measure>` columns), e.g. the experiment.
    #[serde(default)]
    pub reference: BTreeMap<String, f64>,
    /// What the reference is (default `reference`).
    pub reference_name: Option<String>,
    /// Label of the case taken as converged (`vs_finest_<measure>` columns and observed orders).
    pub finest: Option<String>,
}

/// One case of a group.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseFile {
    /// Label (unique in the group).
    pub label: String,
    /// Scenario file of its own (relative to the study file), instead of the group's base.
    pub scenario: Option<String>,
    /// The case's value on the group's x axis (e.g. the spacing).
    pub value: Option<f64>,
    /// Keys set.
    #[serde(default)]
    pub set: BTreeMap<String, toml::Value>,
    /// Keys removed.
    #[serde(default)]
    pub unset: Vec<String>,
}

/// A sweep of one key over values.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepFile {
    /// Dotted key path.
    pub key: String,
    /// The values (numbers, strings or tables).
    pub values: Vec<toml::Value>,
    /// Case labels (default: the values written out).
    pub labels: Option<Vec<String>>,
}

/// A comparison table: one case beside published values.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CompareFile {
    /// Title.
    pub title: String,
    /// The case, `group/label`.
    pub case: String,
    /// Measures shown.
    pub columns: Vec<String>,
    /// Published rows.
    #[serde(rename = "row", default)]
    pub rows: Vec<CompareRow>,
}

/// A published row of a comparison.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CompareRow {
    /// Where the values come from.
    pub source: String,
    /// Measure values.
    pub values: BTreeMap<String, f64>,
}

/// A plot: y columns against an x column, one series per group and y column.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlotFile {
    /// PNG file name inside the study's output directory.
    pub file: String,
    /// Title.
    pub title: String,
    /// X column.
    pub x: String,
    /// Y columns.
    pub y: Vec<String>,
    /// Axis labels (default: the column names).
    pub x_label: Option<String>,
    /// Y axis label.
    pub y_label: Option<String>,
    /// Logarithmic axes.
    #[serde(default)]
    pub log_x: bool,
    /// Logarithmic y axis.
    #[serde(default)]
    pub log_y: bool,
    /// Only these groups (default all).
    pub groups: Option<Vec<String>>,
    /// Plot absolute values (for errors on a log axis).
    #[serde(default)]
    pub absolute: bool,
    /// Draw the groups' reference values of the y column as dashed lines.
    #[serde(default)]
    pub references: bool,
    /// Markers only, no lines (for categorical cases).
    #[serde(default)]
    pub markers_only: bool,
}

/// A case ready to run: where its scenario comes from and what changes.
#[derive(Clone, Debug)]
pub struct CaseSpec {
    /// Group name.
    pub group: String,
    /// Case label.
    pub label: String,
    /// x value.
    pub value: Option<f64>,
    /// Scenario file the text starts from.
    pub scenario: PathBuf,
    /// Keys set, in order: the group's, then the case's.
    pub set: Vec<(String, toml::Value)>,
    /// Keys removed.
    pub unset: Vec<String>,
    /// Key path of the case in the study file (for error lines).
    pub key: KeyPath,
}

/// A parsed study with its cases expanded.
pub struct Study {
    /// The file.
    pub path: PathBuf,
    /// The file's content.
    pub file: StudyFile,
    /// All cases in order.
    pub cases: Vec<CaseSpec>,
    /// Located errors for later checks.
    pub locator: Locator,
}

impl Study {
    /// A located error at `key` of the study file.
    pub fn err(&self, key: &KeyPath, message: impl Into<String>) -> ConfigError {
        located(&self.path, &self.locator, key, message)
    }
}

fn located(path: &Path, loc: &Locator, key: &KeyPath, message: impl Into<String>) -> ConfigError {
    ConfigError {
        file: path.display().to_string(),
        line: loc.line(key),
        key: if key.0.is_empty() { None } else { Some(key.to_string()) },
        message: message.into(),
    }
}

/// The directory name of a group or case: its name with every character other than ASCII
/// letters, digits and `-_.=+` replaced by `_`.
pub fn slug(s: &str) -> String {
    s.chars().map(|c| if c.is_ascii_alphanumeric() || "-_.=+".contains(c) { c } else { '_' }).collect()
}

/// A name or label: not empty, no control characters, a directory name that is not hidden.
fn valid_name(s: &str) -> bool {
    !s.trim().is_empty() && !s.chars().any(char::is_control) && !slug(s).starts_with('.')
}

/// Read and check a study file, expanding sweeps into cases.
pub fn load_study(path: &Path) -> Result<Study, ConfigError> {
    let text = std::fs::read_to_string(path).map_err(|e| ConfigError {
        file: path.display().to_string(),
        line: None,
        key: None,
        message: format!("cannot read the study: {e}"),
    })?;
    let file: StudyFile = deserialize_located(&text, &path.display().to_string())?;
    let loc = Locator::new(&text);
    let dir = path.parent().unwrap_or(Path::new("."));
    let err = |key: &KeyPath, m: String| located(path, &loc, key, m);
    let root = KeyPath::root();
    if !valid_name(&file.name) {
        return Err(err(
            &root.key("name"),
            "not empty, no control characters, not starting with `.` (it names the output directory)".into(),
        ));
    }
    if file.groups.is_empty() {
        return Err(err(&root, "a study needs at least one [[group]]".into()));
    }
    let mut cases = Vec::new();
    for (gi, g) in file.groups.iter().enumerate() {
        let gk = root.key("group").index(gi);
        if !valid_name(&g.name) {
            return Err(err(&gk.key("name"), "not empty, no control characters, not starting with `.`".into()));
        }
        if file.groups[..gi].iter().any(|o| slug(&o.name) == slug(&g.name)) {
            return Err(err(&gk.key("name"), format!("group `{}` is named twice", g.name)));
        }
        let base = g.base.as_ref().map(|b| dir.join(b));
        if let Some(b) = &base {
            if !b.is_file() {
                return Err(err(&gk.key("base"), format!("no scenario file {}", b.display())));
            }
        }
        let group_set: Vec<(String, toml::Value)> = g.set.iter().map(|(k, v)| (k.clone(), v.clone())).collect();
        let mut expanded: Vec<CaseSpec> = Vec::new();
        for (ci, c) in g.cases.iter().enumerate() {
            let ck = gk.key("case").index(ci);
            let scenario = match (&c.scenario, &base) {
                (Some(s), _) => {
                    let p = dir.join(s);
                    if !p.is_file() {
                        return Err(err(&ck.key("scenario"), format!("no scenario file {}", p.display())));
                    }
                    p
                }
                (None, Some(b)) => b.clone(),
                (None, None) => {
                    return Err(err(&ck, "a case needs `scenario`, or its group a `base`".into()));
                }
            };
            let mut set = group_set.clone();
            set.extend(c.set.iter().map(|(k, v)| (k.clone(), v.clone())));
            let mut unset = g.unset.clone();
            unset.extend(c.unset.iter().cloned());
            expanded.push(CaseSpec {
                group: g.name.clone(),
                label: c.label.clone(),
                value: c.value,
                scenario,
                set,
                unset,
                key: ck.key("label"),
            });
        }
        if let Some(sw) = &g.sweep {
            let sk = gk.key("sweep");
            let Some(b) = &base else {
                return Err(err(&sk, "a sweep needs the group's `base` scenario".into()));
            };
            if sw.values.is_empty() {
                return Err(err(&sk.key("values"), "a sweep needs at least one value".into()));
            }
            if let Some(l) = &sw.labels {
                if l.len() != sw.values.len() {
                    return Err(err(&sk.key("labels"), format!("{} labels for {} values", l.len(), sw.values.len())));
                }
            }
            for (k, v) in sw.values.iter().enumerate() {
                let label = match &sw.labels {
                    Some(l) => l[k].clone(),
                    None => match v {
                        toml::Value::String(s) => s.clone(),
                        other => other.to_string(),
                    },
                };
                let mut set = group_set.clone();
                set.push((sw.key.clone(), v.clone()));
                expanded.push(CaseSpec {
                    group: g.name.clone(),
                    label,
                    value: v.as_float().or_else(|| v.as_integer().map(|i| i as f64)),
                    scenario: b.clone(),
                    set,
                    unset: g.unset.clone(),
                    key: sk.key("values"),
                });
            }
        }
        if expanded.is_empty() {
            return Err(err(&gk, format!("group `{}` has no [[group.case]] and no sweep", g.name)));
        }
        for (k, c) in expanded.iter().enumerate() {
            if !valid_name(&c.label) {
                return Err(err(
                    &c.key,
                    format!("label `{}`: not empty, no control characters, not starting with `.`", c.label),
                ));
            }
            if expanded[..k].iter().any(|o| slug(&o.label) == slug(&c.label)) {
                return Err(err(
                    &c.key,
                    format!(
                        "label `{}` appears twice in group `{}` (as a directory name: {})",
                        c.label,
                        g.name,
                        slug(&c.label)
                    ),
                ));
            }
        }
        if let Some(f) = &g.finest {
            if !expanded.iter().any(|c| &c.label == f) {
                return Err(err(&gk.key("finest"), format!("group `{}` has no case labelled `{f}`", g.name)));
            }
        }
        cases.extend(expanded);
    }
    for (pi, c) in file.compares.iter().enumerate() {
        if !cases.iter().any(|k| format!("{}/{}", k.group, k.label) == c.case) {
            return Err(err(
                &root.key("compare").index(pi).key("case"),
                format!("no case `{}` (write it as group/label)", c.case),
            ));
        }
    }
    for (pi, p) in file.plots.iter().enumerate() {
        let pk = root.key("plot").index(pi);
        if !p.file.ends_with(".png") || p.file.contains('/') || p.file.contains('\\') {
            return Err(err(&pk.key("file"), "a plain file name ending in .png".into()));
        }
        if p.y.is_empty() {
            return Err(err(&pk.key("y"), "name at least one column".into()));
        }
        if let Some(gs) = &p.groups {
            for g in gs {
                if !file.groups.iter().any(|x| &x.name == g) {
                    return Err(err(&pk.key("groups"), format!("no group `{g}`")));
                }
            }
        }
    }
    Ok(Study { path: path.to_path_buf(), file, cases, locator: loc })
}
