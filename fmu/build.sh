#!/usr/bin/env bash
# Builds the release cdylib and CLI, then writes target/fmu/hipwear.fmu.
#   bash fmu/build.sh
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --lib --bin hipwear
python3 fmu/package.py
