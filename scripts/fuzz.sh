#!/usr/bin/env bash
# Fuzzes the study parser, the trajectory CSV reader, the result readers of
# export and report, and the command line, for a bounded time in all
# (docs/fuzzing.md).
#
#   scripts/fuzz.sh [SECONDS]      default 60, shared by the targets
#
# Configures build-fuzz/ with clang and DRIBBLE_FUZZ=ON (libFuzzer, ASan,
# UBSan on every target), builds the fuzzers of tests/fuzz/ (FUZZ_TARGETS,
# default "study csv results cli"), replays each one's kept crash inputs
# (tests/fuzz/regressions/ for study, regressions/<target>/ for the others),
# then fuzzes each for its share of SECONDS over a copy of its seeds
# (studies/*.json for study, tests/fuzz/seeds/<target>/ for the others) in
# build-fuzz/corpus/<target>/, which keeps what the fuzzer adds between runs.
# A crash is written to build-fuzz/artifacts/<target>/ and the script exits
# non-zero. FUZZ_BUILD_DIR and JOBS override the build folder and the
# build's parallelism; FUZZ_ARGS adds libFuzzer flags.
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
targets=(${FUZZ_TARGETS:-study csv results cli})
fuzzers=()
for t in "${targets[@]}"; do fuzzers+=("${t}_fuzzer"); done
cmake --build "$build_dir" --target "${fuzzers[@]}" -j "${JOBS:-2}"
share=$(( seconds / ${#targets[@]} ))
[ "$share" -ge 1 ] || share=1

# Inputs of one target: its kept regressions, and its seeds.
regressions_of() {
  if [ "$1" = study ]; then echo "$here/tests/fuzz/regressions"; else echo "$here/tests/fuzz/regressions/$1"; fi
}
seeds_of() {
  if [ "$1" = study ]; then echo "$here/studies"; else echo "$here/tests/fuzz/seeds/$1"; fi
}
dictionary_of() {  # the result files are JSON: the study's keys serve them
  local name="$1"
  [ "$name" = results ] && name=study
  if [ -f "$here/tests/fuzz/$name.dict" ]; then echo "-dict=$here/tests/fuzz/$name.dict"; fi
}

for t in "${targets[@]}"; do
  fuzzer="$build_dir/tests/fuzz/${t}_fuzzer"
  # Every kept crash input must now run cleanly (libFuzzer runs file
  # arguments once each and stops at the first crash).
  # open_* inputs reproduce a known bug that is not fixed yet
  # (tests/fuzz/regressions/README.md): not replayed here.
  regressions=()
  for f in "$(regressions_of "$t")"/*; do
    case "$(basename "$f")" in README.md|open_*) continue ;; esac
    [ -f "$f" ] && regressions+=("$f")
  done
  if [ ${#regressions[@]} -ne 0 ]; then
    echo "fuzz: $t: replaying ${#regressions[@]} regression input(s)"
    "$fuzzer" "${regressions[@]}" 2> "$build_dir/regressions-$t.log" \
      || { cat "$build_dir/regressions-$t.log"; echo "fuzz: a $t regression input crashes again" >&2; exit 1; }
  fi
  corpus="$build_dir/corpus/$t"
  artifacts="$build_dir/artifacts/$t"
  mkdir -p "$corpus" "$artifacts"
  for f in "$(seeds_of "$t")"/*; do
    case "$f" in *.schema.json) continue ;; esac
    [ -f "$f" ] && cp "$f" "$corpus"/
  done
  echo "fuzz: $t: fuzzing for ${share} s over $corpus (crashes go to $artifacts/)"
  # -timeout: one input that runs 10 s is a hang worth keeping (an input
  # takes microseconds to milliseconds; an export of a valid result solves
  # two orbits, well under a second). -rss_limit_mb: the 2-core, 24 GiB
  # machine has room.
  # shellcheck disable=SC2086,SC2046  # FUZZ_ARGS is a list of flags
  "$fuzzer" "$corpus" \
    -max_total_time="$share" \
    $(dictionary_of "$t") \
    -artifact_prefix="$artifacts/" \
    -timeout=10 -rss_limit_mb=4096 -print_final_stats=1 \
    ${FUZZ_ARGS:-}
done
