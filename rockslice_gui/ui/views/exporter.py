"""Pictures and animations of a block view, written to files (no dialogs: the window's File ▸ Export
and scripts both use this).

* ``view_picture(view, scale)``: the view exactly as it is on screen (zoom, camera, marks),
  ``scale`` times its size in pixels. The 2-D view paints itself into an image of that many device
  pixels per widget pixel, so lines and labels keep their proportions; the 3-D view renders
  ``scale``\\ × larger through VTK (``plotter.screenshot(scale=...)``).
* ``animation_frames(first, last, per_step)``: which frames an animation of steps ``first`` to
  ``last`` holds: ``per_step`` frames for each step, the animation into it (the player's
  ``Transition``) at ``1/per_step, 2/per_step, …, 1``; the last is the step at rest.
* ``view_frame(view, size)``: the view as drawn now, for a frame of ``size`` pixels: as the view
  is on screen, enlarged to the frame's width (``frame_scale``), so its labels, banner and scale
  bar grow with the picture instead of staying screen-sized in a larger frame.
* ``window_picture(window)``: the whole window as the user sees it (``--screenshot``).
* ``caption_strip(width, text, pixels)``: a white strip with the step's caption, for handouts, in
  text a quarter larger than the view's own labels at the picture's scale (``caption_pixels``):
  made smaller (and wrapped onto two lines) until it fits, never clipped.
* ``record_animation(player, view, frames, path, size, fps, caption=...)``: moves the ``player``
  to each frame (``StepPlayer.hold``, so the in-between frames are the ones the player
  animates), has the view draw it at once (a view draws at its next beat, ``FramedView``: a
  frame grabbed before that would be the step before), takes the ``view``'s ``view_frame``
  (with the step's caption under it when ``caption`` is given) and writes an animated GIF
  (Pillow through imageio) or an MP4 (ffmpeg through imageio-ffmpeg), chosen by the file's
  suffix. Between two frames the Qt event loop runs, so the window stays responsive;
  ``progress`` can stop the recording, and a stopped or failed recording leaves no file (a
  temporary file is renamed into place at the end, ``core.files.jsonfile.atomic_path``). The
  player is back on the step it was on when it ends.

A GIF is Pillow's: it holds every frame (one byte a pixel) until the file is written, and merges
a frame identical to the one before it into that frame, lengthening it, so the animation's timing
is kept but it may hold fewer frames than were drawn (MP4 keeps them all).
"""

from __future__ import annotations

import math
import threading
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import imageio.v2 as imageio_v2
import imageio.v3 as imageio
import numpy as np
from PySide6.QtCore import QCoreApplication, QPoint, QRect, Qt
from PySide6.QtGui import QColor, QFont, QImage, QPainter
from PySide6.QtWidgets import QWidget

from ...core.files.jsonfile import atomic_path
from ..player.player import StepPlayer

__all__ = [
    "ANIMATION_SUFFIXES",
    "FrameAt",
    "animation_frames",
    "caption_height",
    "caption_pixels",
    "caption_strip",
    "even_size",
    "frame_scale",
    "gif_delay",
    "image_array",
    "record_animation",
    "view_frame",
    "view_picture",
    "window_picture",
    "write_picture",
]

ANIMATION_SUFFIXES = (".gif", ".mp4")


@dataclass(frozen=True)
class FrameAt:
    """One frame of an animation: ``progress`` of the way through the animation into ``step``
    (1: the step at rest)."""

    step: int
    progress: float = 1.0


def animation_frames(first: int, last: int, per_step: int = 1) -> list[FrameAt]:
    """``per_step`` frames for each of the steps ``first`` to ``last``: the animation into the step at
    ``1/per_step, 2/per_step, …, 1`` (step 0, the domain, has no animation: it is held)."""
    if per_step < 1:
        raise ValueError(f"an animation needs at least one frame a step, not {per_step}")
    if last < first:
        raise ValueError(f"the last step ({last}) is before the first ({first})")
    return [FrameAt(step, i / per_step) for step in range(first, last + 1) for i in range(1, per_step + 1)]


# ---- pictures ----------------------------------------------------------------------------------
def image_array(image: QImage) -> np.ndarray:
    """A QImage as an (h, w, 3) ``uint8`` RGB array (a copy: the image's buffer dies with it)."""
    image = image.convertToFormat(QImage.Format.Format_RGB888)
    rows = np.frombuffer(bytes(image.constBits()), dtype=np.uint8).reshape(image.height(), -1)
    return rows[:, : image.width() * 3].reshape(image.height(), image.width(), 3).copy()


def _painted(widget: QWidget, scale: float, size: tuple[int, int] | None = None) -> np.ndarray:
    """A QPainter widget painted at ``scale`` device pixels per widget pixel (into ``size`` pixels,
    default the widget's size times ``scale``)."""
    if size is None:
        size = (round(widget.width() * scale), round(widget.height() * scale))
    image = QImage(int(size[0]), int(size[1]), QImage.Format.Format_RGB32)
    image.setDevicePixelRatio(scale)
    image.fill(QColor("white"))
    widget.render(image)
    return image_array(image)


def view_picture(view: QWidget, scale: int = 1) -> np.ndarray:
    """The 2-D or 3-D block view as drawn now, ``scale`` times its size in pixels (RGB array)."""
    if scale < 1:
        raise ValueError(f"a picture's scale is a whole number from 1, not {scale}")
    _draw_pending(view)
    plotter = getattr(view, "plotter", None)
    if plotter is None:
        return _painted(view, scale)
    plotter.render()
    return np.asarray(plotter.screenshot(None, return_img=True, scale=int(scale)))[..., :3].copy()


OVER_VIEWS = "over_views"
"""The Qt property that marks a widget shown over the block views (the slicing banner, the
presentation hint): ``window_picture`` paints it again over the 3-D view's picture."""


def window_picture(window: QWidget) -> QImage:
    """The window as on screen, exposed or not. Qt paints the widgets but not the native window VTK
    renders a 3-D view into (``native_plotter``): each shown 3-D view's own picture is drawn in
    its place, and the widgets marked ``OVER_VIEWS`` are painted over it again."""
    image = window.grab().toImage()
    painter = QPainter(image)
    for view in window.findChildren(QWidget):
        plotter = getattr(view, "plotter", None)
        if plotter is None or not view.isVisible():
            continue
        picture = np.ascontiguousarray(view_picture(view))
        height, width = picture.shape[:2]
        drawn = QImage(picture.data, width, height, 3 * width, QImage.Format.Format_RGB888)
        widget = plotter.interactor
        painter.drawImage(QRect(widget.mapTo(window, QPoint(0, 0)), widget.size()), drawn)
    for widget in window.findChildren(QWidget):
        if widget.property(OVER_VIEWS) and widget.isVisible():
            widget.render(painter, widget.mapTo(window, QPoint(0, 0)))
    painter.end()
    return image


def _draw_pending(view: QWidget) -> None:
    """Draw the picture the view owes (its frame changed since it last drew), now."""
    flush = getattr(view, "flush", None)
    if flush is not None:
        flush()


def frame_scale(view: QWidget, width: int) -> float:
    """How much larger than on screen the view is drawn in a frame ``width`` pixels wide (never
    smaller: a frame narrower than the view shows it at its own text size)."""
    return max(1.0, width / max(1, view.width()))


def caption_pixels(view: QWidget, scale: float) -> int:
    """The caption's text height in pixels under a picture of ``view`` drawn ``scale`` times its
    size: a quarter larger than the view's labels (``label_pixels``), so the two read together."""
    return max(10, round(1.25 * view.label_pixels() * scale))


def caption_height(pixels: int) -> int:
    """A caption strip's height for text of ``pixels``: two lines and a margin."""
    return round(2.7 * pixels) + 4


def caption_strip(width: int, text: str, pixels: int, height: int | None = None) -> np.ndarray:
    """A white ``width`` × ``height`` strip (default ``caption_height(pixels)``) with ``text``
    centred in dark grey, ``pixels`` high; the font shrinks, and the text wraps onto a second
    line, until it fits."""
    height = caption_height(pixels) if height is None else int(height)
    image = QImage(int(width), height, QImage.Format.Format_RGB32)
    image.fill(QColor("white"))
    painter = QPainter(image)
    painter.setRenderHint(QPainter.RenderHint.TextAntialiasing)
    painter.setPen(QColor("#222222"))
    area = QRect(8, 2, int(width) - 16, height - 4)
    flags = int(Qt.AlignmentFlag.AlignCenter | Qt.TextFlag.TextWordWrap)
    font = QFont(painter.font())
    for size in range(max(8, int(pixels)), 6, -1):
        font.setPixelSize(size)
        painter.setFont(font)
        needed = painter.boundingRect(area, flags, text)
        if needed.width() <= area.width() and needed.height() <= area.height():
            break
    painter.drawText(area, flags, text)
    painter.end()
    return image_array(image)


def write_picture(path: str | Path, picture: np.ndarray) -> None:
    """Write an RGB array as a PNG, atomically (the old file survives a failure)."""
    path = Path(path)
    with atomic_path(path, suffix=".tmp.png") as temporary:
        imageio.imwrite(temporary, picture, extension=".png")


def view_frame(view: QWidget, size: tuple[int, int]) -> np.ndarray:
    """The 2-D or 3-D block view as drawn now, at ``size`` (width, height) pixels: what it shows (its
    zoom or camera, the marks) laid out for a frame of that shape, ``frame_scale`` times larger
    than on screen, labels included.

    The 3-D view renders once at the frame's shape through VTK, magnified by the next whole number
    (``screenshot(window_size=..., scale=...)``), scaled down to the frame and returns to its own.
    The 2-D view is given the frame's shape for the moment it paints, at ``frame_scale`` device
    pixels a pixel, and its own size back at once, before the screen is redrawn.
    """
    width, height = int(size[0]), int(size[1])
    scale = frame_scale(view, width)
    shape = (max(1, round(width / scale)), max(1, math.ceil(height / scale)))
    _draw_pending(view)
    plotter = getattr(view, "plotter", None)
    if plotter is not None:
        image = plotter.screenshot(None, return_img=True, window_size=shape, scale=math.ceil(scale))
        return _resampled(np.asarray(image)[..., :3], width, height)
    shown = view.size()
    view.resize(*shape)
    try:
        return _painted(view, scale, (width, height))
    finally:
        view.resize(shown)


def _resampled(picture: np.ndarray, width: int, height: int) -> np.ndarray:
    """An RGB array smoothly scaled to ``width`` and cropped to ``height`` (its shape kept)."""
    rows, columns = picture.shape[:2]
    if (columns, rows) == (width, height):
        return picture.copy()
    source = np.ascontiguousarray(picture, dtype=np.uint8)
    image = QImage(source.data, columns, rows, 3 * columns, QImage.Format.Format_RGB888)
    fitted = image.scaledToWidth(width, Qt.TransformationMode.SmoothTransformation)
    return image_array(fitted)[:height]


# ---- animations ---------------------------------------------------------------------------------
class _Stopped(Exception):
    """``progress`` asked the recording to stop."""


@contextmanager
def _frame_writer(path: Path, suffix: str, fps: float) -> Iterator[Callable[[np.ndarray], None]]:
    """A function that appends a frame to the GIF or MP4 at ``path``; the file is finished on leaving
    (in a thread while the event loop runs: Pillow encodes the whole GIF only then)."""
    if suffix == ".gif":
        handle = imageio.imopen(path, "w", extension=".gif", plugin="pillow")
        delays: list[int] = []  # Pillow reads the list when the file is finished: one delay a frame

        def append(frame: np.ndarray) -> None:
            delays.append(gif_delay(len(delays), fps))
            # quantized at once to a palette of 256 colours: a frame is then kept in one byte a pixel
            handle.write(frame, duration=delays, loop=0, bits=8)

    else:
        # H.264 in yuv420p plays everywhere (browsers, PowerPoint); it needs even sizes, which the
        # caller gives (macro_block_size=2 keeps imageio from resizing the frames).
        handle = imageio_v2.get_writer(
            path,
            format="FFMPEG",
            mode="I",
            fps=fps,
            codec="libx264",
            pixelformat="yuv420p",
            quality=8,
            macro_block_size=2,
            ffmpeg_log_level="error",
        )
        append = handle.append_data
    finished = False
    try:
        yield append
        finished = True
    finally:
        if finished:
            _in_background(handle.close)
        else:
            handle.close()


def gif_delay(frame: int, fps: float) -> int:
    """How long frame ``frame`` (from 0) of a GIF at ``fps`` frames a second shows, in ms.

    A GIF counts delays in hundredths of a second, so 12 frames a second cannot all last 83⅓ ms
    (Pillow would write 80 for each: 4.0 s of frames would play in 3.84 s). Each frame lasts until
    the hundredth nearest its end instead (80, 90, 80, 80, 90, 80, …), so the frames keep their time.
    """
    return 10 * (round(100 * (frame + 1) / fps) - round(100 * frame / fps))


def _in_background(work: Callable[[], None]) -> None:
    """Run ``work`` in a thread while the Qt event loop runs here; re-raise what it raised."""
    failure: list[BaseException] = []

    def run() -> None:
        try:
            work()
        except BaseException as error:  # handed to the caller's thread below
            failure.append(error)

    thread = threading.Thread(target=run, name="export-finish", daemon=True)
    thread.start()
    while thread.is_alive():
        QCoreApplication.processEvents()
        thread.join(0.02)
    if failure:
        raise failure[0]


def even_size(width: int, height: int) -> tuple[int, int]:
    """The size rounded down to even numbers of pixels (H.264's 4:2:0 colour needs them)."""
    return max(2, int(width) // 2 * 2), max(2, int(height) // 2 * 2)


def record_animation(
    player: StepPlayer,
    view: QWidget,
    frames: Sequence[FrameAt],
    path: str | Path,
    size: tuple[int, int],
    fps: float,
    progress: Callable[[int, int], bool] | None = None,
    caption: Callable[[int], str] | None = None,
) -> bool:
    """Draw ``frames`` of the ``player``'s ``view`` at ``size`` (``view_frame``) and write them to
    ``path`` (``.gif`` or ``.mp4``) at ``fps`` frames a second; see the module docstring. With
    ``caption`` (step -> text) each frame is the view above a ``caption_strip`` of its step, the
    two ``size`` together. An MP4's
    size is rounded down to even numbers (``even_size``). ``progress(done, total)`` is called after each frame
    and may return False to stop: then no file is written (an existing one is left as it was) and
    the result is False. The player ends on the step it was on."""
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in ANIMATION_SUFFIXES:
        raise ValueError(f"{path.name}: an animation is a .gif or an .mp4 file")
    if fps <= 0:
        raise ValueError(f"the frame rate must be positive, not {fps}")
    if suffix == ".mp4":
        size = even_size(*size)
    back_to = player.session.step
    try:
        with (
            atomic_path(path, suffix=f".tmp{suffix}") as temporary,
            _frame_writer(temporary, suffix, fps) as append,
        ):
            pixels = caption_pixels(view, frame_scale(view, size[0]))
            strip_height = caption_height(pixels)
            for done, frame in enumerate(frames, start=1):
                player.hold(frame.step, frame.progress)
                if caption is None:
                    append(view_frame(view, size))
                else:
                    strip = caption_strip(size[0], caption(frame.step), pixels, strip_height)
                    above = view_frame(view, (size[0], size[1] - strip_height))
                    append(np.concatenate([above, strip]))
                if progress is not None and not progress(done, len(frames)):
                    raise _Stopped
                QCoreApplication.processEvents()
    except _Stopped:
        return False
    finally:
        player.hold(back_to)
    return True
