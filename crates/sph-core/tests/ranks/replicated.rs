//! The replicated state on thread ranks: every rank holds every row, lists its own rows and
//! evaluates their pair pass and the other sums over the lists.

use super::*;

/// The iron Taylor bar (strength, ghosts, Balsara, viscosity switch) and the coarse normal impact
/// (Benz h, CFL step) on 2 and 3 ranks that are threads of this process ([`Threads`]) give
/// the serial run's particles.csv and energy.csv byte for byte and its pair count, on every rank.
#[test]
fn runs_on_ranks_have_the_serial_bits() {
    let [taylor, normal] = bar_and_coarse_impact();
    for (name, text, steps) in [("taylor", taylor, 40), ("normal", normal, 25)] {
        let mut sc = parse_scenario(&text, &format!("{name}.toml")).expect("scenario");
        sc.max_steps = Some(steps);
        let want = serial_outputs(&sc);
        for ranks in [2, 3] {
            let got = on_thread_ranks(ranks, |ex| {
                let mut s = Solver::new_on_ranks(sc.clone(), Box::new(ex));
                s.run(|_| true).expect("run on ranks");
                assert_eq!(s.exchange_stats().expect("several ranks").ranks, ranks);
                outputs(&s)
            });
            assert_serial_bits(&format!("{name} on {ranks} ranks"), &got, &want);
        }
    }
}

/// Scenes with a sum over the lists besides the pass (the summation density, the kernel-gradient
/// correction with XSPH, anisotropic smoothing) on 2 ranks holding every row: each rank lists
/// its own rows only (every other row's list is empty) and takes the other rows' sums from
/// their owners, and every rank has the serial bits. With halos: `halos.rs`,
/// `sums_over_the_lists_on_ranks_holding_halos_keep_the_serial_bits`.
#[test]
fn sums_over_the_lists_on_ranks_holding_every_row_keep_the_serial_bits() {
    for (what, sc) in list_sum_variants() {
        let want = serial_outputs(&sc);
        let got = on_thread_ranks(2, |ex| {
            let mut s = Solver::new_on_ranks(sc.clone(), Box::new(ex));
            let on = s.set_halo_decomposition(false);
            s.run(|_| true).expect("run on ranks");
            let (rank, bounds) = s.rank_rows().expect("two ranks");
            let nl = s.neighbour_list();
            let own = |i: usize| (bounds[rank]..bounds[rank + 1]).contains(&i);
            let listed = (0..s.particles.n_real).all(|i| nl.row(i).is_empty() != own(i));
            (outputs(&s), listed && !on && s.particles.n_real == s.n_particles())
        });
        for (rank, g) in got.iter().enumerate() {
            assert!(g.1, "{what}, rank {rank}: lists rows it does not own, or misses its own, or holds halos");
        }
        let got: Vec<_> = got.into_iter().map(|g| g.0).collect();
        assert_serial_bits(&format!("{what}, every row on every rank"), &got, &want);
    }
}

/// Every rank reports its rows and its halo under the last cut (`ExchangeStats`: the rows of
/// other ranks its lists name, `ranks::halo_rows`), the same on every rank: on 2 thread ranks of
/// the coarse normal impact, after the lists have been rebuilt during the run, each rank lists its
/// own rows only, exactly the serial run's rows there, and the reported halo is that of the
/// reported cut on the serial run's lists, and not empty.
#[test]
fn every_rank_lists_its_own_rows_and_reports_the_halo_of_its_cut() {
    use sph_core::ranks::halo_rows;
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/impact/normal.toml"))
        .expect("scenario")
        .replace("spacing = 0.65e-3", "spacing = 1.3e-3")
        .replace("spacing = 0.625e-3", "spacing = 1.25e-3")
        .replace("center = [0.0, 0.0, 5.0e-3]", "center = [0.0, 0.0, 5.6e-3]");
    let mut sc = parse_scenario(&text, "normal.toml").expect("scenario");
    sc.max_steps = Some(25);
    let mut serial = Solver::new(sc.clone());
    serial.run(|_| true).expect("serial run");
    let full = serial.neighbour_list().to_csr();
    let reports = on_thread_ranks(2, |ex| {
        let mut s = Solver::new_on_ranks(sc.clone(), Box::new(ex));
        s.run(|_| true).expect("run on ranks");
        assert!(s.counters.rebuilds > 1, "no rebuild during the run");
        let (rank, bounds) = s.rank_rows().expect("two ranks");
        let (offsets, entries) = s.neighbour_list().to_csr();
        for i in 0..s.particles.n_real {
            let own = (bounds[rank]..bounds[rank + 1]).contains(&i);
            let want = if own { &full.1[full.0[i]..full.0[i + 1]] } else { &[][..] };
            assert_eq!(&entries[offsets[i]..offsets[i + 1]], want, "rank {rank}, row {i}");
        }
        let stats = s.exchange_stats().expect("two ranks");
        assert_eq!(stats.rows, bounds.windows(2).map(|b| b[1] - b[0]).collect::<Vec<_>>());
        assert!(stats.halo.iter().all(|&h| h > 0));
        (bounds.to_vec(), stats.halo)
    });
    assert_eq!(reports[0], reports[1], "the ranks disagree on the cut or its halo");
    let (bounds, halo) = &reports[0];
    assert_eq!(halo, &halo_rows(serial.neighbour_list(), bounds, serial.particles.n_real));
}
