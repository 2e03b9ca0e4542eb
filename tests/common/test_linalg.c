/*
 * common/linalg.h against closed forms: the eigenvalues of a rotation-
 * damping block (a +- jb), of a companion matrix (its polynomial's roots
 * 1, 2, 3) and of a symmetric matrix with a known spectrum, each
 * eigenvector satisfying A v = lambda v; the pseudo-inverse of a full-rank
 * tall matrix ((A^T A)^-1 A^T, worked by hand), of the rank-one all-ones
 * 2 x 2 (A / 4) and of a diagonal matrix with a value below the condition
 * cut (dropped), with the Penrose conditions A P A = A and P A P = P.
 */
#include <complex.h>
#include <math.h>
#include <stdlib.h>

#include "common/linalg.h"
#include "tests/support/test_support.h"

/* |A v - lambda v| / |v| for each eigenpair. */
static double worst_residual(const double *A, size_t n, const double *re, const double *im,
                             const double complex *v)
{
    double worst = 0.0;
    for (size_t j = 0; j < n; j++) {
        double complex lam = re[j] + I * im[j];
        double r2 = 0.0, v2 = 0.0;
        for (size_t i = 0; i < n; i++) {
            double complex av = 0.0;
            for (size_t k = 0; k < n; k++)
                av += A[i * n + k] * v[k * n + j];
            double complex d = av - lam * v[i * n + j];
            r2 += creal(d) * creal(d) + cimag(d) * cimag(d);
            v2 += creal(v[i * n + j]) * creal(v[i * n + j]) +
                  cimag(v[i * n + j]) * cimag(v[i * n + j]);
        }
        double e = sqrt(r2 / v2);
        if (e > worst)
            worst = e;
    }
    return worst;
}

static int by_re(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static void eigenvalues_closed_forms(void **state)
{
    (void)state;
    char err[256];
    double re[3], im[3];
    double complex v[9];
    /* [[a, -b], [b, a]]: a +- jb */
    const double a = -0.3, b = 2.0;
    const double R[4] = {a, -b, b, a};
    assert_int_equal(shimmy_eig(R, 2, re, im, v, err, sizeof err), SHIMMY_OK);
    assert_close(re[0], a, 1e-14, 1e-14);
    assert_close(re[1], a, 1e-14, 1e-14);
    assert_close(fabs(im[0]), b, 1e-14, 1e-14);
    assert_close(im[1], -im[0], 1e-14, 1e-14);
    assert_true(im[0] > 0.0); /* the pair's positive member first */
    assert_true(worst_residual(R, 2, re, im, v) < 1e-13);
    /* companion matrix of (x - 1)(x - 2)(x - 3) = x^3 - 6x^2 + 11x - 6 */
    const double C[9] = {6, -11, 6, 1, 0, 0, 0, 1, 0};
    assert_int_equal(shimmy_eig(C, 3, re, im, v, err, sizeof err), SHIMMY_OK);
    assert_true(worst_residual(C, 3, re, im, v) < 1e-12);
    double sorted[3] = {re[0], re[1], re[2]};
    qsort(sorted, 3, sizeof sorted[0], by_re);
    for (int k = 0; k < 3; k++) {
        assert_close(sorted[k], k + 1.0, 1e-12, 1e-12);
        assert_true(fabs(im[k]) < 1e-12);
    }
    /* symmetric [[2, 1], [1, 2]]: 1 and 3, eigenvectors (1, -1) and (1, 1) */
    const double S[4] = {2, 1, 1, 2};
    assert_int_equal(shimmy_eig(S, 2, re, im, NULL, err, sizeof err), SHIMMY_OK);
    double lo = fmin(re[0], re[1]), hi = fmax(re[0], re[1]);
    assert_close(lo, 1.0, 1e-14, 1e-14);
    assert_close(hi, 3.0, 1e-14, 1e-14);
    assert_int_equal(shimmy_eig(S, 0, re, im, NULL, err, sizeof err), SHIMMY_ERR_INVALID);
}

/* max |X - Y| over n values */
static double maxdiff(const double *x, const double *y, size_t n)
{
    double d = 0.0;
    for (size_t i = 0; i < n; i++)
        d = fmax(d, fabs(x[i] - y[i]));
    return d;
}

/* C (m x p) = A (m x k) B (k x p) */
static void mul(const double *A, const double *B, size_t m, size_t k, size_t p, double *C)
{
    for (size_t i = 0; i < m; i++)
        for (size_t j = 0; j < p; j++) {
            double s = 0.0;
            for (size_t l = 0; l < k; l++)
                s += A[i * k + l] * B[l * p + j];
            C[i * p + j] = s;
        }
}

static void pseudo_inverse_closed_forms(void **state)
{
    (void)state;
    char err[256];
    size_t rank;
    double cond;
    /* A = [[1, 0], [0, 1], [1, 1]]: A^T A = [[2, 1], [1, 2]], its inverse
     * [[2, -1], [-1, 2]] / 3, P = (A^T A)^-1 A^T = [[2, -1, 1], [-1, 2, 1]] / 3 */
    const double A[6] = {1, 0, 0, 1, 1, 1};
    const double want[6] = {2.0 / 3, -1.0 / 3, 1.0 / 3, -1.0 / 3, 2.0 / 3, 1.0 / 3};
    double P[6], PA[4], APA[6], PAP[6];
    assert_int_equal(shimmy_pinv(A, 3, 2, INFINITY, P, &rank, &cond, err, sizeof err),
                     SHIMMY_OK);
    assert_int_equal(rank, 2);
    assert_true(maxdiff(P, want, 6) < 1e-14);
    /* singular values sqrt(3) and 1 */
    assert_close(cond, sqrt(3.0), 1e-14, 0.0);
    mul(P, A, 2, 3, 2, PA);
    const double I2[4] = {1, 0, 0, 1};
    assert_true(maxdiff(PA, I2, 4) < 1e-14);
    /* rank one: [[1, 1], [1, 1]]^+ = [[1, 1], [1, 1]] / 4 */
    const double O[4] = {1, 1, 1, 1};
    double Po[4];
    assert_int_equal(shimmy_pinv(O, 2, 2, 1e12, Po, &rank, &cond, err, sizeof err),
                     SHIMMY_OK);
    assert_int_equal(rank, 1);
    for (int i = 0; i < 4; i++)
        assert_close(Po[i], 0.25, 1e-14, 0.0);
    /* diag(4, 1, 1e-9) with max_condition 1e6: the last value is dropped */
    const double D[9] = {4, 0, 0, 0, 1, 0, 0, 0, 1e-9};
    double Pd[9], t[9], DPD[9], PDP[9];
    assert_int_equal(shimmy_pinv(D, 3, 3, 1e6, Pd, &rank, &cond, err, sizeof err), SHIMMY_OK);
    assert_int_equal(rank, 2);
    assert_close(cond, 4.0, 1e-14, 0.0);
    const double want_d[9] = {0.25, 0, 0, 0, 1, 0, 0, 0, 0};
    assert_true(maxdiff(Pd, want_d, 9) < 1e-14);
    /* Penrose: A P A = A, P A P = P (for the first and the cut matrix) */
    mul(A, P, 3, 2, 3, t);
    mul(t, A, 3, 3, 2, APA);
    assert_true(maxdiff(APA, A, 6) < 1e-14);
    mul(P, A, 2, 3, 2, PA);
    mul(PA, P, 2, 2, 3, PAP);
    assert_true(maxdiff(PAP, P, 6) < 1e-14);
    mul(Pd, D, 3, 3, 3, t);
    mul(t, Pd, 3, 3, 3, PDP);
    assert_true(maxdiff(PDP, Pd, 9) < 1e-14);
    mul(D, Pd, 3, 3, 3, t);
    mul(t, D, 3, 3, 3, DPD);
    const double D_kept[9] = {4, 0, 0, 0, 1, 0, 0, 0, 0}; /* the cut value is gone */
    assert_true(maxdiff(DPD, D_kept, 9) < 1e-14);
    assert_int_equal(shimmy_pinv(A, 0, 2, 1.0, P, NULL, NULL, err, sizeof err),
                     SHIMMY_ERR_INVALID);
}

int test_common_linalg(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(eigenvalues_closed_forms),
        cmocka_unit_test(pseudo_inverse_closed_forms),
    };
    return cmocka_run_group_tests_name("common_linalg", tests, NULL, NULL);
}
