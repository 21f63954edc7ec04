//! One case's result as the study reads it: its run summary, the measures and per-stage costs
//! taken from it, and the readable label of a column.

use serde_json::Value;

/// One finished (or failed) case.
#[derive(Clone, Debug)]
pub struct CaseResult {
    /// Group name.
    pub group: String,
    /// Case label.
    pub label: String,
    /// x value.
    pub value: Option<f64>,
    /// The run's `summary.json` (see docs/output.md).
    pub summary: Value,
}

impl CaseResult {
    /// `completed` or `failed` (with the error).
    pub fn status(&self) -> &str {
        self.summary["status"].as_str().unwrap_or("unknown")
    }

    fn num(&self, v: &Value) -> Option<f64> {
        v.as_f64().filter(|x| x.is_finite())
    }

    fn stage(&self, name: &str) -> Option<f64> {
        self.num(&self.summary["stage_seconds"][name])
    }

    /// A measure of the case: `summary.measures[name]`; for a pair such as `crater_diameter_mm`
    /// (without, with lip) the first, and `crater_diameter_lip_mm` the second.
    pub fn measure(&self, name: &str) -> Option<f64> {
        let m = &self.summary["measures"];
        if name == "crater_diameter_lip_mm" {
            return self.num(&m["crater_diameter_mm"][1]);
        }
        match &m[name] {
            Value::Array(a) => a.first().and_then(|v| self.num(v)),
            v => self.num(v),
        }
    }

    /// A base column (cost and conservation) or a measure.
    pub fn column(&self, name: &str) -> Option<f64> {
        let s = &self.summary;
        let steps = self.num(&s["steps"]).filter(|&n| n > 0.0);
        let stages = ["neighbours", "eos_and_ghosts", "force_pass", "rates", "integrate"];
        match name {
            "value" => self.value,
            "particles" | "steps" | "pair_interactions" | "wall_seconds" | "neighbour_rebuilds" => self.num(&s[name]),
            "pairs_per_second" => self.num(&s["pair_interactions_per_second"]),
            "seconds_per_step" => Some(self.num(&s["wall_seconds"])? / steps?),
            "energy_drift" => self.num(&s["energy"]["relative_drift"]),
            "neighbour_fraction" => {
                let total: f64 = stages.iter().filter_map(|k| self.stage(k)).sum();
                Some(self.stage("neighbours")? / total).filter(|_| total > 0.0)
            }
            n if n.ends_with("_seconds_per_step") => {
                let stage = n.trim_end_matches("_seconds_per_step");
                Some(self.stage(stage)? / steps?)
            }
            n => self.measure(n),
        }
    }
}

/// Column labels for the Markdown table and the plots.
pub fn label(col: &str) -> String {
    if let Some(m) = col.strip_prefix("error_") {
        return format!("{} error", label(m));
    }
    if let Some(m) = col.strip_prefix("vs_finest_") {
        return format!("{} vs finest", label(m));
    }
    match col {
        "value" => "value",
        "particles" => "particles",
        "steps" => "steps",
        "pair_interactions" => "pair interactions",
        "wall_seconds" => "wall (s)",
        "seconds_per_step" => "s/step",
        "pairs_per_second" => "pairs/s",
        "energy_drift" => "energy drift",
        "neighbour_fraction" => "neighbour share",
        "neighbour_rebuilds" => "rebuilds",
        "length_ratio" => "L1/L0",
        "radius_ratio" => "R1/R0",
        "crater_diameter_mm" => "crater (mm)",
        "crater_diameter_lip_mm" => "crater with lip (mm)",
        "crater_aspect" => "crater aspect",
        "debris_length_mm" => "l (mm)",
        "debris_width_mm" => "w (mm)",
        "debris_ratio" => "l/w",
        "reflected_fraction" => "reflected",
        other => {
            if let Some(stage) = other.strip_suffix("_seconds_per_step") {
                return format!("{} s/step", stage.replace('_', " "));
            }
            return other.replace('_', " ");
        }
    }
    .to_string()
}
