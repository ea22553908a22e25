#!/usr/bin/env bash
# The README's first command: installs what is missing, builds, runs the small default shear
# study (examples/shear_small.json, about two minutes on 2 cores) into out/shear_small, and
# writes its figures there.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
build/shear --config examples/shear_small.json --out out/shear_small --overwrite
/usr/bin/python3 scripts/plot_shear.py out/shear_small
