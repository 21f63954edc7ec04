"""sph: three-dimensional Smoothed Particle Hydrodynamics for solids under impact.

Python bindings of the ``sph`` solver (Zhou, Liu & Lou 2006): the same strict scenario parser and
the same solver as the ``sph`` command line, driven from Python, with the particle fields as numpy
arrays. SI units throughout (m, kg, s, Pa, J/kg, K).

>>> import sph
>>> sim = sph.Simulation.from_file("scenarios/taylor/case07_iron.toml")  # doctest: +SKIP
>>> sim.run()                                                            # doctest: +SKIP
>>> sim.summary()["measures"]                                            # doctest: +SKIP

See ``docs/python.md`` for the full guide.
"""

from ._errors import ConfigError, SimulationError, SphError
from ._sph import FIELDS, Simulation, __version__, num_threads, set_num_threads

__all__ = [
    "FIELDS",
    "ConfigError",
    "SimulationError",
    "Simulation",
    "SphError",
    "__version__",
    "num_threads",
    "set_num_threads",
]
