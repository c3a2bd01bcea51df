/* test_transform.c - section 3 transforms (tapes, three points), least
   squares, projective DLT, inverse / composition, panels under transforms,
   and the landmark warp on fixtures/patterns-dev/resize.json. References are
   computed here in double, independently of the library. */
#include "panelcut.h"
#include "pc_test.h"
#include "pct_eval.h"
#include <math.h>

#ifdef PANELCUT_FIXED
#define R2D(v) ((double)(v) / 65536.0)
#define D2R(d) ((pc_real)llround((d) * 65536.0))
#define EXACT_TOL 0.02   /* Q16.16: matrix entries rounded to 2^-16 */
#define PROJ_TOL 0.08
#else
#define R2D(v) ((double)(v))
#define D2R(d) ((pc_real)(d))
#define EXACT_TOL 1e-4
#define PROJ_TOL 1e-3
#endif

static pc_point P(double x, double y) { return pc_point_make(D2R(x), D2R(y)); }
static void H_apply(const double *H, double x, double y, double *u, double *v)
{ double w = H[6] * x + H[7] * y + H[8]; *u = (H[0] * x + H[1] * y + H[2]) / w; *v = (H[3] * x + H[4] * y + H[5]) / w; }
static double err_to(const pc_transform *t, double x, double y, double u, double v)
{ pc_point q = pc_transform_apply(t, P(x, y)); return hypot(R2D(q.x) - u, R2D(q.y) - v); }

static unsigned rng = 12345;
static double rnd(void) { rng = rng * 1103515245u + 12345u; return ((rng >> 8) & 0xffff) / 65535.0; }

static double recover(const double *H, pc_transform_kind kind, int n, double *on_pairs)
{
    static const double spread[4][2] = { { 50, 40 }, { 450, 50 }, { 440, 420 }, { 60, 400 } };
    pc_point s[16], d[16];
    double src[16][2], mx = 0;
    int i, refl = 0;
    pc_transform t;
    pc_status st;
    for (i = 0; i < n; i++) {
        double u, v;
        src[i][0] = i < 4 ? spread[i][0] : 50 + 400 * rnd(); src[i][1] = i < 4 ? spread[i][1] : 40 + 380 * rnd();
        H_apply(H, src[i][0], src[i][1], &u, &v);
        s[i] = P(src[i][0], src[i][1]); d[i] = P(u, v);
    }
    st = kind == PC_TRANSFORM_SIMILARITY ? pc_transform_fit_similarity(s, d, n, &t, NULL)
       : kind == PC_TRANSFORM_AFFINE ? pc_transform_fit_affine(s, d, n, &t, NULL, &refl)
       : pc_transform_fit_projective(s, d, n, &t, NULL, &refl);
    CHECK(st == PC_OK, "%s", pc_status_str(st));
    *on_pairs = 0;
    for (i = 0; i < n; i++) {
        double e = hypot(R2D(pc_transform_apply(&t, s[i]).x) - R2D(d[i].x), R2D(pc_transform_apply(&t, s[i]).y) - R2D(d[i].y));
        if (e > *on_pairs) *on_pairs = e;
    }
    /* error on a grid of other points */
    for (i = 0; i < 64; i++) {
        double x = 50 + 400 * (i % 8) / 7.0, y = 40 + 380 * (i / 8) / 7.0, u, v;
        H_apply(H, x, y, &u, &v);
        if (err_to(&t, x, y, u, v) > mx) mx = err_to(&t, x, y, u, v);
    }
    return mx;
}

TEST(exact_pairs_recover_the_transform)
{
    double th = 0.3, sc = 1.17;
    double Hs[9] = { sc * cos(th), -sc * sin(th), 35.5, sc * sin(th), sc * cos(th), -20.25, 0, 0, 1 };
    double Ha[9] = { 1.1, 0.2, 12.0, -0.15, 0.9, 40.0, 0, 0, 1 };
    double Hp[9] = { 0.95, 0.05, 20.0, -0.03, 1.02, 10.0, 1.2e-4, -0.8e-4, 1 };
    double q[6];
    double es2 = recover(Hs, PC_TRANSFORM_SIMILARITY, 2, &q[0]), es = recover(Hs, PC_TRANSFORM_SIMILARITY, 10, &q[1]);
    double ea3 = recover(Ha, PC_TRANSFORM_AFFINE, 3, &q[2]), ea = recover(Ha, PC_TRANSFORM_AFFINE, 10, &q[3]);
    double ep4 = recover(Hp, PC_TRANSFORM_PROJECTIVE, 4, &q[4]), ep = recover(Hp, PC_TRANSFORM_PROJECTIVE, 12, &q[5]);
    NOTE("max error on the pairs: similarity 2pt %.2e, 10pt %.2e; affine 3pt %.2e, 10pt %.2e; projective 4pt %.2e, 12pt %.2e px (bounds %.0e / %.0e)",
         q[0], q[1], q[2], q[3], q[4], q[5], EXACT_TOL, PROJ_TOL);
    NOTE("max error over a 400 x 380 px grid (coordinates below 500 px: float's ulp at 1024 is 1.2e-4): similarity %.2e %.2e; affine %.2e %.2e; projective %.2e %.2e px",
         es2, es, ea3, ea, ep4, ep);
    CHECK(q[0] < EXACT_TOL && q[1] < EXACT_TOL, "similarity %.3e %.3e", q[0], q[1]);
    CHECK(q[2] < EXACT_TOL && q[3] < EXACT_TOL, "affine %.3e %.3e", q[2], q[3]);
    CHECK(q[4] < PROJ_TOL && q[5] < PROJ_TOL, "projective %.3e %.3e", q[4], q[5]);
    CHECK(es2 < 4 * EXACT_TOL && es < 4 * EXACT_TOL && ea3 < 4 * EXACT_TOL && ea < 4 * EXACT_TOL, "grid");
    CHECK(ep4 < 4 * PROJ_TOL && ep < 4 * PROJ_TOL, "grid projective");
}

TEST(paper_tape_form_is_nonreflective_similarity)
{
    pc_transform t;
    CHECK(pc_transform_similarity_2pt(P(10, 10), P(110, 10), P(50, 50), P(50, 250), &t) == PC_OK, "fit");
    NOTE("tape 100 px -> 200 px rotated 90 deg: h1 %.5f h2 %.5f tx %.3f ty %.3f", R2D(t.m[0]), R2D(t.m[1]), R2D(t.m[2]), R2D(t.m[5]));
    CHECK(t.m[3] == -t.m[1] && t.m[4] == t.m[0], "[h1 h2; -h2 h1]");
    CHECK(fabs(R2D(t.m[0])) < 1e-4 && fabs(R2D(t.m[1]) + 2) < 1e-4, "h1 0, h2 -2");
    CHECK(err_to(&t, 60, 10, 50, 150) < EXACT_TOL, "midpoint");
}

TEST(least_squares_matches_double_reference_on_noisy_pairs)
{
    enum { N = 40 };
    pc_point s[N], d[N];
    double sx[N], sy[N], dx[N], dy[N], ref_rms_s, ref_rms_a, worst_s = 0, worst_a = 0;
    int i, k;
    pc_transform ts, ta;
    pc_real rs, ra;
    double A[9] = { 1.05, 0.12, 30, -0.08, 0.93, -12, 0, 0, 1 };
    for (i = 0; i < N; i++) {
        sx[i] = 50 + 800 * rnd(); sy[i] = 40 + 600 * rnd();
        dx[i] = A[0] * sx[i] + A[1] * sy[i] + A[2] + 3 * (rnd() - 0.5);
        dy[i] = A[3] * sx[i] + A[4] * sy[i] + A[5] + 3 * (rnd() - 0.5);
        s[i] = P(sx[i], sy[i]); d[i] = P(dx[i], dy[i]);
    }
    CHECK(pc_transform_fit_similarity(s, d, N, &ts, &rs) == PC_OK, "sim");
    CHECK(pc_transform_fit_affine(s, d, N, &ta, &ra, NULL) == PC_OK, "aff");
    {   /* reference similarity: 4x4 normal equations in double, x = [h1 h2 tx ty] */
        double M[4][5] = { { 0 } }, e = 0;
        int r, c;
        for (i = 0; i < N; i++) {
            double rows[2][5] = { { sx[i], sy[i], 1, 0, dx[i] }, { sy[i], -sx[i], 0, 1, dy[i] } };
            for (k = 0; k < 2; k++) for (r = 0; r < 4; r++) for (c = 0; c < 5; c++) M[r][c] += rows[k][r] * rows[k][c];
        }
        for (c = 0; c < 4; c++) for (r = 0; r < 4; r++) if (r != c) {
            double f = M[r][c] / M[c][c]; for (k = 0; k < 5; k++) M[r][k] -= f * M[c][k];
        }
        for (i = 0; i < N; i++) {
            double h1 = M[0][4] / M[0][0], h2 = M[1][4] / M[1][1], tx = M[2][4] / M[2][2], ty = M[3][4] / M[3][3];
            double u = h1 * sx[i] + h2 * sy[i] + tx, v = -h2 * sx[i] + h1 * sy[i] + ty;
            double de = err_to(&ts, sx[i], sy[i], u, v);
            if (de > worst_s) worst_s = de;
            e += (u - dx[i]) * (u - dx[i]) + (v - dy[i]) * (v - dy[i]);
        }
        ref_rms_s = sqrt(e / N);
    }
    {   /* reference affine: 3x3 normal equations per axis */
        double M[3][5] = { { 0 } }, e = 0, X[2][3];
        int r, c;
        for (i = 0; i < N; i++) {
            double row[5] = { sx[i], sy[i], 1, dx[i], dy[i] };
            for (r = 0; r < 3; r++) for (c = 0; c < 5; c++) M[r][c] += row[r] * row[c];
        }
        for (c = 0; c < 3; c++) for (r = 0; r < 3; r++) if (r != c) {
            double f = M[r][c] / M[c][c]; for (k = 0; k < 5; k++) M[r][k] -= f * M[c][k];
        }
        for (k = 0; k < 3; k++) { X[0][k] = M[k][3] / M[k][k]; X[1][k] = M[k][4] / M[k][k]; }
        for (i = 0; i < N; i++) {
            double u = X[0][0] * sx[i] + X[0][1] * sy[i] + X[0][2], v = X[1][0] * sx[i] + X[1][1] * sy[i] + X[1][2];
            double de = err_to(&ta, sx[i], sy[i], u, v);
            if (de > worst_a) worst_a = de;
            e += (u - dx[i]) * (u - dx[i]) + (v - dy[i]) * (v - dy[i]);
        }
        ref_rms_a = sqrt(e / N);
    }
    NOTE("similarity: rms %.4f px (reference %.4f), largest deviation from the reference map %.2e px", R2D(rs), ref_rms_s, worst_s);
    NOTE("affine: rms %.4f px (reference %.4f), largest deviation %.2e px", R2D(ra), ref_rms_a, worst_a);
    CHECK(fabs(R2D(rs) - ref_rms_s) < 1e-3 + EXACT_TOL && worst_s < 10 * EXACT_TOL + 1e-3, "sim %.3e", worst_s);
    CHECK(fabs(R2D(ra) - ref_rms_a) < 1e-3 + EXACT_TOL && worst_a < 10 * EXACT_TOL + 1e-3, "aff %.3e", worst_a);
}

TEST(inverse_round_trip_and_composition)
{
    double Hp[9] = { 0.95, 0.05, 20.0, -0.03, 1.02, 10.0, 1.2e-4, -0.8e-4, 1 };
    pc_point s[4], d[4], tri_s[3] = { { 0 } }, tri_d[3] = { { 0 } };
    pc_transform tp, ti, ta, tai, tc;
    double worst_p = 0, worst_a = 0, worst_c = 0;
    int i;
    double cs[4][2] = { { 100, 100 }, { 800, 120 }, { 760, 650 }, { 90, 600 } };
    for (i = 0; i < 4; i++) {
        double u, v; H_apply(Hp, cs[i][0], cs[i][1], &u, &v);
        s[i] = P(cs[i][0], cs[i][1]); d[i] = P(u, v);
    }
    tri_s[0] = P(0, 0); tri_s[1] = P(500, 30); tri_s[2] = P(40, 400);
    tri_d[0] = P(20, 10); tri_d[1] = P(560, 90); tri_d[2] = P(-10, 470);
    CHECK(pc_transform_fit_projective(s, d, 4, &tp, NULL, NULL) == PC_OK, "proj");
    CHECK(pc_transform_invert(&tp, &ti) == PC_OK, "inv");
    CHECK(pc_transform_affine_3pt(tri_s, tri_d, &ta, NULL) == PC_OK, "aff");
    CHECK(pc_transform_invert(&ta, &tai) == PC_OK, "inv aff");
    CHECK(pc_transform_compose(&ta, &tp, &tc) == PC_OK, "compose");
    for (i = 0; i < 50; i++) {
        double x = 100 + 600 * rnd(), y = 100 + 500 * rnd();
        pc_point p = P(x, y), q = pc_transform_apply(&ti, pc_transform_apply(&tp, p));
        pc_point r = pc_transform_apply(&tai, pc_transform_apply(&ta, p));
        pc_point c1 = pc_transform_apply(&tc, p), c2 = pc_transform_apply(&tp, pc_transform_apply(&ta, p));
        double e1 = hypot(R2D(q.x) - x, R2D(q.y) - y), e2 = hypot(R2D(r.x) - x, R2D(r.y) - y);
        double e3 = hypot(R2D(c1.x) - R2D(c2.x), R2D(c1.y) - R2D(c2.y));
        if (e1 > worst_p) worst_p = e1;
        if (e2 > worst_a) worst_a = e2;
        if (e3 > worst_c) worst_c = e3;
    }
    NOTE("T^-1(T(p)) - p: projective %.2e px, affine %.2e px; compose vs sequential %.2e px", worst_p, worst_a, worst_c);
    CHECK(worst_a < 2 * EXACT_TOL, "affine %.3e", worst_a);
    CHECK(worst_p < 2 * PROJ_TOL, "projective %.3e", worst_p);
    CHECK(worst_c < 2 * PROJ_TOL, "compose %.3e", worst_c);
}

TEST(degenerate_input_gets_its_status)
{
    pc_transform t;
    pc_point a[4], b[4];
    int refl = 0;
    a[0] = P(0, 0); a[1] = P(10, 0); a[2] = P(20, 0); a[3] = P(5, 9);
    b[0] = P(1, 1); b[1] = P(30, 2); b[2] = P(4, 40); b[3] = P(50, 50);
    CHECK(pc_transform_similarity_2pt(a[0], a[0], b[0], b[1], &t) == PC_ERR_DEGENERATE, "zero-length tape");
    CHECK(pc_transform_similarity_2pt(a[0], a[1], b[0], b[0], &t) == PC_ERR_DEGENERATE, "zero-length target tape");
    CHECK(pc_transform_affine_3pt(a, b, &t, NULL) == PC_ERR_DEGENERATE, "collinear triple");
    CHECK(pc_transform_fit_affine(a, b, 2, &t, NULL, NULL) == PC_ERR_ARG, "too few for affine");
    CHECK(pc_transform_fit_similarity(a, b, 1, &t, NULL) == PC_ERR_ARG, "too few for similarity");
    CHECK(pc_transform_fit_projective(a, b, 3, &t, NULL, NULL) == PC_ERR_ARG, "too few for projective");
    CHECK(pc_transform_fit_projective(a, b, 4, &t, NULL, NULL) == PC_ERR_DEGENERATE, "projective with collinear triple");
    a[1] = a[0]; a[2] = P(5, 9);
    CHECK(pc_transform_affine_3pt(a, b, &t, NULL) == PC_ERR_DEGENERATE, "coincident");
#ifndef PANELCUT_FIXED
    a[1] = pc_point_make(NAN, 0);
    CHECK(pc_transform_fit_similarity(a, b, 2, &t, NULL) == PC_ERR_ARG, "NaN");
    a[1] = pc_point_make(INFINITY, 0);
    CHECK(pc_transform_fit_affine(a, b, 3, &t, NULL, NULL) == PC_ERR_ARG, "inf");
#endif
    {   /* a singular transform cannot be inverted */
        pc_transform z = pc_transform_identity(), zi;
        z.m[0] = z.m[4] = 0; z.kind = PC_TRANSFORM_AFFINE;
        CHECK(pc_transform_invert(&z, &zi) == PC_ERR_SINGULAR, "singular inverse");
    }
    {   /* a mirror: similarity stays nonreflective, affine reports it */
        pc_point s3[3], d3[3];
        pc_real rms;
        s3[0] = P(0, 0); s3[1] = P(100, 0); s3[2] = P(0, 100);
        d3[0] = P(0, 0); d3[1] = P(-100, 0); d3[2] = P(0, 100);
        CHECK(pc_transform_affine_3pt(s3, d3, &t, &refl) == PC_OK && refl == 1, "affine mirror reported");
        CHECK(pc_transform_fit_similarity(s3, d3, 3, &t, &rms) == PC_OK, "similarity fit");
        NOTE("mirror fitted by the nonreflective similarity: det %.3f, rms %.2f px", R2D(t.m[0]) * R2D(t.m[4]) - R2D(t.m[1]) * R2D(t.m[3]), R2D(rms));
        CHECK(R2D(t.m[0]) * R2D(t.m[4]) - R2D(t.m[1]) * R2D(t.m[3]) >= 0, "no reflection");
    }
}

/* a panel of two cubic segments forming a closed blob, plus a dart */
static void make_panel(pc_panel *p, pc_bezier *seg, pc_dart *dart)
{
    memset(p, 0, sizeof *p);
    seg[0].p[0] = P(100, 100); seg[0].p[1] = P(300, 40); seg[0].p[2] = P(500, 120); seg[0].p[3] = P(520, 300);
    seg[1].p[0] = P(520, 300); seg[1].p[1] = P(400, 480); seg[1].p[2] = P(150, 420); seg[1].p[3] = P(100, 100);
    dart->apex = P(300, 250); dart->legs[0] = P(280, 80); dart->legs[1] = P(320, 80);
    p->segments = seg; p->n_segments = 2; p->darts = dart; p->n_darts = 1;
    p->click = P(300, 70);
}

TEST(affine_maps_bezier_control_points_exactly)
{
    pc_bezier seg[2]; pc_dart dart; pc_panel in, out;
    pc_point s3[3], d3[3];
    pc_transform t;
    double worst = 0;
    int i, k;
    make_panel(&in, seg, &dart);
    s3[0] = P(100, 100); s3[1] = P(520, 300); s3[2] = P(150, 420);
    d3[0] = P(130, 90); d3[1] = P(600, 350); d3[2] = P(120, 500);
    CHECK(pc_transform_affine_3pt(s3, d3, &t, NULL) == PC_OK, "fit");
    CHECK(pc_panel_transform(&in, &t, 0, NULL, &out) == PC_OK, "transform");
    for (k = 0; k < 2; k++)
        for (i = 0; i <= 20; i++) {
            pc_real tt = PC_RQ(i, 20);
            pc_point a = pc_transform_apply(&t, pc_bezier_point(&seg[k], tt)), b = pc_bezier_point(&out.segments[k], tt);
            double e = hypot(R2D(a.x) - R2D(b.x), R2D(a.y) - R2D(b.y));
            if (e > worst) worst = e;
        }
    NOTE("T(B(t)) vs B_T(t), 42 samples: %.2e px; area %.1f -> %.1f px^2 (det %.4f)", worst,
         R2D(pc_bezier_chain_area(seg, 2)), R2D(out.area), R2D(t.m[0]) * R2D(t.m[4]) - R2D(t.m[1]) * R2D(t.m[3]));
    CHECK(worst < 4 * EXACT_TOL + 1e-3, "worst %.3e", worst);
    CHECK(out.n_darts == 1 && hypot(R2D(out.darts[0].apex.x) - R2D(pc_transform_apply(&t, dart.apex).x), 0) < 1e-9, "dart");
    pc_panel_free(&out);
}

TEST(projective_refit_adds_at_most_err_max)
{
    pc_bezier seg[2]; pc_dart dart; pc_panel in, out;
    pc_point s[4], d[4], *pts = NULL;
    pc_transform t;
    int i, n = 0;
    double worst = 0;
    make_panel(&in, seg, &dart);
    s[0] = P(100, 60); s[1] = P(540, 60); s[2] = P(540, 480); s[3] = P(100, 480);
    d[0] = P(120, 80); d[1] = P(500, 50); d[2] = P(560, 520); d[3] = P(90, 470);
    CHECK(pc_transform_fit_projective(s, d, 4, &t, NULL, NULL) == PC_OK, "fit");
    CHECK(pc_panel_transform(&in, &t, PC_RQ(1, 2), NULL, &out) == PC_OK, "transform");
    CHECK(pc_bezier_sample(out.segments, out.n_segments, PC_RQ(1, 4), NULL, &pts, &n) == PC_OK, "sample");
    {   /* distance from the exactly mapped curve (dense) to the refitted chain */
        pct_pt *poly = (pct_pt *)malloc((size_t)n * sizeof *poly);
        for (i = 0; i < n; i++) { poly[i].x = R2D(pts[i].x); poly[i].y = R2D(pts[i].y); }
        for (i = 0; i < 400; i++) {
            pc_point q = pc_transform_apply(&t, pc_bezier_point(&seg[i / 200], PC_RQ(i % 200, 200)));
            pct_pt qq; double e;
            qq.x = R2D(q.x); qq.y = R2D(q.y);
            e = pct_dist_brute(qq, poly, n);
            if (e > worst) worst = e;
        }
        free(poly);
    }
    NOTE("projective: %d segments, fit max error %.3f px, mapped curve to refit %.3f px (err_max 0.5)",
         out.n_segments, R2D(out.diag.bezier_max_error), worst);
    CHECK(worst <= 0.6, "added %.3f", worst);
    pc_free(NULL, pts);
    pc_panel_free(&out);
}

/* ---- landmark warps on patterns-dev/resize.json ------------------------ */
/* mean_t2p of pct_score_panel(B, m, n) (the mean distance from B's true
   outline points to the closed polyline m), computed alone: the same grid
   over m, the same queries summed in the same order, so the same double;
   1e9 where pct_score_panel fails. The symmetric half (a grid over B's full
   outline per call), the maxima and the percentiles it also computes are
   not used here and were 99 % of this test's time (53 min under memcheck). */
static double score_pts(const pct_tpanel *B, const pct_pt *m, int n)
{
    pct_seggrid g;
    double sum = 0;
    int i, nt = B->n_outline;
    if (nt < 1 || n < 1 || pct_seggrid_build(&g, m, n)) return 1e9;
    for (i = 0; i < nt; i++) sum += pct_seggrid_dist(&g, B->outline[i], NULL);
    pct_seggrid_free(&g);
    return sum / nt;
}

/* A search that keeps only a score below `bound` needs the exact figure
   for those alone. The distance to m is 1-Lipschitz, so from the exact
   distances at every SCORE_K-th point of B (samples), each other point j
   has d_j >= d_s - |q_j - q_s| for its samples s before and after: a lower
   bound on the sum. While the exact sum runs (in the same order, so the
   same double as score_pts), its partial sum plus the lower bound of the
   points still to come is checked every 64 points; once it exceeds
   bound * nt (with a 1e-9 relative margin, far above the rounding of these
   sums), the score is known to be >= bound and that figure is returned
   (never kept). Any score below bound is exact. */
#define SCORE_K 16
#define SCORE_K0 64               /* a first, coarser bound (every 4th sample) */
typedef struct score_ctx {
    const pct_tpanel *B;
    double *gap_prev, *gap_next;  /* |q_j - q_s| to the samples before/after j (per B) */
    double *gap0_prev, *gap0_next; /* the same for the coarse samples */
    double *ds, *lb_suffix;       /* per call: sample distances, suffix sums of the bounds */
} score_ctx;

/* The lower bound of the sum from the coarse samples alone (every
   SCORE_K0-th point, already in c->ds). */
static double score_coarse_bound(const score_ctx *c)
{
    int i, nt = c->B->n_outline;
    double sum = 0;
    for (i = 0; i < nt; i++) {
        int s = i / SCORE_K0 * SCORE_K0, sn = s + SCORE_K0 < nt ? s + SCORE_K0 : 0;
        double lb = c->ds[s / SCORE_K] - c->gap0_prev[i], l2 = c->ds[sn / SCORE_K] - c->gap0_next[i];
        if (l2 > lb) lb = l2;
        if (lb > 0) sum += lb;
    }
    return sum;
}

static int score_ctx_init(score_ctx *c, const pct_tpanel *B)
{
    int j, nt = B->n_outline, ns = (nt + SCORE_K - 1) / SCORE_K;
    memset(c, 0, sizeof *c);
    c->B = B;
    if (nt < 1) return 0;
    c->gap_prev = (double *)malloc((size_t)nt * sizeof(double));
    c->gap_next = (double *)malloc((size_t)nt * sizeof(double));
    c->ds = (double *)malloc((size_t)ns * sizeof(double));
    c->lb_suffix = (double *)malloc(((size_t)nt + 1) * sizeof(double));
    c->gap0_prev = (double *)malloc((size_t)nt * sizeof(double));
    c->gap0_next = (double *)malloc((size_t)nt * sizeof(double));
    if (!c->gap_prev || !c->gap_next || !c->ds || !c->lb_suffix || !c->gap0_prev || !c->gap0_next) return -1;
    for (j = 0; j < nt; j++) {
        int sp = j / SCORE_K * SCORE_K, sn = sp + SCORE_K < nt ? sp + SCORE_K : 0;
        pct_pt q = B->outline[j], a = B->outline[sp], b = B->outline[sn];
        c->gap_prev[j] = sqrt((q.x - a.x) * (q.x - a.x) + (q.y - a.y) * (q.y - a.y));
        c->gap_next[j] = sqrt((q.x - b.x) * (q.x - b.x) + (q.y - b.y) * (q.y - b.y));
        sp = j / SCORE_K0 * SCORE_K0; sn = sp + SCORE_K0 < nt ? sp + SCORE_K0 : 0;
        a = B->outline[sp]; b = B->outline[sn];
        c->gap0_prev[j] = sqrt((q.x - a.x) * (q.x - a.x) + (q.y - a.y) * (q.y - a.y));
        c->gap0_next[j] = sqrt((q.x - b.x) * (q.x - b.x) + (q.y - b.y) * (q.y - b.y));
    }
    return 0;
}

static void score_ctx_free(score_ctx *c)
{
    free(c->gap_prev); free(c->gap_next); free(c->gap0_prev); free(c->gap0_next);
    free(c->ds); free(c->lb_suffix); memset(c, 0, sizeof *c);
}

static double score_pts_below(score_ctx *c, const pct_pt *m, int n, double bound)
{
    const pct_tpanel *B = c->B;
    pct_seggrid g;
    double sum = 0, lim;
    int i, nt = B->n_outline, ns = (nt + SCORE_K - 1) / SCORE_K;
    if (nt < 1 || n < 1 || pct_seggrid_build(&g, m, n)) return 1e9;
    lim = bound * nt * (1 + 1e-9);
    for (i = 0; i < nt; i += SCORE_K0) c->ds[i / SCORE_K] = pct_seggrid_dist(&g, B->outline[i], NULL);
    if (bound < 1e300 && (sum = score_coarse_bound(c)) > lim) { pct_seggrid_free(&g); return sum / nt; }
    sum = 0;
    for (i = 0; i < ns; i++) if (i * SCORE_K % SCORE_K0) c->ds[i] = pct_seggrid_dist(&g, B->outline[i * SCORE_K], NULL);
    c->lb_suffix[nt] = 0;
    for (i = nt - 1; i >= 0; i--) {
        int s = i / SCORE_K, sn = (s + 1) * SCORE_K < nt ? s + 1 : 0;
        double lb, l2;
        if (i % SCORE_K == 0) lb = c->ds[s];
        else {
            lb = c->ds[s] - c->gap_prev[i]; l2 = c->ds[sn] - c->gap_next[i];
            if (l2 > lb) lb = l2;
            if (lb < 0) lb = 0;
        }
        c->lb_suffix[i] = c->lb_suffix[i + 1] + lb;
    }
    if (c->lb_suffix[0] > lim) { pct_seggrid_free(&g); return c->lb_suffix[0] / nt; }
    for (i = 0; i < nt; i++) {
        sum += i % SCORE_K == 0 ? c->ds[i / SCORE_K] : pct_seggrid_dist(&g, B->outline[i], NULL);
        if ((i & 63) == 63 && sum + c->lb_suffix[i + 1] > lim) { sum += c->lb_suffix[i + 1]; break; }
    }
    pct_seggrid_free(&g);
    return sum / nt;
}

/* pct_score_panel(B, ...) also fails when B's own outline gives no grid
   (a non-finite or huge coordinate): checked once per panel. */
static int outline_scorable(const pct_tpanel *B)
{
    pct_seggrid g;
    if (B->n_outline < 1 || pct_seggrid_build(&g, B->outline, B->n_outline)) return 0;
    pct_seggrid_free(&g);
    return 1;
}

static void map_outline(const pc_transform *t, const pct_tpanel *A, pct_pt *m, int step, int *n)
{
    int i, k = 0;
    for (i = 0; i < A->n_outline; i += step) {
        pc_point q = pc_transform_apply(t, P(A->outline[i].x, A->outline[i].y));
        m[k].x = R2D(q.x); m[k].y = R2D(q.y); k++;
    }
    *n = k;
}

TEST(warp_within_one_px_on_resize_pairs)
{
    pct_json r; char err[256], path[512];
    const pct_json *pairs;
    int q, np, over = 0;
    double sum_tape = 0, sum_aff = 0, sum_warp = 0, sum_tps = 0, worst = 0;
    if (pct_json_load_file(PCT_FIXTURES "patterns-dev/resize.json", &r, err, sizeof err)) { CHECK(0, "%s", err); return; }
    pairs = pct_json_get(&r, "pairs");
    np = pct_json_len(pairs);
    for (q = 0; q < np; q++) {
        const pct_json *p = pct_json_at(pairs, q), *ja = pct_json_get(p, "a"), *jb = pct_json_get(p, "b");
        const pct_json *cl = pct_json_get(p, "common_landmarks");
        pct_sheet sa, sb; pct_tpanel *A = NULL, *B = NULL;
        pc_point ls[64], ld[64];
        int i, j, k, n = 0, nm;
        pct_pt *m;
        score_ctx sc;
        double best2 = 1e9, best3 = 1e9, warp = 1e9, tps = 1e9;
        int b2[2] = { 0, 0 }, b3[3] = { 0, 0, 0 };
        snprintf(path, sizeof path, PCT_FIXTURES "patterns-dev/%s", pct_json_str(pct_json_get(ja, "json")));
        if (pct_sheet_load(path, &sa, err, sizeof err)) { CHECK(0, "%s", err); continue; }
        snprintf(path, sizeof path, PCT_FIXTURES "patterns-dev/%s", pct_json_str(pct_json_get(jb, "json")));
        if (pct_sheet_load(path, &sb, err, sizeof err)) { CHECK(0, "%s", err); pct_sheet_free(&sa); continue; }
        for (i = 0; i < sa.n_panels; i++) if (!strcmp(sa.panels[i].name, pct_json_str(pct_json_get(ja, "panel")))) A = &sa.panels[i];
        for (i = 0; i < sb.n_panels; i++) if (!strcmp(sb.panels[i].name, pct_json_str(pct_json_get(jb, "panel")))) B = &sb.panels[i];
        CHECK(A && B, "panels of pair %d", q);
        if (!A || !B) { pct_sheet_free(&sa); pct_sheet_free(&sb); continue; }
        CHECK(outline_scorable(B), "outline of %s in pair %d", B->name, q);
        CHECK(score_ctx_init(&sc, B) == 0, "memory");
        for (i = 0; i < pct_json_len(cl) && n < 64; i++) {
            int ia = pct_landmark_find(A, pct_json_str(pct_json_at(cl, i))), ib = pct_landmark_find(B, pct_json_str(pct_json_at(cl, i)));
            if (ia < 0 || ib < 0) continue;
            ls[n] = P(A->landmarks[ia].p.x, A->landmarks[ia].p.y); ld[n] = P(B->landmarks[ib].p.x, B->landmarks[ib].p.y); n++;
        }
        m = (pct_pt *)malloc(((size_t)A->n_outline + 1) * sizeof *m);
        /* best tape (2 landmarks) and best 3 points (affine), searched on every 64th (256th for triples) point, scored on all */
        for (i = 0; i < n; i++) for (j = i + 1; j < n; j++) {
            pc_transform t;
            double s;
            if (pc_transform_similarity_2pt(ls[i], ls[j], ld[i], ld[j], &t) != PC_OK) continue;
            map_outline(&t, A, m, 64, &nm);
            s = score_pts_below(&sc, m, nm, best2);
            if (s < best2) { best2 = s; b2[0] = i; b2[1] = j; }
        }
        for (i = 0; i < n; i++) for (j = i + 1; j < n; j++) for (k = j + 1; k < n; k++) {
            pc_point s3[3], d3[3]; pc_transform t; double s;
            s3[0] = ls[i]; s3[1] = ls[j]; s3[2] = ls[k]; d3[0] = ld[i]; d3[1] = ld[j]; d3[2] = ld[k];
            if (pc_transform_affine_3pt(s3, d3, &t, NULL) != PC_OK) continue;
            map_outline(&t, A, m, 256, &nm);
            s = score_pts_below(&sc, m, nm, best3);
            if (s < best3) { best3 = s; b3[0] = i; b3[1] = j; b3[2] = k; }
        }
        {
            pc_transform t; pc_point s3[3], d3[3];
            if (pc_transform_similarity_2pt(ls[b2[0]], ls[b2[1]], ld[b2[0]], ld[b2[1]], &t) == PC_OK) { map_outline(&t, A, m, 1, &nm); best2 = score_pts(B, m, nm); }
            for (i = 0; i < 3; i++) { s3[i] = ls[b3[i]]; d3[i] = ld[b3[i]]; }
            if (pc_transform_affine_3pt(s3, d3, &t, NULL) == PC_OK) { map_outline(&t, A, m, 1, &nm); best3 = score_pts(B, m, nm); }
        }
        {   /* the plain thin-plate spline, for comparison */
            pc_warp w;
            if (pc_warp_fit(ls, ld, n, NULL, &w) == PC_OK) {
                for (i = 0; i < A->n_outline; i++) {
                    pc_point o = pc_warp_apply(&w, P(A->outline[i].x, A->outline[i].y));
                    m[i].x = R2D(o.x); m[i].y = R2D(o.y);
                }
                tps = score_pts(B, m, A->n_outline);
                pc_warp_free(&w);
            }
        }
        {   /* the panel warp: the true A outline as a panel's boundary */
            pc_panel in, out;
            pc_point *bd = (pc_point *)malloc((size_t)A->n_outline * sizeof *bd), *smp = NULL;
            int ns = 0;
            pc_status st;
            memset(&in, 0, sizeof in);
            for (i = 0; i < A->n_outline; i++) bd[i] = P(A->outline[i].x, A->outline[i].y);
            in.boundary = bd; in.n_boundary = A->n_outline;
            st = pc_panel_warp(&in, ls, ld, n, 0, NULL, &out);
            CHECK(st == PC_OK, "warp %s", pc_status_str(st));
            if (st == PC_OK && pc_panel_sample(&out, PC_RQ(1, 2), NULL, &smp, &ns) == PC_OK) {
                pct_pt *mm = (pct_pt *)malloc((size_t)ns * sizeof *mm);
                for (i = 0; i < ns; i++) { mm[i].x = R2D(smp[i].x); mm[i].y = R2D(smp[i].y); }
                warp = score_pts(B, mm, ns);
                free(mm);
                pc_free(NULL, smp);
            }
            if (st == PC_OK) pc_panel_free(&out);
            free(bd);
        }
        NOTE("%-8s %-22s %2d landmarks: tape %6.2f  affine %6.2f  tps %6.3f  warp %6.3f px", pct_json_str(pct_json_get(p, "design")),
             A->name, n, best2, best3, tps, warp);
        sum_tape += best2; sum_aff += best3; sum_tps += tps; sum_warp += warp;
        if (warp > worst) worst = warp;
        if (warp > 1.0) over++;
        free(m);
        score_ctx_free(&sc);
        pct_sheet_free(&sa); pct_sheet_free(&sb);
    }
    NOTE("mean over %d pairs: tape %.2f, affine %.2f, thin-plate spline %.3f, panel warp %.3f px; worst warp %.3f; pairs over 1 px: %d",
         np, sum_tape / np, sum_aff / np, sum_tps / np, sum_warp / np, worst, over);
    /* Measured: worst 0.72 px (wahid frontLining), mean 0.18 px. Before the
       arcs kept their end directions, 3 pairs were over 1 px (aaron front
       1.27 and back 1.25, breanna back 1.77: their armholes' chords turn
       between the sizes, their ends do not). */
    CHECK(over == 0 && worst < 1.0, "over %d worst %.3f", over, worst);
    /* the plain spline (public pc_warp_fit, and the warp's map for darts and
       landmarks off the outline): 1.08 px in both builds; the fixed build
       gave 7.58 while its kernel weights (up to 3e5) saturated in Q16.16 */
    CHECK(sum_tps / np <= 1.2, "thin-plate spline mean %.3f px", sum_tps / np);
    pct_json_free(&r);
}

/* A drafted panel: a curve from (100, 100) to (100 + W, 100 + H) with a
   horizontal start and a vertical end (handles 0.55 of the width and
   height, as pattern software drafts an armhole), then straight down to
   (100 + W, 400), across to (100, 400) and up; ~1 px spacing. */
static int drafted_outline(double W, double H, double *xy, int cap)
{
    int n = 0, i, k;
    const double x0 = 100, y0 = 100, x3 = 100 + W, y3 = 100 + H;
    const double x1 = x0 + 0.55 * W, y1 = y0, x2 = x3, y2 = y3 - 0.55 * H;
    for (i = 0; i < 400 && n < cap; i++, n++) {
        double t = i / 400.0, u = 1 - t;
        xy[2 * n] = u * u * u * x0 + 3 * u * u * t * x1 + 3 * u * t * t * x2 + t * t * t * x3;
        xy[2 * n + 1] = u * u * u * y0 + 3 * u * u * t * y1 + 3 * u * t * t * y2 + t * t * t * y3;
    }
    for (k = 0; k < (int)(400 - y3) && n < cap; k++, n++) { xy[2 * n] = x3; xy[2 * n + 1] = y3 + k; }
    for (k = 0; k < (int)W && n < cap; k++, n++) { xy[2 * n] = x3 - k; xy[2 * n + 1] = 400; }
    for (k = 0; k < 300 && n < cap; k++, n++) { xy[2 * n] = 100; xy[2 * n + 1] = 400 - k; }
    return n;
}

/* distance from (x, y) to the closed polyline xy[0..n) */
static double dist_to_poly(const double *xy, int n, double x, double y)
{
    double best = 1e18;
    int i;
    for (i = 0; i < n; i++) {
        double ax = xy[2 * i], ay = xy[2 * i + 1], dx = xy[2 * ((i + 1) % n)] - ax, dy = xy[2 * ((i + 1) % n) + 1] - ay;
        double L = dx * dx + dy * dy, t = L > 0 ? ((x - ax) * dx + (y - ay) * dy) / L : 0, ex, ey;
        if (t < 0) t = 0;
        if (t > 1) t = 1;
        ex = ax + t * dx - x; ey = ay + t * dy - y;
        if (ex * ex + ey * ey < best) best = ex * ex + ey * ey;
    }
    return sqrt(best);
}

/* Graded 1.5 times wider at the same height, the curve's chord turns by 12
   degrees but its ends keep their directions: the warp from the four
   corner landmarks must give the wider curve itself, not the narrow one
   turned onto the new chord. */
TEST(warp_keeps_a_drafted_curves_end_directions_when_graded_wider)
{
    static double a[2 * 1200], b[2 * 1200];
    const double W = 120, H = 150, W2 = 180;
    int na = drafted_outline(W, H, a, 1200), nb = drafted_outline(W2, H, b, 1200), i, ns = 0;
    pc_point *bd = (pc_point *)malloc((size_t)na * sizeof *bd), *smp = NULL;
    pc_point src[4], dst[4];
    pc_panel in, out;
    pc_status st;
    double worst = 0, worst_sim = 0;
    src[0] = P(100, 100); src[1] = P(100 + W, 100 + H); src[2] = P(100 + W, 400); src[3] = P(100, 400);
    dst[0] = P(100, 100); dst[1] = P(100 + W2, 100 + H); dst[2] = P(100 + W2, 400); dst[3] = P(100, 400);
    CHECK(bd != NULL, "memory");
    if (!bd) return;
    for (i = 0; i < na; i++) bd[i] = P(a[2 * i], a[2 * i + 1]);
    memset(&in, 0, sizeof in);
    in.boundary = bd; in.n_boundary = na;
    st = pc_panel_warp(&in, src, dst, 4, 0, NULL, &out);
    CHECK(st == PC_OK, "warp %s", pc_status_str(st));
    if (st == PC_OK && pc_panel_sample(&out, PC_RQ(1, 4), NULL, &smp, &ns) == PC_OK) {
        for (i = 0; i < ns; i++) {
            double d = dist_to_poly(b, nb, R2D(smp[i].x), R2D(smp[i].y));
            if (d > worst) worst = d;
        }
        pc_free(NULL, smp);
    }
    if (st == PC_OK) pc_panel_free(&out);
    {   /* the curve moved by the similarity of its chord alone, for comparison */
        pc_transform t;
        CHECK(pc_transform_similarity_2pt(src[0], src[1], dst[0], dst[1], &t) == PC_OK, "similarity");
        for (i = 0; i < 400; i++) {
            pc_point q = pc_transform_apply(&t, bd[i]);
            double d = dist_to_poly(b, nb, R2D(q.x), R2D(q.y));
            if (d > worst_sim) worst_sim = d;
        }
    }
    free(bd);
    NOTE("graded curve: warp at most %.3f px from the wider draft (its chord's similarity: %.2f px)", worst, worst_sim);
    CHECK(worst <= 0.6, "%.3f px", worst); /* measured 0.49 (the end secants, lambda) */
    CHECK(worst_sim >= 4 * worst, "the case must need the end directions: similarity %.2f px", worst_sim);
}

int main(void)
{
    RUN(exact_pairs_recover_the_transform);
    RUN(paper_tape_form_is_nonreflective_similarity);
    RUN(least_squares_matches_double_reference_on_noisy_pairs);
    RUN(inverse_round_trip_and_composition);
    RUN(degenerate_input_gets_its_status);
    RUN(affine_maps_bezier_control_points_exactly);
    RUN(projective_refit_adds_at_most_err_max);
    RUN(warp_within_one_px_on_resize_pairs);
    RUN(warp_keeps_a_drafted_curves_end_directions_when_graded_wider);
    return TEST_SUMMARY();
}
