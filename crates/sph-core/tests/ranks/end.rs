//! The end of a completed run on thread ranks holding halos: `particles.csv` written by rank 0
//! from every rank's rows in turn, then the measured columns alone gathered on rank 0, with the
//! serial run's file and `summary.json` figures.

use super::*;
use sph_core::output::{damage_summary, summary};

/// The figures of `summary.json` that read the particles: the energies, the momentum, the
/// measures (Taylor ratios and foot, crater and debris, fragments) and the damage statistics.
fn particle_figures(s: &Solver) -> String {
    let v = summary(s, 0.0, 1, "completed", None);
    format!("{}\n{}\n{}\n{:?}", v["energy"], v["momentum_final"], v["measures"], damage_summary(s))
}

/// The iron Taylor bar (60 steps) and the coarse normal impact (40 steps, with its fragments and
/// Johnson-Cook fracture) on 2 and 3 thread ranks holding halos from the setup: rank 0's
/// `particles.csv`, written before any gather, is the serial file byte for byte; after the
/// gather of the measured columns its `summary.json` figures are the serial ones, while it
/// holds no other per-row column (no smoothing length, pressure or stress) and the other ranks
/// still hold fewer rows than the run.
#[test]
fn the_end_on_ranks_writes_the_serial_files_without_the_whole_state() {
    let [taylor, normal] = bar_and_coarse_impact();
    for (name, text, steps) in [("taylor", taylor, 60), ("normal", normal, 40)] {
        let mut sc = parse_scenario(&text, &format!("{name}.toml")).expect("scenario");
        sc.max_steps = Some(steps);
        let mut serial = Solver::new(sc.clone());
        serial.run(|_| true).expect("serial run");
        let (want_csv, want_figures, n) = (particles_csv(&serial), particle_figures(&serial), serial.n_particles());
        for ranks in [2, 3] {
            let got = on_thread_ranks(ranks, |ex| {
                let mut s = Solver::new_on_ranks_with_halos(sc.clone(), Box::new(ex));
                s.run(|_| true).expect("run on ranks");
                let root = s.exchange_stats().expect("ranks").rank == 0;
                let mut csv = Vec::new();
                let wrote = s.end_on_first_rank(root.then_some(&mut csv as &mut dyn std::io::Write));
                let lean = s.summary_state_only() && s.particles.h.is_empty() && s.particles.p.is_empty();
                let figures = (root && lean).then(|| particle_figures(&s));
                (wrote.is_ok(), csv, figures, s.particles.n_real, s.holds_halo_only())
            });
            let what = format!("{name} on {ranks} ranks");
            let (ok, csv, figures, held, _) = &got[0];
            assert!(*ok, "{what}: rank 0 could not write particles.csv");
            assert!(String::from_utf8_lossy(csv) == want_csv, "{what}: particles.csv differs from the serial file");
            assert_eq!(*held, n, "{what}: rank 0 holds {held} rows of {n} after the gather");
            let figures = figures.as_ref().expect("rank 0 holds only the measured columns");
            assert!(*figures == want_figures, "{what}: summary figures differ:\n{figures}\nagainst\n{want_figures}");
            for (rank, (_, csv, _, held, halo)) in got.iter().enumerate().skip(1) {
                assert!(
                    csv.is_empty() && *halo && *held < n,
                    "{what}, rank {rank}: wrote, or holds {held} rows of {n}"
                );
            }
        }
    }
}
