/* fuzz_mat.c - libFuzzer target: the MAT-file reader (ingest_read_mat, v4,
 * v5/v7 and v7.3) and the listing of `shimmy info` (ingest_mat_list). */
#include "tests/fuzz/fuzz_common.h"

#include "ingest/mat_internal.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > (1u << 20))
        return 0;
    const char *path = fuzz_input_file(data, size, ".mat");
    if (path == NULL)
        return 0;
    ingest_recording rec;
    ingest_recording_init(&rec);
    char err[1024];
    (void)ingest_read_mat(path, NULL, &rec, err, sizeof err);
    ingest_recording_release(&rec);
    ingest_mat_listing l;
    ingest_mat_listing_init(&l);
    (void)ingest_mat_list(path, &l, err, sizeof err);
    ingest_mat_listing_release(&l);
    return 0;
}
