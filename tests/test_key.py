"""The key of Colour by stability: on the 2-D and the 3-D view while the scheme is stability, each
class's colour beside its plain words, and in the exported picture."""

from __future__ import annotations

import imageio.v3 as imageio
import numpy as np
import pytest
from PySide6.QtCore import Qt
from test_window import _view_image

from rockslice_gui.ui.views.key import key_rows
from rockslice_gui.viz.colours import STABILITY_COLOURS, STONE

ORDER = ("key-block", "potential-key-block", "safe-removable", "non-removable")


def _choose(qtbot, window, scheme: str) -> None:
    combo = window.view_bar.colour_by
    qtbot.mouseClick(combo, Qt.MouseButton.LeftButton)
    combo.setCurrentIndex(combo.findData(scheme))
    combo.hidePopup()
    if scheme == "stability":
        qtbot.waitUntil(lambda: window.session.stability_known, timeout=30_000)


def _key_swatches(image: np.ndarray) -> list[str]:
    """The classes whose colours are stacked in a column through the key's orange swatch (no
    sample here has a potential key block: orange is the key's alone), top to bottom."""
    orange = np.all(image == STABILITY_COLOURS["potential-key-block"], axis=2)
    if orange.sum() < 50:
        return []
    rows, columns = np.nonzero(orange)
    x = int(np.median(columns))
    column = image[:, x]
    found: list[str] = []
    for y in range(max(0, rows.min() - 80), min(image.shape[0], rows.max() + 80)):
        for name in ORDER:
            if np.array_equal(column[y], STABILITY_COLOURS[name]) and (not found or found[-1] != name):
                found.append(name)
    return found


def test_the_key_names_each_class_in_plain_words_beside_its_colour():
    rows = key_rows(judged=True)
    assert [tuple(c.getRgb()[:3]) for c, _ in rows] == [tuple(map(int, STABILITY_COLOURS[n])) for n in ORDER]
    words = [w for _, w in rows]
    assert words[0].startswith("key block:") and "FS < 1" in words[0]
    assert words[1].startswith("potential key block:") and "friction holds it" in words[1]
    assert words[2].startswith("safe-removable:") and "gravity holds it" in words[2]
    assert words[3].startswith("locked:")
    unjudged = key_rows(judged=False)  # an earlier step: its blocks are stone, and the key says why
    assert len(unjudged) == 5 and tuple(unjudged[-1][0].getRgb()[:3]) == tuple(map(int, STONE))
    assert "earlier step" in unjudged[-1][1]


@pytest.mark.parametrize("sample", ["planar-slide-2d", "wedge-slope-3d"])
def test_the_key_comes_with_colour_by_stability_and_goes_with_it(open_window, qtbot, sample):
    window = open_window(sample)
    assert _key_swatches(_view_image(window)) == []
    _choose(qtbot, window, "stability")
    assert _key_swatches(_view_image(window)) == list(ORDER)
    _choose(qtbot, window, "cluster")
    assert _key_swatches(_view_image(window)) == []


@pytest.mark.parametrize("sample", ["planar-slide-2d", "wedge-slope-3d"])
@pytest.mark.parametrize("scale", [1, 2])
def test_the_exported_picture_holds_the_key(open_window, qtbot, tmp_path, sample, scale):
    window = open_window(sample)
    _choose(qtbot, window, "stability")
    path = tmp_path / "view.png"
    assert window.view_exports.write_picture(path, scale)  # with the step's caption under it
    assert _key_swatches(imageio.imread(path)[..., :3]) == list(ORDER)

