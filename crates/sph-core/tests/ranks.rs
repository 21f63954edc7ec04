//! A run on several ranks has the serial run's bits (docs/parallel.md): the ranks here are threads
//! of the test process (`sph_core::ranks::Threads`), so that every build checks it, with or without
//! MPI; scripts/test-mpi.sh checks the same with `mpirun`.

use sph_core::output::{energy_csv, particles_csv};
use sph_core::probe::probes_csv;
use sph_core::ranks::Threads;
use sph_core::scenario::{parse_scenario, Scenario};
use sph_core::solver::checkpoint::{Checkpoint, CheckpointPart};
use sph_core::solver::Solver;

/// `rank` run on each of `ranks` ranks that are threads of this process ([`Threads`]), all at
/// once; their results in rank order.
fn on_thread_ranks<T: Send>(ranks: usize, rank: impl Fn(Threads) -> T + Sync) -> Vec<T> {
    std::thread::scope(|scope| {
        let runs: Vec<_> = Threads::group(ranks).into_iter().map(|ex| scope.spawn(|| rank(ex))).collect();
        runs.into_iter().map(|r| r.join().expect("rank thread")).collect()
    })
}

/// What a run on ranks must share with the serial run: particles.csv, energy.csv and the pair count.
fn outputs(s: &Solver) -> (String, String, u64) {
    (particles_csv(s), energy_csv(&s.history), s.counters.pair_interactions)
}

/// The [`outputs`] of `sc` run to its end in one process.
fn serial_outputs(sc: &Scenario) -> (String, String, u64) {
    let mut serial = Solver::new(sc.clone());
    serial.run(|_| true).expect("serial run");
    outputs(&serial)
}

/// The iron Taylor bar (case 7) and the normal impact at twice the paper's spacing, as text.
fn bar_and_coarse_impact() -> [String; 2] {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/");
    let read = |f: &str| std::fs::read_to_string(format!("{root}{f}")).expect("scenario file");
    let normal = read("impact/normal.toml")
        .replace("spacing = 0.65e-3", "spacing = 1.3e-3")
        .replace("spacing = 0.625e-3", "spacing = 1.25e-3")
        .replace("center = [0.0, 0.0, 5.0e-3]", "center = [0.0, 0.0, 5.6e-3]");
    [read("taylor/case07_iron.toml"), normal]
}

/// Every rank's outputs `got` are the serial run's `want`; `what` names the run in the messages.
fn assert_serial_bits(what: &str, got: &[(String, String, u64)], want: &(String, String, u64)) {
    for (rank, g) in got.iter().enumerate() {
        assert!(g.0 == want.0, "{what}, rank {rank}: particles.csv differs");
        assert!(g.1 == want.1, "{what}, rank {rank}: energy.csv differs");
        assert_eq!(g.2, want.2, "{what}, rank {rank}: pairs");
    }
}

/// The [`Solver::run`] progress callback that pushes onto `log` the rebuilds since `first` after
/// each step of `s`, and goes on.
fn rebuilds_after_steps(s: &Solver, first: u64, log: &mut Vec<u64>) -> bool {
    log.push(s.counters.rebuilds - first);
    true
}

/// The iron Taylor bar and the coarse normal impact with the halo decomposition on 2 and 3 thread
/// ranks, switched on after a replicated setup and taken at the setup: each rank holds only its
/// own rows and their halo (fewer rows than the run has), lists them among the rows the ranks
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
                (out, (on && halo_only && ended, held, rebuilt, st.arrived_rows, st.listed_among))
            });
            let facts: Vec<_> = got.iter().map(|g| g.1.clone()).collect();
            let what = if from_start {
                format!("{name} on {ranks} ranks, halos from the setup")
            } else {
                format!("{name} on {ranks} ranks")
            };
            let brief: Vec<_> = facts.iter().map(|f| (f.0, f.1, f.2.last(), f.3, f.4)).collect();
            eprintln!("{what}: (halos, rows held, rebuilds, rows arrived, listed among) {brief:?} of {n} rows");
            for (on, held, rebuilt, _, among) in &facts {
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

/// The iron Taylor bar (strength, ghosts, Balsara, viscosity switch) and the coarse normal impact
/// (Benz h, CFL step) on 2 and 3 ranks that are threads of this process ([`Threads`]) give
/// the serial run's particles.csv and energy.csv byte for byte and its pair count, on every rank.
#[test]
fn runs_on_ranks_have_the_serial_bits() {
    let [taylor, normal] = bar_and_coarse_impact();
    for (name, text, steps) in [("taylor", taylor, 40), ("normal", normal, 25)] {
        let mut sc = parse_scenario(&text, &format!("{name}.toml")).expect("scenario");
        sc.max_steps = Some(steps);
        let want = serial_outputs(&sc);
        for ranks in [2, 3] {
            let got = on_thread_ranks(ranks, |ex| {
                let mut s = Solver::new_on_ranks(sc.clone(), Box::new(ex));
                s.run(|_| true).expect("run on ranks");
                assert_eq!(s.exchange_stats().expect("several ranks").ranks, ranks);
                outputs(&s)
            });
            assert_serial_bits(&format!("{name} on {ranks} ranks"), &got, &want);
        }
    }
}

/// Scenes with a stage that reads every row's neighbours besides the pass (the summation
/// density, the kernel-gradient correction with XSPH, anisotropic smoothing) keep every row's
/// lists on every rank and give the serial bits on 2 ranks; the scenes without list only their
/// own rows there (`every_rank_lists_its_own_rows_and_reports_the_halo_of_its_cut`). Asked for
/// halos, as `sph run` asks on several ranks unless `--replicated`, these scenes keep the
/// replicated state, with the serial bits.
#[test]
fn stages_that_read_every_rows_neighbours_keep_the_whole_lists_on_ranks() {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/taylor/case07_iron.toml"))
        .expect("scenario");
    let smoothing = "smoothing = { scheme = \"constant\", factor = 1.25 }";
    assert!(text.contains(smoothing) && text.contains("density = \"continuity\""));
    let variants = [
        ("summation density", text.replace("density = \"continuity\"", "density = \"summation\"")),
        (
            "corrected gradient and XSPH",
            text.replace("[sph]\n", "[sph]\nkernel_gradient = \"corrected\"\nxsph = 0.5\n"),
        ),
        ("anisotropic smoothing", text.replace(smoothing, "smoothing = { scheme = \"anisotropic\", factor = 1.25 }")),
    ];
    for (what, text) in variants {
        let mut sc = parse_scenario(&text, "taylor.toml").unwrap_or_else(|e| panic!("{what}: {e}"));
        sc.max_steps = Some(10);
        let want = serial_outputs(&sc);
        for halos in [false, true] {
            let got = on_thread_ranks(2, |ex| {
                let mut s = if halos {
                    Solver::new_on_ranks_with_halos(sc.clone(), Box::new(ex))
                } else {
                    Solver::new_on_ranks(sc.clone(), Box::new(ex))
                };
                let on = s.set_halo_decomposition(halos);
                s.run(|_| true).expect("run on ranks");
                let nl = s.neighbour_list();
                let whole = (0..nl.rows()).all(|i| !nl.row(i).is_empty()) && nl.rows() >= s.particles.n_real;
                (outputs(&s), whole, s.exchange_stats().expect("two ranks").own_lists, on || s.holds_halo_only())
            });
            for (rank, g) in got.iter().enumerate() {
                assert!(g.1 && !g.2, "{what}, rank {rank}: a rank's lists miss rows, or are reported as its own");
                assert!(!g.3, "{what}, rank {rank}: halos taken by a scene that reads every row's lists");
            }
            let got: Vec<_> = got.into_iter().map(|g| g.0).collect();
            assert_serial_bits(&format!("{what}, asked for halos: {halos}"), &got, &want);
        }
    }
}

/// A checkpoint of a serial run, resumed on 2 and 3 ranks ([`Solver::from_checkpoint_on_ranks`],
/// every rank restoring the same checkpoint), ends with the uninterrupted serial run's
/// particles.csv and energy.csv byte for byte and its pair count, on every rank.
#[test]
fn a_checkpoint_resumes_on_any_number_of_ranks_with_the_serial_bits() {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/taylor/case07_iron.toml"))
        .expect("scenario file");
    let text = text.replace("end_time = 60e-6", "end_time = 1.5e-06");
    assert!(text.contains("end_time = 1.5e-06"), "the bar's end time was not shortened");
    let sc = parse_scenario(&text, "taylor.toml").expect("scenario");
    let want = serial_outputs(&sc);
    let mut part = Solver::new(sc);
    part.run(|s| s.clock.step < 20).expect("first part");
    assert!(!part.finished(), "the first part must stop before the end");
    let bytes = part.checkpoint().to_bytes();
    for ranks in [2, 3] {
        let got = on_thread_ranks(ranks, |ex| {
            let ck = Checkpoint::from_bytes(&bytes, "checkpoint.bin").expect("checkpoint");
            let mut s = Solver::from_checkpoint_on_ranks(ck, Box::new(ex)).expect("restore");
            assert_eq!(s.clock.step, 20);
            s.run(|_| true).expect("resumed run on ranks");
            assert_eq!(s.exchange_stats().expect("several ranks").ranks, ranks);
            outputs(&s)
        });
        assert_serial_bits(&format!("resumed on {ranks} ranks"), &got, &want);
    }
}

/// A checkpoint written in parts by ranks holding halos, each part from its rank's own rows
/// alone ([`Solver::checkpoint_part`]: nothing gathered, no ghost rows), joins into a checkpoint
/// from which the iron Taylor bar (a wall, so ghost rows, which the resumed run selects again)
/// ends with the serial bits, resumed in one process and on 3 ranks with halos.
#[test]
fn a_checkpoint_in_parts_of_ranks_holding_halos_resumes_with_the_serial_bits() {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/taylor/case07_iron.toml"))
        .expect("scenario file")
        .replace("end_time = 60e-6", "end_time = 1.5e-06");
    assert!(text.contains("end_time = 1.5e-06"), "the bar's end time was not shortened");
    let sc = parse_scenario(&text, "taylor.toml").expect("scenario");
    let want = serial_outputs(&sc);
    let parts = on_thread_ranks(2, |ex| {
        let mut s = Solver::new_on_ranks_with_halos(sc.clone(), Box::new(ex));
        s.run(|s| s.clock.step < 20).expect("first part on ranks");
        let local = s.holds_halo_only() && s.particles.n_real < s.n_particles() && !s.finished();
        let part = s.checkpoint_part().expect("a run on ranks").to_bytes();
        (part, local, s.holds_halo_only())
    });
    for (rank, p) in parts.iter().enumerate() {
        assert!(p.1 && p.2, "rank {rank}: the checkpoint part was not written from the rank's own rows");
    }
    let read = |b: &[u8]| CheckpointPart::from_bytes(b, "checkpoint_r.bin").expect("part");
    let all: Vec<CheckpointPart> = parts.iter().map(|p| read(&p.0)).collect();
    let joined = Checkpoint::join(all.clone(), "checkpoint parts").expect("the parts join");
    // Streamed to a writer (as `sph run` writes its checkpoint files), the same bytes.
    let streamed = |write: &dyn Fn(&mut Vec<u8>) -> std::io::Result<()>| {
        let mut out = Vec::new();
        write(&mut out).expect("written into memory");
        out
    };
    assert!(streamed(&|w| all[1].write_to(w)) == parts[1].0, "a streamed part differs from its bytes");
    assert!(streamed(&|w| joined.write_to(w)) == joined.to_bytes(), "a streamed checkpoint differs");
    let mut resumed = Solver::from_checkpoint(joined).expect("restore");
    assert_eq!(resumed.clock.step, 20);
    resumed.run(|_| true).expect("resumed run");
    assert_serial_bits("resumed in one process from halo parts", &[outputs(&resumed)], &want);
    let got = on_thread_ranks(3, |ex| {
        let ck = Checkpoint::join(all.clone(), "checkpoint parts").expect("the parts join");
        let mut s = Solver::from_checkpoint_on_ranks(ck, Box::new(ex)).expect("restore");
        let on = s.set_halo_decomposition(true);
        s.run(|_| true).expect("resumed run on ranks");
        s.replicate();
        (outputs(&s), on)
    });
    assert!(got.iter().all(|g| g.1), "no halos on the resumed ranks");
    let got: Vec<_> = got.into_iter().map(|g| g.0).collect();
    assert_serial_bits("resumed from halo parts on 3 ranks with halos", &got, &want);
}

/// A checkpoint written in parts, one per rank, by a run on 3 ranks (each rank its own rows,
/// [`Checkpoint::part`]) joins back into rank 0's whole checkpoint byte for byte (the serial
/// run's too, but for the stage timers' wall-clock seconds), and resumed from the joined parts on
/// 2 ranks the run ends with the serial bits. Parts that do not make one
/// checkpoint (one missing, one of another step) are refused, naming the file.
#[test]
fn a_checkpoint_in_parts_joins_into_the_serial_checkpoint() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/");
    let normal = std::fs::read_to_string(format!("{root}impact/normal.toml"))
        .expect("scenario file")
        .replace("spacing = 0.65e-3", "spacing = 1.3e-3")
        .replace("spacing = 0.625e-3", "spacing = 1.25e-3")
        .replace("center = [0.0, 0.0, 5.0e-3]", "center = [0.0, 0.0, 5.6e-3]")
        .replace("end_time = 20e-6", "end_time = 1.0e-6");
    assert!(normal.contains("end_time = 1.0e-6"), "the impact's end time was not shortened");
    // The end in the scenario's text: a resumed run re-reads it from the checkpoint.
    let sc = parse_scenario(&normal, "normal.toml").expect("scenario");
    let want = serial_outputs(&sc);
    let parts = on_thread_ranks(3, |ex| {
        let mut s = Solver::new_on_ranks(sc.clone(), Box::new(ex));
        s.run(|s| s.clock.step < 15).expect("first part on ranks");
        assert!(!s.finished(), "the first part must stop before the end");
        let (rank, bounds) = s.rank_rows().expect("a run on ranks");
        let ck = s.checkpoint();
        let whole = ck.to_bytes();
        (ck.part(bounds, rank).to_bytes(), whole)
    });
    let whole = &parts[0].1;
    let read = |b: &[u8]| CheckpointPart::from_bytes(b, "checkpoint_r.bin").expect("part");
    let all: Vec<CheckpointPart> = parts.iter().map(|p| read(&p.0)).collect();
    assert!(all.iter().all(|p| p.pieces == 3 && !p.rows.is_empty()), "three parts of real rows");
    let joined = Checkpoint::join(all.clone(), "checkpoint parts").expect("the parts join");
    assert!(joined.to_bytes() == *whole, "the joined parts are not rank 0's checkpoint");
    let got = on_thread_ranks(2, |ex| {
        let ck = Checkpoint::join(all.clone(), "checkpoint parts").expect("the parts join");
        let mut s = Solver::from_checkpoint_on_ranks(ck, Box::new(ex)).expect("restore");
        s.run(|_| true).expect("resumed run on ranks");
        outputs(&s)
    });
    assert_serial_bits("resumed from parts on 2 ranks", &got, &want);
    let e = Checkpoint::join(all[..2].to_vec(), "out/normal/checkpoint_r*.bin").expect_err("a part missing");
    assert!(e.to_string().contains("out/normal/checkpoint_r*.bin") && e.to_string().contains("2 of 3"), "{e}");
    let mut later = Solver::new(sc);
    later.run(|s| s.clock.step < 16).expect("one step more");
    let bounds = [0, all[1].rows.start, all[2].rows.start, all[2].n_real];
    let mixed = vec![all[0].clone(), later.checkpoint().part(&bounds, 1), all[2].clone()];
    let e = Checkpoint::join(mixed, "parts").expect_err("parts of two steps");
    assert!(e.to_string().contains("step 16"), "{e}");
}

/// Every rank reports its rows and its halo under the last cut (`ExchangeStats`: the rows of
/// other ranks its lists name, `ranks::halo_rows`), the same on every rank: on 2 thread ranks of
/// the coarse normal impact, after the lists have been rebuilt during the run, each rank lists its
/// own rows only, exactly the serial run's rows there, and the reported halo is that of the
/// reported cut on the serial run's lists, and not empty.
#[test]
fn every_rank_lists_its_own_rows_and_reports_the_halo_of_its_cut() {
    use sph_core::ranks::halo_rows;
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/impact/normal.toml"))
        .expect("scenario")
        .replace("spacing = 0.65e-3", "spacing = 1.3e-3")
        .replace("spacing = 0.625e-3", "spacing = 1.25e-3")
        .replace("center = [0.0, 0.0, 5.0e-3]", "center = [0.0, 0.0, 5.6e-3]");
    let mut sc = parse_scenario(&text, "normal.toml").expect("scenario");
    sc.max_steps = Some(25);
    let mut serial = Solver::new(sc.clone());
    serial.run(|_| true).expect("serial run");
    let full = serial.neighbour_list().to_csr();
    let reports = on_thread_ranks(2, |ex| {
        let mut s = Solver::new_on_ranks(sc.clone(), Box::new(ex));
        s.run(|_| true).expect("run on ranks");
        assert!(s.counters.rebuilds > 1, "no rebuild during the run");
        let (rank, bounds) = s.rank_rows().expect("two ranks");
        let (offsets, entries) = s.neighbour_list().to_csr();
        for i in 0..s.particles.n_real {
            let own = (bounds[rank]..bounds[rank + 1]).contains(&i);
            let want = if own { &full.1[full.0[i]..full.0[i + 1]] } else { &[][..] };
            assert_eq!(&entries[offsets[i]..offsets[i + 1]], want, "rank {rank}, row {i}");
        }
        let stats = s.exchange_stats().expect("two ranks");
        assert_eq!(stats.rows, bounds.windows(2).map(|b| b[1] - b[0]).collect::<Vec<_>>());
        assert!(stats.halo.iter().all(|&h| h > 0));
        assert!(stats.own_lists);
        (bounds.to_vec(), stats.halo)
    });
    assert_eq!(reports[0], reports[1], "the ranks disagree on the cut or its halo");
    let (bounds, halo) = &reports[0];
    assert_eq!(halo, &halo_rows(serial.neighbour_list(), bounds, serial.particles.n_real));
}

/// Velocity probes on 2 and 3 ranks holding halos from the setup: one at the bar's foot (the
/// rows of one rank) and one along its whole axis (members on every rank); every rank records
/// the serial run's `probes.csv` byte for byte, a record after every step, and the state gathered
/// on rank 0 has the serial bits.
#[test]
fn probes_on_ranks_holding_halos_record_the_serial_means() {
    let [taylor, _] = bar_and_coarse_impact();
    let probes =
        [("foot", "[-1e-3, -1e-3, 0.0]", "[1e-3, 1e-3, 1e-3]"), ("axis", "[-1e-3, -1e-3, 0.0]", "[1e-3, 1e-3, 1.0]")]
            .map(|(name, min, max)| {
                format!(
            "[[probe]]\nname = \"{name}\"\nbody = \"bar\"\nregion = {{ type = \"box\", min = {min}, max = {max} }}\n"
        )
            })
            .concat();
    let mut sc = parse_scenario(&format!("{taylor}\n{probes}"), "taylor.toml").expect("scenario with probes");
    (sc.max_steps, sc.energy_every) = (Some(20), 0.0);
    let mut serial = Solver::new(sc.clone());
    serial.run(|_| true).expect("serial run");
    let want_probes = probes_csv(&serial.probes);
    let (records, n) = (serial.probes[1].records.len(), serial.n_particles());
    assert!(records > 20, "{records} records of 20 steps");
    for ranks in [2, 3] {
        let got = on_thread_ranks(ranks, |ex| {
            let mut s = Solver::new_on_ranks_with_halos(sc.clone(), Box::new(ex));
            let on = s.holds_halo_only() && s.particles.n_real < n;
            s.run(|_| true).expect("run on ranks");
            let csv = probes_csv(&s.probes);
            let (r, bounds, _) = s.own_piece().expect("ranks");
            let axis_owned = s.probes[1].members.iter().filter(|&&g| (bounds[r]..bounds[r + 1]).contains(&g)).count();
            s.gather_on_first_rank();
            let whole = !s.holds_halo_only() && s.particles.n_real == n;
            (on && axis_owned > 0, csv, whole.then(|| outputs(&s)))
        });
        for (rank, (on, csv, _)) in got.iter().enumerate() {
            assert!(*on, "{ranks} ranks, rank {rank}: no halos in a scene with probes, or no axis member owned");
            assert!(*csv == want_probes, "{ranks} ranks, rank {rank}: probes.csv differs from the serial run's");
        }
        let got: Vec<_> = got.into_iter().filter_map(|g| g.2).collect();
        assert_eq!(got.len(), 1, "{ranks} ranks: ranks holding every row at the end");
        assert_serial_bits(&format!("probes on {ranks} ranks"), &got, &outputs(&serial));
    }
}
