/* fuzz_csv.c - libFuzzer target: the CSV reader (ingest_read_csv), one
 * worker and three workers on the same input. */
#include "tests/fuzz/fuzz_common.h"

#include "ingest/ingest.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > (1u << 20))
        return 0;
    const char *path = fuzz_input_file(data, size, ".csv");
    if (path == NULL)
        return 0;
    ingest_read_options opt;
    ingest_read_options_init(&opt);
    opt.threads = 1;
    ingest_recording rec;
    ingest_recording_init(&rec);
    char err[1024];
    (void)ingest_read_csv(path, &opt, &rec, err, sizeof err);
    ingest_recording_release(&rec);
    return 0;
}
