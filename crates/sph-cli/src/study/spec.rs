//! The study file (`studies/*.toml`, documented in docs/accuracy-cost.md): groups of cases, each
//! case a scenario file or a base scenario with keys set or removed, optional sweeps, reference
//! values to compute errors against, comparison tables and plots.
//!
//! Parsing is strict (unknown keys are refused with a suggestion) and every error names the file,
//! the line and the key, like the scenario parser's.

mod file;

pub use file::*;

use sph_core::scenario::deserialize_located;
use sph_core::scenario::locate::{KeyPath, Locator};
use sph_core::ConfigError;
use std::path::{Path, PathBuf};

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
    let check = Checker { path, loc: &loc, dir: path.parent().unwrap_or(Path::new(".")) };
    let root = KeyPath::root();
    if !valid_name(&file.name) {
        return Err(check.err(
            &root.key("name"),
            "not empty, no control characters, not starting with `.` (it names the output directory)".into(),
        ));
    }
    if file.groups.is_empty() {
        return Err(check.err(&root, "a study needs at least one [[group]]".into()));
    }
    let mut cases = Vec::new();
    for (gi, g) in file.groups.iter().enumerate() {
        let gk = root.key("group").index(gi);
        if !valid_name(&g.name) {
            return Err(check.err(&gk.key("name"), "not empty, no control characters, not starting with `.`".into()));
        }
        if file.groups[..gi].iter().any(|o| slug(&o.name) == slug(&g.name)) {
            return Err(check.err(&gk.key("name"), format!("group `{}` is named twice", g.name)));
        }
        cases.extend(check.group(&gk, g)?);
    }
    check.compares(&file, &cases)?;
    check.plots(&file)?;
    Ok(Study { path: path.to_path_buf(), file, cases, locator: loc })
}

/// What the checks of a study file need: where it is, its text's locator, its directory.
struct Checker<'a> {
    path: &'a Path,
    loc: &'a Locator,
    dir: &'a Path,
}

impl Checker<'_> {
    /// An error at `key`, with its line.
    fn err(&self, key: &KeyPath, m: String) -> ConfigError {
        located(self.path, self.loc, key, m)
    }

    /// The cases of group `gk`: its listed cases, then its sweep, labels unique and valid.
    fn group(&self, gk: &KeyPath, g: &GroupFile) -> Result<Vec<CaseSpec>, ConfigError> {
        let base = g.base.as_ref().map(|b| self.dir.join(b));
        if let Some(b) = &base {
            if !b.is_file() {
                return Err(self.err(&gk.key("base"), format!("no scenario file {}", b.display())));
            }
        }
        let group_set: Vec<(String, toml::Value)> = g.set.iter().map(|(k, v)| (k.clone(), v.clone())).collect();
        let mut expanded = self.listed_cases(gk, g, base.as_ref(), &group_set)?;
        if let Some(sw) = &g.sweep {
            expanded.extend(self.sweep_cases(gk, g, sw, base.as_ref(), &group_set)?);
        }
        if expanded.is_empty() {
            return Err(self.err(gk, format!("group `{}` has no [[group.case]] and no sweep", g.name)));
        }
        self.labels(g, &expanded)?;
        if let Some(f) = &g.finest {
            if !expanded.iter().any(|c| &c.label == f) {
                return Err(self.err(&gk.key("finest"), format!("group `{}` has no case labelled `{f}`", g.name)));
            }
        }
        Ok(expanded)
    }

    /// The `[[group.case]]` tables of group `gk`, each with a scenario (its own or the base).
    fn listed_cases(
        &self,
        gk: &KeyPath,
        g: &GroupFile,
        base: Option<&PathBuf>,
        group_set: &[(String, toml::Value)],
    ) -> Result<Vec<CaseSpec>, ConfigError> {
        let mut expanded: Vec<CaseSpec> = Vec::new();
        for (ci, c) in g.cases.iter().enumerate() {
            let ck = gk.key("case").index(ci);
            let scenario = match (&c.scenario, base) {
                (Some(s), _) => {
                    let p = self.dir.join(s);
                    if !p.is_file() {
                        return Err(self.err(&ck.key("scenario"), format!("no scenario file {}", p.display())));
                    }
                    p
                }
                (None, Some(b)) => b.clone(),
                (None, None) => {
                    return Err(self.err(&ck, "a case needs `scenario`, or its group a `base`".into()));
                }
            };
            let mut set = group_set.to_vec();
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
        Ok(expanded)
    }

    /// The cases of the sweep `sw` of group `gk` over its base scenario, one per value.
    fn sweep_cases(
        &self,
        gk: &KeyPath,
        g: &GroupFile,
        sw: &SweepFile,
        base: Option<&PathBuf>,
        group_set: &[(String, toml::Value)],
    ) -> Result<Vec<CaseSpec>, ConfigError> {
        let mut expanded: Vec<CaseSpec> = Vec::new();
        let sk = gk.key("sweep");
        let Some(b) = base else {
            return Err(self.err(&sk, "a sweep needs the group's `base` scenario".into()));
        };
        if sw.values.is_empty() {
            return Err(self.err(&sk.key("values"), "a sweep needs at least one value".into()));
        }
        if let Some(l) = &sw.labels {
            if l.len() != sw.values.len() {
                return Err(self.err(&sk.key("labels"), format!("{} labels for {} values", l.len(), sw.values.len())));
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
            let mut set = group_set.to_vec();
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
        Ok(expanded)
    }

    /// Every label of a group valid and unique as a directory name.
    fn labels(&self, g: &GroupFile, expanded: &[CaseSpec]) -> Result<(), ConfigError> {
        for (k, c) in expanded.iter().enumerate() {
            if !valid_name(&c.label) {
                return Err(self.err(
                    &c.key,
                    format!("label `{}`: not empty, no control characters, not starting with `.`", c.label),
                ));
            }
            if expanded[..k].iter().any(|o| slug(&o.label) == slug(&c.label)) {
                return Err(self.err(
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
        Ok(())
    }

    /// Every `[[compare]]` names a case as group/label.
    fn compares(&self, file: &StudyFile, cases: &[CaseSpec]) -> Result<(), ConfigError> {
        let root = KeyPath::root();
        for (pi, c) in file.compares.iter().enumerate() {
            if !cases.iter().any(|k| format!("{}/{}", k.group, k.label) == c.case) {
                return Err(self.err(
                    &root.key("compare").index(pi).key("case"),
                    format!("no case `{}` (write it as group/label)", c.case),
                ));
            }
        }
        Ok(())
    }

    /// Every `[[plot]]` writes a plain .png file of at least one column, of known groups.
    fn plots(&self, file: &StudyFile) -> Result<(), ConfigError> {
        let root = KeyPath::root();
        for (pi, p) in file.plots.iter().enumerate() {
            let pk = root.key("plot").index(pi);
            if !p.file.ends_with(".png") || p.file.contains('/') || p.file.contains('\\') {
                return Err(self.err(&pk.key("file"), "a plain file name ending in .png".into()));
            }
            if p.y.is_empty() {
                return Err(self.err(&pk.key("y"), "name at least one column".into()));
            }
            if let Some(gs) = &p.groups {
                for g in gs {
                    if !file.groups.iter().any(|x| &x.name == g) {
                        return Err(self.err(&pk.key("groups"), format!("no group `{g}`")));
                    }
                }
            }
        }
        Ok(())
    }
}
