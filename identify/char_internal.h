/* char_internal.h - shared between the files of the characteristics stage
 * (char_*.c); not part of the public interface. */
#ifndef SHIMMY_CHAR_INTERNAL_H
#define SHIMMY_CHAR_INTERNAL_H

#include "common/numeric.h"
#include "identify/identify.h"

/* Appends a formatted sentence to a reasons list (dropped when full). */
void char_reason_add(char (*reasons)[IDENT_CHAR_REASON_LEN], size_t *n, const char *fmt,
                     ...) SHIMMY_PRINTF(3, 4);

/* Events from the windows (step 4): fills r->events, the windows' event
 * index, and each event's statistics and growth (not the verdict). */
shimmy_status char_find_events(ident_char_result *r, const ident_char_params *p,
                               char *err, size_t errlen);

/* The gate's bound and the window counts of r->windows: gate_rms_psi_rad,
 * and added to the counters (zero in a fresh result) n_usable,
 * unusable_reasons, n_present, n_gated and max_amp_psi_gated_rad (NAN in a
 * fresh result). Used by ident_char_analyse and the segmented merge. */
void char_tally_windows(ident_char_result *r, const ident_char_params *p);

/* The decay of event e-1 rather than a new occurrence (event e > 0 of
 * r->events): it starts within one window length after e-1 ends, at the
 * same frequency within 10 %, and does not grow (growth at most
 * p->growth_threshold_per_s): sets decay_of and adds the reason. Used by
 * ident_char_analyse and the segmented analysis' merge alike. */
void char_mark_decay(ident_char_result *r, const ident_char_params *p, size_t e);

/* Forced check, energy and verdict of every event and of the recording
 * (steps 5-7). have_wheels: wheel data were given. */
shimmy_status char_judge(ident_char_result *r, const ident_char_params *p, int have_wheels,
                         char *err, size_t errlen);

/* tyre load: the tyre parameters at half contact length a (m, > 0): p->tyre
 * with a, and sigma and t_p scaled with a where p->*_follows_a; exactly
 * p->tyre when a == p->tyre.a. */
void char_tyre_at(const ident_char_params *p, double a, model_tyre_params *out);

/* Median of n values (sorts them in place); NAN for n = 0. */
double char_median(double *x, size_t n);

#endif
