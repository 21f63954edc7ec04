//! Unit tests of the solver's state handling.

use super::*;
use crate::scenario::parse_scenario;

const CUBE: &str = r#"
name = "cube"
end_time = 1e-6
[[material]]
name = "al"
eos = { type = "mie_gruneisen", rho0 = 2790.0, c0 = 5350.0, s = 1.34, gamma0 = 2.0 }
[[body]]
name = "cube"
material = "al"
shape = { type = "box", min = [0.0, 0.0, 0.0], max = [2e-3, 2e-3, 2e-3] }
spacing = 0.5e-3
velocity = [10.0, 0.0, 0.0]
"#;

/// The health check names the quantity that is wrong and reports its own value.
#[test]
fn health_check_names_pressure_and_sound_speed_separately() {
    let mut s = Solver::new(parse_scenario(CUBE, "cube.toml").unwrap());
    assert!(s.health_check().is_ok());
    s.particles.c[3] = -2.0;
    let e = s.health_check().unwrap_err();
    assert_eq!((e.particle, e.quantity.as_str(), e.value, e.body.as_str()), (3, "sound_speed", -2.0, "cube"));
    s.particles.c[3] = 1.0;
    s.particles.p[5] = Real::NAN;
    let e = s.health_check().unwrap_err();
    assert_eq!((e.particle, e.quantity.as_str()), (5, "pressure"));
}

/// After a failed step the last good state is the one at the start of that step, with no
/// allocation of new buffers; restoring swaps it in and keeps the failed state readable.
#[test]
fn restore_last_good_gives_back_the_previous_step() {
    let mut s = Solver::new(parse_scenario(CUBE, "cube.toml").unwrap());
    s.step().unwrap();
    s.step().unwrap();
    let (x1, t1) = (s.particles.x.clone(), s.clock.time);
    let cap = s.last_good.as_ref().unwrap().particles.x.capacity();
    s.step().unwrap();
    assert_eq!(s.last_good.as_ref().unwrap().particles.x.capacity(), cap, "the buffers were reallocated");
    assert_eq!(s.last_good_step(), Some(2));
    let failed_x = s.particles.x.clone();
    assert!(s.restore_last_good());
    assert_eq!((s.clock.step, s.clock.time), (2, t1));
    assert_eq!(s.particles.x, x1);
    let (fp, fstep, _) = s.failed_particles().unwrap();
    assert_eq!((fp.x.clone(), fstep), (failed_x, 3));
    assert!(!s.restore_last_good(), "only once");
    let mut off = Solver::new(parse_scenario(CUBE, "cube.toml").unwrap());
    off.set_keep_last_good(false);
    off.step().unwrap();
    assert_eq!(off.last_good_step(), None);
    assert!(!off.restore_last_good());
}
