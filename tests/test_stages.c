/* test_stages.c - the extraction's stages as public calls: run one after
   another (pc_rough_contour, pc_edge_map, pc_gvf, pc_snake,
   pc_refine_boundary, pc_find_darts, pc_bezier_fit) they give the whole
   job's panel; each later stage does its step on analytic input; each
   rejects bad input with its own status. */
#define STB_IMAGE_IMPLEMENTATION
#include <stb_image.h>
#include "panelcut.h"
#include "pc_test.h"
#include "pct_eval.h"
#include "pct_synth.h"
#include "pct_sheets.h"

static pct_pt *to_pct(const pc_point *p, int n)
{
    pct_pt *q = (pct_pt *)malloc(sizeof *q * (size_t)(n > 0 ? n : 1));
    int i;
    for (i = 0; i < n; i++) { q[i].x = R2D(p[i].x); q[i].y = R2D(p[i].y); }
    return q;
}

/* Mean distance from the samples of curves a to the polyline of curves b. */
static double curves_mean_dist(const pc_bezier *a, int na, const pc_bezier *b, int nb)
{
    pc_point *pa = NULL, *pb = NULL;
    int n1 = 0, n2 = 0, i;
    double sum = 0;
    if (pc_bezier_sample(a, na, PC_RQ(1, 2), NULL, &pa, &n1) != PC_OK) return 1e9;
    if (pc_bezier_sample(b, nb, PC_RQ(1, 2), NULL, &pb, &n2) != PC_OK) { pc_free(NULL, pa); return 1e9; }
    {
        pct_pt *qa = to_pct(pa, n1), *qb = to_pct(pb, n2);
        for (i = 0; i < n1; i++) sum += pct_dist_brute(qa[i], qb, n2);
        free(qa); free(qb);
    }
    pc_free(NULL, pa); pc_free(NULL, pb);
    return n1 ? sum / n1 : 1e9;
}

typedef struct chain_out {
    pc_status st;
    int gvf_iterations;
    pc_bezier *segs; int n_segs;
    pc_dart_set ds;
} chain_out;

/* The whole job done stage by stage with the public calls and the whole
   job's defaults (GVF over the full region instead of its band). */
static chain_out run_chain(const unsigned char *g, int w, int h, pc_point click, const pc_extract_params *p)
{
    chain_out o;
    pc_extract_diag d;
    pc_contour z;
    pc_real *f = NULL, *u = NULL, *v = NULL;
    int it = 0;
    pc_real motion;
    memset(&o, 0, sizeof o);
    memset(&d, 0, sizeof d);
    o.st = pc_rough_contour(g, w, h, w, click, p, NULL, &z, &d);
    if (o.st != PC_OK) return o;
    {
        size_t n = (size_t)d.region_w * d.region_h;
        f = (pc_real *)malloc(n * sizeof *f); u = (pc_real *)malloc(n * sizeof *u);
        v = (pc_real *)malloc(n * sizeof *v);
    }
    o.st = pc_edge_map(g, w, h, w, &d, d.region_x, d.region_y, d.region_w, d.region_h, NULL, f);
    if (o.st == PC_OK) {
        int iters = 20 + 6 * (int)(R2D(d.line_width) + 0.5);
        o.gvf_iterations = iters;
        o.st = pc_gvf(f, d.region_w, d.region_h, PC_RQ(2, 10), iters, u, v, NULL, NULL, NULL);
    }
    if (o.st == PC_OK) o.st = pc_snake(&z, u, v, d.region_w, d.region_h, d.region_x, d.region_y, NULL, &it, &motion);
    free(f); free(u); free(v);
    if (o.st == PC_OK) o.st = pc_refine_boundary(g, w, h, w, &d, &z, NULL);
    if (o.st == PC_OK) o.st = pc_find_darts(g, w, h, w, &d, p, &z, &o.ds);
    if (o.st == PC_OK)
        o.st = pc_bezier_fit(z.pts, z.n, o.ds.breaks, o.ds.n_breaks, PC_RQ(1, 2), NULL, &o.segs, &o.n_segs, NULL);
    pc_contour_free(&z);
    return o;
}

typedef struct stage_acc { int total, same; double worst_mean, worst_haus, worst_gap; } stage_acc;
static void stage_panel(void *ctx, int a, const char *sheet, const pct_sheet *sh, int i,
                        const unsigned char *px, int w, int h)
{
    stage_acc *c = (stage_acc *)ctx;
    const char *name = sh->panels[i].name;
    pc_extract_params p;
    pc_image img;
    pc_panel pn;
    pc_point click = pc_point_make(PC_R(sh->panels[i].click.x), PC_R(sh->panels[i].click.y));
    chain_out o;
    pct_score sc;
    (void)a;
    memset(&p, 0, sizeof p);
    p.px_per_mm = PC_R(sh->px_per_mm);
    img.width = w; img.height = h; img.stride = w; img.channels = 1; img.data = px;
    o = run_chain(px, w, h, click, &p);
    CHECK(o.st == PC_OK, "%s %s: chain %s", sheet, name, pc_status_str(o.st));
    if (o.st == PC_OK && pc_extract_panel(&img, click, &p, NULL, &pn) == PC_OK) {
        pc_point *sp; int ns, k, half; pct_pt ap[32], *pp;
        double gap = curves_mean_dist(o.segs, o.n_segs, pn.segments, pn.n_segments);
        if (pc_bezier_sample(o.segs, o.n_segs, PC_RQ(1, 2), NULL, &sp, &ns) == PC_OK) {
            pp = to_pct(sp, ns);
            for (k = 0; k < o.ds.n_darts && k < 32; k++) {
                ap[k].x = R2D(o.ds.darts[k].apex.x); ap[k].y = R2D(o.ds.darts[k].apex.y);
            }
            pct_score_panel(&sh->panels[i], pp, ns, ap, o.ds.n_darts < 32 ? o.ds.n_darts : 32, &sc);
            NOTE("%-22s %-10s stages: mean %.3f p95 %.3f haus %.2f darts %d/%d false %d; "
                 "whole job's darts %d, curves %.3f px apart", sheet, name, sc.mean_sym,
                 sc.p95_sym, sc.hausdorff, sc.darts_found, sc.darts_true, sc.false_darts, pn.n_darts, gap);
            CHECK(sc.mean_sym <= 0.25 && sc.p95_sym <= 0.75 && sc.hausdorff <= 3.0,
                  "%s %s: mean %.3f p95 %.3f haus %.2f", sheet, name, sc.mean_sym, sc.p95_sym, sc.hausdorff);
            CHECK(sc.darts_found == sc.darts_true && sc.false_darts == 0, "%s %s: darts %d/%d false %d",
                  sheet, name, sc.darts_found, sc.darts_true, sc.false_darts);
            CHECK(o.ds.n_darts == pn.n_darts, "%s %s: %d darts, whole job %d", sheet, name, o.ds.n_darts,
                  pn.n_darts);
            /* the whole job's field at half resolution (a line 5 px wide or
               more: fewer iterations) against this full-resolution one:
               the refinement takes both to the line's centre */
            half = pn.diag.gvf_iterations != o.gvf_iterations;
            CHECK(gap <= (half ? 0.05 : 0.01), "%s %s: %.3f px from the whole job's curves (its GVF at %s resolution)",
                  sheet, name, gap, half ? "half" : "full");
            if (sc.mean_sym > c->worst_mean) c->worst_mean = sc.mean_sym;
            if (sc.hausdorff > c->worst_haus) c->worst_haus = sc.hausdorff;
            if (gap > c->worst_gap) c->worst_gap = gap;
            c->total++;
            c->same += o.n_segs == pn.n_segments &&
                       memcmp(o.segs, pn.segments, sizeof *o.segs * (size_t)o.n_segs) == 0;
            free(pp);
            pc_free(NULL, sp);
        }
        pc_panel_free(&pn);
    }
    pc_free(NULL, o.segs);
    pc_dart_set_free(&o.ds);
}

/* Every panel of a generated line sheet (darts, notches, seam lines) and of
   a cut-piece photo, extracted stage by stage: within the accuracy targets
   of the truth, every dart found, and within a small distance of the whole
   job's curves (the only difference: GVF over the full region). The
   quick runs (valgrind, qemu) take the first three sheets. */
TEST(public_stages_in_turn_give_the_whole_jobs_panel)
{
    static const char *s[] = {"gen-line-bodice.json", "gen-fill-mat.json", "gen-line-notches.json",
                              "gen-line-block.json", "gen-line-jpeg.json", "gen-line-seam-near.json",
                              "gen-line-thick.json", "gen-line-thin.json", "gen-fill-wood.json",
                              "patterns-dev/brian-m36-2.json"};
    int nsheets = pct_quick() ? 3 : (int)(sizeof s / sizeof *s);
    stage_acc c;
    memset(&c, 0, sizeof c);
    for_each_panel(s, nsheets, stage_panel, &c);
    NOTE("%d panels stage by stage: worst mean %.3f, worst hausdorff %.2f, curves at most %.3f px from the "
         "whole job's, %d identical to it", c.total, c.worst_mean, c.worst_haus, c.worst_gap, c.same);
    CHECK(c.total >= (nsheets < 10 ? 3 : 13), "%d panels compared", c.total);
}

/* A circle of radius 80 drawn as a 3 px line (coverage-weighted grey), a
   boundary started 1.5 px outside it: refined onto the line's centre. */
TEST(refinement_moves_a_boundary_onto_the_lines_centre)
{
    int w = 220, h = 220, x, y, i, n = 0, moved = 0;
    unsigned char *g = pct_canvas(w, h, 245);
    pc_point pts[600];
    pc_contour z;
    pc_extract_diag d;
    double worst = 0, sum = 0, worst0 = 0;
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {   /* 4 x 4 supersampled coverage of the ring 78.5 <= r <= 81.5 */
            int sx, sy, cov = 0;
            for (sy = 0; sy < 4; sy++)
                for (sx = 0; sx < 4; sx++) {
                    double dx = x - 110 + (sx - 1.5) / 4, dy = y - 110 + (sy - 1.5) / 4, r = sqrt(dx * dx + dy * dy);
                    cov += r >= 78.5 && r <= 81.5;
                }
            g[y * w + x] = (unsigned char)(245 - (245 - 30) * cov / 16);
        }
    for (i = 0; i < 503; i++) {      /* 1 px apart, radius 81.5 */
        double t = 2 * 3.14159265358979 * i / 503;
        pts[n++] = pc_point_make(PC_R(110 + 81.5 * cos(t)), PC_R(110 + 81.5 * sin(t)));
    }
    memset(&d, 0, sizeof d);
    d.edge_used = PC_EDGE_LINE; d.line_width = PC_RI(3); d.paper_level = 245; d.ink_level = 30;
    CHECK(pc_contour_make(pts, n, NULL, &z) == PC_OK, "contour");
    CHECK(pc_refine_boundary(g, w, h, w, &d, &z, &moved) == PC_OK, "refine");
    for (i = 0; i < z.n; i++) {
        double dx = R2D(z.pts[i].x) - 110, dy = R2D(z.pts[i].y) - 110, e = fabs(sqrt(dx * dx + dy * dy) - 80);
        sum += e;
        if (e > worst) worst = e;
    }
    worst0 = 1.5;
    NOTE("%d moves of %d points: radius error mean %.3f, worst %.3f px (started %.1f px out)", moved, z.n,
         z.n ? sum / z.n : 0, worst, worst0);
    CHECK(moved >= z.n, "%d moves for %d points", moved, z.n);
    CHECK(z.n == n && sum / z.n <= 0.05 && worst <= 0.15, "mean %.3f worst %.3f", sum / z.n, worst);
    pc_contour_free(&z);
    free(g);
}

/* The small drafted block with a V dart (apex (72, 80), legs to (64, 12)
   and (80, 12)): a boundary along the line's centre whose dart tip and
   corners are cut 5 px short (as a snake leaves them) gets its dart back,
   apex within 1 px, and the fit through its breaks is the polygon. */
TEST(dart_stage_gives_back_a_darts_sharp_apex_and_the_corners)
{
    int w, h, i, k, n = 0, ns = 0, nsp = 0;
    pc_point click, *sp = NULL;
    unsigned char *g = pct_small_panel(&w, &h, &click);
    static pc_point pts[2000];
    pct_pt truth[8], *q;
    pc_contour z;
    pc_extract_diag d;
    pc_dart_set ds;
    pc_bezier *segs = NULL;
    double apex_err = 1e9, haus = 0;
    const int nv = 7;
    (void)click;
    for (i = 0; i < nv; i++) { truth[i].x = pct_small_xy[2 * i]; truth[i].y = pct_small_xy[2 * i + 1]; }
    for (i = 0; i < nv; i++) {       /* each side, 0.5 px steps, 5 px short of both ends */
        pct_pt a = truth[i], b = truth[(i + 1) % nv];
        double len = sqrt((b.x - a.x) * (b.x - a.x) + (b.y - a.y) * (b.y - a.y)), t;
        for (t = 5; t <= len - 5; t += 0.5)
            pts[n++] = pc_point_make(PC_R(a.x + (b.x - a.x) * t / len), PC_R(a.y + (b.y - a.y) * t / len));
    }
    memset(&d, 0, sizeof d);
    d.edge_used = PC_EDGE_LINE; d.line_width = PC_RI(3); d.paper_level = 240; d.ink_level = 20;
    CHECK(pc_contour_make(pts, n, NULL, &z) == PC_OK, "contour");
    CHECK(pc_find_darts(g, w, h, w, &d, NULL, &z, &ds) == PC_OK, "darts");
    for (k = 0; k < ds.n_darts; k++) {
        double dx = R2D(ds.darts[k].apex.x) - 72, dy = R2D(ds.darts[k].apex.y) - 80, e = sqrt(dx * dx + dy * dy);
        if (e < apex_err) apex_err = e;
    }
    CHECK(pc_bezier_fit(z.pts, z.n, ds.breaks, ds.n_breaks, PC_RQ(1, 2), NULL, &segs, &ns, NULL) == PC_OK, "fit");
    if (segs && pc_bezier_sample(segs, ns, PC_RQ(1, 2), NULL, &sp, &nsp) == PC_OK) {
        q = to_pct(sp, nsp);
        for (i = 0; i < nsp; i++) { double e = pct_dist_brute(q[i], truth, nv); if (e > haus) haus = e; }
        for (i = 0; i < nv; i++) {   /* and back: every vertex reached */
            double e = pct_dist_brute(truth[i], q, nsp);
            if (e > haus) haus = e;
        }
        free(q);
    }
    NOTE("%d darts (apex %.2f px from the truth), %d breaks, %d segments, %d notches: hausdorff to the polygon %.2f px",
         ds.n_darts, apex_err, ds.n_breaks, ns, ds.n_notches, haus);
    CHECK(ds.n_darts == 1 && apex_err <= 1.0, "%d darts, apex %.2f px off", ds.n_darts, apex_err);
    CHECK(ds.n_breaks >= nv, "%d breaks for %d vertices", ds.n_breaks, nv);
    for (i = 1; i < ds.n_breaks; i++) CHECK(ds.breaks[i] > ds.breaks[i - 1] && ds.breaks[i] < z.n, "break %d", i);
    CHECK(haus <= 1.0, "hausdorff %.2f", haus);
    pc_free(NULL, sp); pc_free(NULL, segs);
    pc_dart_set_free(&ds);
    CHECK(ds.darts == NULL && ds.n_breaks == 0, "freed set is empty");
    pc_contour_free(&z);
    free(g);
}

/* Levels the rough stage never gives, contours too short or off the image,
   regions outside it: each its own status, outputs left empty. */
TEST(later_stages_reject_bad_levels_contours_and_regions)
{
    int w, h, n = 0;
    pc_point click, pts[4];
    unsigned char *g = pct_small_panel(&w, &h, &click);
    pc_extract_diag d, bad;
    pc_contour z, far;
    pc_dart_set ds;
    pc_real f[16];
    pts[0] = pc_point_make(PC_RI(12), PC_RI(12)); pts[1] = pc_point_make(PC_RI(148), PC_RI(12));
    pts[2] = pc_point_make(PC_RI(148), PC_RI(148)); pts[3] = pc_point_make(PC_RI(12), PC_RI(148));
    memset(&d, 0, sizeof d);
    d.edge_used = PC_EDGE_LINE; d.line_width = PC_RI(3); d.paper_level = 240; d.ink_level = 20;
    CHECK(pc_contour_make(pts, 0, NULL, &z) == PC_ERR_SIZE && z.pts == NULL, "empty contour");
    CHECK(pc_contour_make(NULL, 4, NULL, &z) == PC_ERR_ARG, "NULL points");
    CHECK(pc_contour_make(pts, 2, NULL, &z) == PC_OK, "two points");
    CHECK(pc_refine_boundary(g, w, h, w, &d, &z, &n) == PC_ERR_SIZE, "two-point contour refined");
    CHECK(pc_find_darts(g, w, h, w, &d, NULL, &z, &ds) == PC_ERR_SIZE && ds.darts == NULL, "two-point contour");
    pc_contour_free(&z);
    CHECK(pc_contour_make(pts, 4, NULL, &z) == PC_OK, "square");
    bad = d; bad.edge_used = PC_EDGE_AUTO;
    CHECK(pc_refine_boundary(g, w, h, w, &bad, &z, &n) == PC_ERR_RANGE, "AUTO is not a measured kind");
    bad = d; bad.ink_level = 240;
    CHECK(pc_find_darts(g, w, h, w, &bad, NULL, &z, &ds) == PC_ERR_RANGE, "ink as light as paper");
    bad = d; bad.line_width = 0;
    CHECK(pc_edge_map(g, w, h, w, &bad, 0, 0, 4, 4, NULL, f) == PC_ERR_RANGE, "zero line width");
    CHECK(pc_refine_boundary(g, w, h, w, NULL, &z, &n) == PC_ERR_ARG, "NULL levels");
    CHECK(pc_refine_boundary(NULL, w, h, w, &d, &z, &n) == PC_ERR_ARG, "NULL image");
    CHECK(pc_refine_boundary(g, w, h, w - 1, &d, &z, &n) == PC_ERR_SIZE, "stride under width");
    CHECK(pc_edge_map(g, w, h, w, &d, w - 3, 0, 4, 4, NULL, f) == PC_ERR_RANGE, "region past the right edge");
    CHECK(pc_edge_map(g, w, h, w, &d, 0, 0, 1, 4, NULL, f) == PC_ERR_RANGE, "region one column wide");
    CHECK(pc_edge_map(g, w, h, w, &d, 0, 0, 4, 4, NULL, NULL) == PC_ERR_ARG, "NULL field");
    {
        pc_point off[4];
        int i;
        for (i = 0; i < 4; i++) off[i] = pc_point_make(PC_RI(-400 - 10 * i), PC_RI(-400));
        off[3].y = PC_RI(-390);
        CHECK(pc_contour_make(off, 4, NULL, &far) == PC_OK, "far contour");
        CHECK(pc_refine_boundary(g, w, h, w, &d, &far, &n) == PC_ERR_OUTSIDE, "contour off the image");
        pc_contour_free(&far);
    }
    {
        pc_extract_params p;
        memset(&p, 0, sizeof p);
        p.corner_deg = PC_RI(180);
        CHECK(pc_find_darts(g, w, h, w, &d, &p, &z, &ds) == PC_ERR_RANGE, "corner angle out of range");
    }
    pc_contour_free(&z);
    free(g);
}

int main(void)
{
    RUN(refinement_moves_a_boundary_onto_the_lines_centre);
    RUN(dart_stage_gives_back_a_darts_sharp_apex_and_the_corners);
    RUN(later_stages_reject_bad_levels_contours_and_regions);
    RUN(public_stages_in_turn_give_the_whole_jobs_panel);
    return TEST_SUMMARY();
}
