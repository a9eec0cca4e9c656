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

# --- win64 (docs/windows.md): the FMUs' DLLs cross-built in a Debian 13 chroot (root and
# debootstrap; cached in /var/cache/fmu-win64) and packaged beside linux64, so that every
# check below runs on the two-platform FMUs; the Wine tests come last.
echo "== win64: cross build of the FMUs, packaged beside linux64"
win64_started=$SECONDS
win64_missing=$(study/packer/cross/win64.sh check) || true
if [ -z "$win64_missing" ]; then
  study/packer/cross/win64.sh fmus --out dist
  echo "win64 cross build of the FMUs: $((SECONDS - win64_started)) s"
else
  echo "SKIPPED: the win64 build and the Wine tests: $win64_missing"
fi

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

echo "== win64 under Wine: the DLLs, each FMU's life cycle and cosim.exe against Linux"
if [ -z "$win64_missing" ]; then
  win64_started=$SECONDS
  .venv/bin/python -m pytest -q -s -rs tests/win64
  echo "win64 Wine tests (cosim.exe cross build included): $((SECONDS - win64_started)) s"
else
  echo "SKIPPED: the Wine tests: $win64_missing"
fi
