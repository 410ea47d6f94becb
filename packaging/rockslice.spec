# PyInstaller's recipe for the one-folder bundle (scripts/bundle.sh runs it): dist/rockslice/ holds
# rockslice-gui (the window) and rockslice (the command line), sharing one _internal/ folder with
# Python, Qt (PySide6), VTK, numba and llvmlite. PyInstaller's own hooks and those of
# pyinstaller-hooks-contrib collect PySide6, vtkmodules, pyvista, numba, llvmlite and imageio-ffmpeg.
#
# The package goes in as .py source files, not into the archive (module_collection_mode "py"):
# numba caches a kernel only when its source file exists, and finds its cache by that file's path
# (rockslice_gui/warmup.py and userdirs.py: the cache is in the user's folder, one per executable).
# The samples and resources travel as the package's data, where rockslice_gui/bundled.py looks.
from PyInstaller.utils.hooks import collect_data_files, collect_submodules

# Optional parts of the libraries that the program never imports: tests, notebooks, other GUIs.
EXCLUDES = ["tkinter", "IPython", "pytest", "dask", "distributed", "trame", "jupyter_client", "PyQt5", "PyQt6"]

analysis = Analysis(
    ["rockslice-gui.py", "rockslice.py"],
    datas=collect_data_files("rockslice_gui"),
    hiddenimports=collect_submodules("rockslice_gui"),
    excludes=EXCLUDES,
    module_collection_mode={"rockslice_gui": "py"},
)
archive = PYZ(analysis.pure)


def entry(script):
    """The archive's scripts for one executable: PyInstaller's runtime hooks and that entry script."""
    other = {"rockslice-gui": "rockslice", "rockslice": "rockslice-gui"}[script]
    return [item for item in analysis.scripts if item[0] != other]


window = EXE(archive, entry("rockslice-gui"), exclude_binaries=True, name="rockslice-gui", console=False)
command = EXE(archive, entry("rockslice"), exclude_binaries=True, name="rockslice", console=True)
COLLECT(window, command, analysis.binaries, analysis.datas, name="rockslice")
