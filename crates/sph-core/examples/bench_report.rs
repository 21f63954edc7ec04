//! Run a few steps of the benchmark cube (`benches/scene.rs`) and print where the time goes and
//! the peak memory: `cargo run --release -p sph-core --example bench_report -- N STEPS THREADS` (or a scenario
//! file instead of N).
//! Prints one line of JSON: particles, steps, rebuilds, wall seconds per step, the stage seconds,
//! the neighbour fraction, pair interactions per second (pair pass and whole step), the neighbour
//! list's heap bytes per particle, the CPU seconds per step (all threads), the pair pass alone
//! (five passes on the final state) in pairs per wall second and per CPU second and the peak resident set (`VmHWM`) in bytes per particle after
//! the setup and after the steps.

#[path = "../../../benches/scene.rs"]
mod scene;

use std::time::Instant;

/// Peak resident set size of this process (bytes; 0 where the system does not say).
fn vm_hwm() -> u64 {
    sph_core::ranks::resident_bytes().map_or(0, |(_, peak)| peak)
}

/// CPU seconds of this process, all threads (user + system, from /proc/self/stat): less sensitive
/// than wall time to other jobs sharing the cores.
fn cpu_seconds() -> f64 {
    let s = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    let f: Vec<&str> = s.rsplit(')').next().unwrap_or("").split_whitespace().collect();
    let tick = |k: usize| f.get(k).and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.0);
    (tick(11) + tick(12)) / 100.0
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let scene_arg = args.first().cloned().unwrap_or_else(|| "100000".into());
    let num = |k: usize, d: usize| args.get(k).map_or(d, |a| a.parse().expect("N|FILE.toml STEPS THREADS"));
    let (steps, threads) = (num(1, 20), num(2, 2));
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("pool");
    pool.install(|| {
        let t0 = Instant::now();
        let mut s = if scene_arg.ends_with(".toml") {
            let sc = sph_core::scenario::parse_scenario_file(std::path::Path::new(&scene_arg)).expect("scenario");
            sph_core::solver::Solver::new(sc)
        } else {
            scene::cube(scene_arg.parse().expect("N|FILE.toml STEPS THREADS"))
        };
        let setup = t0.elapsed().as_secs_f64();
        let hwm_setup = vm_hwm();
        let (timers0, pairs0, rebuilds0) = (s.counters.timers, s.counters.pair_interactions, s.counters.rebuilds);
        let t1 = Instant::now();
        let c1 = cpu_seconds();
        for _ in 0..steps {
            s.step().expect("stable");
        }
        let wall = t1.elapsed().as_secs_f64();
        let cpu = cpu_seconds() - c1;
        // The pair pass alone, five times on the final state.
        let (t2, c2) = (Instant::now(), cpu_seconds());
        let pass_pairs: u64 = (0..5).map(|_| s.pair_pass()).sum();
        let (pass_wall, pass_cpu) = (t2.elapsed().as_secs_f64(), cpu_seconds() - c2);
        let np = s.n_particles() as f64;
        let t = s.counters.timers;
        let nb = t.neighbours - timers0.neighbours;
        let pass = t.force_pass - timers0.force_pass;
        let eos = t.eos_and_ghosts - timers0.eos_and_ghosts;
        let rates = t.rates - timers0.rates;
        let integrate = t.integrate - timers0.integrate;
        let pairs = (s.counters.pair_interactions - pairs0) as f64;
        println!(
            "{{\"particles\": {}, \"threads\": {threads}, \"steps\": {steps}, \"rebuilds\": {}, \"setup_seconds\": {setup:.3}, \
              \"seconds_per_step\": {:.5}, \"cpu_seconds_per_step\": {:.5}, \"neighbours_seconds\": {nb:.4}, \"pass_seconds\": {pass:.4}, \
             \"eos_and_ghosts_seconds\": {eos:.4}, \"rates_seconds\": {rates:.4}, \"integrate_seconds\": {integrate:.4}, \
             \"neighbour_fraction\": {:.4}, \"pairs_per_second_pass\": {:.4e}, \"pairs_per_second_step\": {:.4e}, \
             \"pass_alone_pairs_per_second\": {:.4e}, \"pass_alone_pairs_per_cpu_second\": {:.4e}, \
             \"pairs_per_particle\": {:.1}, \"list_entries_per_particle\": {:.1}, \"list_bytes_per_particle\": {:.1}, \
             \"peak_rss_bytes_per_particle_setup\": {:.1}, \"peak_rss_bytes_per_particle\": {:.1}}}",
            s.n_particles(),
            s.counters.rebuilds - rebuilds0,
            wall / steps as f64,
            cpu / steps as f64,
            nb / wall,
            pairs / pass,
            pairs / wall,
            pass_pairs as f64 / pass_wall,
            pass_pairs as f64 / pass_cpu,
            pairs / steps as f64 / np,
            s.neighbour_list().pairs() as f64 / np,
            s.neighbour_list().heap_bytes() as f64 / np,
            hwm_setup as f64 / np,
            vm_hwm() as f64 / np,
        );
    });
}
