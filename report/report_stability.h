/*
 * report_stability.h - figures of the gear models' stability analysis
 * (`shimmy stability`), drawn with the figure API of report.h:
 *  - damping and frequency against speed (thesis figure 3.2),
 *  - the modes at road level on the polar plane with the W = 0 circles of the
 *    straight-tangent (or the model's) tyre at their wavelengths (figure 3.3),
 *  - the Nyquist plot of the open loop (figures 2.29, 3.5; square root of the
 *    amplitude radially, as the thesis draws it),
 *  - a stability map over two parameters (figures 2.10, 3.6).
 * Files are written atomically (.svg, .png or .pdf by the extension).
 */
#ifndef SHIMMY_REPORT_STABILITY_H
#define SHIMMY_REPORT_STABILITY_H

#include <complex.h>
#include <stddef.h>

#include "common/common.h"
#include "model/gear.h"

/* speed_scale: the unit of the speed axis in m/s (R_ref for V*), speed_label:
 * its axis label, e.g. "V* (R_ref/s)" or "speed (m/s)". */
shimmy_status report_stability_speed(const model_gear_sweep *s, double speed_scale,
                                     const char *speed_label, const char *title,
                                     const char *path, char *err, size_t errlen);

/* Modes of the sweep (one speed or many) on the polar plane in units of the
 * half contact length a of g's tyre, coloured by speed; W = 0 circles at the
 * wavelengths of the least stable mode at (up to) four speeds of the sweep
 * (every oscillatory mode's when the sweep has one speed). */
shimmy_status report_stability_modes(const model_gear *g, const model_gear_sweep *s,
                                     double speed_scale, const char *title, const char *path,
                                     char *err, size_t errlen);

/* Nyquist plot of h[0..n) at f_hz[0..n) with the margins in the caption text. */
shimmy_status report_stability_nyquist(const double *f_hz, const double complex *h, size_t n,
                                       const model_margins *m, const char *title,
                                       const char *path, char *err, size_t errlen);

/* The map z[i * n2 + j] (largest real part, 1/s) over the uniform grids
 * p1[0..n1) (x) and p2[0..n2) (y), each >= 2 points, with the zero contour. */
shimmy_status report_stability_map(const double *p1, size_t n1, const char *label1,
                                   const double *p2, size_t n2, const char *label2,
                                   const double *z, const char *title, const char *path,
                                   char *err, size_t errlen);

#endif
