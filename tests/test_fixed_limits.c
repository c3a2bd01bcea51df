/* test_fixed_limits.c - the size limits (issue 6), in both builds. Q16.16
   holds magnitudes below 32768, so the fixed build takes images up to
   PC_MAX_SIDE (32767) px a side and panels whose outline and control points
   lie inside that range; lengths and areas are summed in 64 bits (a panel
   filling a 32767 px image: perimeter 131 064 px, area 1.07e9 px^2), and
   pc_panel.area / .perimeter (pc_real) saturate past 32767 while the JSON
   writer prints the exact figures. Each limit is tested at the limit (the
   result against the analytic truth) and just past it (the status).
   The truth is computed in double here (test code, not the library). */
#include <math.h>
#include "panelcut.h"
#include "pc_test.h"
#include "pct_synth.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif
#ifdef PANELCUT_FIXED
#define R2D(v) ((double)(v) / 65536.0)
#define D2R(v) ((pc_real)llround((v) * 65536.0))
#else
#define R2D(v) ((double)(v))
#define D2R(v) ((pc_real)(v))
#endif

/* "key": number in a JSON text; NAN when absent or null */
static double json_num(const char *js, const char *key)
{
    const char *p = strstr(js, key);
    if (!p) return NAN;
    p += strlen(key);
    while (*p == '"' || *p == ':' || *p == ' ') p++;
    if (*p != '-' && (*p < '0' || *p > '9')) return NAN;
    return strtod(p, NULL);
}

/* the panel's JSON (the text NUL-terminated) and its area_px, perimeter_px */
static pc_status json_of(const pc_panel *p, int w, int h, double *area, double *perim)
{
    pct_buf b;
    pc_sheet_info si;
    pc_status s;
    memset(&b, 0, sizeof b);
    si.width = w; si.height = h; si.px_per_mm = 0;
    s = pc_write_json(&si, p, 1, pct_buf_write, &b);
    *area = *perim = NAN;
    if (s == PC_OK && pct_buf_write(&b, "", 1)) {
        *area = json_num(b.p, "\"area_px\"");
        *perim = json_num(b.p, "\"perimeter_px\"");
    }
    pct_buf_free(&b);
    return s;
}

/* A panel of straight cubics through the corners xy[0..n-1] (control points
   at thirds), built directly (no image). */
static pc_panel poly_panel(const double *xy, int n, pc_bezier *segs)
{
    pc_panel p;
    int i, k;
    memset(&p, 0, sizeof p);
    for (i = 0; i < n; i++) {
        const double *a = &xy[2 * i], *b = &xy[2 * ((i + 1) % n)];
        for (k = 0; k < 4; k++)
            segs[i].p[k] = pc_point_make(D2R(a[0] + (b[0] - a[0]) * k / 3.0), D2R(a[1] + (b[1] - a[1]) * k / 3.0));
        segs[i].p[0] = pc_point_make(D2R(a[0]), D2R(a[1]));
        segs[i].p[3] = pc_point_make(D2R(b[0]), D2R(b[1]));
    }
    p.segments = segs;
    p.n_segments = n;
    p.area = pc_bezier_chain_area(segs, n);
    p.perimeter = pc_bezier_chain_length(segs, n);
    return p;
}

/* pc_real's range: a field at or past 32767 (fixed) has saturated */
static int saturated(pc_real v) { return v >= PC_REAL_MAX || v <= PC_REAL_MIN; }

TEST(image_side_32767_is_accepted_and_32768_is_a_size_error)
{
    static unsigned char px[(PC_MAX_SIDE + 1) * 2];
    pc_image ok = { PC_MAX_SIDE, 2, PC_MAX_SIDE, 1, px }, past = { PC_MAX_SIDE + 1, 2, PC_MAX_SIDE + 1, 1, px };
    pc_image tall = { 2, PC_MAX_SIDE + 1, 2, 1, px };
    pc_panel pn;
    pc_extract_params ep;
    pc_status s;
    memset(&ep, 0, sizeof ep);
    CHECK(PC_MAX_SIDE == 32767, "PC_MAX_SIDE %d", PC_MAX_SIDE);
    CHECK(pc_image_check(&ok) == PC_OK, "%s", pc_status_str(pc_image_check(&ok)));
    CHECK(pc_image_check(&past) == PC_ERR_SIZE, "%s", pc_status_str(pc_image_check(&past)));
    CHECK(pc_image_check(&tall) == PC_ERR_SIZE, "%s", pc_status_str(pc_image_check(&tall)));
    s = pc_extract_panel(&past, pc_point_make(PC_RI(10), PC_RI(1)), &ep, NULL, &pn);
    CHECK(s == PC_ERR_SIZE && pn.n_segments == 0 && pn.segments == NULL, "extract past the side: %s", pc_status_str(s));
}

/* The largest image side with a panel running along it: a 3 px outline of
   a 32727 x 40 px rectangle (centre line x 20..32746, y 20..59) on a
   32767 x 80 image. Its boundary in 64 bits, the refinement at the image's
   far edge and the JSON figures past 32767 (perimeter 65 534 px, area
   1.28e6 px^2) must come out as the float build's: within 0.5 px / 0.1 %. */
TEST(panel_32727_px_long_on_a_32767_px_image_extracts_right)
{
    const int W = PC_MAX_SIDE, H = 80, x0 = 20, y0 = 20, x1 = W - 21, y1 = H - 21;
    unsigned char *img = pct_canvas(W, H, 240);
    int xy[8];
    pc_image im;
    pc_extract_params ep;
    pc_panel pn;
    pc_status s;
    double bx0 = 1e9, bx1 = -1e9, by0 = 1e9, by1 = -1e9, area, perim;
    double t_perim = 2.0 * ((x1 - x0) + (y1 - y0)), t_area = (double)(x1 - x0) * (y1 - y0);
    int i;
    CHECK(img != NULL, "canvas");
    if (!img) return;
    xy[0] = x0; xy[1] = y0; xy[2] = x1; xy[3] = y0; xy[4] = x1; xy[5] = y1; xy[6] = x0; xy[7] = y1;
    pct_poly(img, W, H, xy, 4, 1, 20);
    im.width = W; im.height = H; im.stride = W; im.channels = 1; im.data = img;
    memset(&ep, 0, sizeof ep);
    s = pc_extract_panel(&im, pc_point_make(PC_RI(x0), PC_RI(H / 2)), &ep, NULL, &pn);
    CHECK(s == PC_OK, "%s", pc_status_str(s));
    free(img);
    if (s != PC_OK) return;
    for (i = 0; i < pn.n_boundary; i++) {
        double x = R2D(pn.boundary[i].x), y = R2D(pn.boundary[i].y);
        if (x < bx0) bx0 = x;
        if (x > bx1) bx1 = x;
        if (y < by0) by0 = y;
        if (y > by1) by1 = y;
    }
    CHECK(fabs(bx0 - x0) < 0.5 && fabs(bx1 - x1) < 0.5 && fabs(by0 - y0) < 0.5 && fabs(by1 - y1) < 0.5,
          "boundary box %.2f..%.2f x %.2f..%.2f, truth %d..%d x %d..%d", bx0, bx1, by0, by1, x0, x1, y0, y1);
    CHECK(json_of(&pn, W, H, &area, &perim) == PC_OK, "json");
    CHECK(fabs(perim - t_perim) < 1e-3 * t_perim, "perimeter_px %.2f, truth %.0f", perim, t_perim);
    CHECK(fabs(area - t_area) < 1e-3 * t_area, "area_px %.2f, truth %.0f", area, t_area);
#ifdef PANELCUT_FIXED
    CHECK(saturated(pn.perimeter) && saturated(pn.area), "Q16.16 fields: perimeter %.2f area %.2f",
          R2D(pn.perimeter), R2D(pn.area));
#else
    CHECK(fabs(R2D(pn.perimeter) - perim) < 0.01, "perimeter field %.2f vs JSON %.2f", R2D(pn.perimeter), perim);
#endif
    NOTE("%d segments, %d boundary points, box %.2f..%.2f x %.2f..%.2f; perimeter_px %.2f (truth %.0f), area_px %.2f (truth %.0f)",
         pn.n_segments, pn.n_boundary, bx0, bx1, by0, by1, perim, t_perim, area, t_area);
    pc_panel_free(&pn);
}

/* A panel filling the largest image: the square 0..32766 (its control
   points at thirds). Perimeter 131 064 px and area 32766^2 = 1 073 610 756
   px^2 are written exactly in the fixed build (Q32.32 sums; the float
   build's area is a float: 1 073 610 752); SVG and DXF take it too. */
TEST(panel_filling_a_32767_px_image_writes_exact_area_and_perimeter)
{
    const double S = PC_MAX_SIDE - 1;
    double xy[8], area, perim;
    pc_bezier segs[4];
    pc_panel p;
    pct_buf b;
    pc_sheet_info si = { PC_MAX_SIDE, PC_MAX_SIDE, 0 };
    pc_status s;
    xy[0] = 0; xy[1] = 0; xy[2] = S; xy[3] = 0; xy[4] = S; xy[5] = S; xy[6] = 0; xy[7] = S;
    p = poly_panel(xy, 4, segs);
    s = json_of(&p, PC_MAX_SIDE, PC_MAX_SIDE, &area, &perim);
    CHECK(s == PC_OK, "%s", pc_status_str(s));
    CHECK(fabs(perim - 4 * S) <= 0.01, "perimeter_px %.2f, truth %.0f", perim, 4 * S);
#ifdef PANELCUT_FIXED
    CHECK(fabs(area - S * S) <= 0.01, "area_px %.2f, truth %.0f", area, S * S);
#else
    CHECK(fabs(area - S * S) <= 1e-7 * S * S, "area_px %.2f, truth %.0f (float: 24-bit mantissa)", area, S * S);
#endif
    memset(&b, 0, sizeof b);
    s = pc_write_svg(&si, &p, 1, pct_buf_write, &b);
    CHECK(s == PC_OK, "svg %s", pc_status_str(s));
    pct_buf_free(&b);
    memset(&b, 0, sizeof b);
    s = pc_write_dxf(&si, &p, 1, pct_buf_write, &b);
    CHECK(s == PC_OK && b.n > 0, "dxf %s", pc_status_str(s));
    pct_buf_free(&b);
    NOTE("perimeter_px %.2f (truth %.0f), area_px %.2f (truth %.0f)", perim, 4 * S, area, S * S);
}

/* Past the writers' length limit: a closed zigzag of 34 legs of 32 000 px
   (1.09e6 px, more than 2^20 fine samples at 0.95 px) is PC_ERR_LIMIT
   before anything is written, in both builds. */
TEST(outline_past_2_pow_20_fine_samples_is_a_limit_error)
{
    double xy[2 * 34];
    pc_bezier segs[34];
    pc_panel p;
    pct_buf b;
    pc_sheet_info si = { PC_MAX_SIDE, PC_MAX_SIDE, 0 };
    pc_status s;
    int i;
    for (i = 0; i < 34; i++) { xy[2 * i] = i % 2 ? 32200 : 200; xy[2 * i + 1] = 100 + 300 * i; }
    p = poly_panel(xy, 34, segs);
    memset(&b, 0, sizeof b);
    s = pc_write_json(&si, &p, 1, pct_buf_write, &b);
    CHECK(s == PC_ERR_LIMIT && b.n == 0, "json %s, %zu bytes", pc_status_str(s), b.n);
    pct_buf_free(&b);
}

/* pc_bezier_fit on a 16300 x 15000 px ellipse centred at (16383, 16383)
   (x 83..32683; 98 374 px round): the float fit's control points reach
   x = 33480, which Q16.16 cannot hold, so the fixed fit splits those
   segments. Every control point stays in range, every sample within 0.5 px
   (err_max) of the ellipse, and the area / length within 1e-4 of the
   analytic ones. */
TEST(ellipse_98000_px_round_fits_within_err_max_near_the_range)
{
    const double a = 16300, b = 15000, cx = 16383, cy = 16383;
    double h = (a - b) * (a - b) / ((a + b) * (a + b));
    double t_perim = M_PI * (a + b) * (1 + 3 * h / (10 + sqrt(4 - 3 * h))), t_area = M_PI * a * b;
    int n = 12000, i, k, nq = 0, ns = 0, inrange = 1; /* 8 px apart */
    pc_point *pts = (pc_point *)malloc(sizeof *pts * (size_t)n), *q = NULL;
    pc_bezier *segs = NULL;
    pc_real me = 0;
    pc_status s;
    double dev = 0, area, perim;
    pc_panel p;
    CHECK(pts != NULL, "alloc");
    if (!pts) return;
    for (i = 0; i < n; i++) {
        double t = 2 * M_PI * i / n;
        pts[i] = pc_point_make(D2R(cx + a * cos(t)), D2R(cy + b * sin(t)));
    }
    s = pc_bezier_fit(pts, n, NULL, 0, 0, NULL, &segs, &ns, &me);
    free(pts);
    CHECK(s == PC_OK, "fit %s", pc_status_str(s));
    if (s != PC_OK) return;
    for (i = 0; i < ns; i++)
        for (k = 0; k < 4; k++)
            if (saturated(segs[i].p[k].x) || saturated(segs[i].p[k].y)) inrange = 0;
    CHECK(inrange, "a control point saturated");
#ifndef PANELCUT_FIXED
    { /* the test is at the limit: the float fit's curves bulge past 32767 */
        double mx = 0;
        for (i = 0; i < ns; i++)
            for (k = 1; k <= 2; k++) if (R2D(segs[i].p[k].x) > mx) mx = R2D(segs[i].p[k].x);
        CHECK(mx > 32767, "largest control x %.2f", mx);
        NOTE("float fit: largest control point x %.2f", mx);
    }
#endif
    s = pc_bezier_sample(segs, ns, PC_RI(1), NULL, &q, &nq);
    CHECK(s == PC_OK, "sample %s", pc_status_str(s));
    for (i = 0; s == PC_OK && i < nq; i++) {
        double x = R2D(q[i].x) - cx, y = R2D(q[i].y) - cy;
        double r = sqrt(x * x / (a * a) + y * y / (b * b));
        /* radial distance to the ellipse, times its local scale (<= a) */
        double d = fabs(r - 1) * sqrt(x * x + y * y) / r;
        if (d > dev) dev = d;
    }
    pc_free(NULL, q);
    CHECK(dev < 0.55, "samples up to %.3f px from the ellipse (fit max error %.3f)", dev, R2D(me));
    memset(&p, 0, sizeof p);
    p.segments = segs; p.n_segments = ns;
    p.area = pc_bezier_chain_area(segs, ns);
    p.perimeter = pc_bezier_chain_length(segs, ns);
    CHECK(json_of(&p, PC_MAX_SIDE, PC_MAX_SIDE, &area, &perim) == PC_OK, "json");
    CHECK(fabs(perim - t_perim) < 1e-4 * t_perim, "perimeter_px %.2f, truth %.2f", perim, t_perim);
    CHECK(fabs(area - t_area) < 1e-4 * t_area, "area_px %.1f, truth %.1f", area, t_area);
    NOTE("%d segments, fit max error %.3f px, samples within %.3f px; perimeter_px %.2f (truth %.2f), area_px %.0f (truth %.0f)",
         ns, R2D(me), dev, perim, t_perim, area, t_area);
    pc_free(NULL, segs);
}

/* A transform of the 32766 px square: scaled by 1/2 it is right (perimeter
   65 532 px); scaled by 1.01 (to 33 094 px) it leaves Q16.16: the fixed
   build gives PC_ERR_RANGE (no clipped outline), the float build maps it.
   The same for a landmark warp that stretches it past the range (by 1.05). */
TEST(panel_mapped_past_32767_is_a_range_error_in_fixed)
{
    const double S = PC_MAX_SIDE - 1;
    double xy[8], area, perim;
    pc_bezier segs[4];
    pc_panel p, out;
    pc_transform t;
    pc_point src[4], dst[4];
    pc_status s;
    int i;
    xy[0] = 0; xy[1] = 0; xy[2] = S; xy[3] = 0; xy[4] = S; xy[5] = S; xy[6] = 0; xy[7] = S;
    p = poly_panel(xy, 4, segs);
    s = pc_transform_similarity_2pt(pc_point_make(0, 0), pc_point_make(PC_RI(1000), 0), pc_point_make(0, 0),
                                    pc_point_make(PC_RI(500), 0), &t);
    CHECK(s == PC_OK, "%s", pc_status_str(s));
    s = pc_panel_transform(&p, &t, 0, NULL, &out);
    CHECK(s == PC_OK, "x 1/2: %s", pc_status_str(s));
    if (s == PC_OK) {
        CHECK(json_of(&out, PC_MAX_SIDE, PC_MAX_SIDE, &area, &perim) == PC_OK, "json");
        CHECK(fabs(perim - 2 * S) < 0.05 && fabs(area - S * S / 4) < 0.05 * S, "x 1/2: perimeter_px %.2f area_px %.2f, truth %.0f %.0f",
              perim, area, 2 * S, S * S / 4);
        pc_panel_free(&out);
    }
    s = pc_transform_similarity_2pt(pc_point_make(0, 0), pc_point_make(PC_RI(1000), 0), pc_point_make(0, 0),
                                    pc_point_make(PC_RI(1010), 0), &t);
    CHECK(s == PC_OK, "%s", pc_status_str(s));
    s = pc_panel_transform(&p, &t, 0, NULL, &out);
#ifdef PANELCUT_FIXED
    CHECK(s == PC_ERR_RANGE && out.n_segments == 0 && out.segments == NULL, "x 1.01: %s", pc_status_str(s));
#else
    CHECK(s == PC_OK && fabs(R2D(out.perimeter) - 4.04 * S) < 1, "x 1.01: %s, perimeter %.2f", pc_status_str(s),
          s == PC_OK ? R2D(out.perimeter) : 0.0);
#endif
    if (s == PC_OK) pc_panel_free(&out);
    /* landmarks inside the panel (the thin-plate spline: here a pure
       scale by 1.05 about the centre), all in range; the outline maps to
       -819..33585 px */
    for (i = 0; i < 4; i++) {
        double sx = S / 2 + 0.9 * (xy[2 * i] - S / 2), sy = S / 2 + 0.9 * (xy[2 * i + 1] - S / 2);
        src[i] = pc_point_make(D2R(sx), D2R(sy));
        dst[i] = pc_point_make(D2R(S / 2 + 1.05 * (sx - S / 2)), D2R(S / 2 + 1.05 * (sy - S / 2)));
    }
    s = pc_panel_warp(&p, src, dst, 4, 0, NULL, &out);
#ifdef PANELCUT_FIXED
    CHECK(s == PC_ERR_RANGE && out.n_segments == 0, "warp x 1.05: %s", pc_status_str(s));
#else
    CHECK(s == PC_OK, "warp x 1.05: %s", pc_status_str(s));
#endif
    if (s == PC_OK) pc_panel_free(&out);
}

int main(void)
{
    RUN(image_side_32767_is_accepted_and_32768_is_a_size_error);
    RUN(panel_32727_px_long_on_a_32767_px_image_extracts_right);
    RUN(panel_filling_a_32767_px_image_writes_exact_area_and_perimeter);
    RUN(outline_past_2_pow_20_fine_samples_is_a_limit_error);
    RUN(ellipse_98000_px_round_fits_within_err_max_near_the_range);
    RUN(panel_mapped_past_32767_is_a_range_error_in_fixed);
    return TEST_SUMMARY();
}
