"""HDF5 snapshots read back with h5py and checked against the same run's particles.csv.

Needs `pip install h5py numpy pytest` and the release CLI (`cargo build --release -p sph-cli` at
the repository root, or SPH_CLI=/path/to/sph). Skipped when h5py or numpy is missing.

The final snapshot and particles.csv are written from the same f64 columns at the end of the run;
particles.csv prints each value in the shortest form that reads back to the same bits, so the two
must agree exactly, not merely within a tolerance.
"""

from __future__ import annotations

import csv
import json
import os
import subprocess
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

h5py = pytest.importorskip("h5py")
np = pytest.importorskip("numpy")

REPO_ROOT = Path(__file__).resolve().parents[2]

#: An iron plate with Johnson-Cook strength hit by a water drop: about 180 particles, every optional
#: column (deviatoric stress, plastic strain, von Mises stress, temperature), two materials.
SCENARIO = """
name = "h5py_check"
end_time = 0.6e-6

[[material]]
name = "iron"
eos = { type = "mie_gruneisen", rho0 = 7890.0, c0 = 3630.0, s = 1.8, gamma0 = 1.81 }
strength = { type = "johnson_cook", shear_modulus = 80e9, a = 175e6, b = 380e6, n = 0.32, c = 0.06, m = 0.55, t_melt = 1811.15, cv = 452.0 }

[[material]]
name = "water"
eos = { type = "mie_gruneisen", rho0 = 1000.0, c0 = 1480.0, s = 1.92, gamma0 = 0.1 }

[[body]]
name = "plate"
material = "iron"
shape = { type = "box", min = [-2e-3, -2e-3, -1e-3], max = [2e-3, 2e-3, 0.0] }
spacing = 0.5e-3

[[body]]
name = "drop"
material = "water"
shape = { type = "sphere", center = [0.3e-3, 0.1e-3, 1.3e-3], radius = 1.0e-3 }
spacing = 0.5e-3
velocity = [150.0, -80.0, -2000.0]

[output]
every = 0.2e-6
"""

# particles.csv column -> (snapshot dataset, component or None).
CSV_TO_H5 = {
    "x_m": ("position", 0),
    "y_m": ("position", 1),
    "z_m": ("position", 2),
    "vx_m_s": ("velocity", 0),
    "vy_m_s": ("velocity", 1),
    "vz_m_s": ("velocity", 2),
    "mass_kg": ("mass", None),
    "density_kg_m3": ("density", None),
    "pressure_Pa": ("pressure", None),
    "internal_energy_J_kg": ("internal_energy", None),
    "smoothing_length_m": ("smoothing_length", None),
    "sound_speed_m_s": ("sound_speed", None),
    "plastic_strain": ("plastic_strain", None),
    "von_mises_Pa": ("von_mises_stress", None),
}


def sph_cli() -> Path:
    exe = Path(os.environ.get("SPH_CLI", REPO_ROOT / "target" / "release" / "sph"))
    if not exe.exists():
        pytest.fail(f"{exe} not found: build it with `cargo build --release -p sph-cli` or set SPH_CLI")
    return exe


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    work = tmp_path_factory.mktemp("h5py")
    scenario = work / "h5py_check.toml"
    scenario.write_text(SCENARIO)
    out = work / "run"
    proc = subprocess.run(
        [str(sph_cli()), "run", str(scenario), "--out", str(out), "--quiet"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    return out


def snapshots(run_dir: Path) -> list[Path]:
    return sorted(run_dir.glob("snap_*.h5"))


def read_csv(path: Path) -> dict[str, np.ndarray]:
    with path.open(newline="") as f:
        rows = list(csv.DictReader(f))
    assert rows, "particles.csv is empty"
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def text(ds: h5py.Dataset) -> str:
    value = ds[()]
    return value.decode() if isinstance(value, bytes) else str(value)


def test_final_snapshot_equals_particles_csv(run_dir: Path) -> None:
    summary = json.loads((run_dir / "summary.json").read_text())
    table = read_csv(run_dir / "particles.csv")
    final = snapshots(run_dir)[-1]
    with h5py.File(final, "r") as f:
        assert f.attrs["time"] == summary["end_time"]
        assert f.attrs["step"] == summary["steps"]
        n = f["position"].shape[0]
        assert n == summary["particles"] == len(table["id"])
        assert np.array_equal(table["id"], np.arange(n))
        for column, (dataset, comp) in CSV_TO_H5.items():
            values = f[dataset][()]
            values = values[:, comp] if comp is not None else values
            assert values.dtype == np.float64
            assert np.array_equal(values, table[column]), f"{column} != {dataset}"
        assert np.array_equal(f["body_id"][()], table["body"].astype(np.uint32))
        # Materials follow the bodies: plate -> iron (0), drop -> water (1).
        assert np.array_equal(f["material_id"][()], f["body_id"][()])
        assert f["deviatoric_stress"].shape == (n, 6)
        assert f["temperature"].shape == (n,)
        assert f["position"].attrs["units"] in ("m", b"m")
        assert f["pressure"].attrs["units"] in ("Pa", b"Pa")


def test_meta_group(run_dir: Path) -> None:
    summary = json.loads((run_dir / "summary.json").read_text())
    with h5py.File(snapshots(run_dir)[0], "r") as f:
        meta = f["meta"]
        assert text(meta["scenario"]) == SCENARIO
        assert text(meta["scenario_name"]) == "h5py_check"
        assert text(meta["code_version"]) == summary["code_version"]
        assert "deviatoric_stress" in text(meta["plan"])
        assert "Pa" in text(meta["units"])
        names = [s.decode() if isinstance(s, bytes) else s for s in meta["material_names"][()]]
        assert names == ["iron", "water"]


def test_series_and_xdmf(run_dir: Path) -> None:
    files = snapshots(run_dir)
    times = []
    for p in files:
        with h5py.File(p, "r") as f:
            times.append(float(f.attrs["time"]))
    # t = 0, then the first step past each multiple of 0.2 us, and the end (0.6 us).
    assert times[0] == 0.0
    assert all(b > a for a, b in zip(times, times[1:]))
    assert len(files) == 4, times
    for k, t in enumerate(times[1:], start=1):
        assert t >= k * 0.2e-6 * (1 - 1e-9)
    grids = ET.parse(run_dir / "snapshots.xdmf").getroot().find("Domain").find("Grid").findall("Grid")
    assert len(grids) == len(files)
    for g, p, t in zip(grids, files, times):
        assert float(g.find("Time").get("Value")) == t
        ref = g.find("Geometry").find("DataItem").text.strip()
        assert ref == f"{p.name}:/position"
