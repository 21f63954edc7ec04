//! Small scenarios shared by the integration tests.
#![allow(dead_code)]

/// A short iron bar on a rigid wall with ghosts and repulsive particles: every wall path, strength.
pub fn bar_on_wall(extra_sph: &str) -> String {
    format!(
        r#"
name = "small_bar"
end_time = 2e-6
[sph]
{extra_sph}
[[material]]
name = "iron"
eos = {{ type = "mie_gruneisen", rho0 = 7890.0, c0 = 3630.0, s = 1.8, gamma0 = 1.81, min_pressure = -600e6 }}
strength = {{ type = "johnson_cook", shear_modulus = 80e9, a = 175e6, b = 380e6, n = 0.32, c = 0.06, m = 0.55, t_melt = 1811.15, cv = 452.0 }}
[[body]]
name = "bar"
material = "iron"
shape = {{ type = "cylinder", base = [0.0, 0.0, 0.0], axis = [0.0, 0.0, 1.0], radius = 1.5e-3, length = 5e-3 }}
spacing = 0.5e-3
velocity = [0.0, 0.0, -300.0]
[[wall]]
type = "rigid_plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
repulsive = {{ r0 = 0.25e-3 }}
[measures]
taylor = {{ body = "bar" }}
"#
    )
}

/// Two free bodies colliding: a strength box and a fluid sphere, no wall.
pub fn collision(extra_sph: &str) -> String {
    format!(
        r#"
name = "collision"
end_time = 1.5e-6
[sph]
{extra_sph}
[[material]]
name = "al"
eos = {{ type = "mie_gruneisen", rho0 = 2790.0, c0 = 5350.0, s = 1.34, gamma0 = 2.0 }}
strength = {{ type = "elastic_perfectly_plastic", shear_modulus = 27.1e9, yield_stress = 300e6 }}
[[material]]
name = "water"
eos = {{ type = "mie_gruneisen", rho0 = 1000.0, c0 = 1480.0, s = 1.92, gamma0 = 0.1 }}
[[body]]
name = "plate"
material = "al"
shape = {{ type = "box", min = [-2e-3, -2e-3, -1e-3], max = [2e-3, 2e-3, 0.0] }}
spacing = 0.5e-3
[[body]]
name = "drop"
material = "water"
shape = {{ type = "sphere", center = [0.3e-3, 0.1e-3, 1.3e-3], radius = 1.0e-3 }}
spacing = 0.5e-3
velocity = [150.0, -80.0, -2000.0]
"#
    )
}
