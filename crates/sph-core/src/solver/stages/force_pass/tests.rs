//! The vectorised pair sums against the scalar loop, bit for bit, on a random-ish scene with
//! ghosts (unilateral and symmetry-plane), every term and both forms; and the dispatched
//! instruction sets against each other.

use super::batch::Rows;
use super::pass::{scalar_rows, PassInput, RowSums};
use crate::kernel::{CubicSpline, Kernel, WendlandC2};
use crate::math::{Mat3, Real, Sym3, Vec3};
use crate::neighbors::{self, NeighbourList};
use pulp::WithSimd;
use std::marker::PhantomData;

/// SplitMix64 in `[0, 1)`.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> Real {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as Real / (1u64 << 53) as Real
    }
    /// Uniform in `[-1, 1)`.
    fn sym(&mut self) -> Real {
        2.0 * self.next() - 1.0
    }
    fn sym3(&mut self, scale: Real) -> Sym3 {
        let mut c = || scale * self.sym();
        Sym3 { xx: c(), yy: c(), zz: c(), xy: c(), xz: c(), yz: c() }
    }
}

/// The columns of a scene: a jittered 7x7x7 lattice above the wall `z = 0`, its lowest layers
/// mirrored below as ghosts (half of them of a unilateral wall, half of a symmetry plane), random
/// velocities, densities, pressures of both signs (so that pairs across the wall are released),
/// stresses, diffusivities and Balsara weights; row 0 sits on top of row 1 (`r = 0`).
struct Scene {
    x: Vec<Vec3>,
    v: Vec<Vec3>,
    m: Vec<Real>,
    rho: Vec<Real>,
    h: Vec<Real>,
    c: Vec<Real>,
    p_rho2: Vec<Real>,
    sigma_rho2: Vec<Sym3>,
    e: Vec<Real>,
    q: Vec<Real>,
    balsara: Vec<Real>,
    /// Lagged velocity gradients for the limited reconstruction (read only when `recon`).
    grad_v: Vec<Mat3>,
    recon: bool,
    ghost_normal: Vec<Vec3>,
    own: Vec<Sym3>,
    n_real: usize,
    nl: NeighbourList,
}

fn scene() -> Scene {
    let (dp, mut rng) = (1e-3, Rng(7));
    let mut x = Vec::new();
    for i in 0..7 {
        for j in 0..7 {
            for k in 0..7 {
                let jitter = Vec3::new(rng.sym(), rng.sym(), rng.sym()) * (0.2 * dp);
                x.push(Vec3::new(i as Real, j as Real, k as Real + 0.5) * dp + jitter);
            }
        }
    }
    x[0] = x[1];
    let n_real = x.len();
    let parents: Vec<usize> = (0..n_real).filter(|&k| x[k].z < 2.5 * dp).collect();
    let mut ghost_normal = Vec::new();
    for (g, &k) in parents.iter().enumerate() {
        x.push(Vec3::new(x[k].x, x[k].y, -x[k].z));
        ghost_normal.push(if g % 2 == 0 { Vec3::z() } else { Vec3::zeros() });
    }
    let n_all = x.len();
    let mut col = |f: &mut dyn FnMut(&mut Rng) -> Real| (0..n_all).map(|_| f(&mut rng)).collect::<Vec<_>>();
    let h = col(&mut |r| dp * (1.25 + 0.1 * r.sym()));
    let m = col(&mut |r| 7.8e-6 * (1.0 + 0.1 * r.sym()));
    let rho = col(&mut |r| 7800.0 * (1.0 + 0.05 * r.sym()));
    let c = col(&mut |r| 4000.0 * (1.0 + 0.1 * r.sym()));
    let p_rho2 = col(&mut |r| 1e9 * r.sym() / (7800.0 * 7800.0));
    let e = col(&mut |r| 1e5 * r.next());
    let q = col(&mut |r| 1.0 * r.next());
    let balsara = col(&mut |r| r.next());
    let v = (0..n_all).map(|_| Vec3::new(rng.sym(), rng.sym(), rng.sym()) * 200.0).collect();
    let sigma_rho2 = (0..n_all).map(|_| rng.sym3(1e9 / (7800.0 * 7800.0))).collect();
    let own = (0..n_real).map(|_| rng.sym3(3e8)).collect();
    // Gradients of the velocities' scale over the spacing, of both signs: every case of the limiter.
    let grad_v = (0..n_all).map(|_| Mat3::from_fn(|_, _| 200.0 / dp * rng.sym())).collect();
    let nl = neighbors::build(&x, &h, n_real, CubicSpline::SUPPORT, 0.2 * dp);
    let recon = false;
    Scene { x, v, m, rho, h, c, p_rho2, sigma_rho2, e, q, balsara, grad_v, recon, ghost_normal, own, n_real, nl }
}

fn input(s: &Scene, colagrossi_landrini: bool) -> PassInput<'_> {
    PassInput {
        x: &s.x,
        v: &s.v,
        m: &s.m,
        rho: &s.rho,
        h: &s.h,
        c: &s.c,
        p_rho2: &s.p_rho2,
        sigma_rho2: &s.sigma_rho2,
        e: &s.e,
        q: &s.q,
        balsara: &s.balsara,
        art: &[],
        spacing: &[],
        art_exponent: 0.0,
        ghost_normal: &s.ghost_normal,
        colagrossi_landrini,
        damage: &[],
        correction: &[],
        asph: &[],
        grad_v: if s.recon { &s.grad_v } else { &[] },
        n_real: s.n_real,
        alpha: 1.5,
        beta: 2.0,
    }
}

/// The bits of every sum of a row.
fn bits(o: &RowSums) -> Vec<u64> {
    let mut b = vec![o.a.x, o.a.y, o.a.z, o.drho, o.de, o.de_visc, o.de_dev, o.heat, o.wall_power];
    b.extend(o.l.iter());
    let mut b: Vec<u64> = b.into_iter().map(Real::to_bits).collect();
    b.push(o.pairs as u64);
    b
}

/// The vectorised sums of every row of `s`, run by `run` (a dispatcher).
fn vector<K: Kernel, const S: bool, const V: bool, const H: bool, const G: bool, const B: bool>(
    inp: &PassInput<'_>,
    s: &Scene,
    run: impl FnOnce(Rows<'_, K, S, V, H, G, B>),
) -> Vec<RowSums> {
    let mut sums = vec![RowSums::default(); s.n_real];
    let own = if S { &s.own[..] } else { &vec![Sym3::ZERO; s.n_real][..] };
    run(Rows { inp, nl: &s.nl, first: 0, own, sums: &mut sums, kernel: PhantomData });
    sums
}

/// Vector (dispatched) against scalar, bit for bit, for one combination of terms; returns the
/// number of pairs inside the support, so that the caller can check the scene has enough.
fn check<K: Kernel, const S: bool, const V: bool, const H: bool, const G: bool, const B: bool>(
    s: &Scene,
    cl: bool,
) -> u64 {
    let inp = input(s, cl);
    let own = if S { s.own.clone() } else { vec![Sym3::ZERO; s.n_real] };
    let mut scalar = vec![RowSums::default(); s.n_real];
    scalar_rows::<K, S, V, H, G, B, false>(&inp, &s.nl, 0, &own, &mut scalar);
    let fast = vector::<K, S, V, H, G, B>(&inp, s, |r| pulp::Arch::new().dispatch(r));
    for (i, (a, b)) in scalar.iter().zip(&fast).enumerate() {
        assert_eq!(bits(a), bits(b), "row {i} (S{S} V{V} H{H} G{G} B{B} CL{cl}): {a:?} vs {b:?}");
    }
    scalar.iter().map(|o| o.pairs as u64).sum()
}

/// The scene has what the comparison needs: coincident points, ghosts of both walls, released
/// pairs (the wall power differs from the symmetry plane's), pairs outside the support.
#[test]
fn scene_exercises_every_case() {
    let s = scene();
    let inp = input(&s, false);
    let mut sums = vec![RowSums::default(); s.n_real];
    scalar_rows::<CubicSpline, true, true, true, true, true, false>(&inp, &s.nl, 0, &s.own, &mut sums);
    let listed = s.nl.pairs() as u64;
    let inside: u64 = sums.iter().map(|o| o.pairs as u64).sum();
    assert!(inside < listed && inside > listed / 2, "{inside} of {listed}");
    assert!(sums.iter().any(|o| o.wall_power != 0.0));
    // Without the unilateral normals no pair is released: some wall power changes.
    let no_release = Scene { ghost_normal: vec![Vec3::zeros(); s.ghost_normal.len()], ..scene() };
    let mut plain = vec![RowSums::default(); s.n_real];
    let inp2 = input(&no_release, false);
    scalar_rows::<CubicSpline, true, true, true, true, true, false>(&inp2, &s.nl, 0, &s.own, &mut plain);
    assert!(sums.iter().zip(&plain).any(|(a, b)| a.wall_power != b.wall_power), "no pair released");
}

/// Every combination of terms, both kernels and both forms: the vectorised sums have the bits of
/// the scalar loop.
#[test]
fn vector_pass_matches_scalar_bit_for_bit() {
    let s = scene();
    for cl in [false, true] {
        let n = check::<CubicSpline, true, true, true, true, true>(&s, cl);
        assert!(n > 1000);
        check::<CubicSpline, true, true, false, true, false>(&s, cl);
        check::<CubicSpline, true, false, false, true, false>(&s, cl);
        check::<CubicSpline, false, true, true, true, true>(&s, cl);
        check::<CubicSpline, false, true, false, false, false>(&s, cl);
        check::<CubicSpline, false, false, true, false, false>(&s, cl);
        check::<WendlandC2, true, true, true, true, true>(&s, cl);
        check::<WendlandC2, false, true, false, false, false>(&s, cl);
    }
}

/// The baseline (`pulp::Scalar`), AVX2 (`V3`) and AVX-512 (`V4`) builds of the vectorised sums,
/// where the machine has them, give the same bits as the dispatched one.
#[test]
fn vector_pass_has_the_same_bits_on_every_instruction_set() {
    let s = scene();
    let inp = input(&s, false);
    type R<'a> = Rows<'a, CubicSpline, true, true, true, true, true>;
    let all = |v: &[RowSums]| v.iter().flat_map(bits).collect::<Vec<_>>();
    let dispatched = all(&vector(&inp, &s, |r: R<'_>| pulp::Arch::new().dispatch(r)));
    let baseline = all(&vector(&inp, &s, |r: R<'_>| r.with_simd(pulp::Scalar::new())));
    assert_eq!(dispatched, baseline, "baseline");
    #[cfg(target_arch = "x86_64")]
    {
        use pulp::Simd;
        if let Some(v3) = pulp::x86::V3::try_new() {
            assert_eq!(dispatched, all(&vector(&inp, &s, |r: R<'_>| Simd::vectorize(v3, r))), "AVX2");
        }
        if let Some(v4) = pulp::x86::V4::try_new() {
            assert_eq!(dispatched, all(&vector(&inp, &s, |r: R<'_>| Simd::vectorize(v4, r))), "AVX-512");
        }
    }
}

/// With the viscosity's limited reconstruction the vectorised sums still have the scalar loop's
/// bits, and the reconstruction changes the viscosity (so that the comparison covers its arithmetic).
#[test]
fn vector_pass_with_the_limited_reconstruction_matches_scalar() {
    let s = Scene { recon: true, ..scene() };
    for cl in [false, true] {
        check::<CubicSpline, true, true, true, true, true>(&s, cl);
        check::<CubicSpline, false, true, false, true, true>(&s, cl);
        check::<WendlandC2, true, true, false, true, true>(&s, cl);
    }
    let visc = |s: &Scene| {
        let mut sums = vec![RowSums::default(); s.n_real];
        scalar_rows::<CubicSpline, true, true, true, true, true, false>(&input(s, false), &s.nl, 0, &s.own, &mut sums);
        sums.iter().map(|o| o.de_visc).collect::<Vec<_>>()
    };
    let (on, off) = (visc(&s), visc(&scene()));
    assert!(on.iter().zip(&off).filter(|(a, b)| a != b).count() > s.n_real / 2, "the reconstruction did not act");
}

/// In a linear velocity field `v = L x` with every row's lagged gradient `L`, the reconstructed
/// jump at every pair's midpoint vanishes (limiter 1): no viscous heating anywhere, where the
/// plain viscosity heats every row of the converging field (Frontiere, Raskin & Owen 2017: no
/// dissipation in smooth flow).
#[test]
fn the_limited_reconstruction_leaves_a_linear_compression_undamped() {
    let mut s = scene();
    let l = Mat3::new(-3e5, 1e4, 0.0, 2e4, -2e5, 0.0, 0.0, 5e3, -4e5);
    s.v = s.x.iter().map(|x| l * x).collect();
    s.ghost_normal = vec![Vec3::zeros(); s.ghost_normal.len()];
    s.grad_v = vec![l; s.x.len()];
    let heating = |s: &Scene| {
        let mut sums = vec![RowSums::default(); s.n_real];
        scalar_rows::<CubicSpline, false, true, false, true, false, false>(
            &input(s, false),
            &s.nl,
            0,
            &s.own,
            &mut sums,
        );
        sums.iter().map(|o| o.de_visc).collect::<Vec<_>>()
    };
    let plain = heating(&s);
    assert!(plain.iter().filter(|&&q| q > 0.0).count() > s.n_real * 9 / 10, "the plain viscosity heats");
    s.recon = true;
    let limited = heating(&s);
    // The ghosts mirror positions but not the field: only rows whose pairs are all real can be exact.
    let interior: Vec<usize> =
        (0..s.n_real).filter(|&i| s.nl.row(i).iter().all(|&j| (j as usize) < s.n_real)).collect();
    assert!(interior.len() > 100, "{} interior rows", interior.len());
    for &i in &interior {
        assert!(limited[i].abs() <= 1e-9 * plain[i].abs(), "row {i}: {} against {}", limited[i], plain[i]);
    }
}
