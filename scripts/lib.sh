# Shared by scripts/run.sh and scripts/test.sh (sourced, not run): the repository's virtual
# environment and the Debian packages the program and its tests need.
#
# ROCKSLICE_VENV overrides where the virtual environment lives (default: .venv in the repository);
# PYTHON the interpreter it is made from (default: python3, which must be 3.11 or newer).

REPO_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
VENV="${ROCKSLICE_VENV:-$REPO_ROOT/.venv}"
PYTHON="${PYTHON:-python3}"
export PIP_DISABLE_PIP_VERSION_CHECK=1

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
    _wanted >"$(_stamp "$1")"
}
