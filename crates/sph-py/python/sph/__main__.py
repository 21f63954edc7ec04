"""``python -m sph ...``: the ``sph`` command (see :mod:`sph._cli`)."""

from ._cli import main

main()
