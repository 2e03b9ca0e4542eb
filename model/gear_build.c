/*
 * gear_build.c - the gear models as first-order state spaces: the structure
 * (mass, damping, stiffness matrices and the contact kinematics) of the
 * trailing wheel (eq. 2.3, 2.10, 2.26) and of the twin-wheel gear (eq. 3.1-3.9
 * with the options of sections 3.5-3.7), closed with a tyre state space
 * (model_tyre_ss), with the ports of gear.h.
 */
#include "model/gear.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define ND MODEL_GEAR_MAX_ND

/* ---------------------------------------------------- trailing wheel -- */

static void trailing_wheel(const model_gear *g, double v, model_gear_structure *s)
{
    const double et = g->e + g->q; /* eq. 2.11 */
    if (isinf(g->c_y)) {
        /* rigid lateral support, eq. 2.3: u = (psi), the c.g. turns about the
         * swivel: I_t = I_z + m e_t^2; y_c = -e psi (contact e behind it). */
        s->nd = 1;
        s->M[0] = g->yaw_inertia + g->mass * et * et;
        s->K[0] = g->yaw_damping;
        s->Cs[0] = g->c_psi;
        s->gy[0] = -g->e;
        s->gp[0] = 1.0;
        s->ga[0] = -g->e;
        s->gr[0] = 0.0;
        s->i_yaw = 0;
        s->yaw_c = g->c_psi;
        s->yaw_k = g->yaw_damping;
        s->n_tyres = 1;
        return;
    }
    /* eq. 2.10 (row 2, column 1 with the sign of DESIGN.md section 2):
     * u = (y, psi), y of the c.g.; the support spring sits e_t ahead of it. */
    const size_t n = 2;
    s->nd = n;
    s->M[0] = g->mass;
    s->M[3] = g->yaw_inertia;
    s->K[0] = g->lateral_damping;
    s->K[1] = s->K[2] = g->lateral_damping * et;
    s->K[3] = g->lateral_damping * et * et + g->yaw_damping;
    s->Cs[0] = g->c_y;
    s->Cs[1] = s->Cs[2] = g->c_y * et;
    s->Cs[3] = g->c_y * et * et + g->c_psi;
    if (g->gyroscopic && isfinite(g->gear_length) && g->polar_inertia > 0) {
        /* eq. 2.26: A(1,2) += I_p Omega / (m l), A(2,1) -= I_p Omega / (I_z l),
         * Omega = V / R_e (eq. 2.27); as damping-matrix terms (A = -M^-1 K). */
        double gyro = g->polar_inertia * (v / g->rolling_radius) / g->gear_length;
        s->K[1] -= gyro;
        s->K[2] += gyro;
    }
    /* wheel centre (and contact centre) q ahead of the c.g.: eq. 2.10 row 5 */
    s->gy[0] = 1.0;
    s->gy[1] = g->q;
    s->gp[0] = 0.0;
    s->gp[1] = 1.0;
    s->ga[0] = 1.0;
    s->ga[1] = g->q;
    s->i_yaw = 1;
    s->yaw_c = g->c_psi;
    s->yaw_k = g->yaw_damping;
    s->n_tyres = 1;
}

/* ------------------------------------------------------ twin wheel ------ */

/* Modal damping of eq. 3.7-3.9: with M T = ..., T^T M T = I, T^T C T =
 * diag(c_i) (generalised symmetric eigenproblem, dsygv), k_i = 2 kappa
 * sqrt(c_i) and K_m = T^-T diag(k) T^-1 = M T diag(k) T^T M. */
static shimmy_status modal_damping(const double *M, const double *C, size_t n, double kappa,
                                   double *Km, char *err, size_t errlen)
{
    double A[ND * ND], B[ND * ND], wv[ND];
    memcpy(A, C, n * n * sizeof *A);
    memcpy(B, M, n * n * sizeof *B);
    lapack_int info = LAPACKE_dsygv(LAPACK_ROW_MAJOR, 1, 'V', 'U', (lapack_int)n, A,
                                    (lapack_int)n, B, (lapack_int)n, wv);
    if (info != 0)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NUMERIC,
                           "modal damping (eq. 3.7-3.9): the mass matrix is not positive "
                           "definite or the eigenproblem failed (dsygv info %d)",
                           (int)info);
    /* MT = M T */
    double MT[ND * ND];
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < n; j++) {
            double sum = 0;
            for (size_t k = 0; k < n; k++)
                sum += M[i * n + k] * A[k * n + j];
            MT[i * n + j] = sum;
        }
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < n; j++) {
            double sum = 0;
            for (size_t k = 0; k < n; k++)
                sum += MT[i * n + k] * 2.0 * kappa * sqrt(fmax(wv[k], 0.0)) * MT[j * n + k];
            Km[i * n + j] = sum;
        }
    return SHIMMY_OK;
}

static shimmy_status twin_wheel(const model_gear *g, double v, model_gear_structure *s,
                                char *err, size_t errlen)
{
    const size_t n = g->m_t > 0 ? 4 : 3;
    s->nd = n;
    const double e = g->e, q = g->q, w = g->w, th = g->theta, l = g->l;
    const double st = sin(th), ct = cos(th), R = g->R, Re = g->R_e, Fz = g->F_z;
    /* gyroscopic = no leaves the wheels' polar inertia out altogether (its
     * yaw/roll inertia of eq. 3.2 and the spin terms of eq. 3.3): section
     * 3.3's "gyroscopic effects excluded" (4 % damping at V* = 50, 7.5 % at
     * 200 in the two lowest modes) is reproduced so, not by eq. 3.3 alone */
    const double Ip = g->gyroscopic ? g->I_p : 0.0, om = v / Re, dr = g->dre_ddelta;
    const double w2r = w * w / (Re * Re);
#define M_(i, j) s->M[(i) * n + (j)]
#define K_(i, j) s->K[(i) * n + (j)]
#define C_(i, j) s->Cs[(i) * n + (j)]
    /* eq. 3.2 (u = y_a, phi_a, psi_a), with the bob mass of section 3.5 as a
     * point mass on the trail at q_b behind the strut centre line */
    M_(0, 0) = g->m_a + g->m_s + 2 * g->m_w + g->m_b;
    M_(0, 2) = M_(2, 0) = -g->m_a * (e + q) - 2 * g->m_w * e - g->m_b * g->q_b;
    M_(1, 1) = 2 * g->m_w * w * w + 2 * g->I_w + g->I_a + 2 * Ip * w2r * st * st;
    M_(1, 2) = M_(2, 1) = -2 * Ip * w2r * st * ct;
    M_(2, 2) = g->m_a * (e + q) * (e + q) + g->I_a + 2 * g->m_w * (w * w + e * e) + 2 * g->I_w +
               2 * Ip * w2r * ct * ct + g->m_b * g->q_b * g->q_b;
    /* eq. 3.4 with the geometric F_z terms and the cant angle */
    C_(0, 0) = g->c_y + g->c_phi / (l * l) - 2 * Fz * ct / l;
    C_(0, 1) = C_(1, 0) = -g->c_phi / l;
    C_(0, 2) = C_(2, 0) = 2 * Fz * (e - R * st) * ct / l;
    C_(1, 1) = g->c_phi + 2 * g->c_z * w * w * ct * ct - 2 * Fz * R * ct * ct;
    C_(1, 2) = C_(2, 1) = 2 * g->c_z * w * w * st * ct;
    C_(2, 2) = g->c_psi + 2 * g->c_z * w * w * st * st + 2 * Fz * (e - R * st) * st;
    /* modal damping of the 3-dof structure (eq. 3.7-3.9), before the
     * options with their own damping (tuned mass, shimmy damper) */
    if (g->kappa_m > 0) {
        double M3[9], C3[9], K3[9];
        for (size_t i = 0; i < 3; i++)
            for (size_t j = 0; j < 3; j++) {
                M3[i * 3 + j] = M_(i, j);
                C3[i * 3 + j] = C_(i, j);
            }
        shimmy_status st2 = modal_damping(M3, C3, 3, g->kappa_m, K3, err, errlen);
        if (st2)
            return st2;
        for (size_t i = 0; i < 3; i++)
            for (size_t j = 0; j < 3; j++)
                K_(i, j) = K3[i * 3 + j];
    }
    /* eq. 3.3: the wheels' gyroscopic matrix, Omega = V / R_e (eq. 3.12) */
    if (Ip > 0) {
        double gyr = 2 * Ip * om;
        K_(1, 1) += gyr * w2r * dr * st * ct;
        K_(1, 2) += -gyr + gyr * w2r * dr * st * st;
        K_(2, 1) += gyr + gyr * w2r * dr * ct * ct;
        K_(2, 2) += -gyr * w2r * dr * st * ct;
    }
    /* tuned mass (section 3.5): y_t on a spring-damper at q_t behind the
     * strut, relative motion y_t - (y_a - q_t psi_a) */
    if (n == 4) {
        const double b[4] = {-1.0, 0.0, g->q_t, 1.0};
        M_(3, 3) = g->m_t;
        for (size_t i = 0; i < 4; i++)
            for (size_t j = 0; j < 4; j++) {
                C_(i, j) += g->c_t * b[i] * b[j];
                K_(i, j) += g->k_t * b[i] * b[j];
            }
    }
#undef M_
#undef K_
#undef C_
    /* contact centre of both tyres (eq. 3.6): y_c = y_a + R cos th phi_a -
     * (e - R sin th) psi_a, wheel-plane yaw psi = cos th psi_a - sin th phi_a */
    memset(s->gy, 0, sizeof s->gy);
    memset(s->gp, 0, sizeof s->gp);
    memset(s->ga, 0, sizeof s->ga);
    memset(s->gr, 0, sizeof s->gr);
    s->gy[0] = 1.0;
    s->gy[1] = R * ct;
    s->gy[2] = -(e - R * st);
    s->gp[1] = -st;
    s->gp[2] = ct;
    s->ga[0] = 1.0; /* wheel-axle centre: y_a - e psi_a */
    s->ga[2] = -e;
    s->gr[1] = 1.0;
    s->i_yaw = 2;
    s->yaw_c = g->c_psi;
    s->yaw_k = 0.0;
    s->n_tyres = 2;
    return SHIMMY_OK;
}

shimmy_status model_gear_structure_build(const model_gear *g, double v_mps,
                                         model_gear_structure *s, char *err, size_t errlen)
{
    memset(s, 0, sizeof *s);
    if (!(isfinite(v_mps) && v_mps >= 0))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "speed %g m/s: must be >= 0",
                           v_mps);
    if (g->type == MODEL_GEAR_TRAILING_WHEEL) {
        trailing_wheel(g, v_mps, s);
        return SHIMMY_OK;
    }
    return twin_wheel(g, v_mps, s, err, errlen);
}

/* ------------------------------------------------------------- ports -- */

void model_gear_ss_init(model_gear_ss *p) { memset(p, 0, sizeof *p); }

void model_gear_ss_release(model_gear_ss *p)
{
    if (p == NULL)
        return;
    free(p->A);
    free(p->B);
    free(p->C);
    free(p->D);
    model_gear_ss_init(p);
}

static const char *const input_names[MODEL_GEAR_NU] = {
    "yaw_element_moment_nm", "tyre_force_correction_n", "contact_force_n", "yaw_moment_nm"};
static const char *const output_names[MODEL_GEAR_NY] = {
    "yaw_element_angle_rad", "yaw_element_rate_rad_per_s", "tyre_side_force_n", "y_c_m",
    "psi_rad", "y_c_rate_m_per_s", "psi_rate_rad_per_s", "y_axle_m", "roll_rad",
    "y_axle_accel_m_per_s2", "psi_accel_rad_per_s2", "roll_accel_rad_per_s2",
    "tyre_aligning_moment_nm"};

const char *model_gear_input_name(size_t i) { return i < MODEL_GEAR_NU ? input_names[i] : NULL; }
const char *model_gear_output_name(size_t i)
{
    return i < MODEL_GEAR_NY ? output_names[i] : NULL;
}

/* Solves M X = Bm (n x m, row-major) in place for X; M is copied. */
static int solve_mass(const double *M, size_t n, double *Bm, size_t m)
{
    double Mc[ND * ND];
    lapack_int ipiv[ND];
    memcpy(Mc, M, n * n * sizeof *Mc);
    return LAPACKE_dgesv(LAPACK_ROW_MAJOR, (lapack_int)n, (lapack_int)m, Mc, (lapack_int)n,
                         ipiv, Bm, (lapack_int)m);
}

shimmy_status model_gear_ss_build(const model_gear *g, double v_mps, unsigned flags,
                                     model_gear_ss *out, char *err, size_t errlen)
{
    model_gear_ss_release(out);
    model_gear_structure s;
    shimmy_status st = model_gear_structure_build(g, v_mps, &s, err, errlen);
    if (st)
        return st;
    const int open_yaw = (flags & MODEL_GEAR_OPEN_YAW_ELEMENT) != 0;
    const int tyre_forces = (flags & MODEL_GEAR_NO_TYRE_FORCES) == 0;
    if (!(v_mps > 0) && tyre_forces)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "speed %g m/s: the tyre model needs a speed > 0", v_mps);
    model_tyre_ss ty;
    st = model_tyre_ss_build(g->tyre_model, g->a, g->sigma, g->t_p, NULL, &ty, err, errlen);
    if (st)
        return st;
    const size_t nd = s.nd, iy = s.i_yaw;
    /* first-order structural states */
    const int damper = g->type == MODEL_GEAR_TWIN_WHEEL && g->k_sd > 0 && !open_yaw;
    const int shaft = g->type == MODEL_GEAR_TWIN_WHEEL && g->c_a > 0;
    const size_t ne = (size_t)damper + (size_t)shaft;
    const size_t nt = ty.n, n = 2 * nd + ne + nt;
    if (n > MODEL_GEAR_MAX_N)
        return shimmy_errf(err, errlen, SHIMMY_ERR_UNSUPPORTED, "%zu states: more than %d", n,
                           MODEL_GEAR_MAX_N);
    const size_t ie = 2 * nd, it = 2 * nd + ne; /* first extra, first tyre state */
    const size_t i_damp = ie, i_shaft = ie + (size_t)damper;
    if (open_yaw) {
        s.Cs[iy * nd + iy] -= s.yaw_c;
        s.K[iy * nd + iy] -= s.yaw_k;
    }
    const size_t nu = MODEL_GEAR_NU, ny = MODEL_GEAR_NY;
    out->A = calloc(n * n, sizeof *out->A);
    out->B = calloc(n * nu, sizeof *out->B);
    out->C = calloc(ny * n, sizeof *out->C);
    out->D = calloc(ny * nu, sizeof *out->D);
    if (!out->A || !out->B || !out->C || !out->D) {
        model_gear_ss_release(out);
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    }
    out->n = n;
    out->nu = nu;
    out->ny = ny;
    out->nd = nd;
    out->ne = ne;
    out->nt = nt;
    out->v_mps = v_mps;
    const double V = v_mps, cf = g->cfa * s.n_tyres;
    /* Generalised forces Q (nd) as a linear function of x (n) and u (nu):
     * Fx[nd * n], Fu[nd * nu]; then ddu = M^-1 Q. */
    double Fx[ND * MODEL_GEAR_MAX_N] = {0}, Fu[ND * MODEL_GEAR_NU] = {0};
    for (size_t i = 0; i < nd; i++)
        for (size_t j = 0; j < nd; j++) {
            Fx[i * n + j] = -s.K[i * nd + j];      /* -K du */
            Fx[i * n + nd + j] = -s.Cs[i * nd + j]; /* -C u */
        }
    /* tyre inputs: alpha = gp.u - gy.du/V, phi = -gp.du/V, as rows over x */
    double ra[MODEL_GEAR_MAX_N] = {0}, rp[MODEL_GEAR_MAX_N] = {0};
    if (V > 0)
        for (size_t j = 0; j < nd; j++) {
            ra[nd + j] = s.gp[j];
            ra[j] = -s.gy[j] / V;
            rp[j] = -s.gp[j] / V;
        }
    /* tyre side force and aligning moment of all tyres over x:
     * (F_y, M_z) = n C_fa (C_t x_t + D_t (alpha, phi)) */
    double rF[MODEL_GEAR_MAX_N] = {0}, rM[MODEL_GEAR_MAX_N] = {0};
    for (size_t k = 0; k < nt; k++) {
        rF[it + k] = cf * ty.C[k];
        rM[it + k] = cf * ty.C[nt + k];
    }
    for (size_t j = 0; j < n; j++) {
        rF[j] += cf * (ty.D[0] * ra[j] + ty.D[1] * rp[j]);
        rM[j] += cf * (ty.D[2] * ra[j] + ty.D[3] * rp[j]);
    }
    if (tyre_forces)
        for (size_t i = 0; i < nd; i++)
            for (size_t j = 0; j < n; j++)
                Fx[i * n + j] += s.gy[i] * rF[j] + s.gp[i] * rM[j];
    /* inputs (gear.h) */
    Fu[iy * nu + 0] += 1.0;
    for (size_t i = 0; i < nd; i++) {
        Fu[i * nu + 1] = s.gy[i] - g->t_p * s.gp[i];
        Fu[i * nu + 2] = s.gy[i];
        Fu[i * nu + 3] = s.gp[i];
    }
    /* shimmy damper in series with c_psi (section 3.6): node angle b,
     * moment on psi_a -c_psi (psi_a - b), k_sd db/dt = c_psi (psi_a - b) - c_sd b */
    if (damper)
        Fx[iy * n + i_damp] += g->c_psi;
    /* co-rotating wheels (eq. 3.15-3.16) */
    double shaft_k = 0.0;
    if (shaft) {
        shaft_k = 2 * g->w / g->R_e;
        Fx[1 * n + i_shaft] += -shaft_k * g->c_a * sin(g->theta);
        Fx[2 * n + i_shaft] += shaft_k * g->c_a * cos(g->theta);
    }
    if (solve_mass(s.M, nd, Fx, n) != 0 || solve_mass(s.M, nd, Fu, nu) != 0) {
        model_gear_ss_release(out);
        return shimmy_errf(err, errlen, SHIMMY_ERR_NUMERIC, "the mass matrix is singular");
    }
    double *A = out->A, *B = out->B;
    for (size_t i = 0; i < nd; i++) {
        for (size_t j = 0; j < n; j++)
            A[i * n + j] = Fx[i * n + j];
        for (size_t j = 0; j < nu; j++)
            B[i * nu + j] = Fu[i * nu + j];
        A[(nd + i) * n + i] = 1.0; /* du/dt */
    }
    if (damper) {
        A[i_damp * n + nd + iy] = g->c_psi / g->k_sd;
        A[i_damp * n + i_damp] = -(g->c_psi + g->c_sd) / g->k_sd;
    }
    if (shaft) {
        const double sth = sin(g->theta), cth = cos(g->theta);
        const double om_dr = V / g->R_e * g->dre_ddelta;
        A[i_shaft * n + 1] = shaft_k * sth;           /* dphi_a */
        A[i_shaft * n + 2] = -shaft_k * cth;          /* dpsi_a */
        A[i_shaft * n + nd + 1] = shaft_k * cth * om_dr;
        A[i_shaft * n + nd + 2] = shaft_k * sth * om_dr;
    }
    /* tyre states: dx_t/dt = V A_t x_t + V B_t (alpha, phi) */
    for (size_t k = 0; k < nt; k++) {
        for (size_t j = 0; j < nt; j++)
            A[(it + k) * n + it + j] = V * ty.A[k * nt + j];
        for (size_t j = 0; j < n; j++)
            A[(it + k) * n + j] += V * (ty.B[k * 2] * ra[j] + ty.B[k * 2 + 1] * rp[j]);
    }
    /* outputs */
    double *C = out->C, *D = out->D;
    C[0 * n + nd + iy] = 1.0;
    C[1 * n + iy] = 1.0;
    for (size_t j = 0; j < n; j++) {
        C[2 * n + j] = rF[j];
        C[12 * n + j] = rM[j];
    }
    for (size_t i = 0; i < nd; i++) {
        C[3 * n + nd + i] = s.gy[i];
        C[4 * n + nd + i] = s.gp[i];
        C[5 * n + i] = s.gy[i];
        C[6 * n + i] = s.gp[i];
        C[7 * n + nd + i] = s.ga[i];
        C[8 * n + nd + i] = s.gr[i];
    }
    /* accelerations: rows of ddu = A[0..nd) x + B[0..nd) u */
    for (size_t i = 0; i < nd; i++)
        for (size_t j = 0; j < n; j++) {
            C[9 * n + j] += s.ga[i] * A[i * n + j];
            C[10 * n + j] += s.gp[i] * A[i * n + j];
            C[11 * n + j] += s.gr[i] * A[i * n + j];
        }
    for (size_t i = 0; i < nd; i++)
        for (size_t j = 0; j < nu; j++) {
            D[9 * nu + j] += s.ga[i] * B[i * nu + j];
            D[10 * nu + j] += s.gp[i] * B[i * nu + j];
            D[11 * nu + j] += s.gr[i] * B[i * nu + j];
        }
    return SHIMMY_OK;
}

shimmy_status model_gear_ports(const model_gear *g, double v_mps, int open_yaw_element,
                               model_gear_ss *out, char *err, size_t errlen)
{
    return model_gear_ss_build(g, v_mps, open_yaw_element ? MODEL_GEAR_OPEN_YAW_ELEMENT : 0u,
                                  out, err, errlen);
}
