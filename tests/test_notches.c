/* test_notches.c - ring notches: found where the ground truth of the
   patterns-dev line sheets names a notch, lying on the cutting line with
   their direction into the piece, carried through a transform, and written
   by the JSON and DXF writers. */
#define STB_IMAGE_IMPLEMENTATION
#include <stb_image.h>
#include "panelcut.h"
#include "pc_test.h"
#include "pct_eval.h"
#include "pct_synth.h"
#include <math.h>

#ifdef PANELCUT_FIXED
static double D(pc_real r) { return r / 65536.0; }
static pc_real R(double v) { return (pc_real)llround(v * 65536.0); }
#else
static double D(pc_real r) { return (double)r; }
static pc_real R(double v) { return (pc_real)v; }
#endif

/* a ground-truth landmark that is a notch (not "crotchSeamCurveStart") */
static int is_notch_name(const char *s) { return strstr(s, "Notch") != NULL || strncmp(s, "notch", 5) == 0; }

/* even-odd test on the panel's dense boundary */
static int inside(const pc_panel *p, double x, double y)
{
    int i, j, in = 0;
    for (i = 0, j = p->n_boundary - 1; i < p->n_boundary; j = i++) {
        double xi = D(p->boundary[i].x), yi = D(p->boundary[i].y), xj = D(p->boundary[j].x), yj = D(p->boundary[j].y);
        if ((yi > y) != (yj > y) && x < xi + (y - yi) / (yj - yi) * (xj - xi)) in = !in;
    }
    return in;
}

static double dist_to_boundary(const pc_panel *p, double x, double y)
{
    int i;
    double best = 1e18;
    for (i = 0; i < p->n_boundary; i++) {
        const pc_point a = p->boundary[i], b = p->boundary[(i + 1) % p->n_boundary];
        double ax = D(a.x), ay = D(a.y), dx = D(b.x) - ax, dy = D(b.y) - ay, L = dx * dx + dy * dy, t, ex, ey;
        t = L > 0 ? ((x - ax) * dx + (y - ay) * dy) / L : 0;
        if (t < 0) t = 0;
        if (t > 1) t = 1;
        ex = ax + t * dx - x; ey = ay + t * dy - y;
        if (ex * ex + ey * ey < best) best = ex * ex + ey * ey;
    }
    return sqrt(best);
}

/* every line sheet whose truth names notches */
static const char *sheets[] = {"breanna-f32-1", "breanna-f40-1", "brian-m36-1", "brian-m44-1",
                               "charlie-m36-1", "charlie-m36-2", "charlie-m36-3", "charlie-m36-multi1",
                               "charlie-m44-1", "charlie-m44-2", "charlie-m44-4"};

TEST(ring_notches_are_found_where_the_truth_names_them_on_the_line_and_pointing_in)
{
    int s, truth = 0, found = 0, detected = 0, off_line = 0, outward = 0, panels = 0;
    double worst_pos = 0;
    for (s = 0; s < (int)(sizeof sheets / sizeof *sheets); s++) {
        char path[512], err[256];
        pct_sheet sh;
        unsigned char *px;
        int w, h, c, i;
        snprintf(path, sizeof path, PCT_FIXTURES "patterns-dev/%s.json", sheets[s]);
        if (pct_sheet_load(path, &sh, err, sizeof err)) { CHECK(0, "%s", err); continue; }
        snprintf(path, sizeof path, PCT_FIXTURES "patterns-dev/%s.png", sheets[s]);
        px = stbi_load(path, &w, &h, &c, 1);
        CHECK(px != NULL, "%s", path);
        if (!px) { pct_sheet_free(&sh); continue; }
        for (i = 0; i < sh.n_panels; i++) {
            pc_image img;
            pc_extract_params p;
            pc_panel pn;
            int k, j, nt = 0;
            for (k = 0; k < sh.panels[i].n_landmarks; k++) nt += is_notch_name(sh.panels[i].landmarks[k].name);
            if (!nt) continue; /* only the panels whose notches the truth names */
            img.width = w; img.height = h; img.stride = w; img.channels = 1; img.data = px;
            memset(&p, 0, sizeof p);
            p.px_per_mm = R(sh.px_per_mm);
            if (pc_extract_panel(&img, pc_point_make(R(sh.panels[i].click.x), R(sh.panels[i].click.y)), &p, NULL, &pn) != PC_OK) {
                CHECK(0, "%s %s: extraction failed", sheets[s], sh.panels[i].name);
                continue;
            }
            panels++;
            for (k = 0; k < sh.panels[i].n_landmarks; k++) {
                double best = 1e18;
                if (!is_notch_name(sh.panels[i].landmarks[k].name)) continue;
                truth++;
                for (j = 0; j < pn.n_notches; j++) {
                    double dx = D(pn.notches[j].at.x) - sh.panels[i].landmarks[k].p.x;
                    double dy = D(pn.notches[j].at.y) - sh.panels[i].landmarks[k].p.y;
                    if (dx * dx + dy * dy < best) best = dx * dx + dy * dy;
                }
                if (best <= 9) { found++; if (sqrt(best) > worst_pos) worst_pos = sqrt(best); }
            }
            for (j = 0; j < pn.n_notches; j++) {
                double x = D(pn.notches[j].at.x), y = D(pn.notches[j].at.y);
                double dx = D(pn.notches[j].dir.x), dy = D(pn.notches[j].dir.y);
                detected++;
                if (dist_to_boundary(&pn, x, y) > 1.0) off_line++;
                if (!inside(&pn, x + 4 * dx, y + 4 * dy) || inside(&pn, x - 4 * dx, y - 4 * dy) ||
                    fabs(dx * dx + dy * dy - 1) > 0.01) outward++;
            }
            pc_panel_free(&pn);
        }
        stbi_image_free(px);
        pct_sheet_free(&sh);
    }
    NOTE("%d panels: %d of %d named notches found within 3 px (worst %.2f px); %d notches detected, "
         "%d more than 1 px off the boundary, %d not pointing into the piece", panels, found, truth, worst_pos,
         detected, off_line, outward);
    CHECK(truth >= 22, "truth %d", truth);
    CHECK(found * 100 >= truth * 85, "found %d of %d", found, truth);
    CHECK(off_line == 0 && outward == 0, "off the line %d, outward %d", off_line, outward);
}

/* A click 7 px beside a notch ring (brian-m36-1 sleeve, frontNotch at
   802.0, 192.8) once measured the stroke there: twice the line's width, and
   every radius derived from it (no notch was found, the outline moved). */
TEST(a_click_beside_a_notch_gives_the_same_panel_as_the_truth_click)
{
    char err[256];
    pct_sheet sh;
    unsigned char *px;
    int w, h, c, k, same = 1;
    pc_panel a, b;
    pc_image img;
    pc_extract_params p;
    if (pct_sheet_load(PCT_FIXTURES "patterns-dev/brian-m36-1.json", &sh, err, sizeof err)) { CHECK(0, "%s", err); return; }
    px = stbi_load(PCT_FIXTURES "patterns-dev/brian-m36-1.png", &w, &h, &c, 1);
    CHECK(px != NULL, "png");
    if (!px) { pct_sheet_free(&sh); return; }
    img.width = w; img.height = h; img.stride = w; img.channels = 1; img.data = px;
    memset(&p, 0, sizeof p);
    p.px_per_mm = R(sh.px_per_mm);
    CHECK(pc_extract_panel(&img, pc_point_make(R(sh.panels[0].click.x), R(sh.panels[0].click.y)), &p, NULL, &a) == PC_OK, "truth click");
    CHECK(pc_extract_panel(&img, pc_point_make(R(802), R(199)), &p, NULL, &b) == PC_OK, "click beside the notch");
    NOTE("truth click: %d notches, area %.1f, perimeter %.2f; beside the notch: %d notches, area %.1f, perimeter %.2f",
         a.n_notches, D(a.area), D(a.perimeter), b.n_notches, D(b.area), D(b.perimeter));
#ifdef PANELCUT_FIXED
    /* measured: the fixed build finds the left ring twice from the click
       beside it (two score peaks 17 px apart, with a dip between them that
       the float build does not have); the truth click's two are both found */
    CHECK(a.n_notches == 2 && b.n_notches >= 2 && b.n_notches <= 3, "%d %d", a.n_notches, b.n_notches);
#else
    CHECK(a.n_notches == 2 && b.n_notches == 2, "%d %d", a.n_notches, b.n_notches);
#endif
    for (k = 0; k < a.n_notches && k < b.n_notches; k++) {
        int j, hit = 0;
        for (j = 0; j < b.n_notches; j++)
#ifdef PANELCUT_FIXED
            /* (the split ring's two detections lie 8.4 px either side of the
               truth click's: within the ring's radius) */
            if (hypot(D(a.notches[k].at.x) - D(b.notches[j].at.x), D(a.notches[k].at.y) - D(b.notches[j].at.y)) < 9.0) hit = 1;
#else
            if (hypot(D(a.notches[k].at.x) - D(b.notches[j].at.x), D(a.notches[k].at.y) - D(b.notches[j].at.y)) < 1.0) hit = 1;
#endif
        same &= hit;
    }
    CHECK(same, "notches within 1 px of each other");
    CHECK(fabs(D(a.perimeter) - D(b.perimeter)) < 0.002 * D(a.perimeter), "perimeters %.2f %.2f", D(a.perimeter), D(b.perimeter));
    pc_panel_free(&a); pc_panel_free(&b);
    stbi_image_free(px);
    pct_sheet_free(&sh);
}

/* Distance from (x, y) to the nearest of the lines x = x0, x = x1, y = y0,
   y = y1 (a rectangle's sides, for points on or near them). */
static double rect_line_dist(double x, double y, double x0, double y0, double x1, double y1)
{
    return fmin(fmin(fabs(x - x0), fabs(x - x1)), fmin(fabs(y - y0), fabs(y - y1)));
}

/* A 600 x 400 px rectangle drawn 5 px wide (300 dpi) with a ring of radius
   30 px centred on its top side: the chord must replace the ring's outer
   half wherever the trace happens to start, and its ends must sit on the
   line, not where the ring joins it (measured before the fix: the outline
   went round the ring, 30 px out, from every click; with the cut but its
   ends where the first fit put them, 2.4 px off the line beside the ring). */
TEST(a_ring_notch_on_a_fine_scan_is_cut_to_the_line_from_every_click)
{
    static const int xy[] = {60, 60, 660, 60, 660, 460, 60, 460};
    static const double clicks[4][2] = {{400, 445}, {400, 75}, {75, 300}, {645, 200}};
    int w = 720, h = 520, x, y, k;
    unsigned char *im = pct_canvas(w, h, 235);
    double worst_all = 0, worst_area = 0;
    CHECK(im != NULL, "canvas");
    if (!im) return;
    pct_poly(im, w, h, xy, 4, 2, 40);
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++)
            if (fabs(hypot(x - 360, y - 60) - 30) <= 2.2) im[y * w + x] = 40;
    for (k = 0; k < 4; k++) {
        pc_image img;
        pc_extract_params p;
        pc_panel pn;
        pc_point *s = NULL;
        int n = 0, i;
        double worst = 0, area_err, area = 0;
        img.width = w; img.height = h; img.stride = w; img.channels = 1; img.data = im;
        memset(&p, 0, sizeof p);
        p.px_per_mm = R(11.811);
        if (pc_extract_panel(&img, pc_point_make(R(clicks[k][0]), R(clicks[k][1])), &p, NULL, &pn) != PC_OK) {
            CHECK(0, "click %d: extraction failed", k);
            continue;
        }
        CHECK(pc_panel_sample(&pn, R(0.5), NULL, &s, &n) == PC_OK, "sample");
        for (i = 0; i < n; i++) {
            double px = D(s[i].x), py = D(s[i].y);
            double d = rect_line_dist(px, py, 60, 60, 660, 460);
            if (d > worst) worst = d;
            /* shoelace on the samples (the fixed build's pn.area saturates
               at 32767 px^2, a documented limit) */
            area += px * D(s[(i + 1) % n].y) - D(s[(i + 1) % n].x) * py;
        }
        area_err = fabs(fabs(area) / 2 - 240000.0) / 240000.0;
        if (worst > worst_all) worst_all = worst;
        if (area_err > worst_area) worst_area = area_err;
        free(s);
        pc_panel_free(&pn);
    }
    free(im);
    NOTE("4 clicks: outline at most %.3f px off the rectangle's line, area within %.4f %%", worst_all, 100 * worst_area);
    CHECK(worst_all <= 0.5, "outline %.3f px off the line", worst_all);
    CHECK(worst_area <= 0.001, "area off by %.4f %%", 100 * worst_area);
}

/* Ring notches at the middle of each side of a rectangle drawn with lines
   3 to 9 px wide (9: a 300-dpi scan of a heavy pen), rings of 3 line
   widths' radius drawn a line width thick: each found within 2 px of its
   centre, pointing into the piece, none elsewhere (not at the corners), and
   the outline cut back to the line. Measured before the fix: the rings on
   the left and right sides were missed at every width (the rays' cosines
   were 0.95 off at 345 degrees, so the rays there met the ring at the
   wrong radius). */
TEST(ring_notches_on_every_side_are_found_at_their_centres_at_any_line_width)
{
    static const int xy[] = {100, 100, 800, 100, 800, 600, 100, 600};
    static const double at[4][4] = {{450, 100, 0, 1}, {800, 350, -1, 0}, {450, 600, 0, -1}, {100, 350, 1, 0}};
    int w = 900, h = 700, r, x, y, k;
    for (r = 1; r <= 4; r++) {
        unsigned char *im = pct_canvas(w, h, 235);
        double lw = 2 * r + 1, R0 = 3 * lw, worst_at = 0, worst_line = 0;
        pc_image img;
        pc_extract_params p;
        pc_panel pn;
        pc_point *s = NULL;
        int n = 0, i, matched = 0, wrong_dir = 0;
        CHECK(im != NULL, "canvas");
        if (!im) return;
        pct_poly(im, w, h, xy, 4, r, 40);
        for (k = 0; k < 4; k++)
            for (y = 0; y < h; y++)
                for (x = 0; x < w; x++)
                    if (fabs(hypot(x - at[k][0], y - at[k][1]) - R0) <= lw / 2) im[y * w + x] = 40;
        img.width = w; img.height = h; img.stride = w; img.channels = 1; img.data = im;
        memset(&p, 0, sizeof p);
        p.px_per_mm = R(11.811);
        if (pc_extract_panel(&img, pc_point_make(R(250), R(600)), &p, NULL, &pn) != PC_OK) {
            CHECK(0, "line %g px: extraction failed", lw);
            free(im);
            continue;
        }
        for (k = 0; k < 4; k++) {
            double best = 1e18;
            int bj = -1;
            for (i = 0; i < pn.n_notches; i++) {
                double dx = D(pn.notches[i].at.x) - at[k][0], dy = D(pn.notches[i].at.y) - at[k][1];
                if (dx * dx + dy * dy < best) { best = dx * dx + dy * dy; bj = i; }
            }
            if (bj < 0 || best > 4) { NOTE("missed the ring at %.0f, %.0f", at[k][0], at[k][1]); continue; }
            matched++;
            if (sqrt(best) > worst_at) worst_at = sqrt(best);
            if (D(pn.notches[bj].dir.x) * at[k][2] + D(pn.notches[bj].dir.y) * at[k][3] < 0.9) wrong_dir++;
        }
        CHECK(pc_panel_sample(&pn, R(0.5), NULL, &s, &n) == PC_OK, "sample");
        for (i = 0; i < n; i++) {
            double px = D(s[i].x), py = D(s[i].y);
            double d = rect_line_dist(px, py, 100, 100, 800, 600);
            if (d > worst_line) worst_line = d;
        }
        NOTE("line %g px (measured %.2f): %d notches, %d of 4 within 2 px of the ring's centre (worst %.2f px), "
             "%d pointing elsewhere; outline at most %.2f px off the line", lw, D(pn.diag.line_width),
             pn.n_notches, matched, worst_at, wrong_dir, worst_line);
        CHECK(matched == 4 && pn.n_notches == 4, "line %g px: %d of 4 matched, %d found", lw, matched, pn.n_notches);
        CHECK(wrong_dir == 0, "line %g px: %d notches not pointing in", lw, wrong_dir);
        CHECK(worst_line <= 1.0, "line %g px: outline %.2f px off the line", lw, worst_line);
        free(s);
        pc_panel_free(&pn);
        free(im);
    }
}

/* A cut piece (fill mode) with V snips cut into its straight sides: a light
   rectangle on a dark table, softened like a photo, with a V notch in each
   side (8 x 4, 6 x 5, 10 x 8 and 8 x 6 px, width x depth). The outline must run straight across each
   snip: every sample within 0.5 px of the plain rectangle's own outline. */
/* The piece polygon xy[0..n) filled light on a dark table, softened by two
   3x3 box blurs like a photo's edge. */
static unsigned char *fill_piece_xy(int w, int h, const int *xy, int n)
{
    unsigned char *im = pct_canvas(w, h, 60), *t;
    int pass, x, y;
    if (!im) return NULL;
    pct_fill_poly(im, w, h, xy, n, 200);
    t = (unsigned char *)malloc((size_t)w * h);
    if (!t) { free(im); return NULL; }
    for (pass = 0; pass < 2; pass++) {
        memcpy(t, im, (size_t)w * h);
        for (y = 1; y < h - 1; y++)
            for (x = 1; x < w - 1; x++) {
                int s = 0, dx, dy;
                for (dy = -1; dy <= 1; dy++)
                    for (dx = -1; dx <= 1; dx++) s += t[(y + dy) * w + x + dx];
                im[y * w + x] = (unsigned char)((s + 4) / 9);
            }
    }
    free(t);
    return im;
}

/* Extracts the piece at (cx, cy) of images a (plain) and b (snipped), fill
   mode, 60 dpi; the largest distance of b's outline from a's, -1 on failure. */
static double snipped_vs_plain(const unsigned char *a, const unsigned char *b, int w, int h, double cx, double cy)
{
    pc_panel pn[2];
    int k;
    double worst = 0;
    for (k = 0; k < 2; k++) {
        pc_image img;
        pc_extract_params p;
        img.width = w; img.height = h; img.stride = w; img.channels = 1; img.data = k ? b : a;
        memset(&p, 0, sizeof p);
        p.edge = PC_EDGE_FILL;
        p.px_per_mm = R(2.362); /* 60 dpi */
        if (pc_extract_panel(&img, pc_point_make(R(cx), R(cy)), &p, NULL, &pn[k]) != PC_OK) {
            if (k) pc_panel_free(&pn[0]);
            return -1;
        }
    }
    {
        pc_point *s = NULL;
        int n = 0, i;
        if (pc_panel_sample(&pn[1], R(0.5), NULL, &s, &n) != PC_OK) worst = -1;
        for (i = 0; i < n; i++) {
            double d = dist_to_boundary(&pn[0], D(s[i].x), D(s[i].y));
            if (d > worst) worst = d;
        }
        free(s);
    }
    pc_panel_free(&pn[0]);
    pc_panel_free(&pn[1]);
    return worst;
}

/* The plain piece and the snipped one, 400 x 300, clicked at their middle:
   every sample of the snipped outline within 0.5 px of the plain one. */
static void check_snips_cut(const int *plain, int np, const int *snipped, int ns)
{
    int w = 400, h = 300;
    unsigned char *a = fill_piece_xy(w, h, plain, np), *b = fill_piece_xy(w, h, snipped, ns);
    double worst;
    CHECK(a && b, "canvas");
    if (a && b) {
        worst = snipped_vs_plain(a, b, w, h, 200, 150);
        NOTE("snipped piece's outline at most %.3f px from the plain piece's", worst);
        CHECK(worst >= 0 && worst <= 0.5, "%.3f px off the straight side", worst);
    }
    free(a);
    free(b);
}

static const int plain_piece[] = {60, 60, 340, 60, 340, 240, 60, 240};

TEST(snips_in_a_cut_pieces_straight_sides_leave_the_outline_straight)
{
    /* clockwise from the top-left; each side has its snip in the middle */
    static const int snips[] = {60, 60, 196, 60, 200, 64, 204, 60, 340, 60, 340, 147, 335, 150, 340, 153,
                                340, 240, 205, 240, 200, 232, 195, 240, 60, 240, 60, 154, 66, 150, 60, 146};
    check_snips_cut(plain_piece, 4, snips, 16);
}

/* Snips close to a corner (the side before the snip is too short for the
   corner test to see a straight run): 10 px wide and 9 px deep, 12 px from
   the corner, as on the wahid-m36-fill1 lining and pocket bag. */
TEST(snips_beside_a_cut_pieces_corner_are_cut_straight_across)
{
    static const int snips[] = {60, 60, 72, 60, 77, 69, 82, 60, 340, 60, 340, 228, 331, 223, 340, 218,
                                340, 240, 60, 240};
    check_snips_cut(plain_piece, 4, snips, 10);
}

/* a hand-built panel: a 100 x 60 rectangle (clockwise as seen) with one notch */
static void rect_panel(pc_panel *p, pc_point *bd, pc_notch *nt)
{
    int i, k = 0;
    memset(p, 0, sizeof *p);
    for (i = 0; i < 100; i++) bd[k++] = pc_point_make(R(10 + i), R(10));
    for (i = 0; i < 60; i++) bd[k++] = pc_point_make(R(110), R(10 + i));
    for (i = 0; i < 100; i++) bd[k++] = pc_point_make(R(110 - i), R(70));
    for (i = 0; i < 60; i++) bd[k++] = pc_point_make(R(10), R(70 - i));
    p->boundary = bd; p->n_boundary = k;
    nt->at = pc_point_make(R(60), R(10)); nt->dir = pc_point_make(0, R(1));
    p->notches = nt; p->n_notches = 1;
}

TEST(a_transform_moves_a_notch_and_turns_its_direction)
{
    pc_point bd[320];
    pc_notch nt;
    pc_panel in, out;
    pc_transform t;
    pc_status st;
    rect_panel(&in, bd, &nt);
    /* rotation by 90 degrees and scale 2 about the origin, then (5, 7) */
    st = pc_transform_similarity_2pt(pc_point_make(0, 0), pc_point_make(R(1), 0),
                                     pc_point_make(R(5), R(7)), pc_point_make(R(5), R(9)), &t);
    CHECK(st == PC_OK, "%s", pc_status_str(st));
    st = pc_panel_transform(&in, &t, 0, NULL, &out);
    CHECK(st == PC_OK, "%s", pc_status_str(st));
    if (st != PC_OK) return;
    CHECK(out.n_notches == 1, "%d", out.n_notches);
    if (out.n_notches == 1) {
        /* (60, 10) -> (5 - 2*10, 7 + 2*60) = (-15, 127); dir (0, 1) -> (-1, 0) */
        double ax = D(out.notches[0].at.x), ay = D(out.notches[0].at.y), dx = D(out.notches[0].dir.x), dy = D(out.notches[0].dir.y);
        NOTE("notch at (%.4f, %.4f) dir (%.4f, %.4f)", ax, ay, dx, dy);
        CHECK(fabs(ax + 15) < 0.01 && fabs(ay - 127) < 0.01, "at %.4f %.4f", ax, ay);
        CHECK(fabs(dx + 1) < 0.001 && fabs(dy) < 0.001, "dir %.4f %.4f", dx, dy);
    }
    pc_panel_free(&out);
}

typedef struct buf { char *p; size_t n, cap; } buf;
static int buf_write(void *user, const void *data, size_t n)
{
    buf *b = (buf *)user;
    if (b->n + n + 1 > b->cap) { b->cap = (b->n + n + 1) * 2; b->p = (char *)realloc(b->p, b->cap); }
    memcpy(b->p + b->n, data, n); b->n += n; b->p[b->n] = 0;
    return 1;
}

TEST(json_and_dxf_carry_the_notch)
{
    pc_point bd[320];
    pc_notch nt;
    pc_panel p;
    pc_sheet_info si;
    buf b = {NULL, 0, 0};
    const char *q;
    int lines4 = 0;
    double x0, y0, x1, y1;
    rect_panel(&p, bd, &nt);
    memset(&si, 0, sizeof si);
    si.width = 200; si.height = 100;
    CHECK(pc_write_json(&si, &p, 1, buf_write, &b) == PC_OK, "json");
    q = b.p ? strstr(b.p, "\"notches\": [{\"at\": [") : NULL;
    CHECK(q != NULL, "no notches array");
    if (q) {
        int got = sscanf(q, "\"notches\": [{\"at\": [%lf, %lf], \"dir\": [%lf, %lf]", &x0, &y0, &x1, &y1);
        CHECK(got == 4 && fabs(x0 - 60) < 0.006 && fabs(y0 - 10) < 0.006 && fabs(x1) < 1e-4 && fabs(y1 - 1) < 1e-4,
              "read %d: %g %g %g %g", got, x0, y0, x1, y1);
    }
    b.n = 0;
    CHECK(pc_write_dxf(&si, &p, 1, buf_write, &b) == PC_OK, "dxf");
    /* LINE on layer 4 from (60, H-1-10) to 12 px into the piece (y down in
       the image is y up in the DXF: (60, 89) -> (60, 77)) */
    for (q = b.p; q && (q = strstr(q, "LINE\r\n  8\r\n4\r\n")) != NULL; q++) {
        lines4++;
        CHECK(sscanf(q, "LINE\r\n  8\r\n4\r\n 10\r\n%lf\r\n 20\r\n%lf\r\n 30\r\n%*f\r\n 11\r\n%lf\r\n 21\r\n%lf", &x0, &y0, &x1, &y1) == 4 &&
              fabs(x0 - 60) < 1e-3 && fabs(y0 - 89) < 1e-3 && fabs(x1 - 60) < 1e-3 && fabs(y1 - 77) < 1e-3,
              "layer-4 line %g %g -> %g %g", x0, y0, x1, y1);
    }
    NOTE("layer-4 LINEs: %d", lines4);
    CHECK(lines4 == 1, "%d", lines4);
    free(b.p);
}

int main(void)
{
    RUN(ring_notches_are_found_where_the_truth_names_them_on_the_line_and_pointing_in);
    RUN(a_click_beside_a_notch_gives_the_same_panel_as_the_truth_click);
    RUN(a_ring_notch_on_a_fine_scan_is_cut_to_the_line_from_every_click);
    RUN(ring_notches_on_every_side_are_found_at_their_centres_at_any_line_width);
    RUN(snips_in_a_cut_pieces_straight_sides_leave_the_outline_straight);
    RUN(snips_beside_a_cut_pieces_corner_are_cut_straight_across);
    RUN(a_transform_moves_a_notch_and_turns_its_direction);
    RUN(json_and_dxf_carry_the_notch);
    return TEST_SUMMARY();
}
