"""The first start's splash: the LP kernels being compiled, kernel by kernel, never a silent wait.

``compile_with_splash(kernels)`` compiles (``warmup.compile_kernels``) in a worker thread while the
event loop runs; as soon as numba starts compiling a kernel that was not in the cache, a splash
shows the program's icon, why it waits ("first start on this computer only"), a progress bar of
the kernels compiled so far and the one being compiled. When the kernels load from the cache the
splash never appears. An error in the compile is raised here, in the caller's thread.
"""

from __future__ import annotations

import threading

from PySide6.QtCore import QEventLoop, Qt, QTimer
from PySide6.QtGui import QIcon
from PySide6.QtWidgets import QApplication, QHBoxLayout, QLabel, QProgressBar, QVBoxLayout, QWidget

from ..bundled import resource
from ..warmup import Kernels, compile_kernels

__all__ = ["KernelSplash", "compile_with_splash"]

_POLL_MS = 100


class KernelSplash(QWidget):
    """A frameless splash: icon, title, the reason for the wait and a bar of ``total`` kernels."""

    def __init__(self, total: int) -> None:
        super().__init__(None, Qt.WindowType.SplashScreen | Qt.WindowType.WindowStaysOnTopHint)
        self.setObjectName("kernelSplash")
        icon = QLabel()
        icon.setPixmap(QIcon(str(resource("icons", "rockslice.svg"))).pixmap(64, 64))
        title = QLabel("<b>rockslice</b> — preparing the LP kernels")
        reason = QLabel(
            "The first start on this computer compiles the engine's linear-programming kernels to "
            "machine code (up to a minute). Later starts load them at once."
        )
        reason.setWordWrap(True)
        self.bar = QProgressBar()
        self.bar.setRange(0, max(total, 1))
        self.bar.setFormat("%v of %m kernels")
        self.current = QLabel(" ")
        text = QVBoxLayout()
        for widget in (title, reason, self.bar, self.current):
            text.addWidget(widget)
        row = QHBoxLayout(self)
        row.setContentsMargins(20, 20, 20, 20)
        row.addWidget(icon, 0, Qt.AlignmentFlag.AlignTop)
        row.addLayout(text)
        self.setFixedWidth(520)

    def show_kernel(self, done: int, name: str) -> None:
        """``done`` kernels compiled before ``name``, which numba is compiling now."""
        self.bar.setValue(min(done, self.bar.maximum()))
        self.current.setText(f"compiling {name}…")


def compile_with_splash(kernels: Kernels) -> KernelSplash | None:
    """Compile or load the kernels, with the splash if they are compiled; returns the splash
    shown (closed by then), or None when none was needed. Needs a QApplication."""
    app = QApplication.instance()
    assert app is not None, "compile_with_splash needs a QApplication"
    names: list[str] = []
    failure: list[BaseException] = []

    def work() -> None:
        try:
            compile_kernels(kernels, names.append)
        except BaseException as error:  # raised again in the caller's thread
            failure.append(error)

    worker = threading.Thread(target=work, name="kernel-compile", daemon=True)
    splash: KernelSplash | None = None
    loop = QEventLoop()
    shown = 0

    def poll() -> None:
        nonlocal splash, shown
        if names and splash is None:
            splash = KernelSplash(kernels.count)
            screen = app.primaryScreen().availableGeometry()
            splash.move(screen.center() - splash.rect().center())
            splash.show()
        if splash is not None and len(names) != shown:
            shown = len(names)
            splash.show_kernel(shown - 1, names[-1])
        if not worker.is_alive():
            loop.quit()

    timer = QTimer()
    timer.timeout.connect(poll)
    worker.start()
    timer.start(_POLL_MS)
    loop.exec()
    timer.stop()
    worker.join()
    if splash is not None:
        splash.bar.setValue(splash.bar.maximum())
        splash.close()
    if failure:
        raise failure[0]
    return splash
