"""``rockslice stability``: the summary line, the stability file, and bad input as everywhere."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from rockslice_gui.cli import main

SAMPLES = Path(__file__).resolve().parent.parent / "samples"
PLANAR = SAMPLES / "planar-slide-2d.rockslice.json"
WEDGE = SAMPLES / "wedge-slope-3d.rockslice.json"
LINE = (
    r"(\d+) blocks, (\d+) exposed, (\d+) removable, (\d+) key blocks? \(FS < 1\), "
    r"key-block volume ([\d.]+) (m³|m² \(per metre\)), \d+\.\d\d s"
)


def run(capsys, *argv) -> tuple[int, str, str]:
    status = main([str(arg) for arg in argv])
    captured = capsys.readouterr()
    return status, captured.out, captured.err


def _counts(source: Path, out: str) -> tuple:
    match = re.fullmatch(re.escape(str(source)) + ": " + LINE + "\n", out)
    assert match, out
    return (*(int(g) for g in match.groups()[:4]), float(match.group(5)), match.group(6))


def test_summary_line_counts_the_planar_slide(capsys):
    status, out, err = run(capsys, "stability", PLANAR)
    assert status == 0 and err == ""
    assert _counts(PLANAR, out) == (4, 4, 2, 1, 130.0, "m² (per metre)")
    assert "1 key block (FS" in out  # one block, not "blocks"


def test_unit_weight_scales_the_weight_and_the_cohesion_does_not(tmp_path, capsys):
    """FS = (c A + W cos psi tan phi) / (W sin psi): a heavier rock lowers the cohesion's share."""
    light, heavy = tmp_path / "light.json", tmp_path / "heavy.json"
    assert run(capsys, "stability", PLANAR, "--unit-weight", 20, "--out", light)[0] == 0
    assert run(capsys, "stability", PLANAR, "--unit-weight", 30, "--out", heavy)[0] == 0
    factors = []
    for path, unit_weight in ((light, 20), (heavy, 30)):
        document = json.loads(path.read_text(encoding="utf-8"))
        assert document["unit_weight"] == unit_weight
        (key,) = [b for b in document["blocks"] if b["class"] == "key-block" or b["mode"]]
        factors.append(key["factor_of_safety"])
    assert factors[0] > factors[1]


def test_stability_file_has_the_documented_fields(tmp_path, capsys):
    out = tmp_path / "wedge.stability.json"
    status, line, _ = run(capsys, "stability", WEDGE, "--out", out)
    assert status == 0
    document = json.loads(out.read_text(encoding="utf-8"))
    assert (document["format"], document["version"], document["dimension"]) == ("rockslice-stability", 1, 3)
    assert document["unit_weight"] == 26.0 and document["gravity"] == [0.0, 0.0, 1.0]
    assert document["free_faces"] == ["top"]
    fields = {
        "id",
        "cluster",
        "exposed",
        "free_faces",
        "contacts",
        "removable",
        "class",
        "mode",
        "sliding_faces",
        "direction",
        "factor_of_safety",
        "volume",
    }
    assert all(set(block) == fields for block in document["blocks"])
    (wedge,) = [b for b in document["blocks"] if b["class"] == "key-block"]
    assert wedge["mode"] == "sliding-two-faces" and len(wedge["sliding_faces"]) == 2
    assert round(wedge["factor_of_safety"], 2) == 0.61
    faces = {c["face"] for c in wedge["contacts"]}
    assert set(wedge["sliding_faces"]) <= faces and not faces & set(wedge["free_faces"])
    assert document["summary"]["key_block"] == 1 == _counts(WEDGE, line)[3]
    neighbours = {b["id"] for b in document["blocks"]}
    assert all(c["neighbour"] in neighbours or c["neighbour"] is None for c in wedge["contacts"])


@pytest.mark.parametrize(
    ("options", "message"),
    [
        (["--unit-weight", "0"], "rockslice: --unit-weight: 0 must be > 0\n"),
        (
            ["--mode", "sideways"],
            'rockslice: --mode: "sideways" is not one of persistent, non-persistent, min-size\n',
        ),
        (["--mode", "persistent", "--min-size", "1"], "only applies in min-size mode"),
    ],
)
def test_bad_options_give_one_line_and_status_2(capsys, options, message):
    status, out, err = run(capsys, "stability", PLANAR, *options)
    assert status == 2 and out == ""
    assert message in err and err.count("\n") == 1


@pytest.mark.parametrize(
    ("settings", "message"),
    [
        ({"free_faces": ["north"]}, 'settings.free_faces[0]: "north" is not a face of a 2-D domain'),
        ({"free_faces": ["top", "top"]}, 'settings.free_faces: ["top", "top"] names a face twice'),
        ({"free_faces": "top"}, 'settings.free_faces: "top" must be a list'),
        ({"unit_weight": -26}, "settings.unit_weight: -26 must be > 0"),
    ],
)
def test_bad_stability_settings_name_the_file_the_field_and_the_value(tmp_path, capsys, settings, message):
    data = json.loads(PLANAR.read_text(encoding="utf-8"))
    data["settings"].update(settings)
    path = tmp_path / "bad.rockslice.json"
    path.write_text(json.dumps(data), encoding="utf-8")
    status, out, err = run(capsys, "stability", path)
    assert status == 2 and out == ""
    assert err.startswith(f"rockslice: {path}: ") and message in err and err.count("\n") == 1


def test_an_output_that_cannot_be_written_is_status_1_before_any_slicing(tmp_path, capsys):
    status, out, err = run(capsys, "stability", PLANAR, "--out", tmp_path / "missing" / "s.json")
    assert status == 1 and out == ""
    assert err.startswith("rockslice: ") and "cannot write" in err and err.count("\n") == 1
