"""The installed commands ``rockslice`` and ``rockslice-gui``: the first start compiles the LP
kernels with a word about it (``warmup``), then the command runs.

Nothing heavy is imported before the check: on a start whose kernels are cached (``warmup.ready``)
it costs a few file reads, and the command imports what it needs as usual. A ``--screenshot`` run
of the window ends its process as soon as the picture is written and the window closed: tearing
down Qt, VTK and the interpreter's modules would add 1-3 s that the caller waits for and nothing
is left to save.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Sequence
from functools import cache

from .desktop import DESKTOP_FLAGS
from .warmup import compile_kernels, find_kernels, ready

__all__ = ["cli", "gui"]


def gui(argv: Sequence[str] | None = None) -> int:
    """``rockslice-gui``: the window (``app.main``), after a splash while the kernels compile."""
    args = sys.argv[1:] if argv is None else list(argv)
    if len(args) == 1 and args[0] in DESKTOP_FLAGS:  # only files to write: no kernels, no Qt
        return DESKTOP_FLAGS[args[0]][0]()
    kernels = find_kernels()
    if not ready(kernels):
        from PySide6.QtWidgets import QApplication

        from .app.splash import compile_with_splash

        _app = QApplication.instance() or QApplication(sys.argv[:1])  # kept; app.main.application() styles it
        compile_with_splash(kernels)
    from .app.main import build_parser, main

    status = main(args)
    if status == 0 and build_parser().parse_args(args).screenshot is not None:
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(status)  # the picture is written and the window closed (see the module's docstring)
    return status


def cli(argv: Sequence[str] | None = None) -> int:
    """``rockslice``: the command line (``cli``), saying so on stderr while the kernels compile."""
    kernels = find_kernels()
    if not ready(kernels):
        compile_kernels(kernels, lambda name: _say_compiling())
    from .cli import main

    return main(argv)


@cache
def _say_compiling() -> None:
    print(
        "rockslice: compiling the LP kernels for this computer (first run only, up to a minute)",
        file=sys.stderr,
    )
