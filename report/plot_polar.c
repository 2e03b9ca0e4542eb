/*
 * plot_polar.c - the stability-circle plot (figure 2.15): the polar plane
 * (x_p, y_p) / a = eta/a (cos xi, sin xi) (eq. 2.21) with W = 0 circles
 * (eq. 2.24/2.25 for the straight tangent model; any linear tyre model gives
 * a circle), the unstable side (W > 0) shaded, measured points coloured by
 * time, and a text box (the verdict). Equal scales: circles are round.
 */
#include "report/report_internal.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <plplot.h>
#include "common/numeric.h"

#define NSEG 240             /* polygon segments per circle */
#define MAX_TEXT 2000        /* bytes of the box text */
#define RIGHT_COLUMN_MM 54.0 /* legend, text box and colour bar (at most 38 % of the width) */

static const double pi = 3.14159265358979323846;

shimmy_status rp_check_polar(const report_polar *p, char *err, size_t errlen)
{
    if (p == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "polar plot: no description");
    if (rp_check_text("polar plot: title", p->title, 0, err, errlen) ||
        rp_check_text("polar plot: points label", p->points_label, 0, err, errlen) ||
        rp_check_text("polar plot: second points label", p->points2_label, 0, err, errlen))
        return SHIMMY_ERR_INVALID;
    if (p->npoints2 > 0 && (p->eta2_over_a == NULL || p->xi2_deg == NULL))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "polar plot: %zu second points but no eta/a or xi arrays",
                           p->npoints2);
    for (size_t i = 0; i < p->npoints2; i++)
        if (isfinite(p->eta2_over_a[i]) && p->eta2_over_a[i] < 0.0)
            return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                               "polar plot: second point %zu: eta/a = %g is negative", i + 1,
                               p->eta2_over_a[i]);
    if (p->ncircles + p->npoints + p->npoints2 == 0)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "polar plot: nothing to draw (no circles, no points)");
    if (p->ncircles > 0 && p->circles == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "polar plot: circles missing");
    if (p->ncircles > RP_MAX_LEGEND - 1)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "polar plot: %zu circles (at most %d)", p->ncircles,
                           RP_MAX_LEGEND - 1);
    for (size_t i = 0; i < p->ncircles; i++) {
        const report_circle *cc = &p->circles[i];
        if (!(isfinite(cc->xc) && isfinite(cc->yc) && isfinite(cc->r) && cc->r > 0.0))
            return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                               "polar plot: circle %zu: centre (%g, %g) radius %g "
                               "(finite, radius > 0 expected)",
                               i + 1, cc->xc, cc->yc, cc->r);
        char what[48];
        snprintf(what, sizeof what, "polar plot: circle %zu: label", i + 1);
        if (rp_check_text(what, cc->label, 0, err, errlen))
            return SHIMMY_ERR_INVALID;
    }
    if (p->npoints > 0) {
        if (p->eta_over_a == NULL || p->xi_deg == NULL)
            return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                               "polar plot: %zu points but no eta/a or xi arrays", p->npoints);
        size_t finite = 0;
        for (size_t i = 0; i < p->npoints; i++) {
            if (isfinite(p->eta_over_a[i]) && p->eta_over_a[i] < 0.0)
                return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                                   "polar plot: point %zu: eta/a = %g is negative", i + 1,
                                   p->eta_over_a[i]);
            finite += isfinite(p->eta_over_a[i]) && isfinite(p->xi_deg[i]);
        }
        if (finite == 0 && p->ncircles == 0)
            return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                               "polar plot: no finite point (all %zu are NaN) and no circle",
                               p->npoints);
    }
    if (p->group != NULL) {
        if (p->ngroups < 1 || p->ngroups > 12 || p->group_labels == NULL)
            return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                               "polar plot: %zu groups (1..12, with labels)", p->ngroups);
        for (size_t g = 0; g < p->ngroups; g++) {
            char what[48];
            snprintf(what, sizeof what, "polar plot: group %zu: label", g + 1);
            if (rp_check_text(what, p->group_labels[g], 1, err, errlen))
                return SHIMMY_ERR_INVALID;
        }
    }
    if (p->text != NULL) {
        size_t len = strlen(p->text);
        if (len > MAX_TEXT)
            return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                               "polar plot: text is %zu bytes (at most %d)", len, MAX_TEXT);
    }
    return SHIMMY_OK;
}

/* Distance from the origin to the window boundary along angle th (the
 * origin is inside the window). */
static double ray_length(double th, double xlo, double xhi, double ylo, double yhi)
{
    double cx = cos(th), sy = sin(th), best = HUGE_VAL;
    if (cx > 1e-12)
        best = fmin(best, xhi / cx);
    if (cx < -1e-12)
        best = fmin(best, xlo / cx);
    if (sy > 1e-12)
        best = fmin(best, yhi / sy);
    if (sy < -1e-12)
        best = fmin(best, ylo / sy);
    return best;
}

static void circle_points(double xc, double yc, double r, int reverse, double *x, double *y)
{
    for (int i = 0; i <= NSEG; i++) {
        double th = 2.0 * pi * (double)(reverse ? NSEG - i : i) / NSEG;
        x[i] = xc + r * cos(th);
        y[i] = yc + r * sin(th);
    }
}

/* Word-wraps text into lines of at most width characters; returns the count. */
static int wrap(const char *text, int width, char lines[][160], int maxlines)
{
    int n = 0;
    const char *p = text;
    while (p != NULL && *p != '\0' && n < maxlines) {
        const char *nl = strchr(p, '\n');
        size_t seg = nl != NULL ? (size_t)(nl - p) : strlen(p);
        while (n < maxlines) {
            size_t take = seg, chars = 0, last_space = 0, i;
            for (i = 0; i < seg; i++) {
                if ((p[i] & 0xC0) != 0x80)
                    chars++;
                if (chars > (size_t)width)
                    break;
                if (p[i] == ' ')
                    last_space = i;
            }
            if (i < seg) /* too long: break at the last space, or hard */
                take = last_space > 0 ? last_space : i;
            if (take >= 159)
                take = 159;
            memcpy(lines[n], p, take);
            lines[n][take] = '\0';
            n++;
            while (take < seg && p[take] == ' ')
                take++;
            p += take;
            seg -= take;
            if (seg == 0)
                break;
        }
        p = nl != NULL ? nl + 1 : NULL;
    }
    return n;
}

/*
 * An inset zoom on the measured points when they crowd into a small part of
 * the plane (issue 13: 27 windows in a 0.2a blob on a 10a plot): a box of
 * 40 % of the plot in the corner farthest from the points, with the circles
 * (lines only) and the points at a scale where they spread, and the zoomed
 * region outlined in the main plot.
 */
static void draw_inset(const report_polar *p, rp_ctx *c, double *cx, double *cy,
                       double left, double bottom, double aw, double ah, double xlo,
                       double xhi, double ylo, double yhi, double tmin, double tmax,
                       size_t nt)
{
    double plo = INFINITY, phi = -INFINITY, qlo = INFINITY, qhi = -INFINITY;
    size_t n = 0;
    for (size_t i = 0; i < p->npoints; i++) {
        double e = p->eta_over_a[i], xi = p->xi_deg[i] * SHIMMY_RAD_PER_DEG;
        if (!(isfinite(e) && isfinite(xi)))
            continue;
        double x = e * cos(xi), y = e * sin(xi);
        plo = fmin(plo, x);
        phi = fmax(phi, x);
        qlo = fmin(qlo, y);
        qhi = fmax(qhi, y);
        n++;
    }
    double span = fmax(phi - plo, qhi - qlo), full = fmin(xhi - xlo, yhi - ylo);
    if (n < 2 || !(span < 0.08 * full))
        return;
    double zs = fmax(span * 1.5, 0.01 * full); /* zoom window side (a) */
    double zx = 0.5 * (plo + phi), zy = 0.5 * (qlo + qhi);
    double zx0 = zx - 0.5 * zs, zx1 = zx + 0.5 * zs, zy0 = zy - 0.5 * zs, zy1 = zy + 0.5 * zs;
    /* the zoomed region in the main plot */
    plcol0(RP_BLACK);
    rp_width(c, 0.6);
    PLFLT bx[5] = {zx0, zx1, zx1, zx0, zx0}, by[5] = {zy0, zy0, zy1, zy1, zy0};
    plline(5, bx, by);
    /* the corner farthest from the points */
    /* room inside the plot for the inset's tick labels (left, below) and its
     * title (above) */
    double side = 0.38 * fmin(aw, ah), lpad = 10.0, bpad = 6.0, tpad = 5.0, rpad = 2.0;
    double fx = (zx - xlo) / (xhi - xlo), fy = (zy - ylo) / (yhi - ylo);
    double vx0 = fx > 0.5 ? left + lpad : left + aw - side - rpad;
    double vy0 = fy > 0.5 ? bottom + bpad : bottom + ah - side - tpad;
    /* a white ground under the inset and its labels */
    rp_viewport(c, vx0 - lpad + 1.0, vx0 + side + 1.0, vy0 - bpad + 1.0, vy0 + side + tpad - 1.0);
    plwind(0.0, 1.0, 0.0, 1.0);
    plcol0(RP_WHITE);
    plpsty(0);
    PLFLT gx[4] = {0, 1, 1, 0}, gy[4] = {0, 0, 1, 1};
    plfill(4, gx, gy);
    rp_viewport(c, vx0, vx0 + side, vy0, vy0 + side);
    plwind(zx0, zx1, zy0, zy1);
    plcol0(RP_WHITE);
    plpsty(0);
    PLFLT wx[4] = {zx0, zx1, zx1, zx0}, wy[4] = {zy0, zy0, zy1, zy1};
    plfill(4, wx, wy);
    for (size_t i = 0; i < p->ncircles; i++) {
        const report_circle *cc = &p->circles[i];
        rp_style(c, cc->style >= 0 ? cc->style : (int)i);
        rp_width(c, 1.2);
        circle_points(cc->xc, cc->yc, cc->r, 0, cx, cy);
        plline(NSEG + 1, cx, cy);
        pllsty(1);
    }
    rp_colormap(REPORT_CMAP_VIRIDIS);
    rp_charsize(c, 0.8);
    for (size_t i = 0; i < p->npoints; i++) {
        double e = p->eta_over_a[i], xi = p->xi_deg[i] * SHIMMY_RAD_PER_DEG;
        if (!(isfinite(e) && isfinite(xi)))
            continue;
        PLFLT x = e * cos(xi), y = e * sin(xi);
        if (nt > 0 && p->t != NULL && isfinite(p->t[i]))
            plcol1(tmax > tmin ? (p->t[i] - tmin) / (tmax - tmin) : 0.5);
        else
            plcol0(rp_style_colour(0));
        plstring(1, &x, &y, "●");
        plcol0(RP_BLACK);
        plstring(1, &x, &y, "○");
    }
    plcol0(RP_BLACK);
    rp_width(c, 0.6);
    rp_charsize(c, 0.65);
    plbox("bcnst", 0.0, 0, "bcnstv", 0.0, 0);
    char lab[48];
    snprintf(lab, sizeof lab, "zoom (%.2ga wide)", zs);
    rp_mtex("t", 0.6, 0.5, 0.5, lab);
    rp_charsize(c, 1.0);
    /* back to the main plot's coordinates */
    rp_viewport(c, left, left + aw, bottom, bottom + ah);
    plwind(xlo, xhi, ylo, yhi);
}

shimmy_status rp_draw_polar(const report_polar *p, rp_ctx *c)
{
    const double W = c->w_mm, H = c->h_mm, ch = c->ch_mm;
    double *cx = rp_alloc(c, (2 * NSEG + 8) * sizeof *cx);
    double *cy = rp_alloc(c, (2 * NSEG + 8) * sizeof *cy);
    if (cx == NULL || cy == NULL)
        return SHIMMY_ERR_NOMEM;

    /* data bounds: origin, circles, finite points */
    double xlo = 0.0, xhi = 0.0, ylo = 0.0, yhi = 0.0;
    for (size_t i = 0; i < p->ncircles; i++) {
        const report_circle *cc = &p->circles[i];
        xlo = fmin(xlo, cc->xc - cc->r);
        xhi = fmax(xhi, cc->xc + cc->r);
        ylo = fmin(ylo, cc->yc - cc->r);
        yhi = fmax(yhi, cc->yc + cc->r);
    }
    double tmin = 0.0, tmax = 0.0;
    size_t nt = 0;
    for (size_t i = 0; i < p->npoints; i++) {
        double e = p->eta_over_a[i], xi = p->xi_deg[i] * SHIMMY_RAD_PER_DEG;
        if (!(isfinite(e) && isfinite(xi)))
            continue;
        xlo = fmin(xlo, e * cos(xi));
        xhi = fmax(xhi, e * cos(xi));
        ylo = fmin(ylo, e * sin(xi));
        yhi = fmax(yhi, e * sin(xi));
        if (p->group == NULL && p->t != NULL && isfinite(p->t[i])) {
            if (nt == 0 || p->t[i] < tmin)
                tmin = p->t[i];
            if (nt == 0 || p->t[i] > tmax)
                tmax = p->t[i];
            nt++;
        }
    }
    for (size_t i = 0; i < p->npoints2; i++) {
        double e = p->eta2_over_a[i], xi = p->xi2_deg[i] * SHIMMY_RAD_PER_DEG;
        if (!(isfinite(e) && isfinite(xi)))
            continue;
        xlo = fmin(xlo, e * cos(xi));
        xhi = fmax(xhi, e * cos(xi));
        ylo = fmin(ylo, e * sin(xi));
        yhi = fmax(yhi, e * sin(xi));
    }
    double span = fmax(xhi - xlo, yhi - ylo);
    if (!(span > 0.0))
        span = 2.0;
    xlo -= 0.06 * span;
    xhi += 0.06 * span;
    ylo -= 0.06 * span;
    yhi += 0.06 * span;

    /* plane viewport with equal scales, the window widened to fill it */
    double title_h = p->title != NULL && p->title[0] != '\0' ? 1.6 * ch + 2.0 : 2.0;
    double left = 20.0, bottom = 13.0, top = title_h + 2.0;
    double column = fmin(RIGHT_COLUMN_MM, 0.38 * W);
    double aw = W - left - column - 4.0, ah = H - top - bottom;
    double s = fmin(aw / (xhi - xlo), ah / (yhi - ylo)); /* mm per a */
    double xm = 0.5 * (xlo + xhi), ym = 0.5 * (ylo + yhi);
    xlo = xm - 0.5 * aw / s;
    xhi = xm + 0.5 * aw / s;
    ylo = ym - 0.5 * ah / s;
    yhi = ym + 0.5 * ah / s;
    rp_viewport(c, left, left + aw, bottom, bottom + ah);
    plwind(xlo, xhi, ylo, yhi);

    /* unstable side, lightly shaded (translucent: overlaps read darker) */
    plcol0(RP_UNSTABLE);
    plpsty(0);
    for (size_t i = 0; i < p->ncircles; i++) {
        const report_circle *cc = &p->circles[i];
        if (cc->unstable_inside) {
            circle_points(cc->xc, cc->yc, cc->r, 0, cx, cy);
            plfill(NSEG + 1, cx, cy);
        } else {
            /* keyhole polygon: the window, then the circle the other way */
            cx[0] = cc->xc + cc->r;
            cy[0] = cc->yc;
            cx[1] = xhi;
            cy[1] = cc->yc;
            cx[2] = xhi;
            cy[2] = yhi;
            cx[3] = xlo;
            cy[3] = yhi;
            cx[4] = xlo;
            cy[4] = ylo;
            cx[5] = xhi;
            cy[5] = ylo;
            cx[6] = xhi;
            cy[6] = cc->yc;
            circle_points(cc->xc, cc->yc, cc->r, 1, cx + 7, cy + 7);
            plfill(NSEG + 8, cx, cy);
        }
    }

    /* polar grid: rings and 30-degree spokes */
    double rmax = 0.0;
    double corners[4][2] = {{xlo, ylo}, {xlo, yhi}, {xhi, ylo}, {xhi, yhi}};
    for (int i = 0; i < 4; i++)
        rmax = fmax(rmax, hypot(corners[i][0], corners[i][1]));
    double step = rp_nice_step(fmin(xhi - xlo, yhi - ylo), 5);
    plcol0(RP_GRID);
    rp_width(c, 0.45);
    pllsty(1);
    for (double r = step; r <= rmax; r += step) {
        circle_points(0.0, 0.0, r, 0, cx, cy);
        plline(NSEG + 1, cx, cy);
    }
    for (int k = 0; k < 12; k++) {
        double th = k * pi / 6.0;
        PLFLT xs[2] = {0.0, rmax * cos(th)}, ys[2] = {0.0, rmax * sin(th)};
        plline(2, xs, ys);
    }
    /* ring labels along the longest visible ray of eight candidates */
    double best_th = 0.0, best_len = -1.0;
    for (int k = 0; k < 8; k++) {
        double th = (45.0 * k + 22.5) * SHIMMY_RAD_PER_DEG;
        double len = ray_length(th, xlo, xhi, ylo, yhi);
        if (len > best_len + 1e-9) {
            best_len = len;
            best_th = th;
        }
    }
    rp_charsize(c, 0.75);
    plcol0(RP_GREY);
    for (double r = step; r < best_len - 4.0 / s; r += step) {
        char lab[32];
        snprintf(lab, sizeof lab, "%ga", r);
        rp_ptex(r * cos(best_th), r * sin(best_th), 1.0, 0.0, 0.5, lab);
    }
    /* angle labels at the frame, inside */
    {
        const double off = 1.4 / s, inset = 2.0 / s, chd = 0.75 * ch / s;
        double len;
        if ((len = ray_length(0.0, xlo, xhi, ylo, yhi)) > 6.0 / s)
            rp_ptex(len - inset, off + 0.5 * chd, 1.0, 0.0, 1.0, "ξ = 0°");
        if ((len = ray_length(pi, xlo, xhi, ylo, yhi)) > 6.0 / s)
            rp_ptex(-len + inset, off + 0.5 * chd, 1.0, 0.0, 0.0, "180°");
        if ((len = ray_length(0.5 * pi, xlo, xhi, ylo, yhi)) > 4.0 / s)
            rp_ptex(off, len - inset - 0.5 * chd, 1.0, 0.0, 0.0, "90°");
        if ((len = ray_length(1.5 * pi, xlo, xhi, ylo, yhi)) > 4.0 / s)
            rp_ptex(off, -len + inset + 0.5 * chd, 1.0, 0.0, 0.0, "270°");
    }
    rp_charsize(c, 1.0);

    /* the circles, their labels at the lowest point (skipped when crowded) */
    double lab_x[RP_MAX_LEGEND], lab_y[RP_MAX_LEGEND], lab_w[RP_MAX_LEGEND];
    int nlab = 0;
    for (size_t i = 0; i < p->ncircles; i++) {
        const report_circle *cc = &p->circles[i];
        int st = cc->style >= 0 ? cc->style : (int)i;
        rp_style(c, st);
        rp_width(c, 1.4);
        circle_points(cc->xc, cc->yc, cc->r, 0, cx, cy);
        plline(NSEG + 1, cx, cy);
        pllsty(1);
        if (cc->label == NULL || cc->label[0] == '\0')
            continue;
        double lx = cc->xc, ly = cc->yc - cc->r + 0.9 * 0.8 * ch / s;
        double lw = rp_text_width_mm(c, cc->label, 0.8) / s;
        int clash = 0;
        for (int k = 0; k < nlab; k++)
            if (fabs(lab_x[k] - lx) < 0.5 * (lab_w[k] + lw) &&
                fabs(lab_y[k] - ly) < 1.3 * 0.8 * ch / s)
                clash = 1;
        if (clash)
            continue;
        lab_x[nlab] = lx;
        lab_y[nlab] = ly;
        lab_w[nlab] = lw;
        nlab++;
        plcol0(RP_BLACK);
        rp_charsize(c, 0.8);
        rp_ptex(lx, ly, 1.0, 0.0, 0.5, cc->label);
        rp_charsize(c, 1.0);
    }

    /* measured points: a thin path in the given order, then markers */
    if (p->npoints > 0) {
        double *px = rp_alloc(c, p->npoints * sizeof *px);
        double *py = rp_alloc(c, p->npoints * sizeof *py);
        if (px == NULL || py == NULL)
            return SHIMMY_ERR_NOMEM;
        for (size_t i = 0; i < p->npoints; i++) {
            double e = p->eta_over_a[i], xi = p->xi_deg[i] * SHIMMY_RAD_PER_DEG;
            px[i] = e * cos(xi);
            py[i] = e * sin(xi);
        }
        if (p->group == NULL) {
            plcol0(RP_GREY);
            rp_width(c, 0.5);
            rp_polyline(px, py, p->npoints);
        }
        rp_colormap(REPORT_CMAP_VIRIDIS);
        rp_charsize(c, 0.9);
        for (size_t i = 0; i < p->npoints; i++) {
            if (!(isfinite(px[i]) && isfinite(py[i])))
                continue;
            if (p->group != NULL) {
                int g = p->group[i];
                if (g < 0 || (size_t)g >= p->ngroups)
                    continue;
                plcol0(rp_style_colour(g));
                plstring(1, &px[i], &py[i], rp_style_marker(g));
                continue;
            }
            if (nt > 0 && p->t != NULL && isfinite(p->t[i]))
                plcol1(tmax > tmin ? (p->t[i] - tmin) / (tmax - tmin) : 0.5);
            else
                plcol0(rp_style_colour(0));
            plstring(1, &px[i], &py[i], "●");
            plcol0(RP_BLACK);
            plstring(1, &px[i], &py[i], "○");
        }
        rp_charsize(c, 1.0);
    }

    /* the second set: a dashed path, open triangles */
    if (p->npoints2 > 0) {
        double *px = rp_alloc(c, p->npoints2 * sizeof *px);
        double *py = rp_alloc(c, p->npoints2 * sizeof *py);
        if (px == NULL || py == NULL)
            return SHIMMY_ERR_NOMEM;
        for (size_t i = 0; i < p->npoints2; i++) {
            double e = p->eta2_over_a[i], xi = p->xi2_deg[i] * SHIMMY_RAD_PER_DEG;
            px[i] = e * cos(xi);
            py[i] = e * sin(xi);
        }
        rp_style(c, 1);
        rp_width(c, 0.5);
        rp_polyline(px, py, p->npoints2);
        pllsty(1);
        rp_charsize(c, 0.9);
        plcol0(rp_style_colour(1));
        for (size_t i = 0; i < p->npoints2; i++)
            if (isfinite(px[i]) && isfinite(py[i]))
                plstring(1, &px[i], &py[i], "△");
        rp_charsize(c, 1.0);
    }

    plcol0(RP_BLACK);
    rp_width(c, 0.75);
    plbox("bcnst", 0.0, 0, "bcnstv", 0.0, 0);
    rp_mtex("b", 3.4, 0.5, 0.5, "x_p / a = η/a · cos ξ");
    rp_mtex("l", 4.2, 0.5, 0.5, "y_p / a = η/a · sin ξ");
    draw_inset(p, c, cx, cy, left, bottom, aw, ah, xlo, xhi, ylo, yhi, tmin, tmax, nt);

    /* right column: legend, text box, colour bar */
    rp_legend lg;
    memset(&lg, 0, sizeof lg);
    for (size_t i = 0; i < p->ncircles; i++)
        rp_legend_line(&lg, p->circles[i].label,
                       p->circles[i].style >= 0 ? p->circles[i].style : (int)i, 1, 0);
    if (p->npoints > 0 && p->group != NULL)
        for (size_t g = 0; g < p->ngroups; g++)
            rp_legend_line(&lg, p->group_labels[g], (int)g, 0, 1);
    else if (p->npoints > 0)
        rp_legend_line(&lg, p->points_label != NULL && p->points_label[0] ? p->points_label
                                                                          : "measured windows",
                       100 + RP_GREY, 0, 1);
    if (p->npoints2 > 0)
        rp_legend_line(&lg, p->points2_label != NULL && p->points2_label[0] ? p->points2_label
                                                                            : "second set",
                       1, 1, 1);
    if (p->npoints2 > 0 && lg.n > 0 && (lg.opt[lg.n - 1] & PL_LEGEND_SYMBOL))
        lg.symbol[lg.n - 1] = "△";
    int has_unstable_entry = p->ncircles > 0;
    if (has_unstable_entry)
        rp_legend_box(&lg, "W > 0 (unstable side)", RP_UNSTABLE, 0);
    double legend_h = rp_legend_draw(c, &lg, 0, 1, 4.0, 0.0);
    double col_x0 = left + aw + 4.0, col_x1 = W - 1.5;
    double y_cursor = bottom + ah - legend_h - 3.0; /* top of the next item (mm) */

    if (p->text != NULL && p->text[0] != '\0') {
        char lines[24][160];
        int width = (int)((col_x1 - col_x0 - 3.0) / (0.6 * 0.9 * ch));
        int n = wrap(p->text, width, lines, 24);
        double line_h = 1.35 * 0.9 * ch;
        double box_h = n * line_h + 2.5;
        rp_viewport(c, col_x0, col_x1, y_cursor - box_h, y_cursor);
        plwind(0.0, col_x1 - col_x0, 0.0, box_h);
        PLFLT bx[4] = {0.0, col_x1 - col_x0, col_x1 - col_x0, 0.0};
        PLFLT by[4] = {0.0, 0.0, box_h, box_h};
        plcol0(RP_BOXBG);
        plfill(4, bx, by);
        plcol0(RP_BLACK);
        rp_width(c, 0.9);
        PLFLT ox[5] = {0.0, col_x1 - col_x0, col_x1 - col_x0, 0.0, 0.0};
        PLFLT oy[5] = {0.0, 0.0, box_h, box_h, 0.0};
        plline(5, ox, oy);
        rp_charsize(c, 0.9);
        for (int i = 0; i < n; i++)
            rp_ptex(1.5, box_h - 1.25 - (i + 0.5) * line_h, 1.0, 0.0, 0.0, lines[i]);
        rp_charsize(c, 1.0);
        y_cursor -= box_h + 4.0;
    }
    if (nt > 0) {
        double bar_h = fmin(45.0, y_cursor - bottom - 2.0);
        if (bar_h > 12.0) {
            rp_viewport(c, col_x0 + 2.0, col_x0 + 6.0, y_cursor - bar_h, y_cursor);
            plwind(0.0, 1.0, tmin, tmax > tmin ? tmax : tmin + 1.0);
            PLFLT cw = 0.0, chh = 0.0;
            PLINT label_opt = PL_COLORBAR_LABEL_RIGHT;
            const char *labels[1] = {p->t_label != NULL ? p->t_label : "time (s)"};
            const char *axis_opts[1] = {"bcvtm"};
            PLFLT ticks[1] = {0.0};
            PLINT sub_ticks[1] = {0};
            PLINT n_values[1] = {2};
            PLFLT vals[2] = {tmin, tmax > tmin ? tmax : tmin + 1.0};
            const PLFLT *values[1] = {vals};
            rp_charsize(c, 0.85);
            /* an image bar: PLplot's cairo driver leaks the pattern of a gradient bar */
            plcolorbar(&cw, &chh, PL_COLORBAR_IMAGE | PL_COLORBAR_LABEL_RIGHT,
                       PL_POSITION_LEFT | PL_POSITION_INSIDE | PL_POSITION_TOP, 0.0, 0.0, 1.0,
                       1.0, RP_WHITE, RP_BLACK, 1, 0.0, 0.0, 0, 0.0, 1, &label_opt, labels, 1,
                       axis_opts, ticks, sub_ticks, n_values, values);
            rp_charsize(c, 1.0);
        }
    }
    if (p->title != NULL && p->title[0] != '\0') {
        rp_viewport(c, 0.0, W, H - title_h, H);
        plwind(0.0, 1.0, 0.0, 1.0);
        plcol0(RP_BLACK);
        rp_charsize(c, 1.15);
        rp_ptex(0.5, 0.45, 1.0, 0.0, 0.5, p->title);
        rp_charsize(c, 1.0);
    }
    return SHIMMY_OK;
}
