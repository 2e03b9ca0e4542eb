/*
 * common/params.h - one parameter, one row (EXAMPLES.md section 3): a table
 * per parameter set gives each field's name, unit, valid range, default
 * (the struct's _init), help text and how it is shown, once. Validation,
 * the JSON settings, the report's settings list and the command-line
 * options all read the same row, so their ranges cannot drift apart.
 *
 * Contents: shimmy_param (a row), shimmy_param_check (every row of a
 * table), shimmy_param_get / _set (in shown units), shimmy_param_parse
 * (text, e.g. an option's value, checked against the row's range),
 * shimmy_param_range_text, shimmy_param_find.
 */
#ifndef SHIMMY_COMMON_PARAMS_H
#define SHIMMY_COMMON_PARAMS_H

#include <stddef.h>

#include "common/common.h"

typedef enum shimmy_param_type {
    SHIMMY_P_DOUBLE = 0, /* double */
    SHIMMY_P_SIZE,       /* size_t (whole numbers) */
    SHIMMY_P_INT         /* int (whole numbers) */
} shimmy_param_type;

/* Row flags. */
enum {
    SHIMMY_P_LO_OPEN = 1u, /* value > lo (else >= lo) */
    SHIMMY_P_HI_OPEN = 2u, /* value < hi (else <= hi) */
    SHIMMY_P_NAN_OK = 4u,  /* NAN means "not given" (checked only when given) */
    SHIMMY_P_OPTION = 8u   /* also a command-line option --<key with '-'> */
};

typedef struct shimmy_param {
    const char *key;  /* settings key, as in the JSON summary ("min_amp_psi_deg");
                         the option is --key with '_' as '-' */
    const char *unit; /* unit of the shown value: "Hz", "s", "deg", "" (none) */
    shimmy_param_type type;
    size_t offset;    /* of the field in its struct (offsetof) */
    double lo, hi;    /* valid range of the shown value (-INFINITY, INFINITY:
                         unbounded; a double must always be finite) */
    unsigned flags;   /* SHIMMY_P_* */
    double scale;     /* stored = shown x scale (deg shown, rad stored:
                         pi / 180); 0 means 1 */
    const char *help; /* one line: what it is */
} shimmy_param;

/* The value of row p in obj, in shown units (the field divided by scale). */
double shimmy_param_get(const shimmy_param *p, const void *obj);
/* Stores a shown value v into obj (no range check). */
void shimmy_param_set(const shimmy_param *p, void *obj, double v);

/* "[1, 100]", "> 0", "(0, 0.5)", ">= 0", "any finite value" into buf
 * (always NUL-terminated). */
void shimmy_param_range_text(const shimmy_param *p, char *buf, size_t len);

/* 1 when the shown value v is valid for row p (whole for SIZE and INT). */
int shimmy_param_valid(const shimmy_param *p, double v);

/*
 * Checks every row of table t (n rows) in obj. Fails with
 * SHIMMY_ERR_INVALID on the first bad value: "<what>: <key> = <value>
 * <unit>: must be <range> (<help>)", what naming the parameter set.
 */
shimmy_status shimmy_param_check(const shimmy_param *t, size_t n, const void *obj,
                                 const char *what, char *err, size_t errlen);

/*
 * Parses text (a whole number for SIZE and INT, a finite number for DOUBLE)
 * into row p of obj when it is in range. Fails with SHIMMY_ERR_INVALID:
 * "'<text>' is not a number" or "<text> <unit>: must be <range> (<help>)";
 * obj is unchanged then.
 */
shimmy_status shimmy_param_parse(const shimmy_param *p, void *obj, const char *text, char *err,
                                 size_t errlen);

/* The row with this key (or, with dashes, this option name without the
 * leading "--"), NULL when none. */
const shimmy_param *shimmy_param_find(const shimmy_param *t, size_t n, const char *key);

#endif /* SHIMMY_COMMON_PARAMS_H */
