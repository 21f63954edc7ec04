//! The searches against the brute force.

use super::*;

const SEARCHES: [NeighbourSearch; 2] = [NeighbourSearch::CellGrid, NeighbourSearch::KdTree];

fn rng(seed: &mut u64) -> Real {
    *seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
    (*seed >> 11) as Real / (1u64 << 53) as Real
}

/// Compare with brute force on irregular, clustered point sets with duplicated coordinates,
/// points on a line and non-uniform h (kiddo, the former search, once returned wrong indices
/// for such inputs).
#[test]
fn kd_tree_equals_brute_force_on_irregular_points() {
    let mut seed = 7;
    for trial in 0..6 {
        let n = 300 + 250 * trial;
        let mut x: Vec<Vec3> = (0..n)
            .map(|k| {
                let c = if k % 3 == 0 { 5.0 } else { 0.0 }; // two clusters
                Vec3::new(rng(&mut seed) * 2.0 + c, rng(&mut seed) * 0.5, rng(&mut seed) * 3.0)
            })
            .collect();
        // Exact duplicates and points on a line stress the tree's splits.
        x[1] = x[0];
        for k in 0..20 {
            x[10 + k] = Vec3::new(0.01 * k as Real, 0.2, 0.2);
        }
        let h: Vec<Real> =
            (0..n).map(|k| if trial % 2 == 0 { 0.15 } else { 0.08 + 0.1 * rng(&mut seed) + 0.0 * k as Real }).collect();
        let rows = n - n / 5; // the last fifth plays the ghosts
        let b = brute_force(&x, &h, rows, 2.0, 0.02).to_csr();
        for search in SEARCHES {
            let a = build_with(search, &x, &h, rows, 2.0, 0.02).to_csr();
            assert_eq!(a.0, b.0, "trial {trial}, {search:?}");
            assert_eq!(a.1, b.1, "trial {trial}, {search:?}");
        }
    }
}

/// Far outliers (which coarsen the grid to keep it small), points exactly on cell faces and a
/// wide spread of h, across several storage chunks.
#[test]
fn grid_equals_brute_force_with_outliers_and_many_chunks() {
    let mut seed = 11;
    let side = 14;
    let mut x: Vec<Vec3> = (0..side * side * side)
        .map(|k| Vec3::new((k % side) as Real, ((k / side) % side) as Real, (k / (side * side)) as Real) * 0.1)
        .collect();
    x.push(Vec3::new(1e4, -3e3, 0.5));
    x.push(Vec3::new(-2e4, 0.0, 7e3));
    let n = x.len();
    let h: Vec<Real> = (0..n).map(|_| 0.05 + 0.2 * rng(&mut seed)).collect();
    let rows = n - 300;
    let (a, b) = (build(&x, &h, rows, 2.0, 0.01).to_csr(), brute_force(&x, &h, rows, 2.0, 0.01).to_csr());
    assert!(rows > 2 * CHUNK_ROWS);
    assert_eq!(a.0, b.0);
    assert_eq!(a.1, b.1);
    let k = build_with(NeighbourSearch::KdTree, &x, &h, rows, 2.0, 0.01).to_csr();
    assert_eq!(k.0, b.0);
    assert_eq!(k.1, b.1);
}

/// The kd-tree search on its own (kiddo once returned wrong indices): random uniform points,
/// tight clusters with more identical points than a leaf bucket holds, far outliers, pairs at
/// exactly the search radius on a lattice, unequal h (ghost rows with larger h than their
/// real neighbours), several chunks; a non-finite point lists nothing and is listed nowhere.
#[test]
fn kd_tree_equals_brute_force_on_random_clustered_and_outlying_points() {
    let mut seed = 23;
    for trial in 0..5 {
        let n = 2600 + 150 * trial;
        let mut x: Vec<Vec3> = (0..n)
            .map(|k| match k % 4 {
                // Uniform in a slab.
                0 => Vec3::new(rng(&mut seed) * 3.0, rng(&mut seed) * 0.6, rng(&mut seed) * 1.5),
                // A tight cluster.
                1 => Vec3::new(1.0, 0.3, 0.7) + Vec3::new(rng(&mut seed), rng(&mut seed), rng(&mut seed)) * 0.02,
                // A lattice of spacing 1/8 (exact in binary): many pairs at exactly the
                // lattice distances.
                2 => Vec3::new((k / 4 % 13) as Real, (k / 52 % 7) as Real, (k / 364) as Real) * 0.125,
                // A second, loose cluster far away.
                _ => Vec3::new(40.0, -7.0, 3.0) + Vec3::new(rng(&mut seed), rng(&mut seed), rng(&mut seed)),
            })
            .collect();
        // More identical points than a bucket, and far outliers.
        for k in 0..(3 * kd_tree::BUCKET) {
            x[100 + 4 * k] = Vec3::new(0.5, 0.25, 0.5);
        }
        x[7] = Vec3::new(1e5, 2e4, -3e4);
        x[n - 1] = Vec3::new(-8e3, 0.0, 1e6);
        x[n - 2] = x[n - 1] + Vec3::new(0.05, 0.0, 0.0);
        let h: Vec<Real> = (0..n)
            .map(|k| match trial {
                0 => 0.05,
                // Half a lattice step, no skin: the radius is exactly one lattice step.
                1 => 0.0625,
                _ => 0.02 + 0.08 * rng(&mut seed) + if k >= n - 400 { 0.05 } else { 0.0 },
            })
            .collect();
        let skin = if trial == 1 { 0.0 } else { 0.01 };
        let rows = n - 400;
        let b = brute_force(&x, &h, rows, 2.0, skin).to_csr();
        let k = build_with(NeighbourSearch::KdTree, &x, &h, rows, 2.0, skin).to_csr();
        assert!(b.1.len() > 10 * rows, "trial {trial}: too few pairs to mean anything");
        assert_eq!(k.0, b.0, "trial {trial}");
        assert_eq!(k.1, b.1, "trial {trial}");
    }
    // Non-finite points and reuse of a list built by the other search.
    let mut x: Vec<Vec3> = (0..500).map(|_| Vec3::new(rng(&mut seed), rng(&mut seed), rng(&mut seed))).collect();
    x[3] = Vec3::new(Real::NAN, 0.5, 0.5);
    x[499] = Vec3::new(0.5, Real::INFINITY, 0.5);
    let h: Vec<Real> = (0..500).map(|_| 0.05 + 0.05 * rng(&mut seed)).collect();
    let b = brute_force(&x, &h, 450, 2.0, 0.01).to_csr();
    let mut nl = build(&x[..300], &h[..300], 300, 2.0, 0.01);
    nl.rebuild_kd_tree(&x, &h, 450, 2.0, 0.01);
    let k = nl.to_csr();
    assert!(nl.row(3).is_empty());
    assert_eq!(nl.pairs(), b.1.len());
    assert_eq!(k.0, b.0);
    assert_eq!(k.1, b.1);
}

/// A list built for some rows only (a rank's own rows) has exactly the full list's rows there and
/// empty rows elsewhere, with uniform and unequal radii (the one-sided pairs that points outside
/// the rows, ghosts included, add to them), with either search.
#[test]
fn rows_built_alone_are_the_full_lists_rows() {
    let mut seed = 11;
    for trial in 0..4 {
        let n = 600 + 200 * trial;
        let x: Vec<Vec3> =
            (0..n).map(|_| Vec3::new(rng(&mut seed) * 3.0, rng(&mut seed) * 0.6, rng(&mut seed) * 2.0)).collect();
        // Unequal radii on odd trials, wide enough that many pairs are one-sided.
        let h: Vec<Real> = (0..n).map(|_| if trial % 2 == 0 { 0.1 } else { 0.05 + 0.12 * rng(&mut seed) }).collect();
        let rows = n - n / 6; // the rest plays the ghosts
        let (full_offsets, full) = brute_force(&x, &h, rows, 2.0, 0.02).to_csr();
        let mut one_sided = 0;
        for own in [0..rows / 3, rows / 3..rows / 2, rows / 2..rows, 0..0, 7..8] {
            for search in SEARCHES {
                let mut nl = NeighbourList::default();
                nl.rebuild_rows(search, &x, &h, (rows, own.clone()), 2.0, 0.02);
                assert_eq!(nl.rows(), rows);
                for i in 0..rows {
                    let want = if own.contains(&i) { &full[full_offsets[i]..full_offsets[i + 1]] } else { &[][..] };
                    assert_eq!(nl.row(i), want, "trial {trial}, rows {own:?}, row {i}, {search:?}");
                }
            }
            // How many of those rows' entries only the other side's radius reaches (the test
            // must exercise them).
            for i in own.clone() {
                let r = |k: usize| 2.0 * h[k] + 0.02;
                one_sided += full[full_offsets[i]..full_offsets[i + 1]]
                    .iter()
                    .filter(|&&j| (x[i] - x[j as usize]).norm() >= r(i) && !own.contains(&(j as usize)))
                    .count();
            }
        }
        assert_eq!(one_sided > 0, trial % 2 == 1, "trial {trial}: one-sided pairs from outside the rows: {one_sided}");
    }
}
