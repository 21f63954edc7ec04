#!/usr/bin/env bash
# Installs what the build and the tests need on a fresh machine (idempotent): the Rust lint
# components, and a CMake >= 3.26 for the HDF5 library that hdf5-metno builds from source and links
# statically (Debian's CMake is older). Nothing else is needed on the system.
set -euo pipefail
cd "$(dirname "$0")/.."
rustup component add rustfmt clippy >/dev/null 2>&1 || true
cmake_ok() {
    command -v cmake >/dev/null 2>&1 && cmake --version | head -1 | grep -qE ' (3\.(2[6-9]|[3-9][0-9])|[4-9][0-9]*)\.'
}
if ! cmake_ok; then
    python3 -m pip install --quiet 'cmake>=3.26'
    bin="$(python3 -c 'import sysconfig; print(sysconfig.get_path("scripts"))')/cmake"
    if ! cmake_ok && [ -x "$bin" ]; then
        mkdir -p "$HOME/.cargo/bin"
        ln -sf "$bin" "$HOME/.cargo/bin/cmake"
    fi
fi
cmake_ok || { echo "setup: no CMake >= 3.26 on PATH" >&2; exit 1; }
