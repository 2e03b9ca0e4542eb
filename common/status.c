/* status.c - status names and the error-buffer helpers of common.h. */
#include "common/common.h"

#include <stdlib.h>
#include <string.h>

const char *shimmy_status_str(shimmy_status status)
{
    switch (status) {
    case SHIMMY_OK: return "success";
    case SHIMMY_ERR_IO: return "input/output error";
    case SHIMMY_ERR_FORMAT: return "format error";
    case SHIMMY_ERR_INVALID: return "invalid value";
    case SHIMMY_ERR_NOT_FOUND: return "not found";
    case SHIMMY_ERR_UNSUPPORTED: return "unsupported";
    case SHIMMY_ERR_NUMERIC: return "numerical failure";
    case SHIMMY_ERR_NOMEM: return "out of memory";
    }
    return "unknown status";
}

shimmy_status shimmy_errf(char *err, size_t errlen, shimmy_status status,
                          const char *fmt, ...)
{
    if (err != NULL && errlen > 0) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err, errlen, fmt, ap);
        va_end(ap);
    }
    return status;
}

void shimmy_err_prefix(char *err, size_t errlen, const char *fmt, ...)
{
    if (err == NULL || errlen == 0)
        return;
    char *old = shimmy_strdup(err);
    if (old == NULL)
        return;
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(err, errlen, fmt, ap);
    va_end(ap);
    if (n >= 0 && (size_t)n < errlen)
        snprintf(err + n, errlen - (size_t)n, ": %s", old);
    free(old);
}

char *shimmy_format_double(char *buf, size_t n, double v)
{
    for (int digits = 15; digits <= 17; digits++) {
        snprintf(buf, n, "%.*g", digits, v);
        if (digits == 17 || strtod(buf, NULL) == v)
            break;
    }
    return buf;
}

char *shimmy_strdup(const char *s)
{
    if (s == NULL)
        return NULL;
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d != NULL)
        memcpy(d, s, n);
    return d;
}
