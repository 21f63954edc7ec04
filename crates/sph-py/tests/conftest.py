"""Shared helpers of the Python-binding tests.

Every scenario here is tiny (tens to a few hundred particles, at most a few hundred steps) so
the whole suite runs in seconds. Tests that compare with the command line need the release CLI
(`cargo build --release -p sph-cli` at the repository root, or SPH_CLI=/path/to/sph).
"""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Any

import pytest

import sph

REPO_ROOT = Path(__file__).resolve().parents[3]
DATA = Path(__file__).resolve().parent / "data"
TINY_TAYLOR = DATA / "tiny_taylor.toml"
# The Taylor-bar measures of summary.json (docs/scenarios.md): the footprint rule and the foot measures.
TAYLOR_MEASURES = {
    "length_ratio", "radius_ratio", "final_length_m", "footprint_radius_m",
    "foot_radius_m", "foot_radius_ratio", "foot_moment_radius_m", "foot_moment_radius_ratio", "outline_m",
}

# Keys of a summary that depend on the machine or the moment (timings, threads), not on the physics.
VOLATILE_SUMMARY_KEYS = {"wall_seconds", "pair_interactions_per_second", "threads", "stage_seconds"}

#: A 4 x 4 x 4 aluminium-like cube (64 particles) without strength, moving at 10 m/s.
CUBE = """
name = "cube"
end_time = 2e-6

[[material]]
name = "al"
eos = { type = "mie_gruneisen", rho0 = 2790.0, c0 = 5350.0, s = 1.34, gamma0 = 2.0 }

[[body]]
name = "cube"
material = "al"
shape = { type = "box", min = [0.0, 0.0, 0.0], max = [4e-3, 4e-3, 4e-3] }
spacing = 1e-3
velocity = [10.0, 0.0, 0.0]
"""

#: The cube driven into a wall with an absurd constant step (1 s, some 10^7 times the CFL limit):
#: the density rate seen at the wall overflows the density within the first step (SimulationError).
UNSTABLE = """
name = "unstable"
end_time = 10.0

[sph]
time_step = { scheme = "constant", dt = 1.0 }

[[material]]
name = "al"
eos = { type = "mie_gruneisen", rho0 = 2790.0, c0 = 5350.0, s = 1.34, gamma0 = 2.0 }

[[body]]
name = "cube"
material = "al"
shape = { type = "box", min = [0.0, 0.0, 0.0], max = [4e-3, 4e-3, 4e-3] }
spacing = 1e-3
velocity = [-1000.0, 0.0, 0.0]

[[wall]]
type = "rigid_plane"
point = [-0.5e-3, 0.0, 0.0]
normal = [1.0, 0.0, 0.0]
"""


@pytest.fixture(scope="session")
def sph_cli() -> Path:
    """The release `sph` binary (skips the test, saying how to build it, when it is absent)."""
    path = Path(os.environ.get("SPH_CLI", REPO_ROOT / "target" / "release" / "sph"))
    if not path.is_file():
        pytest.skip(
            f"the sph CLI is not built ({path} is absent): run `cargo build --release -p sph-cli` "
            "at the repository root, or set SPH_CLI to the binary"
        )
    return path


def assert_same(a: Any, b: Any, path: str = "", rel: float = 1e-12) -> None:
    """Recursive equality of JSON-like documents; floats to `rel` relative round-off."""
    if isinstance(a, dict):
        assert isinstance(b, dict), path
        assert set(a) == set(b), f"{path}: keys {sorted(set(a) ^ set(b))} differ"
        for k in a:
            assert_same(a[k], b[k], f"{path}.{k}", rel)
    elif isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b)):
            assert_same(x, y, f"{path}[{i}]", rel)
    elif isinstance(a, float) or isinstance(b, float):
        assert isinstance(a, (int, float)) and isinstance(b, (int, float)), path
        assert math.isclose(a, b, rel_tol=rel, abs_tol=1e-300), f"{path}: {a!r} != {b!r}"
    else:
        assert a == b, f"{path}: {a!r} != {b!r}"


def physics_summary(summary: dict) -> dict:
    """A summary without the machine-dependent keys."""
    return {k: v for k, v in summary.items() if k not in VOLATILE_SUMMARY_KEYS}


def state(sim: sph.Simulation) -> dict:
    """Every field of the particle state, for exact comparisons."""
    out = {name: getattr(sim, name) for name in sph.FIELDS}
    out["time"] = sim.time
    out["step_count"] = sim.step_count
    return out
