#!/usr/bin/env bash
# The README's first command: installs what is missing, builds, and runs the default job
# (examples/two_bubbles.json) into out/two_bubbles, then plots it.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
build/dysmal-run --config examples/two_bubbles.json --out out/two_bubbles --overwrite
/usr/bin/python3 scripts/plot_run.py out/two_bubbles
