"""Scenes built from numpy arrays (custom geometry)."""

from __future__ import annotations

import numpy as np
import pytest

import sph
from conftest import CUBE

CONFIG = CUBE.split("[[body]]")[0]  # the cube scenario without its body
RHO0 = 2790.0


def lattice(lo, n: int, dx: float) -> np.ndarray:
    """Cell-centred cubic lattice of n^3 points from corner `lo` (m)."""
    g = (np.arange(n) + 0.5) * dx
    x, y, z = np.meshgrid(g, g, g, indexing="ij")
    return np.stack([x.ravel(), y.ravel(), z.ravel()], axis=1) + np.asarray(lo)


def test_particles_reproduce_the_lattice_body() -> None:
    """The particles of a TOML box, given back as arrays, run as the box does."""
    ref = sph.Simulation.from_toml(CUBE)
    custom = sph.Simulation.from_particles(
        CONFIG, ref.position, velocities=ref.velocity, volumes=ref.mass / RHO0, material="al", body="cube"
    )
    by_mass = sph.Simulation.from_particles(CONFIG, ref.position, velocities=[10.0, 0.0, 0.0], masses=ref.mass)
    for sim in (custom, by_mass):
        assert sim.n_particles == 64 and sim.material_names == ["al"]
        np.testing.assert_allclose(sim.mass, ref.mass, rtol=1e-14)
        np.testing.assert_allclose(sim.density, RHO0, rtol=1e-15)
        # h0 = factor * volume^(1/3) equals factor * spacing up to the round-off of the cube root.
        np.testing.assert_allclose(sim.smoothing_length, ref.smoothing_length, rtol=1e-14)
    assert custom.body_names == ["cube"] and by_mass.body_names == ["body"]
    for sim in (ref, custom, by_mass):
        sim.run()
    for sim in (custom, by_mass):
        assert sim.step_count == ref.step_count
        np.testing.assert_allclose(sim.position, ref.position, rtol=1e-12, atol=1e-15)
        np.testing.assert_allclose(sim.velocity, ref.velocity, rtol=1e-9, atol=1e-9)


def test_two_bodies_collide_and_conserve_momentum() -> None:
    """Two cubes from numpy (one by volumes, one by masses, with strength) hit head-on; the total
    momentum is conserved to round-off (pairwise antisymmetric SPH forces, no wall)."""
    dx = 1e-3
    config = {
        "name": "two_cubes",
        "end_time": 3e-6,
        "sph": {"time_step": {"scheme": "cfl", "courant": 0.3}},
        "material": [
            {"name": "al", "eos": {"type": "mie_gruneisen", "rho0": RHO0, "c0": 5350.0, "s": 1.34, "gamma0": 2.0},
             "strength": {"type": "elastic_perfectly_plastic", "shear_modulus": 26e9, "yield_stress": 300e6}},
            {"name": "cu", "eos": {"type": "mie_gruneisen", "rho0": 8930.0, "c0": 3940.0, "s": 1.49, "gamma0": 2.0}},
        ],
    }
    a = lattice([0.0, 0.0, 0.0], 5, dx)
    b = lattice([5.2e-3, 0.3e-3, 0.0], 4, dx)  # offset: an oblique, asymmetric impact
    sim = sph.Simulation.from_bodies(
        config,
        [
            {"name": "left", "material": "al", "positions": a, "velocities": [400.0, 0.0, 0.0], "volumes": dx**3},
            {"name": "right", "material": "cu", "positions": b, "velocities": np.tile([-300.0, 20.0, 0.0], (64, 1)),
             "masses": np.full(64, 8930.0 * dx**3)},
        ],
    )
    assert sim.n_particles == 125 + 64
    assert sim.body_names == ["left", "right"] and sim.material_names == ["al", "cu"]
    np.testing.assert_array_equal(sim.body_id, np.repeat([0, 1], [125, 64]))
    np.testing.assert_array_equal(sim.material_id, np.repeat([0, 1], [125, 64]))
    p0 = sim.momentum()
    scale = np.sum(sim.mass * np.linalg.norm(sim.velocity, axis=1))  # kg m/s
    np.testing.assert_allclose(p0, [125 * RHO0 * dx**3 * 400.0 - 64 * 8930.0 * dx**3 * 300.0, 64 * 8930.0 * dx**3 * 20.0, 0.0], rtol=1e-12)
    sim.run()
    assert sim.finished and sim.step_count > 20
    # They did collide: the aluminium yielded and the copper slowed down.
    assert sim.plastic_strain[:125].max() > 0.0 and not np.any(sim.plastic_strain[125:])
    assert sim.velocity[125:, 0].mean() > -300.0 + 10.0
    np.testing.assert_allclose(sim.momentum(), p0, rtol=0.0, atol=1e-12 * scale)


def test_single_material_is_the_default() -> None:
    x = lattice([0.0, 0.0, 0.0], 3, 1e-3)
    sim = sph.Simulation.from_particles(CONFIG, x, volumes=1e-9)
    assert sim.material_names == ["al"] and sim.body_names == ["body"]
    np.testing.assert_array_equal(sim.velocity, 0.0)
    two = {"name": "t", "end_time": 1e-6, "material": [
        {"name": "a", "eos": {"type": "ideal_gas", "gamma": 1.4, "rho0": 1.2}},
        {"name": "b", "eos": {"type": "ideal_gas", "gamma": 1.4, "rho0": 1.2}},
    ]}
    with pytest.raises(sph.ConfigError, match=r"name the material: the scenario defines 2 \(a, b\)"):
        sph.Simulation.from_particles(two, x, volumes=1e-9)
