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
