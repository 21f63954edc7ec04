#!/usr/bin/env bash
# Every test of the project, as CI runs it: formatting and lints, the Rust workspace in release
# mode (the Taylor-bar validation runs are heavy), and the benches compile.
set -euo pipefail
cd "$(dirname "$0")/.."

echo "== cargo fmt --check"
cargo fmt --all -- --check
echo "== cargo clippy"
cargo clippy --release --all-targets -- -D warnings
echo "== cargo test (release)"
cargo test --release

echo "== Python bindings (fresh virtual environment, README install command)"
python3 -m venv target/venv-py
target/venv-py/bin/pip install --quiet --upgrade pip
target/venv-py/bin/pip install --quiet "./crates/sph-py[test]"
cargo clippy --release -p sph-py --all-targets --no-deps -- -D warnings
SPH_CLI="$PWD/target/release/sph" target/venv-py/bin/python -m pytest crates/sph-py/tests -q
