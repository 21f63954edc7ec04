//! The study's results as columns: each case's run summary (cost, conservation, measures), the
//! error of each measure against the group's reference value and against the group's finest case,
//! the observed order of convergence, and their Markdown and CSV forms.

pub use super::case::{label, CaseResult};
use super::spec::{Study, StudyFile};

/// Every result of a study, with the columns derived from the group settings.
pub struct Table<'a> {
    /// The study file.
    pub file: &'a StudyFile,
    /// Results in case order.
    pub results: Vec<CaseResult>,
    /// Measure columns.
    pub measures: Vec<String>,
}

/// Base columns of every table.
pub const BASE_COLUMNS: [&str; 7] = [
    "particles",
    "steps",
    "pair_interactions",
    "wall_seconds",
    "seconds_per_step",
    "neighbour_fraction",
    "energy_drift",
];

/// The observed order of convergence of one measure in one group.
#[derive(Clone, Debug, PartialEq)]
pub struct Order {
    /// Group.
    pub group: String,
    /// Measure.
    pub measure: String,
    /// `(coarse label, fine label, p)`: `p = ln(d_c / d_f) / ln(value_c / value_f)` with `d` the
    /// distance to the finest case.
    pub pairs: Vec<(String, String, f64)>,
    /// Richardson's estimate from the three finest levels,
    /// `p = ln(|f1 - f2| / |f2 - f3|) / ln(r)` with `r = sqrt(value_1 / value_3)`.
    pub richardson: Option<f64>,
}

impl<'a> Table<'a> {
    /// Collect the results and choose the measure columns.
    pub fn new(study: &'a Study, results: Vec<CaseResult>) -> Table<'a> {
        let measures = match &study.file.columns {
            Some(c) => c.clone(),
            None => {
                let mut m: Vec<String> = Vec::new();
                for r in &results {
                    if let Some(o) = r.summary["measures"].as_object() {
                        for (k, v) in o {
                            // Numbers and pairs of numbers; not lists of points (`outline_m`).
                            let numeric = v.is_number()
                                || v.as_array().is_some_and(|a| a.first().is_some_and(serde_json::Value::is_number));
                            if numeric && !m.contains(k) {
                                m.push(k.clone());
                            }
                        }
                    }
                }
                m
            }
        };
        Table { file: &study.file, results, measures }
    }

    fn group(&self, name: &str) -> Option<&super::spec::GroupFile> {
        self.file.groups.iter().find(|g| g.name == name)
    }

    fn finest_of(&self, group: &str) -> Option<&CaseResult> {
        let f = self.group(group)?.finest.as_ref()?;
        self.results.iter().find(|r| r.group == group && &r.label == f)
    }

    /// Any column of case `r`: base, measure, `error_<m>` (relative to the group's reference) or
    /// `vs_finest_<m>` (relative to the group's finest case).
    pub fn value(&self, r: &CaseResult, col: &str) -> Option<f64> {
        if let Some(m) = col.strip_prefix("error_") {
            let reference = *self.group(&r.group)?.reference.get(m)?;
            return Some((r.column(m)? - reference) / reference);
        }
        if let Some(m) = col.strip_prefix("vs_finest_") {
            let fine = self.finest_of(&r.group)?.column(m)?;
            return Some((r.column(m)? - fine) / fine);
        }
        r.column(col)
    }

    /// The columns shown for a group: base, measures, then errors where a reference or finest exists.
    pub fn columns(&self, group: &str) -> Vec<String> {
        let mut cols: Vec<String> = Vec::new();
        if self.results.iter().any(|r| r.group == group && r.value.is_some()) {
            cols.push("value".into());
        }
        cols.extend(BASE_COLUMNS.iter().map(|s| s.to_string()));
        cols.extend(self.measures.iter().cloned());
        if let Some(g) = self.group(group) {
            cols.extend(self.measures.iter().filter(|m| g.reference.contains_key(*m)).map(|m| format!("error_{m}")));
            if g.finest.is_some() {
                cols.extend(self.measures.iter().map(|m| format!("vs_finest_{m}")));
            }
        }
        cols
    }

    /// Observed orders for every group with a finest case and case values.
    pub fn orders(&self) -> Vec<Order> {
        let mut out = Vec::new();
        for g in &self.file.groups {
            let Some(fine) = self.finest_of(&g.name) else { continue };
            let Some(vf) = fine.value else { continue };
            let mut levels: Vec<&CaseResult> = self
                .results
                .iter()
                .filter(|r| r.group == g.name && r.status() == "completed" && r.value.is_some_and(|v| v > vf))
                .collect();
            levels.sort_by(|a, b| b.value.partial_cmp(&a.value).unwrap_or(std::cmp::Ordering::Equal));
            for m in &self.measures {
                let Some(f) = fine.column(m) else { continue };
                let d = |r: &CaseResult| r.column(m).map(|x| (x - f).abs());
                let mut pairs = Vec::new();
                for w in levels.windows(2) {
                    if let (Some(dc), Some(df), Some(vc), Some(vfi)) = (d(w[0]), d(w[1]), w[0].value, w[1].value) {
                        if dc > 0.0 && df > 0.0 {
                            pairs.push((w[0].label.clone(), w[1].label.clone(), (dc / df).ln() / (vc / vfi).ln()));
                        }
                    }
                }
                let richardson = match levels.as_slice() {
                    [.., a, b] => match (a.column(m), b.column(m), a.value) {
                        (Some(f1), Some(f2), Some(v1)) if (f2 - f).abs() > 0.0 && (f1 - f2).abs() > 0.0 => {
                            Some(((f1 - f2).abs() / (f2 - f).abs()).ln() / (v1 / vf).sqrt().ln())
                        }
                        _ => None,
                    },
                    _ => None,
                };
                out.push(Order { group: g.name.clone(), measure: m.clone(), pairs, richardson });
            }
        }
        out
    }

    /// The Markdown tables of the groups, observed orders and comparisons.
    pub fn markdown(&self) -> String {
        let mut s = String::new();
        for g in &self.file.groups {
            let cols = self.columns(&g.name);
            s.push_str(&format!("### {}\n\n", g.name));
            if !g.reference.is_empty() {
                let refs: Vec<String> = g.reference.iter().map(|(k, v)| format!("{} = {v}", label(k))).collect();
                s.push_str(&format!(
                    "Errors are relative to the {}: {}.\n",
                    g.reference_name.as_deref().unwrap_or("reference"),
                    refs.join(", ")
                ));
            }
            if let Some(f) = &g.finest {
                s.push_str(&format!("`vs finest` is relative to the case `{f}`.\n"));
            }
            s.push('\n');
            let heads: Vec<String> = cols
                .iter()
                .map(|c| match (c.as_str(), &g.value_name) {
                    ("value", Some(v)) => v.clone(),
                    _ => label(c),
                })
                .collect();
            s.push_str(&format!("| case | status | {} |\n", heads.join(" | ")));
            s.push_str(&format!("|---|---|{}\n", "---|".repeat(cols.len())));
            for r in self.results.iter().filter(|r| r.group == g.name) {
                let cells: Vec<String> = cols.iter().map(|c| cell(c, self.value(r, c))).collect();
                let status = match r.status() {
                    "completed" => "ok".to_string(),
                    other => format!("**{other}** at step {}", r.summary["steps"]),
                };
                s.push_str(&format!("| {} | {} | {} |\n", r.label, status, cells.join(" | ")));
            }
            for r in self.results.iter().filter(|r| r.group == g.name && r.status() != "completed") {
                s.push_str(&format!("\n`{}`: {}\n", r.label, r.summary["error"].as_str().unwrap_or("")));
            }
            s.push('\n');
        }
        let orders = self.orders();
        if !orders.is_empty() {
            s.push_str("### Observed order of convergence\n\n");
            s.push_str("`p = ln(d_coarse / d_fine) / ln(dx_coarse / dx_fine)`, `d` the distance to the finest level; ");
            s.push_str("Richardson's `p` from the three finest levels.\n\n");
            s.push_str("| group | measure | successive levels | Richardson |\n|---|---|---|---|\n");
            for o in &orders {
                let pairs: Vec<String> = o.pairs.iter().map(|(a, b, p)| format!("{a} → {b}: {p:.2}")).collect();
                s.push_str(&format!(
                    "| {} | {} | {} | {} |\n",
                    o.group,
                    label(&o.measure),
                    if pairs.is_empty() { "-".into() } else { pairs.join("; ") },
                    o.richardson.map_or("-".into(), |p| format!("{p:.2}"))
                ));
            }
            s.push('\n');
        }
        for c in &self.file.compares {
            s.push_str(&format!("### {}\n\n", c.title));
            let heads: Vec<String> = c.columns.iter().map(|k| label(k)).collect();
            s.push_str(&format!("| source | {} |\n|---|{}\n", heads.join(" | "), "---|".repeat(c.columns.len())));
            for row in &c.rows {
                let cells: Vec<String> =
                    c.columns.iter().map(|k| row.values.get(k).map_or("-".into(), |v| v.to_string())).collect();
                s.push_str(&format!("| {} | {} |\n", row.source, cells.join(" | ")));
            }
            if let Some(r) = self.results.iter().find(|r| format!("{}/{}", r.group, r.label) == c.case) {
                let cells: Vec<String> = c.columns.iter().map(|k| cell(k, r.column(k))).collect();
                s.push_str(&format!("| **sph** (`{}`) | {} |\n", c.case, cells.join(" | ")));
            }
            s.push('\n');
        }
        s
    }

    /// Every column of every case as CSV (SI units; errors as fractions).
    pub fn csv(&self) -> String {
        let mut cols: Vec<String> = vec!["value".into()];
        cols.extend(BASE_COLUMNS.iter().map(|s| s.to_string()));
        cols.push("pairs_per_second".into());
        cols.push("neighbour_rebuilds".into());
        cols.extend(self.measures.iter().cloned());
        cols.extend(self.measures.iter().map(|m| format!("error_{m}")));
        cols.extend(self.measures.iter().map(|m| format!("vs_finest_{m}")));
        let mut s = format!("group,case,status,{}\n", cols.join(","));
        for r in &self.results {
            let cells: Vec<String> =
                cols.iter().map(|c| self.value(r, c).map_or(String::new(), |v| format!("{v:e}"))).collect();
            s.push_str(&format!(
                "{},{},{},{}\n",
                csv_field(&r.group),
                csv_field(&r.label),
                r.status(),
                cells.join(",")
            ));
        }
        s
    }
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// A number with four significant digits, in exponent form when very large or small.
pub fn num(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 {
        "0".into()
    } else if v.fract() == 0.0 && a < 1e6 {
        format!("{v:.0}")
    } else if !(1e-3..1e6).contains(&a) {
        format!("{v:.3e}")
    } else if a >= 1000.0 {
        format!("{v:.0}")
    } else {
        let digits = (3 - a.log10().floor() as i32).max(0) as usize;
        format!("{v:.digits$}")
    }
}

/// A table cell: percentages for errors, exponent form for drifts, plain numbers otherwise.
fn cell(col: &str, v: Option<f64>) -> String {
    let Some(v) = v else { return "-".into() };
    if col.starts_with("error_") || col.starts_with("vs_finest_") || col == "neighbour_fraction" {
        format!("{:+.1} %", 100.0 * v).replace("+", if col == "neighbour_fraction" { "" } else { "+" })
    } else if col == "energy_drift" {
        format!("{v:+.1e}")
    } else if col == "particles" || col == "steps" || col == "neighbour_rebuilds" {
        format!("{v:.0}")
    } else if col == "pair_interactions" {
        format!("{v:.3e}")
    } else {
        num(v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn result(label: &str, value: f64, lr: f64) -> CaseResult {
        CaseResult {
            group: "g".into(),
            label: label.into(),
            value: Some(value),
            summary: json!({
                "status": "completed", "steps": 100, "wall_seconds": 2.0, "particles": 10,
                "pair_interactions": 1000, "pair_interactions_per_second": 500.0,
                "stage_seconds": {"neighbours": 0.5, "eos_and_ghosts": 0.0, "force_pass": 1.0, "rates": 0.25, "integrate": 0.25},
                "energy": {"relative_drift": 1e-4},
                "measures": {"length_ratio": lr, "crater_diameter_mm": [30.0, 28.0]}
            }),
        }
    }

    #[test]
    fn base_columns_come_from_the_summary() {
        let r = result("a", 1.0, 0.7);
        assert_eq!(r.column("seconds_per_step"), Some(0.02));
        assert_eq!(r.column("neighbour_fraction"), Some(0.25));
        assert_eq!(r.column("force_pass_seconds_per_step"), Some(0.01));
        assert_eq!(r.column("crater_diameter_mm"), Some(30.0));
        assert_eq!(r.column("crater_diameter_lip_mm"), Some(28.0));
        assert_eq!(r.column("radius_ratio"), None);
    }

    #[test]
    fn a_second_order_sequence_shows_order_two() {
        // f(dx) = 1 + dx^2 at dx = 4, 2, 1 with the finest at 0.5.
        let f = |dx: f64| 1.0 + dx * dx;
        let text = "name = \"s\"\n[[group]]\nname = \"g\"\nfinest = \"d\"\nreference = { length_ratio = 1.0 }\n";
        let file: StudyFile = toml::from_str(text).unwrap();
        let study = Study {
            path: "s.toml".into(),
            file,
            cases: Vec::new(),
            locator: sph_core::scenario::locate::Locator::new(text),
        };
        let rs = vec![
            result("a", 4.0, f(4.0)),
            result("b", 2.0, f(2.0)),
            result("c", 1.0, f(1.0)),
            result("d", 0.5, f(0.5)),
        ];
        let t = Table::new(&study, rs);
        let orders = t.orders();
        let o = orders.iter().find(|o| o.measure == "length_ratio").expect("an order for L1/L0");
        // Distances to the finest: 15.75, 3.75, 0.75 -> p = ln(4.2)/ln 2 = 2.07, ln(5)/ln 2 = 2.32
        // (the finest level is not the limit); Richardson from 2, 1, 0.5 is exactly 2.
        assert_eq!(o.pairs.len(), 2);
        assert!((o.pairs[0].2 - (15.75f64 / 3.75).ln() / 2f64.ln()).abs() < 1e-12);
        assert!((o.richardson.unwrap() - 2.0).abs() < 1e-12, "{:?}", o.richardson);
        let err = t.value(&t.results[2], "error_length_ratio").unwrap();
        assert!((err - 1.0).abs() < 1e-12);
        let md = t.markdown();
        assert!(md.contains("| c | ok |"), "{md}");
        assert!(md.contains("L1/L0 error"), "{md}");
        let csv = t.csv();
        assert_eq!(csv.lines().count(), 5);
        assert!(csv.starts_with("group,case,status,value,particles"));
    }

    #[test]
    fn numbers_keep_four_significant_digits() {
        assert_eq!(num(0.74763), "0.7476");
        assert_eq!(num(30.81), "30.81");
        assert_eq!(num(1.5e-5), "1.500e-5");
        assert_eq!(num(7.0), "7");
        assert_eq!(cell("error_x", Some(-0.0412)), "-4.1 %");
        assert_eq!(cell("neighbour_fraction", Some(0.25)), "25.0 %");
    }
}
