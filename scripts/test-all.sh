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
