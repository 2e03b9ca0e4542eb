/* motion_fixture.c - see motion_fixture.h. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "tests/identify/motion_fixture.h"

int mfx_generate(mfx *f)
{
    char err[SHIMMY_ERRLEN];
    ingest_recording_init(&f->rec);
    ingest_gear_init(&f->gear);
    if (testdata_generate(&f->scn, &f->rec, &f->gear, err, sizeof err) != SHIMMY_OK ||
        ingest_gear_apply(&f->gear, &f->rec, err, sizeof err) != SHIMMY_OK) {
        fprintf(stderr, "fixture: %s\n", err);
        return -1;
    }
    return 0;
}

int mfx_make(mfx *f, const char *name, uint64_t seed, int noise)
{
    char err[SHIMMY_ERRLEN];
    memset(f, 0, sizeof *f);
    ingest_recording_init(&f->rec);
    ingest_gear_init(&f->gear);
    if (testdata_scenario_make(name, seed, &f->scn, err, sizeof err) != SHIMMY_OK) {
        fprintf(stderr, "fixture: %s\n", err);
        return -1;
    }
    f->scn.noise = noise;
    return mfx_generate(f);
}

void mfx_release(mfx *f)
{
    ingest_recording_release(&f->rec);
    ingest_gear_release(&f->gear);
}

/* Truth of a component and its quadrature at t. */
static void truth_at(const testdata_scenario *s, double t, int which, double *x, double *q)
{
    const testdata_event *e = &s->event;
    testdata_kin env, th;
    testdata_wave_envelope(&e->yaw, t, &env);
    testdata_wave_theta(&e->yaw, t, &th);
    double ph = 0.0, sc = 1.0;
    if (which == 1) {
        ph = e->xi_deg * M_PI / 180.0;
        sc = e->eta_m;
    } else if (which == 2) {
        ph = e->roll_phase_deg * M_PI / 180.0;
        sc = e->roll_ratio;
    }
    *x = sc * env.v * sin(th.v + ph);
    *q = -sc * env.v * cos(th.v + ph);
}

static void fit_one(const mfx *f, const ident_motion *m, double t_a, double t_b, int which,
                    const double *est, double *corr, double *amp, double *ph, size_t *count)
{
    double sxx = 0, sxq = 0, sqq = 0, sex = 0, seq = 0;
    double se = 0, sx = 0, see = 0, sxx2 = 0, sex2 = 0;
    size_t n = 0;
    for (size_t i = 0; i < m->n; i++) {
        double t = m->t_s[i];
        if (t < t_a || t > t_b || !(m->valid[i] & IDENT_MOTION_RELIABLE) || !isfinite(est[i]))
            continue;
        double x, q;
        truth_at(&f->scn, t, which, &x, &q);
        double e = est[i];
        sxx += x * x;
        sxq += x * q;
        sqq += q * q;
        sex += e * x;
        seq += e * q;
        se += e;
        sx += x;
        see += e * e;
        sxx2 += x * x;
        sex2 += e * x;
        n++;
    }
    *count = n;
    if (n < 3) {
        *corr = *amp = *ph = NAN;
        return;
    }
    double det = sxx * sqq - sxq * sxq;
    double a = (sex * sqq - seq * sxq) / det, b = (seq * sxx - sex * sxq) / det;
    *amp = hypot(a, b);
    /* est = a sin(th) - b cos(th) = amp sin(th + d), d = atan2(-b, a). */
    *ph = atan2(-b, a) * 180.0 / M_PI;
    double dn = (double)n;
    double cov = sex2 / dn - (se / dn) * (sx / dn);
    double ve = see / dn - (se / dn) * (se / dn), vx = sxx2 / dn - (sx / dn) * (sx / dn);
    *corr = cov / sqrt(ve * vx);
}

void mfx_compare(const mfx *f, const ident_motion *m, double t_a, double t_b, mfx_fit *r)
{
    memset(r, 0, sizeof *r);
    size_t n;
    fit_one(f, m, t_a, t_b, 1, m->y_c_m, &r->corr_yc, &r->amp_yc, &r->ph_yc, &n);
    fit_one(f, m, t_a, t_b, 0, m->psi_rad, &r->corr_psi, &r->amp_psi, &r->ph_psi, &r->n);
    if (m->settings.roll_observable)
        fit_one(f, m, t_a, t_b, 2, m->phi_rad, &r->corr_phi, &r->amp_phi, &r->ph_phi, &n);
    r->xi_err_deg = r->ph_yc - r->ph_psi;
}

void mfx_print(const char *label, const mfx_fit *r)
{
    printf("%s: %zu samples; y_c corr %.6f amp %.4f phase %+.3f deg; psi corr %.6f amp "
           "%.4f phase %+.3f deg; xi error %+.3f deg",
           label, r->n, r->corr_yc, r->amp_yc, r->ph_yc, r->corr_psi, r->amp_psi, r->ph_psi,
           r->xi_err_deg);
    if (r->amp_phi != 0.0)
        printf("; phi corr %.6f amp %.4f phase %+.3f deg", r->corr_phi, r->amp_phi,
               r->ph_phi);
    printf("\n");
}

size_t mfx_nan(mfx *f, const char *name, double t_a, double t_b)
{
    ingest_channel *ch = ingest_find_channel(&f->rec, name);
    if (ch == NULL)
        return 0;
    size_t n = ingest_channel_length(&f->rec, ch), k = 0;
    for (size_t i = 0; i < n; i++) {
        double t = ingest_channel_time(&f->rec, ch, i);
        if (t >= t_a && t < t_b) {
            ch->samples[i] = NAN;
            k++;
        }
    }
    return k;
}

size_t mfx_index(const ident_motion *m, double t)
{
    double u = (t - m->t_s[0]) * m->rate_hz;
    if (u <= 0)
        return 0;
    size_t i = (size_t)llround(u);
    return i < m->n ? i : m->n - 1;
}
