#!/usr/bin/env bash
# Slice a project: bash scripts/run.sh [PROJECT [OPTIONS...]]   (see: bash scripts/run.sh --help)
#
# Creates (or reuses) .venv in the repository, installs the package if needed, then runs
# "rockslice slice" with the arguments given, or on the bundled 3-D classroom sample without any.
set -euo pipefail

source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

ensure_venv
installed_with test || install_package ""
if [ "$#" -eq 0 ]; then
    set -- "$REPO_ROOT/samples/classroom-3d.rockslice.json"
fi
exec "$VENV/bin/rockslice" slice "$@"
