//! Snapshots of a run on several ranks: every rank writes the piece of its own rows, rank 0 the
//! XDMF that joins them, and the pieces read back as the snapshot one process writes. The ranks
//! are threads of the test process (`sph_core::ranks::Threads`), so every build checks this.

use sph_core::ranks::{Exchange, Threads};
use sph_core::scenario::parse_scenario;
use sph_core::solver::Solver;
use sph_io::snapshot::{piece_name, snapshot_name, Column};
use sph_io::{list_snapshots, read_header, read_snapshot, SnapshotWriter, XDMF_NAME};
use std::path::{Path, PathBuf};
use std::sync::Barrier;

/// A strength block hit by a fluid drop, with snapshots every 2e-7 s (about 350 particles).
const SCENE: &str = r#"
name = "pieces"
end_time = 8.0e-7
[[material]]
name = "iron"
eos = { type = "mie_gruneisen", rho0 = 7890.0, c0 = 3630.0, s = 1.8, gamma0 = 1.81 }
strength = { type = "elastic_perfectly_plastic", shear_modulus = 80e9, yield_stress = 300e6 }
[[material]]
name = "water"
eos = { type = "mie_gruneisen", rho0 = 1000.0, c0 = 1480.0, s = 1.92, gamma0 = 0.1 }
[[body]]
name = "plate"
material = "iron"
shape = { type = "box", min = [-2e-3, -2e-3, -1e-3], max = [2e-3, 2e-3, 0.0] }
spacing = 0.5e-3
[[body]]
name = "drop"
material = "water"
shape = { type = "sphere", center = [0.3e-3, 0.1e-3, 1.3e-3], radius = 1.0e-3 }
spacing = 0.5e-3
velocity = [150.0, -80.0, -2000.0]
[output]
every = 2.0e-7
"#;

fn scenario() -> sph_core::scenario::Scenario {
    parse_scenario(SCENE, "pieces.toml").expect("valid scenario")
}

fn tmp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sph-io-pieces-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Run the scene in one process, writing snapshots as `sph run` does; returns the snapshot times.
fn run_serial(dir: &Path) -> Vec<f64> {
    let mut s = Solver::new(scenario());
    let mut w = SnapshotWriter::new(dir, s.scenario.snapshot_every).unwrap();
    w.maybe_write(&s).unwrap();
    while !s.finished() {
        s.step().unwrap();
        w.maybe_write(&s).unwrap();
    }
    w.finish(&s).unwrap();
    w.times()
}

/// Run the scene on `ranks` ranks (threads of this process), each writing its pieces; rank 0's
/// writer is made (and has cleared the directory) before the others'. Returns every rank's row
/// bounds at each snapshot, as rank 0 saw them.
fn run_on_ranks(dir: &Path, ranks: usize) -> Vec<Vec<usize>> {
    let created = Barrier::new(ranks);
    let (created, sc) = (&created, scenario());
    std::thread::scope(|scope| {
        let runs: Vec<_> = Threads::group(ranks)
            .into_iter()
            .map(|ex| {
                let sc = sc.clone();
                scope.spawn(move || {
                    let rank = ex.rank();
                    let mut s = Solver::new_on_ranks(sc, Box::new(ex));
                    let every = s.scenario.snapshot_every;
                    let zero = (rank == 0).then(|| SnapshotWriter::on_rank(dir, every, 0, false, &s).unwrap());
                    created.wait();
                    let mut w = zero.unwrap_or_else(|| SnapshotWriter::on_rank(dir, every, rank, false, &s).unwrap());
                    let mut bounds = Vec::new();
                    let mut write = |w: &mut SnapshotWriter, s: &Solver, last: bool| {
                        let wrote = if last { Some(w.finish(s).unwrap()) } else { w.maybe_write(s).unwrap() };
                        if wrote.is_some() && bounds.len() < w.len() {
                            bounds.push(s.rank_rows().expect("a run on ranks").1.to_vec());
                        }
                    };
                    write(&mut w, &s, false);
                    while !s.finished() {
                        s.step().unwrap();
                        write(&mut w, &s, false);
                    }
                    write(&mut w, &s, true);
                    bounds
                })
            })
            .collect();
        runs.into_iter().map(|r| r.join().expect("a rank panicked")).next().unwrap()
    })
}

fn bits(c: &Column) -> Vec<u64> {
    match c {
        Column::F64 { data, .. } => data.iter().map(|v| v.to_bits()).collect(),
        Column::U32(d) => d.iter().map(|&v| u64::from(v)).collect(),
    }
}

/// The XDMF of a run in pieces: per snapshot a spatial collection of one uniform grid per piece,
/// each naming its own file with that file's particle count; returns the pieces per snapshot.
fn xdmf_pieces(dir: &Path) -> Vec<Vec<(String, usize)>> {
    let text = std::fs::read_to_string(dir.join(XDMF_NAME)).unwrap();
    let opt = roxmltree::ParsingOptions { allow_dtd: true, ..Default::default() };
    let doc = roxmltree::Document::parse_with_options(&text, opt).expect("well-formed XML");
    let series = doc.descendants().find(|n| n.attribute("CollectionType") == Some("Temporal")).expect("series");
    let mut out = Vec::new();
    for snap in series.children().filter(|n| n.has_tag_name("Grid")) {
        assert_eq!(snap.attribute("CollectionType"), Some("Spatial"), "a snapshot in pieces");
        assert!(snap.children().any(|c| c.has_tag_name("Time")), "the collection carries the time");
        let mut pieces = Vec::new();
        for g in snap.children().filter(|n| n.has_tag_name("Grid")) {
            assert_eq!(g.attribute("GridType"), Some("Uniform"));
            let topo = g.children().find(|c| c.has_tag_name("Topology")).expect("Topology");
            let n: usize = topo.attribute("NumberOfElements").unwrap().parse().unwrap();
            let items: Vec<&str> =
                g.descendants().filter(|d| d.has_tag_name("DataItem")).map(|d| d.text().unwrap()).collect();
            let file = items[0].split_once(':').unwrap().0.to_string();
            assert!(items.iter().all(|i| i.starts_with(&format!("{file}:/"))), "a piece's grid reads its own file");
            let h = hdf5::File::open(dir.join(&file)).unwrap();
            for d in g.descendants().filter(|d| d.has_tag_name("DataItem")) {
                let dims: usize =
                    d.attribute("Dimensions").unwrap().split_whitespace().next().unwrap().parse().unwrap();
                let name = d.text().unwrap().split_once(":/").unwrap().1;
                assert_eq!(dims, h.dataset(name).unwrap().shape()[0], "{file}:/{name}");
            }
            pieces.push((file, n));
        }
        out.push(pieces);
    }
    out
}

/// On 3 ranks every snapshot is 3 pieces (no whole file), each of its rank's rows with their global
/// ids; read back, each snapshot is the serial run's bit for bit; the XDMF joins the pieces.
#[test]
fn snapshots_on_ranks_are_pieces_that_read_back_as_the_serial_snapshot() {
    let (serial, ranked) = (tmp_dir("serial"), tmp_dir("ranks"));
    let times = run_serial(&serial);
    let bounds = run_on_ranks(&ranked, 3);
    assert!(times.len() >= 4, "several snapshots: {times:?}");
    let (a, b) = (list_snapshots(&serial).unwrap(), list_snapshots(&ranked).unwrap());
    assert_eq!(a.len(), b.len());
    assert_eq!(bounds.len(), b.len());
    let joined = xdmf_pieces(&ranked);
    assert_eq!(joined.len(), b.len());
    for (k, (fa, fb)) in a.iter().zip(&b).enumerate() {
        assert!(!ranked.join(snapshot_name(k)).exists(), "no whole file on ranks");
        assert_eq!(fb.file_name().unwrap().to_str().unwrap(), piece_name(k, 0));
        for r in 0..3 {
            let path = ranked.join(piece_name(k, r));
            let h = read_header(&path).unwrap();
            let rows = bounds[k][r]..bounds[k][r + 1];
            assert!(!rows.is_empty(), "snapshot {k}: rank {r} owns rows");
            assert_eq!((h.pieces, h.n, h.n_total), (3, rows.len(), bounds[k][3]), "{}", path.display());
            let ids = hdf5::File::open(&path).unwrap().dataset("particle_id").unwrap().read_raw::<u32>().unwrap();
            assert_eq!(ids, rows.clone().map(|i| i as u32).collect::<Vec<_>>(), "{}", path.display());
            assert_eq!(joined[k][r], (piece_name(k, r), rows.len()), "XDMF piece {r} of snapshot {k}");
        }
        let (sa, sb) = (read_snapshot(fa).unwrap(), read_snapshot(fb).unwrap());
        assert_eq!((sa.time, sa.step, sa.n), (sb.time, sb.step, sb.n), "snapshot {k}");
        assert_eq!(sa.time, times[k]);
        assert_eq!(sa.columns.keys().collect::<Vec<_>>(), sb.columns.keys().collect::<Vec<_>>());
        for (name, col) in &sa.columns {
            assert_eq!(bits(col), bits(&sb.columns[name]), "snapshot {k}, {name}");
        }
        // Any piece names the whole snapshot.
        assert_eq!(read_snapshot(&ranked.join(piece_name(k, 2))).unwrap().columns, sb.columns);
    }
    let _ = (std::fs::remove_dir_all(&serial), std::fs::remove_dir_all(&ranked));
}

/// A run resumed from a state between snapshots keeps the earlier snapshots in pieces with every
/// piece present and removes the rest; a snapshot that lost a piece, and every later one, is
/// removed; the XDMF lists what is kept.
#[test]
fn resume_keeps_whole_sets_of_pieces() {
    let dir = tmp_dir("resume");
    run_on_ranks(&dir, 2);
    let all: Vec<f64> = list_snapshots(&dir).unwrap().iter().map(|p| read_header(p).unwrap().time).collect();
    assert!(all.len() >= 4);
    let mut s = Solver::new(scenario());
    while s.clock.time < all[2] {
        s.step().unwrap();
    }
    let w = SnapshotWriter::resume(&dir, s.scenario.snapshot_every, &s).unwrap();
    assert_eq!(w.times(), all[..3].to_vec());
    assert_eq!(xdmf_pieces(&dir).len(), 3);
    assert!(!dir.join(piece_name(3, 0)).exists() && !dir.join(piece_name(3, 1)).exists());
    std::fs::remove_file(dir.join(piece_name(1, 1))).unwrap();
    let w = SnapshotWriter::resume(&dir, s.scenario.snapshot_every, &s).unwrap();
    assert_eq!(w.times(), all[..1].to_vec());
    assert!(!dir.join(piece_name(1, 0)).exists() && !dir.join(piece_name(2, 1)).exists());
    assert_eq!(xdmf_pieces(&dir).len(), 1);
    assert!(w.next_time().unwrap() > all[0]);
    let _ = std::fs::remove_dir_all(&dir);
}
