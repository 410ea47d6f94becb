#!/usr/bin/env bash
# Open the window: bash scripts/run.sh [PROJECT] [--mode M] [--step K] [--screenshot OUT.png [--size WxH]]
#
# Creates (or reuses) .venv in the repository, installs the program if needed (and, as root, the
# Debian libraries Qt needs when they are missing), then opens the window on PROJECT, or on the
# bundled 3-D classroom sample without one. On a machine without a screen it writes a picture of
# the window instead (rockslice-window.png, or the --screenshot given) and says so.
set -euo pipefail

source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

ensure_debian_packages "${QT_PACKAGES[@]}"
ensure_venv
installed_with test || install_package ""
if has_display; then
    exec "$VENV/bin/rockslice-gui" "$@"
fi
case " $* " in
    *" --screenshot "*) ;;
    *) set -- "$@" --screenshot rockslice-window.png
       say "no display (DISPLAY is not set): writing a picture of the window to rockslice-window.png;" \
           "run on a desktop, or over ssh -X, to use the window" ;;
esac
exec xvfb-run -a -s "-screen 0 1920x1200x24" "$VENV/bin/rockslice-gui" "$@"
