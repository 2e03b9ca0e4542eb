/*
 * gear_map.c - stability maps over two model parameters (thesis figures
 * 2.10, 3.6-3.14): the largest real part and the least damping on a grid.
 */
#include "model/gear.h"

#include <math.h>

shimmy_status model_gear_map(const model_gear *g, double v_mps, const char *name1,
                             const double *p1, size_t n1, const char *name2, const double *p2,
                             size_t n2, double *max_re, double *least_damping, char *err,
                             size_t errlen)
{
    double dummy;
    if (model_gear_param_get(g, name1, &dummy) != SHIMMY_OK)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOT_FOUND, "map: '%s' is not a numeric "
                           "model key (section.key)", name1);
    if (model_gear_param_get(g, name2, &dummy) != SHIMMY_OK)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOT_FOUND, "map: '%s' is not a numeric "
                           "model key (section.key)", name2);
    /* a shallow copy: the path is shared and never freed through it */
    model_gear w = *g;
    for (size_t i = 0; i < n1; i++) {
        shimmy_status st = model_gear_param_set(&w, name1, p1[i], err, errlen);
        if (st)
            return st;
        for (size_t j = 0; j < n2; j++) {
            st = model_gear_param_set(&w, name2, p2[j], err, errlen);
            if (st)
                return st;
            double *mr = &max_re[i * n2 + j];
            if (least_damping == NULL) {
                st = model_gear_max_real(&w, v_mps, mr, err, errlen);
            } else {
                model_gear_mode m[MODEL_GEAR_MAX_N];
                size_t nm = 0;
                st = model_gear_modes(&w, v_mps, m, &nm, err, errlen);
                double mx = -INFINITY, ld = 1.0;
                for (size_t k = 0; !st && k < nm; k++) {
                    mx = fmax(mx, m[k].re);
                    if (m[k].im > 0)
                        ld = fmin(ld, m[k].damping);
                }
                *mr = mx;
                least_damping[i * n2 + j] = ld;
            }
            if (st) {
                shimmy_err_prefix(err, errlen, "map: %s = %g, %s = %g", name1, p1[i], name2,
                                  p2[j]);
                return st;
            }
        }
    }
    return SHIMMY_OK;
}
