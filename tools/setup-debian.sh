#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Installs the Debian 12 packages Vorton needs, only those that are missing (idempotent). Run as root.
# ffmpeg (vorton-demo --video, the gallery's contact sheets) and python3-matplotlib (tools/plot_stats.py)
# are run as separate programs; the tests that use them run in CI because they are installed here.
set -euo pipefail
packages=(build-essential cmake pkg-config libtbb-dev libeigen3-dev libgtest-dev nlohmann-json3-dev
          libosmesa6-dev libpng-dev ffmpeg python3-matplotlib)
if [ "${VORTON_SETUP_EXTRA:-}" != "" ]; then
    # shellcheck disable=SC2206
    packages+=(${VORTON_SETUP_EXTRA})
fi
missing=()
for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
    echo "setup: installing ${missing[*]}"
    SUDO=""
    [ "$(id -u)" -ne 0 ] && SUDO="sudo"
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
    echo "setup: all packages present"
fi
