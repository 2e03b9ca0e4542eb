/*
 * tyre_robustness.c - how much of the plausible tyre-parameter box (thesis
 * section 4.6: sigma 2a-3.5a, t_p 0.3a-0.9a) agrees that a measured point is
 * on the unstable side (W > 0), and the per-model judgement the verdict uses.
 */
#include <math.h>

#include "common/numeric.h"
#include "model/tyre.h"

void model_tyre_box_init(model_tyre_box *box)
{
    box->sigma_min = 2.0;
    box->sigma_max = 3.5;
    box->n_sigma = 16; /* step 0.1 a */
    box->tp_min = 0.3;
    box->tp_max = 0.9;
    box->n_tp = 13; /* step 0.05 a */
}

static double grid_value(double lo, double hi, size_t n, size_t i)
{
    return n <= 1 ? lo : lo + (hi - lo) * (double)i / (double)(n - 1);
}

static shimmy_status check_box(const model_tyre_box *b, char *err, size_t errlen)
{
    if (!(isfinite(b->sigma_min) && isfinite(b->sigma_max) && b->sigma_min > 0 &&
          b->sigma_max >= b->sigma_min))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "tyre box: sigma %ga..%ga: need 0 < min <= max", b->sigma_min,
                           b->sigma_max);
    if (!(isfinite(b->tp_min) && isfinite(b->tp_max) && b->tp_min >= 0 &&
          b->tp_max >= b->tp_min))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "tyre box: t_p %ga..%ga: need 0 <= min <= max", b->tp_min,
                           b->tp_max);
    if (b->n_sigma < 1 || b->n_tp < 1)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "tyre box: grid %zu x %zu: need at least one point each",
                           b->n_sigma, b->n_tp);
    return SHIMMY_OK;
}

shimmy_status model_tyre_robustness(model_tyre_model id, const model_tyre_params *base,
                                    const model_tyre_box *box, double lambda,
                                    double eta, double xi, double *fraction,
                                    char *err, size_t errlen)
{
    shimmy_status st = check_box(box, err, errlen);
    if (st)
        return st;
    if (!(isfinite(lambda) && lambda > 0))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "wavelength %g m: must be > 0", lambda);
    model_tyre_params p = *base;
    size_t unstable = 0;
    for (size_t i = 0; i < box->n_sigma; i++) {
        p.sigma = grid_value(box->sigma_min, box->sigma_max, box->n_sigma, i) * base->a;
        for (size_t j = 0; j < box->n_tp; j++) {
            p.t_p = grid_value(box->tp_min, box->tp_max, box->n_tp, j) * base->a;
            model_tyre t;
            if ((st = model_tyre_bind(&t, id, &p, err, errlen)))
                return st;
            unstable += model_tyre_energy(&t, lambda, eta, xi) > 0;
        }
    }
    *fraction = (double)unstable / (double)(box->n_sigma * box->n_tp);
    return SHIMMY_OK;
}

shimmy_status model_tyre_assess(const model_tyre_params *p, double eta_over_a,
                                double xi_deg, double lambda_over_a,
                                const model_tyre_box *box,
                                model_tyre_assessment out[MODEL_TYRE_N_MODELS],
                                char *err, size_t errlen)
{
    model_tyre_box def;
    if (box == NULL) {
        model_tyre_box_init(&def);
        box = &def;
    }
    if (!(isfinite(p->a) && p->a > 0))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "a = %g m: the half contact length must be > 0", p->a);
    if (!(isfinite(lambda_over_a) && lambda_over_a > 0) || !isfinite(eta_over_a) ||
        !isfinite(xi_deg))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "point eta/a = %g, xi = %g deg, lambda/a = %g: need finite "
                           "values and lambda > 0", eta_over_a, xi_deg, lambda_over_a);
    const double lambda = lambda_over_a * p->a, eta = eta_over_a * p->a;
    const double xi = xi_deg * SHIMMY_RAD_PER_DEG;
    for (int m = 0; m < MODEL_TYRE_N_MODELS; m++) {
        model_tyre t;
        shimmy_status st = model_tyre_bind(&t, (model_tyre_model)m, p, err, errlen);
        if (st)
            return st;
        model_tyre_assessment *o = &out[m];
        o->model = (model_tyre_model)m;
        double w = model_tyre_energy(&t, lambda, eta, xi);
        o->w_over_a = w / p->a;
        o->inside = w > 0;
        model_tyre_circle_at(&t, lambda, &o->circle);
        st = model_tyre_robustness((model_tyre_model)m, p, box, lambda, eta, xi,
                                   &o->robustness, err, errlen);
        if (st)
            return st;
    }
    return SHIMMY_OK;
}
