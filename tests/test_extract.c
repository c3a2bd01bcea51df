/* test_extract.c - panel extraction against ground truth: the generated
   fixtures (analytic panels, exact truth) and copies of patterns-dev sheets
   (FreeSewing patterns rendered as scans). Each TEST is one behaviour; the
   measured values are printed. Fill-mode photos (cut pieces on a table):
   their darts (wedges cut into the piece) and that every piece is found are
   asserted; 13 of their 14 outlines are within the line targets (see the
   README's accuracy section). */
#define STB_IMAGE_IMPLEMENTATION
#include <stb_image.h>
#include "panelcut.h"
#include "pc_test.h"
#include "pct_eval.h"
#include "pct_sheets.h"
#include "pct_synth.h"

typedef struct ex_result {
    pct_score s; int status; int n_darts; int edge; double tip;
    double apex_err[16]; int n_apex_err; /* per true dart: its nearest extracted apex, px */
} ex_result;

/* Extracts panel i of sheet at click (cx, cy) and scores it; with probe,
   r.tip is the distance from *probe to the extracted outline. */
static ex_result extract_probe(const pct_sheet *sh, int i, const unsigned char *px, int w, int h,
                               double cx, double cy, const pct_pt *probe)
{
    ex_result r;
    pc_image img;
    pc_extract_params p;
    pc_panel pn;
    memset(&r, 0, sizeof r);
    memset(&p, 0, sizeof p);
    img.width = w; img.height = h; img.stride = w; img.channels = 1; img.data = px;
    p.px_per_mm = PC_R(sh->px_per_mm);
    r.status = pc_extract_panel(&img, pc_point_make(PC_R(cx), PC_R(cy)), &p, NULL, &pn);
    if (r.status == PC_OK) {
        r.edge = (int)pn.diag.edge_used;
        pc_point *sp; int ns, k; pct_pt *pp, ap[32];
        if (pc_panel_sample(&pn, PC_RQ(1, 2), NULL, &sp, &ns) == PC_OK) {
            pp = (pct_pt *)malloc(sizeof *pp * (size_t)ns);
            for (k = 0; k < ns; k++) {
#ifdef PANELCUT_FIXED
                pp[k].x = sp[k].x / 65536.0; pp[k].y = sp[k].y / 65536.0;
#else
                pp[k].x = sp[k].x; pp[k].y = sp[k].y;
#endif
            }
            for (k = 0; k < pn.n_darts && k < 32; k++) {
#ifdef PANELCUT_FIXED
                ap[k].x = pn.darts[k].apex.x / 65536.0; ap[k].y = pn.darts[k].apex.y / 65536.0;
#else
                ap[k].x = pn.darts[k].apex.x; ap[k].y = pn.darts[k].apex.y;
#endif
            }
            r.n_darts = pn.n_darts;
            pct_score_panel(&sh->panels[i], pp, ns, ap, pn.n_darts < 32 ? pn.n_darts : 32, &r.s);
            if (probe) r.tip = pct_dist_brute(*probe, pp, ns);
            for (k = 0; k < sh->panels[i].n_darts && k < 16; k++) {
                int j; double best = 1e30;
                for (j = 0; j < pn.n_darts && j < 32; j++) {
                    double dx = ap[j].x - sh->panels[i].darts[k].apex.x, dy = ap[j].y - sh->panels[i].darts[k].apex.y;
                    if (sqrt(dx * dx + dy * dy) < best) best = sqrt(dx * dx + dy * dy);
                }
                r.apex_err[r.n_apex_err++] = best;
            }
            free(pp);
            pc_free(NULL, sp);
        } else r.status = -1;
        pc_panel_free(&pn);
    }
    return r;
}

static ex_result extract_at(const pct_sheet *sh, int i, const unsigned char *px, int w, int h,
                            double cx, double cy)
{
    return extract_probe(sh, i, px, w, h, cx, cy, NULL);
}

/* The cut-piece photos (fill mode): generated and FreeSewing. */
static const char *fill_sheets[] = {"gen-fill-mat.json", "gen-fill-wood.json",
                                    "patterns-dev/breanna-f40-fill1.json", "patterns-dev/wahid-m36-fill1.json"};
#define N_FILL_SHEETS ((int)(sizeof fill_sheets / sizeof *fill_sheets))

/* Line-drawn sheets: every panel within the accuracy targets. */
typedef struct line_acc { int want_darts, total; double sum, worst_mean, worst_haus; } line_acc;
static void line_panel(void *ctx, int a, const char *sheet, const pct_sheet *sh, int i,
                       const unsigned char *px, int w, int h)
{
    line_acc *c = (line_acc *)ctx;
    ex_result r = extract_at(sh, i, px, w, h, sh->panels[i].click.x, sh->panels[i].click.y);
    const char *name = sh->panels[i].name;
    (void)a;
    CHECK(r.status == PC_OK, "%s %s: %s", sheet, name, pc_status_str((pc_status)r.status));
    if (r.status != PC_OK) return;
    NOTE("%-28s %-22s mean %.3f p95 %.3f haus %.2f darts %d/%d false %d", sheet, name,
         r.s.mean_sym, r.s.p95_sym, r.s.hausdorff, r.s.darts_found, r.s.darts_true, r.s.false_darts);
    CHECK(r.s.mean_sym <= 0.25, "%s %s mean %.3f", sheet, name, r.s.mean_sym);
    CHECK(r.s.p95_sym <= 0.75, "%s %s p95 %.3f", sheet, name, r.s.p95_sym);
    CHECK(r.s.hausdorff <= 3.0, "%s %s hausdorff %.2f", sheet, name, r.s.hausdorff);
    CHECK(r.s.false_darts == 0, "%s %s false darts %d", sheet, name, r.s.false_darts);
    if (c->want_darts)
        CHECK(r.s.darts_found == r.s.darts_true, "%s %s darts %d/%d", sheet, name, r.s.darts_found, r.s.darts_true);
    c->sum += r.s.mean_sym; c->total++;
    if (r.s.mean_sym > c->worst_mean) c->worst_mean = r.s.mean_sym;
    if (r.s.hausdorff > c->worst_haus) c->worst_haus = r.s.hausdorff;
}

static void check_line_sheets(const char **sheets, int n, int want_darts)
{
    line_acc c;
    memset(&c, 0, sizeof c);
    c.want_darts = want_darts;
    for_each_panel(sheets, n, line_panel, &c);
    NOTE("%d panels: mean of means %.3f, worst mean %.3f, worst hausdorff %.2f", c.total,
         c.total ? c.sum / c.total : 0, c.worst_mean, c.worst_haus);
    CHECK(c.total > 0 && c.sum / c.total <= 0.12, "set mean %.3f", c.total ? c.sum / c.total : 0);
}

/* Generated line panels with darts, notches, seams, JPEG and a neighbour. */
TEST(generated_line_panels_meet_the_accuracy_targets_with_their_darts)
{
    static const char *s[] = {"gen-line-block.json", "gen-line-bodice.json", "gen-line-jpeg.json",
                              "gen-line-notches.json", "gen-line-seam-near.json", "gen-line-thick.json",
                              "gen-line-thin.json", "gen-line-narrow-dart.json", "gen-line-short-dart.json",
                              "gen-line-tick-spike.json", "gen-line-sharp-tip.json"};
    check_line_sheets(s, (int)(sizeof s / sizeof *s), 1);
}

/* A 15-degree dart whose trace stops 23 px short of the apex: the legs'
   fits meet 2 px past it, off the ink, and the apex is taken back along
   the bisector to where both legs reach it on the ink (before: the dart was
   lost, Hausdorff 20.7 px). */
TEST(a_narrow_dart_whose_trace_stops_short_keeps_its_apex)
{
    static const char *s[] = {"gen-line-narrow-dart.json"};
    check_line_sheets(s, 1, 1);
}

/* A short dart with a notch ring on a leg: its sides, fitted past the zone
   where the legs' strokes merge over 30 points, ran round the corner at the
   dart's mouth; they are fitted over fewer points where 30 do not run
   straight (before: the apex 11 px short, a false dart, Hausdorff 7.8 px). */
TEST(a_short_dart_is_fitted_on_its_legs_only)
{
    static const char *s[] = {"gen-line-short-dart.json"};
    check_line_sheets(s, 1, 1);
}

/* A notch tick across a slanted line pulled the refined outline 3 px out
   along the tick over a few points, too wide for the one-point despike; a
   short bump out of a straight run whose far side carries straight on goes
   back on the run (before: Hausdorff 3.42 px). */
TEST(a_notch_tick_across_the_line_leaves_no_spike)
{
    pct_sheet sh; char err[256]; int w, h;
    unsigned char *px;
    ex_result r;
    const char *path = PCT_FIXTURES "gen-line-tick-spike.json";
    if (pct_sheet_load(path, &sh, err, sizeof err)) { CHECK(0, "%s", err); return; }
    px = load_grey(path, &w, &h);
    CHECK(px != NULL, "image");
    if (!px) { pct_sheet_free(&sh); return; }
    r = extract_at(&sh, 0, px, w, h, sh.panels[0].click.x, sh.panels[0].click.y);
    CHECK(r.status == PC_OK, "%s", pc_status_str((pc_status)r.status));
    if (r.status == PC_OK) {
        NOTE("mean %.3f p95 %.3f hausdorff %.2f", r.s.mean_sym, r.s.p95_sym, r.s.hausdorff);
        CHECK(r.s.hausdorff <= 1.5, "hausdorff %.2f", r.s.hausdorff);
        CHECK(r.s.mean_sym <= 0.1, "mean %.3f", r.s.mean_sym);
    }
    stbi_image_free(px);
    pct_sheet_free(&sh);
}

/* Loads sheet (relative to PCT_FIXTURES) and its grey image; the index of
   its panel named panel, or -1 (then nothing is left to free). */
static int load_named_panel(const char *sheet, const char *panel, pct_sheet *sh, unsigned char **px,
                            int *w, int *h)
{
    char err[256], path[512];
    int i;
    snprintf(path, sizeof path, "%s%s", PCT_FIXTURES, sheet);
    if (pct_sheet_load(path, sh, err, sizeof err)) { CHECK(0, "%s", err); return -1; }
    *px = load_grey(path, w, h);
    CHECK(*px != NULL, "image %s", sheet);
    for (i = 0; *px && i < sh->n_panels; i++)
        if (!strcmp(sh->panels[i].name, panel)) return i;
    CHECK(*px == NULL, "%s: no panel %s", sheet, panel);
    if (*px) stbi_image_free(*px);
    pct_sheet_free(sh);
    return -1;
}

/* Seeds where whole-sheet mode clicks: a label's letter stem running 2 px
   beside the line (charlie-m36-multi1 backPocketFacing) and a grainline's
   arrow head touching it (wahid-m36-2 pocketInterfacing). From there the
   refined outline stepped onto the letter and into the arrow head
   (before: Hausdorff 3.03 and 3.01 px; from the sheets' own clicks 2.80
   and 1.15). */
TEST(a_letter_or_an_arrow_head_touching_the_line_does_not_pull_the_outline)
{
    static const struct { const char *sheet, *panel; double x, y; } c[] = {
        {"patterns-dev/charlie-m36-multi1.json", "backPocketFacing", 117.5, 3546.0},
        {"patterns-dev/wahid-m36-2.json", "pocketInterfacing", 1653.5, 85.0}};
    int k;
    for (k = 0; k < 2; k++) {
        pct_sheet sh; int w, h;
        unsigned char *px = NULL;
        int i = load_named_panel(c[k].sheet, c[k].panel, &sh, &px, &w, &h);
        if (i >= 0) {
            ex_result r = extract_at(&sh, i, px, w, h, c[k].x, c[k].y);
            CHECK(r.status == PC_OK, "%s: %s", c[k].panel, pc_status_str((pc_status)r.status));
            if (r.status == PC_OK) {
                NOTE("%-18s mean %.3f p95 %.3f hausdorff %.2f", c[k].panel, r.s.mean_sym, r.s.p95_sym, r.s.hausdorff);
                CHECK(r.s.hausdorff <= 2.5, "%s hausdorff %.2f", c[k].panel, r.s.hausdorff);
                CHECK(r.s.mean_sym <= 0.25 && r.s.p95_sym <= 0.75, "%s mean %.3f p95 %.3f", c[k].panel, r.s.mean_sym, r.s.p95_sym);
            }
            stbi_image_free(px);
            pct_sheet_free(&sh);
        }
    }
}

/* breanna's front side point (a 25-degree tip whose sides turn by 13
   degrees over its last 30 px, and a 35-degree one at size 40), and
   gen-line-sharp-tip's two (exact truth: 25 degrees at the tip, 47 at
   12-25 mm): straight fits of the sides met 2-7 px short of the apex, a
   quadratic's 3.6 px beyond it on breanna; the round join's ink end gives
   it (before: 7.17 and 2.05 px from breanna's tips, Hausdorff 4.59 and
   5.48 on the generated panels). */
TEST(a_sharp_tip_whose_sides_curve_keeps_its_apex)
{
    static const struct { const char *sheet, *panel; double tx, ty; } c[] = {
        {"patterns-dev/breanna-f32-1.json", "front", 1404.7, 540.3},
        {"patterns-dev/breanna-f40-1.json", "front", 1721.6, 694.4},
        {"gen-line-sharp-tip.json", "point", 819.36, 251.91}, /* its corner3 landmark */
        {"gen-line-sharp-tip.json", "thin", 608.53, 613.25}};
    int k;
    for (k = 0; k < 4; k++) {
        pct_sheet sh; int w, h;
        unsigned char *px = NULL;
        int i = load_named_panel(c[k].sheet, c[k].panel, &sh, &px, &w, &h);
        if (i >= 0) {
            ex_result r;
            pct_pt tip;
            tip.x = c[k].tx; tip.y = c[k].ty;
            r = extract_probe(&sh, i, px, w, h, sh.panels[i].click.x, sh.panels[i].click.y, &tip);
            CHECK(r.status == PC_OK, "%s: %s", c[k].sheet, pc_status_str((pc_status)r.status));
            if (r.status == PC_OK) {
                NOTE("%-32s %-5s tip %.2f px from the outline, mean %.3f p95 %.3f hausdorff %.2f", c[k].sheet,
                     c[k].panel, r.tip, r.s.mean_sym, r.s.p95_sym, r.s.hausdorff);
                CHECK(r.tip <= 1.0, "tip %.2f px off", r.tip);
                CHECK(r.s.hausdorff <= 3 && r.s.mean_sym <= 0.25 && r.s.p95_sym <= 0.75,
                      "mean %.3f p95 %.3f hausdorff %.2f", r.s.mean_sym, r.s.p95_sym, r.s.hausdorff);
            }
            stbi_image_free(px);
            pct_sheet_free(&sh);
        }
    }
}

/* Every drawn dart of the generated line sheets and of patterns-dev (38):
   the apex within a px of the truth, 0.25 px on average. The legs' fits
   place it well across the bisector but slide along it with their last
   bits (a 15-degree dart: 0.1 degree of tilt, 1 px); the ink's end places
   it along (before: mean 0.41 px, worst 1.76 on wahid-m36-1 front, mean
   signed error along the bisector +0.21). */
typedef struct apex_acc { int n; double sum, worst; const char *worst_sheet; } apex_acc;
static void apex_panel(void *ctx, int a, const char *sheet, const pct_sheet *sh, int i,
                       const unsigned char *px, int w, int h)
{
    apex_acc *c = (apex_acc *)ctx;
    ex_result r;
    int k;
    (void)a;
    if (sh->panels[i].n_darts == 0) return;
    r = extract_at(sh, i, px, w, h, sh->panels[i].click.x, sh->panels[i].click.y);
    CHECK(r.status == PC_OK, "%s %s: %s", sheet, sh->panels[i].name, pc_status_str((pc_status)r.status));
    if (r.status != PC_OK) return;
    for (k = 0; k < r.n_apex_err; k++) {
        c->n++; c->sum += r.apex_err[k];
        if (r.apex_err[k] > c->worst) { c->worst = r.apex_err[k]; c->worst_sheet = sheet; }
        CHECK(r.apex_err[k] <= 1.0, "%s %s dart %d: apex %.2f px off", sheet, sh->panels[i].name, k, r.apex_err[k]);
    }
}

TEST(drawn_dart_apexes_lie_within_a_px_of_the_truth)
{
    static const char *s[] = {"gen-line-block.json", "gen-line-bodice.json", "gen-line-jpeg.json",
                              "gen-line-narrow-dart.json", "gen-line-near-border.json", "gen-line-rotated.json",
                              "gen-line-seam-near.json", "gen-line-short-dart.json", "gen-line-thick.json",
                              "gen-line-thin.json", "gen-line-tick-spike.json", "gen-multi.json",
                              "patterns-dev/breanna-f32-1.json", "patterns-dev/breanna-f40-1.json",
                              "patterns-dev/breanna-f40-2.json", "patterns-dev/charlie-m36-1.json",
                              "patterns-dev/charlie-m44-1.json", "patterns-dev/wahid-m36-1.json",
                              "patterns-dev/wahid-m44-1.json", "patterns-dev/wahid-m44-2.json"};
    apex_acc c;
    memset(&c, 0, sizeof c);
    for_each_panel(s, (int)(sizeof s / sizeof *s), apex_panel, &c);
    NOTE("%d darts: mean apex error %.3f px, worst %.2f (%s)", c.n, c.n ? c.sum / c.n : 0, c.worst,
         c.worst_sheet ? c.worst_sheet : "-");
    CHECK(c.n >= 38, "darts %d", c.n);
    CHECK(c.n > 0 && c.sum / c.n <= 0.25, "mean apex error %.3f", c.n ? c.sum / c.n : 0);
}

/* FreeSewing sheets whose panels meet every target today (brian front and
   sleeve, the small charlie pieces). The others are listed in the README's
   accuracy table with what still misses (corner overshoot, closed darts). */
TEST(patterns_dev_panels_meet_the_accuracy_targets)
{
    static const char *ok[] = {"patterns-dev/brian-m36-2.json", "patterns-dev/brian-m44-1.json",
                               "patterns-dev/charlie-m36-4.json"};
    check_line_sheets(ok, (int)(sizeof ok / sizeof *ok), 0);
}

typedef struct dart_acc { int found, total, falsed; double worst_gen_haus; } dart_acc;
static void dart_panel(void *ctx, int a, const char *sheet, const pct_sheet *sh, int i,
                       const unsigned char *px, int w, int h)
{
    dart_acc *c = (dart_acc *)ctx;
    ex_result r;
    if (sh->panels[i].n_darts == 0) return;
    r = extract_at(sh, i, px, w, h, sh->panels[i].click.x, sh->panels[i].click.y);
    CHECK(r.status == PC_OK, "%s %s: %s", sheet, sh->panels[i].name, pc_status_str((pc_status)r.status));
    if (r.status != PC_OK) return;
    NOTE("%-36s %-8s darts %d/%d false %d, mean %.3f haus %.2f", sheet, sh->panels[i].name, r.s.darts_found,
         r.s.darts_true, r.s.false_darts, r.s.mean_sym, r.s.hausdorff);
    c->found += r.s.darts_found; c->total += r.s.darts_true; c->falsed += r.s.false_darts;
    if (a < 2 && r.s.hausdorff > c->worst_gen_haus) c->worst_gen_haus = r.s.hausdorff;
}

/* Cut pieces on a table (fill mode): each dart is a wedge cut into the
   piece; its apex is found where the wedge's width runs out. All 9 darts of
   the fill sheets (3 generated, 6 FreeSewing); one, breanna's back shoulder
   dart (20 px open, 195 px long in the truth), is not in the photo (the
   piece is uniform along its legs; README): at least 8 within 2 px, none
   false. */
TEST(cut_piece_darts_are_found_at_their_apex)
{
    dart_acc c;
    memset(&c, 0, sizeof c);
    for_each_panel(fill_sheets, N_FILL_SHEETS, dart_panel, &c);
    NOTE("cut-piece darts: %d of %d within 2 px, %d false; generated pieces' worst Hausdorff %.2f px", c.found,
         c.total, c.falsed, c.worst_gen_haus);
    CHECK(c.total == 9 && c.found >= 8, "darts found %d of %d", c.found, c.total);
    CHECK(c.falsed == 0, "%d false darts", c.falsed);
    /* a missed wedge spans its opening: tens of px (31-58 before); a found
       one leaves its tip's rounding (4.61 px, 5.10 px since the soft-edge
       refinement of 18 Dec moved the tip's points onto the edge) */
    CHECK(c.worst_gen_haus <= 6.0, "generated cut pieces: Hausdorff %.2f px", c.worst_gen_haus);
}

/* does the sampled curve of segment b cross itself? (brute force over 128
   chords: a loop in a cubic makes two of them cross) */
static int segment_loops(const pc_bezier *b)
{
    double x[129], y[129];
    int i, j;
    for (i = 0; i <= 128; i++) {
        double t = i / 128.0, u = 1 - t, w0 = u * u * u, w1 = 3 * u * u * t, w2 = 3 * u * t * t, w3 = t * t * t;
        x[i] = w0 * R2D(b->p[0].x) + w1 * R2D(b->p[1].x) + w2 * R2D(b->p[2].x) + w3 * R2D(b->p[3].x);
        y[i] = w0 * R2D(b->p[0].y) + w1 * R2D(b->p[1].y) + w2 * R2D(b->p[2].y) + w3 * R2D(b->p[3].y);
    }
    for (i = 0; i < 128; i++)
        for (j = i + 2; j < 128; j++) {
            double d1 = (x[i + 1] - x[i]) * (y[j] - y[i]) - (y[i + 1] - y[i]) * (x[j] - x[i]);
            double d2 = (x[i + 1] - x[i]) * (y[j + 1] - y[i]) - (y[i + 1] - y[i]) * (x[j + 1] - x[i]);
            double d3 = (x[j + 1] - x[j]) * (y[i] - y[j]) - (y[j + 1] - y[j]) * (x[i] - x[j]);
            double d4 = (x[j + 1] - x[j]) * (y[i + 1] - y[j]) - (y[j + 1] - y[j]) * (x[i + 1] - x[j]);
            if (d1 * d2 < 0 && d3 * d4 < 0) return 1;
        }
    return 0;
}

/* How far the sampled curve of segment b runs back behind its start or on
   past its end, along its chord (px; 0 for a curve that stays between). */
static double segment_hook(const pc_bezier *b)
{
    double x0 = R2D(b->p[0].x), y0 = R2D(b->p[0].y), x3 = R2D(b->p[3].x), y3 = R2D(b->p[3].y);
    double L = hypot(x3 - x0, y3 - y0), worst = 0;
    int i;
    if (L <= 0) return 0;
    for (i = 0; i <= 128; i++) {
        double t = i / 128.0, u = 1 - t, w0 = u * u * u, w1 = 3 * u * u * t, w2 = 3 * u * t * t, w3 = t * t * t;
        double x = w0 * x0 + w1 * R2D(b->p[1].x) + w2 * R2D(b->p[2].x) + w3 * x3;
        double y = w0 * y0 + w1 * R2D(b->p[1].y) + w2 * R2D(b->p[2].y) + w3 * y3;
        double pr = ((x - x0) * (x3 - x0) + (y - y0) * (y3 - y0)) / L;
        if (-pr > worst) worst = -pr;
        if (pr - L > worst) worst = pr - L;
    }
    return worst;
}

/* The segments of every panel of a few sheets where loops and hooks were
   seen: *segs in all, returns how many fail the test (loops, or hooks
   longer than err_max, 0.5 px). */
static int count_bad_segments(int hooks, int *segs)
{
    static const char *s[] = {"gen-fill-wood.json", "patterns-dev/aaron-m36-1.json", "patterns-dev/charlie-m36-3.json",
                              "patterns-dev/wahid-m36-fill1.json"};
    int a, i, k, bad = 0;
    *segs = 0;
    for (a = 0; a < (int)(sizeof s / sizeof *s); a++) {
        pct_sheet sh; char err[256], path[512]; int w, h;
        unsigned char *px;
        snprintf(path, sizeof path, PCT_FIXTURES "%s", s[a]);
        if (pct_sheet_load(path, &sh, err, sizeof err)) { CHECK(0, "%s: %s", path, err); continue; }
        px = load_grey(path, &w, &h);
        CHECK(px != NULL, "%s: image", path);
        if (!px) { pct_sheet_free(&sh); continue; }
        for (i = 0; i < sh.n_panels; i++) {
            pc_image img;
            pc_extract_params p;
            pc_panel pn;
            int l = 0;
            memset(&p, 0, sizeof p);
            img.width = w; img.height = h; img.stride = w; img.channels = 1; img.data = px;
            p.px_per_mm = PC_R(sh.px_per_mm);
            if (pc_extract_panel(&img, pc_point_make(PC_R(sh.panels[i].click.x), PC_R(sh.panels[i].click.y)), &p, NULL,
                                 &pn) != PC_OK) continue;
            for (k = 0; k < pn.n_segments; k++)
                l += hooks ? segment_hook(&pn.segments[k]) > 0.5 : segment_loops(&pn.segments[k]);
            if (l) NOTE("%s %s: %d of %d segments %s", s[a], sh.panels[i].name, l, pn.n_segments, hooks ? "hook" : "loop");
            bad += l; *segs += pn.n_segments;
            pc_panel_free(&pn);
        }
        stbi_image_free(px);
        pct_sheet_free(&sh);
    }
    return bad;
}

/* No fitted segment loops: a few zigzag points left by a corner splice used
   to give a cubic whose handles crossed, a loop between the points that the
   pointwise error does not see (11 of 1776 segments over both sets before
   13 Dec; these sheets held 9 of them). */
TEST(fitted_segments_never_loop)
{
    int segs, loops = count_bad_segments(0, &segs);
    NOTE("%d segments, %d loop", segs, loops);
    CHECK(segs > 100 && loops == 0, "%d of %d segments loop", loops, segs);
}

/* No fitted segment hooks back at its ends: a handle pointing back against
   the points next to a corner made the curve run 1.4 px behind its start
   between two of them (aaron-m36-1 back, the only one in 1002 segments of
   the line and generated sheets before 18 Dec). */
TEST(fitted_segments_never_hook_back_at_their_ends)
{
    int segs, hooks = count_bad_segments(1, &segs);
    NOTE("%d segments, %d run back more than 0.5 px behind an end", segs, hooks);
    CHECK(segs > 100 && hooks == 0, "%d of %d segments hook", hooks, segs);
}

/* A click anywhere within 10 px of the outline gives the same outline. */
TEST(clicks_within_10px_of_the_outline_give_the_same_outline)
{
    pct_sheet sh; char err[256]; int w, h, k, worst_i = -1;
    unsigned char *px;
    double worst = 0;
    const char *path = PCT_FIXTURES "gen-line-block.json";
    if (pct_sheet_load(path, &sh, err, sizeof err)) { CHECK(0, "%s", err); return; }
    px = load_grey(path, &w, &h);
    CHECK(px != NULL, "image");
    if (!px) { pct_sheet_free(&sh); return; }
    for (k = 0; k < 8; k++) {
        static const int dx[8] = {10, -10, 0, 0, 7, -7, 7, -7}, dy[8] = {0, 0, 10, -10, 7, 7, -7, -7};
        ex_result r = extract_at(&sh, 0, px, w, h, sh.panels[0].click.x + dx[k], sh.panels[0].click.y + dy[k]);
        CHECK(r.status == PC_OK, "offset %d: %s", k, pc_status_str((pc_status)r.status));
        if (r.status != PC_OK) continue;
        if (r.s.mean_sym > worst) { worst = r.s.mean_sym; worst_i = k; }
        CHECK(r.s.mean_sym <= 0.25, "offset (%d,%d) mean %.3f", dx[k], dy[k], r.s.mean_sym);
    }
    NOTE("8 offset clicks: worst mean %.3f (offset %d)", worst, worst_i);
    stbi_image_free(px);
    pct_sheet_free(&sh);
}

/* charlie-m36-3's belt loop, clicked 7 px inside its left line and 7 px
   below the truth click: a dash-dot seam line runs 5-6 px from the click,
   nearer than the outline (8 px). Each dash is an open component; the seed
   search retired one, and the next attempt's outside flood put it back, so
   it swung between two dashes until its 12 attempts ran out and the panel
   came back as a cut edge, on the line's inner flank (before: mean 1.82 px,
   Hausdorff 12.8, through a size label). */
TEST(a_click_beside_the_dashes_of_a_seam_line_finds_the_outline)
{
    pct_sheet sh; char err[256]; int w, h, i;
    unsigned char *px;
    const char *path = PCT_FIXTURES "patterns-dev/charlie-m36-3.json";
    if (pct_sheet_load(path, &sh, err, sizeof err)) { CHECK(0, "%s", err); return; }
    px = load_grey(path, &w, &h);
    CHECK(px != NULL, "image");
    for (i = 0; px && i < sh.n_panels; i++) {
        ex_result r;
        if (strcmp(sh.panels[i].name, "beltLoops")) continue;
        r = extract_at(&sh, i, px, w, h, sh.panels[i].click.x + 7, sh.panels[i].click.y + 7);
        CHECK(r.status == PC_OK, "%s", pc_status_str((pc_status)r.status));
        if (r.status != PC_OK) break;
        NOTE("edge %s mean %.3f p95 %.3f hausdorff %.2f", r.edge == PC_EDGE_LINE ? "line" : "fill",
             r.s.mean_sym, r.s.p95_sym, r.s.hausdorff);
        CHECK(r.edge == PC_EDGE_LINE, "edge kind %d", r.edge);
        CHECK(r.s.mean_sym <= 0.25 && r.s.p95_sym <= 0.75 && r.s.hausdorff <= 3,
              "mean %.3f p95 %.3f hausdorff %.2f", r.s.mean_sym, r.s.p95_sym, r.s.hausdorff);
    }
    if (px) stbi_image_free(px);
    pct_sheet_free(&sh);
}

/* Clicks 10 px off a cut piece's edge (breanna-f40-fill1): the click's
   box then holds mostly the piece, or mostly the table, and was taken for
   a drawn line's paper: "no edge near the click" (front at (+10, 0) and
   (+7, -7)) or "runs along the image border" (back at (+10, 0), the table
   taken for ink). The other edge kind is now tried when its contour passes
   within the search radius. Each gives the truth click's outline. */
TEST(a_click_10px_off_a_cut_piece_finds_the_piece)
{
    static const struct { const char *panel; double dx, dy; } c[] = {
        {"front", 10, 0}, {"front", 7, -7}, {"back", 10, 0}};
    pct_sheet sh; char err[256]; int w, h, k, i;
    unsigned char *px;
    const char *path = PCT_FIXTURES "patterns-dev/breanna-f40-fill1.json";
    if (pct_sheet_load(path, &sh, err, sizeof err)) { CHECK(0, "%s", err); return; }
    px = load_grey(path, &w, &h);
    CHECK(px != NULL, "image");
    for (k = 0; px && k < 3; k++)
        for (i = 0; i < sh.n_panels; i++) {
            ex_result r, r0;
            if (strcmp(sh.panels[i].name, c[k].panel)) continue;
            r0 = extract_at(&sh, i, px, w, h, sh.panels[i].click.x, sh.panels[i].click.y);
            r = extract_at(&sh, i, px, w, h, sh.panels[i].click.x + c[k].dx, sh.panels[i].click.y + c[k].dy);
            CHECK(r0.status == PC_OK && r.status == PC_OK, "%s (%+g,%+g): %s", c[k].panel, c[k].dx, c[k].dy,
                  pc_status_str((pc_status)r.status));
            if (r.status != PC_OK || r0.status != PC_OK) continue;
            NOTE("%-5s (%+3g,%+3g): edge %s, mean %.3f px (truth click %.3f)", c[k].panel, c[k].dx, c[k].dy,
                 r.edge == PC_EDGE_FILL ? "fill" : "line", r.s.mean_sym, r0.s.mean_sym);
            CHECK(r.edge == PC_EDGE_FILL, "edge kind %d", r.edge);
            CHECK(fabs(r.s.mean_sym - r0.s.mean_sym) <= 0.05, "mean %.3f against %.3f", r.s.mean_sym, r0.s.mean_sym);
        }
    if (px) stbi_image_free(px);
    pct_sheet_free(&sh);
}

/* A skirt drawn 30-35 px from the sheet's edges: clicks near its lower
   left corner put the top of the rough stage's window 5 px above its top
   line. The opening there had added a frame along the window's border (its
   distance transform counts the border as outside) that joined the line,
   and the whole window came back as the panel (mean 63 px off before). */
TEST(a_panel_near_the_rough_window_edge_is_not_joined_to_the_window)
{
    pct_sheet sh; char err[256]; int w, h, k;
    unsigned char *px;
    double worst = 0;
    const char *path = PCT_FIXTURES "gen-line-near-border.json";
    if (pct_sheet_load(path, &sh, err, sizeof err)) { CHECK(0, "%s", err); return; }
    px = load_grey(path, &w, &h);
    CHECK(px != NULL, "image");
    if (!px) { pct_sheet_free(&sh); return; }
    for (k = 0; k <= 8; k++) {   /* the click and 2 px below it, by 0.25 px */
        ex_result r = extract_at(&sh, 0, px, w, h, sh.panels[0].click.x, sh.panels[0].click.y + 0.25 * k);
        CHECK(r.status == PC_OK, "click +%.2f: %s", 0.25 * k, pc_status_str((pc_status)r.status));
        if (r.status != PC_OK) continue;
        if (r.s.mean_sym > worst) worst = r.s.mean_sym;
        CHECK(r.s.mean_sym <= 0.25 && r.s.hausdorff <= 3, "click +%.2f: mean %.3f hausdorff %.2f",
              0.25 * k, r.s.mean_sym, r.s.hausdorff);
    }
    NOTE("9 clicks: worst mean %.3f", worst);
    stbi_image_free(px);
    pct_sheet_free(&sh);
}

static unsigned char *blank(int w, int h, unsigned char v)
{
    unsigned char *p = (unsigned char *)malloc((size_t)w * h);
    memset(p, v, (size_t)w * h);
    return p;
}

/* A rectangle drawn with a stroke lw px wide (a 1200-dpi scan's line), its
   centre line at x = 199.5, 800.5 and y = 149.5, 650.5; with square, an
   86 px ink square touches the stroke's right side from outside. */
static unsigned char *thick_rect(int lw, int square, int *ox1)
{
    int w = 1000, h = 800, x, y, a = lw / 2, b = lw - a;
    int ox0 = 200 - a, oy0 = 150 - a, oy1 = 650 + b;
    unsigned char *px = pct_canvas(w, h, 235);
    *ox1 = 800 + b;
    for (y = oy0; y <= oy1; y++)
        for (x = ox0; x <= *ox1; x++)
            if (x < ox0 + lw || x > *ox1 - lw || y < oy0 + lw || y > oy1 - lw) px[(size_t)y * w + x] = 40;
    if (square)
        for (y = 360; y < 446; y++)
            for (x = *ox1 + 1; x <= *ox1 + 86; x++) px[(size_t)y * w + x] = 40;
    return px;
}

/* Lines 44 and 50 px wide need chamfer caps above 127 in the rough stage's
   opening and the closed-dart search: the 16-bit lanes (thinner lines use
   the 8-bit ones). The rough stage's opening keeps the union of the discs
   of radius R = lw + 1 px that fit in the inked region; the square (86 px)
   holds none, so no kept pixel lies more than R px right of the stroke,
   as a label is taken off a line (discs 10 px smaller fit in the square:
   a cap 30 too low keeps all of it). The whole job on the plain rectangle
   must follow the centre line. */
TEST(a_44_or_50_px_wide_line_is_opened_and_followed_along_its_centre)
{
    int lw;
    for (lw = 44; lw <= 50; lw += 6) {
        pc_panel pn;
        pc_contour rc;
        pc_extract_diag dg;
        pc_extract_params p;
        pc_status st;
        pc_image img;
        int i, ox1;
        double worst = 0, right = -1;
        unsigned char *px = thick_rect(lw, 1, &ox1);
        memset(&p, 0, sizeof p);
        st = pc_rough_contour(px, 1000, 800, 1000, pc_point_make(PC_R(500), PC_R(150)), &p, NULL, &rc, &dg);
        CHECK(st == PC_OK, "lw %d, rough: %s", lw, pc_status_str(st));
        for (i = 0; st == PC_OK && i < rc.n; i++) if (R2D(rc.pts[i].x) > right) right = R2D(rc.pts[i].x);
        if (st == PC_OK) {
            CHECK(R2D(dg.line_width) > 41.5, "lw %d: measured width %.2f (the 16-bit lanes need > 41.5)", lw,
                  R2D(dg.line_width));
            CHECK(right <= ox1 + lw + 1, "lw %d: rough contour reaches x = %.1f, the stroke ends at %d", lw, right, ox1);
            pc_contour_free(&rc);
        }
        free(px);
        px = thick_rect(lw, 0, &ox1);
        img.data = px; img.width = 1000; img.height = 800; img.stride = 1000; img.channels = 1;
        st = pc_extract_panel(&img, pc_point_make(PC_R(500), PC_R(150)), &p, NULL, &pn);
        CHECK(st == PC_OK, "lw %d: %s", lw, pc_status_str(st));
        for (i = 0; st == PC_OK && i < pn.n_boundary; i++) {
            double x = R2D(pn.boundary[i].x), y = R2D(pn.boundary[i].y), d;
            double ex = fmax(fmax(199.5 - x, x - 800.5), 0), ey = fmax(fmax(149.5 - y, y - 650.5), 0);
            d = ex > 0 || ey > 0 ? sqrt(ex * ex + ey * ey)
                                 : fmin(fmin(fabs(x - 199.5), fabs(x - 800.5)), fmin(fabs(y - 149.5), fabs(y - 650.5)));
            if (d > worst) worst = d;
        }
        if (st == PC_OK) {
            CHECK(worst <= 0.25, "lw %d: outline up to %.3f px off the centre line", lw, worst);
            CHECK(pn.n_segments == 4 && pn.n_darts == 0, "lw %d: %d segments, %d darts", lw, pn.n_segments,
                  pn.n_darts);
            NOTE("lw %d: width %.2f, rough contour's right end %.1f (stroke %d), outline worst %.3f px, %d segments",
                 lw, R2D(dg.line_width), right, ox1, worst, pn.n_segments);
            pc_panel_free(&pn);
        }
        free(px);
    }
}

/* A line 5 px wide or more (a 300-dpi scan's) runs the GVF on the region
   at half resolution (20 + 6 x the half width iterations: the diagnostics
   show which ran) and the refinement at full resolution: the outline still
   follows the centre line within 0.25 px, with its 4 corners. A 4 px line
   keeps the full-resolution field. */
TEST(a_line_5_px_wide_or_more_gets_its_gvf_at_half_resolution_and_keeps_its_accuracy)
{
    static const int widths[] = {4, 5, 8, 12, 20};
    int k;
    for (k = 0; k < 5; k++) {
        int lw = widths[k], i, ox1, want, wide;
        double worst = 0;
        pc_panel pn;
        pc_extract_params p;
        pc_image img;
        pc_status st;
        unsigned char *px = thick_rect(lw, 0, &ox1);
        memset(&p, 0, sizeof p);
        p.edge = PC_EDGE_LINE;   /* a 12-20 px stroke fills much of the box AUTO looks at */
        img.data = px; img.width = 1000; img.height = 800; img.stride = 1000; img.channels = 1;
        st = pc_extract_panel(&img, pc_point_make(PC_R(500), PC_R(150)), &p, NULL, &pn);
        CHECK(st == PC_OK, "lw %d: %s", lw, pc_status_str(st));
        if (st != PC_OK) { free(px); continue; }
        {   /* the stroke's centre lines (at .5 for an even width, on a
               pixel row or column for an odd one) */
            double c = (lw - 1) / 2.0, l = 200 - lw / 2 + c, r = 800 + (lw - lw / 2) - c;
            double t = 150 - lw / 2 + c, b = 650 + (lw - lw / 2) - c;
            for (i = 0; i < pn.n_boundary; i++) {
                double x = R2D(pn.boundary[i].x), y = R2D(pn.boundary[i].y), d;
                double ex = fmax(fmax(l - x, x - r), 0), ey = fmax(fmax(t - y, y - b), 0);
                d = ex > 0 || ey > 0 ? sqrt(ex * ex + ey * ey)
                                     : fmin(fmin(fabs(x - l), fabs(x - r)), fmin(fabs(y - t), fabs(y - b)));
                if (d > worst) worst = d;
            }
        }
        wide = (int)floor(R2D(pn.diag.line_width) + 0.5) >= 5;
        want = 20 + 6 * (int)floor((wide ? R2D(pn.diag.line_width) / 2 : R2D(pn.diag.line_width)) + 0.5);
        CHECK(wide == (lw >= 5), "lw %d: measured width %.2f", lw, R2D(pn.diag.line_width));
        CHECK(pn.diag.gvf_iterations == want, "lw %d (width %.2f): %d GVF iterations, %d at %s resolution", lw,
              R2D(pn.diag.line_width), pn.diag.gvf_iterations, want, wide ? "half" : "full");
        CHECK(worst <= 0.25, "lw %d: outline up to %.3f px off the centre line", lw, worst);
        CHECK(pn.n_segments == 4 && pn.n_darts == 0, "lw %d: %d segments, %d darts", lw, pn.n_segments, pn.n_darts);
        NOTE("lw %d: width %.2f, %d GVF iterations (%s resolution), outline worst %.3f px", lw,
             R2D(pn.diag.line_width), pn.diag.gvf_iterations, wide ? "half" : "full", worst);
        pc_panel_free(&pn);
        free(px);
    }
    {   /* a ring 10 px wide round a centre off the pixel grid: every
           direction of the outline, against the circle its centre line is */
        const double cx = 320.3, cy = 300.7, R = 220;
        int w = 640, h = 600, x, y;
        double worst = 0, sum = 0;
        pc_panel pn;
        pc_extract_params p;
        pc_image img;
        pc_status st;
        unsigned char *px = pct_canvas(w, h, 235);
        for (y = 0; y < h; y++)
            for (x = 0; x < w; x++)
                if (fabs(hypot(x - cx, y - cy) - R) <= 5) px[(size_t)y * w + x] = 40;
        memset(&p, 0, sizeof p);
        p.edge = PC_EDGE_LINE;
        img.data = px; img.width = w; img.height = h; img.stride = w; img.channels = 1;
        st = pc_extract_panel(&img, pc_point_make(PC_R(cx + R), PC_R(cy)), &p, NULL, &pn);
        CHECK(st == PC_OK, "ring: %s", pc_status_str(st));
        if (st == PC_OK) {
            for (x = 0; x < pn.n_boundary; x++) {
                double d = fabs(hypot(R2D(pn.boundary[x].x) - cx, R2D(pn.boundary[x].y) - cy) - R);
                sum += d;
                if (d > worst) worst = d;
            }
            CHECK(pn.diag.gvf_iterations == 20 + 6 * (int)floor(R2D(pn.diag.line_width) / 2 + 0.5),
                  "ring (width %.2f): %d GVF iterations", R2D(pn.diag.line_width), pn.diag.gvf_iterations);
            /* the full-resolution field gave 0.101 and 0.514 (the hard-edged
               ring's own digitisation), the half one 0.099 and 0.516 */
            CHECK(sum / pn.n_boundary <= 0.12 && worst <= 0.6, "ring: %.3f px off the circle on average, %.3f at worst",
                  sum / pn.n_boundary, worst);
            CHECK(pn.n_darts == 0, "ring: %d darts", pn.n_darts);
            NOTE("ring 10 px wide, radius %.0f: width %.2f, %d GVF iterations, %.3f px off the circle on average, "
                 "%.3f at worst, %d segments", R, R2D(pn.diag.line_width), pn.diag.gvf_iterations,
                 sum / pn.n_boundary, worst, pn.n_segments);
            pc_panel_free(&pn);
        }
        free(px);
    }
}

/* A closed dart drawn inside a square panel with a 5, 7 or 9 px line (the
   closed-dart votes then run at half resolution, as the GVF): found, its
   apex within 2 px of where the legs' centre lines meet and its legs' ends
   on the mouth. */
TEST(a_closed_dart_drawn_with_a_5_7_or_9_px_line_is_found_at_its_apex)
{
    static const int xy[] = {100, 100, 800, 100, 800, 800, 100, 800};
    int r;
    for (r = 2; r <= 4; r++) {   /* pen radius: 5, 7 and 9 px lines */
        int w = 900, h = 900;
        unsigned char *px = pct_canvas(w, h, 235);
        pc_panel pn;
        pc_extract_params p;
        pc_image img;
        pc_status st;
        pct_poly(px, w, h, xy, 4, r, 40);
        pct_line(px, w, h, 400, 100, 450, 400, r, 40);
        pct_line(px, w, h, 500, 100, 450, 400, r, 40);
        memset(&p, 0, sizeof p);
        p.edge = PC_EDGE_LINE;
        img.data = px; img.width = w; img.height = h; img.stride = w; img.channels = 1;
        st = pc_extract_panel(&img, pc_point_make(PC_R(650), PC_R(100)), &p, NULL, &pn);
        CHECK(st == PC_OK, "pen %d: %s", r, pc_status_str(st));
        if (st == PC_OK) {
            double ax = 0, ay = 0, l0 = 99, l1 = 99;
            CHECK(R2D(pn.diag.line_width) >= 4.5, "pen %d: measured width %.2f", r, R2D(pn.diag.line_width));
            CHECK(pn.n_darts == 1, "pen %d: %d darts", r, pn.n_darts);
            if (pn.n_darts == 1) {
                const pc_dart *d = &pn.darts[0];
                ax = R2D(d->apex.x); ay = R2D(d->apex.y);
                l0 = fmin(hypot(R2D(d->legs[0].x) - 400, R2D(d->legs[0].y) - 100),
                          hypot(R2D(d->legs[0].x) - 500, R2D(d->legs[0].y) - 100));
                l1 = fmin(hypot(R2D(d->legs[1].x) - 400, R2D(d->legs[1].y) - 100),
                          hypot(R2D(d->legs[1].x) - 500, R2D(d->legs[1].y) - 100));
                CHECK(hypot(ax - 450, ay - 400) <= 2, "pen %d: apex (%.2f, %.2f)", r, ax, ay);
                CHECK(l0 <= 2 && l1 <= 2, "pen %d: legs end %.2f and %.2f px from the mouth", r, l0, l1);
            }
            NOTE("pen %d: width %.2f, %d dart, apex (%.2f, %.2f), legs %.2f / %.2f px from the mouth", r,
                 R2D(pn.diag.line_width), pn.n_darts, ax, ay, l0, l1);
            pc_panel_free(&pn);
        }
        free(px);
    }
}

TEST(bad_input_gives_named_statuses)
{
    unsigned char *white = blank(200, 200, 240), *black = blank(200, 200, 5);
    pc_image img = {200, 200, 200, 1, white};
    pc_extract_params p;
    pc_panel pn;
    int x, y;
    memset(&p, 0, sizeof p);
    CHECK(pc_extract_panel(NULL, pc_point_make(PC_RI(5), PC_RI(5)), NULL, NULL, &pn) == PC_ERR_ARG, "NULL image");
    CHECK(pc_extract_panel(&img, pc_point_make(PC_RI(5), PC_RI(5)), NULL, NULL, NULL) == PC_ERR_ARG, "NULL out");
    CHECK(pc_extract_panel(&img, pc_point_make(PC_RI(-5), PC_RI(5)), NULL, NULL, &pn) == PC_ERR_OUTSIDE, "click outside");
    CHECK(pc_extract_panel(&img, pc_point_make(PC_RI(5), PC_RI(500)), NULL, NULL, &pn) == PC_ERR_OUTSIDE, "click below");
    CHECK(pc_extract_panel(&img, pc_point_make(PC_RI(100), PC_RI(100)), NULL, NULL, &pn) == PC_ERR_NO_EDGE, "all white");
    img.data = black;
    CHECK(pc_extract_panel(&img, pc_point_make(PC_RI(100), PC_RI(100)), NULL, NULL, &pn) == PC_ERR_NO_EDGE, "all black");
    /* a click on blank paper farther than the search radius from a line */
    img.data = white;
    for (y = 20; y < 180; y++) for (x = 20; x < 180; x++)
        if (x < 23 || x > 176 || y < 23 || y > 176) white[y * 200 + x] = 30;
    CHECK(pc_extract_panel(&img, pc_point_make(PC_RI(100), PC_RI(100)), NULL, NULL, &pn) == PC_ERR_NO_EDGE, "far from the line");
    CHECK(pc_extract_panel(&img, pc_point_make(PC_RI(22), PC_RI(100)), NULL, NULL, &pn) == PC_OK, "square panel");
    if (pn.n_segments) {
        NOTE("drawn square 154x154 (centre line 21.5..177.5): area %.1f, perimeter %.1f, %d segments",
             R2D(pn.area), R2D(pn.perimeter), pn.n_segments);
        pc_panel_free(&pn);
    }
    /* a panel cut off by the image border */
    memset(white, 240, 200 * 200);
    for (y = 0; y < 150; y++) for (x = 50; x < 150; x++)
        if (x < 53 || x > 146 || y > 146) white[y * 200 + x] = 30;
    CHECK(pc_extract_panel(&img, pc_point_make(PC_RI(51), PC_RI(80)), NULL, NULL, &pn) == PC_ERR_BORDER, "cut off by the border");
    p.err_max = PC_RI(-1);
    CHECK(pc_extract_panel(&img, pc_point_make(PC_RI(51), PC_RI(80)), &p, NULL, &pn) == PC_ERR_RANGE, "err_max < 0");
    p.err_max = 0; p.gvf_mu = PC_RI(1);
    CHECK(pc_extract_panel(&img, pc_point_make(PC_RI(51), PC_RI(80)), &p, NULL, &pn) == PC_ERR_RANGE, "mu > 1/4");
    p.gvf_mu = 0; p.edge = (pc_edge_kind)7;
    CHECK(pc_extract_panel(&img, pc_point_make(PC_RI(51), PC_RI(80)), &p, NULL, &pn) == PC_ERR_RANGE, "edge kind");
    img.channels = 0;
    CHECK(pc_extract_panel(&img, pc_point_make(PC_RI(51), PC_RI(80)), NULL, NULL, &pn) == PC_ERR_ARG, "channels 0");
    free(white); free(black);
}

/* The trace of a filled square is its boundary, clockwise, closed. */
TEST(moore_trace_of_a_square_is_its_clockwise_boundary)
{
    unsigned char m[20 * 20];
    int xs[200], ys[200], n = 0, i;
    long area2 = 0;
    memset(m, 0, sizeof m);
    for (i = 0; i < 400; i++) if (i % 20 >= 5 && i % 20 < 15 && i / 20 >= 5 && i / 20 < 15) m[i] = 1;
    CHECK(pc_trace_boundary(m, 20, 20, 20, 5, 5, xs, ys, 200, &n) == PC_OK, "trace");
    CHECK(n == 36, "boundary pixels %d (expected 36)", n);
    for (i = 0; i < n; i++) {
        int j = (i + 1) % n;
        area2 += (long)xs[i] * ys[j] - (long)xs[j] * ys[i];
        CHECK(abs(xs[j] - xs[i]) <= 1 && abs(ys[j] - ys[i]) <= 1, "step %d not 8-connected", i);
    }
    CHECK(area2 > 0, "clockwise on screen: twice the area %ld", area2);
    NOTE("36 boundary pixels, twice the shoelace area %ld (9x9 = 81 -> 162)", area2);
    CHECK(area2 == 162, "shoelace %ld", area2);
    CHECK(pc_trace_boundary(m, 20, 20, 20, 0, 0, xs, ys, 200, &n) == PC_ERR_ARG, "start off the object");
}

/* The semi-implicit snake, started on the rough trace of a disc of radius 70,
   settles in a radial field on the circle of radius 60 it points to. */
TEST(snake_in_a_radial_field_settles_on_the_target_circle)
{
    int w = 200, h = 200, x, y, i, it = 0;
    pc_real *u = (pc_real *)malloc(sizeof *u * (size_t)(w * h)), *v = (pc_real *)malloc(sizeof *v * (size_t)(w * h)), motion;
    pc_contour c;
    unsigned char *m = blank(w, h, 0);
    double worst = 0;
    for (y = 0; y < h; y++) for (x = 0; x < w; x++) {
        double dx = x - 100, dy = y - 100, r = sqrt(dx * dx + dy * dy), g = (60 - r) * 0.5;
        if (g > 0.5) g = 0.5;
        if (g < -0.5) g = -0.5;
        u[y * w + x] = r > 0 ? PC_R(g * dx / r) : 0;
        v[y * w + x] = r > 0 ? PC_R(g * dy / r) : 0;
        if (r < 70) m[y * w + x] = 1;
    }
    {
        pc_extract_params p; pc_contour t;
        memset(&p, 0, sizeof p); p.edge = PC_EDGE_FILL;
        for (i = 0; i < w * h; i++) m[i] = m[i] ? 230 : 20;
        CHECK(pc_rough_contour(m, w, h, w, pc_point_make(PC_RI(100), PC_RI(31)), &p, NULL, &t, NULL) == PC_OK, "rough of a disc");
        c = t;
    }
    if (c.pts) {
        CHECK(pc_snake(&c, u, v, w, h, 0, 0, NULL, &it, &motion) == PC_OK, "snake");
        for (i = 0; i < c.n; i++) {
            double dx = R2D(c.pts[i].x) - 100.0, dy = R2D(c.pts[i].y) - 100.0, e = fabs(sqrt(dx * dx + dy * dy) - 60);
            if (e > worst) worst = e;
        }
        NOTE("%d points after %d iterations: worst radius error %.3f px", c.n, it, worst);
        CHECK(worst < 0.25, "worst radius error %.3f", worst);
        pc_contour_free(&c);
    }
    free(u); free(v); free(m);
}

typedef struct found_acc { int total, found, as_fill, within; } found_acc;
static void found_panel(void *ctx, int a, const char *sheet, const pct_sheet *sh, int i,
                        const unsigned char *px, int w, int h)
{
    found_acc *c = (found_acc *)ctx;
    ex_result r = extract_at(sh, i, px, w, h, sh->panels[i].click.x, sh->panels[i].click.y);
    (void)a;
    c->total++;
    CHECK(r.status == PC_OK, "%s %s: %s", sheet, sh->panels[i].name, pc_status_str((pc_status)r.status));
    if (r.status != PC_OK) return;
    c->found++;
    c->as_fill += r.edge == PC_EDGE_FILL;
    CHECK(r.edge == PC_EDGE_FILL, "%s %s: edge kind %d", sheet, sh->panels[i].name, r.edge);
    c->within += r.s.mean_sym <= 0.25 && r.s.p95_sym <= 0.75 && r.s.hausdorff <= 3.0;
}

/* A cut piece whose title line the outline clips, at S times 50 dpi: a
   bright rectangle on a dark table, its edges at pixel borders, a line of
   print 6-10 px inside its bottom edge and the next line's tops (2 px) in
   its last rows, all in 50-dpi px times S, blurred. Returns the outline's
   mean offset (px, + outward) along the print and its worst, and the mean
   offset of the clean top edge. */
static int clipped_print_offsets(int S, double px_per_mm, double *bottom, double *worst, double *top)
{
    int W = 300 * S, H = 180 * S, X0 = 40 * S, Y0 = 40 * S, X1 = 260 * S - 1, Y1 = 140 * S - 1;
    unsigned char *im = pct_canvas(W, H, 110), *tmp = pct_canvas(W, H, 0);
    pc_image img;
    pc_extract_params p;
    pc_panel pn;
    pc_status st;
    int x, y, k, pass, nb = 0, nt = 0;
    double sb = 0, stp = 0;
    *bottom = *worst = *top = 0;
    for (y = Y0; y <= Y1; y++) for (x = X0; x <= X1; x++) im[y * W + x] = 205;
    for (x = 80 * S; x <= 220 * S; x++) {
        int xs = x / S;
        if (xs % 4 < 2) for (y = Y1 - 10 * S + 1; y <= Y1 - 6 * S; y++) im[y * W + x] = 70; /* a line of print */
        if (xs % 5 == 0) for (y = Y1 - 2 * S + 1; y <= Y1; y++) im[y * W + x] = 70;       /* the next, cut */
        if (xs % 10 < 3) for (y = Y1 - S + 1; y <= Y1; y++) im[y * W + x] = 70;
    }
    for (pass = 0; pass < 2 * S; pass++) { /* [1 4 6 4 1] / 16 both ways */
        static const int t[5] = {1, 4, 6, 4, 1};
        for (y = 0; y < H; y++) for (x = 0; x < W; x++) {
            int a = 0;
            for (k = -2; k <= 2; k++) a += t[k + 2] * im[y * W + (x + k < 0 ? 0 : x + k >= W ? W - 1 : x + k)];
            tmp[y * W + x] = (unsigned char)((a + 8) / 16);
        }
        for (y = 0; y < H; y++) for (x = 0; x < W; x++) {
            int a = 0;
            for (k = -2; k <= 2; k++) a += t[k + 2] * tmp[(y + k < 0 ? 0 : y + k >= H ? H - 1 : y + k) * W + x];
            im[y * W + x] = (unsigned char)((a + 8) / 16);
        }
    }
    img.width = W; img.height = H; img.stride = W; img.channels = 1; img.data = im;
    memset(&p, 0, sizeof p);
    p.edge = PC_EDGE_FILL;
    p.px_per_mm = PC_R(px_per_mm);
    st = pc_extract_panel(&img, pc_point_make(PC_RI(150 * S), PC_RI(Y0)), &p, NULL, &pn);
    CHECK(st == PC_OK, "S %d: %s", S, pc_status_str(st));
    if (st == PC_OK) {
        pc_point *sp;
        int ns, i;
        if (pc_panel_sample(&pn, PC_RQ(1, 2), NULL, &sp, &ns) == PC_OK) {
            for (i = 0; i < ns; i++) {
                double px = R2D(sp[i].x), py = R2D(sp[i].y);
                if (px < 84 * S || px > 220 * S) continue;
                if (py > Y1 - 10 * S) {
                    double e = py - (Y1 + 0.5);
                    nb++; sb += e;
                    if (fabs(e) > fabs(*worst)) *worst = e;
                } else if (py < Y0 + 10 * S) { nt++; stp += (Y0 - 0.5) - py; }
            }
            pc_free(NULL, sp);
        }
        pc_panel_free(&pn);
    }
    free(tmp);
    free(im);
    if (nb) *bottom = sb / nb;
    if (nt) *top = stp / nt;
    NOTE("S %d (%.2f px/mm): %d samples along the print, mean offset %+.3f px, worst %+.3f; clean top edge %+.3f",
         S, px_per_mm, nb, *bottom, *worst, *top);
    return nb > 200 * S && nt > 200 * S;
}

/* Print clipped by a cut edge darkens the piece's last pixels between the
   letters, and the step's centroid lay up to 1.5 px (at 50 dpi) inside
   along them. At 50 dpi (no scale given) the outline along the print stays
   within 0.25 px of the edge on average and 0.6 px everywhere (before: mean
   -0.77, worst -1.07); at 250 dpi, with the scale given, within 0.25 px of
   where the locator puts the clean top edge (-0.47: the blur of 10 passes)
   on average and 0.6 px everywhere (before: -3.90, worst -8.19). */
TEST(print_clipped_by_a_cut_edge_does_not_pull_the_outline_in)
{
    double b, w, t;
    CHECK(clipped_print_offsets(1, 0, &b, &w, &t), "samples");
    CHECK(fabs(b) <= 0.25 && fabs(w) <= 0.6, "50 dpi: mean %+.3f worst %+.3f", b, w);
    CHECK(clipped_print_offsets(5, 5 * 1.968504, &b, &w, &t), "samples");
    CHECK(fabs(b - t) <= 0.25 && fabs(w - t) <= 0.6, "250 dpi: mean %+.3f worst %+.3f against %+.3f", b, w, t);
}

/* Cut pieces (fill mode) at the truth's clicks, edge kind left to the
   library: every piece is found as a cut edge, none missed. A piece with
   print near the click (wahid pocketFacing: its text is the darkest grey
   of the click's box and covers little of it) looks like a drawn line to
   the box test; its trace cannot close, and the other kind is tried. The
   pieces within every line target are counted (13 of 14 measured; 11
   before print clipped by a piece's edge was handled). */
TEST(every_cut_piece_is_found_as_a_cut_edge_in_auto_mode)
{
    found_acc c;
    memset(&c, 0, sizeof c);
    for_each_panel(fill_sheets, N_FILL_SHEETS, found_panel, &c);
    NOTE("%d cut pieces: %d found, %d as cut edges, %d within every target", c.total, c.found, c.as_fill, c.within);
    CHECK(c.total == 14 && c.found == c.total && c.as_fill == c.total, "found %d, as fill %d of %d", c.found,
          c.as_fill, c.total);
    CHECK(c.within >= 13, "%d within every target", c.within);
}

int main(void)
{
    RUN(a_notch_tick_across_the_line_leaves_no_spike);
    RUN(a_letter_or_an_arrow_head_touching_the_line_does_not_pull_the_outline);
    RUN(moore_trace_of_a_square_is_its_clockwise_boundary);
    RUN(snake_in_a_radial_field_settles_on_the_target_circle);
    RUN(bad_input_gives_named_statuses);
    RUN(generated_line_panels_meet_the_accuracy_targets_with_their_darts);
    RUN(a_narrow_dart_whose_trace_stops_short_keeps_its_apex);
    RUN(a_short_dart_is_fitted_on_its_legs_only);
    RUN(patterns_dev_panels_meet_the_accuracy_targets);
    RUN(cut_piece_darts_are_found_at_their_apex);
    RUN(every_cut_piece_is_found_as_a_cut_edge_in_auto_mode);
    RUN(print_clipped_by_a_cut_edge_does_not_pull_the_outline_in);
    RUN(fitted_segments_never_loop);
    RUN(fitted_segments_never_hook_back_at_their_ends);
    RUN(clicks_within_10px_of_the_outline_give_the_same_outline);
    RUN(a_click_beside_the_dashes_of_a_seam_line_finds_the_outline);
    RUN(a_click_10px_off_a_cut_piece_finds_the_piece);
    RUN(a_sharp_tip_whose_sides_curve_keeps_its_apex);
    RUN(drawn_dart_apexes_lie_within_a_px_of_the_truth);
    RUN(a_panel_near_the_rough_window_edge_is_not_joined_to_the_window);
    RUN(a_44_or_50_px_wide_line_is_opened_and_followed_along_its_centre);
    RUN(a_line_5_px_wide_or_more_gets_its_gvf_at_half_resolution_and_keeps_its_accuracy);
    RUN(a_closed_dart_drawn_with_a_5_7_or_9_px_line_is_found_at_its_apex);
    return TEST_SUMMARY();
}
