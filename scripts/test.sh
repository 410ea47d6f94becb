#!/usr/bin/env bash
# Lint and run the whole test suite: bash scripts/test.sh [PYTEST OPTIONS...]
#
# Creates (or reuses) .venv in the repository, installs the package with its test extras, installs
# the Debian packages the GUI tests need when they are missing (as root), then runs ruff and pytest
# on all cores (pytest-xdist). The exit status is pytest's: 0 passed, 1 some tests failed,
# 2 interrupted, 3 internal error, 4 usage error, 5 no tests collected.
set -euo pipefail

source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

# Qt + VTK under Xvfb (DESIGN.md section 8).
GUI_TEST_PACKAGES=(
    xvfb xauth libxkbcommon-x11-0 libxcb-cursor0 libxcb-icccm4 libxcb-keysyms1 libxcb-shape0
    libxcb-xinerama0 libxcb-randr0 libxcb-render-util0 libxcb-image0 libegl1 libgl1-mesa-dri
    libglx-mesa0 libglib2.0-0 libfontconfig1 libdbus-1-3 libxrender1 fonts-dejavu-core
)

ensure_debian_packages "${GUI_TEST_PACKAGES[@]}"
ensure_venv
install_package test
cd "$REPO_ROOT"

"$VENV/bin/python" -m ruff check rockslice_gui tests

status=0
"$VENV/bin/python" -m pytest -n auto "$@" || status=$?
if [ "$status" -ne 0 ]; then
    say "pytest exited with status $status"
fi
exit "$status"
