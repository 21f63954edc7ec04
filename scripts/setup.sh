#!/usr/bin/env bash
# Installs what the build and the tests need on a fresh machine (idempotent).
set -euo pipefail
cd "$(dirname "$0")/.."
# Rust components used by the test script.
rustup component add rustfmt clippy >/dev/null 2>&1 || true
