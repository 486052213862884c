#!/usr/bin/env bash
# Builds the release cdylib and CLI for linux64 and win64, then writes target/fmu/hipwear.fmu
# (both binaries) and target/fmu/hipwear.exe (the Windows command line).
#   bash fmu/build.sh
# Installs what the Windows build needs when it is missing: the rustup target
# x86_64-pc-windows-gnu and Debian's mingw-w64 linker (gcc-mingw-w64-x86-64).
set -euo pipefail
cd "$(dirname "$0")/.."

WINDOWS=x86_64-pc-windows-gnu
if ! rustup target list --installed 2>/dev/null | grep -qx "$WINDOWS"; then
  echo "== rustup target add $WINDOWS" >&2
  rustup target add "$WINDOWS" >&2
fi
command -v x86_64-w64-mingw32-gcc >/dev/null ||
  bash scripts/apt-install.sh "Debian's mingw-w64 (the win64 linker)" gcc-mingw-w64-x86-64 binutils-mingw-w64-x86-64

cargo build --release --lib --bin hipwear
# The linker is named here rather than in .cargo/config.toml so that a plain `cargo build` for
# the host never depends on mingw. Rust's windows-gnu target links libgcc and winpthreads
# statically: the DLL imports Windows system DLLs only (tests/acceptance/test_windows.py).
CARGO_TARGET_X86_64_PC_WINDOWS_GNU_LINKER=x86_64-w64-mingw32-gcc \
  cargo build --release --lib --bin hipwear --target "$WINDOWS"
python3 fmu/package.py
