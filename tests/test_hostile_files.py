"""Files that cannot hurt: every hostile file gets one line naming it, never a traceback, a hang or
a memory blow-up, from the loader and from the command line; a byte-order mark is accepted; a
save that fails or is killed halfway leaves the old file as it was."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from rockslice_gui.cli import main
from rockslice_gui.core.files.jsonfile import read_json
from rockslice_gui.core.files.project import load_project, parse_project, save_project
from rockslice_gui.core.validation.errors import InputError
from rockslice_gui.core.validation.limits import MAX_EXCAVATIONS, MAX_PROJECT_BYTES, MAX_ZONE_VERTICES

from hostile import HOSTILE, SAMPLE, sample


def hostile_file(tmp_path: Path, case: str) -> Path:
    if case == "a FIFO" and not hasattr(os, "mkfifo"):
        pytest.skip("no FIFOs here")
    path = tmp_path / "hostile.rockslice.json"
    HOSTILE[case][0](path)
    return path


@pytest.mark.parametrize("case", list(HOSTILE))
def test_the_loader_refuses_a_hostile_file_with_one_line(tmp_path, case):
    path = hostile_file(tmp_path, case)
    with pytest.raises(InputError) as caught:
        load_project(path)
    assert str(caught.value) == f"{path}: {HOSTILE[case][1]}"


@pytest.mark.parametrize("command", ["slice", "generate"])
@pytest.mark.parametrize("case", list(HOSTILE))
def test_the_command_line_refuses_a_hostile_file_with_exit_2_and_one_line(tmp_path, capsys, case, command):
    path = hostile_file(tmp_path, case)
    status = main([command, str(path)])
    captured = capsys.readouterr()
    assert (status, captured.out, captured.err) == (2, "", f"rockslice: {path}: {HOSTILE[case][1]}\n")


@pytest.mark.parametrize(
    "case",
    ["deep nesting", "a FIFO", "an unpaired surrogate", "empty", "a list", "a number too long to read"],
)
def test_stats_refuses_the_same_hostile_blocks_files(tmp_path, capsys, case):
    path = hostile_file(tmp_path, case)
    status = main(["stats", str(path)])
    assert (status, capsys.readouterr().err) == (2, f"rockslice: {path}: {HOSTILE[case][1]}\n")


def test_a_blocks_file_has_its_own_larger_size_limit(tmp_path, capsys):
    path = tmp_path / "blocks.json"
    with open(path, "wb") as stream:
        stream.truncate(500_000_001)
    assert main(["stats", str(path)]) == 2
    assert capsys.readouterr().err == (
        f"rockslice: {path}: is 500,000,001 bytes, more than the limit for a blocks file, 500,000,000 bytes"
        " (500 MB)\n"
    )


def test_values_are_counted_before_parsing_and_brackets_in_strings_do_not_count(tmp_path):
    path = tmp_path / "counted.json"
    path.write_text('{"a": [1, 2, 3], "b": "[[[[,,,,{{{{"}', encoding="utf-8")
    assert read_json(path, max_values=6)["b"] == "[[[[,,,,{{{{"
    with pytest.raises(
        InputError,
        match=r"holds more than 5 values \(numbers, strings, lists, objects\), the limit"
        r" for a test file$",
    ):
        read_json(path, max_values=5, what="a test file")


def test_a_file_exactly_at_the_size_limit_is_read(tmp_path):
    path = tmp_path / "padded.rockslice.json"
    text = SAMPLE.read_text(encoding="utf-8")
    path.write_text(text + " " * (MAX_PROJECT_BYTES - len(text.encode())), encoding="utf-8")
    assert path.stat().st_size == MAX_PROJECT_BYTES
    assert load_project(path).dimension == 3


@pytest.mark.skipif(not Path("/proc/self/status").is_file(), reason="needs Linux's /proc")
def test_the_size_limit_holds_while_reading_when_the_size_on_disk_says_nothing():
    # a /proc file reports size 0 but has content: the limit is enforced on what is read as well
    with pytest.raises(InputError, match=r"status: is more than the limit for a status file, 10 bytes$"):
        read_json("/proc/self/status", max_bytes=10, what="a status file")


@pytest.mark.skipif(not Path("/dev/zero").exists(), reason="needs /dev/zero")
def test_a_device_is_refused_without_reading_it():
    with pytest.raises(InputError, match=r"^/dev/zero: is a device, not a file$"):
        load_project("/dev/zero")


def test_a_byte_order_mark_is_accepted(tmp_path):
    path = tmp_path / "windows.rockslice.json"
    path.write_bytes(b"\xef\xbb\xbf" + SAMPLE.read_bytes())
    assert load_project(path).raw == load_project(SAMPLE).raw


def test_a_bad_byte_after_a_byte_order_mark_is_named_by_its_offset_in_the_file(tmp_path):
    path = tmp_path / "mixed.rockslice.json"
    path.write_bytes(b'\xef\xbb\xbf{"title": "caf\xe9"}')
    with pytest.raises(InputError, match=r"is not UTF-8 text \(byte 17 is 0xe9\)$"):
        load_project(path)


def test_an_unpaired_surrogate_is_found_in_keys_too_and_a_pair_is_a_character(tmp_path):
    path = tmp_path / "keys.rockslice.json"
    path.write_text('{"\\ud800": 1}', encoding="utf-8")
    with pytest.raises(InputError, match=r"has an unpaired surrogate \\ud800 in a string"):
        read_json(path)
    path.write_text('{"title": "\\ud83e\\udea8"}', encoding="utf-8")  # a rock, written as JSON escapes
    assert read_json(path) == {"title": "\U0001faa8"}


def test_nesting_up_to_the_limit_is_read(tmp_path):
    path = tmp_path / "nested.json"
    path.write_text("[" * 100 + "]" * 100, encoding="utf-8")
    assert read_json(path) is not None


# --- wrong types in every field ------------------------------------------------------------------

WRONG_VALUES = [None, True, -1, 1e12, 1e308, -1e308, "x", [], [1, 2, 3], {}, {"a": 1}, 10**400]


def _leaves(value, path=()):
    """Every place in a document: (path of keys and indices) for every object member and element."""
    if isinstance(value, dict):
        items = value.items()
    elif isinstance(value, list):
        items = enumerate(value)
    else:
        return
    for key, child in items:
        yield (*path, key)
        yield from _leaves(child, (*path, key))


def _replaced(document, path, value):
    copy = json.loads(json.dumps(document))
    target = copy
    for key in path[:-1]:
        target = target[key]
    target[path[-1]] = value
    return copy


def _rich_document() -> dict:
    """The sample with one of everything: sized and scattered sets, an excavation of each kind."""
    document = sample()
    document["joint_sets"] = [
        {"name": "A", "dip": 80, "dip_direction": 10, "kappa": 50, "shape": "polygon", "sides": 6,
         "placement": {"method": "poisson", "count": 5},
         "size": {"distribution": "lognormal", "mean": 3, "sd": 1}},
        {"name": "B", "dip": 20, "dip_direction": 200, "placement": {"method": "spacing", "spacing": 4,
         "origin": [5, 5, 5]}, "size": {"distribution": "power-law", "exponent": 2.5, "min": 1, "max": 5}},
    ]  # fmt: skip
    document["joints"][0]["extent"] = {"shape": "rectangle", "length": 4, "width": 2}
    document["excavations"] = [
        {"min": [0, 0, 0], "max": [2, 2, 2]},
        {"vertices": [[6, 6, 6], [9, 6, 6], [6, 9, 6], [6, 6, 9]]},
    ]
    return document


@pytest.mark.filterwarnings("error")  # an overflow on the way is a failure too
def test_a_wrong_value_in_any_field_is_refused_with_one_line_or_accepted():
    document = _rich_document()
    parse_project(document, "rich")
    places = list(_leaves(document))
    assert len(places) > 100
    for place in places:
        for value in WRONG_VALUES:
            try:
                parse_project(_replaced(document, place, value), "rich")
            except InputError as error:
                assert "\n" not in str(error) and str(error).startswith("rich: ")
            # any other exception fails the test, naming the place and the value


# --- huge arrays in fields ---------------------------------------------------------------------


def test_too_many_excavation_zones_or_vertices_are_refused_before_they_are_read():
    document = sample()
    document["excavations"] = [{"min": [0, 0, 0], "max": [1, 1, 1]}] * (MAX_EXCAVATIONS + 1)
    with pytest.raises(
        InputError, match=r"^p: excavations: has 1,001 zones, more than the 1,000 a file may have$"
    ):
        parse_project(document, "p")
    document["excavations"] = [{"vertices": [[1, 2, 3]] * (MAX_ZONE_VERTICES + 1)}]
    with pytest.raises(
        InputError,
        match=r"^p: excavations\[0\]\.vertices: has 10,001 points \(3-D\), more than the 10,000 a file"
        r" may have$",
    ):
        parse_project(document, "p")


def test_a_joint_larger_than_a_length_can_sensibly_be_is_refused():
    document = sample()
    document["joints"][0]["extent"] = {"shape": "square", "length": 1e300}
    with pytest.raises(InputError, match=r"joints\[0\]\.extent\.length: 1e\+300 must be <= 1e\+12$"):
        parse_project(document, "p")
    document["joints"] = []
    document["joint_sets"] = [
        {"name": "A", "dip": 10, "dip_direction": 0, "placement": {"method": "poisson", "count": 3},
         "size": {"distribution": "lognormal", "mean": 1e308, "sd": 1}}
    ]  # fmt: skip
    with pytest.raises(InputError, match=r"joint_sets\[0\]\.size\.mean: 1e\+308 must be <= 1e\+12$"):
        parse_project(document, "p")


def test_a_polygon_of_a_billion_sides_is_refused():
    document = sample()
    document["joints"][0]["extent"] = {"shape": "polygon", "sides": 10**9, "radius": 1}
    with pytest.raises(InputError, match=r"joints\[0\]\.extent\.sides: 1000000000 is not in \[3, 360\]$"):
        parse_project(document, "p")


# --- saving ------------------------------------------------------------------------------------


def test_a_save_killed_halfway_leaves_the_old_file_whole(tmp_path):
    target = tmp_path / "kept.rockslice.json"
    target.write_bytes(SAMPLE.read_bytes())
    before = target.read_bytes()
    script = f"""
        import json, os
        from rockslice_gui.core.files.project import load_project, save_project
        project = load_project({str(SAMPLE)!r})

        def dies_halfway(document, stream, **options):
            stream.write('{{"format": "rockslice-pro')
            stream.flush()
            os._exit(9)  # as a crash or a kill would: no exception handler, no clean-up

        json.dump = dies_halfway
        save_project(project, {str(target)!r})
    """
    done = subprocess.run([sys.executable, "-c", textwrap.dedent(script)], capture_output=True, timeout=120)
    assert done.returncode == 9, done.stderr
    assert target.read_bytes() == before
    assert load_project(target).raw == load_project(SAMPLE).raw
    # what the crash left is the temporary file, hidden beside the project, never the project
    assert [p.name.startswith(".kept.rockslice.json.") for p in tmp_path.iterdir() if p != target] == [True]


def test_a_save_into_a_read_only_folder_says_so_and_leaves_the_old_file(tmp_path, monkeypatch):
    target = tmp_path / "kept.rockslice.json"
    target.write_bytes(SAMPLE.read_bytes())
    before = target.read_bytes()

    def refused(*args, **kwargs):
        raise PermissionError(13, "Permission denied")

    # chmod does not stop root, so the folder's refusal is simulated where the writer meets it
    monkeypatch.setattr("tempfile.mkstemp", refused)
    with pytest.raises(PermissionError):
        save_project(load_project(SAMPLE), target)
    assert target.read_bytes() == before


def test_a_full_disk_during_generate_out_exits_1_naming_the_file_and_keeps_the_old_one(
    tmp_path, capsys, monkeypatch
):
    import errno

    import rockslice_gui.core.files.jsonfile as jsonfile

    target = tmp_path / "joints.json"
    target.write_text('{"an": "older file"}\n', encoding="utf-8")
    before = target.read_bytes()

    def disk_full(*args, **kwargs):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(jsonfile.os, "replace", disk_full)
    status = main(["generate", str(SAMPLE), "--out", str(target)])
    assert (status, capsys.readouterr().err) == (
        1,
        f"rockslice: {target}: cannot write (No space left on device)\n",
    )
    assert target.read_bytes() == before and [p.name for p in tmp_path.iterdir()] == ["joints.json"]
