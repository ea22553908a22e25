#!/usr/bin/env bash
# CI's checks beyond the test command (issue 12), each a separate build so that the plain one
# stays the README's:
#   1. the whole ctest suite built with AddressSanitizer and UndefinedBehaviorSanitizer (gcc);
#   2. three libFuzzer targets (clang: the pipeline loader with --set, the state reader, the
#      checkpoint reader), each seeded with the bad-input corpus and the examples and run for
#      FUZZ_SECONDS (default 60); a crash leaves its input in build-fuzz/crashes/ and fails;
#   3. clang-format on the lines changed since .ci/format-base (the repository's .clang-format);
#   4. the outputs read back by VTK's reader and pandas (tests/readback.py in build/, after
#      installing python3-vtk9 and python3-pandas, which only this check needs);
#   5. the study workflow through a single-node SLURM (tests/slurm_study.sh in build/, after
#      installing slurm-wlm, munge and snakemake; the daemons need root, so sudo where needed).
# Usage: scripts/ci-checks.sh [sanitize] [fuzz] [format] [readback] [slurm]   (no argument: all)
# Longer fuzzing on demand: FUZZ_SECONDS=3600 scripts/ci-checks.sh fuzz
set -euo pipefail
cd "$(dirname "$0")/.."
steps=("$@")
[ ${#steps[@]} -eq 0 ] && steps=(format readback slurm sanitize fuzz)
scripts/install-deps.sh clang-14 libclang-rt-14-dev clang-format-14
jobs="$(nproc)"

for step in "${steps[@]}"; do
  case "$step" in
  sanitize)
    echo "== ASan + UBSan build and the whole suite"
    cmake -S . -B build-san -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDYSMAL_SANITIZE=ON > /dev/null
    cmake --build build-san -j "$jobs" --target dysmal_tests dysmal-run shear harmonic_anchor
    # The test suite dlopens a plugin and forks the apps: both inherit these settings.
    # The memory test is left out here: ASan's quarantine holds freed memory on purpose, so the
    # resident size grows by design (tests/memory_growth.py measures the plain build).
    ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
      ctest --test-dir build-san -j "$jobs" --output-on-failure -E "^memory:"
    ;;
  fuzz)
    echo "== libFuzzer targets, ${FUZZ_SECONDS:-60} s each"
    CXX=clang++-14 cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDYSMAL_FUZZ=ON \
      -DDYSMAL_BUILD_TESTS=OFF > /dev/null
    cmake --build build-fuzz -j "$jobs" --target fuzz_pipeline fuzz_state fuzz_checkpoint
    seeds=build-fuzz/seeds
    rm -rf "$seeds" && mkdir -p "$seeds"/pipeline "$seeds"/state "$seeds"/checkpoint build-fuzz/crashes
    n=0
    for f in tests/bad_inputs/cases/*/p.json examples/*.json examples/*/*.json; do
      n=$((n + 1)); cp "$f" "$seeds/pipeline/$n.json"
    done
    for f in tests/bad_inputs/cases/*/s.json; do
      n=$((n + 1)); cp "$f" "$seeds/state/$n.json"
      { printf 'P{"state": '; cat "$f"; printf ', "observables": [{}, {}, {}, {}, {}, {}]}'; } > "$seeds/checkpoint/$n.txt"
    done
    for f in tests/bad_inputs/cases/*/run/checkpoint.dat; do
      n=$((n + 1)); cp "$f" "$seeds/checkpoint/$n.dat"
    done
    for target in pipeline state checkpoint; do
      mkdir -p "build-fuzz/corpus/$target"
      # -rss_limit_mb: the fuzz targets cap scenes at 2e5 nodes; more memory than this is a bug.
      "build-fuzz/fuzz/fuzz_$target" -max_total_time="${FUZZ_SECONDS:-60}" -rss_limit_mb=2048 \
        -max_len=65536 -timeout=20 -artifact_prefix=build-fuzz/crashes/"$target"- -print_final_stats=1 \
        "build-fuzz/corpus/$target" "$seeds/$target" 2>&1 | tail -n 12
    done
    if [ -n "$(ls -A build-fuzz/crashes)" ]; then
      echo "fuzzing found inputs that crash: build-fuzz/crashes/ (add each to tests/bad_inputs)" >&2
      exit 1
    fi
    ;;
  format)
    base="$(cat .ci/format-base)"
    echo "== clang-format on the lines changed since $base"
    if ! git rev-parse --verify -q "$base^{commit}" > /dev/null; then
      echo "format base $base is not in this clone's history: skipped" >&2
      continue
    fi
    out="$(git clang-format-14 --binary clang-format-14 --diff "$base" -- '*.cc' '*.h' || true)"
    if [ -n "$out" ] && ! grep -q "^no modified files to format\|^clang-format did not modify any files" <<< "$out"; then
      echo "$out"
      echo "changed lines are not formatted: run git clang-format-14 $base" >&2
      exit 1
    fi
    ;;
  readback)
    echo "== outputs read back by VTK and pandas"
    scripts/install-deps.sh python3-vtk9 python3-pandas
    [ -d build ] || scripts/build.sh
    # One run; ctest counts a skip as a pass, but here the readers are installed: a skip fails.
    if ! out="$(ctest --test-dir build -R readback --output-on-failure 2>&1)"; then
      echo "$out"
      exit 1
    fi
    echo "$out"
    if grep -qi "skipped" <<< "$out"; then
      echo "the readback test was skipped although python3-vtk9 and python3-pandas are installed" >&2
      exit 1
    fi
    ;;
  slurm)
    echo "== the study workflow through a single-node SLURM"
    scripts/install-deps.sh slurm-wlm munge snakemake
    [ -d build ] || scripts/build.sh
    sudo=""
    [ "$(id -u)" -ne 0 ] && sudo="sudo"
    # Run directly (not through ctest), so that a skip shows as one: here it must not skip.
    set +e
    $sudo tests/slurm_study.sh build
    rc=$?
    set -e
    if [ $rc -eq 77 ]; then
      echo "the SLURM test was skipped although slurm-wlm, munge and snakemake are installed" >&2
      exit 1
    fi
    [ $rc -eq 0 ] || exit $rc
    echo "== a study that goes on from other runs' states (start_state), through snakemake"
    /usr/bin/python3 tests/start_state_study.py build/shear "$(mktemp -d)/start_state"
    ;;
  *)
    echo "unknown step $step (sanitize, fuzz, format, readback, slurm)" >&2
    exit 2
    ;;
  esac
done
echo "checks passed: ${steps[*]}"
