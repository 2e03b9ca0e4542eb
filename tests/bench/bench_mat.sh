#!/bin/sh
# bench_mat.sh - MAT reader speed: the data of the CSV benchmark (2 million
# rows: a time vector and 8 channels of doubles, 144 MB) in an uncompressed
# v5 file, read at least 250 MB/s (decoded bytes / wall time).
# The file is generated once under $BUILD/bench/ with the MAT writer.
set -u
BUILD=${BUILD:-build}
bin=$BUILD/bench/bench_mat
file=$BUILD/bench/bench_mat_2M.mat
if [ ! -x "$bin" ]; then
    echo "bench_mat: $bin is missing (make bench builds it)"
    exit 1
fi
if [ ! -f "$file" ]; then
    echo "mat: generating $file"
    "$bin" write "$file" 2000000 || exit 1
fi
"$bin" read "$file" 250
