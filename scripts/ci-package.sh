#!/usr/bin/env bash
# CI's packaging checks (after the tests, from .ci/run): bash scripts/ci-package.sh [--no-bundle]
#
# In a temporary folder, as a user would have it and never from the repository's checkout:
#  1. builds the sdist and the wheel (python -m build);
#  2. installs the wheel into a clean virtual environment;
#  3. runs `rockslice slice` on a sample shipped in the wheel (the first run compiles the kernels,
#     into the user's cache folder), then, with the installation mounted read-only,
#     `rockslice-gui --screenshot` under Xvfb; fails if anything was written inside the installation;
#  4. writes the menu entry into a temporary XDG_DATA_HOME and validates it;
#  5. runs the test suite's smoke subset against the installed package;
#  6. builds the PyInstaller bundle (scripts/bundle.sh) and runs both commands from it with a bare
#     environment (no Python on PATH). --no-bundle skips this step.
# Each step says what it does and how long it took. ROCKSLICE_PACKAGE_KEEP=1 keeps the folder.
set -euo pipefail

source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

bundle=1
[ "${1:-}" = "--no-bundle" ] && bundle=0

# The smoke subset (about a minute): every shipped file, the kernel cache's place, the splash, the
# menu entry; the installed command line; a window opened and driven.
SMOKE_TESTS=(tests/test_installed.py tests/test_window.py tests/test_cli.py::test_the_installed_entry_point_runs
    tests/test_cli.py::test_python_dash_m_runs_the_command_line)

ensure_debian_packages "${QT_PACKAGES[@]}" desktop-file-utils shared-mime-info

WORK="$(mktemp -d /tmp/rockslice-package.XXXXXX)"
cleanup() { [ -n "${ROCKSLICE_PACKAGE_KEEP:-}" ] && say "kept $WORK" || rm -rf "$WORK"; }
trap cleanup EXIT

started=$SECONDS
step_started=$SECONDS
current=""
step() {
    [ -z "$current" ] || say "package step took $((SECONDS - step_started)) s: $current"
    current="$*"
    step_started=$SECONDS
    [ "$current" = "done" ] || say "package step: $current"
}
fail() {
    say "package check FAILED: $*"
    exit 1
}

# fresh HOME: sets FRESH to an env command with that HOME (and no XDG or Python variables of ours),
# as a new user would have it.
fresh() {
    mkdir -p "$1"
    FRESH=(env -u PYTHONPATH -u PYTHONHOME -u NUMBA_CACHE_DIR -u ROCKSLICE_CACHE_DIR -u ROCKSLICE_DATA_DIR
        -u XDG_CACHE_HOME -u XDG_DATA_HOME -u XDG_CONFIG_HOME HOME="$1" LANG=C.UTF-8)
}

# read_only DIR COMMAND...: COMMAND with DIR mounted read-only (a mount namespace of its own, as
# root), as on a read-only medium: not even root can write there. Where mounting is not allowed,
# DIR is only made read-only by its modes, and the check below (file times) is what remains.
if unshare -m sh -c 'mount --bind "$0" "$0" && mount -o remount,ro,bind "$0"' "$WORK" 2>/dev/null; then
    read_only() {
        unshare -m sh -c 'mount --bind "$0" "$0" && mount -o remount,ro,bind "$0" && exec "$@"' "$@"
    }
else
    say "cannot mount read-only here: the installation is made read-only by its file modes only"
    read_only() {
        chmod -R a-w "$1"
        shift
        "$@"
    }
fi

# window_picture DIR HOME PNG COMMAND...: a screenshot of the window with DIR read-only and a fresh
# HOME; prints the seconds from the command to the picture.
window_picture() {
    local dir="$1" home="$2" png="$3" began
    shift 3
    fresh "$home"
    began=$EPOCHREALTIME
    read_only "$dir" "${FRESH[@]}" xvfb-run -a -s "-screen 0 1920x1200x24" "$@" --screenshot "$png" \
        >"$WORK/gui.log" 2>&1 || { cat "$WORK/gui.log" >&2; fail "rockslice-gui --screenshot exited non-zero"; }
    [ -s "$png" ] || fail "no picture $png"
    awk -v a="$began" -v b="$EPOCHREALTIME" 'BEGIN { printf "%.1f", b - a }'
}

# untouched DIR STAMP: fail if anything in DIR is newer than STAMP.
untouched() {
    local written
    written="$(find "$1" -newer "$2" | head -5)"
    [ -z "$written" ] || fail "written inside the installation: $written"
    say "nothing was written inside $1"
}

step "1. python -m build: the sdist and the wheel"
"$PYTHON" -m venv "$WORK/tools"
"$WORK/tools/bin/pip" install --quiet build
"$WORK/tools/bin/python" -m build --outdir "$WORK/dist" "$REPO_ROOT" >"$WORK/build.log" 2>&1 \
    || { cat "$WORK/build.log" >&2; fail "python -m build"; }
wheel="$(ls "$WORK"/dist/rockslice_gui-*.whl)"
say "built $(basename "$wheel") ($(du -h "$wheel" | cut -f1)) and $(basename "$WORK"/dist/*.tar.gz)"

step "2. the wheel into a clean virtual environment"
"$PYTHON" -m venv "$WORK/venv"
"$WORK/venv/bin/pip" install --quiet "$wheel"
installed="$WORK/venv/lib/python3.$("$WORK/venv/bin/python" -c 'import sys; print(sys.version_info[1])')"
samples="$installed/site-packages/rockslice_gui/samples"
[ -f "$samples/hudson-limestone-3d.rockslice.json" ] || fail "the wheel has no samples folder"
say "installed: $(du -sh "$WORK/venv" | cut -f1) with its dependencies"
touch "$WORK/installed-stamp"

step "3a. rockslice slice on a shipped sample, by the installation's owner (the first run compiles the kernels)"
fresh "$WORK/cli-home"
"${FRESH[@]}" "$WORK/venv/bin/rockslice" slice "$samples/hudson-limestone-3d.rockslice.json" \
    >"$WORK/slice.out" 2>"$WORK/slice.err" || { cat "$WORK/slice.err" >&2; fail "rockslice slice"; }
cat "$WORK/slice.out" "$WORK/slice.err"
grep -q " 59 blocks" "$WORK/slice.out" || fail "rockslice slice did not give the sample's 59 blocks"
grep -q "compiling the LP kernels" "$WORK/slice.err" || fail "the first run did not say it compiles the kernels"
ls "$WORK"/cli-home/.cache/rockslice/kernels/*/*.nbi >/dev/null 2>&1 \
    || fail "no compiled kernels in the user's cache folder"

step "3b. rockslice-gui --screenshot under Xvfb, the installation mounted read-only (kernels cached by 3a)"
later=$(window_picture "$WORK/venv" "$WORK/cli-home" "$WORK/later.png" "$WORK/venv/bin/rockslice-gui")
say "installed window, command to picture: ${later} s (a later start: the kernels are in the cache)"
untouched "$WORK/venv" "$WORK/installed-stamp"

step "4. rockslice-gui --install-desktop-entry into a temporary XDG_DATA_HOME"
xdg="$WORK/xdg"
XDG_DATA_HOME="$xdg" "$WORK/venv/bin/rockslice-gui" --install-desktop-entry
desktop-file-validate "$xdg/applications/rockslice-gui.desktop" || fail "desktop-file-validate"
grep -q "application/x-rockslice+json:\*\.rockslice\.json" "$xdg/mime/globs2" \
    || fail "update-mime-database did not register *.rockslice.json"
[ -f "$xdg/icons/hicolor/scalable/apps/rockslice-gui.svg" ] || fail "no icon"

step "5. the smoke subset of the tests against the installed package"
chmod -R u+w "$WORK/venv"  # in case read_only could only change the modes
"$WORK/venv/bin/pip" install --quiet pytest pytest-qt pytest-xvfb hypothesis
where="$(cd "$WORK" && env -u PYTHONPATH "$WORK/venv/bin/python" -c 'import rockslice_gui; print(rockslice_gui.__file__)')"
case "$where" in "$WORK/venv/"*) ;; *) fail "the tests would import rockslice_gui from $where" ;; esac
say "rockslice_gui under test: $where"
(cd "$WORK" && env -u PYTHONPATH "$WORK/venv/bin/python" -m pytest -p no:cacheprovider -q \
    --rootdir "$REPO_ROOT" -c "$REPO_ROOT/pyproject.toml" "${SMOKE_TESTS[@]/#/$REPO_ROOT/}") \
    || fail "the smoke tests against the installed package"

if [ "$bundle" -eq 1 ]; then
    step "6a. scripts/bundle.sh: the PyInstaller bundle, from the installed wheel"
    BUNDLE_VENV="$WORK/venv" BUNDLE_DIST="$WORK/bundle" BUNDLE_WORK="$WORK/pyinstaller" \
        bash "$REPO_ROOT/scripts/bundle.sh" "$wheel"
    app="$WORK/bundle/rockslice"
    say "bundle: $(du -sh "$app" | cut -f1)"
    touch "$WORK/bundled-stamp"

    step "6b. the bundle's rockslice slice and rockslice-gui --screenshot, with no Python on PATH"
    bare=(env PATH=/usr/bin:/bin)
    fresh "$WORK/bundle-home"
    read_only "$app" "${FRESH[@]}" "${bare[@]}" "$app/rockslice" slice \
        "$app/_internal/rockslice_gui/samples/hudson-limestone-3d.rockslice.json" >"$WORK/slice.out" \
        || fail "the bundle's rockslice slice"
    cat "$WORK/slice.out"
    grep -q " 59 blocks" "$WORK/slice.out" || fail "the bundle's rockslice slice did not give 59 blocks"
    # the window's executable has a kernel cache of its own (userdirs.kernel_cache_folder): it compiles
    first=$(window_picture "$app" "$WORK/bundle-home" "$WORK/bundle-first.png" "${bare[@]}" "$app/rockslice-gui")
    later=$(window_picture "$app" "$WORK/bundle-home" "$WORK/bundle-later.png" "${bare[@]}" "$app/rockslice-gui")
    say "bundle window, command to picture: first start ${first} s (compiles, with the splash), later start ${later} s"
    untouched "$app" "$WORK/bundled-stamp"
fi

step "done"
say "package checks passed in $((SECONDS - started)) s"
