"""The first start: compiling the LP kernels, said aloud, once per computer.

The engine's compiled kernels (the ``@njit`` functions of the core modules that import numba)
are compiled to machine code the first time they are imported and cached in the user's folder
(``userdirs.kernel_cache_folder``); later starts load them in about a second. That first compile
takes 15 s to a minute, so the window shows a progress splash (``app/splash.py``) and the
command line says so, rather than wait in silence.

``find_kernels`` finds those modules by reading the core's source (no import: that is what
compiles them), counts their kernels, finds the modules that load them at import (the project's
convention: a top-level ``_load()`` call, as in ``lp/kernel.py``, ``lp/culling.py`` and
``geometry/polytopes.py``) and derives a key from what numba's cache depends on (the kernel
modules' paths and text, numba's and Python's versions, this computer). ``ready`` tells whether
a compile with that key finished here before; ``compile_kernels`` imports the loading modules,
reporting each kernel numba actually compiles (a kernel loaded from the cache is not reported),
then records the key.
"""

from __future__ import annotations

import hashlib
import importlib
import importlib.metadata
import importlib.util
import os
import platform
import re
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from .userdirs import kernel_cache_folder

__all__ = ["Kernels", "compile_kernels", "find_kernels", "ready"]

_USES_NUMBA = re.compile(r"^(?:from numba\b|import numba\b)", re.MULTILINE)
_KERNEL = re.compile(r"^\s*@(?:numba\.)?n?jit\b", re.MULTILINE)
_LOADS = re.compile(r"^_load\(\)$", re.MULTILINE)
_STAMP = "compiled"


@dataclass(frozen=True)
class Kernels:
    """The core modules with compiled kernels, the modules that load them at import, how many
    kernels, the cache's key."""

    modules: tuple[str, ...]
    loaders: tuple[str, ...]
    count: int
    key: str


def find_kernels(package: str = "rockslice_gui.core") -> Kernels:
    """The modules of ``package`` (and its sub-packages) that compile kernels, read from their
    source; only the package itself is imported (core's ``__init__`` files import nothing)."""
    spec = importlib.util.find_spec(package)
    assert spec is not None and spec.submodule_search_locations, f"{package} is not a package"
    folder = Path(next(iter(spec.submodule_search_locations)))
    key = hashlib.sha256()
    for part in (_version("numba"), sys.version, platform.machine(), platform.node()):
        key.update(part.encode())
    modules, loaders, count = [], [], 0
    for path in sorted(folder.rglob("*.py")):
        text = path.read_text(encoding="utf-8")
        name = ".".join((package, *path.relative_to(folder).with_suffix("").parts))
        if _USES_NUMBA.search(text) and _KERNEL.search(text):
            modules.append(name)
            count += len(_KERNEL.findall(text))
            key.update(str(path).encode() + text.encode())  # numba's cache is per source file
        if _LOADS.search(text):
            loaders.append(name)
    return Kernels(tuple(modules), tuple(loaders), count, key.hexdigest())


def _version(package: str) -> str:
    try:
        return importlib.metadata.version(package)
    except importlib.metadata.PackageNotFoundError:  # a bundle without the metadata
        return "?"


def ready(kernels: Kernels) -> bool:
    """Whether the kernels were compiled with this key here before (so they load from the cache)."""
    try:
        return (kernel_cache_folder() / _STAMP).read_text(encoding="utf-8") == kernels.key
    except OSError:
        return False


def compile_kernels(kernels: Kernels, compiling: Callable[[str], None]) -> None:
    """Import the loading modules (loading or compiling the kernels); ``compiling(name)`` is
    called, in the compiling thread, as numba starts compiling each of them that was not in the cache
    (once a kernel, whatever its signatures; numba's own helpers it compiles on the way are not
    counted)."""
    from numba.core import event

    started: set[tuple[str, str]] = set()

    class Listener(event.Listener):
        def on_start(self, event_: event.Event) -> None:
            function = event_.data["dispatcher"].py_func
            kernel = (function.__module__, function.__qualname__)
            if kernel[0] in kernels.modules and kernel not in started:
                started.add(kernel)
                compiling(function.__name__)

        def on_end(self, event_: event.Event) -> None:
            pass

    with event.install_listener("numba:compile", Listener()):
        for module in kernels.loaders:
            importlib.import_module(module)
    _record(kernels.key)


def _record(key: str) -> None:
    folder = kernel_cache_folder()
    try:
        folder.mkdir(parents=True, exist_ok=True)
        temporary = folder / f"{_STAMP}.{os.getpid()}"
        temporary.write_text(key, encoding="utf-8")
        temporary.replace(folder / _STAMP)
    except OSError:  # no writable cache: numba said so already, the next start compiles again
        pass
