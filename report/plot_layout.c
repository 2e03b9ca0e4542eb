/*
 * plot_layout.c - the sensor layout of a gear file: plan and side view of
 * the gear frame (x forward, y left, z up; origin at the wheel-axle centre)
 * with the wheels, axle and strut, and every sensor's position and axis
 * (report.h, report_layout). What a reader checks a gear file against: a
 * y axis in aircraft body axes (y to the right), a reversed sensor or a
 * position in mm shows at once.
 */
#include "report/report_internal.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <plplot.h>

#define MAX_SENSORS 64

shimmy_status rp_check_layout(const report_layout *l, char *err, size_t errlen)
{
    if (l == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "layout figure: no description");
    if (rp_check_text("layout figure: title", l->title, 0, err, errlen))
        return SHIMMY_ERR_INVALID;
    if (l->nsensors > MAX_SENSORS || (l->nsensors > 0 && l->sensors == NULL))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "layout figure: %zu sensors (expected 0 to %d)", l->nsensors,
                           MAX_SENSORS);
    if (!(l->wheel_radius_m > 0) || !isfinite(l->wheel_radius_m))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "layout figure: wheel radius %g m (expected > 0)", l->wheel_radius_m);
    for (size_t i = 0; i < l->nsensors; i++) {
        const report_layout_sensor *s = &l->sensors[i];
        char what[48];
        snprintf(what, sizeof what, "layout figure: sensor %zu name", i + 1);
        if (rp_check_text(what, s->name, 1, err, errlen))
            return SHIMMY_ERR_INVALID;
        for (int k = 0; k < 3; k++)
            if (!isfinite(s->position_m[k]) || !isfinite(s->axis[k]))
                return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                                   "layout figure: sensor '%s': position or axis not finite",
                                   s->name);
    }
    return SHIMMY_OK;
}

/* One view: horizontal coordinate h (index ih of the gear frame), vertical v
 * (index iv); out-of-plane axis index io and the sign that points at the
 * viewer (+z from above, +y from the left). */
typedef struct view {
    const char *title, *hlab, *vlab;
    int ih, iv, io;
    double h0, h1, v0, v1; /* world window (m) */
} view;

static void arrow(double x0, double y0, double dx, double dy, double head)
{
    double x1 = x0 + dx, y1 = y0 + dy, len = hypot(dx, dy);
    pljoin(x0, y0, x1, y1);
    if (!(len > 0))
        return;
    double ux = dx / len, uy = dy / len;
    PLFLT hx[3] = {x1, x1 - head * ux + 0.45 * head * uy, x1 - head * ux - 0.45 * head * uy};
    PLFLT hy[3] = {y1, y1 - head * uy - 0.45 * head * ux, y1 - head * uy + 0.45 * head * ux};
    plfill(3, hx, hy);
}

static void circle(double xc, double yc, double r, int n)
{
    PLFLT x[65], y[65];
    if (n > 64)
        n = 64;
    for (int i = 0; i <= n; i++) {
        double t = 2.0 * M_PI * i / n;
        x[i] = xc + r * cos(t);
        y[i] = yc + r * sin(t);
    }
    plline(n + 1, x, y);
}

static void box_rect(double x0, double x1, double y0, double y1)
{
    PLFLT x[5] = {x0, x1, x1, x0, x0}, y[5] = {y0, y0, y1, y1, y0};
    plline(5, x, y);
}

static void draw_view(const report_layout *l, const view *v, rp_ctx *c, double vx0,
                      double vx1, double vy0, double vy1)
{
    /* equal scales: widen the world window to the viewport's aspect */
    double hw = v->h1 - v->h0, vh = v->v1 - v->v0;
    double aspect = (vx1 - vx0) / (vy1 - vy0);
    double h0 = v->h0, h1 = v->h1, v0 = v->v0, v1 = v->v1;
    if (hw / vh < aspect) {
        double grow = vh * aspect - hw;
        h0 -= grow / 2;
        h1 += grow / 2;
    } else {
        double grow = hw / aspect - vh;
        v0 -= grow / 2;
        v1 += grow / 2;
    }
    rp_viewport(c, vx0, vx1, vy0, vy1);
    plwind(h0, h1, v0, v1);
    plcol0(RP_GRID);
    rp_width(c, 0.4);
    plbox("g", 0.0, 0, "g", 0.0, 0);
    double span = fmax(h1 - h0, v1 - v0), R = l->wheel_radius_m;
    /* wheels, axle, strut */
    plcol0(RP_GREY);
    rp_width(c, 1.0);
    int two = isfinite(l->half_track_m) && l->half_track_m > 0;
    double yw[2] = {two ? l->half_track_m : 0.0, two ? -l->half_track_m : 0.0};
    double tw = 0.35 * R;
    if (v->iv == 1) { /* plan view: wheels as rectangles, the axle as a line */
        for (int k = 0; k < (two ? 2 : 1); k++)
            box_rect(-R, R, yw[k] - tw / 2, yw[k] + tw / 2);
        if (two)
            pljoin(0.0, -l->half_track_m, 0.0, l->half_track_m);
        circle(0.0, 0.0, 0.04 * span, 24); /* the strut, seen from above */
    } else {         /* side view: the wheel, the ground, the strut */
        circle(0.0, 0.0, R, 48);
        pljoin(h0, -R, h1, -R);
        rp_width(c, 2.0);
        pljoin(0.0, 0.0, 0.0, v1 - 0.05 * (v1 - v0));
        rp_width(c, 1.0);
    }
    /* the frame's own axes at the origin */
    plcol0(RP_BLACK);
    rp_width(c, 0.8);
    double L = 0.18 * span, head = 0.035 * span;
    arrow(0.0, 0.0, L, 0.0, head);
    arrow(0.0, 0.0, 0.0, L, head);
    rp_charsize(c, 0.85);
    rp_ptex(L + 0.02 * span, 0.0, 1.0, 0.0, 0.0, v->hlab);
    rp_ptex(0.02 * span, L + 0.02 * span, 1.0, 0.0, 0.0, v->vlab);
    /* sensors */
    for (size_t i = 0; i < l->nsensors; i++) {
        const report_layout_sensor *s = &l->sensors[i];
        int st = (int)(i % RP_NSTYLES);
        plcol0(RP_STYLE0 + st);
        double x = s->rotational ? 0.0 : s->position_m[v->ih];
        double y = s->rotational ? 0.0 : s->position_m[v->iv];
        double ax = s->axis[v->ih], ay = s->axis[v->iv], ao = s->axis[v->io];
        rp_width(c, 1.4);
        PLFLT px = x, py = y;
        plpoin(1, &px, &py, 17);
        if (hypot(ax, ay) > 0.2)
            arrow(x, y, 0.8 * L * ax, 0.8 * L * ay, head);
        if (fabs(ao) > 0.2) {
            /* out of the view plane: towards the viewer a dot in a circle,
             * away from the viewer a cross in a circle */
            double r = 0.03 * span;
            circle(x, y, r, 20);
            if (ao > 0) {
                PLFLT cx = x, cy = y;
                plpoin(1, &cx, &cy, 17);
            } else {
                pljoin(x - 0.7 * r, y - 0.7 * r, x + 0.7 * r, y + 0.7 * r);
                pljoin(x - 0.7 * r, y + 0.7 * r, x + 0.7 * r, y - 0.7 * r);
            }
        }
        rp_charsize(c, 0.75);
        /* names of sensors at the same point are stacked */
        size_t same = 0;
        for (size_t k = 0; k < i; k++) {
            const report_layout_sensor *o = &l->sensors[k];
            double ox = o->rotational ? 0.0 : o->position_m[v->ih];
            double oy = o->rotational ? 0.0 : o->position_m[v->iv];
            same += fabs(ox - x) < 1e-3 * span && fabs(oy - y) < 1e-3 * span;
        }
        rp_ptex(x + 0.03 * span, y - 0.045 * span - 0.05 * span * (double)same, 1.0, 0.0, 0.0,
                s->name);
    }
    plcol0(RP_BLACK);
    rp_width(c, 0.75);
    rp_charsize(c, 1.0);
    plbox("bcnst", 0.0, 0, "bcnstv", 0.0, 0);
    rp_mtex("t", 1.0, 0.5, 0.5, v->title);
    rp_mtex("b", 3.2, 0.5, 0.5, v->ih == 0 ? "x (m), forward" : "");
    rp_mtex("l", 3.4, 0.5, 0.5, v->iv == 1 ? "y (m), left" : "z (m), up");
}

shimmy_status rp_draw_layout(const report_layout *l, rp_ctx *c)
{
    const double W = c->w_mm, H = c->h_mm;
    /* world extent: every sensor, the wheels, some of the strut */
    double R = l->wheel_radius_m;
    double lo[3] = {-R, -R, -R}, hi[3] = {R, R, R};
    if (isfinite(l->half_track_m)) {
        lo[1] = fmin(lo[1], -l->half_track_m - 0.3 * R);
        hi[1] = fmax(hi[1], l->half_track_m + 0.3 * R);
    }
    hi[2] = fmax(hi[2], 1.5 * R);
    for (size_t i = 0; i < l->nsensors; i++)
        for (int k = 0; k < 3; k++) {
            lo[k] = fmin(lo[k], l->sensors[i].position_m[k]);
            hi[k] = fmax(hi[k], l->sensors[i].position_m[k]);
        }
    for (int k = 0; k < 3; k++) {
        double pad = 0.15 * (hi[k] - lo[k]);
        lo[k] -= pad;
        hi[k] += pad;
    }
    double title_h = l->title != NULL && l->title[0] != '\0' ? 9.0 : 2.0;
    view plan = {"plan view (from above)", "x", "y", 0, 1, 2, lo[0], hi[0], lo[1], hi[1]};
    view side = {"side view (from the left)", "x", "z", 0, 2, 1, lo[0], hi[0], lo[2], hi[2]};
    double mid = 0.5 * W;
    draw_view(l, &plan, c, 16.0, mid - 6.0, 14.0, H - title_h - 6.0);
    draw_view(l, &side, c, mid + 14.0, W - 4.0, 14.0, H - title_h - 6.0);
    if (l->title != NULL && l->title[0] != '\0') {
        rp_viewport(c, 0.0, W, H - title_h, H);
        plwind(0.0, 1.0, 0.0, 1.0);
        rp_charsize(c, 1.1);
        plcol0(RP_BLACK);
        rp_ptex(0.5, 0.4, 1.0, 0.0, 0.5, l->title);
        rp_charsize(c, 1.0);
    }
    return SHIMMY_OK;
}

void report_layout_from_gear(const ingest_gear *gear, report_layout_sensor *sensors,
                             report_layout *out)
{
    memset(out, 0, sizeof *out);
    out->sensors = sensors;
    out->wheel_radius_m = gear->loaded_radius_m > 0 ? gear->loaded_radius_m : 0.5;
    out->half_track_m = NAN;
    int any_acc = 0;
    for (size_t i = 0; i < gear->n_channels; i++)
        any_acc |= gear->channels[i].role == INGEST_ROLE_ACCELERATION;
    double track = 0.0;
    for (size_t i = 0; i < gear->n_channels && out->nsensors < MAX_SENSORS; i++) {
        const ingest_gear_channel *gc = &gear->channels[i];
        int use = any_acc ? gc->role == INGEST_ROLE_ACCELERATION
                          : gc->role == INGEST_ROLE_DISPLACEMENT || gc->role == INGEST_ROLE_ANGLE;
        if (!use || !gc->has_axis)
            continue;
        report_layout_sensor *s = &sensors[out->nsensors++];
        s->name = gc->name;
        for (int k = 0; k < 3; k++) {
            s->position_m[k] = gc->has_position ? gc->position_m[k] : 0.0;
            s->axis[k] = gc->axis[k];
        }
        s->rotational = gc->role == INGEST_ROLE_ANGLE;
        if (gc->has_position && fabs(gc->position_m[2]) < 0.05 && fabs(gc->position_m[0]) < 0.05)
            track = fmax(track, fabs(gc->position_m[1]));
    }
    if (track > 0.05)
        out->half_track_m = track;
}
