//! The halo decomposition on thread ranks: each rank holds its own rows and their halo, with
//! the serial bits, its Verlet check rebuilding at the serial steps, its probes and damage too.

use super::*;

/// The [`Solver::run`] progress callback that pushes onto `log` the rebuilds since `first` after
/// each step of `s`, and goes on.
fn rebuilds_after_steps(s: &Solver, first: u64, log: &mut Vec<u64>) -> bool {
    log.push(s.counters.rebuilds - first);
    true
}

/// The iron Taylor bar and the coarse normal impact with the halo decomposition on 2 and 3 thread
/// ranks, switched on after a replicated setup and taken at the setup (where each rank lays out
/// only its share of the rows): each rank holds only its own rows and their halo (fewer rows than
/// the run has), lists them among the rows the ranks
/// near it send (not every row's position), rows move between ranks at the rebuilds, which come at
/// the serial run's steps, and the state gathered at the end, on every rank or on rank 0
/// alone, has the serial bits.
#[test]
fn a_halo_decomposition_keeps_the_serial_bits() {
    let [taylor, normal] = bar_and_coarse_impact();
    for (name, text, steps) in [("taylor", taylor, 60), ("normal", normal, 40)] {
        let mut sc = parse_scenario(&text, &format!("{name}.toml")).expect("scenario");
        sc.max_steps = Some(steps);
        let mut serial = Solver::new(sc.clone());
        let first = serial.counters.rebuilds;
        let mut serial_rebuilds = Vec::new();
        serial.run(|s| rebuilds_after_steps(s, first, &mut serial_rebuilds)).expect("serial run");
        let want = outputs(&serial);
        let n = serial.n_particles();
        // Halos switched on after a replicated setup, and from the start (the first lists and
        // the initial evaluation on the local rows only).
        for (ranks, from_start) in [(2, false), (3, false), (2, true), (3, true)] {
            let got = on_thread_ranks(ranks, |ex| {
                // No assertion before the last collective: a rank that stops leaves the others
                // waiting.
                let (mut s, on) = if from_start {
                    let s = Solver::new_on_ranks_with_halos(sc.clone(), Box::new(ex));
                    let on = s.holds_halo_only() && s.particles.n_real < n;
                    (s, on)
                } else {
                    let mut s = Solver::new_on_ranks(sc.clone(), Box::new(ex));
                    let on = s.set_halo_decomposition(true);
                    (s, on)
                };
                let (built, mut rebuilt) = (s.counters.rebuilds, Vec::new());
                s.run(|s| rebuilds_after_steps(s, built, &mut rebuilt)).expect("run on ranks");
                let (halo_only, held) = (s.holds_halo_only(), s.particles.n_real);
                let st = s.exchange_stats().expect("ranks");
                // The end: every row on every rank, or (the CLI's end of a completed run) on
                // rank 0 alone, the others keeping their halos.
                if from_start {
                    s.gather_on_first_rank();
                } else {
                    s.replicate();
                }
                let whole = !s.holds_halo_only() && s.n_particles() == n && s.particles.n_real == n;
                let ended = if from_start && st.rank > 0 { halo_only && s.holds_halo_only() } else { whole };
                let out = whole.then(|| outputs(&s));
                (out, (on && halo_only && ended, held, rebuilt, st.arrived_rows, st.listed_among, st.laid_out))
            });
            let facts: Vec<_> = got.iter().map(|g| g.1.clone()).collect();
            let what = if from_start {
                format!("{name} on {ranks} ranks, halos from the setup")
            } else {
                format!("{name} on {ranks} ranks")
            };
            let brief: Vec<_> = facts.iter().map(|f| (f.0, f.1, f.2.last(), f.3, f.4)).collect();
            eprintln!("{what}: (halos, rows held, rebuilds, rows arrived, listed among) {brief:?} of {n} rows");
            // Halos from the setup: each rank laid out its share of the rows alone.
            let laid_out: Vec<usize> = facts.iter().map(|f| f.5).collect();
            let shares: Vec<usize> = even_bounds(n, ranks).windows(2).map(|b| b[1] - b[0]).collect();
            assert_eq!(
                laid_out,
                if from_start { shares } else { vec![n; ranks] },
                "{what}: rows laid out at the setup"
            );
            for (on, held, rebuilt, _, among, _) in &facts {
                assert!(*on, "{what}: no halo decomposition, or not gathered as asked at the end");
                assert!(*held < n, "{what}: a rank holds {held} of {n} rows");
                // The last rebuild listed the own rows among the rows near them, not every row.
                assert!(*among < n, "{what}: a rank listed its rows among {among} of {n}");
                // The Verlet check over the ranks decides as one process does, at every step.
                assert!(rebuilt.last() > Some(&0), "{what}: no rebuild with halos");
                assert_eq!(*rebuilt, serial_rebuilds, "{what}: rebuilds after each step, with halos and serial");
            }
            assert!(facts.iter().map(|f| f.3).sum::<u64>() > 0, "{what}: no row moved between ranks");
            // Every rank's outputs, or rank 0's alone when gathered there.
            let got: Vec<_> = got.into_iter().map_while(|g| g.0).collect();
            assert_eq!(got.len(), if from_start { 1 } else { ranks }, "{what}: ranks holding every row at the end");
            assert_serial_bits(&format!("{what}, with halos"), &got, &want);
        }
    }
}

/// Scenes with a sum over the lists besides the pass (the summation density, the kernel-gradient
/// correction with XSPH, anisotropic smoothing: [`list_sum_variants`]) on 2 and 3 ranks holding
/// halos from the setup: each rank sums its own rows and sends its halo rows' sums to the ranks
/// holding them; the lists are rebuilt during the run (rows move with the columns these scenes
/// add); the probes and the state gathered on rank 0 have the serial bits. And switched on
/// after 10 steps on 2 ranks holding every row: the rows then move with the rates of the last
/// step, which the next half kick reads (the smoothing tensor's rate among them).
#[test]
fn sums_over_the_lists_on_ranks_holding_halos_keep_the_serial_bits() {
    for (what, sc) in list_sum_variants() {
        let mut serial = Solver::new(sc.clone());
        let built = serial.counters.rebuilds;
        serial.run(|_| true).expect("serial run");
        assert!(serial.counters.rebuilds > built, "{what}: no rebuild during the run");
        for ranks in [2, 3] {
            assert_halo_run_is_serial(what, &sc, ranks, &serial, |s| s.counters.rebuilds > built);
        }
        let got = on_thread_ranks(2, |ex| {
            let mut s = Solver::new_on_ranks(sc.clone(), Box::new(ex));
            s.run(|s| s.clock.step < 10).expect("run on ranks");
            let on = s.set_halo_decomposition(true) && s.particles.n_real < serial.n_particles();
            s.run(|_| true).expect("run on ranks");
            s.replicate();
            (outputs(&s), on)
        });
        assert!(got.iter().all(|g| g.1), "{what}: no halos after 10 steps");
        let got: Vec<_> = got.into_iter().map(|g| g.0).collect();
        assert_serial_bits(&format!("{what}, halos after 10 steps"), &got, &outputs(&serial));
    }
}

/// `sc` on `ranks` thread ranks holding halos from the setup against its serial run `serial`:
/// every rank holds fewer rows than the run and passes `check` after the run, records the serial
/// `probes.csv`, and the state gathered on rank 0 has the serial bits.
fn assert_halo_run_is_serial(
    what: &str,
    sc: &Scenario,
    ranks: usize,
    serial: &Solver,
    check: impl Fn(&Solver) -> bool + Sync,
) {
    let (want_probes, n) = (probes_csv(&serial.probes), serial.n_particles());
    let got = on_thread_ranks(ranks, |ex| {
        // No assertion before the last collective (the gather).
        let mut s = Solver::new_on_ranks_with_halos(sc.clone(), Box::new(ex));
        let on = s.holds_halo_only() && s.particles.n_real < n;
        s.run(|_| true).expect("run on ranks");
        let (checked, csv) = (check(&s), probes_csv(&s.probes));
        s.gather_on_first_rank();
        let whole = !s.holds_halo_only() && s.particles.n_real == n;
        ((on, checked, csv), whole.then(|| outputs(&s)))
    });
    for (rank, ((on, checked, csv), _)) in got.iter().enumerate() {
        assert!(*on, "{what} on {ranks} ranks, rank {rank}: no halos");
        assert!(*checked, "{what} on {ranks} ranks, rank {rank}: the check of its state failed");
        assert!(*csv == want_probes, "{what} on {ranks} ranks, rank {rank}: probes.csv differs from the serial run's");
    }
    let got: Vec<_> = got.into_iter().filter_map(|g| g.1).collect();
    assert_eq!(got.len(), 1, "{what} on {ranks} ranks: ranks holding every row at the end");
    assert_serial_bits(&format!("{what} on {ranks} ranks"), &got, &outputs(serial));
}

/// A `[[probe]]` table of the body `bar` over the box `min..max` (m).
fn probe_table(name: &str, min: [f64; 3], max: [f64; 3]) -> String {
    format!(
        "[[probe]]\nname = \"{name}\"\nbody = \"bar\"\nregion = {{ type = \"box\", min = {min:?}, max = {max:?} }}\n"
    )
}

/// Velocity probes on 2 and 3 ranks holding halos from the setup: one at the bar's foot (the
/// rows of one rank) and one along its whole axis (members owned by every rank); every rank
/// records the serial run's `probes.csv` byte for byte, a record after every step, and the state
/// gathered on rank 0 has the serial bits.
#[test]
fn probes_on_ranks_holding_halos_record_the_serial_means() {
    let [taylor, _] = bar_and_coarse_impact();
    let foot = probe_table("foot", [-1e-3, -1e-3, 0.0], [1e-3, 1e-3, 1e-3]);
    let axis = probe_table("axis", [-1e-3, -1e-3, 0.0], [1e-3, 1e-3, 1.0]);
    let mut sc = parse_scenario(&format!("{taylor}\n{foot}{axis}"), "taylor.toml").expect("scenario with probes");
    (sc.max_steps, sc.energy_every) = (Some(20), 0.0);
    let mut serial = Solver::new(sc.clone());
    serial.run(|_| true).expect("serial run");
    let records = serial.probes[1].records.len();
    assert!(records > 20, "{records} records of 20 steps");
    // Every rank owns members of the axis probe.
    let axis_owned = |s: &Solver| {
        let (r, bounds, _) = s.own_piece().expect("ranks");
        s.probes[1].members.iter().any(|g| (bounds[r]..bounds[r + 1]).contains(g))
    };
    for ranks in [2, 3] {
        assert_halo_run_is_serial("probes", &sc, ranks, &serial, axis_owned);
    }
}

/// Grady-Kipp fragmentation (the coarse spall scene to 2 us, 1200 rows in a duct of ghost
/// walls) on 2 and 3 ranks holding halos from the setup: the flaws are read by the rows' global
/// ids, so the spall damage, its probe and the state gathered on rank 0 are the serial bits.
#[test]
fn grady_kipp_flaws_on_ranks_holding_halos_keep_the_serial_bits() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/verification/spall_grady_kipp_coarse.toml");
    let text = std::fs::read_to_string(path).expect("scenario");
    let mut sc = parse_scenario(&text, path).expect("scenario");
    sc.end_time = 2.0e-6;
    let mut serial = Solver::new(sc.clone());
    serial.run(|_| true).expect("serial run");
    let n = serial.n_particles();
    let damaged = serial.particles.damage.as_ref().expect("damage").iter().filter(|&&d| d > 0.0).count();
    assert!(damaged > n / 20, "{damaged} of {n} rows damaged: the spall did not open");
    for ranks in [2, 3] {
        assert_halo_run_is_serial("Grady-Kipp", &sc, ranks, &serial, |_| true);
    }
}

/// A user's damage law (`DamageLaw`) keyed by the particle's id in place of Grady-Kipp in the
/// coarse spall scene (to 2 us) on 2 and 3 thread ranks holding halos from the setup: every
/// particle's call is made once per step by the rank owning it (the calls counted over the ranks
/// are the serial run's), told its global id, and the other ranks take its damage, so the damage
/// (155 of the 1,200 rows: those whose id is a multiple of 7 and whose pressure fell below
/// -0.1 GPa) and the state
/// gathered on rank 0 have the serial bits; on 2 ranks holding every row too.
#[test]
fn a_users_damage_law_on_ranks_holding_halos_keeps_the_serial_bits() {
    use sph_core::material::damage::{CustomDamage, DamageInput, DamageLaw, DamageModel};
    use std::sync::atomic::{AtomicU64, Ordering::Relaxed};
    use std::sync::Arc;
    struct EverySeventhInTension(Arc<AtomicU64>);
    impl DamageLaw for EverySeventhInTension {
        fn update(&self, d: f64, input: &DamageInput) -> f64 {
            self.0.fetch_add(1, Relaxed);
            if input.particle.is_multiple_of(7) && input.pressure < -1e8 {
                (d + 0.05).min(1.0)
            } else {
                d
            }
        }
    }
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/verification/spall_grady_kipp_coarse.toml");
    let text = std::fs::read_to_string(path).expect("scenario");
    let scene = |calls: &Arc<AtomicU64>| {
        let mut sc = parse_scenario(&text, path).expect("scenario");
        sc.end_time = 2.0e-6;
        let law = DamageModel::Custom(CustomDamage::new(EverySeventhInTension(calls.clone())));
        sc.materials[0].damage = vec![law];
        sc
    };
    let serial_calls = Arc::new(AtomicU64::new(0));
    let mut serial = Solver::new(scene(&serial_calls));
    serial.run(|_| true).expect("serial run");
    let d = serial.particles.damage.as_deref().expect("a damage field");
    let damaged = d.iter().filter(|&&d| d > 0.0).count();
    assert!(damaged > d.len() / 50, "{damaged} of {} rows damaged", d.len());
    for ranks in [2, 3] {
        let calls = Arc::new(AtomicU64::new(0));
        assert_halo_run_is_serial("a user's damage law", &scene(&calls), ranks, &serial, |_| true);
        assert_eq!(calls.load(Relaxed), serial_calls.load(Relaxed), "{ranks} ranks: the law's calls");
    }
    // Every row on every rank: the same calls, gathered from the owners.
    let calls = Arc::new(AtomicU64::new(0));
    let sc = scene(&calls);
    let got = on_thread_ranks(2, |ex| {
        let mut s = Solver::new_on_ranks(sc.clone(), Box::new(ex));
        s.run(|_| true).expect("run on ranks");
        outputs(&s)
    });
    assert_serial_bits("a user's damage law, every row on every rank", &got, &outputs(&serial));
    assert_eq!(calls.load(Relaxed), serial_calls.load(Relaxed), "every row on 2 ranks: the law's calls");
}

/// A repulsive wall that covers the bodies (`half_width` 0) on ranks holding halos from the
/// setup: its reach is the largest over the ranks, so every rank lays out the serial wall even
/// where its own rows reach less far. A plate of 20 x 20 x 2 particles on a wall whose point is
/// the plate's corner is cut across the plate, so the ranks' own reaches differ; every rank's
/// wall has the serial count of repulsive particles, and the run the serial bits.
#[test]
fn a_repulsive_wall_covers_the_whole_run_on_every_rank() {
    let [taylor, _] = bar_and_coarse_impact();
    let bar = r#"shape = { type = "cylinder", base = [0.0, 0.0, 0.0], axis = [0.0, 0.0, 1.0], radius = 3.8e-3, length = 25.46e-3 }"#;
    let plate = r#"shape = { type = "box", min = [0.0, 0.0, 0.0], max = [12.8e-3, 12.8e-3, 1.28e-3] }"#;
    assert!(taylor.contains(bar), "the bar's shape line changed");
    let text = taylor.replace(bar, plate).replace("taylor = { body = \"bar\" }", "");
    let mut sc = parse_scenario(&text, "plate.toml").expect("scenario");
    sc.max_steps = Some(10);
    let mut serial = Solver::new(sc.clone());
    let wall = serial.n_repulsive_particles();
    serial.run(|_| true).expect("serial run");
    for ranks in [2, 3] {
        let got = on_thread_ranks(ranks, |ex| {
            let mut s = Solver::new_on_ranks_with_halos(sc.clone(), Box::new(ex));
            let wall = s.n_repulsive_particles();
            s.run(|_| true).expect("run on ranks");
            s.replicate();
            (wall, outputs(&s))
        });
        for (rank, (n, _)) in got.iter().enumerate() {
            assert_eq!(*n, wall, "plate on {ranks} ranks, rank {rank}: repulsive wall particles");
        }
        let got: Vec<_> = got.into_iter().map(|g| g.1).collect();
        assert_serial_bits(&format!("plate on {ranks} ranks"), &got, &outputs(&serial));
    }
}
