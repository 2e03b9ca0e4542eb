/*
 * identify/layout.h - which rigid-body motions of the axle a set of sensors
 * observes (the design matrix of the sensor layout and its solve matrix).
 *
 * Contents: the unknowns (IDENT_X .. IDENT_YAW), ident_sensor,
 * ident_layout_analyse (sensors given as numbers), ident_layout_from_gear
 * (the channels of a gear file), ident_layout_describe (one sentence).
 *
 * Ownership: ident_layout is caller-owned (ident_layout_init / _release).
 */
#ifndef SHIMMY_IDENTIFY_LAYOUT_H
#define SHIMMY_IDENTIFY_LAYOUT_H

#include <stddef.h>

#include "common/common.h"
#include "ingest/ingest.h"

/*
 * Which rigid-body motions of the axle a set of sensors observes.
 *
 * Model (DESIGN.md section 3, gear frame: origin at the axle centre, x
 * forward, y left, z up): an accelerometer at position r with unit axis n
 * reads
 *     n . (a + alpha x r) = [n, r x n] . (a_x, a_y, a_z, alpha_x, alpha_y, alpha_z)
 * (gravity and centripetal terms neglected: small motions). A displacement
 * sensor reads the same row with displacements and small angles; an angle
 * sensor (rotational) reads [0, n] . (d, theta).
 *
 * The unknowns are, in this order, translation along x, y, z and rotation
 * about x (roll), y (pitch), z (yaw). Lateral translation and yaw are
 * required (the shimmy motion); the others are included greedily, in the
 * order longitudinal (x), roll, pitch, vertical (z), when the stacked design
 * matrix keeps full column rank with them (condition number <= max_condition).
 * The unknowns left out are assumed zero. Example: the layout of thesis
 * section 6.1 (jacking dome with x and y accelerometers above and ahead of
 * the axle, x accelerometers at both wheel centres) solves a_x, a_y, pitch
 * and yaw; roll is assumed zero and y_c = y_axle, as the thesis does.
 */

enum {
    IDENT_X = 0,     /* longitudinal translation (a_x or d_x) */
    IDENT_Y = 1,     /* lateral translation */
    IDENT_Z = 2,     /* vertical translation */
    IDENT_ROLL = 3,  /* rotation about x */
    IDENT_PITCH = 4, /* rotation about y */
    IDENT_YAW = 5,   /* rotation about z */
    IDENT_N_UNKNOWNS = 6
};

typedef enum ident_layout_kind {
    IDENT_LAYOUT_ACCELERATION = 0, /* accelerometers: a and alpha */
    IDENT_LAYOUT_DISPLACEMENT      /* displacement and angle sensors: d and theta */
} ident_layout_kind;

/* Short name of an unknown: "a_x", "a_y", "a_z", "roll", "pitch", "yaw" for
 * accelerations; "x", "y", "z", "roll", "pitch", "yaw" for displacements. */
const char *ident_unknown_name(ident_layout_kind kind, int unknown);

typedef struct ident_sensor {
    double position_m[3]; /* gear frame (m), finite; unused when rotational */
    double axis[3];       /* sensing direction, unit vector (|n|^2 within 1e-9
                             of 1), gear frame */
    int rotational;       /* 0: translation sensor (row [n, r x n]);
                             1: rotation sensor (row [0, n]) */
} ident_sensor;

typedef struct ident_layout_params {
    double max_condition; /* largest accepted 2-norm condition number of the
                             design matrix on the solved unknowns (metres
                             for the rotation columns); >= 1, default 1e6 */
} ident_layout_params;

void ident_layout_params_init(ident_layout_params *p);

/* Caller-owned result (ident_layout_init / ident_layout_release). */
typedef struct ident_layout {
    ident_layout_kind kind;
    size_t n_sensors;
    double *design;     /* n_sensors x 6, row-major: row i = [n, r x n] of
                           sensor i (owned) */
    size_t n_solved;
    int solved[IDENT_N_UNKNOWNS];    /* the solved unknowns (IDENT_*), in
                                        unknown order; n_solved entries */
    int is_solved[IDENT_N_UNKNOWNS]; /* 1 when unknown k is solved */
    double *solve;      /* n_solved x n_sensors, row-major: the least-squares
                           solve matrix (pseudo-inverse of the design columns
                           of the solved unknowns): unknowns = solve * readings
                           (owned) */
    double condition;   /* condition number of those design columns */
    size_t *gear_channel; /* for ident_layout_from_gear: index into
                             gear->channels of sensor i (owned); else NULL */
} ident_layout;

void ident_layout_init(ident_layout *layout);
void ident_layout_release(ident_layout *layout);

/*
 * Analyses a layout of n sensors. p may be NULL (defaults). out must be
 * initialised; it is released first. When lateral translation or yaw is not
 * observable: SHIMMY_ERR_INVALID with a message naming what is missing
 * ("yaw is not observable: needs two longitudinal accelerometers at
 * different lateral positions, or two lateral accelerometers at different
 * longitudinal positions"); out is left empty.
 */
shimmy_status ident_layout_analyse(const ident_sensor *sensors, size_t n,
                                   ident_layout_kind kind,
                                   const ident_layout_params *p, ident_layout *out,
                                   char *err, size_t errlen);

/*
 * The same for the channels of a gear file: kind ACCELERATION uses its
 * acceleration channels, DISPLACEMENT its displacement channels and (as
 * rotation sensors) its angle channels. Errors are prefixed with the gear
 * file and list the sensors used. out->gear_channel maps sensors to gear
 * channels.
 */
shimmy_status ident_layout_from_gear(const ingest_gear *gear, ident_layout_kind kind,
                                     const ident_layout_params *p, ident_layout *out,
                                     char *err, size_t errlen);

/* One sentence: "solved a_x, a_y, pitch, yaw; assumed zero: a_z, roll
 * (so y_c = y_axle)". Always NUL-terminated (truncated to len). */
void ident_layout_describe(const ident_layout *layout, char *buf, size_t len);

#endif /* SHIMMY_IDENTIFY_LAYOUT_H */
