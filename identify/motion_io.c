/*
 * motion_io.c - motion files (identify/motion.h, ident_motion_write/_read): CSV
 * with the settings in `# key: value` lines before the header, or MAT v5
 * with the columns, a `settings` struct and a `notes` cell. One table of
 * setting keys serves both formats, so that what is written reads back.
 */
#include <errno.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include <jansson.h>
#include <matio.h>

#include "common/numeric.h"
#include "identify/motion_internal.h"


typedef enum { K_TEXT, K_DOUBLE, K_SIZE, K_INT } key_kind;

typedef struct setting_key {
    const char *key;
    key_kind kind;
    size_t off, len; /* in ident_motion_settings; len for text */
} setting_key;

#define S_TEXT(k, f) {k, K_TEXT, offsetof(ident_motion_settings, f), \
                      sizeof(((ident_motion_settings *)0)->f)}
#define S_NUM(k, f, kind) {k, kind, offsetof(ident_motion_settings, f), 0}

static const setting_key keys[] = {
    S_TEXT("source", source),
    S_TEXT("layout_kind", layout_kind),
    S_TEXT("layout", layout),
    S_TEXT("sensors", sensors),
    S_NUM("condition", condition, K_DOUBLE),
    S_NUM("condition_worst", condition_worst, K_DOUBLE),
    S_NUM("n_patterns", n_patterns, K_SIZE),
    S_NUM("roll_observable", roll_observable, K_INT),
    S_NUM("loaded_radius_m", loaded_radius_m, K_DOUBLE),
    S_NUM("integrated", integrated, K_INT),
    S_NUM("highpass_hz", highpass_hz, K_DOUBLE),
    S_NUM("highpass_order", highpass_order, K_INT),
    S_NUM("unreliable_s", unreliable_s, K_DOUBLE),
    S_TEXT("padding", padding),
    S_NUM("max_bridge_s", max_bridge_s, K_DOUBLE),
    S_NUM("min_segment_s", min_segment_s, K_DOUBLE),
    S_TEXT("resampling", resampling),
    S_NUM("segments_lateral", n_segments[0], K_SIZE),
    S_NUM("segments_yaw", n_segments[1], K_SIZE),
    S_NUM("segments_roll", n_segments[2], K_SIZE),
    S_NUM("bridged_runs", n_bridged_runs, K_SIZE),
    S_NUM("bridged_samples", n_bridged_samples, K_SIZE),
    S_TEXT("speed", speed),
    S_TEXT("strut", strut),
    S_TEXT("wheels", wheels),
    S_TEXT("time_base", time_base),
    S_NUM("time_origin", time_origin, K_INT),
    S_NUM("time_origin_s", time_origin_s, K_DOUBLE),
};
#define N_KEYS (sizeof keys / sizeof keys[0])

static const char valid_doc[] =
    "1 lateral (y_axle valid), 2 yaw (psi), 4 roll (phi), 8 contact (y_c), 16 reliable "
    "(analyse these: y_c and psi valid, outside the unreliable ends), 32 bridged";

static double key_number(const ident_motion_settings *s, const setting_key *k)
{
    const char *p = (const char *)s + k->off;
    switch (k->kind) {
    case K_DOUBLE: return *(const double *)(const void *)p;
    case K_SIZE: return (double)*(const size_t *)(const void *)p;
    case K_INT: return (double)*(const int *)(const void *)p;
    default: return NAN;
    }
}

/* Sets a key from text (CSV) or a number (MAT); 0 on success. */
static int key_set(ident_motion_settings *s, const setting_key *k, const char *text,
                   double num, int from_text)
{
    char *p = (char *)s + k->off;
    if (k->kind == K_TEXT) {
        snprintf(p, k->len, "%s", text ? text : "");
        return 0;
    }
    double v = num;
    if (from_text) {
        char *end = NULL;
        errno = 0;
        v = strtod(text, &end);
        if (end == text || *end != '\0')
            return -1;
    }
    switch (k->kind) {
    case K_DOUBLE: *(double *)(void *)p = v; return 0;
    case K_SIZE:
        if (!(v >= 0 && v < 1e18) || v != floor(v))
            return -1;
        *(size_t *)(void *)p = (size_t)v;
        return 0;
    case K_INT:
        if (!(fabs(v) < 1e9) || v != floor(v))
            return -1;
        *(int *)(void *)p = (int)v;
        return 0;
    default: return -1;
    }
}

static int is_mat_path(const char *path)
{
    size_t n = strlen(path);
    return n > 4 && strcasecmp(path + n - 4, ".mat") == 0;
}

/* ------------------------------------------------------------------ CSV -- */

/* Text on one line (a line break would end the comment). */
static void put_text(FILE *fp, const char *s)
{
    for (; *s; s++)
        fputc(*s == '\n' || *s == '\r' ? ' ' : *s, fp);
}

static void put_num(FILE *fp, double v)
{
    char buf[40];
    if (isnan(v))
        fputs("NaN", fp);
    else
        fputs(shimmy_format_double(buf, sizeof buf, v), fp);
}

static shimmy_status write_csv(const ident_motion *m, const char *path, char *err,
                               size_t errlen)
{
    shimmy_afile af;
    shimmy_status st = shimmy_afile_open(&af, path, err, errlen);
    if (st != SHIMMY_OK)
        return st;
    FILE *fp = af.fp;
    fprintf(fp, "# shimmy motion file, version %s\n", SHIMMY_VERSION);
    fputs("# rate_hz: ", fp);
    put_num(fp, m->rate_hz);
    fputc('\n', fp);
    for (size_t k = 0; k < N_KEYS; k++) {
        fprintf(fp, "# %s: ", keys[k].key);
        if (keys[k].kind == K_TEXT)
            put_text(fp, (const char *)&m->settings + keys[k].off);
        else
            put_num(fp, key_number(&m->settings, &keys[k]));
        fputc('\n', fp);
    }
    fprintf(fp, "# valid_bits: %s\n", valid_doc);
    for (size_t i = 0; i < m->n_notes; i++) {
        fputs("# note: ", fp);
        put_text(fp, m->notes[i]);
        fputc('\n', fp);
    }
    fputs("time_s,y_axle_m,y_c_m,psi_deg,phi_deg,v_mps", fp);
    if (m->strut_m != NULL)
        fputs(",strut_deflection_m", fp);
    for (size_t k = 0; k < m->n_wheels; k++)
        fprintf(fp, ",wheel_%zu_hz", k + 1);
    fputs(",valid\n", fp);
    for (size_t i = 0; i < m->n; i++) {
        double row[7] = {m->t_s[i], m->y_axle_m[i], m->y_c_m[i],
                         m->psi_rad[i] * SHIMMY_DEG_PER_RAD, m->phi_rad[i] * SHIMMY_DEG_PER_RAD,
                         m->v_mps[i], m->strut_m ? m->strut_m[i] : NAN};
        for (int c = 0; c < 7; c++) {
            if (c == 6 && m->strut_m == NULL)
                break;
            if (c > 0)
                fputc(',', fp);
            put_num(fp, row[c]);
        }
        for (size_t k = 0; k < m->n_wheels; k++) {
            fputc(',', fp);
            put_num(fp, m->wheel_hz[k][i]);
        }
        fprintf(fp, ",%u\n", (unsigned)m->valid[i]);
    }
    if (ferror(fp)) {
        return shimmy_afile_fail(&af, err, errlen);
    }
    return shimmy_afile_commit(&af, err, errlen);
}

/* Columns of a motion CSV, in file order. */
enum { C_T, C_YA, C_YC, C_PSI, C_PHI, C_V, C_STRUT, C_VALID, C_W1,
       C_N = C_W1 + IDENT_MOTION_MAX_WHEELS };
static const char *const col_names[C_N] = {"time_s", "y_axle_m", "y_c_m", "psi_deg",
                                           "phi_deg", "v_mps", "strut_deflection_m", "valid",
                                           "wheel_1_hz", "wheel_2_hz", "wheel_3_hz",
                                           "wheel_4_hz"};

static shimmy_status grow(ident_motion *m, size_t *cap, int strut)
{
    size_t nc = *cap ? 2 * *cap : 4096;
    for (size_t k = 0; k < m->n_wheels; k++) {
        double *p = realloc(m->wheel_hz[k], nc * sizeof *p);
        if (p == NULL)
            return SHIMMY_ERR_NOMEM;
        m->wheel_hz[k] = p;
    }
    double **arr[] = {&m->t_s, &m->y_axle_m, &m->y_c_m, &m->psi_rad, &m->phi_rad, &m->v_mps,
                      &m->strut_m};
    for (int k = 0; k < 7; k++) {
        if (k == 6 && !strut)
            break;
        double *p = realloc(*arr[k], nc * sizeof *p);
        if (p == NULL)
            return SHIMMY_ERR_NOMEM;
        *arr[k] = p;
    }
    unsigned char *v = realloc(m->valid, nc);
    if (v == NULL)
        return SHIMMY_ERR_NOMEM;
    m->valid = v;
    *cap = nc;
    return SHIMMY_OK;
}

static int parse_cell(const char *s, double *v)
{
    if (*s == '\0' || strcasecmp(s, "nan") == 0) {
        *v = NAN;
        return 0;
    }
    char *end = NULL;
    *v = strtod(s, &end);
    return end == s || *end != '\0' ? -1 : 0;
}

static void chomp(char *s)
{
    size_t n = strlen(s);
    while (n > 0 && (s[n - 1] == '\n' || s[n - 1] == '\r'))
        s[--n] = '\0';
}

static shimmy_status read_csv(const char *path, ident_motion *m, char *err, size_t errlen)
{
    FILE *fp = strcmp(path, "-") == 0 ? stdin : fopen(path, "r");
    if (fp == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: cannot open: %s", path,
                           strerror(errno));
    char *line = NULL;
    size_t linecap = 0, lineno = 0, cap = 0;
    int map[C_N], ncols = 0, header = 0, strut = 0;
    shimmy_status st = SHIMMY_OK;
    double rate = NAN;
    while (st == SHIMMY_OK && getline(&line, &linecap, fp) >= 0) {
        lineno++;
        chomp(line);
        if (!header && line[0] == '#') {
            char *colon = strchr(line, ':');
            if (colon == NULL)
                continue;
            char *key = line + 1;
            while (*key == ' ')
                key++;
            *colon = '\0';
            char *val = colon + 1;
            if (*val == ' ')
                val++;
            if (strcmp(key, "note") == 0) {
                mo_note(m, "%s", val);
                continue;
            }
            if (strcmp(key, "rate_hz") == 0) {
                if (parse_cell(val, &rate) != 0)
                    st = shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                                     "%s:%zu: rate_hz '%s' is not a number", path, lineno,
                                     val);
                continue;
            }
            for (size_t k = 0; k < N_KEYS; k++)
                if (strcmp(key, keys[k].key) == 0 &&
                    key_set(&m->settings, &keys[k], val, 0, 1) != 0)
                    st = shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                                     "%s:%zu: setting %s: '%s' is not a valid number", path,
                                     lineno, key, val);
            continue; /* unknown keys: written by a newer version, ignored */
        }
        if (!header) {
            /* The header: every column known, the required ones present. */
            for (int c = 0; c < C_N; c++)
                map[c] = -1;
            char *save = line;
            for (char *tok = strsep(&save, ","); tok != NULL; tok = strsep(&save, ",")) {
                int c = 0;
                while (c < C_N && strcmp(tok, col_names[c]) != 0)
                    c++;
                if (c == C_N || map[c] >= 0) {
                    st = shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                                     "%s:%zu: column '%s' is %s (a motion file has %s, "
                                     "%s, %s, %s, %s, %s, [%s,] [wheel_1_hz, ...,] %s)",
                                     path, lineno, tok, c == C_N ? "unknown" : "repeated",
                                     col_names[0], col_names[1], col_names[2], col_names[3],
                                     col_names[4], col_names[5], col_names[6], col_names[7]);
                    break;
                }
                map[c] = ncols++;
            }
            for (int c = 0; c < C_W1 && st == SHIMMY_OK; c++)
                if (map[c] < 0 && c != C_STRUT)
                    st = shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                                     "%s:%zu: no column '%s': not a motion file", path,
                                     lineno, col_names[c]);
            strut = map[C_STRUT] >= 0;
            /* Wheels: wheel_1_hz .. wheel_k_hz without holes. */
            while (m->n_wheels < IDENT_MOTION_MAX_WHEELS && map[C_W1 + m->n_wheels] >= 0)
                m->n_wheels++;
            for (int c = C_W1 + (int)m->n_wheels; c < C_N && st == SHIMMY_OK; c++)
                if (map[c] >= 0)
                    st = shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                                     "%s:%zu: column '%s' without wheel_%zu_hz", path,
                                     lineno, col_names[c], m->n_wheels + 1);
            header = 1;
            continue;
        }
        if (line[0] == '\0')
            continue;
        if (m->n == cap && grow(m, &cap, strut) != SHIMMY_OK) {
            st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
            break;
        }
        double v[C_N];
        int got = 0;
        char *save = line;
        for (char *tok = strsep(&save, ","); tok != NULL; tok = strsep(&save, ",")) {
            if (got >= ncols) {
                got++;
                break;
            }
            int c = 0;
            while (map[c] != got)
                c++;
            if (parse_cell(tok, &v[c]) != 0) {
                st = shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                                 "%s:%zu: column %s: '%s' is not a number", path, lineno,
                                 col_names[c], tok);
                break;
            }
            got++;
        }
        if (st != SHIMMY_OK)
            break;
        if (got != ncols) {
            st = shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                             "%s:%zu: %d cells, expected %d", path, lineno, got, ncols);
            break;
        }
        if (!(v[C_VALID] >= 0 && v[C_VALID] <= 255 && v[C_VALID] == floor(v[C_VALID])) ||
            !isfinite(v[C_T])) {
            st = shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                             "%s:%zu: time_s must be finite and valid an integer in 0..255", path,
                             lineno);
            break;
        }
        size_t i = m->n++;
        m->t_s[i] = v[C_T];
        m->y_axle_m[i] = v[C_YA];
        m->y_c_m[i] = v[C_YC];
        m->psi_rad[i] = v[C_PSI] / SHIMMY_DEG_PER_RAD;
        m->phi_rad[i] = v[C_PHI] / SHIMMY_DEG_PER_RAD;
        m->v_mps[i] = v[C_V];
        if (strut)
            m->strut_m[i] = v[C_STRUT];
        for (size_t k = 0; k < m->n_wheels; k++)
            m->wheel_hz[k][i] = v[C_W1 + k];
        m->valid[i] = (unsigned char)v[C_VALID];
    }
    free(line);
    if (fp != stdin)
        fclose(fp);
    if (st == SHIMMY_OK && !header)
        st = shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT, "%s: no header line: not a motion "
                                                         "file", path);
    if (st == SHIMMY_OK && m->n < 2)
        st = shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT, "%s: fewer than 2 samples", path);
    if (st == SHIMMY_OK)
        m->rate_hz = isfinite(rate) ? rate : (double)(m->n - 1) / (m->t_s[m->n - 1] - m->t_s[0]);
    return st;
}

/* ------------------------------------------------------------------ MAT -- */

static int mat_put(mat_t *mat, const char *name, enum matio_classes cls,
                   enum matio_types type, size_t n, void *data)
{
    size_t dims[2] = {n, 1};
    matvar_t *v = Mat_VarCreate(name, cls, type, 2, dims, data, MAT_F_DONT_COPY_DATA);
    if (v == NULL)
        return -1;
    int rc = Mat_VarWrite(mat, v, MAT_COMPRESSION_NONE);
    Mat_VarFree(v);
    return rc;
}

static matvar_t *mat_text(const char *s)
{
    size_t dims[2] = {1, strlen(s)};
    return Mat_VarCreate(NULL, MAT_C_CHAR, MAT_T_UTF8, 2, dims, (void *)(uintptr_t)s, 0);
}

static matvar_t *mat_scalar(double v)
{
    size_t dims[2] = {1, 1};
    return Mat_VarCreate(NULL, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, &v, 0);
}

static int write_mat_settings(mat_t *mat, const ident_motion *m)
{
    const char *names[N_KEYS + 3];
    names[0] = "rate_hz";
    for (size_t k = 0; k < N_KEYS; k++)
        names[k + 1] = keys[k].key;
    names[N_KEYS + 1] = "valid_bits";
    names[N_KEYS + 2] = NULL;
    size_t dims[2] = {1, 1};
    matvar_t *s = Mat_VarCreateStruct2("settings", 2, dims, names);
    if (s == NULL)
        return -1;
    int bad = Mat_VarSetStructFieldByName(s, "rate_hz", 0, mat_scalar(m->rate_hz)) != NULL;
    for (size_t k = 0; k < N_KEYS; k++) {
        matvar_t *f = keys[k].kind == K_TEXT
                          ? mat_text((const char *)&m->settings + keys[k].off)
                          : mat_scalar(key_number(&m->settings, &keys[k]));
        bad |= f == NULL || Mat_VarSetStructFieldByName(s, keys[k].key, 0, f) != NULL;
    }
    bad |= Mat_VarSetStructFieldByName(s, "valid_bits", 0, mat_text(valid_doc)) != NULL;
    int rc = bad ? -1 : Mat_VarWrite(mat, s, MAT_COMPRESSION_NONE);
    Mat_VarFree(s);
    if (rc != 0)
        return -1;
    size_t cd[2] = {m->n_notes, 1};
    matvar_t *cell = Mat_VarCreate("notes", MAT_C_CELL, MAT_T_CELL, 2, cd, NULL, 0);
    if (cell == NULL)
        return -1;
    for (size_t i = 0; i < m->n_notes; i++)
        Mat_VarSetCell(cell, (int)i, mat_text(m->notes[i]));
    rc = Mat_VarWrite(mat, cell, MAT_COMPRESSION_NONE);
    Mat_VarFree(cell);
    return rc;
}

static shimmy_status write_mat(const ident_motion *m, const char *path, char *err,
                               size_t errlen)
{
    char *tmp = NULL;
    shimmy_status tst = shimmy_temp_path(path, &tmp, err, errlen);
    if (tst != SHIMMY_OK)
        return tst;
    char hdr[116];
    snprintf(hdr, sizeof hdr, "shimmy motion file, version %s", SHIMMY_VERSION);
    mat_t *mat = Mat_CreateVer(tmp, hdr, MAT_FT_MAT5);
    shimmy_status st = SHIMMY_OK;
    double *deg = malloc((m->n ? m->n : 1) * 2 * sizeof *deg);
    if (mat == NULL || deg == NULL)
        st = shimmy_errf(err, errlen, mat ? SHIMMY_ERR_NOMEM : SHIMMY_ERR_IO,
                         "%s: cannot create the MAT file", path);
    if (st == SHIMMY_OK) {
        for (size_t i = 0; i < m->n; i++) {
            deg[i] = m->psi_rad[i] * SHIMMY_DEG_PER_RAD;
            deg[m->n + i] = m->phi_rad[i] * SHIMMY_DEG_PER_RAD;
        }
        int rc = mat_put(mat, "time_s", MAT_C_DOUBLE, MAT_T_DOUBLE, m->n, m->t_s);
        rc |= mat_put(mat, "y_axle_m", MAT_C_DOUBLE, MAT_T_DOUBLE, m->n, m->y_axle_m);
        rc |= mat_put(mat, "y_c_m", MAT_C_DOUBLE, MAT_T_DOUBLE, m->n, m->y_c_m);
        rc |= mat_put(mat, "psi_deg", MAT_C_DOUBLE, MAT_T_DOUBLE, m->n, deg);
        rc |= mat_put(mat, "phi_deg", MAT_C_DOUBLE, MAT_T_DOUBLE, m->n, deg + m->n);
        rc |= mat_put(mat, "v_mps", MAT_C_DOUBLE, MAT_T_DOUBLE, m->n, m->v_mps);
        if (m->strut_m != NULL)
            rc |= mat_put(mat, "strut_deflection_m", MAT_C_DOUBLE, MAT_T_DOUBLE, m->n,
                          m->strut_m);
        for (size_t k = 0; k < m->n_wheels; k++) {
            char name[32];
            snprintf(name, sizeof name, "wheel_%zu_hz", k + 1);
            rc |= mat_put(mat, name, MAT_C_DOUBLE, MAT_T_DOUBLE, m->n, m->wheel_hz[k]);
        }
        rc |= mat_put(mat, "valid", MAT_C_UINT8, MAT_T_UINT8, m->n, m->valid);
        rc |= write_mat_settings(mat, m);
        if (rc != 0)
            st = shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: writing the MAT file failed",
                             path);
    }
    free(deg);
    if (mat != NULL && Mat_Close(mat) != 0 && st == SHIMMY_OK)
        st = shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: closing the MAT file failed", path);
    /* the variables above: 6 series, strut, wheels, valid, settings, notes */
    size_t expected = 9 + (m->strut_m != NULL) + m->n_wheels;
    if (st == SHIMMY_OK)
        st = ingest_mat_commit(tmp, path, expected, err, errlen);
    else
        remove(tmp);
    free(tmp);
    return st;
}

/* Text of a char variable (1- or 2-byte characters, ASCII kept). */
static void mat_get_text(matvar_t *v, char *buf, size_t len)
{
    buf[0] = '\0';
    if (v == NULL || v->class_type != MAT_C_CHAR || v->data == NULL || len == 0)
        return;
    size_t n = v->nbytes / (v->data_size > 0 ? (size_t)v->data_size : 1);
    if (n >= len)
        n = len - 1;
    for (size_t i = 0; i < n; i++) {
        unsigned c = v->data_size == 2 ? ((const unsigned short *)v->data)[i]
                                       : ((const unsigned char *)v->data)[i];
        buf[i] = c < 128 ? (char)c : '?';
    }
    buf[n] = '\0';
}

static double mat_get_scalar(matvar_t *v)
{
    if (v == NULL || v->class_type != MAT_C_DOUBLE || v->data == NULL ||
        v->nbytes < sizeof(double))
        return NAN;
    return *(const double *)v->data;
}

/* A column: n x 1 (or 1 x n) double, or uint8 for valid. */
static shimmy_status mat_column(mat_t *mat, const char *path, const char *name, int optional,
                                size_t *n, double **d, unsigned char **u, char *err,
                                size_t errlen)
{
    matvar_t *v = Mat_VarRead(mat, name);
    if (v == NULL) {
        if (optional)
            return SHIMMY_OK;
        return shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                           "%s: no variable '%s': not a motion file", path, name);
    }
    size_t len = v->rank == 2 && (v->dims[0] == 1 || v->dims[1] == 1)
                     ? v->dims[0] * v->dims[1]
                     : 0;
    int ok = len > 0 && (*n == 0 || len == *n) &&
             (u ? v->class_type == MAT_C_UINT8 : v->class_type == MAT_C_DOUBLE) &&
             v->data != NULL && !v->isComplex;
    if (!ok) {
        Mat_VarFree(v);
        return shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                           "%s: variable '%s' must be a real %s vector%s", path, name,
                           u ? "uint8" : "double", *n ? " as long as time_s" : "");
    }
    *n = len;
    size_t bytes = len * (u ? 1 : sizeof(double));
    void *dst = malloc(bytes);
    if (dst == NULL) {
        Mat_VarFree(v);
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    }
    memcpy(dst, v->data, bytes);
    Mat_VarFree(v);
    if (u)
        *u = dst;
    else
        *d = dst;
    return SHIMMY_OK;
}

static shimmy_status read_mat(const char *path, ident_motion *m, char *err, size_t errlen)
{
    mat_t *mat = Mat_Open(path, MAT_ACC_RDONLY);
    if (mat == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT, "%s: cannot open as a MAT file",
                           path);
    size_t n = 0;
    shimmy_status st = mat_column(mat, path, "time_s", 0, &n, &m->t_s, NULL, err, errlen);
    struct {
        const char *name;
        double **dst;
        int optional;
    } cols[] = {{"y_axle_m", &m->y_axle_m, 0}, {"y_c_m", &m->y_c_m, 0},
                {"psi_deg", &m->psi_rad, 0},   {"phi_deg", &m->phi_rad, 0},
                {"v_mps", &m->v_mps, 0},       {"strut_deflection_m", &m->strut_m, 1}};
    for (size_t c = 0; c < sizeof cols / sizeof cols[0] && st == SHIMMY_OK; c++)
        st = mat_column(mat, path, cols[c].name, cols[c].optional, &n, cols[c].dst, NULL, err,
                        errlen);
    if (st == SHIMMY_OK)
        st = mat_column(mat, path, "valid", 0, &n, NULL, &m->valid, err, errlen);
    while (st == SHIMMY_OK && m->n_wheels < IDENT_MOTION_MAX_WHEELS) {
        char name[32];
        snprintf(name, sizeof name, "wheel_%zu_hz", m->n_wheels + 1);
        st = mat_column(mat, path, name, 1, &n, &m->wheel_hz[m->n_wheels], NULL, err, errlen);
        if (st != SHIMMY_OK || m->wheel_hz[m->n_wheels] == NULL)
            break;
        m->n_wheels++;
    }
    if (st == SHIMMY_OK && n < 2)
        st = shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT, "%s: fewer than 2 samples", path);
    if (st == SHIMMY_OK) {
        m->n = n;
        for (size_t i = 0; i < n; i++) {
            m->psi_rad[i] /= SHIMMY_DEG_PER_RAD;
            m->phi_rad[i] /= SHIMMY_DEG_PER_RAD;
        }
        matvar_t *s = Mat_VarRead(mat, "settings");
        double rate = NAN;
        if (s != NULL && s->class_type == MAT_C_STRUCT) {
            rate = mat_get_scalar(Mat_VarGetStructFieldByName(s, "rate_hz", 0));
            for (size_t k = 0; k < N_KEYS; k++) {
                matvar_t *f = Mat_VarGetStructFieldByName(s, keys[k].key, 0);
                if (f == NULL)
                    continue;
                if (keys[k].kind == K_TEXT) {
                    char buf[IDENT_MOTION_TEXT];
                    mat_get_text(f, buf, sizeof buf);
                    key_set(&m->settings, &keys[k], buf, 0, 0);
                } else if (key_set(&m->settings, &keys[k], NULL, mat_get_scalar(f), 0) != 0)
                    st = shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT,
                                     "%s: settings.%s is not a valid number", path,
                                     keys[k].key);
            }
        }
        Mat_VarFree(s);
        matvar_t *notes = Mat_VarRead(mat, "notes");
        if (notes != NULL && notes->class_type == MAT_C_CELL) {
            size_t nn = notes->nbytes / (notes->data_size ? (size_t)notes->data_size : 1);
            for (size_t i = 0; i < nn; i++) {
                char buf[1024];
                mat_get_text(Mat_VarGetCell(notes, (int)i), buf, sizeof buf);
                mo_note(m, "%s", buf);
            }
        }
        Mat_VarFree(notes);
        m->rate_hz = isfinite(rate) ? rate : (double)(n - 1) / (m->t_s[n - 1] - m->t_s[0]);
    }
    Mat_Close(mat);
    return st;
}

/* ------------------------------------------------------------------ API -- */

shimmy_status ident_motion_write(const ident_motion *m, const char *path, char *err,
                                 size_t errlen)
{
    if (m->n == 0 || m->t_s == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "%s: the motion is empty", path);
    return is_mat_path(path) ? write_mat(m, path, err, errlen)
                             : write_csv(m, path, err, errlen);
}

static int looks_like_mat(const char *path)
{
    if (strcmp(path, "-") == 0)
        return 0;
    FILE *fp = fopen(path, "rb");
    if (fp == NULL)
        return is_mat_path(path);
    char head[20] = "";
    size_t n = fread(head, 1, sizeof head - 1, fp);
    fclose(fp);
    head[n] = '\0';
    return strncmp(head, "MATLAB", 6) == 0 || is_mat_path(path);
}

shimmy_status ident_motion_read(const char *path, ident_motion *out, char *err, size_t errlen)
{
    ident_motion_release(out);
    shimmy_status st = looks_like_mat(path) ? read_mat(path, out, err, errlen)
                                            : read_csv(path, out, err, errlen);
    if (st == SHIMMY_OK && out->notes_lost)
        st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "%s: out of memory", path);
    if (st == SHIMMY_OK && out->phi_rad == NULL)
        st = shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT, "%s: incomplete motion", path);
    if (st != SHIMMY_OK)
        ident_motion_release(out);
    else
        snprintf(out->file, sizeof out->file, "%s", path);
    return st;
}

json_t *ident_motion_settings_json(const ident_motion *m)
{
    int bad = 0;
    json_t *o = json_object();
    if (o == NULL)
        return NULL;
    for (size_t k = 0; k < N_KEYS; k++) {
        json_t *v;
        if (keys[k].kind == K_TEXT) {
            v = json_string((const char *)&m->settings + keys[k].off);
        } else {
            double x = key_number(&m->settings, &keys[k]);
            v = isfinite(x) ? json_real(x) : json_null();
        }
        bad |= json_object_set_new(o, keys[k].key, v);
    }
    json_t *notes = json_array();
    for (size_t i = 0; i < m->n_notes; i++)
        bad |= json_array_append_new(notes, json_string(m->notes[i]));
    bad |= json_object_set_new(o, "notes", notes);
    if (bad) {
        json_decref(o);
        return NULL;
    }
    return o;
}

int ident_motion_file_detect(const char *path)
{
    /* Both formats carry the marker near the start: the CSV's first comment
     * line, the MAT-file's 116-byte descriptive header text. */
    static const char marker[] = "shimmy motion file";
    FILE *fp = fopen(path, "rb");
    if (fp == NULL)
        return 0;
    char head[128];
    size_t n = fread(head, 1, sizeof head, fp);
    fclose(fp);
    for (size_t i = 0; i + sizeof marker - 1 <= n; i++)
        if (memcmp(head + i, marker, sizeof marker - 1) == 0)
            return 1;
    return 0;
}
