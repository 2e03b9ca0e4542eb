/*
 * sample.h - a synthetic landing with a shimmy event (in the spirit of
 * section 6.1, flight 228) and one figure description of each kind built from
 * it, for the report tests and the sample report.
 */
#ifndef SHIMMY_TESTS_REPORT_SAMPLE_H
#define SHIMMY_TESTS_REPORT_SAMPLE_H

#include "report/report.h"

/* Figure 2.15 of the thesis: sigma = 3a, t_p = 0.5a, lambda = 20a..80a. */
#define SAMPLE_SIGMA 3.0
#define SAMPLE_TP 0.5
#define SAMPLE_NCIRCLES 4

/* Centre (eq. 2.25) and radius (through the basis point (-(sigma+a), 0)) of
 * the straight tangent W = 0 circle, everything in units of a. */
void sample_st_circle(double sigma, double tp, double lambda, double *xc, double *yc,
                      double *r);

/* Builds every sample figure (static storage: call once, not thread-safe). */
void sample_build(void);

report_figure sample_operating(void);  /* ground speed, strut (right axis), wheel speeds */
report_figure sample_accelerations(void); /* clipped and dropped segments shaded */
report_figure sample_axle(void);       /* y_c (mm), psi (deg) */
report_figure sample_characteristics(void); /* f, lambda, xi, eta with error bars */
report_figure sample_spectrogram(void);
report_figure sample_polar(void);      /* figure 2.15 plus measured windows */
report_figure sample_fig215(void);     /* figure 2.15 alone */
report_figure sample_bars(void);

/* Writes the 3-page sample report to path (.pdf or .html). */
shimmy_status sample_report(const char *path, char *err, size_t errlen);

#endif
