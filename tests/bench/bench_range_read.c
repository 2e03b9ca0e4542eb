/* bench_range_read.c - loads a recording as the analysing commands do,
 * whole (ingest_load) or a time range of it (ingest_load_range), or probes
 * its span (ingest_probe_span), and prints what it holds; for
 * tests/bench/bench_range_read.sh, which measures the peak memory and time
 * of each with /usr/bin/time -v:
 *
 *   bench_range_read REC GEAR|- whole|probe|range|crop [FROM_S:TO_S]
 *   bench_range_read REC GEAR|- segments SEG_S
 *   bench_range_read REC - v73 OUT.mat    (writes REC as MAT v7.3)
 *
 * segments: what a segmented analysis reads, in one process: the probe,
 * then every SEG_S-long range of the span in turn (each released before
 * the next).
 * range: ingest_load_range; crop: ingest_load then ingest_recording_crop
 * (what the range reading must equal). Prints the samples and channels
 * loaded and a checksum of the samples (their sum in order), so that a
 * range can be compared with the same range cut from the whole record. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ingest/survey.h"

int main(int argc, char **argv);

int main(int argc, char **argv)
{
    const char *mode = argc >= 4 ? argv[3] : "";
    if (argc == 5 && strcmp(mode, "v73") == 0) {
        char e[SHIMMY_ERRLEN];
        ingest_recording r;
        ingest_recording_init(&r);
        shimmy_status s = ingest_read(argv[1], NULL, &r, e, sizeof e);
        if (s == SHIMMY_OK)
            s = ingest_write_mat(&r, argv[4], INGEST_FORMAT_MAT_V73, e, sizeof e);
        ingest_recording_release(&r);
        if (s != SHIMMY_OK)
            fprintf(stderr, "bench_range_read: %s\n", e);
        return s == SHIMMY_OK ? 0 : 1;
    }
    if (argc == 5 && strcmp(mode, "segments") == 0) {
        const char *gp = strcmp(argv[2], "-") == 0 ? NULL : argv[2];
        char e[SHIMMY_ERRLEN];
        double seg = strtod(argv[4], NULL);
        ingest_span sp;
        if (!(seg > 0) || ingest_probe_span(argv[1], gp, &sp, e, sizeof e) != SHIMMY_OK) {
            fprintf(stderr, "bench_range_read: %s\n", seg > 0 ? e : "SEG_S must be > 0");
            return 1;
        }
        size_t n = 0, samples = 0;
        for (double a = sp.t_first_s; a < sp.t_last_s; a += seg, n++) {
            ingest_gear g;
            ingest_recording r;
            ingest_gear_init(&g);
            ingest_recording_init(&r);
            double b = a + seg < sp.t_last_s ? a + seg : sp.t_last_s;
            shimmy_status s = ingest_load_range(argv[1], gp, a, b, &g, &r, e, sizeof e);
            for (size_t c = 0; s == SHIMMY_OK && c < r.n_channels; c++)
                samples += ingest_channel_length(&r, &r.channels[c]);
            ingest_recording_release(&r);
            ingest_gear_release(&g);
            if (s != SHIMMY_OK) {
                fprintf(stderr, "bench_range_read: %.9g to %.9g s: %s\n", a, b, e);
                return 1;
            }
        }
        printf("segments: %zu of %g s, %zu samples\n", n, seg, samples);
        return 0;
    }
    int ranged = strcmp(mode, "range") == 0 || strcmp(mode, "crop") == 0;
    if (argc != 4 + ranged ||
        (!ranged && strcmp(mode, "whole") != 0 && strcmp(mode, "probe") != 0)) {
        fprintf(stderr, "usage: bench_range_read REC GEAR|- whole|probe|range|crop "
                        "[FROM_S:TO_S]\n");
        return 2;
    }
    const char *gear_path = strcmp(argv[2], "-") == 0 ? NULL : argv[2];
    char err[SHIMMY_ERRLEN];
    if (strcmp(mode, "probe") == 0) {
        ingest_span sp;
        if (ingest_probe_span(argv[1], gear_path, &sp, err, sizeof err) != SHIMMY_OK) {
            fprintf(stderr, "bench_range_read: %s\n", err);
            return 1;
        }
        printf("span: %zu samples, %.9g Hz, %.9g to %.9g s\n", sp.n_samples, sp.rate_hz,
               sp.t_first_s, sp.t_last_s);
        return 0;
    }
    double from = NAN, to = NAN;
    if (ranged) {
        char *end = NULL;
        from = strtod(argv[4], &end);
        const char *p = end + 1;
        if (end == argv[4] || *end != ':' || (to = strtod(p, &end), end == p) ||
            *end != '\0') {
            fprintf(stderr, "bench_range_read: range '%s': need FROM_S:TO_S\n", argv[4]);
            return 2;
        }
    }
    ingest_gear gear;
    ingest_recording rec;
    ingest_gear_init(&gear);
    ingest_recording_init(&rec);
    shimmy_status st;
    if (strcmp(mode, "range") == 0) {
        st = ingest_load_range(argv[1], gear_path, from, to, &gear, &rec, err, sizeof err);
    } else {
        st = ingest_load(argv[1], gear_path, &gear, &rec, err, sizeof err);
        if (st == SHIMMY_OK && ranged)
            st = ingest_recording_crop(&rec, from, to, err, sizeof err);
    }
    if (st != SHIMMY_OK) {
        fprintf(stderr, "bench_range_read: %s\n", err);
        ingest_gear_release(&gear);
        return 1;
    }
    size_t samples = 0;
    double sum = 0.0;
    for (size_t c = 0; c < rec.n_channels; c++) {
        const ingest_channel *ch = &rec.channels[c];
        size_t n = ingest_channel_length(&rec, ch);
        samples += n;
        for (size_t i = 0; i < n; i++)
            if (!isnan(ch->samples[i]))
                sum += ch->samples[i];
    }
    const ingest_timebase *tb = rec.n_timebases ? &rec.timebases[0] : NULL;
    printf("loaded: %zu channels, %zu samples, base 1 %zu samples from %.9g s, sum %.17g\n",
           rec.n_channels, samples, tb ? tb->n : 0, tb ? tb->t0_s : NAN, sum);
    ingest_recording_release(&rec);
    ingest_gear_release(&gear);
    return 0;
}
