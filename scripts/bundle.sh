#!/usr/bin/env bash
# The one-folder bundle that runs with no Python installed: bash scripts/bundle.sh [WHEEL]
#
# Builds dist/rockslice/ with PyInstaller (packaging/rockslice.spec): rockslice-gui (the window) and
# rockslice (the command line) beside one _internal/ folder with Python, Qt, VTK and numba. Zip or
# copy that folder anywhere and run dist/rockslice/rockslice-gui. The bundle is built from the
# package installed from WHEEL (built with `python -m build` when not given) into a clean virtual
# environment, never from the repository's editable .venv, so it carries what a user's install
# carries. Run it on each platform the bundle is for (PyInstaller does not cross-compile).
#
# BUNDLE_VENV: the virtual environment to build in (default build/bundle-venv, made if missing);
# BUNDLE_DIST: where the bundle goes (default dist); BUNDLE_WORK: PyInstaller's work folder (build/pyinstaller).
set -euo pipefail

source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

BUNDLE_VENV="${BUNDLE_VENV:-$REPO_ROOT/build/bundle-venv}"
BUNDLE_DIST="${BUNDLE_DIST:-$REPO_ROOT/dist}"
wheel="${1:-}"

if [ -z "$wheel" ]; then
    say "building the wheel"
    "$PYTHON" -m venv "$REPO_ROOT/build/tools-venv"
    "$REPO_ROOT/build/tools-venv/bin/pip" install --quiet build
    rm -rf "$REPO_ROOT/build/wheel"
    "$REPO_ROOT/build/tools-venv/bin/python" -m build --wheel --outdir "$REPO_ROOT/build/wheel" "$REPO_ROOT"
    wheel="$(ls "$REPO_ROOT"/build/wheel/rockslice_gui-*.whl)"
fi
[ -x "$BUNDLE_VENV/bin/python" ] || "$PYTHON" -m venv "$BUNDLE_VENV"
say "installing $wheel into $BUNDLE_VENV"
"$BUNDLE_VENV/bin/pip" install --quiet "$wheel"
"$BUNDLE_VENV/bin/pip" install --quiet --force-reinstall --no-deps "$wheel"  # this wheel, even at the same version
"$BUNDLE_VENV/bin/pip" install --quiet "pyinstaller>=6.10" "pyinstaller-hooks-contrib>=2025.1"

say "building the bundle with PyInstaller (a few minutes)"
cd "$REPO_ROOT/packaging"
"$BUNDLE_VENV/bin/pyinstaller" --noconfirm --log-level WARN --distpath "$BUNDLE_DIST" \
    --workpath "${BUNDLE_WORK:-$REPO_ROOT/build/pyinstaller}" rockslice.spec
# Byte-compile the package's sources once here, so that no start compiles them (or writes beside them).
"$BUNDLE_VENV/bin/python" -m compileall -q "$BUNDLE_DIST/rockslice/_internal/rockslice_gui"
say "bundle: $BUNDLE_DIST/rockslice ($(du -sh "$BUNDLE_DIST/rockslice" | cut -f1)); start it with" \
    "$BUNDLE_DIST/rockslice/rockslice-gui"
