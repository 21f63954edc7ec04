//! Checkpoints on thread ranks: whole or in parts, resumed on any number of ranks with the
//! serial bits.

use super::*;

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

/// A run on ranks holding halos resumes from each rank's rows of the checkpoint alone
/// ([`CheckpointRows`], [`Solver::from_checkpoint_rows_on_ranks`]): from the parts of 2 ranks
/// holding halos on 3 ranks, each reading only the parts that hold its share of the rows, and
/// from a serial checkpoint on 2 ranks, each keeping its share of it. No rank lists its rows
/// among every row at the first rebuild (the candidates come from the ranks), and the runs end
/// with the serial bits: the iron Taylor bar (a wall, so ghost rows) from step 20 of 1.5 us, and
/// Grady-Kipp fragmentation (the coarse spall scene, whose flaws are drawn again from every
/// row's mass) from step 60 of 2 us, before the spall opens, and the normal impact at twice the
/// paper's spacing (two smoothing lengths: the Verlet skin is set by the smallest over every
/// rank's rows) from step 15 of 3 us.
#[test]
fn a_run_on_ranks_resumes_from_each_ranks_rows_of_the_checkpoint() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/");
    let bar = std::fs::read_to_string(format!("{root}taylor/case07_iron.toml"))
        .expect("scenario file")
        .replace("end_time = 60e-6", "end_time = 1.5e-06");
    assert!(bar.contains("end_time = 1.5e-06"), "the bar's end time was not shortened");
    let bar = parse_scenario(&bar, "taylor.toml").expect("scenario");
    // The ends in the scenarios' text: a resumed run re-reads it from the checkpoint.
    let spall = std::fs::read_to_string(format!("{root}verification/spall_grady_kipp_coarse.toml"))
        .expect("scenario file")
        .replace("end_time = 3.5e-06", "end_time = 2.0e-06");
    assert!(spall.contains("end_time = 2.0e-06"), "the spall's end time was not shortened");
    let spall = parse_scenario(&spall, "spall.toml").expect("scenario");
    let [_, normal] = bar_and_coarse_impact();
    let normal = normal.replace("end_time = 20e-6", "end_time = 3.0e-6");
    let normal = parse_scenario(&normal, "normal.toml").expect("scenario");
    let scenes = [("the bar", bar, 20), ("the spall", spall, 60), ("the coarse normal impact", normal, 15)];
    for (what, sc, step) in scenes {
        assert_resumes_from_rows(what, &sc, step);
    }
}

/// [`a_run_on_ranks_resumes_from_each_ranks_rows_of_the_checkpoint`] for `sc` stopped after `step`.
fn assert_resumes_from_rows(what: &str, sc: &Scenario, step: u64) {
    let want = serial_outputs(sc);
    let parts: Vec<Vec<u8>> = on_thread_ranks(2, |ex| {
        let mut s = Solver::new_on_ranks_with_halos(sc.clone(), Box::new(ex));
        s.run(|s| s.clock.step < step).expect("first part on ranks");
        assert!(!s.finished(), "{what}: the first part must stop before the end");
        s.checkpoint_part().expect("a run on ranks").to_bytes()
    });
    let parts: Vec<CheckpointPart> =
        parts.iter().map(|b| CheckpointPart::from_bytes(b, "checkpoint_r.bin").expect("part")).collect();
    let n = parts[0].n_real;
    let parts_rows: Vec<_> = parts.iter().map(|p| p.rows.clone()).collect();
    let resumed = |s: &mut Solver, read: usize| {
        let stats = s.exchange_stats().expect("several ranks");
        let first = (s.holds_halo_only(), s.particles.n_real < n, stats.listed_among < n, read);
        s.run(|_| true).expect("resumed run on ranks");
        s.replicate();
        (outputs(s), first)
    };
    let got = on_thread_ranks(3, |ex| {
        let share = CheckpointRows::share(n, 3, ex.rank());
        let read = CheckpointRows::parts_holding(&parts_rows, &share);
        let ckr = CheckpointRows::join(parts[read.clone()].to_vec(), share, "checkpoint parts").expect("rows");
        assert_eq!(ckr.step(), step);
        let mut s = Solver::from_checkpoint_rows_on_ranks(ckr, Box::new(ex)).expect("restore");
        resumed(&mut s, read.len())
    });
    let reads: Vec<_> = got.iter().map(|g| g.1 .3).collect();
    assert_eq!(reads, [1, 2, 1], "{what}: the parts read by each of 3 ranks from 2 parts");
    for (rank, g) in got.iter().enumerate() {
        assert!(g.1 .0 && g.1 .1 && g.1 .2, "{what}, rank {rank}: not its rows and their halo alone: {:?}", g.1);
    }
    let got: Vec<_> = got.into_iter().map(|g| g.0).collect();
    assert_serial_bits(&format!("{what}, resumed from each rank's rows of 2 halo parts on 3 ranks"), &got, &want);
    let mut serial = Solver::new(sc.clone());
    serial.run(|s| s.clock.step < step).expect("first part");
    let bytes = serial.checkpoint().to_bytes();
    let got = on_thread_ranks(2, |ex| {
        let ck = Checkpoint::from_bytes(&bytes, "checkpoint.bin").expect("checkpoint");
        let ckr = CheckpointRows::of_whole(ck, CheckpointRows::share(n, 2, ex.rank()));
        let mut s = Solver::from_checkpoint_rows_on_ranks(ckr, Box::new(ex)).expect("restore");
        resumed(&mut s, 1).0
    });
    assert_serial_bits(
        &format!("{what}, resumed from each rank's rows of a serial checkpoint on 2 ranks"),
        &got,
        &want,
    );
}

/// A rank given rows other than its share of the checkpoint fails, and so does every other rank
/// (a collective: none waits for it), each with a message: the rank that holds other rows names
/// them and its share, the others say that another rank failed.
#[test]
fn a_rank_given_other_rows_than_its_share_fails_on_every_rank() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/taylor/case07_iron.toml");
    let sc = parse_scenario(&std::fs::read_to_string(path).expect("scenario"), path).expect("scenario");
    let ck = Solver::new(sc).checkpoint();
    let n = ck.n_particles();
    let got = on_thread_ranks(2, |ex| {
        // Rank 1 takes rank 0's rows.
        let rows = CheckpointRows::share(n, 2, 0);
        let ckr = CheckpointRows::of_whole(ck.clone(), rows);
        Solver::from_checkpoint_rows_on_ranks(ckr, Box::new(ex)).err().map(|e| e.to_string())
    });
    let half = n / 2;
    let e1 = got[1].as_deref().expect("rank 1 fails");
    assert!(e1.contains(&format!("holds rows 0..{half}")) && e1.contains(&format!("share {half}..{n}")), "{e1}");
    let e0 = got[0].as_deref().expect("rank 0 fails too");
    assert!(e0.contains("another rank"), "{e0}");
}
