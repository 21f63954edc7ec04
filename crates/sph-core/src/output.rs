//! Run outputs: `summary.json`, `energy.csv`, the final particle state `particles.csv` and, when
//! asked for, the fragments `fragments.csv` and the probes `probes.csv` (documented in
//! `docs/output.md`). Every file is written to a temporary name and renamed when complete, so a
//! run killed mid-write leaves only whole files.

use crate::diagnostics::EnergyRecord;
use crate::error::Error;
use crate::fields::{self, FieldId, Values};
use crate::fragments::Fragments;
use crate::particles::Particles;
use crate::solver::Solver;
use serde_json::{json, Value};
use std::fmt::Write as _;
use std::path::Path;

/// Write `bytes` to `path` atomically (temporary file in the same directory, then rename).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), Error> {
    write_atomic_with(path, |w| w.write_all(bytes))
}

/// Write to `path` atomically what `write` writes into a buffered writer (temporary file in the
/// same directory, flushed, then renamed): a large output streamed to its file without first
/// being encoded whole in memory.
pub fn write_atomic_with(
    path: &Path,
    write: impl FnOnce(&mut dyn std::io::Write) -> std::io::Result<()>,
) -> Result<(), Error> {
    use std::io::Write as _;
    let io = |e: std::io::Error| Error::Io { path: path.display().to_string(), source: e };
    let tmp = path.with_extension(format!("{}.partial", path.extension().and_then(|e| e.to_str()).unwrap_or("")));
    let mut file = std::io::BufWriter::new(std::fs::File::create(&tmp).map_err(io)?);
    write(&mut file).map_err(io)?;
    file.flush().map_err(io)?;
    drop(file);
    std::fs::rename(&tmp, path).map_err(io)
}

/// The scenario measures as JSON (empty object when none apply).
pub fn measures(s: &Solver) -> Value {
    let mut m = serde_json::Map::new();
    if let Some((lr, rr, ext)) = s.taylor_ratios() {
        m.insert("length_ratio".into(), json!(lr));
        m.insert("radius_ratio".into(), json!(rr));
        m.insert("final_length_m".into(), json!(ext.length));
        m.insert("footprint_radius_m".into(), json!(ext.footprint_radius));
    }
    if let Some((f, r0)) = taylor_foot(s) {
        m.insert("foot_radius_m".into(), json!(f.radius));
        m.insert("foot_radius_ratio".into(), json!(f.radius / r0));
        m.insert("foot_moment_radius_m".into(), json!(f.moment_radius));
        m.insert("foot_moment_radius_ratio".into(), json!(f.moment_radius / r0));
        m.insert("outline_m".into(), json!(f.outline.iter().map(|&(z, q, r)| [z, q, r]).collect::<Vec<_>>()));
    }
    if let Some(im) = s.impact_measures() {
        if let Value::Object(o) = json!(im) {
            m.extend(o);
        }
    }
    if let Some(f) = s.fragments() {
        m.insert("fragments".into(), fragments_json(&f));
    }
    Value::Object(m)
}

/// The foot measures of the Taylor bar (`crate::taylor_foot`) and the bar's initial radius `R0`
/// (m), when the scene measures a cylindrical bar against its wall.
fn taylor_foot(s: &Solver) -> Option<(crate::taylor_foot::Foot, crate::math::Real)> {
    let b = s.scenario.measures.taylor_body?;
    let r0 = match s.scenario.bodies[b].shape {
        crate::scenario::Shape::Cylinder { radius, .. } => radius,
        _ => return None,
    };
    let w = s.scenario.walls.first()?;
    let r = s.particles.body_ranges[b].clone();
    let p = &s.particles;
    Some((crate::taylor_foot::foot(&p.x[r.clone()], &p.m[r.clone()], &p.rho[r], &w.point, &w.normal), r0))
}

/// The fragment summary of `summary.json`: `count` (fragments, dust included),
/// `largest_mass_fraction` (1), `link_length_m` (m) and `total_mass_kg` (kg).
pub fn fragments_json(f: &Fragments) -> Value {
    json!({
        "count": f.count(),
        "largest_mass_fraction": f.largest_mass_fraction(),
        "link_length_m": f.link_length,
        "total_mass_kg": f.total_mass,
    })
}

/// Column header of `fragments.csv`.
pub const FRAGMENTS_HEADER: &str =
    "rank,mass_kg,particles,n_at_least,mass_fraction_at_least,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s";

/// The fragments as CSV, one row each by decreasing mass (`rank` 1 is the largest): mass (kg),
/// particle count, the cumulative distribution `N(>=m)` and the mass fraction in fragments of at
/// least this mass (1), the centre of mass (m) and the mean velocity (m/s).
pub fn fragments_csv(f: &Fragments) -> String {
    let mut out = String::with_capacity(f.count() * 160 + 100);
    out.push_str(FRAGMENTS_HEADER);
    out.push('\n');
    for (k, (g, c)) in f.fragments.iter().zip(f.cumulative()).enumerate() {
        let (x, v) = (g.center_of_mass, g.mean_velocity);
        out.push_str(&format!(
            "{},{:e},{},{},{:e},{:e},{:e},{:e},{:e},{:e},{:e}\n",
            k + 1,
            g.mass,
            g.particles,
            c.n_at_least,
            c.mass_fraction_at_least,
            x.x,
            x.y,
            x.z,
            v.x,
            v.y,
            v.z
        ));
    }
    out
}

/// The run summary.
pub fn summary(s: &Solver, wall_seconds: f64, threads: usize, status: &str, error: Option<&str>) -> Value {
    let first = s.history.first().copied().unwrap_or_default();
    let last = s.energy();
    let p = &s.particles;
    let mut out = json!({
        "scenario": s.scenario.name,
        "status": status,
        "error": error,
        "code_version": crate::VERSION,
        "units": "SI (m, kg, s, Pa, J/kg, K)",
        "particles": s.n_particles(),
        "repulsive_wall_particles": s.n_repulsive_particles(),
        "ghost_particles_final": p.n_ghost(),
        "steps": s.clock.step,
        "end_time": s.clock.time,
        "dt_initial": s.clock.dt_initial,
        "dt_final": s.clock.dt,
        "wall_seconds": wall_seconds,
        "pair_interactions": s.counters.pair_interactions,
        "pair_interactions_per_second": if wall_seconds > 0.0 { s.counters.pair_interactions as f64 / wall_seconds } else { 0.0 },
        "neighbour_rebuilds": s.counters.rebuilds,
        "stage_seconds": s.counters.timers,
        "threads": threads,
        "energy": {
            "initial": first.total,
            "final": last.total,
            "relative_drift": s.energy_drift(),
            "kinetic_final": last.kinetic,
            "internal_final": last.internal,
            "plastic_work_final": last.plastic_work,
            "viscous_dissipation_final": last.viscous_dissipation,
            "wall_work_final": last.wall_work,
        },
        "momentum_final": [s.momentum().x, s.momentum().y, s.momentum().z],
        "measures": measures(s),
    });
    if let Some(d) = damage_summary(s) {
        out["damage"] = d;
    }
    if status == "failed" {
        // After `Solver::restore_last_good` the state above is the last good one and the failed
        // one is kept for diagnosis (docs/output.md).
        let failed = s.failed_particles();
        out["final_state"] = json!(if failed.is_some() { "last_good" } else { "failed" });
        if let Some((_, step, time)) = failed {
            out["failed_step"] = json!(step);
            out["failed_time"] = json!(time);
        }
    }
    out
}

/// Damage statistics of the final state (scenes with a damage model): the mass fractions of
/// failed (`D = 1`) and of damaged (`D > 0`) material, overall and per body, and the largest `D`.
pub fn damage_summary(s: &Solver) -> Option<Value> {
    let p = &s.particles;
    let d = p.damage.as_ref()?;
    let fractions = |range: std::ops::Range<usize>| {
        let total: f64 = p.m[range.clone()].iter().sum();
        let failed: f64 = range.clone().filter(|&i| d[i] >= 1.0).map(|i| p.m[i]).sum();
        let damaged: f64 = range.clone().filter(|&i| d[i] > 0.0).map(|i| p.m[i]).sum();
        let max = range.map(|i| d[i]).fold(0.0, f64::max);
        json!({"failed_mass_fraction": failed / total, "damaged_mass_fraction": damaged / total, "max": max})
    };
    let mut out = fractions(0..p.n_real);
    let bodies: serde_json::Map<String, Value> =
        (s.scenario.bodies.iter().zip(&p.body_ranges)).map(|(b, r)| (b.name.clone(), fractions(r.clone()))).collect();
    out["bodies"] = Value::Object(bodies);
    Some(out)
}

/// The energy history as CSV.
pub fn energy_csv(history: &[EnergyRecord]) -> String {
    let mut out = String::from(EnergyRecord::CSV_HEADER);
    out.push('\n');
    for r in history {
        out.push_str(&r.csv_row());
        out.push('\n');
    }
    out
}

/// The fields of `particles.csv` after the row number `id`, in column order; the column names
/// are [`crate::fields::Field::csv`].
pub const PARTICLES_FIELDS: [FieldId; 12] = [
    FieldId::BodyId,
    FieldId::Position,
    FieldId::Velocity,
    FieldId::Mass,
    FieldId::Density,
    FieldId::Pressure,
    FieldId::InternalEnergy,
    FieldId::SmoothingLength,
    FieldId::SoundSpeed,
    FieldId::PlasticStrain,
    FieldId::VonMisesStress,
    FieldId::Damage,
];

/// Column header of `particles.csv`, from the field table.
pub fn particles_header() -> String {
    let mut h = String::from("id");
    for id in PARTICLES_FIELDS {
        for c in fields::info(id).csv {
            h.push(',');
            h.push_str(c);
        }
    }
    h
}

/// The real particles as CSV (one row each, the columns of [`PARTICLES_FIELDS`]; a field the
/// scene does not have is written as 0: strength columns in a scene without strength, damage in a
/// scene without a damage model).
pub fn particles_csv(s: &Solver) -> String {
    let mut out = Vec::with_capacity(s.particles.n_real * 200);
    write_particles_csv(&mut out, s).expect("writing into memory");
    String::from_utf8(out).expect("the CSV is ASCII")
}

/// Rows formatted at a time by [`write_particles_csv`] before they are written.
pub(crate) const CSV_ROWS_PER_WRITE: usize = 4096;

/// [`particles_csv`] written to `w` a few thousand rows at a time, so that a run's file is never
/// whole in memory (about 110 B a row).
pub fn write_particles_csv(w: &mut dyn std::io::Write, s: &Solver) -> std::io::Result<()> {
    let p = &s.particles;
    let columns = csv_columns(p, &s.scenario);
    let mut out = particles_header();
    out.push('\n');
    let mut row = Vec::new();
    for i in 0..p.n_real {
        row.clear();
        pack_csv_row(&columns, i, &mut row);
        format_csv_row(&mut out, i, &columns, &row);
        if (i + 1) % CSV_ROWS_PER_WRITE == 0 {
            w.write_all(out.as_bytes())?;
            out.clear();
        }
    }
    w.write_all(out.as_bytes())
}

/// The columns of `particles.csv` of `p`'s real rows ([`PARTICLES_FIELDS`]; `None` for a field
/// the scene does not have).
pub(crate) fn csv_columns<'a>(p: &'a Particles, sc: &crate::scenario::Scenario) -> Vec<Option<Values<'a>>> {
    PARTICLES_FIELDS.iter().map(|&id| fields::values(id, p, sc)).collect()
}

/// Append row `i` of `columns` to `out` as values (an index as its value; nothing for a field
/// the scene does not have): what [`format_csv_row`] writes.
pub(crate) fn pack_csv_row(columns: &[Option<Values>], i: usize, out: &mut Vec<f64>) {
    for c in columns {
        match c {
            Some(Values::Scalar(v)) => out.push(v[i]),
            Some(Values::Vector(v)) => out.extend_from_slice(&[v[i].x, v[i].y, v[i].z]),
            Some(Values::SymTensor(_)) => unreachable!("particles.csv has no tensor column"),
            Some(Values::Index(v)) => out.push(f64::from(v[i])),
            None => {}
        }
    }
}

/// Append to `out` the line of `particles.csv` of the row `id` whose values `row` were packed by
/// [`pack_csv_row`] from columns of the kinds of `columns`; values in the shortest form that
/// reads back to the same 64-bit float, a missing field as 0.
pub(crate) fn format_csv_row(out: &mut String, id: usize, columns: &[Option<Values>], row: &[f64]) {
    let _ = write!(out, "{id}");
    let mut at = 0;
    for c in columns {
        let _ = match c {
            Some(Values::Scalar(_)) => write!(out, ",{:e}", row[at]),
            Some(Values::Vector(_)) => write!(out, ",{:e},{:e},{:e}", row[at], row[at + 1], row[at + 2]),
            Some(Values::SymTensor(_)) => unreachable!("particles.csv has no tensor column"),
            Some(Values::Index(_)) => write!(out, ",{}", row[at] as u32),
            None => write!(out, ",{:e}", 0.0),
        };
        at += csv_width(c);
    }
    out.push('\n');
}

/// The values [`pack_csv_row`] packs of a column of `particles.csv`.
pub(crate) fn csv_width(column: &Option<Values>) -> usize {
    match column {
        Some(Values::Vector(_)) => 3,
        Some(_) => 1,
        None => 0,
    }
}

/// Write `summary.json`, `energy.csv` and `particles.csv` into `dir`, `fragments.csv` when the
/// scenario asks for fragments and `probes.csv` when the scene has probes.
pub fn write_run(dir: &Path, s: &Solver, summary: &Value) -> Result<(), Error> {
    write_run_with(dir, s, summary, true)
}

/// [`write_run`], with `particles.csv` only when `particles` (false: a run on ranks holding
/// halos writes it from the ranks' rows before the end's gather,
/// [`Solver::end_on_first_rank`]).
pub fn write_run_with(dir: &Path, s: &Solver, summary: &Value, particles: bool) -> Result<(), Error> {
    std::fs::create_dir_all(dir).map_err(|e| Error::Io { path: dir.display().to_string(), source: e })?;
    let text = serde_json::to_string_pretty(summary).expect("summary serialises");
    write_atomic(&dir.join("summary.json"), text.as_bytes())?;
    write_atomic(&dir.join("energy.csv"), energy_csv(&s.history).as_bytes())?;
    if particles {
        write_atomic_with(&dir.join("particles.csv"), |w| write_particles_csv(w, s))?;
    }
    if let Some(f) = s.fragments() {
        write_atomic(&dir.join("fragments.csv"), fragments_csv(&f).as_bytes())?;
    }
    if !s.probes.is_empty() {
        write_atomic(&dir.join("probes.csv"), crate::probe::probes_csv(&s.probes).as_bytes())?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn particles_header_from_the_field_table_is_the_files_header() {
        assert_eq!(
            particles_header(),
            "id,body,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,mass_kg,density_kg_m3,pressure_Pa,internal_energy_J_kg,\
             smoothing_length_m,sound_speed_m_s,plastic_strain,von_mises_Pa,damage"
        );
    }
}
