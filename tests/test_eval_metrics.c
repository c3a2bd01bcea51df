/* test_eval_metrics.c - the evaluation tools themselves: the JSON reader
   (pct_json.h), the scores (pct_eval.h) against analytic shapes and brute
   force, and the self-consistency of every fixture's ground truth. Calls no
   library function. */
#define STB_IMAGE_IMPLEMENTATION
#include <stb_image.h>
#include <dirent.h>
#include <math.h>
#include <time.h>
#include "pc_test.h"
#include "pct_eval.h"

#define PI 3.14159265358979323846

static uint64_t tst_rng = 12345;
static double tst_uni(void)
{
    tst_rng ^= tst_rng << 13; tst_rng ^= tst_rng >> 7; tst_rng ^= tst_rng << 17;
    return (double)(tst_rng >> 11) / 9007199254740992.0;
}

static pct_pt *circle(int n, double cx, double cy, double r)
{
    pct_pt *p = (pct_pt *)malloc((size_t)n * sizeof *p); int i;
    for (i = 0; i < n; i++) { p[i].x = cx + r * cos(2 * PI * i / n); p[i].y = cy + r * sin(2 * PI * i / n); }
    return p;
}
/* axis-aligned square [x0, x0+s]^2 sampled at <= step, clockwise on screen */
static pct_pt *square(double x0, double s, double step, int *n)
{
    int per = (int)ceil(s / step), k, i = 0;
    pct_pt *p = (pct_pt *)malloc((size_t)4 * per * sizeof *p);
    for (k = 0; k < per; k++) { p[i].x = x0 + s * k / per; p[i++].y = x0; }
    for (k = 0; k < per; k++) { p[i].x = x0 + s; p[i++].y = x0 + s * k / per; }
    for (k = 0; k < per; k++) { p[i].x = x0 + s - s * k / per; p[i++].y = x0 + s; }
    for (k = 0; k < per; k++) { p[i].x = x0; p[i++].y = x0 + s - s * k / per; }
    *n = i;
    return p;
}
static pct_tpanel truth_of(pct_pt *pts, int n)
{ pct_tpanel t; memset(&t, 0, sizeof t); t.outline = pts; t.n_outline = n; return t; }

/* ---- JSON ------------------------------------------------------------------ */
TEST(json_reads_values_of_every_type)
{
    const char *doc = " {\"w\": 1850, \"ppm\": -2.5e-1, \"s\": \"a\\\"b\\\\c\\n\\u00e9\\ud83d\\ude00\", \"t\": true, \"f\": false,"
                      " \"z\": null, \"arr\": [[1, 2], [3.5, -4]], \"o\": {\"k\": []}, \"e\": {}} ";
    pct_json j; char err[128]; double x = 0, y = 0;
    int r = pct_json_parse(doc, strlen(doc), &j, err, sizeof err);
    CHECK(r == 0, "parse failed: %s", err);
    if (r) return;
    CHECK(pct_json_num(pct_json_get(&j, "w"), 0) == 1850, "w = %g", pct_json_num(pct_json_get(&j, "w"), 0));
    CHECK(pct_json_num(pct_json_get(&j, "ppm"), 0) == -0.25, "ppm = %g", pct_json_num(pct_json_get(&j, "ppm"), 0));
    CHECK(pct_json_str(pct_json_get(&j, "s")) && !strcmp(pct_json_str(pct_json_get(&j, "s")), "a\"b\\c\n\xc3\xa9\xf0\x9f\x98\x80"),
          "s = '%s'", pct_json_str(pct_json_get(&j, "s")) ? pct_json_str(pct_json_get(&j, "s")) : "(null)");
    CHECK(pct_json_bool(pct_json_get(&j, "t"), -1) == 1 && pct_json_bool(pct_json_get(&j, "f"), -1) == 0, "booleans");
    CHECK(pct_json_get(&j, "z") && pct_json_get(&j, "z")->type == PCT_JNULL, "null");
    CHECK(pct_json_len(pct_json_get(&j, "arr")) == 2, "arr len %d", pct_json_len(pct_json_get(&j, "arr")));
    CHECK(pct_json_point(pct_json_at(pct_json_get(&j, "arr"), 1), &x, &y) == 0 && x == 3.5 && y == -4, "point %g %g", x, y);
    CHECK(pct_json_len(pct_json_get(pct_json_get(&j, "o"), "k")) == 0, "empty array");
    CHECK(pct_json_len(pct_json_get(&j, "e")) == 0, "empty object");
    CHECK(pct_json_get(&j, "missing") == NULL && pct_json_num(NULL, 7) == 7 && pct_json_len(NULL) == -1, "absent members");
    CHECK(pct_json_get(pct_json_get(&j, "w"), "x") == NULL && pct_json_at(&j, 99) == NULL, "wrong-type access is NULL");
    pct_json_free(&j);
}

TEST(json_rejects_malformed_input)
{
    static const char *bad[] = {
        "", "   ", "{", "[", "[1,", "[1,]", "{\"a\":1,}", "{\"a\" 1}", "{a:1}", "{\"a\":}", "[01]", "[-]", "[1.]", "[.5]",
        "[1e]", "[+1]", "\"abc", "\"a\\x\"", "\"\\u12\"", "\"\\ud800\"", "\"\\udc00x\"", "tru", "nul", "[true false]",
        "[1] x", "{\"a\":1}}", "\"a\nb\"", "[nan]", "[Infinity]", "{\"a\":[1,2}", "[\"\\", "{\"\\u",
    };
    size_t i;
    for (i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        pct_json j; char err[128] = "";
        int r = pct_json_parse(bad[i], strlen(bad[i]), &j, err, sizeof err);
        CHECK(r == -1, "accepted malformed input #%d '%s'", (int)i, bad[i]);
        CHECK(j.type == PCT_JNULL && j.items == NULL && j.str == NULL, "output not empty after #%d", (int)i);
        CHECK(err[0] != 0, "no message for #%d", (int)i);
    }
    {   /* an embedded NUL is not whitespace; NULL text fails */
        pct_json j;
        CHECK(pct_json_parse("[1]\0 ", 5, &j, NULL, 0) == -1, "embedded NUL accepted");
        CHECK(pct_json_parse(NULL, 10, &j, NULL, 0) == -1, "NULL text accepted");
    }
}

TEST(json_caps_nesting_depth)
{
    char buf[2100]; int i; pct_json j;
    for (i = 0; i < 1000; i++) buf[i] = '[';
    for (i = 0; i < 1000; i++) buf[1000 + i] = ']';
    CHECK(pct_json_parse(buf, 2000, &j, NULL, 0) == -1, "1000 levels accepted (cap %d)", PCT_JSON_MAX_DEPTH);
    CHECK(pct_json_parse(buf + 1000 - 100, 200, &j, NULL, 0) == 0, "100 levels rejected");
    pct_json_free(&j);
}

TEST(json_survives_every_truncation_and_byte_flip)
{
    const char *doc = "{\"panels\":[{\"name\":\"back\",\"click\":[1.5,2],\"outline\":[[0,0],[1,0],[1,1]],"
                      "\"darts\":[{\"apex\":[0.5,0.5]}],\"s\":\"\\u00e9\\n\"}],\"all_panels\":true}";
    size_t n = strlen(doc), k; int ok_prefix = 0, flips = 0;
    char *buf = (char *)malloc(n + 1);
    for (k = 0; k < n; k++) {
        pct_json j;
        if (pct_json_parse(doc, k, &j, NULL, 0) == 0) { ok_prefix++; pct_json_free(&j); }
    }
    CHECK(ok_prefix == 0, "%d strict prefixes parsed", ok_prefix);
    for (k = 0; k < 2000; k++) {
        pct_json j;
        memcpy(buf, doc, n + 1);
        buf[(size_t)(tst_uni() * n)] = (char)(tst_uni() * 256);
        if (pct_json_parse(buf, n, &j, NULL, 0) == 0) { flips++; pct_json_free(&j); }
    }
    NOTE("%d of 2000 random byte flips still parse (no crash is the point)", flips);
    free(buf);
}

/* ---- distances --------------------------------------------------------------- */
TEST(point_to_segment_distance_is_exact)
{
    pct_pt a = {-1, 0}, b = {1, 0}, q1 = {0, 1}, q2 = {4, 4}, q3 = {0.25, -3};
    CHECK(fabs(sqrt(pct_seg_dist2(q1, a, b)) - 1) < 1e-12, "interior %g", sqrt(pct_seg_dist2(q1, a, b)));
    CHECK(fabs(sqrt(pct_seg_dist2(q2, a, b)) - 5) < 1e-12, "past the end %g", sqrt(pct_seg_dist2(q2, a, b)));
    CHECK(fabs(sqrt(pct_seg_dist2(q3, a, b)) - 3) < 1e-12, "below %g", sqrt(pct_seg_dist2(q3, a, b)));
    CHECK(fabs(sqrt(pct_seg_dist2(q1, a, a)) - sqrt(2.0)) < 1e-12, "degenerate segment");
}

TEST(grid_distance_equals_brute_force)
{
    /* wiggly circle of 8000 points, a 4-point square of long segments, a
       thin spike polygon; queries inside, on and far outside */
    int shapes, worst_shape = -1; double worst = 0;
    for (shapes = 0; shapes < 3; shapes++) {
        int n = shapes == 0 ? 8000 : shapes == 1 ? 4 : 7, i;
        pct_pt *p = (pct_pt *)malloc((size_t)n * sizeof *p);
        pct_seggrid g;
        if (shapes == 0) for (i = 0; i < n; i++) { double t = 2 * PI * i / n, r = 300 + 20 * sin(7 * t) + tst_uni(); p[i].x = 500 + r * cos(t); p[i].y = 400 + r * sin(t); }
        if (shapes == 1) { p[0].x = 0; p[0].y = 0; p[1].x = 1000; p[1].y = 10; p[2].x = 990; p[2].y = 900; p[3].x = 5; p[3].y = 1000; }
        if (shapes == 2) { double xs[7] = {0, 50, 51, 52, 100, 60, 40}, ys[7] = {0, -400, 0, -400, 0, 80, 80}; for (i = 0; i < 7; i++) { p[i].x = xs[i]; p[i].y = ys[i]; } }
        CHECK(pct_seggrid_build(&g, p, n) == 0, "build");
        for (i = 0; i < 3000; i++) {
            pct_pt q; double dg, db;
            q.x = -800 + 2600 * tst_uni(); q.y = -800 + 2600 * tst_uni();
            if (i % 3 == 0) q = p[(int)(tst_uni() * n)];
            dg = pct_seggrid_dist(&g, q, NULL); db = pct_dist_brute(q, p, n);
            if (fabs(dg - db) > worst) { worst = fabs(dg - db); worst_shape = shapes; }
        }
        pct_seggrid_free(&g); free(p);
    }
    CHECK(worst < 1e-9, "grid differs from brute force by %g (shape %d)", worst, worst_shape);
}

TEST(grid_is_fast_on_8000_against_8000)
{
    pct_pt *a = circle(8000, 1000, 1000, 600), *b = circle(8000, 1001, 1000, 600);
    double *d = (double *)malloc(8000 * sizeof *d), t;
    clock_t t0 = clock();
    int r = pct_dists(a, 8000, b, 8000, d);
    t = (double)(clock() - t0) / CLOCKS_PER_SEC;
    CHECK(r == 0, "pct_dists failed");
    CHECK(t < 1.0, "8000 x 8000 took %.3f s", t);
    NOTE("8000 points against an 8000-point polyline: %.1f ms (brute force would be 64M segment tests)", 1000 * t);
    free(a); free(b); free(d);
}

TEST(concentric_circle_offset_gives_mean_equal_to_offset)
{
    double s;
    for (s = 0.5; s <= 4.01; s *= 2) {
        pct_pt *a = circle(8000, 600, 600, 400), *b = circle(8000, 600, 600, 400 + s);
        pct_tpanel t = truth_of(a, 8000); pct_score sc;
        CHECK(pct_score_panel(&t, b, 8000, NULL, 0, &sc) == 0, "score failed");
        CHECK(fabs(sc.mean_t2p - s) < 0.01 && fabs(sc.mean_sym - s) < 0.01, "offset %g: mean t->p %.4f sym %.4f", s, sc.mean_t2p, sc.mean_sym);
        CHECK(fabs(sc.p95_sym - s) < 0.01 && fabs(sc.hausdorff - s) < 0.01, "offset %g: p95 %.4f hausdorff %.4f", s, sc.p95_sym, sc.hausdorff);
        free(a); free(b);
    }
}

TEST(translated_circle_gives_mean_two_shift_over_pi)
{
    /* distance from the circle to its copy moved by s is ~ s |cos theta|:
       mean 2 s / pi, 95th percentile s sin(0.95 pi / 2)... max s */
    double s = 1.0;
    pct_pt *a = circle(8000, 600, 600, 400), *b = circle(8000, 600 + s, 600, 400);
    pct_tpanel t = truth_of(a, 8000); pct_score sc;
    pct_score_panel(&t, b, 8000, NULL, 0, &sc);
    CHECK(fabs(sc.mean_t2p - 2 * s / PI) < 0.01, "mean t->p %.4f, expected %.4f", sc.mean_t2p, 2 * s / PI);
    CHECK(fabs(sc.hausdorff - s) < 0.01, "hausdorff %.4f, expected %.4f", sc.hausdorff, s);
    CHECK(fabs(sc.p95_t2p - s * sin(0.95 * PI / 2)) < 0.01, "p95 %.4f, expected %.4f", sc.p95_t2p, s * sin(0.95 * PI / 2));
    free(a); free(b);
}

TEST(offset_square_has_hausdorff_at_its_corners)
{
    /* inner square side 400, outer 404 (2 px outside on every side):
       every inner point is 2 from the outer square; the outer corners are
       2 sqrt 2 from the inner corners */
    int ni, no; pct_pt *in = square(100, 400, 0.5, &ni), *out = square(98, 404, 0.5, &no);
    pct_tpanel t = truth_of(in, ni); pct_score sc;
    pct_score_panel(&t, out, no, NULL, 0, &sc);
    CHECK(fabs(sc.mean_t2p - 2) < 1e-9 && fabs(sc.max_t2p - 2) < 1e-9, "t->p mean %.6f max %.6f", sc.mean_t2p, sc.max_t2p);
    CHECK(fabs(sc.hausdorff - 2 * sqrt(2.0)) < 1e-9, "hausdorff %.6f", sc.hausdorff);
    CHECK(sc.mean_p2t > 2 && sc.mean_p2t < 2.01, "p->t mean %.6f", sc.mean_p2t);
    CHECK(pct_shoelace(in, ni) > 0, "square not clockwise on screen");
    free(in); free(out);
}

TEST(percentile_is_nearest_rank)
{
    double v[100]; int i;
    for (i = 0; i < 100; i++) v[i] = 100 - i;
    CHECK(pct_percentile(v, 100, 0.95) == 95, "p95 of 1..100 = %g", pct_percentile(v, 100, 0.95));
    CHECK(pct_percentile(v, 100, 1.0) == 100 && pct_percentile(v, 100, 0.0) == 1, "ends");
    v[0] = 7;
    CHECK(pct_percentile(v, 1, 0.95) == 7, "single value");
    for (i = 0; i < 20; i++) v[i] = i + 1;
    CHECK(pct_percentile(v, 20, 0.95) == 19, "p95 of 1..20 = %g", pct_percentile(v, 20, 0.95));
}

TEST(identical_prediction_scores_zero_and_finds_every_dart)
{
    int n; pct_pt *sq = square(10, 100, 0.5, &n);
    pct_dart d[2]; pct_pt ap[2]; pct_tpanel t = truth_of(sq, n); pct_score sc;
    d[0].apex.x = 30; d[0].apex.y = 40; d[1].apex.x = 70; d[1].apex.y = 40;
    ap[0] = d[1].apex; ap[1] = d[0].apex;
    t.darts = d; t.n_darts = 2;
    pct_score_panel(&t, sq, n, ap, 2, &sc);
    CHECK(sc.ok && sc.mean_sym == 0 && sc.p95_sym == 0 && sc.hausdorff == 0, "mean %g p95 %g h %g", sc.mean_sym, sc.p95_sym, sc.hausdorff);
    CHECK(sc.darts_found == 2 && sc.false_darts == 0, "found %d false %d", sc.darts_found, sc.false_darts);
    free(sq);
}

TEST(darts_match_greedily_one_to_one_within_tolerance)
{
    pct_pt t[2] = {{0, 0}, {10, 0}}, p[3] = {{1.5, 0}, {0.5, 0}, {10, 2.5}};
    /* (0,0)-(0.5,0) pairs first; (1.5,0) is left with no free true apex
       within 2 px; (10,2.5) is 2.5 px off: only within the README's 3 px */
    CHECK(pct_match_darts(t, 2, p, 3, PCT_DART_TOL) == 1, "2 px: %d", pct_match_darts(t, 2, p, 3, PCT_DART_TOL));
    CHECK(pct_match_darts(t, 2, p, 3, PCT_DART_TOL_README) == 2, "3 px: %d", pct_match_darts(t, 2, p, 3, PCT_DART_TOL_README));
    CHECK(pct_match_darts(t, 2, p, 0, 2) == 0 && pct_match_darts(t, 0, p, 3, 2) == 0, "empty sides");
    {
        int n; pct_pt *sq = square(0, 50, 0.5, &n);
        pct_dart d[2]; pct_tpanel tp = truth_of(sq, n); pct_score sc;
        d[0].apex = t[0]; d[1].apex = t[1]; tp.darts = d; tp.n_darts = 2;
        pct_score_panel(&tp, sq, n, p, 3, &sc);
        CHECK(sc.darts_found == 1 && sc.false_darts == 2 && sc.darts_found3 == 2 && sc.false_darts3 == 1,
              "found %d false %d found3 %d false3 %d", sc.darts_found, sc.false_darts, sc.darts_found3, sc.false_darts3);
        free(sq);
    }
}

TEST(panels_pair_with_nearest_prediction_and_extras_count)
{
    pct_sheet sh; pct_tpanel tp[2]; pct_ppanel pp[3]; int pair[2], extra;
    pct_pt *a = circle(2000, 200, 200, 100), *b = circle(2000, 600, 200, 80);
    pct_pt *pa = circle(2000, 201, 200, 100), *pb = circle(2000, 600, 202, 80), *px = circle(500, 1500, 1500, 30);
    memset(&sh, 0, sizeof sh); memset(pp, 0, sizeof pp);
    tp[0] = truth_of(a, 2000); tp[1] = truth_of(b, 2000);
    sh.panels = tp; sh.n_panels = 2;
    pp[0].outline = px; pp[0].n_outline = 500;
    pp[1].outline = pb; pp[1].n_outline = 2000;
    pp[2].outline = pa; pp[2].n_outline = 2000;
    extra = pct_pair_panels(&sh, pp, 3, pair);
    CHECK(pair[0] == 2 && pair[1] == 1, "pairs %d %d", pair[0], pair[1]);
    CHECK(extra == 1, "extra %d", extra);
    extra = pct_pair_panels(&sh, pp, 1, pair);
    CHECK(pair[1] == 0 && pair[0] == -1 && extra == 0, "one prediction (nearer to the second panel): pairs %d %d extra %d", pair[0], pair[1], extra);
    free(a); free(b); free(pa); free(pb); free(px);
}

TEST(aggregation_means_over_scored_panels_and_counts_missed)
{
    pct_agg a; pct_score s1, s2, miss;
    memset(&s1, 0, sizeof s1); memset(&s2, 0, sizeof s2); memset(&miss, 0, sizeof miss);
    s1.ok = 1; s1.mean_sym = 1; s1.hausdorff = 4; s1.darts_found = 1;
    s2.ok = 1; s2.mean_sym = 3; s2.hausdorff = 6; s2.false_darts = 2;
    pct_agg_init(&a);
    pct_agg_add(&a, &s1, 1, 0); pct_agg_add(&a, &miss, 2, 1); pct_agg_add(&a, &s2, 0, 2);
    CHECK(a.panels == 3 && a.scored == 2 && a.missed == 1, "panels %d scored %d missed %d", a.panels, a.scored, a.missed);
    CHECK(pct_agg_mean(&a, a.sum_mean_sym) == 2 && pct_agg_mean(&a, a.sum_hausdorff) == 5, "means");
    CHECK(a.worst_index == 2 && a.worst_mean_sym == 3, "worst %d %g", a.worst_index, a.worst_mean_sym);
    CHECK(a.darts_true == 3 && a.darts_found == 1 && a.false_darts == 2, "darts %d/%d false %d", a.darts_found, a.darts_true, a.false_darts);
}

TEST(sheet_loader_reads_truth_and_rejects_broken_sheets)
{
    pct_sheet s; char err[200]; pct_json j;
    int r = pct_sheet_load(PCT_FIXTURES "patterns-dev/wahid-m36-1.json", &s, err, sizeof err);
    CHECK(r == 0, "load: %s", err);
    if (r == 0) {
        CHECK(s.width == 1886 && s.height == 1621 && s.n_panels == 3 && !strcmp(s.edge, "line"), "%d x %d, %d panels", s.width, s.height, s.n_panels);
        CHECK(s.panels[0].n_darts == 1 && s.panels[0].n_outline > 1000 && s.panels[0].n_landmarks > 0, "front: %d darts %d points",
              s.panels[0].n_darts, s.panels[0].n_outline);
        pct_sheet_free(&s);
    }
    {
        static const char *bad[] = {
            "[]", "{\"panels\":3}", "{\"panels\":[{\"name\":\"a\"}]}",
            "{\"panels\":[{\"click\":[1,2],\"outline\":[[0,0],[1,0]]}]}",
            "{\"panels\":[{\"click\":[1,2],\"outline\":[[0,0],[1,0],[1,\"x\"]]}]}",
            "{\"panels\":[{\"click\":[1,2],\"outline\":[[0,0],[1,0],[1,1]],\"darts\":[{\"legs\":[]}]}]}",
        };
        size_t i;
        for (i = 0; i < sizeof bad / sizeof bad[0]; i++) {
            CHECK(pct_json_parse(bad[i], strlen(bad[i]), &j, NULL, 0) == 0, "json #%d", (int)i);
            CHECK(pct_sheet_from_json(&j, &s, err, sizeof err) == -1, "broken sheet #%d accepted", (int)i);
            CHECK(s.panels == NULL && s.n_panels == 0, "sheet not emptied after #%d", (int)i);
            pct_json_free(&j);
        }
    }
}

/* ---- fixtures ----------------------------------------------------------------- */
static int check_sheet_truth(const char *path, int *panels)
{
    pct_sheet s; char err[200], img[1200], dir[600]; int i, k, bad = 0, w, h, c;
    const char *slash = strrchr(path, '/');
    if (pct_sheet_load(path, &s, err, sizeof err)) { CHECK(0, "%s: %s", path, err); return 1; }
    snprintf(dir, sizeof dir, "%.*s", slash ? (int)(slash - path) : 1, slash ? path : ".");
    snprintf(img, sizeof img, "%s/%s", dir, s.image);
    if (!stbi_info(img, &w, &h, &c) || w != s.width || h != s.height) { CHECK(0, "%s: image %s missing or not %d x %d", path, img, s.width, s.height); bad = 1; }
    if (!(s.px_per_mm > 0)) { CHECK(0, "%s: px_per_mm %g", path, s.px_per_mm); bad = 1; }
    for (i = 0; i < s.n_panels; i++) {
        pct_tpanel *t = &s.panels[i]; double gap = 0, dclick, area;
        pct_pt f = t->outline[0], l = t->outline[t->n_outline - 1];
        for (k = 0; k < t->n_outline; k++) {
            pct_pt a = t->outline[k], b = t->outline[(k + 1) % t->n_outline];
            double d = hypot(b.x - a.x, b.y - a.y);
            if (d > gap) gap = d;
        }
        area = pct_shoelace(t->outline, t->n_outline);
        dclick = pct_dist_brute(t->click, t->outline, t->n_outline);
        if (f.x == l.x && f.y == l.y) { CHECK(0, "%s/%s: first point repeated", path, t->name); bad = 1; }
        if (gap > 0.5 + 1e-9) { CHECK(0, "%s/%s: spacing %.3f > 0.5 (closing gap included)", path, t->name, gap); bad = 1; }
        if (!(area > 0)) { CHECK(0, "%s/%s: shoelace %.1f (not clockwise on screen)", path, t->name, area); bad = 1; }
        if (dclick > 3) { CHECK(0, "%s/%s: click %.2f px from the outline", path, t->name, dclick); bad = 1; }
        if (t->click.x < 0 || t->click.y < 0 || t->click.x > s.width - 1 || t->click.y > s.height - 1) { CHECK(0, "%s/%s: click off the image", path, t->name); bad = 1; }
        for (k = 0; k < t->n_darts; k++) {
            double da = pct_dist_brute(t->darts[k].apex, t->outline, t->n_outline);
            if (da > 0.05) { CHECK(0, "%s/%s: dart %d apex %.3f px off the outline", path, t->name, k, da); bad = 1; }
        }
        (*panels)++;
    }
    pct_sheet_free(&s);
    return bad;
}

static int check_dir(const char *dir, const char *prefix, int *sheets, int *panels)
{
    DIR *d = opendir(dir); struct dirent *e; int bad = 0;
    char path[600];
    if (!d) return -1;
    while ((e = readdir(d))) {
        size_t L = strlen(e->d_name);
        if (L < 6 || strcmp(e->d_name + L - 5, ".json") || strncmp(e->d_name, prefix, strlen(prefix)) || !strcmp(e->d_name, "resize.json")) continue;
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        bad |= check_sheet_truth(path, panels);
        (*sheets)++;
    }
    closedir(d);
    return bad;
}

TEST(generated_fixtures_have_consistent_ground_truth)
{
    int sheets = 0, panels = 0;
    check_dir(PCT_FIXTURES ".", "gen-", &sheets, &panels);
    check_dir(PCT_FIXTURES ".", "demo-sheet", &sheets, &panels);
    CHECK(sheets >= 9, "only %d generated sheets found in %s", sheets, PCT_FIXTURES);
    NOTE("%d generated sheets, %d panels: closed, clockwise, spacing <= 0.5 px, clicks within 3 px, apexes on the outline", sheets, panels);
}

TEST(patterns_dev_fixtures_have_consistent_ground_truth)
{
    int sheets = 0, panels = 0;
    check_dir(PCT_FIXTURES "patterns-dev", "", &sheets, &panels);
    CHECK(sheets == 25 && panels == 80, "%d sheets, %d panels (README: 25, 80)", sheets, panels);
}

int main(void)
{
    RUN(json_reads_values_of_every_type);
    RUN(json_rejects_malformed_input);
    RUN(json_caps_nesting_depth);
    RUN(json_survives_every_truncation_and_byte_flip);
    RUN(point_to_segment_distance_is_exact);
    RUN(grid_distance_equals_brute_force);
    RUN(grid_is_fast_on_8000_against_8000);
    RUN(concentric_circle_offset_gives_mean_equal_to_offset);
    RUN(translated_circle_gives_mean_two_shift_over_pi);
    RUN(offset_square_has_hausdorff_at_its_corners);
    RUN(percentile_is_nearest_rank);
    RUN(identical_prediction_scores_zero_and_finds_every_dart);
    RUN(darts_match_greedily_one_to_one_within_tolerance);
    RUN(panels_pair_with_nearest_prediction_and_extras_count);
    RUN(aggregation_means_over_scored_panels_and_counts_missed);
    RUN(sheet_loader_reads_truth_and_rejects_broken_sheets);
    RUN(generated_fixtures_have_consistent_ground_truth);
    RUN(patterns_dev_fixtures_have_consistent_ground_truth);
    return TEST_SUMMARY();
}
