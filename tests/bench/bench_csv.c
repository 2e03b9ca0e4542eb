/* bench_csv.c - times ingest_read_csv on one file.
 *
 *   bench_csv FILE.csv [THREADS] [-v]
 *
 * Prints one line: seconds, MB/s, rows, channels, peak RSS (MB, getrusage)
 * and the ratio of peak RSS to the decoded doubles (rows x (channels + 1
 * time column) x 8 bytes). -v also lists the channels and the notes. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <time.h>

#include "ingest/ingest.h"

int main(int argc, char **argv);

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void print_details(const ingest_recording *rec)
{
    printf("format: %s\n", rec->format_detail);
    for (size_t i = 0; i < rec->n_timebases; i++)
        printf("time base %zu: n=%zu rate=%.9g Hz t0=%.17g source=%s\n", i,
               rec->timebases[i].n, rec->timebases[i].rate_hz, rec->timebases[i].t0_s,
               rec->timebases[i].source);
    for (size_t c = 0; c < rec->n_channels; c++) {
        const ingest_channel *ch = &rec->channels[c];
        printf("channel %zu: '%s' [%s] first=%.17g nan=%zu\n", c, ch->name, ch->unit_file,
               ch->samples[0], ch->nan_count);
    }
    for (size_t i = 0; i < rec->n_notes; i++)
        printf("note: %s\n", rec->notes[i]);
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: bench_csv FILE.csv [THREADS] [-v]\n");
        return 2;
    }
    ingest_read_options opt;
    ingest_read_options_init(&opt);
    int verbose = 0;
    for (int i = 2; i < argc; i++) {
        if (strcmp(argv[i], "-v") == 0)
            verbose = 1;
        else
            opt.threads = (int)strtol(argv[i], NULL, 10);
    }
    struct stat sb;
    if (stat(argv[1], &sb) != 0) {
        perror(argv[1]);
        return 1;
    }
    ingest_recording rec;
    ingest_recording_init(&rec);
    char err[SHIMMY_ERRLEN];
    double t0 = now_s();
    shimmy_status st = ingest_read_csv(argv[1], &opt, &rec, err, sizeof err);
    double secs = now_s() - t0;
    if (st != SHIMMY_OK) {
        fprintf(stderr, "bench_csv: %s\n", err);
        return 1;
    }
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    double rss_mb = (double)ru.ru_maxrss / 1024.0; /* ru_maxrss is in KiB on Linux */
    size_t rows = rec.n_timebases > 0 ? rec.timebases[0].n : 0;
    double decoded_mb = (double)rows * (double)(rec.n_channels + 1) * 8.0 / 1048576.0;
    printf("csv: %.3f s, %.0f MB/s, %zu rows, %zu channels, peak RSS %.1f MB, "
           "RSS/decoded %.2f\n",
           secs, (double)sb.st_size / 1e6 / secs, rows, rec.n_channels, rss_mb,
           decoded_mb > 0 ? rss_mb / decoded_mb : 0.0);
    if (verbose)
        print_details(&rec);
    ingest_recording_release(&rec);
    return 0;
}
