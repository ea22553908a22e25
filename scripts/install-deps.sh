#!/usr/bin/env bash
# Installs the Debian packages the project builds with, only those that are missing; quiet
# when everything is there. Idempotent. Extra package names as arguments (CI's checks:
# scripts/ci-checks.sh). Needs root (or sudo) only when something is missing.
set -euo pipefail
packages=(build-essential cmake libeigen3-dev libfmt-dev libspdlog-dev nlohmann-json3-dev
          libboost-program-options-dev doctest-dev zlib1g-dev python3-matplotlib pybind11-dev python3-pytest "$@")
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "installing: ${missing[*]}"
sudo=""
[ "$(id -u)" -ne 0 ] && sudo="sudo"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" > /dev/null
