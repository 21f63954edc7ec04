"""Every exception class is raised where it should be, carrying the core's message."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

import sph
from conftest import CUBE, UNSTABLE


def test_hierarchy() -> None:
    assert issubclass(sph.ConfigError, sph.SphError)
    assert issubclass(sph.ConfigError, ValueError)
    assert issubclass(sph.SimulationError, sph.SphError)
    assert not issubclass(sph.SimulationError, ValueError)
    assert issubclass(sph.SphError, Exception)


def test_config_error_from_text() -> None:
    with pytest.raises(sph.ConfigError) as info:
        sph.Simulation.from_toml(CUBE.replace("c0 = 5350.0", "c0 = -5350.0"), file="cube.toml")
    e = info.value
    assert isinstance(e, ValueError)
    assert e.file == "cube.toml" and e.line == 7 and e.key == "material[0].eos.c0"
    assert str(e) == f"cube.toml:7: key `material[0].eos.c0`: {e.message}"
    # A TOML syntax error is a ConfigError too.
    with pytest.raises(sph.ConfigError, match=r"^<string>:2: "):
        sph.Simulation.from_toml('\nname = "unterminated\nend_time = 1e-6\n')
    # So is a missing file, naming it.
    with pytest.raises(sph.ConfigError, match="no_such_file.toml"):
        sph.Simulation.from_file("no_such_file.toml")


def test_config_error_from_dict() -> None:
    base: dict[str, Any] = {
        "name": "cube",
        "end_time": 2e-6,
        "material": [{"name": "al", "eos": {"type": "mie_gruneisen", "rho0": 2790.0, "c0": 5350.0, "s": 1.34, "gamma0": 2}}],
        "body": [
            {
                "name": "cube",
                "material": "al",
                "shape": {"type": "box", "min": np.zeros(3), "max": np.full(3, 4e-3)},
                "spacing": np.float64(1e-3),
                "velocity": (10.0, 0.0, 0.0),
                "internal_energy": None,  # None = absent
            }
        ],
    }
    sim = sph.Simulation.from_dict(base)
    assert sim.n_particles == 64
    assert "[[material]]" in sim.scenario_toml
    bad = dict(base, material=[{"name": "al", "eos": {"type": "mie_gruneisen", "rho": 2790.0, "c0": 5350.0, "s": 1.34, "gamma0": 2.0}}])
    with pytest.raises(sph.ConfigError) as info:
        sph.Simulation.from_dict(bad)
    e = info.value
    assert e.file == "<dict>" and e.line is None and e.key == "material[0].eos.rho"
    assert str(e).startswith("<dict>: key `material[0].eos.rho`: unknown field `rho`")
    with pytest.raises(sph.ConfigError, match=r"key `body\[0\]\.spacing`.*`set`"):
        sph.Simulation.from_dict(dict(base, body=[dict(base["body"][0], spacing={1e-3})]))
    with pytest.raises(sph.ConfigError, match="end_time"):
        sph.Simulation.from_dict({k: v for k, v in base.items() if k != "end_time"})


def test_config_error_from_particles() -> None:
    config = CUBE.split("[[body]]")[0]
    x = np.random.default_rng(1).random((10, 3)) * 1e-2
    with pytest.raises(sph.ConfigError, match=r"key `bodies\[0\]\.positions`: must have shape \(N, 3\), got \[10, 2\]"):
        sph.Simulation.from_particles(config, x[:, :2], volumes=1e-9)
    with pytest.raises(sph.ConfigError, match=r"velocities`: must have shape \(N, 3\) or \(3,\)"):
        sph.Simulation.from_particles(config, x, velocities=np.zeros((10, 2)), volumes=1e-9)
    with pytest.raises(sph.ConfigError, match="volumes or masses, not both"):
        sph.Simulation.from_particles(config, x, volumes=1e-9, masses=1e-6)
    with pytest.raises(sph.ConfigError, match="give the particle volumes"):
        sph.Simulation.from_particles(config, x)
    with pytest.raises(sph.ConfigError, match="particle 3: mass must be positive"):
        sph.Simulation.from_particles(config, x, masses=np.where(np.arange(10) == 3, -1.0, 1e-6))
    with pytest.raises(sph.ConfigError, match="particle 4: volume must be positive"):
        sph.Simulation.from_particles(config, x, volumes=np.where(np.arange(10) == 4, 0.0, 1e-9))
    with pytest.raises(sph.ConfigError, match="position and velocity must be finite"):
        sph.Simulation.from_particles(config, np.where(x > 0.9e-2, np.nan, x), volumes=1e-9)
    with pytest.raises(sph.ConfigError, match="no material named `steel`"):
        sph.Simulation.from_particles(config, x, volumes=1e-9, material="steel")
    with pytest.raises(sph.ConfigError, match="cannot be read as an array of float64"):
        sph.Simulation.from_particles(config, [["a", "b", "c"]], volumes=1e-9)
    with pytest.raises(sph.ConfigError, match=r"bodies\[0\]`: unknown key `mass`"):
        sph.Simulation.from_bodies(config, [{"positions": x, "mass": 1e-6}])
    with pytest.raises(sph.ConfigError, match="the scenario has no body"):
        sph.Simulation.from_bodies(config, [])
    with pytest.raises(TypeError, match="config must be"):
        sph.Simulation.from_particles(42, x, volumes=1e-9)  # type: ignore[arg-type]


def test_simulation_error() -> None:
    sim = sph.Simulation.from_toml(UNSTABLE)
    with pytest.raises(sph.SimulationError) as info:
        sim.run()
    e = info.value
    assert isinstance(e, sph.SphError)
    assert str(e).startswith(f"simulation unstable at step {e.step} ")
    assert e.body == "cube" and e.quantity and e.reason
    assert 0 <= e.particle < sim.n_particles
    # The failed state stays readable; the summary says why it stopped.
    assert sim.step_count == e.step and sim.time == e.time and sim.error == str(e)
    if e.quantity == "density":  # the offending value is the one the arrays show
        assert sim.density[e.particle] == e.value
    summary = sim.summary()
    assert summary["status"] == "failed" and summary["error"] == str(e)
    # It cannot be stepped again.
    with pytest.raises(sph.SimulationError, match="failed earlier and cannot continue"):
        sim.step()
    assert sim.step_count == e.step


def test_last_good_state_after_a_simulation_error() -> None:
    sim = sph.Simulation.from_toml(UNSTABLE)
    assert not sim.restore_last_good()  # nothing failed yet
    with pytest.raises(sph.SimulationError) as info:
        sim.run()
    e = info.value
    assert e.step >= 1
    assert sim.restore_last_good()
    assert sim.step_count == e.step - 1 and sim.time < e.time
    for field in (sim.position, sim.velocity, sim.density, sim.internal_energy, sim.pressure):
        assert np.all(np.isfinite(field))
    assert np.all(sim.density > 0)
    assert not sim.restore_last_good()  # only once
    with pytest.raises(sph.SimulationError, match="failed earlier and cannot continue"):
        sim.step()


def test_bad_run_arguments() -> None:
    sim = sph.Simulation.from_toml(CUBE)
    with pytest.raises(ValueError, match="every"):
        sim.run(callback=lambda s: None, every=0)
    with pytest.raises(ValueError, match="every_time"):
        sim.run(callback=lambda s: None, every_time=-1.0)
    with pytest.raises(TypeError):
        sph.Simulation()  # no public constructor
    assert sim.step_count == 0


def test_save_error(tmp_path) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("not a directory")
    with pytest.raises(OSError):
        sph.Simulation.from_toml(CUBE).save(blocker)


def test_threads() -> None:
    assert sph.num_threads() >= 1  # also creates the pool
    with pytest.raises(ValueError):
        sph.set_num_threads(0)
    with pytest.raises(sph.SphError, match="before building a simulation"):
        sph.set_num_threads(1)
