#!/usr/bin/env bash
# Installs Debian packages without recommends, quietly, as root or through sudo; the first
# argument says what for (printed), the rest are the packages.
#   bash scripts/apt-install.sh "mingw-w64 (the win64 linker)" gcc-mingw-w64-x86-64 ...
set -euo pipefail
what="$1"
shift
echo "== installing $what" >&2
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "$@" >/dev/null
