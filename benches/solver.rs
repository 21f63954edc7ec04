//! Criterion benchmarks (`cargo bench -p sph-core --bench solver`, about 8 minutes on 2 cores):
//!
//! - `kernel/*`: the cubic spline and Wendland C2 `W` and `dW/dr`, 1000 radii per iteration;
//! - `neighbours/kdtree_build/N/T`: kiddo's immutable kd-tree over the bench cube's positions;
//! - `neighbours/rebuild/N/T`: a whole neighbour-list rebuild with the cell grid (the default
//!   search: grid, queries, sorted CSR rows, symmetrisation for unequal `h`) into the reused
//!   buffers, for the cube and for the normal impact's initial state (Benz variable `h`, 25,240
//!   particles);
//! - `neighbours/rebuild_kd_tree/N/T`: the same rebuild, the same list, with kiddo's kd-tree
//!   (`[sph] neighbour_search = "kd_tree"`);
//! - `pair_pass/N/T`: the fused solid right-hand side (density rate, velocity gradient, momentum,
//!   energy, viscosity), throughput in pair interactions (directed pairs inside the support);
//! - `step/N/T`: one whole step (kick-drift-kick, one evaluation, rebuilds when the skin is used
//!   up, so amortised over the rebuilds of the run), N = 10^4, 10^5, 10^6.
//!
//! N is the particle count (a cube of side `round(N^(1/3))`, see `benches/scene.rs`), T the
//! number of threads of a local rayon pool. Figures and the machine are in docs/performance.md.

#[path = "scene.rs"]
mod scene;

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion, SamplingMode, Throughput};
use kiddo::immutable::float::kdtree::ImmutableKdTree;
use sph_core::kernel::{CubicSpline, Kernel, WendlandC2};
use sph_core::neighbors::NeighbourList;
use sph_core::scenario::parse_scenario_file;
use sph_core::solver::Solver;
use std::path::Path;
use std::time::Duration;

const THREADS: [usize; 2] = [1, 2];

/// A named scene, built lazily (only when a benchmark that needs it is selected).
type LazyScene = (String, Option<Solver>, Box<dyn Fn() -> Solver>);

fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("thread pool")
}

fn shipped(rel: &str) -> Solver {
    let f = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").join(rel);
    Solver::new(parse_scenario_file(&f).expect("shipped scenario"))
}

fn kernels(c: &mut Criterion) {
    let r: Vec<f64> = (0..1000).map(|k| k as f64 * 2.0e-3 / 1000.0).collect();
    let mut g = c.benchmark_group("kernel");
    g.throughput(Throughput::Elements(r.len() as u64));
    g.bench_function("cubic_spline_dw_dr", |b| {
        b.iter(|| r.iter().map(|&x| CubicSpline::dw_dr(black_box(x), 1e-3)).sum::<f64>())
    });
    g.bench_function("cubic_spline_w", |b| {
        b.iter(|| r.iter().map(|&x| CubicSpline::w(black_box(x), 1e-3)).sum::<f64>())
    });
    g.bench_function("wendland_c2_dw_dr", |b| {
        b.iter(|| r.iter().map(|&x| WendlandC2::dw_dr(black_box(x), 1e-3)).sum::<f64>())
    });
    g.finish();
}

/// Positions and smoothing lengths of a solver as the rebuild sees them, with its list radius.
fn build_input(s: &Solver) -> (Vec<sph_core::math::Vec3>, Vec<f64>, usize, f64, f64) {
    let p = &s.particles;
    let sc = &s.scenario;
    let headroom = if sc.smoothing.scheme == sph_core::scenario::SmoothingScheme::Constant {
        0.0
    } else {
        sph_core::solver::H_HEADROOM
    };
    let support = sc.kernel.support() * (1.0 + headroom);
    let h_min = p.h[..p.n_real].iter().cloned().fold(f64::INFINITY, f64::min);
    let skin = sc.skin_fraction * sc.kernel.support() * h_min;
    (p.x.clone(), p.h.clone(), p.n_real, support, skin)
}

fn neighbours(c: &mut Criterion) {
    let mut g = c.benchmark_group("neighbours");
    g.sample_size(10).warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(4));
    let mut scenes: Vec<LazyScene> = vec![
        ("10000".into(), None, Box::new(|| scene::cube(10_000))),
        ("100000".into(), None, Box::new(|| scene::cube(100_000))),
        ("impact_normal".into(), None, Box::new(|| shipped("scenarios/impact/normal.toml"))),
    ];
    for (name, cached, make) in scenes.iter_mut() {
        for t in THREADS {
            let pool = pool(t);
            g.bench_function(BenchmarkId::new(format!("kdtree_build/{name}"), t), |b| {
                let s = cached.get_or_insert_with(&**make);
                let pts: Vec<[f64; 3]> = s.particles.x.iter().map(|p| [p.x, p.y, p.z]).collect();
                pool.install(|| b.iter(|| ImmutableKdTree::<f64, u32, 3, 32>::new_from_slice(black_box(&pts))))
            });
            g.bench_function(BenchmarkId::new(format!("rebuild/{name}"), t), |b| {
                let s = cached.get_or_insert_with(&**make);
                let (x, h, rows, support, skin) = build_input(s);
                let mut nl = NeighbourList::default();
                pool.install(|| b.iter(|| nl.rebuild(black_box(&x), &h, rows, support, skin)))
            });
            g.bench_function(BenchmarkId::new(format!("rebuild_kd_tree/{name}"), t), |b| {
                let s = cached.get_or_insert_with(&**make);
                let (x, h, rows, support, skin) = build_input(s);
                let mut nl = NeighbourList::default();
                pool.install(|| b.iter(|| nl.rebuild_kd_tree(black_box(&x), &h, rows, support, skin)))
            });
        }
    }
    g.finish();
}

fn pair_pass(c: &mut Criterion) {
    let mut g = c.benchmark_group("pair_pass");
    g.sample_size(10).warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(4));
    let mut scenes: Vec<(String, Box<dyn Fn() -> Solver>)> = vec![
        ("10000".into(), Box::new(|| scene::cube(10_000))),
        ("100000".into(), Box::new(|| scene::cube(100_000))),
        ("taylor_iron".into(), Box::new(|| shipped("scenarios/taylor/case07_iron.toml"))),
        ("impact_normal".into(), Box::new(|| shipped("scenarios/impact/normal.toml"))),
    ];
    for (name, make) in scenes.iter_mut() {
        let mut cached: Option<Solver> = None;
        for t in THREADS {
            let pool = pool(t);
            let s = cached.get_or_insert_with(|| {
                let mut s = make();
                // One step so that the velocity field and the stresses are in the rates.
                s.step().expect("stable");
                s
            });
            let pairs = s.pair_pass();
            g.throughput(Throughput::Elements(pairs));
            g.bench_function(BenchmarkId::new(name.as_str(), t), |b| pool.install(|| b.iter(|| s.pair_pass())));
        }
    }
    g.finish();
}

fn step(c: &mut Criterion) {
    let mut g = c.benchmark_group("step");
    g.sample_size(10).sampling_mode(SamplingMode::Flat).warm_up_time(Duration::from_secs(1));
    for n in [10_000, 100_000, 1_000_000] {
        g.measurement_time(Duration::from_secs(if n >= 1_000_000 { 30 } else { 8 }));
        g.throughput(Throughput::Elements(n as u64));
        for t in THREADS {
            let pool = pool(t);
            // Every thread count starts from the initial cube: the cube is compressed as it steps,
            // so a solver shared between the two would time the second on a denser state.
            let mut cached: Option<Solver> = None;
            g.bench_function(BenchmarkId::new(n.to_string(), t), |b| {
                let s = cached.get_or_insert_with(|| scene::cube(n));
                pool.install(|| b.iter(|| s.step().expect("stable")))
            });
        }
    }
    g.finish();
}

criterion_group!(benches, kernels, neighbours, pair_pass, step);
criterion_main!(benches);
