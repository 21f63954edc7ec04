"""The bindings and the `sph` CLI give the same results and messages on the same input."""

from __future__ import annotations

import csv
import json
import subprocess
from pathlib import Path

import numpy as np
import pytest

import sph
from conftest import DATA, TAYLOR_MEASURES, TINY_TAYLOR, UNSTABLE, assert_same, physics_summary


def run_cli(cli: Path, scenario: Path, out: Path) -> subprocess.CompletedProcess:
    return subprocess.run(
        [str(cli), "run", str(scenario), "--out", str(out), "--quiet", "--force"],
        capture_output=True,
        text=True,
        timeout=300,
    )


def read_csv(path: Path) -> tuple[list[str], np.ndarray]:
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], np.array([[float(x) for x in r] for r in rows[1:]])


def test_summary_matches_cli(sph_cli: Path, tmp_path: Path) -> None:
    """Same summary.json (to round-off), energy.csv and particles.csv as `sph run`."""
    proc = run_cli(sph_cli, TINY_TAYLOR, tmp_path / "cli")
    assert proc.returncode == 0, proc.stderr
    cli_summary = json.loads((tmp_path / "cli" / "summary.json").read_text())

    sim = sph.Simulation.from_file(TINY_TAYLOR)
    sim.run()
    py_summary = sim.summary()
    assert py_summary["status"] == "completed"
    assert py_summary["steps"] == 150
    assert set(py_summary["measures"]) == TAYLOR_MEASURES
    assert_same(physics_summary(cli_summary), physics_summary(py_summary))
    assert set(cli_summary) == set(py_summary)

    sim.save(tmp_path / "py")
    for name in ("energy.csv", "particles.csv"):
        h_cli, cli = read_csv(tmp_path / "cli" / name)
        h_py, py = read_csv(tmp_path / "py" / name)
        assert h_cli == h_py, name
        assert cli.shape == py.shape, name
        np.testing.assert_allclose(py, cli, rtol=1e-12, atol=0.0, err_msg=name)
    # The arrays handed out are those the CLI writes.
    _, particles = read_csv(tmp_path / "cli" / "particles.csv")
    np.testing.assert_allclose(sim.position, particles[:, 2:5], rtol=1e-12, atol=0.0)
    np.testing.assert_allclose(sim.von_mises_stress, particles[:, 15], rtol=1e-12, atol=0.0)
    _, energy = read_csv(tmp_path / "cli" / "energy.csv")
    np.testing.assert_allclose(sim.energy_history()["total"], energy[:, 7], rtol=1e-12, atol=0.0)


def test_dict_and_text_match_file() -> None:
    """A scenario read as a dict (tomllib) or as text runs exactly as the file does."""
    tomllib = pytest.importorskip("tomllib")
    with open(TINY_TAYLOR, "rb") as f:
        as_dict = tomllib.load(f)
    results = []
    for sim in (
        sph.Simulation.from_file(TINY_TAYLOR),
        sph.Simulation.from_toml(TINY_TAYLOR.read_text()),
        sph.Simulation.from_dict(as_dict),
    ):
        sim.run()
        results.append(physics_summary(sim.summary()))
    assert_same(results[0], results[1], rel=0.0)
    assert_same(results[0], results[2], rel=0.0)


def test_config_error_message_matches_cli(sph_cli: Path) -> None:
    """str(ConfigError) is what the CLI prints after 'error: ' (exit code 2)."""
    path = str(DATA / "bad_key.toml")
    proc = subprocess.run([str(sph_cli), "check", path], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2
    with pytest.raises(sph.ConfigError) as info:
        sph.Simulation.from_file(path)
    assert proc.stderr.strip() == f"error: {info.value}"
    assert info.value.file == path
    assert info.value.line == 7
    assert info.value.key == "material[0].eos.rho"
    assert "did you mean `rho0`" in info.value.message
    # The same text gives the same message under the name given to from_toml.
    with pytest.raises(sph.ConfigError) as again:
        sph.Simulation.from_toml(Path(path).read_text(), file=path)
    assert str(again.value) == str(info.value)


def test_simulation_error_matches_cli(sph_cli: Path, tmp_path: Path) -> None:
    """An unstable run fails with the CLI's message, and the failed summary is the CLI's."""
    scenario = tmp_path / "unstable.toml"
    scenario.write_text(UNSTABLE)
    proc = run_cli(sph_cli, scenario, tmp_path / "cli")
    assert proc.returncode == 1
    sim = sph.Simulation.from_file(scenario)
    with pytest.raises(sph.SimulationError) as info:
        sim.run()
    assert proc.stderr.splitlines()[0] == f"error: {info.value}"
    cli_summary = json.loads((tmp_path / "cli" / "summary.json").read_text())
    assert cli_summary["status"] == "failed"
    # The CLI writes the last good state as the run's final one (and the failed state beside it,
    # `failed_state_file`, a file of its own); the same from Python is restore_last_good().
    assert sim.restore_last_good()
    assert cli_summary.pop("failed_state_file") == "particles_failed.csv"
    assert cli_summary["final_state"] == "last_good"
    assert_same(physics_summary(cli_summary), physics_summary(sim.summary()))
