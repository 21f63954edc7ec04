//! A run on several ranks has the serial run's bits (docs/parallel.md): the ranks here are threads
//! of the test process (`sph_core::ranks::Threads`), so that every build checks it, with or without
//! MPI; scripts/test-mpi.sh checks the same with `mpirun`.

mod checkpoints;
mod end;
mod halos;
mod replicated;

use sph_core::output::{energy_csv, particles_csv};
use sph_core::probe::probes_csv;
use sph_core::ranks::{even_bounds, Exchange, Threads};
use sph_core::scenario::{parse_scenario, Scenario};
use sph_core::solver::checkpoint::{Checkpoint, CheckpointPart, CheckpointRows};
use sph_core::solver::Solver;

/// `rank` run on each of `ranks` ranks that are threads of this process ([`Threads`]), all at
/// once; their results in rank order.
fn on_thread_ranks<T: Send>(ranks: usize, rank: impl Fn(Threads) -> T + Sync) -> Vec<T> {
    std::thread::scope(|scope| {
        let runs: Vec<_> = Threads::group(ranks).into_iter().map(|ex| scope.spawn(|| rank(ex))).collect();
        runs.into_iter().map(|r| r.join().expect("rank thread")).collect()
    })
}

/// What a run on ranks must share with the serial run: particles.csv, energy.csv, the pair count
/// and the measures.
fn outputs(s: &Solver) -> Outputs {
    let measures = format!("{:?}\n{:?}", s.taylor_ratios(), s.impact_measures());
    (particles_csv(s), energy_csv(&s.history), s.counters.pair_interactions, measures)
}

/// `particles.csv`, `energy.csv`, the pairs evaluated and the measures (the Taylor ratios and
/// the impact's, each number in the shortest form that reads back to its bits).
type Outputs = (String, String, u64, String);

/// The [`outputs`] of `sc` run to its end in one process.
fn serial_outputs(sc: &Scenario) -> Outputs {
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

/// The iron Taylor bar (case 7, 30 steps) with each sum over the lists besides the pass: the
/// summation density, the kernel-gradient correction with XSPH, anisotropic smoothing; and with
/// the viscosity's limited reconstruction, whose lagged velocity gradients move with the rows and
/// come with the halo rows' pass outputs.
fn list_sum_variants() -> Vec<(&'static str, Scenario)> {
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
        ("limited reconstruction", text.replace("balsara = true,", "balsara = true, reconstruction = \"van_leer\",")),
    ];
    assert!(variants[3].1.contains("reconstruction"));
    let scene = |(what, text): (&'static str, String)| {
        let mut sc = parse_scenario(&text, "taylor.toml").unwrap_or_else(|e| panic!("{what}: {e}"));
        sc.max_steps = Some(30);
        (what, sc)
    };
    variants.into_iter().map(scene).collect()
}

/// Every rank's outputs `got` are the serial run's `want`; `what` names the run in the messages.
fn assert_serial_bits(what: &str, got: &[Outputs], want: &Outputs) {
    for (rank, g) in got.iter().enumerate() {
        assert!(g.0 == want.0, "{what}, rank {rank}: particles.csv differs");
        assert!(g.1 == want.1, "{what}, rank {rank}: energy.csv differs");
        assert_eq!(g.2, want.2, "{what}, rank {rank}: pairs");
        assert!(g.3 == want.3, "{what}, rank {rank}: the measures differ: {} against {}", g.3, want.3);
    }
}
