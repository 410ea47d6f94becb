"""Where the window freezes (issue 24): ``rockslice-gui --report-stalls`` (or the environment
variable ``ROCKSLICE_REPORT_STALLS=1``) prints, on standard error, one line for every pause of
the GUI thread over 50 ms, with what it was running::

    stall: 212 ms in rockslice_gui/ui/views/view3d.py:301 _new_outcome (numpy/linalg/linalg.py:57 inv)

The GUI thread beats a 10 ms timer that stamps the time; a daemon thread looks at the stamp
every 10 ms and, while it is older than two beats, samples the GUI thread's Python stack. When
the beat resumes, the pause is reported with the innermost frame of this package seen most
often among the samples (and, in brackets, the innermost frame of all when that is elsewhere).
Native code that holds the interpreter lock lets no sample be taken. When the watchdog itself
wakes that late, it looks at the other threads: the one that held the lock is where its native
call returned to, and the pause says so (``in native code; the lock held by slice-3 at ...``).
"""

from __future__ import annotations

import os
import sys
import threading
import time
from collections import Counter
from dataclasses import dataclass
from pathlib import Path
from types import FrameType
from typing import TextIO

from PySide6.QtCore import QObject, Qt, QTimer

__all__ = ["ENVIRONMENT", "Stall", "StallWatch", "wanted"]

ENVIRONMENT = "ROCKSLICE_REPORT_STALLS"
THRESHOLD = 0.050
"""Seconds: a longer pause of the GUI thread is a stall (the project's standard)."""
_BEAT_MS = 10
_PACKAGE = Path(__file__).resolve().parent.parent
_ROOT = _PACKAGE.parent
_OWN = Path(__file__).resolve()


def wanted(flag: bool = False) -> bool:
    """Whether stalls are to be reported: the command-line ``flag`` or ``ROCKSLICE_REPORT_STALLS``."""
    return flag or os.environ.get(ENVIRONMENT, "").strip() not in ("", "0")


@dataclass(frozen=True)
class Stall:
    """One pause of the GUI thread: its ``seconds``, the innermost frame of the package seen most
    often while it lasted (``where``) and the innermost frame of all (``inside``), each as
    ``file:line function``; ``""`` when no sample was taken."""

    seconds: float
    where: str
    inside: str
    holder: str = ""
    """The thread that held the interpreter lock (``name at file:line function``), when known."""

    def __str__(self) -> str:
        where = self.where or self.inside or "native code"
        inside = f" ({self.inside})" if self.where and self.inside != self.where else ""
        holder = f"; the lock held by {self.holder}" if self.holder else ""
        return f"stall: {self.seconds * 1000:.0f} ms in {where}{inside}{holder}"


def _place(frame: FrameType) -> str:
    path = Path(frame.f_code.co_filename)
    try:
        name = path.resolve().relative_to(_ROOT).as_posix()
    except ValueError:
        parts = path.parts
        name = "/".join(parts[parts.index("site-packages") + 1 :]) if "site-packages" in parts else path.name
    return f"{name}:{frame.f_lineno} {frame.f_code.co_name}"


def _ours(frame: FrameType) -> bool:
    path = Path(frame.f_code.co_filename).resolve()
    return path != _OWN and path.is_relative_to(_PACKAGE)


def _sample(frame: FrameType | None) -> tuple[str, str]:
    """(the innermost frame of the package, the innermost frame) of a stack, as places."""
    if frame is None:
        return "", ""
    inside = _place(frame)
    while frame is not None and not _ours(frame):
        frame = frame.f_back
    return ("" if frame is None else _place(frame)), inside


def _holder(frames: dict[int, FrameType], besides: tuple[int, ...]) -> str:
    """The first other thread running the package's code, as ``name at file:line function``:
    when the watchdog wakes late, the interpreter lock was held, most likely by it."""
    names = {thread.ident: thread.name for thread in threading.enumerate()}
    for ident, frame in frames.items():
        if ident in besides:
            continue
        place, _ = _sample(frame)
        if place:
            return f"{names.get(ident, ident)} at {place}"
    return ""


class StallWatch(QObject):
    """Watches the thread it is made in (the GUI thread); see the module docstring.

    ``stalls`` lists every stall seen since it started (for benchmarks and tests); each is also
    written to ``stream`` (standard error) unless that is ``None``."""

    def __init__(self, parent: QObject | None = None, stream: TextIO | None = sys.stderr) -> None:
        super().__init__(parent)
        self.stalls: list[Stall] = []
        self.stream = stream
        self._gui = threading.get_ident()
        self._lock = threading.Lock()
        self._samples: Counter[tuple[str, str]] = Counter()
        self._holders: Counter[str] = Counter()
        self._beat = time.monotonic()
        self._stop = threading.Event()
        self._timer = QTimer(self)
        self._timer.setTimerType(Qt.TimerType.PreciseTimer)
        self._timer.timeout.connect(self._on_beat)
        self._timer.start(_BEAT_MS)
        self._watcher = threading.Thread(target=self._watch, name="rockslice-stalls", daemon=True)
        self._watcher.start()
        self.destroyed.connect(self._stop.set)

    def stop(self) -> None:
        """Stop watching (the stalls seen stay in ``stalls``)."""
        self._timer.stop()
        self._stop.set()
        self._watcher.join(1.0)

    def _on_beat(self) -> None:
        now = time.monotonic()
        pause = now - self._beat - _BEAT_MS / 1000
        with self._lock:
            self._beat = now
            samples, self._samples = self._samples, Counter()
            holders, self._holders = self._holders, Counter()
        if pause <= THRESHOLD:
            return
        where = Counter({place: count for (place, _), count in samples.items() if place})
        most = where.most_common(1)[0][0] if where else ""
        insides = Counter({inside: n for (place, inside), n in samples.items() if place == most})
        holder = holders.most_common(1)[0][0] if holders else ""
        stall = Stall(pause, most, insides.most_common(1)[0][0] if insides else "", holder)
        self.stalls.append(stall)
        if self.stream is not None:
            print(stall, file=self.stream, flush=True)

    def _watch(self) -> None:
        """In the watchdog thread: sample the GUI thread's stack while its beat is late."""
        me = threading.get_ident()
        slept = time.monotonic()
        while not self._stop.wait(_BEAT_MS / 1000):
            woke = time.monotonic()
            overslept, slept = woke - slept > 4 * _BEAT_MS / 1000, woke
            with self._lock:
                late = woke - self._beat > 2 * _BEAT_MS / 1000
            if not late:
                continue
            frames = sys._current_frames()
            sample = _sample(frames.get(self._gui))
            holder = _holder(frames, (self._gui, me)) if overslept else ""
            with self._lock:
                if time.monotonic() - self._beat > 2 * _BEAT_MS / 1000:  # still the same pause
                    self._samples[sample] += 1
                    if holder:
                        self._holders[holder] += 1
