"""sph: three-dimensional Smoothed Particle Hydrodynamics for solids under impact.

Python bindings of the ``sph`` solver (Zhou, Liu & Lou 2006): the same strict scenario parser and
the same solver as the ``sph`` command line, driven from Python, with the particle fields as numpy
arrays. SI units throughout (m, kg, s, Pa, J/kg, K).

>>> import sph
>>> sim = sph.Simulation.from_file("scenarios/taylor/case07_iron.toml")  # doctest: +SKIP
>>> sim.run()                                                            # doctest: +SKIP
>>> sim.summary()["measures"]                                            # doctest: +SKIP
>>> sim2 = sph.Simulation.from_file("scenarios/taylor/case07_iron.toml")  # doctest: +SKIP
>>> sim2.run(out="out/taylor_iron")  # the run directory of `sph run`     # doctest: +SKIP
>>> sph.render("out/taylor_iron")    # the pictures of `sph render`       # doctest: +SKIP

Installing the package also installs the ``sph`` command (the Rust CLI's command line).
See ``docs/python.md`` for the full guide.
"""

from ._errors import ConfigError, OutputExistsError, RenderError, SimulationError, SphError
from ._render import render
from ._sph import FIELDS, Simulation, __version__, num_threads, set_num_threads

__all__ = [
    "FIELDS",
    "ConfigError",
    "OutputExistsError",
    "RenderError",
    "SimulationError",
    "Simulation",
    "SphError",
    "__version__",
    "num_threads",
    "render",
    "set_num_threads",
]
