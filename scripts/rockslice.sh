#!/usr/bin/env bash
# The command line in the repository's .venv: bash scripts/rockslice.sh slice PROJECT [OPTIONS...]
# (also generate, stats; see bash scripts/rockslice.sh --help). Creates and installs .venv if needed.
set -euo pipefail

source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

ensure_venv
installed_with test || install_package ""
exec "$VENV/bin/rockslice" "$@"
