"""A pyvista plotter drawing into a native window of its own inside the Qt layout.

pyvistaqt's ``QtInteractor`` is a ``QOpenGLWidget``: Qt then composes the whole top-level window
through OpenGL, so a repaint of any widget (a table cell, the stereonet under a drag) redraws
the window's every pixel, which a software renderer (Mesa's llvmpipe, as under Xvfb) pays for
in full. VTK's own ``QVTKRenderWindowInteractor`` on a plain ``QWidget`` is a native child
window that VTK's render window draws into directly: the rest of the window paints through Qt's
raster backing store, and the 3-D picture is rendered only when the scene asks for it (or the
window system lost it). ``NativePlotter`` gives pyvista that render window, so everything
pyvista offers (meshes, text, cameras, screenshots) works as before.
"""

from __future__ import annotations

from PySide6.QtCore import QEvent
from PySide6.QtWidgets import QWidget
from pyvista.plotting.plotter import BasePlotter
from pyvista.plotting.render_window_interactor import RenderWindowInteractor
from vtkmodules.qt.QVTKRenderWindowInteractor import QVTKRenderWindowInteractor

__all__ = ["NativePlotter"]

_DRAWN_OR_INPUT = {
    QEvent.Type.Paint,
    QEvent.Type.Resize,
    QEvent.Type.MouseButtonPress,
    QEvent.Type.MouseButtonRelease,
    QEvent.Type.MouseButtonDblClick,
    QEvent.Type.MouseMove,
    QEvent.Type.Wheel,
    QEvent.Type.KeyPress,
    QEvent.Type.KeyRelease,
    QEvent.Type.Enter,
    QEvent.Type.Leave,
}


class _RenderWidget(QVTKRenderWindowInteractor):
    """VTK's native render widget, which Qt asks to paint only when its window was exposed or
    resized, never because another widget repainted."""

    released = False

    def release(self) -> None:
        """Let the render window go now. It holds an X connection of its own, which it closes only
        when it is destroyed: kept to the exit, it would find the X server gone (as under
        pytest-xvfb) and Xlib would end the process with status 1."""
        self.released = True
        self._RenderWindow.Finalize()
        self._Iren.SetRenderWindow(None)
        self._RenderWindow = None

    def Finalize(self) -> None:
        if not self.released:
            super().Finalize()

    def event(self, event: QEvent) -> bool:
        if self.released and event.type() in _DRAWN_OR_INPUT:
            return True  # nothing to draw into or to interact with any more
        return super().event(event)


class NativePlotter(BasePlotter):
    """A pyvista plotter whose render window is a native child window of ``parent``; the Qt
    widget to lay out (and to send mouse events to) is ``interactor``."""

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__()
        self.interactor = _RenderWidget(parent)
        render_window = self.interactor.GetRenderWindow()
        render_window.SetMultiSamples(0)
        self.ren_win = render_window
        for renderer in self.renderers:
            render_window.AddRenderer(renderer)
        # pyvista's interactor style picks the renderer under the mouse from this shadow layer.
        shadow = self.renderers.shadow_renderer
        render_window.SetNumberOfLayers(render_window.GetNumberOfLayers() + 1)
        render_window.AddRenderer(shadow)
        shadow.SetLayer(self.renderer.GetLayer() + 1)
        shadow.SetInteractive(False)
        self.iren = RenderWindowInteractor(self, interactor=render_window.GetInteractor())
        self.iren.interactor.RemoveObservers("MouseMoveEvent")  # pyvista's own picking, unused
        self.iren.initialize()
        self.enable_trackball_style()
        self._first_time = False  # BasePlotter renders only once this is False
        self._rendered = True

    def render(self) -> None:
        """Render the scene now (on the GUI thread), if the plotter is still open."""
        if getattr(self, "_closed", False):
            return
        self._rendered = True
        BasePlotter.render(self)

    def _check_has_ren_win(self) -> None:
        if self.render_window is not None:
            self.render_window.MakeCurrent()
        BasePlotter._check_has_ren_win(self)

    def close(self) -> None:
        """Release VTK's render window and its native window."""
        if getattr(self, "_closed", True):
            return
        BasePlotter.close(self)
        self.interactor.release()
        self.interactor.deleteLater()
