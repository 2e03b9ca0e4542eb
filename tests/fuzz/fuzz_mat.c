/* fuzz_mat.c - libFuzzer target: the MAT-file reader (ingest_read_mat, v4,
 * v5/v7 and v7.3), the listing of `shimmy info` (ingest_mat_list), and the
 * range reading (ingest_load_range, which reads by rows, and
 * ingest_probe_span) against the whole load cropped: a different status,
 * message (but for out of memory), time base or sample aborts. */
#include "tests/fuzz/fuzz_common.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ingest/mat_internal.h"
#include "ingest/survey.h"

/* The range [a, b] of the span given by two bytes of the input (fractions
 * of it, in 1/256), through ingest_load_range and ingest_load + crop. */
static void check_range(const char *path, const uint8_t *data, size_t size)
{
    char e1[1024] = "", e2[1024] = "";
    ingest_span sp;
    shimmy_status ps = ingest_probe_span(path, NULL, &sp, e1, sizeof e1);
    if (ps != SHIMMY_OK || !isfinite(sp.t_first_s) || !isfinite(sp.t_last_s))
        return;
    double d = sp.t_last_s - sp.t_first_s;
    double from = sp.t_first_s + d * (size > 1 ? data[size - 2] : 0) / 256.0;
    double to = sp.t_first_s + d * (size > 0 ? data[size - 1] : 255) / 200.0;
    ingest_gear g1, g2;
    ingest_recording r1, r2;
    ingest_gear_init(&g1);
    ingest_gear_init(&g2);
    ingest_recording_init(&r1);
    ingest_recording_init(&r2);
    shimmy_status s1 = ingest_load(path, NULL, &g1, &r1, e1, sizeof e1);
    if (s1 == SHIMMY_OK)
        s1 = ingest_recording_crop(&r1, from, to, e1, sizeof e1);
    shimmy_status s2 = ingest_load_range(path, NULL, from, to, &g2, &r2, e2, sizeof e2);
    /* out of memory (a claimed size beyond the allocator's limit) may be met
     * at another allocation by rows than whole: the status must agree */
    int same = s1 == s2 && (s1 == SHIMMY_ERR_NOMEM ? 1
                            : s1 != SHIMMY_OK      ? strcmp(e1, e2) == 0
                                            : r1.n_timebases == r2.n_timebases &&
                                                  r1.n_channels == r2.n_channels &&
                                                  r1.n_notes == r2.n_notes);
    for (size_t b = 0; same && s1 == SHIMMY_OK && b < r1.n_timebases; b++)
        same = r1.timebases[b].n == r2.timebases[b].n &&
               memcmp(&r1.timebases[b].t0_s, &r2.timebases[b].t0_s, sizeof(double)) == 0 &&
               memcmp(&r1.timebases[b].rate_hz, &r2.timebases[b].rate_hz,
                      sizeof(double)) == 0;
    for (size_t c = 0; same && s1 == SHIMMY_OK && c < r1.n_channels; c++)
        same = r1.channels[c].timebase == r2.channels[c].timebase &&
               strcmp(r1.channels[c].name, r2.channels[c].name) == 0 &&
               memcmp(r1.channels[c].samples, r2.channels[c].samples,
                      ingest_channel_length(&r1, &r1.channels[c]) * sizeof(double)) == 0;
    if (!same) {
        fprintf(stderr, "range %.17g to %.17g: load + crop %d '%s', load_range %d '%s'\n",
                from, to, (int)s1, e1, (int)s2, e2);
        abort();
    }
    ingest_recording_release(&r1);
    ingest_recording_release(&r2);
    ingest_gear_release(&g1);
    ingest_gear_release(&g2);
}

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
    check_range(path, data, size);
    return 0;
}
