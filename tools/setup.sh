#!/usr/bin/env bash
# Set-up for a fresh Debian 12 machine: the Debian packages the build, the tests and the HIL
# harness need, the cmocka source for the Cortex-M3 test images, and the project's Python
# environment (.venv) from the pinned requirements.txt. Everything already present is skipped.
# Needs root (or sudo) only when a Debian package is missing.
set -eu
cd "$(dirname "$0")/.."

DEB_PACKAGES=(
    build-essential make
    gcc-arm-none-eabi libnewlib-arm-none-eabi     # Cortex-M3 flight images (ARCHITECTURE.md)
    gcc-arm-linux-gnueabihf libc6-dev-armhf-cross # ARM Linux onboard computer
    qemu-system-arm qemu-user                     # run both under emulation
    libcmocka-dev                                 # C unit tests (Unity is on no reachable registry)
    liberfa-dev                                   # Earth rotation in the plant
    clang libclang-rt-14-dev                      # libFuzzer
    user-mode-linux kmod can-utils iproute2       # virtual CAN where the kernel has none
    dpkg-dev                                      # apt-get source (cmocka for the target)
    strace                                        # the PIL bench counts QEMU's system calls
    doxygen                                       # the API reference of the public flight headers (make docs)
    python3-venv
)

SUDO=
[ "$(id -u)" -eq 0 ] || SUDO=sudo

missing=()
for p in "${DEB_PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

# The Cortex-M3 unit tests build cmocka from Debian's source package.
CMOCKA_DIR=build/third_party/cmocka
need_src=0
[ -f "$CMOCKA_DIR/src/cmocka.c" ] || need_src=1
SRC_LIST=/etc/apt/sources.list.d/adcs-deb-src.sources
if [ "$need_src" -eq 1 ] && ! grep -rqs '^Types:.*deb-src' /etc/apt/sources.list.d/ \
        && ! grep -qs '^deb-src' /etc/apt/sources.list; then
    echo "setup: adding a deb-src entry ($SRC_LIST) for apt-get source cmocka"
    $SUDO tee "$SRC_LIST" >/dev/null <<'EOF'
Types: deb-src
URIs: http://deb.debian.org/debian
Suites: bookworm
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
EOF
fi

if [ "${#missing[@]}" -gt 0 ] || [ "$need_src" -eq 1 ]; then
    echo "setup: apt-get update"
    $SUDO apt-get update -q >/dev/null
fi
if [ "${#missing[@]}" -gt 0 ]; then
    echo "setup: installing ${missing[*]}"
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}" >/dev/null
fi

if [ "$need_src" -eq 1 ]; then
    echo "setup: fetching the cmocka source package"
    tmp=$(mktemp -d)
    if ! log=$(cd "$tmp" && apt-get source -q cmocka 2>&1); then
        printf '%s\n' "$log" >&2
        echo "setup: apt-get source cmocka failed (a deb-src entry and network are needed)" >&2
        rm -rf "$tmp"
        exit 1
    fi
    [ -f "$tmp"/cmocka-*/src/cmocka.c ] || { echo "setup: no src/cmocka.c in the cmocka source package" >&2; exit 1; }
    mkdir -p build/third_party
    rm -rf "$CMOCKA_DIR"
    mv "$tmp"/cmocka-*/ "$CMOCKA_DIR"
    rm -rf "$tmp"
fi

# Python environment, pinned, and the project's own package (pyproject.toml: adcs_campaign,
# editable, so every process started with this environment, a Dask worker in any directory
# included, imports this checkout's code). A .venv that is a symbolic link is an environment
# shared with other checkouts (the helpers' worktrees link the integrator's): it is managed where
# it lives, and installing this checkout's pins or package into it would change what the other
# checkouts run.
installed_from() {  # where .venv imports adcs_campaign from, run from elsewhere ("none": nowhere)
    local py=$PWD/.venv/bin/python
    (cd / && "$py" -c 'import os, adcs_campaign; print(os.path.dirname(adcs_campaign.__file__))' 2>/dev/null) || echo none
}
if [ -L .venv ]; then
    [ -x .venv/bin/python ] || { echo "setup: .venv links to $(readlink .venv), which has no bin/python" >&2; exit 1; }
    echo "setup: .venv is shared ($(readlink .venv)): left as it is (its adcs_campaign package: $(installed_from))"
else
    if [ ! -x .venv/bin/python ]; then
        echo "setup: creating .venv"
        python3 -m venv .venv
    fi
    if ! .venv/bin/python -m pip install -q --disable-pip-version-check -r requirements.txt; then
        echo "setup: pip install -r requirements.txt failed" >&2
        exit 1
    fi
    if [ "$(installed_from)" = "$PWD/tools/campaign" ]; then
        echo "setup: the project's package is installed from this checkout"
    elif ! .venv/bin/python -m pip install -q --disable-pip-version-check --no-deps -e .; then
        echo "setup: pip install -e . (the project's package, pyproject.toml) failed" >&2
        exit 1
    fi
fi
echo "setup: done"
