"""Exceptions raised by :mod:`sph`.

The compiled module raises these classes and sets the structured attributes below; ``str(e)`` is
always the core's message (for a :class:`ConfigError`, exactly what the ``sph`` CLI prints after
``error: ``).
"""

from __future__ import annotations

from typing import Optional


class SphError(Exception):
    """Base class of every error raised by :mod:`sph`."""


class ConfigError(SphError, ValueError):
    """A scenario (file, text, dict or particle arrays) that cannot be run as written.

    ``str(e)`` reads ``file:line: key `k`: message`` (the line and key parts when known).

    Attributes:
        file: Where the scenario came from: the path, ``"<string>"`` (or the name given to
            ``from_toml``), or ``"<dict>"``.
        line: 1-based line of the offending key in the TOML text, or None (always None for a
            dict-built scenario, whose TOML text is generated).
        key: Dotted key path such as ``material[0].eos.rho0``, or None.
        message: What is wrong and, where possible, what to write instead.
    """

    file: str = ""
    line: Optional[int] = None
    key: Optional[str] = None
    message: str = ""


class SimulationError(SphError):
    """A run that went unstable (a non-finite or non-physical value, or a collapsed time step).

    The simulation keeps the state of the failed step for inspection, but cannot be stepped
    again.

    Attributes:
        step: Step at which the problem was detected.
        time: Simulated time at that step (s).
        particle: Index of the offending particle.
        body: Name of its body.
        quantity: The quantity at fault (``density``, ``velocity``, ...).
        value: Its value (SI units).
        reason: Why it is a problem.
    """

    step: int = 0
    time: float = 0.0
    particle: int = 0
    body: str = ""
    quantity: str = ""
    value: float = 0.0
    reason: str = ""


class OutputExistsError(SphError, FileExistsError):
    """A directory that already holds results (a ``summary.json``, a ``checkpoint.bin`` or HDF5
    snapshots) was given to :meth:`Simulation.run` (``out=``) or :meth:`Simulation.save`
    without ``force=True``: nothing is written, as ``sph run`` refuses without ``--force``.

    Attributes:
        directory: The directory.
    """

    directory: str = ""


class RenderError(SphError):
    """:func:`sph.render` could not draw (the message is what ``sph render`` prints after
    ``error: ``).

    Attributes:
        exit_code: The exit code ``sph render`` gives for the same error: 2 for bad options or a
            run directory without snapshots to draw, 1 for a picture that could not be written
            or a snapshot that could not be read.
    """

    exit_code: int = 2


__all__ = ["SphError", "ConfigError", "SimulationError", "OutputExistsError", "RenderError"]
