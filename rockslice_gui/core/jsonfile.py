"""Reading and atomically writing the JSON files of the project (project files, blocks files).

Reading turns every way a file can be unreadable into an ``InputError`` naming the file (and the
line and column for a JSON syntax error). Writing goes to a temporary file in the target's
directory, is flushed to disk, then renamed over the target, so a failure at any point leaves
the old file as it was. The layout is fixed (two-space indent, keys in the order given, UTF-8,
one final newline), so writing what was read gives the same bytes.
"""

from __future__ import annotations

import contextlib
import json
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any, TextIO

from .errors import MISSING, InputError, show_value

__all__ = ["atomic_path", "atomic_text_file", "read_json", "write_json_atomic"]


class _DuplicateKeyError(ValueError):
    def __init__(self, key: str) -> None:
        super().__init__(key)
        self.key = key


def _refuse_duplicate_keys(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    """``object_pairs_hook`` for ``json.loads``: a key written twice would silently lose a value."""
    result: dict[str, Any] = {}
    for key, value in pairs:
        if key in result:
            raise _DuplicateKeyError(key)
        result[key] = value
    return result


def _read_text(path: Path, source: str) -> str:
    try:
        return path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputError(source, "", MISSING, "no such file") from None
    except IsADirectoryError:
        raise InputError(source, "", MISSING, "is a directory, not a file") from None
    except UnicodeDecodeError as error:
        raise InputError(source, "", MISSING, f"is not UTF-8 text (byte {error.start})") from None
    except OSError as error:
        raise InputError(source, "", MISSING, f"cannot be read ({error.strerror})") from None


def read_json(path: str | os.PathLike[str]) -> Any:
    """The parsed content of a JSON file; ``InputError`` (file named as given) if it cannot be had."""
    source = str(path)
    text = _read_text(Path(path), source)
    try:
        return json.loads(text, object_pairs_hook=_refuse_duplicate_keys)
    except json.JSONDecodeError as error:
        where = f"line {error.lineno}, column {error.colno}"
        raise InputError(source, where, MISSING, f"is not valid JSON ({error.msg})") from None
    except _DuplicateKeyError as error:
        raise InputError(
            source, "", MISSING, f"has the key {show_value(error.key)} twice in one object"
        ) from None


def _new_file_mode() -> int:
    """The permissions a newly created file gets under the current umask."""
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask


def _fsync_directory(directory: Path) -> None:
    """Make the rename durable (POSIX); a no-op where directories cannot be opened."""
    with contextlib.suppress(OSError):
        fd = os.open(directory, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike[str], suffix: str = ".tmp") -> Iterator[Path]:
    """A temporary path to write a file at, which replaces ``path`` only if the block ends normally.

    The temporary file is in the target's directory; its name ends in ``suffix`` (a writer that
    picks the format by the name, as imageio does, needs ``".tmp.gif"``). Leaving the block
    normally fsyncs it, gives it the old file's permissions and renames it over ``path``; any
    failure, or an exception raised to stop (a cancelled export), removes it and leaves the old
    file.
    """
    target = Path(path)
    directory = target.parent
    mode = target.stat().st_mode & 0o7777 if target.exists() else _new_file_mode()
    fd, name = tempfile.mkstemp(prefix=f".{target.name}.", suffix=suffix, dir=directory)
    os.close(fd)
    temporary = Path(name)
    try:
        yield temporary
        fd = os.open(temporary, os.O_RDWR)  # Windows fsyncs only a file open for writing
        try:
            os.fsync(fd)
        finally:
            os.close(fd)
        os.chmod(temporary, mode)
        os.replace(temporary, target)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(temporary)
        raise
    _fsync_directory(directory)


@contextlib.contextmanager
def atomic_text_file(path: str | os.PathLike[str]) -> Iterator[TextIO]:
    """A UTF-8 text stream that replaces ``path`` only once everything was written and flushed
    (``atomic_path``): any failure (an exception in the block, a full disk) leaves the old file."""
    with atomic_path(path) as temporary, open(temporary, "w", encoding="utf-8", newline="\n") as stream:
        yield stream


def write_json_atomic(path: str | os.PathLike[str], document: Any) -> None:
    """Write ``document`` as JSON to ``path`` atomically; the old file survives any failure.

    Non-finite floats are refused (``ValueError``): they are not JSON.
    """
    with atomic_text_file(path) as stream:
        json.dump(document, stream, indent=2, ensure_ascii=False, allow_nan=False)
        stream.write("\n")
