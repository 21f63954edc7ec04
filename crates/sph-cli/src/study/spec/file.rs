//! The study file as written: serde types, strict like the scenario's.

use serde::Deserialize;
use std::collections::BTreeMap;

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
