//! Run a few steps of the benchmark cube (`benches/scene.rs`) and print where the time goes and
//! the peak memory: `cargo run --release -p sph-core --example bench_report -- N STEPS THREADS`.
//! Prints one line of JSON: particles, steps, rebuilds, wall seconds per step, the stage seconds,
//! the neighbour fraction, pair interactions per second (pair pass and whole step), the neighbour
//! list's heap bytes per particle and the peak resident set (`VmHWM`) in bytes per particle after
//! the setup and after the steps.

#[path = "../../../benches/scene.rs"]
mod scene;

use std::time::Instant;

/// Peak resident set size of this process (bytes), from /proc/self/status.
fn vm_hwm() -> u64 {
    let s = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    s.lines()
        .find(|l| l.starts_with("VmHWM:"))
        .and_then(|l| l.split_whitespace().nth(1))
        .and_then(|k| k.parse::<u64>().ok())
        .map_or(0, |k| k * 1024)
}

fn main() {
    let args: Vec<usize> = std::env::args().skip(1).map(|a| a.parse().expect("N STEPS THREADS")).collect();
    let (n, steps, threads) = (
        args.first().copied().unwrap_or(100_000),
        args.get(1).copied().unwrap_or(20),
        args.get(2).copied().unwrap_or(2),
    );
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("pool");
    pool.install(|| {
        let t0 = Instant::now();
        let mut s = scene::cube(n);
        let setup = t0.elapsed().as_secs_f64();
        let hwm_setup = vm_hwm();
        let (timers0, pairs0, rebuilds0) = (s.timers, s.pair_interactions, s.rebuilds);
        let t1 = Instant::now();
        for _ in 0..steps {
            s.step().expect("stable");
        }
        let wall = t1.elapsed().as_secs_f64();
        let np = s.n_particles() as f64;
        let t = s.timers;
        let nb = t.neighbours - timers0.neighbours;
        let pass = t.force_pass - timers0.force_pass;
        let pairs = (s.pair_interactions - pairs0) as f64;
        println!(
            "{{\"particles\": {}, \"threads\": {threads}, \"steps\": {steps}, \"rebuilds\": {}, \"setup_seconds\": {setup:.3}, \
             \"seconds_per_step\": {:.5}, \"neighbours_seconds\": {nb:.4}, \"pass_seconds\": {pass:.4}, \
             \"neighbour_fraction\": {:.4}, \"pairs_per_second_pass\": {:.4e}, \"pairs_per_second_step\": {:.4e}, \
             \"pairs_per_particle\": {:.1}, \"list_entries_per_particle\": {:.1}, \"list_bytes_per_particle\": {:.1}, \
             \"peak_rss_bytes_per_particle_setup\": {:.1}, \"peak_rss_bytes_per_particle\": {:.1}}}",
            s.n_particles(),
            s.rebuilds - rebuilds0,
            wall / steps as f64,
            nb / wall,
            pairs / pass,
            pairs / wall,
            pairs / steps as f64 / np,
            s.neighbour_list().pairs() as f64 / np,
            s.neighbour_list().heap_bytes() as f64 / np,
            hwm_setup as f64 / np,
            vm_hwm() as f64 / np,
        );
    });
}
