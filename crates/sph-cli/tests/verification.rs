use sph_core::scenario::parse_scenario;
use sph_core::solver::Solver;

#[test]
fn scratch_corner() {
    for factor in [1.5] {
        let text = format!(r#"
name = "g"
end_time = 1e-9
[sph]
smoothing = {{ scheme = "constant", factor = {factor} }}
time_step = {{ scheme = "constant", dt = 1e-9 }}
[[material]]
name = "gas"
eos = {{ type = "ideal_gas", gamma = 1.4, rho0 = 1.0 }}
[[body]]
name = "b"
material = "gas"
shape = {{ type = "box", min = [0.0, 0.0, 0.0], max = [4.0, 4.0, 20.0] }}
spacing = 1.0
internal_energy = 2.5
[[wall]]
type = "rigid_plane"
point = [0.0, 0.0, 0.0]
normal = [1.0, 0.0, 0.0]
[[wall]]
type = "rigid_plane"
point = [4.0, 0.0, 0.0]
normal = [-1.0, 0.0, 0.0]
[[wall]]
type = "rigid_plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 1.0, 0.0]
[[wall]]
type = "rigid_plane"
point = [0.0, 4.0, 0.0]
normal = [0.0, -1.0, 0.0]
"#);
        let sc = parse_scenario(&text, "g.toml").unwrap();
        let mut s = Solver::new(sc);
        println!("factor {factor}: ghosts {}", s.particles.n_ghost());
        s.step().unwrap();
        let p = &s.particles;
        for i in 0..p.n_real {
            let x = p.x[i];
            if (x.z - 10.5).abs() < 0.01 {
                println!("  x {:.2} y {:.2} a {:.4e} {:.4e} {:.4e}", x.x, x.y, p.v[i].x / 1e-9, p.v[i].y / 1e-9, p.v[i].z / 1e-9);
            }
        }
    }
}
