"""``sph.render``: the pictures of ``sph render``, from Python."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Iterable, List, Optional, Sequence, Tuple, Union

from ._sph import _render

__all__ = ["render"]

_PathLike = Union[str, "os.PathLike[str]"]


def _list(value: Union[None, float, int, Iterable], kind: type) -> list:
    if value is None:
        return []
    if isinstance(value, (int, float)):
        return [kind(value)]
    return [kind(v) for v in value]


def render(
    run_dir: _PathLike,
    *,
    time: Union[None, float, Sequence[float]] = None,
    snapshot: Union[None, int, Sequence[int]] = None,
    all: bool = False,
    field: str = "material",
    view: Union[str, Sequence[str]] = ("top", "side", "3d"),
    out: Optional[_PathLike] = None,
    size: Union[str, Tuple[int, int]] = (1200, 900),
    range: Optional[Tuple[float, float]] = None,
    energy: bool = True,
) -> List[Path]:
    """Draw the PNG pictures of a run directory, exactly as ``sph render`` does.

    The run directory is one that ``sph run`` or ``Simulation.run(out=...)`` wrote. Pictures go
    to ``out`` (default ``run_dir/pictures``), named ``snap_NNNNN_<view>_<field>.png``, with
    ``energy.png`` (the energy history, unless ``energy=False``) and ``fragments.png`` (when
    the run has ``fragments.csv``); pictures of the same names are replaced, as by the CLI.

    Args:
        run_dir: The run directory (``snap_*.h5``, ``energy.csv``).
        time: Simulated time(s) to draw, s: the nearest snapshot to each (``--time``).
        snapshot: Snapshot number(s), ``snap_00003.h5`` is 3 (``--snapshot``).
        all: Every snapshot (``--all``). Default: the last snapshot.
        field: Colouring: ``material``, ``body``, ``speed`` or a field name (``--field``).
        view: ``top`` (x-y), ``side`` (x-z), ``3d``; a sequence or a comma-separated string.
        out: Output directory.
        size: ``(width, height)`` in pixels or ``"WIDTHxHEIGHT"``.
        range: Colour range ``(min, max)`` of the field, SI units (default: over the pictures).
        energy: Draw the energy history.

    Returns the paths written, in order.

    Raises:
        sph.RenderError: what ``sph render`` reports; ``exit_code`` is its exit code (2 bad
            options or nothing to draw, 1 a snapshot unreadable or a picture unwritable).
    """
    views = view.split(",") if isinstance(view, str) else [str(v) for v in view]
    size_text = size if isinstance(size, str) else f"{int(size[0])}x{int(size[1])}"
    paths = _render(
        os.fspath(run_dir),
        _list(time, float),
        _list(snapshot, int),
        bool(all),
        str(field),
        [v.strip() for v in views],
        None if out is None else os.fspath(out),
        size_text,
        _list(range, float),
        not energy,
    )
    return [Path(p) for p in paths]
