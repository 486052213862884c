#!/usr/bin/env bash
# The whole test suite: formatting, lints, and every test (unit, integration, CLI), in release
# mode (the physics tests simulate full walking cycles). Run from anywhere:
#   bash scripts/test-all.sh
set -euo pipefail
cd "$(dirname "$0")/.."

# What the tests need beyond the Rust toolchain: rustfmt and clippy, and Debian's libclang-dev
# for bindgen in fmi-sys (the test-side FMI importer). Python packages come from a pinned list
# into .venv below.
rustup component add rustfmt clippy >/dev/null 2>&1 || true
if ! ls /usr/lib/llvm-*/lib/libclang*.so* >/dev/null 2>&1; then
  echo "== installing libclang-dev (Debian) for fmi-sys"
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends libclang-dev >/dev/null
fi

echo "== cargo fmt --check"
cargo fmt --all -- --check
echo "== cargo clippy -D warnings"
cargo clippy --release --all-targets -- -D warnings
echo "== build target/fmu/hipwear.fmu (the fmi-crate import test loads it)"
bash fmu/build.sh
echo "== cargo test --release"
cargo test --release
echo "== benchmarks compile"
cargo bench --no-run >/dev/null
echo "== acceptance in real FMI hosts (FMPy, libcosim, fmutool), venv from a pinned list"
if [ ! -x .venv/bin/python ] || ! cmp -s tests/acceptance/requirements.txt .venv/requirements.txt; then
  rm -rf .venv
  python3 -m venv .venv
  .venv/bin/pip install -q --disable-pip-version-check -r tests/acceptance/requirements.txt
  cp tests/acceptance/requirements.txt .venv/requirements.txt
fi
.venv/bin/python -m pytest -q tests/acceptance
echo "all tests passed"
