/*
 * char_csv.c - the characteristics table as CSV (DESIGN.md section 7): one
 * row per window, the section 7 columns in order, W_<model> per tyre model,
 * then this stage's own columns. Angles in degrees; NaN as an empty cell.
 */
#include <math.h>
#include <stdio.h>

#include "identify/char_internal.h"

static void num(FILE *fp, double v)
{
    if (isfinite(v))
        fprintf(fp, ",%.10g", v);
    else
        fputc(',', fp);
}

shimmy_status ident_char_write_csv_stream(const ident_char_result *r, FILE *fp)
{
    fputs("t_start_s,t_end_s,t_mid_s,f_hz,v_mps,lambda_m,a_m,lambda_over_a,amp_y_m,"
          "amp_psi_deg,eta_m,eta_over_a,xi_deg,growth_per_s,damping_ratio",
          fp);
    for (int m = 0; m < MODEL_TYRE_N_MODELS; m++)
        fprintf(fp, ",W_%s", model_tyre_model_name((model_tyre_model)m));
    fputs(",f_stderr_hz,eta_stderr_m,xi_stderr_deg,growth_stderr_per_s,"
          "amp_psi_stderr_deg,r2_y,r2_psi,r2,f_start_hz",
          fp);
    for (size_t k = 0; k < r->n_wheels; k++)
        fprintf(fp, ",wheel_%zu_hz", k + 1);
    fputs(",locked_harmonic,fit_ok,present,usable,reason,event\n", fp);
    for (size_t i = 0; i < r->n_windows; i++) {
        const ident_char_window *w = &r->windows[i];
        fprintf(fp, "%.10g", w->t_start_s);
        double cols[] = {w->t_end_s,      w->t_mid_s,      w->f_hz,
                         w->v_mps,        w->lambda_m,     w->a_m,
                         w->lambda_over_a, w->amp_y_m,     w->amp_psi_rad * SHIMMY_DEG_PER_RAD,
                         w->eta_m,        w->eta_over_a,   w->xi_deg,
                         w->growth_per_s, w->damping_ratio};
        for (size_t c = 0; c < sizeof cols / sizeof cols[0]; c++)
            num(fp, cols[c]);
        for (int m = 0; m < MODEL_TYRE_N_MODELS; m++)
            num(fp, w->w_over_a[m]);
        double extra[] = {w->f_se_hz, w->eta_se_m, w->xi_se_deg, w->growth_se_per_s,
                          w->amp_psi_se_rad * SHIMMY_DEG_PER_RAD, w->r2_y, w->r2_psi, w->r2,
                          w->f0_hz};
        for (size_t c = 0; c < sizeof extra / sizeof extra[0]; c++)
            num(fp, extra[c]);
        for (size_t k = 0; k < r->n_wheels; k++)
            num(fp, w->wheel_hz[k]);
        char txt[128];
        ident_char_reason_text(w->reasons, txt, sizeof txt);
        fprintf(fp, ",%d,%d,%d,%d,%s,", w->locked_harmonic, w->fit_ok, w->present, w->usable,
                txt);
        if (w->event >= 0)
            fprintf(fp, "%ld", w->event + 1);
        fputc('\n', fp);
    }
    return ferror(fp) ? SHIMMY_ERR_IO : SHIMMY_OK;
}

shimmy_status ident_char_write_csv(const ident_char_result *r, const char *path,
                                   char *err, size_t errlen)
{
    shimmy_afile af;
    shimmy_status st = shimmy_afile_open(&af, path, err, errlen);
    if (st)
        return st;
    if (ident_char_write_csv_stream(r, af.fp)) {
        return shimmy_afile_fail(&af, err, errlen);
    }
    return shimmy_afile_commit(&af, err, errlen);
}
