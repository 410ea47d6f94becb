"""The classroom pass (issue 15): what the class sees is right, readable, and never traps the
lecturer. Each test drives the real window with keys and clicks and asserts the model and the
picture."""

from __future__ import annotations

import imageio.v3 as imageio
import numpy as np
from PySide6.QtCore import QPoint, QPointF, QRectF, Qt
from PySide6.QtTest import QTest

from rockslice_gui.app.exports import Animation
from rockslice_gui.core.editing import edits
from rockslice_gui.ui.readouts.slicestatus import SlicingBanner
from rockslice_gui.ui.views.exporter import view_frame
from rockslice_gui.viz.colours import MARKS

from helpers import show_kims_refused_cut, wait_for_result
from lecture_steps import activate as _activate
from lecture_steps import menu_action as _menu_action


def _image(widget) -> np.ndarray:
    image = widget.grab().toImage().convertToFormat(widget.grab().toImage().Format.Format_RGB888)
    rows = np.frombuffer(bytes(image.constBits()), dtype=np.uint8).reshape(image.height(), -1)
    return rows[:, : image.width() * 3].reshape(image.height(), image.width(), 3).copy()


def test_presentation_mode_is_left_with_f11_or_esc_and_shows_how(open_window, qtbot):
    window = open_window("kim-2d")
    window.player.set_animate(False)
    window.player.go_to(10)
    for leave in (Qt.Key.Key_F11, Qt.Key.Key_Escape):
        _activate(qtbot, window)
        qtbot.keyClick(window.section_view, Qt.Key.Key_F11)
        qtbot.waitUntil(window.isFullScreen)
        assert window.presenting and not window.menuBar().isVisible()
        assert not window.presentation_hint.isVisible()
        QTest.mouseMove(window.section_view, QPoint(200, 200))
        QTest.mouseMove(window.section_view, QPoint(220, 210))
        qtbot.waitUntil(window.presentation_hint.isVisible, timeout=2000)
        assert "Esc" in window.presentation_hint.text()
        _activate(qtbot, window)
        qtbot.keyClick(window.section_view, leave)
        qtbot.waitUntil(lambda: not window.isFullScreen())
        assert not window.presenting and window.menuBar().isVisible()
        assert not window.presentation_hint.isVisible()
        assert window.session.step == 10


def test_in_presentation_mode_nothing_covers_a_refusal_s_reason(open_window, qtbot):
    window = open_window("kim-2d")
    session, view = window.session, window.section_view
    show_kims_refused_cut(qtbot, window)
    _activate(qtbot, window)
    qtbot.keyClick(view, Qt.Key.Key_F11)
    qtbot.waitUntil(window.isFullScreen)
    for block in session.result.alive_after(7):  # whichever block is picked, its label stays clear
        session.select(block=block.id)
        _image(view)  # painted: the labels placed
        banner = view.reason_box(f"Refused: {view.frame.reason}")
        assert not view.label_boxes["summary"].intersects(banner), block.id
    QTest.mouseMove(view, QPoint(200, 200))
    QTest.mouseMove(view, QPoint(220, 210))
    qtbot.waitUntil(window.presentation_hint.isVisible, timeout=2000)
    top_left = view.mapTo(window, QPoint(0, 0))
    banner = view.reason_box(f"Refused: {view.frame.reason}").translated(top_left.x(), top_left.y())
    assert not QRectF(window.presentation_hint.geometry()).intersects(banner)
    assert QRectF(view.rect()).translated(top_left.x(), top_left.y()).contains(
        QRectF(window.presentation_hint.geometry())
    )
    window.set_presentation(False)


def _difference(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.mean(np.abs(a.astype(float) - b.astype(float))))


def test_every_frame_of_a_3d_animation_is_its_own_step(open_window, qtbot, tmp_path):
    window = open_window("classroom-3d")
    player, view = window.player, window.block_view
    player.set_animate(False)
    size = (480, 360)
    pictures = {}
    for step in (8, 0, 1, 2, 3):  # each step's picture as the window draws it when shown
        player.go_to(step)
        view.flush()
        pictures[step] = view_frame(view, size)
    player.go_to(8)
    path = tmp_path / "steps.gif"
    animation = Animation(0, 3, per_step=1, fps=4, width=size[0], height=size[1])
    window.view_exports.captions.setChecked(False)
    assert window.view_exports.write_animation(path, animation)
    frames = imageio.imread(path, index=None)
    assert len(frames) == 4
    for step, frame in enumerate(frames):
        own = _difference(frame, pictures[step])
        others = [_difference(frame, pictures[k]) for k in pictures if k != step]
        assert own < 2.0 and own < min(others), f"frame {step} is not step {step}'s picture"
    assert window.session.step == 8


def test_after_a_mode_switch_next_refusal_finds_the_first_and_says_so(open_window, qtbot):
    window = open_window("kim-2d")
    window.player.set_animate(False)
    session = window.session
    assert session.step == session.result.last_step
    _activate(qtbot, window)
    qtbot.keyClick(window, Qt.Key.Key_3, Qt.KeyboardModifier.ControlModifier)
    wait_for_result(qtbot, window)
    last = session.result.last_step
    assert session.project.settings.mode == "min-size" and session.step == last
    jump = next(
        a for a in window.step_bar.jumps.menu().actions() if a.text() == "Next step that refuses a cut"
    )
    jump.trigger()
    assert session.step == 7
    note = window.step_bar.note
    assert note.isVisible()
    assert note.text() == f"No step after step {last} refuses a cut: the first one is step 7."
    window.player.back()
    assert session.step == 6 and not note.isVisible()


def test_a_refusal_s_reason_stays_on_screen_at_rest_in_2d_and_3d(open_window, qtbot):
    window = open_window("kim-2d")
    session, view = window.session, window.section_view
    show_kims_refused_cut(qtbot, window)
    reason = "child inscribed diameters 0.2382 and 0.7196; min_size is 0.4"
    assert view.frame.reason.startswith(reason) and not view.frame.animating
    image = _image(view)
    box = view.reason_box(f"Refused: {view.frame.reason}")
    red = image[int(box.top()) + 2 : int(box.bottom()) - 2, int(box.left()) + 2 : int(box.right()) - 2]
    assert np.mean(np.all(np.abs(red.astype(int) - (203, 24, 29)) < 60, axis=-1)) > 0.5
    window.options.set(show_block_spheres=True)
    session.select(block=6)  # the refused block: the spheres of its would-be children (Eq. 18)
    marks = view.picked_marks
    assert sorted(round(2 * r, 4) for _, r in marks.would_be) == [0.2382, 0.7196]
    window = open_window("classroom-3d")
    session, view = window.session, window.block_view
    session.edit(edits.set_setting(session.document, "mode", "min-size"))
    session.edit(edits.set_setting(session.document, "min_size", 1.8))
    wait_for_result(qtbot, window)
    window.player.set_animate(False)
    window.player.first()
    assert window.player.jump("refusal")
    view.flush()
    assert view.reason_lines() and view.reason_lines()[0].startswith("Refused: child inscribed diameters")
    assert "reason" in view.plotter.actors and view.plotter.actors["reason"].GetVisibility()


def test_a_picked_block_stays_the_block_in_the_same_place_after_a_re_slice(open_window, qtbot):
    window = open_window("classroom-2d")
    session, view = window.session, window.section_view
    window.player.set_animate(False)
    window.player.go_to(6)
    top_left = view.screen_point(0.5, 5.5).toPoint()
    qtbot.mouseClick(view, Qt.MouseButton.LeftButton, pos=top_left)
    picked = session.selection.block
    centre = session.result.blocks[picked].chebyshev_centre
    _activate(qtbot, window)
    qtbot.keyClick(window, Qt.Key.Key_1, Qt.KeyboardModifier.ControlModifier)
    wait_for_result(qtbot, window)
    now = session.selection.block
    assert now is not None and now in {b.id for b in session.result.alive_after(session.step)}
    faces = session.result.blocks[now].faces
    assert np.all(faces.normals @ centre <= faces.offsets + 1e-9), "the pick moved to another place"
    assert view.block_at(top_left) == now


def _colour_near(image: np.ndarray, point, colour: str, radius: int = 2) -> bool:
    """Whether a pixel within ``radius`` of ``point`` has ``colour`` (within a small margin)."""
    rgb = np.array([int(colour[i : i + 2], 16) for i in (1, 3, 5)])
    x, y = round(point.x()), round(point.y())
    patch = image[max(0, y - radius) : y + radius + 1, max(0, x - radius) : x + radius + 1].astype(int)
    return bool(np.any(np.all(np.abs(patch - rgb) < 40, axis=-1)))


def test_a_culled_block_says_which_volume_culled_it_and_that_volume_is_drawn(open_window, qtbot):
    from rockslice_gui.core.editing.replay import StepStory, culling_test

    window = open_window("classroom-2d")
    session, view = window.session, window.section_view
    window.player.set_animate(False)
    _menu_action(window, "View", "Bounding spheres (Fig. 18)").trigger()
    assert window.options.show_spheres
    window.player.go_to(2)
    qtbot.mouseClick(view, Qt.MouseButton.LeftButton, pos=view.screen_point(5.0, 1.0).toPoint())
    decision = window.inspector.decision
    assert decision.verdict == "culled" and decision.block == 1
    assert "bounding box lies 2 m to one side of the joint's plane" in decision.text
    assert "the box rules it out" in decision.text
    assert view.culled_volumes() == {1: "box"}  # the box is drawn, hatched, not the sphere
    image = _image(view)
    inside = view.screen_point(2.0, 1.0)
    assert not _colour_near(image, inside, "#ffffff", 0)
    result = session.result
    seen = set()
    for step in range(2, 6):
        window.player.go_to(step)
        joint = StepStory.of(result, step).joint
        for block, volume in view.culled_volumes().items():
            test, _ = culling_test(result.blocks[block], joint, result.settings)
            seen.add(volume)
            assert volume == ("box" if test.endswith("box") else "sphere")
            if volume == "sphere":  # a drawn sphere never crosses the joint beside "culled"
                b = result.blocks[block]
                assert abs(float(b.sphere_centre @ joint.normal) - joint.offset) > b.sphere_radius
    assert seen == {"box", "sphere"}


def test_redundant_faces_are_long_orange_dashes_near_the_block_named_by_their_joint(open_window, qtbot):
    window = open_window("classroom-2d")
    session, view = window.session, window.section_view
    window.player.set_animate(False)
    _activate(qtbot, window)
    qtbot.keyClick(view, Qt.Key.Key_End)
    qtbot.mouseClick(view, Qt.MouseButton.LeftButton, pos=view.screen_point(1.5, 3.0).toPoint())
    block = session.result.blocks[session.selection.block]
    assert view.picked_marks.summary == "7 faces, 3 redundant"
    chords = [(face, ends) for b, face, ends in view.redundant_chords() if b == block.id]
    assert [face for face, _ in chords] == list(view.picked_marks.redundant)
    image = _image(view)
    transform = view.world_to_screen()
    for face, (a, b) in chords:
        normal, offset = block.faces.normals[face], block.faces.offsets[face]
        assert np.allclose([normal @ a, normal @ b], offset)  # on the face's line
        assert np.linalg.norm(b - a) >= 2 * block.sphere_radius  # long enough to be seen
        foot = (a + b) / 2
        assert np.linalg.norm(foot - block.sphere_centre) <= abs(offset - normal @ block.sphere_centre) + 1e-9
        shown = sum(
            _colour_near(image, transform.map(QPointF(*(a + t * (b - a)))), MARKS["redundant"])
            for t in np.linspace(0.05, 0.95, 12)
        )
        assert shown >= 4, f"face {face}'s dashes are not seen"
        assert f"face {face}" in view.label_boxes
        assert view.label_boxes[f"face {face}"].intersects(QRectF(view.rect()))


def test_labels_never_cover_the_witness_the_joint_or_the_picked_block(open_window, qtbot):
    from rockslice_gui.viz.colours import step_joint_colour

    window = open_window("classroom-2d")
    session, view = window.session, window.section_view
    window.player.set_animate(False)
    window.player.go_to(6)
    qtbot.mouseClick(view, Qt.MouseButton.LeftButton, pos=view.screen_point(2.25, 5.0).toPoint())
    assert session.selection.block == 27 and view.picked_marks.summary == "8 faces, 4 redundant"
    _image(view)  # painted: the labels placed
    transform = view.world_to_screen()
    label = view.label_boxes["summary"]
    witness = transform.map(QPointF(*view.picked.witness))
    assert not label.adjusted(-6, -6, 6, 6).contains(witness)
    assert not transform.map(view._shape(27)).boundingRect().intersects(label)
    trace = [transform.map(QPointF(1.5, y)) for y in np.linspace(4.25, 5.75, 30)]
    assert not any(label.contains(p) for p in trace)
    image = _image(view)
    colour = step_joint_colour(session.project, session.result.joints[5])
    middle = transform.map(QPointF(1.5, 5.1))
    assert _colour_near(image, middle, colour, 1), "the J6 trace is hidden under the selection outline"


def test_the_2d_rose_s_petals_are_centred_on_their_angles(open_window, qtbot):
    from rockslice_gui.core.rockmass.stereonet import rose_xy

    window = open_window("classroom-2d")  # J1, J2 at 0°; J3, J4, J6 at 90°; J5 at 45°
    net = window.stereonet.net
    image = _image(net)

    def tinted(angle: float) -> bool:
        at = net.net_to_widget(*rose_xy(angle, 0.35))
        return not _colour_near(image, at, "#ffffff", 0)

    assert tinted(3) and tinted(177), "the 0° petal lies either side of 0° (and 180°, the same lines)"
    assert tinted(87) and tinted(93)
    for empty in (8, 12, 172, 97, 83):
        assert not tinted(empty), f"{empty}°: a petal leans off its bin's angle"


def test_the_words_the_class_reads_are_right(open_window, qtbot, monkeypatch):
    from PySide6.QtCore import QStandardPaths
    from PySide6.QtWidgets import QFileDialog

    from helpers import SAMPLES

    window = open_window("classroom-2d")
    session, bar, view = window.session, window.step_bar, window.section_view
    window.player.set_animate(False)
    window.player.go_to(1)
    assert "meets the 1 block alive." in bar.explanation.text()
    window.player.go_to(2)
    assert "1 is too far to reach" in bar.explanation.text() and "1 are" not in bar.explanation.text()
    window.player.go_to(6)
    qtbot.mouseClick(view, Qt.MouseButton.LeftButton, pos=view.screen_point(2.25, 5.0).toPoint())
    text = window.inspector.text.toPlainText()
    assert "end 1 of the joint's trace" in text and "end 2 of the joint's trace" in text
    assert "polygon" not in text  # a 2-D joint is a trace with two ends (Eq. 16)
    session.select(block=None)
    window.player.last()
    assert view.dashed_faces() == [] and "drawn dashed" not in bar.explanation.text()
    assert "pick a block to see its own dashed" in bar.explanation.text()
    asked = []
    monkeypatch.setattr(
        QFileDialog,
        "getSaveFileName",
        lambda parent, title, start, filters: (asked.append(start), "")[1:] * 2,
    )
    window.files.save_project_as()
    documents = QStandardPaths.writableLocation(QStandardPaths.StandardLocation.DocumentsLocation)
    assert asked and str(SAMPLES) not in asked[0] and asked[0].startswith(documents)
    window = open_window("classroom-3d")  # horizontal joints: their poles at the net's centre
    net = window.stereonet.net
    image = _image(net)
    centre = net.net_to_widget(0.0, 0.0)
    flat = next(
        c
        for c, o in zip(net.content().joint_colours, net.content().joint_orientations, strict=True)
        if o[0] == 0
    )
    assert _colour_near(image, centre, flat, 1), "the horizontal joints' pole is under the centre cross"


def _clipped(window) -> list[str]:
    """The visible labels of the window whose text does not fit them (plain text: its width;
    wrapped text: its height at the label's width); a ``FittedLabel`` may elide its text to its
    lines, if its tooltip has the whole of it (issue 24)."""
    import html

    from PySide6.QtWidgets import QLabel

    from rockslice_gui.ui.player.fitted import FittedLabel

    found = []
    for label in window.findChildren(QLabel):
        text = label.text()
        if isinstance(label, FittedLabel):
            if label.cut and html.escape(text, quote=False) not in label.toolTip():
                found.append(f"{label.objectName()}: {text!r} is elided without a tooltip")
            text = QLabel.text(label)  # the lines it paints
            if label.isVisible() and label.fontMetrics().boundingRect(
                label.contentsRect(), 0, text
            ).width() > label.contentsRect().width() + 1:
                found.append(f"{label.objectName()}: {text!r} is cut")
            continue
        if not label.isVisible() or not text or "<" in text:
            continue
        room = label.contentsRect()
        if label.wordWrap():
            if label.heightForWidth(label.width()) > label.height() + 1:
                found.append(f"{label.objectName() or type(label).__name__}: {text!r} needs more lines")
        elif label.fontMetrics().horizontalAdvance(text) > room.width() + 1:
            found.append(f"{label.objectName() or type(label).__name__}: {text!r} is cut")
    return found


def test_no_caption_or_label_is_clipped_at_a_projector_s_sizes(open_window, qtbot, monkeypatch):
    monkeypatch.setattr(SlicingBanner, "_DELAY_MS", 0)  # the banner shows however fast the slice
    window = open_window("kim-2d")
    session = window.session
    session.edit(edits.set_setting(session.document, "mode", "min-size"))
    wait_for_result(qtbot, window)
    window.player.set_animate(False)
    for size in ((1024, 768), (1280, 720), (1920, 1080)):
        window.resize(*size)
        qtbot.waitUntil(lambda s=size: (window.width(), window.height()) == s, timeout=3000)
        for step in (0, 5, 7, 20, session.result.last_step):
            window.player.go_to(step)
            qtbot.wait(30)  # laid out again
            assert not _clipped(window), f"{size}, step {step}: {_clipped(window)}"
        for presenting in (True, False):
            window.set_presentation(presenting)
            window.player.go_to(7)
            qtbot.wait(60)
            assert not _clipped(window), f"{size}, presentation {presenting}: {_clipped(window)}"
    window.resize(1024, 768)
    session.edit(edits.set_setting(session.document, "mode", "persistent"))  # the slicing banner
    qtbot.waitUntil(window.banner.isVisible, timeout=10000)
    assert not _clipped(window), _clipped(window)
    wait_for_result(qtbot, window)
