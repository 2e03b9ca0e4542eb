/* gen_csv.c - writes the CSV benchmark file: a time column and 8 channels,
 * every value printed with %.9g (as many data loggers do), deterministic.
 *
 *   gen_csv OUT.csv [ROWS]      ROWS defaults to 2000000 (about 200 MB)
 *
 * Values: sinusoids of a few Hz plus uniform noise from a fixed-seed
 * xorshift generator, so that the digits look like a real recording. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

int main(int argc, char **argv);

static uint64_t rng_state = 0x9E3779B97F4A7C15u;

static double noise(void)
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 7;
    rng_state ^= rng_state << 17;
    return (double)(rng_state >> 11) / 9007199254740992.0 - 0.5;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: gen_csv OUT.csv [ROWS]\n");
        return 2;
    }
    unsigned long rows = argc > 2 ? strtoul(argv[2], NULL, 10) : 2000000ul;
    FILE *fp = fopen(argv[1], "w");
    if (fp == NULL) {
        perror(argv[1]);
        return 1;
    }
    static const char *const names[8] = {"ACC_JD_X [g]", "ACC_JD_Y [g]", "ACC_IB_X [g]",
                                         "ACC_OB_X [g]", "OMEGA_IB [rad/s]",
                                         "OMEGA_OB [rad/s]", "STRUT [mm]", "GS [kt]"};
    fputs("time [s]", fp);
    for (int c = 0; c < 8; c++)
        fprintf(fp, ",%s", names[c]);
    fputc('\n', fp);
    const double rate = 2048.0, pi = 3.14159265358979323846;
    for (unsigned long i = 0; i < rows; i++) {
        double t = (double)i / rate;
        fprintf(fp, "%.9g", t);
        for (int c = 0; c < 8; c++) {
            double amp = c < 4 ? 0.5 * (c + 1) : 10.0 * (c - 3);
            double v = amp * sin(2.0 * pi * (12.5 + c) * t) + 0.05 * amp * noise();
            fprintf(fp, ",%.9g", v);
        }
        fputc('\n', fp);
    }
    if (fclose(fp) != 0) {
        perror(argv[1]);
        return 1;
    }
    return 0;
}
