"""The progress display of :meth:`sph.Simulation.run`: a tqdm bar (``tqdm.auto``, so a widget in
notebooks and text in terminals) when tqdm is installed, nothing otherwise. tqdm is optional
(``pip install tqdm``, or the ``progress`` extra).

The compiled ``run`` calls :func:`start` once, ``update(sim)`` whenever it holds the interpreter
lock between stretches of steps (at least every 50 ms of work), and ``close()`` at the end.
"""

from __future__ import annotations

from typing import Any, Optional


class _Bar:
    """A tqdm bar over the simulated time, 0 to 100 % of the end time."""

    def __init__(self, tqdm: Any, sim: Any) -> None:
        self._end = float(sim.end_time)
        self._shown = self._fraction(sim)
        self._bar = tqdm(
            total=100.0,
            initial=self._shown,
            desc=str(sim.name),
            unit="%",
            bar_format="{desc}: {percentage:3.0f}%|{bar}| [{elapsed}<{remaining}{postfix}]",
            dynamic_ncols=True,
            mininterval=0.5,
        )
        self._post(sim)

    def _fraction(self, sim: Any) -> float:
        return min(max(100.0 * float(sim.time) / self._end, 0.0), 100.0) if self._end > 0 else 100.0

    def _post(self, sim: Any) -> None:
        self._bar.set_postfix_str(f"t = {sim.time:.4e} s, step {sim.step_count}", refresh=False)

    def update(self, sim: Any) -> None:
        now = self._fraction(sim)
        self._post(sim)
        self._bar.update(now - self._shown)
        self._shown = now

    def close(self) -> None:
        self._bar.close()


def start(progress: Optional[bool], sim: Any) -> Optional[_Bar]:
    """The bar for a call of ``run``: ``progress`` None shows one when tqdm is installed, True
    always (ImportError without tqdm), False never."""
    if progress is False:
        return None
    try:
        from tqdm.auto import tqdm
    except ImportError:
        if progress:
            raise ImportError("progress=True needs tqdm: pip install tqdm") from None
        return None
    return _Bar(tqdm, sim)
