"""Normal impact of an aluminium sphere on an aluminium plate, at low resolution, from Python.

A 10 mm sphere hits a 40 x 40 x 4 mm plate at 5 km/s (the configuration of Zhou, Liu & Lou 2006,
section 4, at a coarse spacing and with a Mie-Grueneisen equation of state instead of Tillotson).
The script builds the scenario as a Python dict, runs it with a callback that keeps cut-away views
of the particles at a few instants, and plots them with the energy accounts:

    pip install ./crates/sph-py matplotlib
    python examples/impact_sphere_plate.py                    # about 7,000 particles, ~10 s
    python examples/impact_sphere_plate.py --spacing 0.8e-3   # finer, slower

Any scenario file can be run instead, its bodies coarsened by a factor (through `from_dict`):

    python examples/impact_sphere_plate.py --scenario scenarios/impact/normal.toml --coarsen 2

The figure is written to `impact_sphere_plate.png` (or `--out FILE`). SI units throughout;
the plots show mm and us.
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np

import sph


def scenario(spacing: float, speed: float, end_time: float) -> dict:
    """The impact scenario as a dict with the layout of the TOML file (docs/scenarios.md)."""
    aluminium = {
        "name": "aluminium",
        # Mie-Grueneisen for an aluminium alloy (rho0 in kg/m^3, c0 in m/s); a -1 GPa spall cut-off.
        "eos": {"type": "mie_gruneisen", "rho0": 2790.0, "c0": 5350.0, "s": 1.34, "gamma0": 2.0, "min_pressure": -1e9},
        # Johnson-Cook constants of the paper's Table 5 (Pa, K, J/(kg K)).
        "strength": {
            "type": "johnson_cook",
            "shear_modulus": 27.1e9,
            "a": 300e6,
            "b": 426e6,
            "n": 0.34,
            "c": 0.015,
            "m": 1.0,
            "t_melt": 775.15,
            "t_room": 273.15,
            "cv": 875.0,
        },
    }
    radius = 5e-3
    return {
        "name": "impact_sphere_plate_coarse",
        "description": f"10 mm Al sphere on a 4 mm Al plate at {speed:.0f} m/s, spacing {spacing * 1e3:.2f} mm",
        "end_time": end_time,
        "sph": {
            "neighbour_skin": 0.3,
            "smoothing": {"scheme": "benz", "factor": 1.5},
            "viscosity": {"alpha": 2.5, "beta": 2.5},
            "time_step": {"scheme": "cfl", "courant": 0.3},
        },
        "material": [aluminium],
        "body": [
            {
                "name": "plate",
                "material": "aluminium",
                "shape": {"type": "box", "min": [-20e-3, -20e-3, -4e-3], "max": [20e-3, 20e-3, 0.0]},
                "spacing": spacing,
            },
            {
                "name": "sphere",
                "material": "aluminium",
                # The lowest sphere particles start about one spacing above the plate.
                "shape": {"type": "sphere", "center": [0.0, 0.0, radius + 0.5 * spacing], "radius": radius},
                "spacing": spacing,
                "velocity": [0.0, 0.0, -speed],
            },
        ],
        "output": {"energy_every": end_time / 200},
    }


def from_file_coarsened(path: str, factor: float) -> dict:
    """A scenario file as a dict, every body spacing multiplied by `factor`."""
    try:
        import tomllib
    except ModuleNotFoundError:  # Python < 3.11
        sys.exit("--scenario needs Python 3.11 or newer (tomllib)")
    with open(path, "rb") as f:
        d = tomllib.load(f)
    for body in d.get("body", []):
        body["spacing"] *= factor
    d["name"] = f"{d['name']}_coarse{factor:g}"
    return d


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--spacing", type=float, default=1.0e-3, help="particle spacing, m (default 1e-3)")
    ap.add_argument("--speed", type=float, default=5000.0, help="impact speed, m/s (default 5000)")
    ap.add_argument("--end-time", type=float, default=10e-6, help="simulated time, s (default 1e-5)")
    ap.add_argument("--scenario", help="run this scenario file instead of the built-in one")
    ap.add_argument("--coarsen", type=float, default=1.0, help="with --scenario: multiply body spacings")
    ap.add_argument("--snapshots", type=int, default=3, help="views to plot after the initial one (default 3)")
    ap.add_argument("--out", default="impact_sphere_plate.png", help="figure file (PNG)")
    args = ap.parse_args()

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    d = from_file_coarsened(args.scenario, args.coarsen) if args.scenario else scenario(args.spacing, args.speed, args.end_time)
    sim = sph.Simulation.from_dict(d)
    spacing = min(b["spacing"] for b in d["body"])
    print(f"{sim.name}: {sim.n_particles} particles on {sph.num_threads()} threads, to {sim.end_time * 1e6:g} us")

    # Cut-away views: the particles of the half y <= 0 (the layer at y = 0 included), seen along y.
    snapshots = []

    def keep(s: sph.Simulation) -> None:
        x = s.position
        cut = x[:, 1] < 0.6 * spacing
        snapshots.append((s.time, x[cut], s.plastic_strain[cut]))
        print(f"  t = {s.time * 1e6:6.2f} us, step {s.step_count}, dt = {s.dt:.2e} s")

    keep(sim)
    started = time.perf_counter()
    sim.run(callback=keep, every_time=sim.end_time / args.snapshots)
    if not snapshots or snapshots[-1][0] < sim.time:
        keep(sim)
    wall = time.perf_counter() - started
    summary = sim.summary()
    print(f"done: {sim.step_count} steps in {wall:.1f} s, energy drift {summary['energy']['relative_drift']:+.2e}")

    picks = snapshots[-min(len(snapshots), args.snapshots + 1) :]
    fig = plt.figure(figsize=(3.6 * len(picks), 8.0), constrained_layout=True)
    grid = fig.add_gridspec(2, len(picks), height_ratios=[1.6, 1.0])
    vmax = max(float(np.max(p[2], initial=0.0)) for p in picks) or 1.0
    zmin = min(float(np.min(p[1][:, 2], initial=0.0)) for p in picks) * 1e3
    views = []
    for k, (t, x, eps) in enumerate(picks):
        ax = fig.add_subplot(grid[0, k])
        views.append(ax)
        order = np.argsort(-x[:, 1])  # the particles nearest the cut plane drawn last, on top
        sc = ax.scatter(x[order, 0] * 1e3, x[order, 2] * 1e3, c=eps[order], s=3, cmap="inferno", vmin=0.0, vmax=vmax)
        ax.set_title(f"t = {t * 1e6:.1f} us")
        ax.set_xlabel("x (mm)")
        ax.set_ylabel("z (mm)")
        ax.set_aspect("equal")
        ax.set_xlim(-22, 22)
        ax.set_ylim(zmin - 2, 13)
    fig.colorbar(sc, ax=views, shrink=0.8, label="effective plastic strain")

    h = sim.energy_history()
    ax = fig.add_subplot(grid[1, :])
    t_us = h["time"] * 1e6
    for key, label in [
        ("kinetic", "kinetic"),
        ("internal", "internal"),
        ("plastic_work", "plastic work (part of internal)"),
        ("viscous_dissipation", "viscous dissipation (part of internal)"),
        ("total", "total"),
    ]:
        ax.plot(t_us, h[key] / 1e3, label=label)
    ax.set_xlabel("t (us)")
    ax.set_ylabel("energy (kJ)")
    ax.legend(fontsize=8, loc="lower center", bbox_to_anchor=(0.5, 1.0), ncol=5, frameon=False, title="energy accounts")
    fig.suptitle(f"{sim.name}: {sim.n_particles} particles; cut-away view of the half y <= 0")
    fig.savefig(args.out, dpi=110)
    print(f"figure: {args.out}")


if __name__ == "__main__":
    main()
