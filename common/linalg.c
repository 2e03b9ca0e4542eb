/* linalg.c - eigenvalues and pseudo-inverse over LAPACKE (common/linalg.h). */
#include "common/linalg.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

shimmy_status shimmy_eig(const double *A, size_t n, double *re, double *im,
                         double complex *vecs, char *err, size_t errlen)
{
    if (n == 0)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "eigenvalues of a 0 x 0 matrix");
    double *a = malloc(n * n * sizeof *a);
    double *vr = vecs != NULL ? malloc(n * n * sizeof *vr) : NULL;
    if (a == NULL || (vecs != NULL && vr == NULL)) {
        free(a);
        free(vr);
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    }
    memcpy(a, A, n * n * sizeof *a);
    double dummy = 0.0;
    lapack_int info = LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', vecs != NULL ? 'V' : 'N',
                                    (lapack_int)n, a, (lapack_int)n, re, im, &dummy, 1,
                                    vr != NULL ? vr : &dummy, vr != NULL ? (lapack_int)n : 1);
    free(a);
    if (info != 0) {
        free(vr);
        return shimmy_errf(err, errlen, SHIMMY_ERR_NUMERIC,
                           "eigenvalues: LAPACK dgeev did not converge (info %d)", (int)info);
    }
    if (vecs != NULL) {
        /* a real eigenvalue: column j; a pair j, j+1: v = vr_j +- i vr_{j+1} */
        for (size_t j = 0; j < n; j++) {
            if (im[j] == 0.0 || j + 1 == n) {
                for (size_t i = 0; i < n; i++)
                    vecs[i * n + j] = vr[i * n + j];
                continue;
            }
            for (size_t i = 0; i < n; i++) {
                vecs[i * n + j] = vr[i * n + j] + I * vr[i * n + j + 1];
                vecs[i * n + j + 1] = vr[i * n + j] - I * vr[i * n + j + 1];
            }
            j++;
        }
        free(vr);
    }
    return SHIMMY_OK;
}

shimmy_status shimmy_pinv(const double *A, size_t m, size_t n, double max_condition,
                          double *P, size_t *rank, double *condition, char *err,
                          size_t errlen)
{
    if (m == 0 || n == 0)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "pseudo-inverse of a %zu x %zu matrix", m, n);
    size_t q = m < n ? m : n;
    double *a = malloc(m * n * sizeof *a), *s = malloc(q * sizeof *s),
           *u = malloc(m * q * sizeof *u), *vt = malloc(q * n * sizeof *vt),
           *superb = malloc((q > 1 ? q - 1 : 1) * sizeof *superb);
    shimmy_status st = SHIMMY_OK;
    if (a == NULL || s == NULL || u == NULL || vt == NULL || superb == NULL) {
        st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
        goto done;
    }
    memcpy(a, A, m * n * sizeof *a);
    lapack_int info = LAPACKE_dgesvd(LAPACK_ROW_MAJOR, 'S', 'S', (lapack_int)m, (lapack_int)n,
                                     a, (lapack_int)n, s, u, (lapack_int)q, vt,
                                     (lapack_int)n, superb);
    if (info != 0) {
        st = shimmy_errf(err, errlen, SHIMMY_ERR_NUMERIC,
                         "pseudo-inverse: LAPACK dgesvd did not converge (info %d)",
                         (int)info);
        goto done;
    }
    size_t r = 0;
    while (r < q && s[r] > 0.0 && s[r] * max_condition >= s[0])
        r++;
    /* P = V_r S_r^-1 U_r^T: P[a][i] = sum_l vt[l][a] u[i][l] / s[l] */
    for (size_t c = 0; c < n; c++)
        for (size_t i = 0; i < m; i++) {
            double acc = 0.0;
            for (size_t l = 0; l < r; l++)
                acc += vt[l * n + c] * u[i * q + l] / s[l];
            P[c * m + i] = acc;
        }
    if (rank != NULL)
        *rank = r;
    if (condition != NULL)
        *condition = r > 0 ? s[0] / s[r - 1] : INFINITY;
done:
    free(a);
    free(s);
    free(u);
    free(vt);
    free(superb);
    return st;
}
