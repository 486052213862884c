#!/usr/bin/env bash
# The whole test suite: formatting, lints, and every test (unit, integration, CLI), in release
# mode (the physics tests simulate full walking cycles). Run from anywhere:
#   bash scripts/test-all.sh
set -euo pipefail
cd "$(dirname "$0")/.."

# What the tests need beyond the Rust toolchain: rustfmt and clippy, and libclang for bindgen
# in fmi-sys, which the importer tests of tests/importer build (plain `cargo test` never needs
# it). Python packages come from a pinned list into .venv below.
rustup component add rustfmt clippy >/dev/null 2>&1 || true

# True when bindgen (clang-sys) can load a libclang: the names it looks for are libclang.so,
# libclang.so.N and libclang-N.so*, in LIBCLANG_PATH or the system's library folders.
# libclang-cpp.so.N (the C++ interface, on many images) is not one of them.
have_libclang() {
  local dir file
  for dir in ${LIBCLANG_PATH:-} /usr/lib/llvm-*/lib /usr/lib/x86_64-linux-gnu /usr/lib64 /usr/local/lib; do
    for file in "$dir"/libclang.so "$dir"/libclang.so.[0-9]* "$dir"/libclang-[0-9]*.so*; do
      [ -e "$file" ] && return 0
    done
  done
  return 1
}
# True when clang's own headers (stddef.h among them, which the FMI headers include) are where
# libclang looks for them: libclang1-N alone (a runtime library some images carry) has none,
# and bindgen then fails with "'stddef.h' file not found"; libclang-common-N-dev holds them.
have_clang_headers() {
  local file
  for file in /usr/lib/llvm-*/lib/clang/*/include/stddef.h /usr/lib/clang/*/include/stddef.h; do
    [ -e "$file" ] && return 0
  done
  return 1
}
if ! have_libclang || ! have_clang_headers; then
  bash scripts/apt-install.sh "libclang-dev (Debian) for fmi-sys's bindgen" libclang-dev
  have_libclang || { echo "libclang-dev is installed but no libclang.so was found" >&2; exit 1; }
  have_clang_headers || { echo "libclang-dev is installed but clang's stddef.h was not found" >&2; exit 1; }
fi

# Wine runs the FMU's win64 binaries in tests/acceptance/test_windows.py (fmu/build.sh installs
# the rustup target and mingw-w64 it builds them with).
command -v wine >/dev/null || bash scripts/apt-install.sh "Debian's wine64 for the win64 tests" wine64 wine

# Headless Chromium checks the FMU's documentation page (tests/acceptance/test_documentation_page.py).
command -v chromium >/dev/null || bash scripts/apt-install.sh "Debian's chromium for the documentation page's test" chromium

echo "== cargo fmt --check"
cargo fmt --all -- --check
echo "== cargo clippy -D warnings"
cargo clippy --release --workspace --all-targets --features test-hooks -- -D warnings
echo "== cargo doc, warnings as errors (every public item documented, no broken links)"
RUSTDOCFLAGS="-D warnings" cargo doc --no-deps --package hipwear
echo "== build target/fmu/hipwear.fmu (the importer tests and the acceptance tests load it)"
bash fmu/build.sh
echo "== cargo test --release --features test-hooks (the library, the CLI, the FMU's exports)"
cargo test --release --features test-hooks
echo "== cargo test --release -p hipwear-importer-tests (the fmi and fmi-sys crates)"
cargo test --release -p hipwear-importer-tests
echo "== benchmarks compile"
cargo bench --no-run >/dev/null
echo "== acceptance in real FMI hosts (FMPy, libcosim, fmutool; win64 under Wine), venv from a pinned list"
if [ ! -x .venv/bin/python ] || ! cmp -s tests/acceptance/requirements.txt .venv/requirements.txt; then
  rm -rf .venv
  python3 -m venv .venv
  .venv/bin/pip install -q --disable-pip-version-check -r tests/acceptance/requirements.txt
  cp tests/acceptance/requirements.txt .venv/requirements.txt
fi
.venv/bin/python -m pytest -q tests/acceptance
echo "all tests passed"
