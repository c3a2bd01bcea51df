/* test_sheet.c - whole-sheet mode (pc_find_panels, issue 9) on
   fixtures/patterns-dev/charlie-m36-multi1 (8 panels, title block, test box,
   legend, arrows; all_panels) and fixtures/gen-multi (4 panels).
   Each sheet is run once and the result shared by the tests that read it.
   The fixed build checks seeding, order and scale (seeds_only); extraction
   accuracy is asserted in the float build (the Q16.16 extraction geometry
   is issue 6). */
#define STB_IMAGE_IMPLEMENTATION
#include <stb_image.h>
#include "panelcut.h"
#include "pc_test.h"
#include "pct_eval.h"

#ifdef PANELCUT_FIXED
static double fr(pc_real v) { return v / 65536.0; }
#define SEEDS_ONLY 1
#else
static double fr(pc_real v) { return (double)v; }
#define SEEDS_ONLY 0
#endif

typedef struct Run {
    int loaded; pc_status st;
    pct_sheet sh;
    unsigned char *px; int w, h;
    pc_panel *pans; int n;
    pc_sheet_result r;
    pct_ppanel *pp; int *pair; int extra;
} Run;

static Run charlie, gen, bfill, wfill, gwood, gmat;

static unsigned char *load_png(const char *json, int *w, int *h)
{
    char png[512]; int n;
    snprintf(png, sizeof png, "%.*s.png", (int)(strlen(json) - 5), json);
    return stbi_load(png, w, h, &n, 1);
}

static void bbox(const pct_pt *p, int n, double b[4])
{
    int i;
    b[0] = b[2] = p[0].x; b[1] = b[3] = p[0].y;
    for (i = 1; i < n; i++) {
        if (p[i].x < b[0]) b[0] = p[i].x;
        if (p[i].y < b[1]) b[1] = p[i].y;
        if (p[i].x > b[2]) b[2] = p[i].x;
        if (p[i].y > b[3]) b[3] = p[i].y;
    }
}

/* pct_pair_panels per true panel over the predicted panels whose box meets
   its box (+20 px): its distance grid visits every cell for a query far
   outside the polyline, so all 8 x 8 pairs of the whole sheet take ~40 s;
   panels whose boxes do not meet are never the nearest. One-to-one: a
   predicted panel claimed twice pairs with neither. Returns the extras. */
static int pair_panels(const pct_sheet *sh, const pct_ppanel *pp, int npp, int *pair_of)
{
    int i, j, used = 0, *claims = (int *)calloc((size_t)npp + 1, sizeof(int));
    pct_ppanel *sub = (pct_ppanel *)calloc((size_t)npp + 1, sizeof *sub);
    int *idx = (int *)calloc((size_t)npp + 1, sizeof(int));
    for (i = 0; i < sh->n_panels; i++) {
        pct_sheet one = *sh;
        double tb[4], pb[4];
        int ns = 0, p1 = -1;
        pair_of[i] = -1;
        one.panels = &sh->panels[i]; one.n_panels = 1;
        bbox(sh->panels[i].outline, sh->panels[i].n_outline, tb);
        for (j = 0; j < npp; j++) {
            if (pp[j].n_outline < 1) continue;
            bbox(pp[j].outline, pp[j].n_outline, pb);
            if (pb[0] > tb[2] + 20 || pb[2] < tb[0] - 20 || pb[1] > tb[3] + 20 || pb[3] < tb[1] - 20) continue;
            sub[ns] = pp[j]; idx[ns++] = j;
        }
        if (ns && pct_pair_panels(&one, sub, ns, &p1) >= 0 && p1 >= 0) { pair_of[i] = idx[p1]; claims[idx[p1]]++; }
    }
    for (i = 0; i < sh->n_panels; i++)
        if (pair_of[i] >= 0 && claims[pair_of[i]] > 1) pair_of[i] = -1;
    for (j = 0; j < npp; j++) used += claims[j] == 1;
    free(claims); free(sub); free(idx);
    return npp - used;
}

static void run_sheet(Run *R, const char *json)
{
    char err[256]; int i;
    pc_sheet_params p;
    pc_image img;
    if (R->loaded) return;
    R->loaded = 1;
    if (pct_sheet_load(json, &R->sh, err, sizeof err)) { R->st = PC_ERR_PARSE; printf("    %s\n", err); return; }
    R->px = load_png(json, &R->w, &R->h);
    if (!R->px) { R->st = PC_ERR_PARSE; return; }
    img.width = R->w; img.height = R->h; img.stride = R->w; img.channels = 1; img.data = R->px;
    memset(&p, 0, sizeof p);
    p.seeds_only = SEEDS_ONLY;
    R->st = pc_find_panels(&img, &p, NULL, &R->pans, &R->n, &R->r);
    if (R->st != PC_OK) return;
    R->pp = (pct_ppanel *)calloc((size_t)R->n + 1, sizeof *R->pp);
    R->pair = (int *)calloc((size_t)R->sh.n_panels + 1, sizeof *R->pair);
    for (i = 0; i < R->n; i++) {
        pc_point *pts; int m, j;
        if (SEEDS_ONLY) {   /* the seed's box as a polyline: enough to pair */
            pct_pt *o = (pct_pt *)malloc(4 * sizeof *o);
            const pc_sheet_box *b = &R->r.boxes[i];
            o[0].x = b->seed_x0; o[0].y = b->seed_y0; o[1].x = b->seed_x1; o[1].y = b->seed_y0;
            o[2].x = b->seed_x1; o[2].y = b->seed_y1; o[3].x = b->seed_x0; o[3].y = b->seed_y1;
            R->pp[i].outline = o; R->pp[i].n_outline = 4;
            continue;
        }
        if (pc_panel_sample(&R->pans[i], PC_RQ(1, 2), NULL, &pts, &m) != PC_OK) continue;
        R->pp[i].outline = (pct_pt *)malloc((size_t)m * sizeof(pct_pt));
        for (j = 0; j < m; j++) { R->pp[i].outline[j].x = fr(pts[j].x); R->pp[i].outline[j].y = fr(pts[j].y); }
        R->pp[i].n_outline = m;
        pc_free(NULL, pts);
    }
    R->extra = pair_panels(&R->sh, R->pp, R->n, R->pair);
}

static void run_free(Run *R)
{
    int i;
    if (R->st == PC_OK && R->loaded) pc_sheet_free(R->pans, R->n, &R->r);
    for (i = 0; R->pp && i < R->n; i++) free(R->pp[i].outline);
    free(R->pp); free(R->pair);
    stbi_image_free(R->px);
    pct_sheet_free(&R->sh);
}

static void check_found(Run *R, const char *name)
{
    int i, missed = 0;
    CHECK(R->st == PC_OK, "%s: %s", name, pc_status_str(R->st));
    if (R->st != PC_OK) return;
    for (i = 0; i < R->sh.n_panels; i++) if (R->pair[i] < 0) { missed++; NOTE("missed %s", R->sh.panels[i].name); }
    NOTE("%s: %d panels reported, %d true, %d missed, %d extra (seeds %d, closed %d, failed %d)",
         name, R->n, R->sh.n_panels, missed, R->extra, R->r.seeds, R->r.closed, R->r.failed);
    CHECK(missed == 0, "%d missed", missed);
    CHECK(R->sh.all_panels == 1, "sheet lists all panels");
    CHECK(R->extra == 0 && R->n == R->sh.n_panels, "%d extra, %d reported", R->extra, R->n);
}

static void check_accuracy(Run *R, const char *name, double limit_each, double limit_mean)
{
    int i, n = 0; double sum = 0, worst = 0;
    if (SEEDS_ONLY) { NOTE("fixed build: extraction accuracy is asserted in the float build"); return; }
    CHECK(R->st == PC_OK, "%s", pc_status_str(R->st));
    if (R->st != PC_OK) return;
    for (i = 0; i < R->sh.n_panels; i++) {
        pct_score s;
        if (R->pair[i] < 0) continue;
        if (pct_score_panel(&R->sh.panels[i], R->pp[R->pair[i]].outline, R->pp[R->pair[i]].n_outline, NULL, 0, &s)) continue;
        NOTE("%s %-22s id %d  mean %.3f px  p95 %.3f  hausdorff %.2f", name, R->sh.panels[i].name,
             R->pair[i] + 1, s.mean_sym, s.p95_sym, s.hausdorff);
        CHECK(s.mean_sym <= limit_each, "%s mean %.3f > %.2f", R->sh.panels[i].name, s.mean_sym, limit_each);
        sum += s.mean_sym; n++;
        if (s.mean_sym > worst) worst = s.mean_sym;
    }
    NOTE("%s: mean over %d panels %.3f px, worst %.3f", name, n, n ? sum / n : 0, worst);
    CHECK(n == R->sh.n_panels, "%d scored", n);
    CHECK(n && sum / n <= limit_mean, "mean %.3f", n ? sum / n : 0);
}

/* ids in reading order: the true names in the expected order */
static void check_order(Run *R, const char *const *names, int n)
{
    int k;
    CHECK(R->st == PC_OK, "%s", pc_status_str(R->st));
    if (R->st != PC_OK) return;
    for (k = 0; k < n && k < R->n; k++) {
        int i, who = -1;
        for (i = 0; i < R->sh.n_panels; i++) if (R->pair[i] == k) who = i;
        NOTE("id %d = %-22s box %.0f,%.0f - %.0f,%.0f", R->r.boxes[k].id, who >= 0 ? R->sh.panels[who].name : "?",
             fr(R->r.boxes[k].x0), fr(R->r.boxes[k].y0), fr(R->r.boxes[k].x1), fr(R->r.boxes[k].y1));
        CHECK(R->r.boxes[k].id == k + 1, "id %d at %d", R->r.boxes[k].id, k);
        CHECK(who >= 0 && !strcmp(R->sh.panels[who].name, names[k]), "position %d: %s, want %s", k + 1,
              who >= 0 ? R->sh.panels[who].name : "?", names[k]);
    }
    CHECK(R->n == n, "%d panels", R->n);
}

TEST(charlie_multi_every_panel_found_nothing_else)
{ run_sheet(&charlie, PCT_FIXTURES "patterns-dev/charlie-m36-multi1.json"); check_found(&charlie, "charlie-m36-multi1"); }

TEST(charlie_multi_accuracy_per_panel)
{   /* single clicks at the true clicks: every panel <= 0.15 px (eval) */
    run_sheet(&charlie, PCT_FIXTURES "patterns-dev/charlie-m36-multi1.json");
    check_accuracy(&charlie, "charlie", 0.25, 0.15);
}

TEST(charlie_multi_reading_order)
{
    static const char *const want[] = {"backPocketBag", "frontPocketBag", "frontPocketFacing", "flyExtension",
                                       "flyFacing", "backPocketFacing", "backPocketInterfacing", "backPocketWelt"};
    run_sheet(&charlie, PCT_FIXTURES "patterns-dev/charlie-m36-multi1.json");
    check_order(&charlie, want, 8);
}

TEST(charlie_multi_px_per_mm_from_test_box)
{   /* truth: inner box corners (1368.50, 3531.71) - (1959.05, 3826.98): 590.55 x 295.27 px, 5.905512 px/mm */
    double w_true = 1959.05 - 1368.50, h_true = 3826.98 - 3531.71, ppm, e;
    const pc_sheet_result *r = &charlie.r;
    run_sheet(&charlie, PCT_FIXTURES "patterns-dev/charlie-m36-multi1.json");
    CHECK(charlie.st == PC_OK, "%s", pc_status_str(charlie.st));
    if (charlie.st != PC_OK) return;
    ppm = fr(r->px_per_mm);
    e = (ppm / charlie.sh.px_per_mm - 1) * 100;
    NOTE("test box found %d: inner %.3f x %.3f px (true %.2f x %.2f), px/mm %.6f (true %.6f): %+.3f %%",
         r->test_box_found, fr(r->test_box_w_px), fr(r->test_box_h_px), w_true, h_true, ppm, charlie.sh.px_per_mm, e);
    NOTE("corners (%.2f, %.2f) (%.2f, %.2f) (%.2f, %.2f) (%.2f, %.2f)", fr(r->test_box[0].x), fr(r->test_box[0].y),
         fr(r->test_box[1].x), fr(r->test_box[1].y), fr(r->test_box[2].x), fr(r->test_box[2].y), fr(r->test_box[3].x), fr(r->test_box[3].y));
    CHECK(r->test_box_found && r->scale_source == PC_SCALE_TEST_BOX, "found %d source %d", r->test_box_found, r->scale_source);
    CHECK(e < 0.2 && e > -0.2, "px/mm off by %.3f %%", e);
    CHECK(fabs(fr(r->test_box_w_px) - w_true) < 0.002 * w_true && fabs(fr(r->test_box_h_px) - h_true) < 0.002 * h_true,
          "sides %.3f %.3f", fr(r->test_box_w_px), fr(r->test_box_h_px));
}

TEST(gen_multi_every_panel_found_nothing_else)
{ run_sheet(&gen, PCT_FIXTURES "gen-multi.json"); check_found(&gen, "gen-multi"); }

TEST(gen_multi_accuracy_per_panel)
{   /* single clicks at the true clicks: every panel <= 0.12 px (eval) */
    run_sheet(&gen, PCT_FIXTURES "gen-multi.json");
    check_accuracy(&gen, "gen-multi", 0.25, 0.12);
}

TEST(gen_multi_reading_order_and_no_scale_without_box)
{
    static const char *const want[] = {"front", "sleeve", "block", "pocket"};
    run_sheet(&gen, PCT_FIXTURES "gen-multi.json");
    check_order(&gen, want, 4);
    NOTE("test box found %d, scale source %d", gen.r.test_box_found, gen.r.scale_source);
    CHECK(!gen.r.test_box_found && gen.r.scale_source == PC_SCALE_NONE && gen.r.px_per_mm == 0, "no box on gen-multi");
}

/* gen-multi with a sheet border drawn 8 px inside the image, seeds only */
TEST(sheet_border_is_not_a_panel)
{
    unsigned char *px; int w, h, x, y, n = 0, i;
    pc_image img; pc_sheet_params p; pc_panel *pans = NULL; pc_sheet_result r; pc_status st;
    px = load_png(PCT_FIXTURES "gen-multi.json", &w, &h);
    CHECK(px != NULL, "png");
    if (!px) return;
    for (y = 8; y < h - 8; y++) for (x = 8; x < w - 8; x++)
        if (x < 11 || y < 11 || x >= w - 11 || y >= h - 11) px[(size_t)y * w + x] = 60;
    img.width = w; img.height = h; img.stride = w; img.channels = 1; img.data = px;
    memset(&p, 0, sizeof p);
    p.seeds_only = 1;
    st = pc_find_panels(&img, &p, NULL, &pans, &n, &r);
    NOTE("with a border: %s, %d seeds, closed %d", pc_status_str(st), n, r.closed);
    CHECK(st == PC_OK && n == 4, "%d", n);
    for (i = 0; st == PC_OK && i < n; i++) CHECK(r.boxes[i].seed_x1 - r.boxes[i].seed_x0 < w / 2, "panel %d is %d wide", i, r.boxes[i].seed_x1 - r.boxes[i].seed_x0);
    if (st == PC_OK) pc_sheet_free(pans, n, &r);
    stbi_image_free(px);
}

TEST(callers_scale_comes_first)
{
    unsigned char *px; int w, h, n = 0;
    pc_image img; pc_sheet_params p; pc_panel *pans = NULL; pc_sheet_result r; pc_status st;
    px = load_png(PCT_FIXTURES "gen-multi.json", &w, &h);
    if (!px) { CHECK(0, "png"); return; }
    img.width = w; img.height = h; img.stride = w; img.channels = 1; img.data = px;
    memset(&p, 0, sizeof p);
    p.seeds_only = 1; p.extract.px_per_mm = PC_RI(2);
    st = pc_find_panels(&img, &p, NULL, &pans, &n, &r);
    NOTE("%s: %d seeds, px/mm %.3f source %d", pc_status_str(st), n, fr(r.px_per_mm), r.scale_source);
    CHECK(st == PC_OK && n == 4 && r.scale_source == PC_SCALE_CALLER && r.px_per_mm == PC_RI(2), "%d", n);
    if (st == PC_OK) pc_sheet_free(pans, n, &r);
    stbi_image_free(px);
}

static int cancel_at_sheet(void *user, int stage, int done, int total)
{ int *calls = (int *)user; (void)done; (void)total; if (stage == PC_STAGE_SHEET) (*calls)++; return stage == PC_STAGE_SHEET && *calls >= 3; }

TEST(progress_cancels_and_frees)
{
    unsigned char *px; int w, h, n = 7, calls = 0;
    pc_image img; pc_sheet_params p; pc_panel *pans = NULL; pc_sheet_result r; pc_status st;
    px = load_png(PCT_FIXTURES "gen-multi.json", &w, &h);
    if (!px) { CHECK(0, "png"); return; }
    img.width = w; img.height = h; img.stride = w; img.channels = 1; img.data = px;
    memset(&p, 0, sizeof p);
    p.seeds_only = 1;
    p.extract.progress = cancel_at_sheet; p.extract.progress_user = &calls;
    st = pc_find_panels(&img, &p, NULL, &pans, &n, &r);
    NOTE("%s after %d sheet progress calls", pc_status_str(st), calls);
    CHECK(st == PC_ERR_CANCELLED && pans == NULL && n == 0 && r.boxes == NULL, "%s", pc_status_str(st));
    stbi_image_free(px);
}

TEST(caps_and_bad_arguments)
{
    unsigned char *px, flat[64 * 64]; int w, h, n = 0;
    pc_image img; pc_sheet_params p; pc_panel *pans = NULL; pc_sheet_result r; pc_status st;
    px = load_png(PCT_FIXTURES "gen-multi.json", &w, &h);
    if (!px) { CHECK(0, "png"); return; }
    img.width = w; img.height = h; img.stride = w; img.channels = 1; img.data = px;
    memset(&p, 0, sizeof p);
    p.seeds_only = 1; p.max_panels = 2;
    st = pc_find_panels(&img, &p, NULL, &pans, &n, &r);
    CHECK(st == PC_ERR_LIMIT && !pans && !n, "max_panels 2: %s", pc_status_str(st));
    p.max_panels = 0; p.max_runs = 1000;
    st = pc_find_panels(&img, &p, NULL, &pans, &n, &r);
    CHECK(st == PC_ERR_LIMIT && !pans && !n, "max_runs 1000: %s", pc_status_str(st));
    p.max_runs = 0; p.min_side_mm = -1;
    CHECK(pc_find_panels(&img, &p, NULL, &pans, &n, &r) == PC_ERR_RANGE, "negative size");
    CHECK(pc_find_panels(&img, NULL, NULL, NULL, &n, &r) == PC_ERR_ARG, "NULL panels");
    CHECK(pc_find_panels(&img, NULL, NULL, &pans, &n, NULL) == PC_ERR_ARG, "NULL info");
    memset(flat, 200, sizeof flat);
    img.width = 64; img.height = 64; img.stride = 64; img.data = flat;
    st = pc_find_panels(&img, NULL, NULL, &pans, &n, &r);
    CHECK(st == PC_ERR_FLAT && !pans && !n, "flat: %s", pc_status_str(st));
    stbi_image_free(px);
}

/* Cut pieces photographed on a table (fill sheets: every piece of the
   sheet is in the truth though all_panels is not set): each found, nothing
   else reported, each piece paired with its truth. */
static void check_fill_sheet(Run *R, const char *json, const char *name)
{
    int i, missed = 0;
    run_sheet(R, json);
    CHECK(R->st == PC_OK, "%s: %s", name, pc_status_str(R->st));
    if (R->st != PC_OK) return;
    for (i = 0; i < R->sh.n_panels; i++) if (R->pair[i] < 0) { missed++; NOTE("missed %s", R->sh.panels[i].name); }
    NOTE("%s: %d pieces reported, %d true, %d missed, %d extra (seeds %d, failed %d)", name, R->n, R->sh.n_panels,
         missed, R->extra, R->r.seeds, R->r.failed);
    CHECK(missed == 0, "%d missed", missed);
    CHECK(R->extra == 0, "%d extra", R->extra);
}

TEST(fill_sheets_every_piece_found_nothing_else)
{
    check_fill_sheet(&bfill, PCT_FIXTURES "patterns-dev/breanna-f40-fill1.json", "breanna-f40-fill1");
    check_fill_sheet(&wfill, PCT_FIXTURES "patterns-dev/wahid-m36-fill1.json", "wahid-m36-fill1");
    check_fill_sheet(&gwood, PCT_FIXTURES "gen-fill-wood.json", "gen-fill-wood");
    check_fill_sheet(&gmat, PCT_FIXTURES "gen-fill-mat.json", "gen-fill-mat");
}

/* Whole-sheet mode on every generated line sheet: each panel found, nothing
   else, each within every target of the extraction issue (gen-line-rotated's
   skirt came back as the rough window, 79 px off, before the opening's
   window-border frame was removed; gen-line-near-border is that case). */
TEST(generated_line_sheets_every_panel_found_within_the_targets)
{
    static const char *s[] = {"gen-line-block", "gen-line-bodice", "gen-line-jpeg", "gen-line-notches",
                              "gen-line-rotated", "gen-line-seam-near", "gen-line-thick", "gen-line-thin",
                              "gen-line-narrow-dart", "gen-line-short-dart", "gen-line-near-border",
                              "gen-line-tick-spike", "gen-line-sharp-tip"};
    int k, i, scored = 0, within = 0, total = 0;
    for (k = 0; k < (int)(sizeof s / sizeof *s); k++) {
        Run R;
        char path[256];
        memset(&R, 0, sizeof R);
        snprintf(path, sizeof path, PCT_FIXTURES "%s.json", s[k]);
        run_sheet(&R, path);
        check_found(&R, s[k]);
        total += R.sh.n_panels;
        for (i = 0; !SEEDS_ONLY && R.st == PC_OK && i < R.sh.n_panels; i++) {
            pct_score sc;
            int ok;
            if (R.pair[i] < 0) continue;
            if (pct_score_panel(&R.sh.panels[i], R.pp[R.pair[i]].outline, R.pp[R.pair[i]].n_outline, NULL, 0, &sc)) continue;
            scored++;
            ok = sc.mean_sym <= 0.25 && sc.p95_sym <= 0.75 && sc.hausdorff <= 3.0;
            within += ok;
            NOTE("%-22s %-8s mean %.3f px  p95 %.3f  hausdorff %.2f", s[k], R.sh.panels[i].name, sc.mean_sym,
                 sc.p95_sym, sc.hausdorff);
            CHECK(ok, "%s %s: mean %.3f p95 %.3f hausdorff %.2f", s[k], R.sh.panels[i].name, sc.mean_sym,
                  sc.p95_sym, sc.hausdorff);
        }
        run_free(&R);
    }
    if (SEEDS_ONLY) { NOTE("fixed build: extraction accuracy is asserted in the float build"); return; }
    NOTE("%d panels, %d scored, %d within every target", total, scored, within);
    CHECK(scored == total, "%d of %d scored", scored, total);
}

/* Whole-sheet mode on the fill sheets: each piece scored against its truth
   (the same pipeline as a click, seeded by the sheet): pieces within every
   target of the extraction issue (mean <= 0.25, p95 <= 0.75, Hausdorff <= 3
   px) counted, as many as with clicks (13 of the 14 measured). */
TEST(fill_sheets_pieces_within_the_targets_in_sheet_mode)
{
    Run *runs[4];
    const char *names[4] = {"breanna-f40-fill1", "wahid-m36-fill1", "gen-fill-wood", "gen-fill-mat"};
    int k, i, scored = 0, within = 0;
    runs[0] = &bfill; runs[1] = &wfill; runs[2] = &gwood; runs[3] = &gmat;
    if (SEEDS_ONLY) { NOTE("fixed build: extraction accuracy is asserted in the float build"); return; }
    for (k = 0; k < 4; k++) {
        Run *R = runs[k];
        CHECK(R->st == PC_OK, "%s: %s", names[k], pc_status_str(R->st));
        if (R->st != PC_OK) continue;
        for (i = 0; i < R->sh.n_panels; i++) {
            pct_score sc;
            if (R->pair[i] < 0) continue;
            if (pct_score_panel(&R->sh.panels[i], R->pp[R->pair[i]].outline, R->pp[R->pair[i]].n_outline, NULL, 0, &sc)) continue;
            scored++;
            within += sc.mean_sym <= 0.25 && sc.p95_sym <= 0.75 && sc.hausdorff <= 3.0;
            NOTE("%-18s %-18s mean %.3f px  p95 %.3f  hausdorff %.2f", names[k], R->sh.panels[i].name,
                 sc.mean_sym, sc.p95_sym, sc.hausdorff);
        }
    }
    NOTE("%d pieces scored, %d within every target", scored, within);
    CHECK(scored == 14, "%d scored", scored);
    CHECK(within >= 13, "%d within every target", within);
}

/* Each panel of a whole sheet is the panel pc_extract_panel gives at the
   click the sheet used, with the sheet's scale and edge kind: the same
   boundary and curves, bit for bit. (The sheet lends its grey and its
   sigma-1 smoothing to every extraction; charlie-m36-multi1's windows meet
   the sheet's edges in every combination, gen-fill-mat is a fill sheet,
   gen-line-bodice's window is the whole sheet.) */
TEST(every_panel_of_a_sheet_is_the_click_extraction_at_its_click)
{
    Run *runs[3];
    static Run bodice;
    const char *names[3] = {"charlie-m36-multi1", "gen-fill-mat", "gen-line-bodice"};
    int k, i, total = 0, same = 0, want = 0;
    if (SEEDS_ONLY) { NOTE("fixed build: extraction is asserted in the float build"); return; }
    /* each sheet loaded here too (run_sheet runs a sheet once), so the
       test does not depend on the tests before it */
    run_sheet(&charlie, PCT_FIXTURES "patterns-dev/charlie-m36-multi1.json");
    run_sheet(&gmat, PCT_FIXTURES "gen-fill-mat.json");
    run_sheet(&bodice, PCT_FIXTURES "gen-line-bodice.json");
    runs[0] = &charlie; runs[1] = &gmat; runs[2] = &bodice;
    for (k = 0; k < 3; k++) {
        Run *R = runs[k];
        pc_image img;
        CHECK(R->st == PC_OK, "%s: %s", names[k], pc_status_str(R->st));
        if (R->st != PC_OK) continue;
        want += R->sh.n_panels;
        img.width = R->w; img.height = R->h; img.stride = R->w; img.channels = 1; img.data = R->px;
        for (i = 0; i < R->n; i++) {
            const pc_panel *a = &R->pans[i];
            pc_extract_params ep;
            pc_panel b;
            pc_status st;
            int eq;
            memset(&ep, 0, sizeof ep);
            ep.px_per_mm = R->r.px_per_mm;
            ep.edge = R->r.edge;
            st = pc_extract_panel(&img, a->click, &ep, NULL, &b);
            CHECK(st == PC_OK, "%s panel %d: %s", names[k], i, pc_status_str(st));
            if (st != PC_OK) continue;
            total++;
            eq = a->n_boundary == b.n_boundary && a->n_segments == b.n_segments && a->n_darts == b.n_darts &&
                 !memcmp(a->boundary, b.boundary, (size_t)a->n_boundary * sizeof *a->boundary) &&
                 !memcmp(a->segments, b.segments, (size_t)a->n_segments * sizeof *a->segments);
            same += eq;
            CHECK(eq, "%s panel %d: %d points, %d curves, %d darts; clicked: %d, %d, %d", names[k], i,
                  a->n_boundary, a->n_segments, a->n_darts, b.n_boundary, b.n_segments, b.n_darts);
            pc_panel_free(&b);
        }
    }
    NOTE("%d panels, %d the same as the click extraction", total, same);
    CHECK(total == want, "%d panels, %d true", total, want);
    run_free(&bodice);
}

int main(void)
{
    RUN(charlie_multi_every_panel_found_nothing_else);
    RUN(charlie_multi_accuracy_per_panel);
    RUN(charlie_multi_reading_order);
    RUN(charlie_multi_px_per_mm_from_test_box);
    RUN(gen_multi_every_panel_found_nothing_else);
    RUN(gen_multi_accuracy_per_panel);
    RUN(gen_multi_reading_order_and_no_scale_without_box);
    RUN(sheet_border_is_not_a_panel);
    RUN(callers_scale_comes_first);
    RUN(progress_cancels_and_frees);
    RUN(caps_and_bad_arguments);
    RUN(fill_sheets_every_piece_found_nothing_else);
    RUN(fill_sheets_pieces_within_the_targets_in_sheet_mode);
    RUN(generated_line_sheets_every_panel_found_within_the_targets);
    RUN(every_panel_of_a_sheet_is_the_click_extraction_at_its_click);
    run_free(&charlie);
    run_free(&gen);
    run_free(&bfill);
    run_free(&wfill);
    run_free(&gwood);
    run_free(&gmat);
    return TEST_SUMMARY();
}
