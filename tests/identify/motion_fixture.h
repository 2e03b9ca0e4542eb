/* motion_fixture.h - synthetic recordings for the axle-motion tests and the
 * comparison of a computed motion with the generator's exact truth. */
#ifndef SHIMMY_TEST_MOTION_FIXTURE_H
#define SHIMMY_TEST_MOTION_FIXTURE_H

#include "identify/identify.h"
#include "testdata/testdata.h"

typedef struct mfx {
    testdata_scenario scn;
    ingest_recording rec;
    ingest_gear gear;
} mfx;

/* Builds scenario `name` (seed), optionally without noise, generates it and
 * applies the gear (SI). Returns 0 on success (err printed otherwise). */
int mfx_make(mfx *f, const char *name, uint64_t seed, int noise);
/* Generates an edited scenario. */
int mfx_generate(mfx *f);
void mfx_release(mfx *f);

/* Agreement of the motion with the truth on [t_a, t_b], over the samples
 * flagged RELIABLE: correlation, amplitude ratio and phase (deg, estimate
 * minus truth) of a least-squares fit est = a truth + b quadrature(truth)
 * (the quadrature is exact: -A cos theta), for y_c and psi; and the error of
 * the phase between them (xi). */
typedef struct mfx_fit {
    size_t n;
    double corr_yc, amp_yc, ph_yc;
    double corr_psi, amp_psi, ph_psi;
    double corr_phi, amp_phi, ph_phi; /* roll (0 when not observable) */
    double xi_err_deg;
} mfx_fit;

void mfx_compare(const mfx *f, const ident_motion *m, double t_a, double t_b, mfx_fit *out);
/* Prints a fit as one line with a label. */
void mfx_print(const char *label, const mfx_fit *r);

#endif

#ifndef SHIMMY_TEST_MOTION_FIXTURE_EXTRA
#define SHIMMY_TEST_MOTION_FIXTURE_EXTRA
/* Sets channel `name` to NaN on [t_a, t_b). Returns the samples changed. */
size_t mfx_nan(mfx *f, const char *name, double t_a, double t_b);
/* Index of the motion sample nearest to t. */
size_t mfx_index(const ident_motion *m, double t);
#endif
