#!/usr/bin/env bash
# The whole test suite, from a fresh clone: format and lint checks, unit tests, the FMUs
# packaged and loaded through independent importers (fmi-rs from Rust, FMPy from Python).
set -euo pipefail
cd "$(dirname "$0")"

echo "== cargo fmt --check"
cargo fmt --all -- --check

echo "== cargo clippy"
cargo clippy --workspace --all-targets --locked -- -D warnings

echo "== package the FMUs"
cargo run --release --locked -q -p fmu-packer -- --out dist

echo "== cargo test"
cargo test --workspace --locked --release

# --- robustness suite (tests/robustness): memcheck of each FMU's life cycle and of a
# short master run; no invalid read or write, 0 bytes definitely lost.
echo "== valgrind"
tests/robustness/valgrind.sh
# --- end of the robustness block

echo "== FMPy, libcosim and FMU Manipulation Toolbox checks"
if [ ! -x .venv/bin/python ]; then
  python3 -m venv .venv
fi
.venv/bin/pip install -q --disable-pip-version-check -r tests/python/requirements.txt
.venv/bin/python -m pytest -q tests/python
