/*
 * common/linalg.h - the two linear-algebra services several parts share,
 * over LAPACKE: the eigenvalues (and eigenvectors) of a real square matrix
 * and the Moore-Penrose pseudo-inverse. Matrices are row-major doubles and
 * are not changed; work memory is allocated per call.
 *
 * Used by: model/ (model_eig, the harmonic-balance linearisation) and
 * identify/ (the accelerometer layout's least-squares solve).
 */
#ifndef SHIMMY_COMMON_LINALG_H
#define SHIMMY_COMMON_LINALG_H

#include <complex.h>
#include <stddef.h>

#include "common/common.h"

/*
 * Eigenvalues re[i] + j im[i] (i < n) of the real n x n matrix A by LAPACK
 * dgeev, in dgeev's order (a complex pair as two neighbours, the one with
 * im > 0 first). vecs (n x n, row-major; may be NULL) gets the right
 * eigenvectors as columns: column j belongs to eigenvalue j, scaled to unit
 * Euclidean norm with its largest component real (dgeev's convention).
 * Errors: n == 0 (SHIMMY_ERR_INVALID), out of memory, dgeev not converging
 * (SHIMMY_ERR_NUMERIC).
 */
shimmy_status shimmy_eig(const double *A, size_t n, double *re, double *im,
                         double complex *vecs, char *err, size_t errlen);

/*
 * Pseudo-inverse P (n x m, row-major) of the m x n matrix A by the singular
 * value decomposition A = U S V^T (LAPACK dgesvd): P = V_r S_r^-1 U_r^T over
 * the singular values kept, those with s_i > 0 and s_i * max_condition >=
 * s_max (max_condition >= 1; INFINITY keeps every non-zero one). *rank (the
 * number kept) and *condition (s_max / the smallest kept, INFINITY when none
 * is kept) may be NULL. For A of full column rank kept whole, P A = I and
 * P = (A^T A)^-1 A^T. Errors: m or n == 0 (SHIMMY_ERR_INVALID), out of
 * memory, dgesvd not converging (SHIMMY_ERR_NUMERIC).
 */
shimmy_status shimmy_pinv(const double *A, size_t m, size_t n, double max_condition,
                          double *P, size_t *rank, double *condition, char *err,
                          size_t errlen);

#endif /* SHIMMY_COMMON_LINALG_H */
