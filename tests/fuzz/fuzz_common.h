/*
 * fuzz_common.h - helpers shared by the libFuzzer targets of tests/fuzz/.
 *
 * The readers take a path (they stat, mmap or hand the name to matio), so
 * each input is written to one temporary file per process, made once in
 * $TMPDIR (or /tmp) and rewritten for every input.
 */
#ifndef SHIMMY_FUZZ_COMMON_H
#define SHIMMY_FUZZ_COMMON_H

#include <stddef.h>
#include <stdint.h>

/* Writes data to this process's temporary file with the given suffix
 * (".csv", ".mat", ".gear"); returns its path (static), or NULL. */
const char *fuzz_input_file(const uint8_t *data, size_t size, const char *suffix);

#endif
