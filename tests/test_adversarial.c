/* test_adversarial.c - bounded work on hostile images. Checkerboards (1, 2
   and 7 px cells), uniform noise, a spiral line, a one-pixel maze, 1xN,
   Nx1, 2xN, 4096x8, 8x4096, PC_MAX_SIDE x 2 and 2 x PC_MAX_SIDE, flat black
   and white, a panel running off the border, an open outline and very
   small panels go through pc_extract_panel (several clicks, default and
   extreme parameters) and through every kernel and stage. Each call may
   return any status, but it must return a known one, leave its outputs
   empty on failure, leak nothing (the counting allocator's live count is
   0) and finish within a loose wall-time bound (PCT_CALL_BOUND_S, 30 s even
   under sanitizers; the real bound is the library's caps: trace length,
   GVF and snake iterations, Bezier segment count, Hough peaks). The slowest
   call of each kind is printed. */
#define _POSIX_C_SOURCE 200809L /* clock_gettime */
#include "panelcut.h"
#include "pc_test.h"
#include "pct_synth.h"
#include <math.h>
#include <time.h>

/* seconds; the environment's PCT_CALL_BOUND_S overrides it (tests/valgrind.sh
   sets 300: memcheck runs ~50x slower) */
#define PCT_CALL_BOUND_S pct_bound()
static double pct_bound(void)
{
    const char *e = getenv("PCT_CALL_BOUND_S");
    double v = e ? atof(e) : 0;
    return v > 0 ? v : 30.0;
}

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + (double)t.tv_nsec * 1e-9;
}

typedef struct adv_img { const char *name; int w, h; unsigned char *px; } adv_img;

static double g_worst_extract, g_worst_kernel;
static const char *g_worst_extract_name = "", *g_worst_kernel_name = "";
static long g_calls;

/* ---- the images ---------------------------------------------------------- */
static unsigned char *checker(int w, int h, int cell)
{
    unsigned char *p = pct_canvas(w, h, 0);
    int x, y;
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) p[(size_t)y * w + x] = ((x / cell + y / cell) & 1) ? 255 : 0;
    return p;
}

static unsigned char *noise(int w, int h, uint64_t seed)
{
    unsigned char *p = pct_canvas(w, h, 0);
    size_t i;
    for (i = 0; i < (size_t)w * h; i++) p[i] = (unsigned char)(pct_rand(&seed) >> 56);
    return p;
}

static unsigned char *spiral(int w, int h, int pen)
{
    unsigned char *p = pct_canvas(w, h, 240);
    double t, cx = w / 2.0, cy = h / 2.0, step = pen * 2 + 3;
    int px = (int)cx, py = (int)cy;
    for (t = 0; step * t / (2 * 3.14159265358979) < (w < h ? w : h) / 2.0 - 4; t += 0.02) {
        double r = step * t / (2 * 3.14159265358979);
        int x = (int)(cx + r * cos(t)), y = (int)(cy + r * sin(t));
        pct_line(p, w, h, px, py, x, y, pen, 10);
        px = x; py = y;
    }
    return p;
}

/* A perfect maze on a (2k+1) grid: 1 px corridors (paper) between 1 px walls (ink). */
static unsigned char *maze(int cells, uint64_t seed, int *wh)
{
    int n = 2 * cells + 1, top = 0, x, y;
    unsigned char *p = pct_canvas(n, n, 0);
    int *stack = (int *)malloc(sizeof(int) * (size_t)cells * cells);
    unsigned char *seen = (unsigned char *)calloc((size_t)cells * cells, 1);
    *wh = n;
    stack[top++] = 0; seen[0] = 1;
    p[(size_t)1 * n + 1] = 255;
    while (top) {
        int c = stack[top - 1], cx = c % cells, cy = c / cells, opts[4], no = 0, d;
        static const int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
        for (d = 0; d < 4; d++) {
            int nx = cx + dx[d], ny = cy + dy[d];
            if (nx >= 0 && ny >= 0 && nx < cells && ny < cells && !seen[ny * cells + nx]) opts[no++] = d;
        }
        if (!no) { top--; continue; }
        d = opts[pct_rand(&seed) % (uint64_t)no];
        x = cx + dx[d]; y = cy + dy[d];
        seen[y * cells + x] = 1;
        p[(size_t)(2 * cy + 1 + dy[d]) * n + (2 * cx + 1 + dx[d])] = 255;
        p[(size_t)(2 * y + 1) * n + (2 * x + 1)] = 255;
        stack[top++] = y * cells + x;
    }
    free(stack); free(seen);
    return p;
}

/* ---- extraction ---------------------------------------------------------- */
static int status_known(pc_status s) { return (int)s >= 0 && s < PC_STATUS_COUNT; }

static void extract_case(const char *name, const pc_image *img, pc_point click, const pc_extract_params *p,
                         int *st_hist)
{
    pct_falloc f;
    pc_allocator a = pct_falloc_make(&f, 0);
    pc_panel pn;
    double t0 = now_s(), dt;
    pc_status s = pc_extract_panel(img, click, p, &a, &pn);
    dt = now_s() - t0;
    g_calls++;
    if (getenv("PCT_VERBOSE"))
        printf("    %s at (%.1f, %.1f) edge %d gvf %d snake %d: %s, %.2f s, %d rough points, region %dx%d\n", name,
               (double)click.x / (double)PC_REAL_ONE, (double)click.y / (double)PC_REAL_ONE, (int)p->edge, p->gvf_iterations, p->snake_iterations,
               pc_status_str(s), dt, pn.diag.rough_points, pn.diag.region_w, pn.diag.region_h);
    CHECK(status_known(s), "%s: status %d", name, (int)s);
    if (status_known(s)) st_hist[s]++;
    if (s == PC_OK) {
        int i;
        CHECK(pn.n_segments > 0 && pn.segments && pn.n_boundary > 0, "%s: OK with no outline", name);
        for (i = 0; i + 1 < pn.n_segments; i++)
            CHECK(pn.segments[i].p[3].x == pn.segments[i + 1].p[0].x &&
                  pn.segments[i].p[3].y == pn.segments[i + 1].p[0].y, "%s: chain broken at %d", name, i);
        pc_panel_free(&pn);
    } else {
        CHECK(!pn.segments && !pn.boundary && !pn.darts && !pn.n_segments, "%s: outputs on failure", name);
    }
    CHECK(f.live == 0, "%s: %ld allocations leaked", name, f.live);
    CHECK(dt < PCT_CALL_BOUND_S, "%s: %.1f s", name, dt);
    if (dt > g_worst_extract) { g_worst_extract = dt; g_worst_extract_name = name; }
}

static void hist_note(const char *name, const int *h)
{
    char buf[512];
    int i, o = 0;
    buf[0] = 0;
    for (i = 0; i < PC_STATUS_COUNT; i++)
        if (h[i]) o += snprintf(buf + o, sizeof buf - (size_t)o, " %s x%d,", pc_status_str((pc_status)i), h[i]);
    if (o) buf[o - 1] = 0;
    NOTE("%-26s%s", name, buf);
}

/* Clicks: centre, corners, edges' midpoints and a few random points. */
static void extract_all(const adv_img *im, int extreme)
{
    pc_image img;
    pc_extract_params p;
    int hist[PC_STATUS_COUNT], k;
    uint64_t seed = 99;
    memset(hist, 0, sizeof hist);
    img.width = im->w; img.height = im->h; img.stride = im->w; img.channels = 1; img.data = im->px;
    memset(&p, 0, sizeof p);
    for (k = 0; k < 12; k++) {
        double x, y;
        switch (k) {
        case 0: x = im->w / 2; y = im->h / 2; break;
        case 1: x = 0; y = 0; break;
        case 2: x = im->w - 1; y = im->h - 1; break;
        case 3: x = 0; y = im->h - 1; break;
        case 4: x = im->w - 1; y = 0; break;
        case 5: x = im->w / 2; y = 0; break;
        case 6: x = 0; y = im->h / 2; break;
        default:
            x = (double)(pct_rand(&seed) % (uint64_t)im->w) + 0.25;
            y = (double)(pct_rand(&seed) % (uint64_t)im->h) + 0.25;
            if (x > im->w - 1) x = im->w - 1;
            if (y > im->h - 1) y = im->h - 1;
        }
        /* under sanitizers / valgrind: three of the seven positions */
        if (pct_quick() && ((k >= 3 && k <= 6) || k == 11)) continue;
        if (pct_quick() && (size_t)im->w * im->h > 30000 && k != 0 && k != 7 && k != 8) continue;
        memset(&p, 0, sizeof p);
        if (k == 7) p.edge = PC_EDGE_LINE;
        if (k == 8) p.edge = PC_EDGE_FILL;
        if (k == 9) { p.search_radius = 1000; p.px_per_mm = PC_RI(20); }
        if (k == 10 && extreme) {  /* raised work caps: 4x GVF, 5x (2x) snake iterations */
            p.gvf_iterations = 1000; p.snake_iterations = pct_quick() ? 600 : 1500; p.err_max = PC_RQ(1, 20);
            p.search_radius = 1000; p.snake_tolerance = PC_RQ(1, 10000);
        }
        extract_case(im->name, &img, pc_point_make(PC_R(x), PC_R(y)), &p, hist);
    }
    hist_note(im->name, hist);
}

/* ---- kernels and stages on every image ---------------------------------- */
static void kernel_time(const char *what, const char *img, double t0)
{
    double dt = now_s() - t0;
    g_calls++;
    CHECK(dt < PCT_CALL_BOUND_S, "%s on %s: %.1f s", what, img, dt);
    if (dt > g_worst_kernel) { g_worst_kernel = dt; g_worst_kernel_name = what; }
}

static void kernels_all(const adv_img *im)
{
    int w = im->w, h = im->h, n, i, ex, ey, big = (size_t)w * h > 200000;
    size_t np = (size_t)w * h;
    unsigned char *b8 = (unsigned char *)malloc(np), *edges = (unsigned char *)malloc(np);
    uint16_t *s16 = (uint16_t *)malloc(np * 2), *d16 = (uint16_t *)malloc(np * 2);
    int16_t *gx = (int16_t *)malloc(np * 2), *gy = (int16_t *)malloc(np * 2);
    int64_t *resp = (int64_t *)malloc(np * 8);
    int *xs = (int *)malloc(sizeof(int) * 8192), *ys = (int *)malloc(sizeof(int) * 8192);
    pct_falloc f;
    pc_allocator a = pct_falloc_make(&f, 0);
    pc_canny_params cp;
    pc_harris_params hp;
    pc_hough_params hg;
    pc_corner corners[256];
    pc_line lines[256];
    pc_status s;
    double t0;
    static const double sig[] = {0.5, 1.0, 3.0, 3.5, 12.0, 32.0};
    for (i = 0; i < (int)np; i++) s16[i] = (uint16_t)(im->px[i] * 5 + 3);

    for (i = 0; i < (int)(sizeof sig / sizeof *sig); i++) {
        if (big && i % 2) continue;
        t0 = now_s();
        s = pc_gaussian_u8(im->px, w, h, w, b8, w, PC_R(sig[i]), &a);
        CHECK(s == PC_OK, "gaussian_u8 %g: %s", sig[i], pc_status_str(s));
        s = pc_gaussian_u16(s16, w, h, w, d16, w, PC_R(sig[i]), &a);
        CHECK(s == PC_OK, "gaussian_u16 %g: %s", sig[i], pc_status_str(s));
        kernel_time("pc_gaussian_u8/u16", im->name, t0);
    }
    t0 = now_s();
    s = pc_gradient(im->px, w, h, w, gx, gy, d16, w);
    CHECK(s == PC_OK, "gradient: %s", pc_status_str(s));
    for (i = 0; i < (int)np; i++) CHECK(d16[i] <= 1443, "mag %d", d16[i]);
    s = pc_gradient_blurred(im->px, w, h, w, PC_RI(2), d16, w, &a);
    CHECK(s == PC_OK, "gradient_blurred: %s", pc_status_str(s));
    kernel_time("pc_gradient(_blurred)", im->name, t0);

    memset(&cp, 0, sizeof cp);
    t0 = now_s();
    cp.low = PC_RI(20); cp.high = PC_RI(60);
    s = pc_canny_u8(im->px, w, h, w, &cp, edges, w, &a);
    CHECK(s == PC_OK, "canny abs: %s", pc_status_str(s));
    cp.relative = 1; cp.sigma = PC_RI(2);
    s = pc_canny_u8(im->px, w, h, w, &cp, edges, w, &a);
    CHECK(s == PC_OK, "canny rel: %s", pc_status_str(s));
    s = pc_canny_u16(s16, w, h, w, &cp, b8, w, &a);
    CHECK(s == PC_OK, "canny u16: %s", pc_status_str(s));
    kernel_time("pc_canny_u8/u16", im->name, t0);

    t0 = now_s();
    s = pc_harris_response(im->px, w, h, w, resp, w, 0);
    CHECK(s == PC_OK, "harris_response: %s", pc_status_str(s));
    memset(&hp, 0, sizeof hp);
    n = -1;
    s = pc_harris(im->px, w, h, w, NULL, 0, &hp, corners, 256, &n, &a);
    CHECK(s == PC_OK && n >= 0 && n <= 256, "harris: %s n %d", pc_status_str(s), n);
    hp.sigma = PC_RI(3); hp.nms_radius = 1;
    s = pc_harris(im->px, w, h, w, edges, w, &hp, corners, 256, &n, &a);
    CHECK(s == PC_OK && n >= 0 && n <= 256, "harris masked: %s n %d", pc_status_str(s), n);
    kernel_time("pc_harris", im->name, t0);

    t0 = now_s();
    memset(&hg, 0, sizeof hg);
    hg.min_votes = 1;   /* every bin a candidate peak: the worst case */
    hg.nms_theta = 1; hg.nms_rho = 1;
    n = -1;
    s = pc_hough_lines(edges, w, h, w, NULL, 0, &hg, lines, 256, &n, &a);
    CHECK(s == PC_OK && n >= 0 && n <= 256, "hough: %s n %d", pc_status_str(s), n);
    hg.theta_steps = 3600; hg.rho_res = PC_RQ(1, 4);
    if (w <= 512 && h <= 512) {   /* 3600 x 4 diag bins: 4 bytes each */
        s = pc_hough_lines(im->px, w, h, w, edges, w, &hg, lines, 256, &n, &a);
        CHECK(s == PC_OK && n >= 0 && n <= 256, "hough fine: %s n %d", pc_status_str(s), n);
    }
    kernel_time("pc_hough_lines", im->name, t0);

    t0 = now_s();
    s = pc_nearest_edge(edges, w, h, w, pc_point_make(PC_RI(w / 2), PC_RI(h / 2)), 1000, &ex, &ey);
    CHECK(s == PC_OK || s == PC_ERR_NO_EDGE, "nearest: %s", pc_status_str(s));
    if (s == PC_OK) {
        CHECK(ex >= 0 && ey >= 0 && ex < w && ey < h, "nearest at %d,%d", ex, ey);
        /* trace the edge object (8-connected) and the ink object from there */
        s = pc_trace_boundary(edges, w, h, w, ex, ey, xs, ys, 8192, &n);
        CHECK(status_known(s) && n >= 0 && n <= 8192, "trace: %s n %d", pc_status_str(s), n);
    }
    for (i = 0; i < 64; i++) {   /* trace from boundary pixels of the dark objects */
        int x = (int)((unsigned)i * 2654435761u % (unsigned)w), y = (int)((unsigned)i * 40503u % (unsigned)h);
        unsigned char *m = b8;
        size_t k;
        if (i == 0) for (k = 0; k < np; k++) m[k] = im->px[k] < 128 ? 255 : 0;
        if (!m[(size_t)y * w + x]) continue;
        s = pc_trace_boundary(m, w, h, w, x, y, xs, ys, i & 1 ? 8192 : 7, &n);
        CHECK(status_known(s) && n >= 0 && n <= 8192, "trace: %s n %d", pc_status_str(s), n);
    }
    kernel_time("pc_nearest_edge/trace", im->name, t0);

    t0 = now_s();
    {
        pc_contour c;
        s = pc_rough_contour(im->px, w, h, w, pc_point_make(PC_RI(w / 2), PC_RI(h / 2)), NULL, &a, &c, NULL);
        CHECK(status_known(s), "rough: %d", (int)s);
        if (s == PC_OK) {
            pc_bezier *segs = NULL;
            int ns = 0;
            /* the rough trace as a polyline to fit: staircases and spikes */
            s = pc_bezier_fit(c.pts, c.n, NULL, 0, PC_RQ(1, 10), &a, &segs, &ns, NULL);
            CHECK(status_known(s), "bezier: %d", (int)s);
            pc_free(&a, segs);
            pc_contour_free(&c);
        } else CHECK(!c.pts && !c.n, "rough outputs on failure");
    }
    kernel_time("pc_rough_contour + bezier", im->name, t0);
    CHECK(f.live == 0, "%s: %ld allocations leaked in the kernels", im->name, f.live);

    free(b8); free(edges); free(s16); free(d16); free(gx); free(gy); free(resp); free(xs); free(ys);
}

static void run_image(adv_img im, int extreme, int kernels)
{
    const char *only = getenv("PCT_ONLY");   /* debugging: only images whose name has this */
    if (only && !strstr(im.name, only)) { free(im.px); return; }
    CHECK(im.px != NULL, "%s: image", im.name);
    if (!im.px) return;
    extract_all(&im, extreme);
    if (kernels) kernels_all(&im);
    free(im.px);
}

TEST(textures_return_promptly_from_every_call)
{
    adv_img im;
    int n;
    im.name = "checker 1px 256";  im.w = im.h = 256; im.px = checker(256, 256, 1); run_image(im, 1, 1);
    im.name = "checker 2px 200x150"; im.w = 200; im.h = 150; im.px = checker(200, 150, 2); run_image(im, 0, 1);
    im.name = "checker 7px 300";  im.w = im.h = 300; im.px = checker(300, 300, 7); run_image(im, 1, 1);
    im.name = "noise 256";        im.w = im.h = 256; im.px = noise(256, 256, 7); run_image(im, 1, 1);
    im.name = "spiral 1px pen 301"; im.w = im.h = 301; im.px = spiral(301, 301, 0); run_image(im, 1, 1);
    im.name = "spiral 3px pen 257"; im.w = im.h = 257; im.px = spiral(257, 257, 1); run_image(im, 0, 1);
    im.name = "maze 1px 255";     im.px = maze(127, 5, &n); im.w = im.h = n; run_image(im, 1, 1);
}

TEST(degenerate_shapes_return_promptly_from_every_call)
{
    adv_img im;
    im.name = "1x4096";   im.w = 1; im.h = 4096; im.px = noise(1, 4096, 1); run_image(im, 0, 1);
    im.name = "4096x1";   im.w = 4096; im.h = 1; im.px = noise(4096, 1, 2); run_image(im, 0, 1);
    im.name = "2x3000 checker"; im.w = 2; im.h = 3000; im.px = checker(2, 3000, 1); run_image(im, 0, 1);
    im.name = "1x1";      im.w = 1; im.h = 1; im.px = pct_canvas(1, 1, 0); run_image(im, 0, 1);
    im.name = "3x3 ring"; im.w = 3; im.h = 3; im.px = pct_canvas(3, 3, 0); im.px[4] = 255; run_image(im, 0, 1);
    im.name = "4096x8 noise"; im.w = 4096; im.h = 8; im.px = noise(4096, 8, 3); run_image(im, 0, 1);
    im.name = "8x4096 checker"; im.w = 8; im.h = 4096; im.px = checker(8, 4096, 3); run_image(im, 0, 1);
    im.name = "MAX_SIDE x 2"; im.w = PC_MAX_SIDE; im.h = 2; im.px = noise(PC_MAX_SIDE, 2, 4); run_image(im, 0, 1);
    im.name = "2 x MAX_SIDE"; im.w = 2; im.h = PC_MAX_SIDE; im.px = checker(2, PC_MAX_SIDE, 5); run_image(im, 0, 1);
    im.name = "black 64";  im.w = im.h = 64; im.px = pct_canvas(64, 64, 0); run_image(im, 0, 1);
    im.name = "white 64";  im.w = im.h = 64; im.px = pct_canvas(64, 64, 255); run_image(im, 0, 1);
}

TEST(panels_at_the_limits_return_promptly)
{
    adv_img im;
    int w, h;
    pc_point c;
    static const int off[] = {-20, 10, 60, 10, 60, 50, -20, 50};      /* runs off the left border */
    static const int open_[] = {10, 10, 70, 10, 70, 60, 10, 60};
    static const int tiny[] = {30, 30, 33, 30, 33, 33, 30, 33};
    im.name = "panel off the border"; im.w = 80; im.h = 70; im.px = pct_canvas(80, 70, 240);
    pct_poly(im.px, 80, 70, off, 4, 1, 20); run_image(im, 1, 0);
    im.name = "open outline"; im.w = 80; im.h = 70; im.px = pct_canvas(80, 70, 240);
    pct_poly(im.px, 80, 70, open_, 4, 1, 20);
    pct_line(im.px, 80, 70, 40, 8, 40, 12, 2, 240); /* a gap in the top edge */
    run_image(im, 1, 0);
    im.name = "tiny panel"; im.w = 64; im.h = 64; im.px = pct_canvas(64, 64, 240);
    pct_poly(im.px, 64, 64, tiny, 4, 0, 20); run_image(im, 1, 0);
    im.name = "panel filling the image"; im.w = 40; im.h = 40; im.px = pct_canvas(40, 40, 240);
    {
        static const int full[] = {1, 1, 38, 1, 38, 38, 1, 38};
        pct_poly(im.px, 40, 40, full, 4, 0, 20);
    }
    run_image(im, 1, 0);
    im.name = "small panel extreme";
    im.px = pct_small_panel(&w, &h, &c); im.w = w; im.h = h; run_image(im, 1, 1);
}

/* A uniform image has no panel, whatever the click and the edge mode
   (regression: fill mode once took an empty Otsu class's default level as
   the paper and returned the image frame as a panel). */
TEST(flat_images_never_give_a_panel)
{
    static const int levels[] = {0, 1, 128, 254, 255};
    int li, k, e, bad = 0, calls = 0;
    for (li = 0; li < 5; li++) {
        unsigned char *g = pct_canvas(64, 48, (unsigned char)levels[li]);
        pc_image img;
        img.width = 64; img.height = 48; img.stride = 64; img.channels = 1; img.data = g;
        for (e = 0; e < 3; e++)
            for (k = 0; k < 9; k++) {
                pc_extract_params p;
                pc_panel pn;
                pc_status s;
                memset(&p, 0, sizeof p);
                p.edge = (pc_edge_kind)e;
                s = pc_extract_panel(&img, pc_point_make(PC_RI(k % 3 * 63 / 2), PC_RI(k / 3 * 47 / 2)), &p, NULL, &pn);
                calls++;
                if (s == PC_OK) { bad++; pc_panel_free(&pn); }
            }
        free(g);
    }
    CHECK(bad == 0, "%d of %d extractions on flat images gave a panel", bad, calls);
}

/* Arguments out of range give their status without work. */
TEST(bad_arguments_give_their_status)
{
    int w, h;
    pc_point c;
    unsigned char *g = pct_small_panel(&w, &h, &c);
    pc_image img;
    pc_extract_params p;
    pc_panel pn;
    img.width = w; img.height = h; img.stride = w; img.channels = 1; img.data = g;
    memset(&p, 0, sizeof p);
    p.gvf_iterations = 10001;
    CHECK(pc_extract_panel(&img, c, &p, NULL, &pn) == PC_ERR_RANGE, "gvf_iterations");
    memset(&p, 0, sizeof p); p.snake_iterations = -1;
    CHECK(pc_extract_panel(&img, c, &p, NULL, &pn) == PC_ERR_RANGE, "snake_iterations");
    memset(&p, 0, sizeof p); p.edge = (pc_edge_kind)7;
    CHECK(pc_extract_panel(&img, c, &p, NULL, &pn) == PC_ERR_RANGE, "edge");
    memset(&p, 0, sizeof p); p.search_radius = 1 << 30;
    CHECK(pc_extract_panel(&img, c, &p, NULL, &pn) == PC_ERR_RANGE, "search_radius");
#ifndef PANELCUT_FIXED
    memset(&p, 0, sizeof p); p.err_max = NAN;
    CHECK(pc_extract_panel(&img, c, &p, NULL, &pn) == PC_ERR_RANGE, "err_max NaN");
    memset(&p, 0, sizeof p); p.rough_sigma = INFINITY;
    CHECK(pc_extract_panel(&img, c, &p, NULL, &pn) != PC_OK || (pc_panel_free(&pn), 1), "rough_sigma inf");
    CHECK(pc_extract_panel(&img, pc_point_make(NAN, 3), NULL, NULL, &pn) == PC_ERR_ARG, "NaN click");
    CHECK(pc_extract_panel(&img, pc_point_make(INFINITY, 3), NULL, NULL, &pn) == PC_ERR_OUTSIDE, "inf click");
#endif
    CHECK(pc_extract_panel(&img, pc_point_make(PC_RI(-5), 3), NULL, NULL, &pn) == PC_ERR_OUTSIDE, "click");
    img.stride = w - 1;
    CHECK(pc_extract_panel(&img, c, NULL, NULL, &pn) == PC_ERR_SIZE, "stride");
    img.stride = w; img.width = PC_MAX_SIDE + 1;
    CHECK(pc_extract_panel(&img, c, NULL, NULL, &pn) == PC_ERR_SIZE, "width");
    img.width = w; img.channels = 5;
    CHECK(pc_extract_panel(&img, c, NULL, NULL, &pn) == PC_ERR_ARG, "channels");
    img.channels = 1; img.data = NULL;
    CHECK(pc_extract_panel(&img, c, NULL, NULL, &pn) == PC_ERR_ARG, "data");
    CHECK(pc_extract_panel(NULL, c, NULL, NULL, &pn) == PC_ERR_ARG, "img");
    CHECK(pc_extract_panel(&img, c, NULL, NULL, NULL) == PC_ERR_ARG, "out");
    free(g);
}

static int cancel_after(void *user, int stage, int done, int total)
{
    int *n = (int *)user;
    (void)stage; (void)done; (void)total;
    return --*n <= 0;
}

/* The progress callback can stop the call at each of its calls. */
TEST(progress_callback_cancels_at_every_call)
{
    int w, h, k, calls = 1000000, total, bad = 0;
    pc_point c;
    unsigned char *g = pct_small_panel(&w, &h, &c);
    pc_image img;
    pc_extract_params p;
    pc_panel pn;
    pct_falloc f;
    pc_allocator a;
    img.width = w; img.height = h; img.stride = w; img.channels = 1; img.data = g;
    memset(&p, 0, sizeof p);
    p.progress = cancel_after; p.progress_user = &calls;
    CHECK(pc_extract_panel(&img, c, &p, NULL, &pn) == PC_OK, "uncancelled");
    pc_panel_free(&pn);
    total = 1000000 - calls;
    for (k = 1; k <= total; k++) {
        pc_status s;
        calls = k;
        a = pct_falloc_make(&f, 0);
        s = pc_extract_panel(&img, c, &p, &a, &pn);
        if (s != PC_ERR_CANCELLED || pn.segments || f.live) bad++;
        if (s == PC_OK) pc_panel_free(&pn);
    }
    CHECK(total > 3, "%d progress calls", total);
    CHECK(bad == 0, "%d of %d cancellation points misbehaved", bad, total);
    NOTE("%d progress calls, each one cancels cleanly", total);
    free(g);
}

int main(void)
{
    RUN(textures_return_promptly_from_every_call);
    RUN(degenerate_shapes_return_promptly_from_every_call);
    RUN(panels_at_the_limits_return_promptly);
    RUN(flat_images_never_give_a_panel);
    RUN(bad_arguments_give_their_status);
    RUN(progress_callback_cancels_at_every_call);
    printf("%ld calls on adversarial input; slowest extraction %.2f s (%s), slowest kernel call %.2f s (%s); bound %.0f s\n",
           g_calls, g_worst_extract, g_worst_extract_name, g_worst_kernel, g_worst_kernel_name, PCT_CALL_BOUND_S);
    return TEST_SUMMARY();
}
