/* test_bezier.c - pc_bezier_fit and the chain helpers (point, sample, area,
   length), against analytic shapes. Distances of input points to a fitted
   chain are measured here independently of the library: every segment is
   evaluated in double at 400 steps and the distance is to that polyline. */
#include "panelcut.h"
#include "pc_test.h"
#include <math.h>

#ifdef PANELCUT_FIXED
#define R2D(v) ((double)(v) / 65536.0)
#else
#define R2D(v) ((double)(v))
#endif
#define D2R(d) PC_R(d)

#define PI 3.14159265358979323846

/* ---- a counting allocator ---------------------------------------------- */
typedef struct cnt_alloc { long live, total; } cnt_alloc;
static void *cnt_malloc(void *u, size_t n) { cnt_alloc *c = (cnt_alloc *)u; c->live++; c->total++; return malloc(n); }
static void cnt_free(void *u, void *p) { cnt_alloc *c = (cnt_alloc *)u; if (p) c->live--; free(p); }
static pc_allocator cnt_make(cnt_alloc *c) { pc_allocator a; c->live = c->total = 0; a.alloc = cnt_malloc; a.free = cnt_free; a.user = c; return a; }

/* ---- shapes ------------------------------------------------------------- */
static pc_point P(double x, double y) { return pc_point_make(D2R(x), D2R(y)); }

/* circle, clockwise on screen, first point at angle 0 */
static int make_circle(pc_point *out, double cx, double cy, double r, double step)
{
    int n = (int)ceil(2 * PI * r / step), i;
    for (i = 0; i < n; i++) out[i] = P(cx + r * cos(2 * PI * i / n), cy + r * sin(2 * PI * i / n));
    return n;
}

/* wavy closed curve r(theta) = r0 + amp sin(k theta), about `step` apart */
static int make_wavy(pc_point *out, double cx, double cy, double r0, double amp, int k, double step)
{
    int n = (int)ceil(2 * PI * (r0 + amp) * 1.3 / step), i;
    for (i = 0; i < n; i++) {
        double th = 2 * PI * i / n, r = r0 + amp * sin(k * th);
        out[i] = P(cx + r * cos(th), cy + r * sin(th));
    }
    return n;
}

/* rounded rectangle x0..x1, y0..y1, corner radius rr, points ~step apart */
static int make_rounded_rect(pc_point *out, double x0, double y0, double x1, double y1, double rr, double step)
{
    int n = 0, i, c, ns;
    double cxs[4] = { x1 - rr, x1 - rr, x0 + rr, x0 + rr }, cys[4] = { y0 + rr, y1 - rr, y1 - rr, y0 + rr };
    double a0[4] = { -PI / 2, 0, PI / 2, PI };
    for (c = 0; c < 4; c++) {
        /* straight run into corner c, then its quarter arc */
        double sx, sy, ex, ey, len;
        double pa = a0[c];
        ex = cxs[c] + rr * cos(pa); ey = cys[c] + rr * sin(pa);
        {
            int pc = (c + 3) % 4;
            sx = cxs[pc] + rr * cos(a0[pc] + PI / 2); sy = cys[pc] + rr * sin(a0[pc] + PI / 2);
        }
        len = hypot(ex - sx, ey - sy);
        ns = (int)ceil(len / step);
        for (i = 0; i < ns; i++) out[n++] = P(sx + (ex - sx) * i / ns, sy + (ey - sy) * i / ns);
        ns = (int)ceil(rr * PI / 2 / step);
        for (i = 0; i < ns; i++) {
            double th = pa + PI / 2 * i / ns;
            out[n++] = P(cxs[c] + rr * cos(th), cys[c] + rr * sin(th));
        }
    }
    return n;
}

/* ---- measurement -------------------------------------------------------- */
static void bez_d(const pc_bezier *b, double t, double *x, double *y)
{
    double u = 1 - t, b0 = u * u * u, b1 = 3 * t * u * u, b2 = 3 * t * t * u, b3 = t * t * t;
    *x = b0 * R2D(b->p[0].x) + b1 * R2D(b->p[1].x) + b2 * R2D(b->p[2].x) + b3 * R2D(b->p[3].x);
    *y = b0 * R2D(b->p[0].y) + b1 * R2D(b->p[1].y) + b2 * R2D(b->p[2].y) + b3 * R2D(b->p[3].y);
}

#define STEPS 400
/* largest distance from pts to the chain (dense polyline of it); *mean, when
   given, the mean distance */
static double chain_dist(const pc_point *pts, int n, const pc_bezier *s, int ns, double *mean)
{
    int m = ns * STEPS, i, j, j0 = 0;
    double *xs = (double *)malloc(sizeof(double) * (size_t)m), *ys = (double *)malloc(sizeof(double) * (size_t)m);
    double worst = 0, sum = 0;
    for (i = 0; i < ns; i++)
        for (j = 0; j < STEPS; j++) bez_d(&s[i], (double)j / STEPS, &xs[i * STEPS + j], &ys[i * STEPS + j]);
    for (i = 0; i < n; i++) {
        double px = R2D(pts[i].x), py = R2D(pts[i].y), best = 1e30;
        int k, jb = j0;
        /* from the previous point's nearest segment on (a minimum does not
           depend on the order it is taken in) */
        for (k = 0; k < m; k++) {
            double ax, ay, bx, by, dx, dy, l2, t = 0, d, ex, ey, e2;
            j = (j0 + k) % m;
            ax = xs[j]; ay = ys[j]; bx = xs[(j + 1) % m]; by = ys[(j + 1) % m];
            dx = bx - ax; dy = by - ay; l2 = dx * dx + dy * dy;
            if (l2 > 0) { t = ((px - ax) * dx + (py - ay) * dy) / l2; t = t < 0 ? 0 : t > 1 ? 1 : t; }
            ex = px - ax - t * dx; ey = py - ay - t * dy;
            /* hypot only where it can beat best: e2 > best^2 (1 + 1e-9),
               far above the rounding of e2 and of hypot, means hypot > best,
               so best is the same as with hypot on every segment (41 000
               hypot calls instead of 38.7 M: armel's soft-float libm takes
               about 3 us per hypot under qemu-arm) */
            e2 = ex * ex + ey * ey;
            if (e2 > best * best * (1 + 1e-9)) continue;
            d = hypot(ex, ey);
            if (d < best) { best = d; jb = j; }
        }
        j0 = jb;
        if (best > worst) worst = best;
        sum += best;
    }
    free(xs); free(ys);
    if (mean) *mean = n > 0 ? sum / n : 0;
    return worst;
}
static double chain_max_dist(const pc_point *pts, int n, const pc_bezier *s, int ns) { return chain_dist(pts, n, s, ns, NULL); }

static int chain_closed_exactly(const pc_bezier *s, int ns)
{
    int i;
    for (i = 0; i < ns; i++) {
        const pc_point a = s[i].p[3], b = s[(i + 1) % ns].p[0];
        if (a.x != b.x || a.y != b.y) return 0;
    }
    return 1;
}

/* largest angle (rad) between the tangents meeting at the joins, skipping
   joins at the given points */
static double worst_join_angle(const pc_bezier *s, int ns, const pc_point *corners, int nc)
{
    int i, k;
    double worst = 0;
    for (i = 0; i < ns; i++) {
        const pc_bezier *a = &s[i], *b = &s[(i + 1) % ns];
        double ix = R2D(a->p[3].x) - R2D(a->p[2].x), iy = R2D(a->p[3].y) - R2D(a->p[2].y);
        double ox = R2D(b->p[1].x) - R2D(b->p[0].x), oy = R2D(b->p[1].y) - R2D(b->p[0].y), ang;
        int skip = 0;
        for (k = 0; k < nc; k++) if (corners[k].x == b->p[0].x && corners[k].y == b->p[0].y) skip = 1;
        if (skip) continue;
        ang = fabs(atan2(ix * oy - iy * ox, ix * ox + iy * oy));
        if (ang > worst) worst = ang;
    }
    return worst;
}

/* fit with a counting allocator; checks the common contract; returns segs */
static pc_bezier *fit(const pc_point *pts, int n, const int *br, int nbr, double err, int *ns, double *maxe, double *dense)
{
    cnt_alloc c;
    pc_allocator a = cnt_make(&c);
    pc_bezier *s = NULL, *copy;
    pc_real me = 0;
    pc_status st = pc_bezier_fit(pts, n, br, nbr, D2R(err), &a, &s, ns, &me);
    CHECK(st == PC_OK, "status %s", pc_status_str(st));
    if (st != PC_OK) { *ns = 0; return NULL; }
    CHECK(c.live == 1, "live allocations after the fit %ld (want 1: the result)", c.live);
    CHECK(chain_closed_exactly(s, *ns), "chain not closed exactly");
    *maxe = R2D(me);
    *dense = chain_max_dist(pts, n, s, *ns);
    CHECK(*dense <= (err > 0 ? err : 0.5) + 1e-3, "dense max distance %.4f > err_max %.3f", *dense, err);
    CHECK(*dense <= *maxe + 2e-3, "dense distance %.4f above the reported max_error %.4f", *dense, *maxe);
    copy = (pc_bezier *)malloc(sizeof *copy * (size_t)*ns);
    memcpy(copy, s, sizeof *copy * (size_t)*ns);
    a.free(a.user, s);
    CHECK(c.live == 0, "live allocations after freeing the result %ld", c.live);
    return copy;
}

static pc_point g_pts[20000];

/* ---- tests --------------------------------------------------------------- */
TEST(circle_r100_fits_within_half_px_with_few_smooth_segments)
{
    int n = make_circle(g_pts, 200, 200, 100, 0.5), ns;
    double me, dense;
    pc_bezier *s = fit(g_pts, n, NULL, 0, 0.0 /* default 0.5 */, &ns, &me, &dense);
    if (!s) return;
    NOTE("circle r=100, %d points at 0.5 px: %d segments, max_error %.4f px, dense %.4f px, worst join %.4f deg",
         n, ns, me, dense, worst_join_angle(s, ns, NULL, 0) * 180 / PI);
    CHECK(ns >= 3 && ns <= 8, "segments %d", ns);
    CHECK(worst_join_angle(s, ns, NULL, 0) < 0.5 * PI / 180, "join angle %.4f deg", worst_join_angle(s, ns, NULL, 0) * 180 / PI);
    free(s);
}

TEST(square_with_corner_breaks_keeps_exact_corners_and_straight_sides)
{
    /* 160 x 160 square, 1 px apart, corners at indices 0, 160, 320, 480 */
    int n = 0, i, k, ns, br[4];
    double me, dense, off = 0;
    pc_point cs[4];
    pc_bezier *s;
    double x[4] = { 50, 210, 210, 50 }, y[4] = { 40, 40, 200, 200 };
    for (k = 0; k < 4; k++) {
        br[k] = n;
        cs[k] = P(x[k], y[k]);
        for (i = 0; i < 160; i++)
            g_pts[n++] = P(x[k] + (x[(k + 1) % 4] - x[k]) * i / 160.0, y[k] + (y[(k + 1) % 4] - y[k]) * i / 160.0);
    }
    s = fit(g_pts, n, br, 4, 0.5, &ns, &me, &dense);
    if (!s) return;
    CHECK(ns == 4, "segments %d", ns);
    for (k = 0; k < ns && ns == 4; k++) {
        int c0 = -1;
        for (i = 0; i < 4; i++) if (s[k].p[0].x == cs[i].x && s[k].p[0].y == cs[i].y) c0 = i;
        CHECK(c0 >= 0, "segment %d starts off the corners (%.3f, %.3f)", k, R2D(s[k].p[0].x), R2D(s[k].p[0].y));
        if (c0 < 0) continue;
        CHECK(s[k].p[3].x == cs[(c0 + 1) % 4].x && s[k].p[3].y == cs[(c0 + 1) % 4].y, "segment %d does not end at the next corner", k);
        /* inner control points on the side's line */
        for (i = 1; i <= 2; i++) {
            double ax = x[c0], ay = y[c0], bx = x[(c0 + 1) % 4], by = y[(c0 + 1) % 4];
            double px = R2D(s[k].p[i].x), py = R2D(s[k].p[i].y), l = hypot(bx - ax, by - ay);
            double d = fabs((bx - ax) * (py - ay) - (by - ay) * (px - ax)) / l;
            if (d > off) off = d;
        }
    }
    NOTE("square: %d segments, max_error %.5f px, dense %.5f, control points off the sides by %.5f px", ns, me, dense, off);
    CHECK(off < 0.01, "control points off the side lines by %.5f", off);
    CHECK(me < 0.01, "max_error %.5f on straight sides", me);
    free(s);
}

TEST(exact_cubic_shape_is_recovered)
{
    /* two cubics meeting at two corners; sampled uniformly in t (not by arc
       length, so the fit has to re-parameterise) */
    pc_bezier truth[2];
    int n = 0, i, k, ns, br[2];
    double me, dense, cd = 0;
    pc_bezier *s;
    truth[0].p[0] = P(100, 200); truth[0].p[1] = P(130, 60); truth[0].p[2] = P(280, 90); truth[0].p[3] = P(300, 200);
    truth[1].p[0] = P(300, 200); truth[1].p[1] = P(290, 330); truth[1].p[2] = P(120, 300); truth[1].p[3] = P(100, 200);
    for (k = 0; k < 2; k++) {
        br[k] = n;
        for (i = 0; i < 600; i++) {
            double bx, by;
            bez_d(&truth[k], i / 600.0, &bx, &by);
            g_pts[n++] = P(bx, by);
        }
    }
    s = fit(g_pts, n, br, 2, 0.5, &ns, &me, &dense);
    if (!s) return;
    CHECK(ns == 2, "segments %d", ns);
    for (k = 0; k < ns && ns == 2; k++)
        for (i = 0; i < 4; i++) {
            double d = hypot(R2D(s[k].p[i].x) - R2D(truth[k].p[i].x), R2D(s[k].p[i].y) - R2D(truth[k].p[i].y));
            if (d > cd) cd = d;
        }
    NOTE("exact cubics: %d segments, max_error %.5f px, dense %.5f px, control points off by %.4f px", ns, me, dense, cd);
    CHECK(me < 0.05, "max_error %.5f", me);
    CHECK(dense < 0.05, "dense %.5f", dense);
    CHECK(cd < 0.5, "control point distance %.4f", cd);
    free(s);
}

/* A stadium (straight sides 800 px, ends of radius 150) with no breaks
   given: one cubic across a straight run and into a bend can keep within
   err_max of every point and still lie err_max off the whole run. A
   segment's error counts 4 times its mean distance too, so the fit stays
   within err_max / 4 on average (before: a mean of 0.137 px at 0.5). */
TEST(a_long_run_into_a_bend_fits_within_a_quarter_of_err_max_on_average)
{
    int n = 0, i, ns, side;
    double me, dense, mean = 0;
    pc_bezier *s;
    for (side = 0; side < 2; side++) {
        double sg = side ? -1 : 1;
        for (i = 0; i < 1600; i++) g_pts[n++] = P(500 - sg * (400 - i * 0.5), 300 - sg * 150);
        for (i = 0; i < 942; i++) {
            double a = -PI / 2 + i * (PI / 942.0);
            g_pts[n++] = P(500 + sg * (400 + 150 * cos(a)), 300 + sg * 150 * sin(a));
        }
    }
    s = fit(g_pts, n, NULL, 0, 0.5, &ns, &me, &dense);
    if (!s) return;
    chain_dist(g_pts, n, s, ns, &mean);
    NOTE("stadium, %d points: %d segments, max %.3f px, mean %.4f px", n, ns, dense, mean);
    CHECK(mean <= 0.5 / 4, "mean distance %.4f px", mean);
    CHECK(ns <= 16, "segments %d", ns);
    free(s);
}

TEST(rounded_rectangle_fits_within_half_px)
{
    int n = make_rounded_rect(g_pts, 40, 30, 340, 230, 30, 1.0), ns;
    double me, dense;
    pc_bezier *s = fit(g_pts, n, NULL, 0, 0.5, &ns, &me, &dense);
    if (!s) return;
    NOTE("rounded rectangle 300x200 r=30, %d points: %d segments, max_error %.4f, dense %.4f, worst join %.3f deg",
         n, ns, me, dense, worst_join_angle(s, ns, NULL, 0) * 180 / PI);
    CHECK(ns >= 4 && ns <= 16, "segments %d", ns);
    free(s);
}

TEST(wavy_curve_fits_within_half_px)
{
    int n = make_wavy(g_pts, 200, 200, 120, 12, 5, 0.5), ns;
    double me, dense;
    pc_bezier *s = fit(g_pts, n, NULL, 0, 0.5, &ns, &me, &dense);
    if (!s) return;
    NOTE("wavy r = 120 + 12 sin 5t, %d points: %d segments, max_error %.4f, dense %.4f, worst join %.3f deg",
         n, ns, me, dense, worst_join_angle(s, ns, NULL, 0) * 180 / PI);
    CHECK(ns >= 5 && ns <= 30, "segments %d", ns);
    free(s);
}

TEST(tighter_err_max_needs_more_segments)
{
    int n = make_wavy(g_pts, 200, 200, 120, 12, 5, 0.5), ns1, ns01;
    double me1, d1, me01, d01;
    pc_bezier *s1 = fit(g_pts, n, NULL, 0, 1.0, &ns1, &me1, &d1);
    pc_bezier *s01 = fit(g_pts, n, NULL, 0, 0.1, &ns01, &me01, &d01);
    NOTE("wavy: err_max 1.0 -> %d segments (max_error %.4f, dense %.4f); err_max 0.1 -> %d segments (max_error %.4f, dense %.4f)",
         ns1, me1, d1, ns01, me01, d01);
    CHECK(ns01 > ns1, "segments %d at 0.1 vs %d at 1.0", ns01, ns1);
    free(s1); free(s01);
}

TEST(fitted_circle_area_and_length_match_pi_r2_and_2_pi_r)
{
    int n = make_circle(g_pts, 150, 150, 100, 0.5), ns;
    double me, dense, area, len, ea, el;
    pc_bezier *s = fit(g_pts, n, NULL, 0, 0.5, &ns, &me, &dense);
    if (!s) return;
    area = R2D(pc_bezier_chain_area(s, ns));
    len = R2D(pc_bezier_chain_length(s, ns));
    ea = (area - PI * 1e4) / (PI * 1e4);
    el = (len - 2 * PI * 100) / (2 * PI * 100);
    NOTE("circle r=100: area %.2f (pi r^2 %.2f, %+.4f%%), length %.3f (2 pi r %.3f, %+.4f%%)",
         area, PI * 1e4, 100 * ea, len, 2 * PI * 100, 100 * el);
    CHECK(fabs(ea) < 0.005, "area off by %.4f%%", 100 * ea);
    CHECK(fabs(el) < 0.005, "length off by %.4f%%", 100 * el);
    free(s);
}

TEST(exact_cubic_area_and_length_match_closed_forms)
{
    /* a single straight "cubic" pair: the square's area and perimeter, and
       the chain reversed gives the negative area */
    pc_bezier sq[4], rv[4];
    double x[4] = { 10, 130, 130, 10 }, y[4] = { 20, 20, 140, 140 }, area, len, rarea;
    int k;
    for (k = 0; k < 4; k++) {
        double ax = x[k], ay = y[k], bx = x[(k + 1) % 4], by = y[(k + 1) % 4];
        sq[k].p[0] = P(ax, ay); sq[k].p[1] = P(ax + (bx - ax) / 4, ay + (by - ay) / 4);
        sq[k].p[2] = P(ax + (bx - ax) * 0.9, ay + (by - ay) * 0.9); sq[k].p[3] = P(bx, by);
    }
    for (k = 0; k < 4; k++) {
        int i;
        for (i = 0; i < 4; i++) rv[k].p[i] = sq[3 - k].p[3 - i];
    }
    area = R2D(pc_bezier_chain_area(sq, 4));
    rarea = R2D(pc_bezier_chain_area(rv, 4));
    len = R2D(pc_bezier_chain_length(sq, 4));
    NOTE("120x120 square of cubics: area %.4f (14400), reversed %.4f, length %.5f (480)", area, rarea, len);
    CHECK(fabs(area - 14400) < 0.01, "area %.4f", area);
    CHECK(fabs(rarea + 14400) < 0.01, "reversed area %.4f", rarea);
    CHECK(fabs(len - 480) < 0.01, "length %.5f", len);
}

TEST(bezier_point_matches_bernstein_form)
{
    pc_bezier b;
    pc_point p0, p1, ph;
    double ex, ey;
    b.p[0] = P(100, 200); b.p[1] = P(130, 60); b.p[2] = P(280, 90); b.p[3] = P(300, 200);
    p0 = pc_bezier_point(&b, PC_RI(0));
    p1 = pc_bezier_point(&b, PC_RI(1));
    ph = pc_bezier_point(&b, PC_RQ(3, 10));
    bez_d(&b, R2D(PC_RQ(3, 10)), &ex, &ey);
    NOTE("B(0.3) = (%.5f, %.5f), Bernstein (%.5f, %.5f)", R2D(ph.x), R2D(ph.y), ex, ey);
    CHECK(p0.x == b.p[0].x && p0.y == b.p[0].y, "B(0) not P0");
    CHECK(p1.x == b.p[3].x && p1.y == b.p[3].y, "B(1) not P3");
    CHECK(fabs(R2D(ph.x) - ex) < 1e-3 && fabs(R2D(ph.y) - ey) < 1e-3, "B(0.3) off");
}

TEST(sample_spacing_is_respected)
{
    int n = make_circle(g_pts, 200, 200, 100, 0.5), ns, k;
    double me, dense;
    pc_bezier *s = fit(g_pts, n, NULL, 0, 0.5, &ns, &me, &dense);
    double sp[3] = { 2.0, 1.0, 0.3 };
    if (!s) return;
    for (k = 0; k < 3; k++) {
        cnt_alloc c;
        pc_allocator a = cnt_make(&c);
        pc_point *q = NULL;
        int m = 0, i;
        double gap = 0, mind = 1e30;
        pc_status st = pc_bezier_sample(s, ns, D2R(sp[k]), &a, &q, &m);
        CHECK(st == PC_OK, "status %s", pc_status_str(st));
        if (st != PC_OK) continue;
        for (i = 0; i < m; i++) {
            double d = hypot(R2D(q[(i + 1) % m].x) - R2D(q[i].x), R2D(q[(i + 1) % m].y) - R2D(q[i].y));
            if (d > gap) gap = d;
            if (d < mind) mind = d;
        }
        NOTE("spacing %.2f: %d points (perimeter / spacing = %.0f), gaps %.4f..%.4f",
             sp[k], m, 2 * PI * 100 / sp[k], mind, gap);
        CHECK(gap <= sp[k] + 1e-4, "gap %.5f > %.2f", gap, sp[k]);
        CHECK(m <= 2 * (int)(2 * PI * 100 / sp[k]) + 4 * ns, "too many points %d", m);
        CHECK(q[0].x == s[0].p[0].x && q[0].y == s[0].p[0].y, "first sample is not the chain start");
        a.free(a.user, q);
        CHECK(c.live == 0, "leak %ld", c.live);
    }
    free(s);
}

TEST(bad_input_gives_named_status_and_no_leak)
{
    cnt_alloc c;
    pc_allocator a = cnt_make(&c);
    pc_bezier *s = (pc_bezier *)&c; /* must be reset to NULL */
    pc_point *q = NULL;
    int ns = 7, m = 0, br_bad = 5;
    pc_real me = PC_RI(3);
    pc_point same[5];
    int i;
    for (i = 0; i < 5; i++) { g_pts[i] = P(10 * i, 10 * (i % 2)); same[i] = P(5, 5); }
    CHECK(pc_bezier_fit(NULL, 5, NULL, 0, 0, &a, &s, &ns, &me) == PC_ERR_ARG, "NULL pts");
    CHECK(s == NULL && ns == 0 && me == 0, "outputs not emptied");
    CHECK(pc_bezier_fit(g_pts, 5, NULL, 0, 0, &a, NULL, &ns, &me) == PC_ERR_ARG, "NULL segs");
    CHECK(pc_bezier_fit(g_pts, 5, NULL, 0, 0, &a, &s, NULL, &me) == PC_ERR_ARG, "NULL n_segs");
    CHECK(pc_bezier_fit(g_pts, 5, NULL, 2, 0, &a, &s, &ns, &me) == PC_ERR_ARG, "NULL breaks with n_breaks 2");
    CHECK(pc_bezier_fit(g_pts, 5, &br_bad, 1, 0, &a, &s, &ns, &me) == PC_ERR_ARG, "break index 5 of 5");
    CHECK(pc_bezier_fit(g_pts, 1, NULL, 0, 0, &a, &s, &ns, &me) == PC_ERR_SIZE, "n = 1");
    CHECK(pc_bezier_fit(g_pts, 0, NULL, 0, 0, &a, &s, &ns, &me) == PC_ERR_SIZE, "n = 0");
    CHECK(pc_bezier_fit(g_pts, 5, NULL, 0, PC_RI(-1), &a, &s, &ns, &me) == PC_ERR_RANGE, "err_max -1");
    CHECK(pc_bezier_fit(same, 5, NULL, 0, 0, &a, &s, &ns, &me) == PC_ERR_DEGENERATE, "all points equal");
    CHECK(s == NULL && ns == 0, "outputs not emptied");
    CHECK(pc_bezier_sample(NULL, 1, PC_RI(1), &a, &q, &m) == PC_ERR_ARG, "sample NULL");
    CHECK(pc_bezier_sample((pc_bezier *)g_pts, 0, PC_RI(1), &a, &q, &m) == PC_ERR_SIZE, "sample 0 segments");
    CHECK(pc_bezier_sample((pc_bezier *)g_pts, 1, 0, &a, &q, &m) == PC_ERR_RANGE, "sample spacing 0");
    CHECK(q == NULL && m == 0, "sample outputs not emptied");
    NOTE("allocations made %ld, live %ld", c.total, c.live);
    CHECK(c.live == 0, "leak: %ld live", c.live);
}

TEST(two_points_and_duplicates_fit_as_straight_segments)
{
    pc_point pts[6];
    int ns;
    double me, dense;
    pc_bezier *s;
    pts[0] = P(10, 10); pts[1] = P(10, 10); pts[2] = P(60, 10); pts[3] = P(60, 10); pts[4] = P(10, 10);
    s = fit(pts, 5, NULL, 0, 0.5, &ns, &me, &dense);
    if (!s) return;
    NOTE("two distinct points (with duplicates): %d segments, max_error %.4f", ns, me);
    CHECK(ns == 2, "segments %d", ns);
    free(s);
}

int main(void)
{
    RUN(circle_r100_fits_within_half_px_with_few_smooth_segments);
    RUN(square_with_corner_breaks_keeps_exact_corners_and_straight_sides);
    RUN(exact_cubic_shape_is_recovered);
    RUN(a_long_run_into_a_bend_fits_within_a_quarter_of_err_max_on_average);
    RUN(rounded_rectangle_fits_within_half_px);
    RUN(wavy_curve_fits_within_half_px);
    RUN(tighter_err_max_needs_more_segments);
    RUN(fitted_circle_area_and_length_match_pi_r2_and_2_pi_r);
    RUN(exact_cubic_area_and_length_match_closed_forms);
    RUN(bezier_point_matches_bernstein_form);
    RUN(sample_spacing_is_respected);
    RUN(bad_input_gives_named_status_and_no_leak);
    RUN(two_points_and_duplicates_fit_as_straight_segments);
    return TEST_SUMMARY();
}
