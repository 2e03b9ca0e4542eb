/* td_test.h - helpers shared by the tests of testdata/ (header-only). */
#ifndef SHIMMY_TD_TEST_H
#define SHIMMY_TD_TEST_H

#include <math.h>
#include <string.h>

#include "ingest/ingest.h"
#include "testdata/testdata.h"

/* Metres per second squared per unit of an acceleration channel (the test's
 * own table: g is standard gravity, DESIGN.md section 6). */
static inline double td_test_accel_si(const char *unit)
{
    if (strcmp(unit, "g") == 0)
        return 9.80665;
    if (strcmp(unit, "m/s^2") == 0)
        return 1.0;
    return NAN;
}

/* Eq. 2.24 (straight tangent W = 0 circle): negative inside, where eq. 2.22
 * gives W > 0 (the tyre feeds energy into the motion). */
static inline double td_test_circle(double a, double sigma, double tp, double lambda,
                                    double eta, double xi_deg)
{
    double x = eta * cos(xi_deg * M_PI / 180.0), y = eta * sin(xi_deg * M_PI / 180.0);
    return x * x + y * y + (sigma + a - tp) * x +
           (lambda / (2.0 * M_PI) - 2.0 * M_PI * sigma * (tp + a) / lambda) * y -
           tp * (sigma + a);
}

/* A scenario with noise and faults off, generated in memory. */
static inline int td_test_clean(const char *name, uint64_t seed, testdata_scenario *scn,
                                ingest_recording *rec, ingest_gear *gear)
{
    char err[SHIMMY_ERRLEN];
    if (testdata_scenario_make(name, seed, scn, err, sizeof err) != SHIMMY_OK)
        return -1;
    scn->noise = 0;
    scn->faults = 0;
    ingest_recording_init(rec);
    ingest_gear_init(gear);
    return testdata_generate(scn, rec, gear, err, sizeof err) == SHIMMY_OK ? 0 : -1;
}

#endif
