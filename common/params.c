/* params.c - parameter tables (common/params.h). */
#include "common/params.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static double scale_of(const shimmy_param *p)
{
    return p->scale != 0.0 ? p->scale : 1.0;
}

double shimmy_param_get(const shimmy_param *p, const void *obj)
{
    const char *f = (const char *)obj + p->offset;
    double v = 0.0;
    switch (p->type) {
    case SHIMMY_P_DOUBLE: v = *(const double *)(const void *)f; break;
    case SHIMMY_P_SIZE: v = (double)*(const size_t *)(const void *)f; break;
    case SHIMMY_P_INT: v = (double)*(const int *)(const void *)f; break;
    }
    return v / scale_of(p);
}

void shimmy_param_set(const shimmy_param *p, void *obj, double v)
{
    char *f = (char *)obj + p->offset;
    switch (p->type) {
    case SHIMMY_P_DOUBLE: *(double *)(void *)f = v * scale_of(p); break;
    case SHIMMY_P_SIZE: *(size_t *)(void *)f = (size_t)(v * scale_of(p)); break;
    case SHIMMY_P_INT: *(int *)(void *)f = (int)(v * scale_of(p)); break;
    }
}

void shimmy_param_range_text(const shimmy_param *p, char *buf, size_t len)
{
    int lo = isfinite(p->lo), hi = isfinite(p->hi);
    int lo_open = (p->flags & SHIMMY_P_LO_OPEN) != 0,
        hi_open = (p->flags & SHIMMY_P_HI_OPEN) != 0;
    if (lo && hi)
        snprintf(buf, len, "in %c%.15g, %.15g%c", lo_open ? '(' : '[', p->lo, p->hi,
                 hi_open ? ')' : ']');
    else if (lo)
        snprintf(buf, len, "%s %.15g", lo_open ? ">" : ">=", p->lo);
    else if (hi)
        snprintf(buf, len, "%s %.15g", hi_open ? "<" : "<=", p->hi);
    else
        snprintf(buf, len, "finite");
}

int shimmy_param_valid(const shimmy_param *p, double v)
{
    if (!isfinite(v))
        return 0;
    if (p->type != SHIMMY_P_DOUBLE && v != floor(v))
        return 0;
    if (isfinite(p->lo) && ((p->flags & SHIMMY_P_LO_OPEN) ? !(v > p->lo) : !(v >= p->lo)))
        return 0;
    if (isfinite(p->hi) && ((p->flags & SHIMMY_P_HI_OPEN) ? !(v < p->hi) : !(v <= p->hi)))
        return 0;
    return 1;
}

static shimmy_status bad_value(const shimmy_param *p, const char *prefix, const char *shown,
                               char *err, size_t errlen)
{
    char range[96];
    shimmy_param_range_text(p, range, sizeof range);
    return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "%s%s%s%s: must be %s%s (%s)", prefix,
                       shown, p->unit[0] ? " " : "", p->unit, range,
                       p->type != SHIMMY_P_DOUBLE ? ", a whole number" : "", p->help);
}

shimmy_status shimmy_param_check(const shimmy_param *t, size_t n, const void *obj,
                                 const char *what, char *err, size_t errlen)
{
    for (size_t i = 0; i < n; i++) {
        const shimmy_param *p = &t[i];
        double v = shimmy_param_get(p, obj);
        if ((p->flags & SHIMMY_P_NAN_OK) && isnan(v))
            continue;
        if (shimmy_param_valid(p, v))
            continue;
        char prefix[128], shown[48];
        snprintf(prefix, sizeof prefix, "%s: %s = ", what, p->key);
        snprintf(shown, sizeof shown, "%.15g", v);
        return bad_value(p, prefix, shown, err, errlen);
    }
    return SHIMMY_OK;
}

shimmy_status shimmy_param_parse(const shimmy_param *p, void *obj, const char *text, char *err,
                                 size_t errlen)
{
    char *end = NULL;
    errno = 0;
    double v = text != NULL && text[0] != '\0' ? strtod(text, &end) : NAN;
    if (text == NULL || end == text || end == NULL || *end != '\0' || errno == ERANGE ||
        !isfinite(v))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "'%s' is not a number (%s)",
                           text ? text : "", p->help);
    if (!shimmy_param_valid(p, v))
        return bad_value(p, "", text, err, errlen);
    shimmy_param_set(p, obj, v);
    return SHIMMY_OK;
}

const shimmy_param *shimmy_param_find(const shimmy_param *t, size_t n, const char *key)
{
    for (size_t i = 0; i < n; i++) {
        const char *a = t[i].key, *b = key;
        while (*a && (*a == *b || (*a == '_' && *b == '-'))) {
            a++;
            b++;
        }
        if (*a == '\0' && *b == '\0')
            return &t[i];
    }
    return NULL;
}
