# Shared by scripts/run.sh, scripts/rockslice.sh and scripts/test.sh (sourced, not run): the repository's virtual
# environment and the Debian packages the program and its tests need.
#
# ROCKSLICE_VENV overrides where the virtual environment lives (default: .venv in the repository);
# PYTHON the interpreter it is made from (default: python3, which must be 3.11 or newer).

REPO_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
VENV="${ROCKSLICE_VENV:-$REPO_ROOT/.venv}"
PYTHON="${PYTHON:-python3}"
export PIP_DISABLE_PIP_VERSION_CHECK=1

# What Qt's xcb platform and VTK's OpenGL need at run time, Xvfb and Mesa's software OpenGL for a
# machine without a screen or a GPU (DESIGN.md section 8), and a font.
QT_PACKAGES=(
    xvfb xauth libxkbcommon-x11-0 libxcb-cursor0 libxcb-icccm4 libxcb-keysyms1 libxcb-shape0
    libxcb-xinerama0 libxcb-randr0 libxcb-render-util0 libxcb-image0 libegl1 libgl1-mesa-dri
    libglx-mesa0 libglib2.0-0 libfontconfig1 libdbus-1-3 libxrender1 fonts-dejavu-core
)

# has_display: true if there is a screen to open a window on (X11 or Wayland).
has_display() {
    [ -n "${DISPLAY:-}" ] || [ -n "${WAYLAND_DISPLAY:-}" ]
}

say() {
    echo "rockslice: $*" >&2
}

# ensure_debian_packages PACKAGE...: apt-get install the ones dpkg does not list as installed.
# Needs root; otherwise (or off Debian) it only says what is missing.
ensure_debian_packages() {
    if ! command -v dpkg >/dev/null 2>&1; then
        say "not a Debian system: make sure these are installed: $*"
        return 0
    fi
    local missing=() package
    for package in "$@"; do
        dpkg -s "$package" 2>/dev/null | grep -q '^Status: install ok installed' || missing+=("$package")
    done
    if [ "${#missing[@]}" -eq 0 ]; then
        return 0
    fi
    if [ "$(id -u)" -ne 0 ]; then
        say "missing Debian packages; as root run: apt-get install -y ${missing[*]}"
        return 0
    fi
    say "installing Debian packages: ${missing[*]}"
    apt-get update -q
    DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
}

# ensure_venv: create the virtual environment if it does not exist yet.
ensure_venv() {
    if [ -x "$VENV/bin/python" ]; then
        return 0
    fi
    if ! "$PYTHON" -c 'import sys; sys.exit(sys.version_info < (3, 11))' 2>/dev/null; then
        say "$PYTHON is missing or older than Python 3.11; set PYTHON to a Python 3.11 interpreter"
        exit 1
    fi
    if ! "$PYTHON" -c 'import ensurepip, venv' 2>/dev/null; then
        ensure_debian_packages python3-venv  # Debian ships venv's pip bootstrap separately
    fi
    say "creating the virtual environment $VENV"
    "$PYTHON" -m venv "$VENV"
}

# The stamp that records an install of the package with EXTRAS ("" or "test") for this pyproject.toml.
_stamp() {
    echo "$VENV/.rockslice-installed${1:+-$1}"
}

_wanted() {
    sha256sum "$REPO_ROOT/pyproject.toml" | cut -d' ' -f1
}

# installed_with EXTRAS: true if the package was installed with EXTRAS for the current pyproject.toml.
installed_with() {
    local stamp
    stamp="$(_stamp "$1")"
    [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$(_wanted)" ]
}

# install_package EXTRAS: pip install the repository, editable, with EXTRAS, unless already done.
install_package() {
    if installed_with "$1"; then
        return 0
    fi
    say "installing rockslice-gui${1:+[$1]} into $VENV"
    "$VENV/bin/python" -m pip install --quiet --editable "$REPO_ROOT${1:+[$1]}"
    # numba compiles the LP kernels on first use and caches them: pay that here, not in the window
    say "compiling the LP kernels (once per installation)"
    "$VENV/bin/rockslice" slice "$REPO_ROOT/samples/classroom-3d.rockslice.json" --mode min-size --min-size 1 \
        >/dev/null
    _wanted >"$(_stamp "$1")"
}
