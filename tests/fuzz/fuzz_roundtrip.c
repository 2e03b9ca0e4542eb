/*
 * fuzz_roundtrip.c - libFuzzer target: a recording built from the input is
 * written as CSV, MAT v5 and MAT v7.3 and read back; what a writer accepts
 * must read back to the same channel names and the same samples (bit for
 * bit; NaN stays NaN) on the same times (within 1e-12 relative).
 *
 * Input layout: byte 0 = number of channels (1..4), byte 1 = samples
 * (2..65), byte 2..3 = rate code, then per channel a name of 1..12 bytes
 * mapped onto [A-Za-z0-9_. -] and 8-byte doubles (the rest of the input,
 * reused cyclically; infinities become NaN, which the writers store as
 * missing samples).
 */
#include "tests/fuzz/fuzz_common.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "ingest/ingest.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static const char alphabet[] =
    "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_ .-";

static int same_bits(double a, double b)
{
    return (isnan(a) && isnan(b)) || memcmp(&a, &b, sizeof a) == 0;
}

static void check_back(const ingest_recording *rec, const char *path, const char *what)
{
    ingest_recording back;
    ingest_recording_init(&back);
    char err[1024];
    if (ingest_read(path, NULL, &back, err, sizeof err) != SHIMMY_OK) {
        fprintf(stderr, "%s: written file does not read back: %s\n", what, err);
        abort();
    }
    for (size_t c = 0; c < rec->n_channels; c++) {
        const ingest_channel *a = &rec->channels[c];
        const ingest_channel *b = ingest_find_channel(&back, a->name);
        if (b == NULL) {
            fprintf(stderr, "%s: channel '%s' lost\n", what, a->name);
            abort();
        }
        size_t n = ingest_channel_length(rec, a);
        if (ingest_channel_length(&back, b) != n) {
            fprintf(stderr, "%s: channel '%s' length changed\n", what, a->name);
            abort();
        }
        for (size_t i = 0; i < n; i++) {
            double ta = ingest_channel_time(rec, a, i), tb = ingest_channel_time(&back, b, i);
            if (!same_bits(a->samples[i], b->samples[i]) ||
                fabs(ta - tb) > 1e-12 * fmax(1.0, fabs(ta))) {
                fprintf(stderr, "%s: channel '%s' sample %zu: %.17g at %.17g read back as "
                        "%.17g at %.17g\n", what, a->name, i, a->samples[i], ta,
                        b->samples[i], tb);
                abort();
            }
        }
    }
    ingest_recording_release(&back);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 12 || size > 4096)
        return 0;
    size_t nch = 1 + data[0] % 4, n = 2 + data[1] % 64;
    double rate = 1.0 + (double)((data[2] << 8) | data[3]);
    size_t pos = 4;
    ingest_recording rec;
    ingest_recording_init(&rec);
    char err[1024];
    size_t tb;
    if (ingest_recording_add_timebase(&rec, n, rate, 0.0, NULL, "time", &tb, err,
                                      sizeof err) != SHIMMY_OK)
        goto out;
    for (size_t c = 0; c < nch; c++) {
        char name[16];
        size_t len = 1 + (pos < size ? data[pos++] % 12 : 0);
        for (size_t k = 0; k < len; k++)
            name[k] = alphabet[(pos < size ? data[pos++] : k) % (sizeof alphabet - 1)];
        name[len] = '\0';
        if (ingest_find_channel(&rec, name) != NULL)
            continue;
        double *x = malloc(n * sizeof *x);
        if (x == NULL)
            goto out;
        for (size_t i = 0; i < n; i++) {
            unsigned char b[8];
            for (size_t k = 0; k < 8; k++)
                b[k] = data[(pos + 8 * i + k) % size];
            memcpy(&x[i], b, 8);
            if (isinf(x[i]))
                x[i] = NAN;
        }
        pos += 3;
        if (ingest_recording_add_channel(&rec, name, c % 2 ? "m/s^2" : "", x, tb, err,
                                         sizeof err) != SHIMMY_OK)
            goto out;
    }
    char path[4200];
    const char *base = fuzz_input_file(data, 0, ".rt");
    if (base == NULL)
        goto out;
    snprintf(path, sizeof path, "%s.csv", base);
    if (ingest_write_csv(&rec, path, err, sizeof err) == SHIMMY_OK)
        check_back(&rec, path, "CSV");
    unlink(path);
    snprintf(path, sizeof path, "%s.mat", base);
    if (ingest_write_mat(&rec, path, INGEST_FORMAT_MAT_V5, err, sizeof err) == SHIMMY_OK)
        check_back(&rec, path, "MAT v5");
    if (ingest_write_mat(&rec, path, INGEST_FORMAT_MAT_V73, err, sizeof err) == SHIMMY_OK)
        check_back(&rec, path, "MAT v7.3");
    unlink(path);
out:
    ingest_recording_release(&rec);
    return 0;
}
