#!/bin/sh
# run.sh - runs each libFuzzer target named as an argument (csv, mat, gear,
# model, roundtrip) for FUZZ_SECONDS seconds, one job each, under ASan + UBSan.
#
# Corpus of target T: $BUILD/corpus/T (kept between runs, new inputs are
# added there), seeded with the project's own files of that kind
# (tests/data, testdata/ and the regression inputs tests/data/fuzz/T/).
# A failing input is written to $BUILD/artifacts/T/ and the script exits
# non-zero; add it to tests/data/fuzz/T/ so the normal suite keeps it.
# Environment: BUILD (default build-fuzz), FUZZ_SECONDS (default 60),
# FUZZ_ARGS (extra libFuzzer flags).
set -u
BUILD=${BUILD:-build-fuzz}
SECONDS_EACH=${FUZZ_SECONDS:-60}
LSAN_OPTIONS="suppressions=$(pwd)/tests/lsan.supp:print_suppressions=0"
export LSAN_OPTIONS
failed=""

seed() { # $1 = target, copies its seed files into the corpus folder
    dir="$BUILD/corpus/$1"
    mkdir -p "$dir"
    case "$1" in
    csv) set -- tests/data/csv/*.csv tests/data/csv/*.tsv tests/data/csv/csv-spectrum/csvs/*.csv \
               tests/data/fuzz/csv/* ;;
    mat) set -- tests/data/mat/*.mat testdata/*.mat tests/data/fuzz/mat/* ;;
    gear) set -- testdata/*.gear tests/data/fuzz/gear/* ;;
    model) set -- models/*.ini tests/data/fuzz/model/* ;;
    roundtrip) set -- tests/data/fuzz/roundtrip/* ;;
    esac
    for f in "$@"; do
        [ -f "$f" ] || continue
        # libFuzzer names corpus files by content hash; keep the seeds' names.
        [ -f "$dir/seed-$(basename "$f")" ] || cp "$f" "$dir/seed-$(basename "$f")"
    done
}

for t in "$@"; do
    bin="$BUILD/fuzz/fuzz_$t"
    [ -x "$bin" ] || { echo "fuzz: $bin is not built"; failed="$failed $t"; continue; }
    seed "$t"
    mkdir -p "$BUILD/artifacts/$t"
    echo "== fuzz_$t for ${SECONDS_EACH} s"
    # The MAT target: full (slow) stacks at each allocation, so the
    # suppression of matio's leak in HDF5's conversion code (tests/lsan.supp)
    # can see the frame (HDF5 is built without frame pointers); and malloc
    # returns NULL for a size beyond ASan's limit, as it does in the release
    # build, since matio sizes some allocations from the file's claims and
    # handles NULL (tests/data/fuzz/mat/v73-struct-huge-alloc-in-matio.mat).
    unwind=""
    [ "$t" = mat ] && unwind="fast_unwind_on_malloc=0:allocator_may_return_null=1"
    # MAT seeds are up to 1.3 MB: -max_len bounds what mutation creates, not
    # what the seeds hold (longer seeds are read truncated).
    if ! ASAN_OPTIONS="${ASAN_OPTIONS:-}${ASAN_OPTIONS:+:}$unwind" "$bin" -max_total_time="$SECONDS_EACH" -timeout=20 -rss_limit_mb=2048 \
           -max_len=65536 -print_final_stats=1 \
           -artifact_prefix="$BUILD/artifacts/$t/" ${FUZZ_ARGS:-} "$BUILD/corpus/$t" \
           2>"$BUILD/fuzz_$t.log"; then
        failed="$failed $t"
    fi
    grep -E '^(#[0-9]+ *DONE|stat::|Done )|ERROR|SUMMARY' "$BUILD/fuzz_$t.log" | head -20
done
if [ -n "$failed" ]; then
    echo "fuzz: failures in:$failed (inputs in $BUILD/artifacts/)"
    exit 1
fi
echo "fuzz: no failures"
