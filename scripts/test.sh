#!/usr/bin/env bash
# Lint and run the whole test suite: bash scripts/test.sh [PYTEST OPTIONS...]
#
# Creates (or reuses) .venv in the repository, installs the package with its test extras, installs
# the Debian packages the window's tests need when they are missing (as root: Xvfb, Mesa and Qt's
# X libraries), then runs ruff and pytest on all cores (pytest-xdist); every test process gets its
# own virtual screen (pytest-xvfb). The exit status is pytest's: 0 passed, 1 some tests failed,
# 2 interrupted, 3 internal error, 4 usage error, 5 no tests collected.
set -euo pipefail

source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

ensure_debian_packages "${QT_PACKAGES[@]}"  # the window's tests run under Xvfb (pytest-xvfb)
ensure_venv
install_package test
cd "$REPO_ROOT"

"$VENV/bin/python" -m ruff check rockslice_gui tests benchmarks docs

status=0
"$VENV/bin/python" -m pytest -n auto "$@" || status=$?
if [ "$status" -ne 0 ]; then
    say "pytest exited with status $status"
fi
exit "$status"
