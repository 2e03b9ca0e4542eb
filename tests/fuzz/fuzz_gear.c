/* fuzz_gear.c - libFuzzer target: the gear-file reader (ingest_gear_read);
 * what reads is written back and must read back the same. */
#include "tests/fuzz/fuzz_common.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "ingest/ingest.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static int same(double a, double b)
{
    return (isnan(a) && isnan(b)) || a == b;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > (1u << 16))
        return 0;
    const char *path = fuzz_input_file(data, size, ".gear");
    if (path == NULL)
        return 0;
    ingest_gear g;
    ingest_gear_init(&g);
    char err[1024];
    if (ingest_gear_read(path, &g, err, sizeof err) == SHIMMY_OK) {
        char out[4200];
        snprintf(out, sizeof out, "%s.out", path);
        if (ingest_gear_write(&g, out, err, sizeof err) == SHIMMY_OK) {
            ingest_gear back;
            ingest_gear_init(&back);
            if (ingest_gear_read(out, &back, err, sizeof err) != SHIMMY_OK) {
                fprintf(stderr, "written gear file does not read back: %s\n", err);
                abort();
            }
            if (back.n_channels != g.n_channels || !same(back.rate_hz, g.rate_hz) ||
                !same(back.loaded_radius_m, g.loaded_radius_m))
                abort();
            for (size_t i = 0; i < g.n_channels; i++)
                if (strcmp(back.channels[i].name, g.channels[i].name) != 0 ||
                    back.channels[i].role != g.channels[i].role ||
                    !same(back.channels[i].scale, g.channels[i].scale))
                    abort();
            ingest_gear_release(&back);
        }
        unlink(out);
    }
    ingest_gear_release(&g);
    return 0;
}
