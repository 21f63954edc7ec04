#!/usr/bin/env bash
# Installs what the build and the tests need on a fresh machine (idempotent): the Rust lint
# components, and a CMake >= 3.26 for the HDF5 library that hdf5-metno builds from source and links
# statically (Debian's CMake is older); and for the MPI build (`--features mpi`, tested by
# scripts/test-mpi.sh) an MPI library with its headers and libclang (rsmpi's bindgen), from apt
# when missing: mpich, libmpich-dev, libclang-dev. The default build needs none of them.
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

# MPI (MPICH) and libclang for the `mpi` feature, with apt-get when a package is missing (as root,
# or with sudo when there is one).
mpi_packages=()
for pkg in mpich libmpich-dev libclang-dev; do
    dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q 'install ok installed' || mpi_packages+=("$pkg")
done
if [ "${#mpi_packages[@]}" -gt 0 ]; then
    if [ "$(id -u)" -eq 0 ]; then
        apt_get=(apt-get)
    elif command -v sudo >/dev/null 2>&1; then
        apt_get=(sudo apt-get)
    else
        echo "setup: missing ${mpi_packages[*]} and no root or sudo to install them" >&2
        exit 1
    fi
    "${apt_get[@]}" update -qq
    DEBIAN_FRONTEND=noninteractive "${apt_get[@]}" install -y -qq --no-install-recommends "${mpi_packages[@]}"
fi
command -v mpirun >/dev/null 2>&1 || { echo "setup: no mpirun on PATH" >&2; exit 1; }
