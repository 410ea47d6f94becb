"""A menu entry, an icon and the project file type, for the current user (freedesktop, Linux).

``rockslice-gui --install-desktop-entry`` writes, under ``$XDG_DATA_HOME`` (``~/.local/share``):

- ``applications/rockslice-gui.desktop``: the menu entry, starting this installation's
  ``rockslice-gui`` (its absolute path: a pipx or virtual-environment ``bin`` need not be on the
  desktop's PATH) with the file double-clicked;
- ``icons/hicolor/scalable/apps/rockslice-gui.svg``: the program's icon;
- ``mime/packages/rockslice-gui.xml``: the type ``application/x-rockslice+json`` for
  ``*.rockslice.json`` (a kind of JSON), so that the file manager opens projects with the app;

then rebuilds the user's databases with ``update-mime-database`` and ``update-desktop-database``
where they are installed. ``--uninstall-desktop-entry`` removes the
three files. Nothing needs root. Windows and macOS get these from the bundle (docs/install.md).
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

from .bundled import resource

__all__ = [
    "DESKTOP_FLAGS", "MIME_TYPE", "NAME", "entry_files", "install_desktop_entry", "uninstall_desktop_entry"
]  # fmt: skip

NAME = "rockslice-gui"
MIME_TYPE = "application/x-rockslice+json"
_GLOB = "*.rockslice.json"

_MIME_XML = f"""<?xml version="1.0" encoding="UTF-8"?>
<mime-info xmlns="http://www.freedesktop.org/standards/shared-mime-info">
  <mime-type type="{MIME_TYPE}">
    <comment>rockslice project</comment>
    <sub-class-of type="application/json"/>
    <icon name="{NAME}"/>
    <glob pattern="{_GLOB}" weight="60"/>
  </mime-type>
</mime-info>
"""


def _data_home() -> Path:
    given = os.environ.get("XDG_DATA_HOME")
    return Path(given) if given else Path.home() / ".local" / "share"


def entry_files() -> dict[str, Path]:
    """Where the menu entry (``desktop``), the icon (``icon``) and the file type (``mime``) go."""
    home = _data_home()
    return {
        "desktop": home / "applications" / f"{NAME}.desktop",
        "icon": home / "icons" / "hicolor" / "scalable" / "apps" / f"{NAME}.svg",
        "mime": home / "mime" / "packages" / f"{NAME}.xml",
    }


def _command() -> list[str]:
    """This installation's ``rockslice-gui``: the bundle's executable, the script beside this
    Python, or this Python running the package."""
    if getattr(sys, "frozen", False):
        return [sys.executable]
    scripts = Path(sys.executable).parent
    for script in (scripts / NAME, scripts / f"{NAME}.exe"):
        if script.is_file():
            return [str(script)]
    return [sys.executable, "-m", "rockslice_gui"]


def _quoted(argument: str) -> str:
    """An Exec argument in the Desktop Entry Specification's double quotes."""
    escaped = "".join(f"\\{c}" if c in '"`$\\' else c for c in argument)
    return f'"{escaped}"'


def desktop_entry(command: list[str]) -> str:
    """The ``.desktop`` file's text for ``command``."""
    return "\n".join(
        [
            "[Desktop Entry]",
            "Type=Application",
            "Name=rockslice",
            "GenericName=Rock slicing method",
            "Comment=The rock slicing method of Boon, Houlsby & Utili, step by step",
            f"Exec={' '.join(_quoted(part) for part in command)} %f",
            f"TryExec={command[0]}",
            f"Icon={NAME}",
            "Terminal=false",
            "Categories=Education;Science;Geology;",
            f"MimeType={MIME_TYPE};",
            "Keywords=rock;joint;block;slicing;geology;stereonet;",
            "",
        ]
    )


def install_desktop_entry() -> int:
    """Write the three files (see the module docstring), rebuild the databases; exit status 0."""
    files = entry_files()
    for path in files.values():
        path.parent.mkdir(parents=True, exist_ok=True)
    files["desktop"].write_text(desktop_entry(_command()), encoding="utf-8")
    shutil.copyfile(resource("icons", "rockslice.svg"), files["icon"])
    files["mime"].write_text(_MIME_XML, encoding="utf-8")
    _refresh(files)
    for what, path in files.items():
        print(f"{NAME}: wrote the {what} file {path}")
    return 0


def uninstall_desktop_entry() -> int:
    """Remove the three files, rebuild the databases; exit status 0."""
    files = entry_files()
    for what, path in files.items():
        if path.exists():
            path.unlink()
            print(f"{NAME}: removed the {what} file {path}")
    _refresh(files)
    return 0


def _refresh(files: dict[str, Path]) -> None:
    """Rebuild the user's MIME and desktop-entry databases, where those tools are installed."""
    for tool, folder in (
        ("update-mime-database", files["mime"].parents[1]),
        ("update-desktop-database", files["desktop"].parent),
    ):
        found = shutil.which(tool)
        if found and folder.is_dir():
            subprocess.run([found, str(folder)], check=False, capture_output=True)


DESKTOP_FLAGS = {
    "--install-desktop-entry": (
        install_desktop_entry,
        "add rockslice to this user's desktop menu and open *.rockslice.json files with it (Linux), and exit",
    ),
    "--uninstall-desktop-entry": (
        uninstall_desktop_entry,
        "remove what --install-desktop-entry added, and exit",
    ),
}
"""``rockslice-gui``'s options that only write or remove these files: the action and its help."""
