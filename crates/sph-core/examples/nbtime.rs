use kiddo::SquaredEuclidean;
use rayon::prelude::*;
use std::time::Instant;
fn main() {
    let dx = 0.65e-3;
    let mut pts: Vec<[f64; 3]> = Vec::new();
    for i in 0..62 {
        for j in 0..62 {
            for k in 0..6 {
                pts.push([i as f64 * dx, j as f64 * dx, k as f64 * dx]);
            }
        }
    }
    let r = 3.87 * dx;
    let t = Instant::now();
    let tree: kiddo::immutable::float::kdtree::ImmutableKdTree<f64, u32, 3, 32> =
        kiddo::immutable::float::kdtree::ImmutableKdTree::new_from_slice(&pts);
    let tb = t.elapsed().as_secs_f64();
    let c: usize = pts.par_iter().map(|q| tree.within_unsorted::<SquaredEuclidean>(q, r * r).len()).sum();
    println!("immutable: build {tb:.4} total {:.3} s, {c}", t.elapsed().as_secs_f64());
    let t = Instant::now();
    let mut mt: kiddo::float::kdtree::KdTree<f64, u32, 3, 32, u32> =
        kiddo::float::kdtree::KdTree::with_capacity(pts.len());
    for (i, p) in pts.iter().enumerate() {
        mt.add(p, i as u32);
    }
    let tb = t.elapsed().as_secs_f64();
    let c: usize = pts.par_iter().map(|q| mt.within_unsorted::<SquaredEuclidean>(q, r * r).len()).sum();
    println!("mutable: build {tb:.4} total {:.3} s, {c}", t.elapsed().as_secs_f64());
    let x: Vec<sph_core::math::Vec3> = pts.iter().map(|p| sph_core::math::Vec3::new(p[0], p[1], p[2])).collect();
    let h: Vec<f64> = (0..x.len()).map(|i| 1.5 * dx * (1.0 + 1e-3 * (i % 7) as f64)).collect();
    for _ in 0..10 {
        let t = Instant::now();
        let nl = sph_core::neighbors::build(&x, &h, x.len(), 2.0, 0.87 * dx);
        println!("build: {:.3} s {}", t.elapsed().as_secs_f64(), nl.pairs());
    }
    let t = Instant::now();
    let rows: Vec<Vec<u32>> = pts
        .par_iter()
        .enumerate()
        .map(|(i, q)| {
            let mut row: Vec<u32> = tree
                .within_unsorted::<SquaredEuclidean>(q, r * r)
                .into_iter()
                .filter(|nb| nb.item as usize != i)
                .map(|nb| nb.item)
                .collect();
            row.sort_unstable();
            row
        })
        .collect();
    println!("rows: {:.3} s {}", t.elapsed().as_secs_f64(), rows.len());
}
#[allow(dead_code)]
fn unused() {}
