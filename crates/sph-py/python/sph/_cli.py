"""The ``sph`` command of the Python package (console script ``sph = "sph._cli:main"``).

It runs the command line of the Rust binary (``run``, ``check``, ``plan``, ``render``,
``study``, ``schema``), compiled into the extension module: same options, same output, same exit
codes (0 success, 1 a failed run, 2 bad input, 130 a run stopped by Ctrl-C). ``python -m sph``
is the same command.
"""

from __future__ import annotations

import signal
import sys
from typing import List, Optional

from ._sph import _cli_main

__all__ = ["main"]


def main(argv: Optional[List[str]] = None) -> None:
    """Run the ``sph`` command with ``argv`` (default ``sys.argv[1:]``) and exit with its code."""
    args = sys.argv[1:] if argv is None else list(argv)
    # As in the binary, Ctrl-C ends the process (Python's handler would only be seen once the
    # command returned); `sph run` installs its own handler, which stops the run after the
    # current step, writes a checkpoint and exits with 130.
    if hasattr(signal, "SIGINT"):
        signal.signal(signal.SIGINT, signal.SIG_DFL)
    sys.stdout.flush()
    sys.exit(_cli_main(["sph", *args]))
