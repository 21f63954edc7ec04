//! Criterion benchmarks: kernel evaluation, neighbour-list build, and one whole step of the iron
//! Taylor bar (4480 particles, ghosts and repulsive wall, Johnson-Cook). Run with
//! `cargo bench -p sph-core`; figures and the machine are in docs/performance.md.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use sph_core::kernel::{CubicSpline, Kernel, WendlandC2};
use sph_core::scenario::parse_scenario_file;
use sph_core::solver::Solver;
use std::path::Path;

fn taylor() -> Solver {
    let f = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/taylor/case07_iron.toml");
    Solver::new(parse_scenario_file(&f).expect("shipped scenario"))
}

fn kernels(c: &mut Criterion) {
    let r: Vec<f64> = (0..1000).map(|k| k as f64 * 2.0e-3 / 1000.0).collect();
    c.bench_function("cubic_spline dW/dr x1000", |b| {
        b.iter(|| r.iter().map(|&x| CubicSpline::dw_dr(black_box(x), 1e-3)).sum::<f64>())
    });
    c.bench_function("wendland_c2 dW/dr x1000", |b| {
        b.iter(|| r.iter().map(|&x| WendlandC2::dw_dr(black_box(x), 1e-3)).sum::<f64>())
    });
}

fn neighbours(c: &mut Criterion) {
    let s = taylor();
    let p = &s.particles;
    c.bench_function("kd-tree neighbour lists, Taylor bar", |b| {
        b.iter(|| sph_core::neighbors::build(black_box(&p.x), &p.h, p.n_real, 2.0, 0.15 * 2.0 * p.h[0]))
    });
}

fn step(c: &mut Criterion) {
    let mut s = taylor();
    let mut group = c.benchmark_group("step");
    group.sample_size(20);
    group.bench_function("iron Taylor bar, one step", |b| b.iter(|| s.step().expect("stable")));
    group.finish();
}

criterion_group!(benches, kernels, neighbours, step);
criterion_main!(benches);
