/* td_internal.h - helpers shared by the files of testdata/ (not public). */
#ifndef SHIMMY_TD_INTERNAL_H
#define SHIMMY_TD_INTERNAL_H

#include <stdint.h>

/* Septic smootherstep S(u) = 35u^4 - 84u^5 + 70u^6 - 20u^7 on [0, 1] (0 below,
 * 1 above) with its first and second derivatives in u. */
void td_smoothstep(double u, double *s, double *ds, double *dds);

/* Pseudo-random numbers: xoshiro256** seeded through splitmix64, so a seed
 * gives the same stream on every platform. */
typedef struct td_rng {
    uint64_t s[4];
} td_rng;

void td_rng_seed(td_rng *r, uint64_t seed);
/* Seed from a seed and a text label (stream per channel or per purpose). */
void td_rng_seed_label(td_rng *r, uint64_t seed, const char *label);
double td_rng_uniform(td_rng *r);               /* [0, 1) */
double td_rng_range(td_rng *r, double lo, double hi);
double td_rng_gauss(td_rng *r);                 /* standard normal (Box-Muller) */

#include <stddef.h>

struct testdata_scenario;

/* Samples of sensor k at t_i = t0 + i / rate (i < n), in its unit, with
 * noise, bias and drift when scn->noise and clipping and dropouts when
 * scn->faults. */
void td_sensor_samples(const struct testdata_scenario *scn, size_t k, size_t n,
                       double t0, double rate, double *out);

/* The clip level of scn->clip (unit of the clipped channel): the largest
 * |clean reading| before t_s (evaluated every TD_CLIP_STEP_S) + |bias| +
 * |drift| (t_s - t_start) + TD_CLIP_NOISE_SIGMAS noise_sd. */
#define TD_CLIP_STEP_S 1e-4
#define TD_CLIP_NOISE_SIGMAS 6.0
double td_clip_level(const struct testdata_scenario *scn);
#endif
