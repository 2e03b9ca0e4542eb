/*
 * The stability-circle plot against figure 2.15 of the thesis (sigma = 3a,
 * t_p = 0.5a, lambda = 20a, 40a, 60a, 80a): the circles from eq. 2.25 and the
 * basis points are the W = 0 set of eq. 2.22 with W > 0 inside, the event of
 * section 6.1 lies inside the 50a or 60a circle, and the rendered circles are
 * round with radii in the right ratio.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cairo.h>

#include "report/report.h"
#include "tests/report/sample.h"
#include "tests/support/test_support.h"

static const double pi = 3.14159265358979323846;

/* The bracket of eq. 2.22 with V/w = lambda/(2 pi), a = 1:
 * W = -(positive factor) * q, so W > 0 where q < 0. */
static double q222(double sigma, double tp, double lambda, double x, double y)
{
    return x * x + y * y + (sigma + 1.0 - tp) * x +
           (lambda / (2.0 * pi) - 2.0 * pi * sigma / lambda * (tp + 1.0)) * y -
           tp * (sigma + 1.0);
}

static void circles_are_the_w0_set(void **state)
{
    (void)state;
    for (int k = 1; k <= 4; k++) {
        double lambda = 20.0 * k, xc, yc, r;
        sample_st_circle(SAMPLE_SIGMA, SAMPLE_TP, lambda, &xc, &yc, &r);
        /* both basis points lie on it (the radius used only the first) */
        assert_close(hypot(SAMPLE_TP - xc, yc), r, 1e-12, 1e-12);
        assert_close(hypot(-(SAMPLE_SIGMA + 1.0) - xc, yc), r, 1e-12, 1e-12);
        for (int i = 0; i < 12; i++) {
            double th = 2.0 * pi * i / 12.0;
            double q = q222(SAMPLE_SIGMA, SAMPLE_TP, lambda, xc + r * cos(th), yc + r * sin(th));
            assert_close(q, 0.0, 1.0, 1e-12 * r * r); /* |q| <= 1e-12 r^2 */
        }
        /* W > 0 (q < 0) inside, W < 0 outside: "instability occurs inside" */
        assert_true(q222(SAMPLE_SIGMA, SAMPLE_TP, lambda, xc, yc) < 0.0);
        assert_true(q222(SAMPLE_SIGMA, SAMPLE_TP, lambda, xc + 1.1 * r, yc) > 0.0);
    }
    /* figure 2.15: lambda = 20a gives centre (-1.75, -0.885) */
    double xc, yc, r;
    sample_st_circle(3.0, 0.5, 20.0, &xc, &yc, &r);
    assert_close(xc, -1.75, 1e-12, 0);
    assert_close(yc, -(20.0 / (4 * pi) - pi * 3.0 / 20.0 * 1.5), 1e-12, 0);
}

/* Section 6.1: 5a < eta < 6a, 215 < xi < 235 deg always lies inside the
 * lambda = 50a or the lambda = 60a circle of figure 2.15. */
static void event_of_section_61_is_inside(void **state)
{
    (void)state;
    double c50[3], c60[3];
    sample_st_circle(3.0, 0.5, 50.0, &c50[0], &c50[1], &c50[2]);
    sample_st_circle(3.0, 0.5, 60.0, &c60[0], &c60[1], &c60[2]);
    for (double eta = 5.0; eta <= 6.0; eta += 0.1)
        for (double xi = 215.0; xi <= 235.0; xi += 1.0) {
            double x = eta * cos(xi * pi / 180.0), y = eta * sin(xi * pi / 180.0);
            int in50 = hypot(x - c50[0], y - c50[1]) < c50[2];
            int in60 = hypot(x - c60[0], y - c60[1]) < c60[2];
            assert_true(in50 || in60);
        }
}

/* Bounding box of the pixels near colour (r, g, b) left of column xmax. */
static int colour_bbox(cairo_surface_t *s, int r, int g, int b, int xmax, int box[4])
{
    int w = cairo_image_surface_get_width(s), h = cairo_image_surface_get_height(s);
    int stride = cairo_image_surface_get_stride(s), n = 0;
    const unsigned char *data = cairo_image_surface_get_data(s);
    box[0] = box[1] = 1 << 30;
    box[2] = box[3] = -1;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w && x < xmax; x++) {
            uint32_t px = *(const uint32_t *)(data + y * stride + 4 * x);
            int pr = (px >> 16) & 255, pg = (px >> 8) & 255, pb = px & 255;
            if (abs(pr - r) + abs(pg - g) + abs(pb - b) > 45)
                continue;
            n++;
            box[0] = x < box[0] ? x : box[0];
            box[1] = y < box[1] ? y : box[1];
            box[2] = x > box[2] ? x : box[2];
            box[3] = y > box[3] ? y : box[3];
        }
    return n;
}

static void rendered_circles_are_round(void **state)
{
    (void)state;
    char *dir = test_support_tmpdir(), path[512], err[SHIMMY_ERRLEN];
    assert_non_null(dir);
    sample_build();
    report_figure f = sample_fig215();
    f.png_dpi = 200.0;
    snprintf(path, sizeof path, "%s/fig215.png", dir);
    shimmy_status st = report_figure_render(&f, path, err, sizeof err);
    if (st != SHIMMY_OK)
        fprintf(stderr, "%s\n", err);
    assert_int_equal(st, SHIMMY_OK);
    cairo_surface_t *s = cairo_image_surface_create_from_png(path);
    assert_int_equal(cairo_surface_status(s), CAIRO_STATUS_SUCCESS);
    /* the plane ends 58 mm left of the right edge (legend column) */
    double w_mm, h_mm;
    report_figure_size(&f, &w_mm, &h_mm);
    int xmax = (int)((w_mm - 58.0) / 25.4 * 200.0);
    int b20[4], b40[4];
    /* style 0 (lambda = 20a, solid blue) and style 1 (40a, vermillion) */
    assert_true(colour_bbox(s, 0, 114, 178, xmax, b20) > 200);
    assert_true(colour_bbox(s, 213, 94, 0, xmax, b40) > 100);
    double w20 = b20[2] - b20[0], h20 = b20[3] - b20[1];
    double w40 = b40[2] - b40[0], h40 = b40[3] - b40[1];
    fprintf(stderr, "lambda=20a circle %gx%g px, 40a %gx%g px\n", w20, h20, w40, h40);
    assert_close(w20, h20, 0.015, 0);           /* round: equal scales */
    assert_close(w40, h40, 0.015, 0);
    double c20[3], c40[3];
    sample_st_circle(3.0, 0.5, 20.0, &c20[0], &c20[1], &c20[2]);
    sample_st_circle(3.0, 0.5, 40.0, &c40[0], &c40[1], &c40[2]);
    assert_close(w40 / w20, c40[2] / c20[2], 0.02, 0); /* radii in proportion */
    /* the centres are where eq. 2.25 puts them, relative to each other */
    double px_per_a = w20 / (2.0 * c20[2]);
    double dy_px = 0.5 * (b40[1] + b40[3]) - 0.5 * (b20[1] + b20[3]);
    assert_close(dy_px / px_per_a, c20[1] - c40[1], 0.03, 0.05);
    cairo_surface_destroy(s);
    test_support_rmtree(dir);
}

/* The second point set (the simulated windows of `shimmy compare`): drawn
 * as open triangles in the second style colour (vermillion, 213 94 0),
 * which nothing else in this plot uses; a negative eta/a is refused. */
static void second_point_set(void **state)
{
    (void)state;
    char *dir = test_support_tmpdir(), path[512], err[SHIMMY_ERRLEN];
    assert_non_null(dir);
    double eta1[1] = {5.0}, xi1[1] = {220.0};
    double eta2[4] = {4.0, 4.2, 4.4, 4.6}, xi2[4] = {100.0, 105.0, 110.0, 115.0};
    report_circle c = {.xc = -1.7, .yc = -3.8, .r = 4.4, .unstable_inside = 1, .style = 2};
    report_polar p = {0};
    p.circles = &c;
    p.ncircles = 1;
    p.eta_over_a = eta1;
    p.xi_deg = xi1;
    p.npoints = 1;
    int count[2];
    for (int k = 0; k < 2; k++) {
        p.npoints2 = k ? 4 : 0;
        p.eta2_over_a = k ? eta2 : NULL;
        p.xi2_deg = k ? xi2 : NULL;
        p.points2_label = k ? "simulated windows" : NULL;
        report_figure f = report_figure_polar(&p);
        snprintf(path, sizeof path, "%s/second%d.png", dir, k);
        shimmy_status st = report_figure_render(&f, path, err, sizeof err);
        if (st != SHIMMY_OK)
            fprintf(stderr, "%s\n", err);
        assert_int_equal(st, SHIMMY_OK);
        cairo_surface_t *s = cairo_image_surface_create_from_png(path);
        assert_int_equal(cairo_surface_status(s), CAIRO_STATUS_SUCCESS);
        int b[4];
        count[k] = colour_bbox(s, 213, 94, 0, cairo_image_surface_get_width(s), b);
        cairo_surface_destroy(s);
    }
    fprintf(stderr, "vermillion pixels without / with the second set: %d / %d\n", count[0],
            count[1]);
    assert_true(count[1] > count[0] + 50);
    eta2[2] = -1.0;
    report_figure f = report_figure_polar(&p);
    assert_int_equal(report_figure_check(&f, err, sizeof err), SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "second point 3: eta/a = -1 is negative"));
    test_support_rmtree(dir);
}

int test_report_polar(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(circles_are_the_w0_set),
        cmocka_unit_test(event_of_section_61_is_inside),
        cmocka_unit_test(rendered_circles_are_round),
        cmocka_unit_test(second_point_set),
    };
    return cmocka_run_group_tests_name("report/polar", tests, NULL, NULL);
}
