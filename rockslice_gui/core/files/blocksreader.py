"""Reading blocks files back at any size ``rockslice slice`` writes them (``blocksfile``).

A blocks file is read in one of three ways, told apart by its first bytes:

* a numpy archive (``.npz``, a zip: ``PK``): its columns, loaded one at a time, no pickles;
* the streamed JSON ``write_blocks_file`` writes (a first line ending ``"blocks":[``, then one
  block a line): the first line, then a line at a time, so memory does not grow with the file;
* any other JSON (an indented file, as earlier versions and the window's export wrote it): as
  one document through ``jsonfile.read_json`` and its limits (``MAX_BLOCKS_BYTES``).

``read_blocks`` gives the header as a document (everything but ``blocks``) and an iterator of
the blocks, each a ``Field`` named ``blocks[i]`` for messages; the numpy form gives each block
as the same dictionary the JSON holds, less its faces (no reader of this module needs them).
"""

from __future__ import annotations

import contextlib
import json
import os
import stat
import zipfile
from collections.abc import Iterator
from typing import Any

import numpy as np

from ..validation.errors import MISSING, InputError
from ..validation.limits import MAX_BLOCKS_BYTES, MAX_BLOCKS_CEILING, MAX_BLOCKS_VALUES
from ..validation.validate import Field
from .jsonfile import read_json

__all__ = ["FORMAT", "VERSION", "read_blocks"]

FORMAT = "rockslice-blocks"
VERSION = 1

_STREAMED = b',"blocks":['
_HEADER_LIMIT = 1_000_000
"""The longest first line of a streamed file read (it holds the header: a few hundred bytes)."""
_LINE_LIMIT = 64_000_000
"""The longest line of a streamed file read (a block of 10,000 faces takes about 2 MB)."""
_NPZ_COLUMNS = ("id", "volume", "inscribed_radius", "bounding_radius", "boundary", "cluster")


def read_blocks(path: str | os.PathLike[str]) -> tuple[dict[str, Any], Iterator[Field]]:
    """The header (a JSON object less ``blocks``) and the blocks of the file at ``path``."""
    source = str(path)
    first = b""
    with contextlib.suppress(OSError):  # what cannot be read, read_json refuses in one line
        if stat.S_ISREG(os.stat(path).st_mode):
            with open(path, "rb") as stream:
                first = stream.readline(_HEADER_LIMIT)
    if first.startswith(b"PK"):
        return _read_npz(path, source)
    if first.rstrip(b"\r\n").endswith(_STREAMED):
        return _header(first, source), _streamed_blocks(path, source)
    document = read_json(path, max_bytes=MAX_BLOCKS_BYTES, max_values=MAX_BLOCKS_VALUES, what="a blocks file")
    if not isinstance(document, dict):
        return document, iter(())  # the header's check names what is wrong
    header = {key: value for key, value in document.items() if key != "blocks"}
    return header, _document_blocks(document, source)


def _document_blocks(document: dict[str, Any], source: str) -> Iterator[Field]:
    """The blocks of a whole document, looked at only once the header has been checked."""
    yield from Field(source, "", document).child("blocks").items()


def _header(first: bytes, source: str) -> dict[str, Any]:
    try:
        header = json.loads(first.rstrip(b"\r\n")[: -len(_STREAMED)] + b"}")
    except (ValueError, RecursionError) as error:
        raise InputError(source, "", MISSING, f"line 1 is not JSON: {error}") from None
    if not isinstance(header, dict):
        raise InputError(source, "", MISSING, "line 1 is not a JSON object")
    return header


def _streamed_blocks(path: str | os.PathLike[str], source: str) -> Iterator[Field]:
    with open(path, "rb") as stream:
        stream.readline(_HEADER_LIMIT)
        index = 0
        for number, line in enumerate(iter(lambda: stream.readline(_LINE_LIMIT), b""), start=2):
            text = line.strip()
            if text == b"]}":
                return
            if not line.endswith(b"\n"):
                raise InputError(
                    source, f"blocks[{index}]", MISSING, f"line {number} is cut short or too long"
                )
            if index >= MAX_BLOCKS_CEILING:
                raise InputError(
                    source, "blocks", MISSING, f"has more than the {MAX_BLOCKS_CEILING:,} blocks a run makes"
                )
            try:
                block = json.loads(text.removesuffix(b","))
            except (ValueError, RecursionError) as error:
                raise InputError(
                    source, f"blocks[{index}]", MISSING, f"line {number} is not JSON: {error}"
                ) from None
            yield Field(source, f"blocks[{index}]", block)
            index += 1
    raise InputError(source, "blocks", MISSING, "ends before the list of blocks does (no closing ]})")


def _read_npz(path: str | os.PathLike[str], source: str) -> tuple[dict[str, Any], Iterator[Field]]:
    try:
        archive = np.load(path, allow_pickle=False)
        header = json.loads(str(archive["header"]))
        columns = {name: archive[name] for name in _NPZ_COLUMNS}
    except (OSError, ValueError, KeyError, zipfile.BadZipFile) as error:
        raise InputError(source, "", MISSING, f"is not a blocks archive (.npz): {error}") from None
    if not isinstance(header, dict):
        raise InputError(source, "header", MISSING, "is not a JSON object")
    count = len(columns["id"])
    if any(len(column) != count for column in columns.values()):
        raise InputError(source, "", MISSING, "has columns of different lengths")
    return header, _npz_blocks(columns, source)


def _npz_blocks(columns: dict[str, np.ndarray], source: str) -> Iterator[Field]:
    lists = {name: column.tolist() for name, column in columns.items()}
    for index in range(len(lists["id"])):
        radius, sphere, cluster = (
            lists[name][index] for name in ("inscribed_radius", "bounding_radius", "cluster")
        )
        block = {
            "id": lists["id"][index],
            "volume": lists["volume"][index],
            "inscribed_radius": None if radius != radius else radius,
            "bounding_radius": None if sphere != sphere else sphere,
            "boundary": lists["boundary"][index],
            "cluster": None if cluster < 0 else cluster,
        }
        yield Field(source, f"blocks[{index}]", block)
