"""The package as a complete front door: the `sph` console script, the run directory of
`Simulation.run(out=...)`, `sph.render`, the progress bar.

The console script is the one installed beside this interpreter (`pip install` of the package puts
it there); the exit-code and message comparisons with the Rust binary use the release CLI
(`SPH_CLI`, see conftest.py) and are skipped without it.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pytest

import sph
from conftest import DATA, REPO_ROOT, TINY_TAYLOR, UNSTABLE, assert_same, physics_summary

CASE07 = REPO_ROOT / "scenarios" / "taylor" / "case07_iron.toml"
#: The checkpoint ends with the stage timers (5 f64, wall-clock seconds), the one part of it that
#: depends on the machine and the moment.
CHECKPOINT_TIMERS_BYTES = 5 * 8


def console() -> Path:
    """The `sph` console script installed with the package (beside this interpreter)."""
    bindir = Path(sys.executable).parent
    for name in ("sph", "sph.exe"):
        if (bindir / name).is_file():
            return bindir / name
    pytest.fail(f"no `sph` console script in {bindir}: the package must install it ([project.scripts])")


def run_console(*args: str, timeout: float = 600) -> subprocess.CompletedProcess:
    return subprocess.run([str(console()), *args], capture_output=True, text=True, timeout=timeout)


def series_scenario(tmp_path: Path) -> Path:
    """The tiny Taylor bar with a snapshot every 1.5 us: snapshots at 0, 1.5, 3 and 4.5 us."""
    text = TINY_TAYLOR.read_text()
    assert "energy_every = 0.3e-6" in text
    path = tmp_path / "series.toml"
    path.write_text(text.replace("energy_every = 0.3e-6", "every = 1.5e-6\nenergy_every = 0.3e-6"))
    return path


def datasets(path: Path) -> dict:
    """Every dataset of an HDF5 file (by path) and the root attributes."""
    out = {}
    with h5py.File(path, "r") as f:
        f.visititems(lambda name, obj: out.__setitem__(name, obj[()]) if isinstance(obj, h5py.Dataset) else None)
        out["@attrs"] = {k: f.attrs[k] for k in f.attrs}
    return out


def assert_same_file(a: Path, b: Path) -> None:
    """Two snapshots with the same datasets, equal bit for bit (same dtype, shape and bytes)."""
    da, db = datasets(a), datasets(b)
    assert set(da) == set(db), (a, b)
    assert {"position", "velocity", "density", "pressure"} <= set(da), a
    for key in da:
        if key == "@attrs":
            assert set(da[key]) == set(db[key]), (a, b)
            for k in da[key]:
                assert np.array_equal(np.asarray(da[key][k]), np.asarray(db[key][k])), f"{a} @{k}"
            continue
        x, y = np.asarray(da[key]), np.asarray(db[key])
        assert x.dtype == y.dtype and x.shape == y.shape, f"{a}/{key}"
        if x.dtype == object:  # strings (body and material names)
            assert x.tolist() == y.tolist(), f"{a}/{key} differs from {b}"
        else:
            assert x.tobytes() == y.tobytes(), f"{a}/{key} differs from {b}"


def assert_same_snapshots(a: Path, b: Path) -> int:
    """The two run directories hold the same snapshot series, every dataset equal bit for bit,
    and the same XDMF; returns the number of snapshots."""
    names_a = sorted(p.name for p in a.glob("snap_*.h5"))
    names_b = sorted(p.name for p in b.glob("snap_*.h5"))
    assert names_a and names_a == names_b
    for name in names_a:
        assert_same_file(a / name, b / name)
    assert (a / "snapshots.xdmf").read_text() == (b / "snapshots.xdmf").read_text()
    return len(names_a)


def assert_same_results(a: Path, b: Path) -> None:
    """Same energy.csv and particles.csv (byte for byte) and the same summary.json but for
    timings."""
    for name in ("energy.csv", "particles.csv"):
        assert (a / name).read_bytes() == (b / name).read_bytes(), name
    sa = json.loads((a / "summary.json").read_text())
    sb = json.loads((b / "summary.json").read_text())
    assert set(sa) == set(sb)
    assert_same(physics_summary(sa), physics_summary(sb), rel=0.0)


def assert_same_checkpoint(a: Path, b: Path) -> None:
    ca, cb = (a / "checkpoint.bin").read_bytes(), (b / "checkpoint.bin").read_bytes()
    assert len(ca) == len(cb) and len(ca) > CHECKPOINT_TIMERS_BYTES
    assert ca[:-CHECKPOINT_TIMERS_BYTES] == cb[:-CHECKPOINT_TIMERS_BYTES]


# --- the console script --------------------------------------------------------------------------


def test_environment_is_bare() -> None:
    """In the test script's fresh environment (SPH_EXPECT_BARE_PATH=1) there is no Rust toolchain
    and no CMake on PATH: everything here comes from the wheel."""
    if os.environ.get("SPH_EXPECT_BARE_PATH") != "1":
        pytest.skip("only in the test script's fresh environment")
    for tool in ("cargo", "rustc", "cmake"):
        assert shutil.which(tool) is None, f"{tool} is on PATH: {shutil.which(tool)}"
    assert shutil.which("sph") == str(console())


def test_import_in_a_fresh_interpreter() -> None:
    proc = subprocess.run([sys.executable, "-c", "import sph; print(sph.__version__)"], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == sph.__version__


def test_console_runs_case07(tmp_path: Path) -> None:
    """The README's main job through the console script (about 15 s on 2 cores)."""
    cli = tmp_path / "cli"
    proc = run_console("run", str(CASE07), "--out", str(cli))
    assert proc.returncode == 0, proc.stderr
    assert "done:" in proc.stderr  # the CLI's report, not a silent run
    summary = json.loads((cli / "summary.json").read_text())
    assert summary["status"] == "completed"
    assert summary["scenario"] == "taylor_iron"
    assert 0.5 < summary["measures"]["length_ratio"] < 1.0
    for name in ("energy.csv", "particles.csv", "snapshots.xdmf", "snap_00000.h5", "checkpoint.bin"):
        assert (cli / name).is_file(), name
    # The final snapshot, read back with h5py, holds the final state of particles.csv.
    snap = datasets(sorted(cli.glob("snap_*.h5"))[-1])
    rows = np.loadtxt(cli / "particles.csv", delimiter=",", skiprows=1)
    np.testing.assert_array_equal(snap["position"], rows[:, 2:5])


def test_python_series_equals_the_cli_one(tmp_path: Path) -> None:
    """The HDF5 written from Python, read back with h5py, equals the CLI's bit for bit: a series
    of four snapshots, every dataset, with the XDMF; so do energy.csv, particles.csv,
    summary.json (but for timings) and the checkpoint (but for its wall-clock timers)."""
    scenario = series_scenario(tmp_path)
    proc = run_console("run", str(scenario), "--out", str(tmp_path / "cli"), "--quiet")
    assert proc.returncode == 0, proc.stderr
    sim = sph.Simulation.from_file(scenario)
    assert sim.run(out=tmp_path / "py", progress=False) == 150
    assert assert_same_snapshots(tmp_path / "cli", tmp_path / "py") == 4
    assert_same_results(tmp_path / "cli", tmp_path / "py")
    assert_same_checkpoint(tmp_path / "cli", tmp_path / "py")
    # The summary written is the simulation's own.
    written = json.loads((tmp_path / "py" / "summary.json").read_text())
    assert_same(physics_summary(written), physics_summary(sim.summary()), rel=0.0)


def exit_cases(tmp_path: Path) -> dict[str, list[str]]:
    unstable = tmp_path / "unstable.toml"
    unstable.write_text(UNSTABLE)
    return {
        "good": ["check", str(TINY_TAYLOR)],
        "malformed": ["check", str(DATA / "bad_key.toml")],
        "missing": ["check", str(tmp_path / "no_such_file.toml")],
        "unknown_subcommand": ["frobnicate"],
        "bad_option": ["run", str(TINY_TAYLOR), "--threads", "many"],
        "unstable": ["run", str(unstable), "--out", str(tmp_path / "unstable_out"), "--quiet"],
        "plan": ["plan", str(TINY_TAYLOR)],
        "schema": ["schema"],
    }


EXPECTED_CODES = {
    "good": 0,
    "malformed": 2,
    "missing": 2,
    "unknown_subcommand": 2,
    "bad_option": 2,
    "unstable": 1,
    "plan": 0,
    "schema": 0,
}


@pytest.mark.parametrize("case", sorted(EXPECTED_CODES))
def test_console_exit_codes(case: str, tmp_path: Path) -> None:
    proc = run_console(*exit_cases(tmp_path)[case])
    assert proc.returncode == EXPECTED_CODES[case], proc.stderr
    if case == "malformed":
        path = DATA / "bad_key.toml"
        assert proc.stderr.startswith(f"error: {path}:7: key `material[0].eos.rho`: ")
    if case == "missing":
        assert proc.stderr.startswith("error: ") and "no_such_file.toml" in proc.stderr
    if case == "schema":
        assert json.loads(proc.stdout)["title"]


@pytest.mark.parametrize("case", sorted(EXPECTED_CODES))
def test_console_matches_the_rust_binary(case: str, sph_cli: Path, tmp_path: Path) -> None:
    """Same exit code, stdout and stderr as the Rust binary (timings aside)."""
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    py = run_console(*exit_cases(tmp_path / "a")[case])
    rs = subprocess.run([str(sph_cli), *exit_cases(tmp_path / "b")[case]], capture_output=True, text=True, timeout=600)
    assert py.returncode == rs.returncode
    norm = lambda s: s.replace(str(tmp_path / "a"), "DIR").replace(str(tmp_path / "b"), "DIR")  # noqa: E731
    assert norm(py.stdout) == norm(rs.stdout)
    assert norm(py.stderr) == norm(rs.stderr)


def test_python_m_sph_is_the_command() -> None:
    proc = subprocess.run([sys.executable, "-m", "sph", "check", str(DATA / "bad_key.toml")], capture_output=True, text=True)
    assert proc.returncode == 2
    assert proc.stderr.startswith(f"error: {DATA / 'bad_key.toml'}:7: ")


# --- run(out=...) ----------------------------------------------------------------------------------


def test_results_are_not_replaced_without_force(tmp_path: Path) -> None:
    out = tmp_path / "run"
    sph.Simulation.from_file(TINY_TAYLOR).run(out=out, progress=False)
    before = (out / "summary.json").read_bytes()
    other = sph.Simulation.from_file(TINY_TAYLOR)
    with pytest.raises(sph.OutputExistsError) as info:
        other.run(out=out, progress=False)
    assert isinstance(info.value, FileExistsError) and isinstance(info.value, sph.SphError)
    assert info.value.directory == str(out)
    assert "force=True" in str(info.value)
    assert other.step_count == 0, "nothing is run when the directory is refused"
    with pytest.raises(sph.OutputExistsError):
        other.save(out)
    assert (out / "summary.json").read_bytes() == before
    # The CLI refuses it too, and force replaces it.
    proc = run_console("run", str(TINY_TAYLOR), "--out", str(out), "--quiet")
    assert proc.returncode == 2 and "--force" in proc.stderr
    other.run(out=out, force=True, progress=False)
    assert json.loads((out / "summary.json").read_text())["status"] == "completed"
    other.save(out, force=True)
    # save into a fresh directory writes the three files.
    other.save(tmp_path / "saved")
    assert sorted(p.name for p in (tmp_path / "saved").iterdir()) == ["energy.csv", "particles.csv", "summary.json"]


def test_split_run_continues_its_directory(tmp_path: Path) -> None:
    """run(until=..., out=D) then run(out=D) gives the series of one uninterrupted run, with the
    state at the stop as one more snapshot (the final state of the paused directory, as `sph run`
    writes at Ctrl-C); the stop leaves a checkpoint that `sph run --resume` continues to the same
    end."""
    scenario = series_scenario(tmp_path)
    whole = sph.Simulation.from_file(scenario)
    whole.run(out=tmp_path / "whole", progress=False)

    split = sph.Simulation.from_file(scenario)
    split.run(until=2.0e-6, out=tmp_path / "split", progress=False)
    paused = json.loads((tmp_path / "split" / "summary.json").read_text())
    assert paused["status"] == "incomplete" and paused["steps"] == split.step_count
    assert (tmp_path / "split" / "checkpoint.bin").is_file()
    # The CLI continues the paused directory from its checkpoint ...
    resumed_dir = tmp_path / "resumed"
    shutil.copytree(tmp_path / "split", resumed_dir)
    proc = run_console("run", "--resume", str(resumed_dir), "--quiet")
    assert proc.returncode == 0, proc.stderr
    # ... and so does Python, into its own directory, without force.
    split.run(out=tmp_path / "split", progress=False)
    w = sorted((tmp_path / "whole").glob("snap_*.h5"))
    assert len(w) == 4
    for d in (tmp_path / "split", resumed_dir):
        s = sorted(d.glob("snap_*.h5"))
        assert len(s) == 5, d
        for x, y in zip(w, s[:2] + s[3:]):
            assert_same_file(x, y)
        with h5py.File(s[2], "r") as f:
            assert f.attrs["step"] == paused["steps"]
        for name in ("energy.csv", "particles.csv"):
            assert (tmp_path / "whole" / name).read_bytes() == (d / name).read_bytes(), (d, name)
        assert json.loads((d / "summary.json").read_text())["status"] == "completed"
    assert assert_same_snapshots(tmp_path / "split", resumed_dir) == 5


def test_failed_run_directory_matches_the_cli(tmp_path: Path) -> None:
    """An unstable run: the last good state as the final one, the failed one beside it."""
    scenario = tmp_path / "unstable.toml"
    scenario.write_text(UNSTABLE)
    proc = run_console("run", str(scenario), "--out", str(tmp_path / "cli"), "--quiet")
    assert proc.returncode == 1
    sim = sph.Simulation.from_file(scenario)
    with pytest.raises(sph.SimulationError):
        sim.run(out=tmp_path / "py", progress=False)
    for name in ("particles.csv", "particles_failed.csv", "energy.csv"):
        assert (tmp_path / "cli" / name).read_bytes() == (tmp_path / "py" / name).read_bytes(), name
    cli = json.loads((tmp_path / "cli" / "summary.json").read_text())
    py = json.loads((tmp_path / "py" / "summary.json").read_text())
    assert py["status"] == "failed" and py["final_state"] == "last_good"
    assert py["failed_state_file"] == "particles_failed.csv"
    assert_same(physics_summary(cli), physics_summary(py), rel=0.0)
    assert_same_snapshots(tmp_path / "cli", tmp_path / "py")


def test_bad_checkpoint_interval(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="checkpoint_every"):
        sph.Simulation.from_file(TINY_TAYLOR).run(out=tmp_path / "x", checkpoint_every=0.0, progress=False)


# --- render ----------------------------------------------------------------------------------------


def test_render_draws_the_cli_pictures(tmp_path: Path) -> None:
    scenario = series_scenario(tmp_path)
    sph.Simulation.from_file(scenario).run(out=tmp_path / "run", progress=False)
    paths = sph.render(tmp_path / "run", all=True, field="pressure", view="top,3d", size=(400, 300), out=tmp_path / "py")
    names = [p.name for p in paths]
    assert names == [f"snap_0000{k}_{v}_pressure.png" for k in range(4) for v in ("top", "3d")] + ["energy.png"]
    proc = run_console(
        "render", str(tmp_path / "run"), "--all", "--field", "pressure", "--view", "top,3d",
        "--size", "400x300", "--out", str(tmp_path / "cli"),
    )
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.split() == [str(tmp_path / "cli" / n) for n in names]
    for n in names:
        png = (tmp_path / "py" / n).read_bytes()
        assert png[:8] == b"\x89PNG\r\n\x1a\n"
        assert png == (tmp_path / "cli" / n).read_bytes(), n
    # Default: the last snapshot in three views and the energy history, into run/pictures.
    default = sph.render(tmp_path / "run")
    assert [p.name for p in default] == [f"snap_00003_{v}_material.png" for v in ("top", "side", "3d")] + ["energy.png"]
    assert all(p.parent == tmp_path / "run" / "pictures" and p.is_file() for p in default)


def test_render_errors_are_the_cli_ones(tmp_path: Path) -> None:
    sph.Simulation.from_file(TINY_TAYLOR).run(out=tmp_path / "run", progress=False)
    with pytest.raises(sph.RenderError) as info:
        sph.render(tmp_path / "run", view="front")
    assert info.value.exit_code == 2
    proc = run_console("render", str(tmp_path / "run"), "--view", "front")
    assert proc.returncode == 2
    assert proc.stderr.strip() == f"error: {info.value}"
    with pytest.raises(sph.RenderError) as info:
        sph.render(tmp_path / "nothing_here")
    assert info.value.exit_code == 2 and "no such run directory" in str(info.value)


# --- progress --------------------------------------------------------------------------------------


def test_progress_bar_with_tqdm(capsys: pytest.CaptureFixture[str]) -> None:
    pytest.importorskip("tqdm")
    sim = sph.Simulation.from_file(TINY_TAYLOR)
    sim.run(progress=True)
    err = capsys.readouterr().err
    assert "tiny_taylor" in err and "100%" in err and "step 150" in err
    sim = sph.Simulation.from_file(TINY_TAYLOR)
    sim.run(progress=False)
    assert capsys.readouterr().err == ""


def test_progress_is_silent_without_tqdm(monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    # A None entry in sys.modules makes `from tqdm.auto import tqdm` raise ImportError.
    monkeypatch.setitem(sys.modules, "tqdm", None)
    monkeypatch.setitem(sys.modules, "tqdm.auto", None)
    sim = sph.Simulation.from_file(TINY_TAYLOR)
    assert sim.run() == 150
    assert capsys.readouterr().err == ""
    with pytest.raises(ImportError, match="pip install tqdm"):
        sph.Simulation.from_file(TINY_TAYLOR).run(progress=True)


# --- Ctrl-C ----------------------------------------------------------------------------------------


def default_sigint() -> None:
    """In the child before it starts: Ctrl-C's default disposition. A test suite started in the
    background (`cmd &` in a script, `nohup`) ignores SIGINT, the ignoring is inherited, and an
    interpreter that starts with SIGINT ignored installs no KeyboardInterrupt handler."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_DFL)


def interrupt_after(proc: subprocess.Popen, marker: str) -> str:
    """Read stderr lines until one holds `marker`, then send SIGINT; the lines read."""
    import signal

    seen = []
    assert proc.stderr is not None
    for line in proc.stderr:
        seen.append(line)
        if marker in line:
            break
    proc.send_signal(signal.SIGINT)
    return "".join(seen)


@pytest.mark.skipif(sys.platform == "win32", reason="SIGINT")
def test_ctrl_c_stops_the_console_run_with_a_checkpoint(tmp_path: Path) -> None:
    """`sph run` from the console script: Ctrl-C stops after the step, writes a checkpoint and the
    outputs, and exits with 130, as the binary does; `--resume` then finishes the run."""
    out = tmp_path / "run"
    proc = subprocess.Popen(
        [str(console()), "run", str(CASE07), "--out", str(out)],
        stderr=subprocess.PIPE,
        text=True,
        preexec_fn=default_sigint,
    )
    head = interrupt_after(proc, "sph: taylor_iron with")
    _, rest = proc.communicate(timeout=300)
    assert proc.returncode == 130, head + rest
    assert "interrupted at t =" in rest and "sph run --resume" in rest
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "interrupted"
    assert (out / "checkpoint.bin").is_file()


@pytest.mark.skipif(sys.platform == "win32", reason="SIGINT")
def test_ctrl_c_in_python_writes_a_checkpoint(tmp_path: Path) -> None:
    """`run(out=...)` interrupted by Ctrl-C raises KeyboardInterrupt after writing the state it
    stopped at and a checkpoint (test_split_run_continues_its_directory resumes such a one)."""
    out = tmp_path / "run"
    script = (
        "import sys, sph\n"
        f"sim = sph.Simulation.from_file({str(CASE07)!r})\n"
        "def cb(s):\n"
        "    print('running', file=sys.stderr, flush=True)\n"
        "try:\n"
        f"    sim.run(out={str(out)!r}, progress=False, callback=cb, every=20)\n"
        "except KeyboardInterrupt:\n"
        "    print('KeyboardInterrupt at step', sim.step_count, file=sys.stderr)\n"
        "    sys.exit(7)\n"
    )
    proc = subprocess.Popen(
        [sys.executable, "-c", script], stderr=subprocess.PIPE, text=True, preexec_fn=default_sigint
    )
    interrupt_after(proc, "running")
    _, rest = proc.communicate(timeout=300)
    assert proc.returncode == 7, rest
    step = int(rest.split("KeyboardInterrupt at step")[1].split()[0])
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "interrupted" and summary["steps"] == step
    assert (out / "checkpoint.bin").is_file()
    with h5py.File(sorted(out.glob("snap_*.h5"))[-1], "r") as f:
        assert f.attrs["step"] == step
