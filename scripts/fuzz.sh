#!/usr/bin/env bash
# Fuzzes the study parser and validator for a bounded time (docs/fuzzing.md).
#
#   scripts/fuzz.sh [SECONDS]      default 60
#
# Configures build-fuzz/ with clang and DRIBBLE_FUZZ=ON (libFuzzer, ASan,
# UBSan on every target), builds tests/fuzz/study_fuzzer, replays the kept
# crash inputs of tests/fuzz/regressions/, then fuzzes for SECONDS over a copy
# of the seed corpus studies/*.json (build-fuzz/corpus/, which keeps what the
# fuzzer adds between runs). A crash is written to build-fuzz/artifacts/ and
# the script exits non-zero. FUZZ_BUILD_DIR and JOBS override the build
# folder and the build's parallelism; FUZZ_ARGS adds libFuzzer flags.
#
# clang and libFuzzer are not part of the default build, so they are checked
# here and not in install_deps.sh.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-60}"
case "$seconds" in
  ''|*[!0-9]*) echo "fuzz: SECONDS must be a whole number, got '$seconds'" >&2; exit 2 ;;
esac

# What is checked is what the build needs: clang++, and a fuzzer linked with
# libFuzzer and the sanitizer runtimes (libclang-rt-14-dev).
missing=()
if ! command -v clang++ > /dev/null; then
  missing=(clang libclang-rt-14-dev)
elif ! echo 'extern "C" int LLVMFuzzerTestOneInput(const char*, unsigned long) { return 0; }' |
    clang++ -x c++ -fsanitize=fuzzer,address,undefined -o /dev/null - 2> /dev/null; then
  missing=(libclang-rt-14-dev)
fi
if [ ${#missing[@]} -ne 0 ]; then
  echo "fuzz: clang++ cannot build a libFuzzer target; install the packages with:" >&2
  echo "  apt-get install -y --no-install-recommends ${missing[*]}" >&2
  exit 1
fi
"$here/scripts/install_deps.sh"  # the project's own build dependencies

build_dir="${FUZZ_BUILD_DIR:-$here/build-fuzz}"
mkdir -p "$build_dir"
# RelWithDebInfo: optimised enough to fuzz fast, with line numbers in reports.
CXX=clang++ cmake -S "$here" -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DDRIBBLE_FUZZ=ON -DDRIBBLE_BUILD_TESTS=OFF -DDRIBBLE_BUILD_BENCH=OFF \
  > "$build_dir.configure.log" 2>&1 || { cat "$build_dir.configure.log"; exit 1; }
cmake --build "$build_dir" --target study_fuzzer -j "${JOBS:-2}"
fuzzer="$build_dir/tests/fuzz/study_fuzzer"

# Every kept crash input must now run cleanly (libFuzzer runs file arguments
# once each and stops at the first crash).
regressions=()
for f in "$here"/tests/fuzz/regressions/*; do
  [ -f "$f" ] && [ "$(basename "$f")" != README.md ] && regressions+=("$f")
done
if [ ${#regressions[@]} -ne 0 ]; then
  echo "fuzz: replaying ${#regressions[@]} regression input(s)"
  "$fuzzer" "${regressions[@]}" 2> "$build_dir/regressions.log" \
    || { cat "$build_dir/regressions.log"; echo "fuzz: a regression input crashes again" >&2; exit 1; }
fi

corpus="$build_dir/corpus"
artifacts="$build_dir/artifacts"
mkdir -p "$corpus" "$artifacts"
cp "$here"/studies/*.json "$corpus"/
echo "fuzz: fuzzing for ${seconds} s over $corpus (crashes go to $artifacts/)"
# -timeout: one input that runs 10 s (the parser takes microseconds) is a
# hang worth keeping. -rss_limit_mb: the 2-core, 24 GiB machine has room.
# shellcheck disable=SC2086  # FUZZ_ARGS is a list of flags
"$fuzzer" "$corpus" \
  -max_total_time="$seconds" \
  -dict="$here/tests/fuzz/study.dict" \
  -artifact_prefix="$artifacts/" \
  -timeout=10 -rss_limit_mb=4096 -print_final_stats=1 \
  ${FUZZ_ARGS:-}
