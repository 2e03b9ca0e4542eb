/*
 * motion_internal.h - shared between the files of the axle-motion pipeline
 * (identify/motion*.c, identify/kinematics.c) only.
 */
#ifndef SHIMMY_MOTION_INTERNAL_H
#define SHIMMY_MOTION_INTERNAL_H

#include <stddef.h>
#include <stdint.h>

#include "identify/identify.h"

/* The three components the motion reports, and their unknowns. */
enum { MO_LAT = 0, MO_YAW = 1, MO_ROLL = 2, MO_NCOMP = 3 };
extern const int mo_comp_unknown[MO_NCOMP]; /* IDENT_Y, IDENT_YAW, IDENT_ROLL */

/* Appends a note to m (printf-style); out of memory drops it silently. */
void mo_note(ident_motion *m, const char *fmt, ...) SHIMMY_PRINTF(2, 3);

/* The layout channels on one uniform time base (motion_input.c). */
typedef struct mo_input {
    size_t n;             /* samples */
    double fs, t0;        /* common rate (Hz), time of sample 0 (s) */
    size_t ns;            /* sensors (= layout->n_sensors) */
    double *x;            /* ns x n, sensor-major, SI */
    unsigned char *bad;   /* ns x n: 1 where the reading is not valid */
} mo_input;

void mo_input_init(mo_input *in);
void mo_input_release(mo_input *in);

/* Gathers the layout's channels: flags (clipping, plateaus, NaN), common
 * rate by polyphase resampling, alignment (identify/motion.h, steps 2-3). Fills
 * m->settings.resampling and notes. */
shimmy_status mo_input_build(const ingest_recording *rec, const ingest_gear *gear,
                             const ident_layout *layout, const ident_motion_params *p,
                             mo_input *in, ident_motion *m, char *err, size_t errlen);

/* Linear interpolation of channel ch onto t0 + i / fs, i < n (NaN outside
 * its finite samples; NaN runs bridged). */
void mo_interp_channel(const ingest_recording *rec, const ingest_channel *ch, double t0,
                       double fs, size_t n, double *out);

/* Statistics of the per-sample solve. */
typedef struct mo_kin_stats {
    size_t n_patterns;
    double condition_worst; /* over the patterns with lateral and yaw */
} mo_kin_stats;

/*
 * Per-sample least squares over the available sensors (identify/motion.h, step 4):
 * comp[c] (n values each; NULL to skip) receives component c, NaN where it is
 * not estimable. max_condition: rank threshold.
 */
shimmy_status mo_kin_solve(const ident_layout *layout, const mo_input *in,
                           double max_condition, double *comp[MO_NCOMP],
                           mo_kin_stats *st, char *err, size_t errlen);

#endif
