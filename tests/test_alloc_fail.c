/* test_alloc_fail.c - allocation failure injection. A counting allocator
   (tests/pct_synth.h) fails the N-th allocation, for every N from 1 to the
   number of allocations the call makes when nothing fails. Every call must
   return PC_ERR_NOMEM (or PC_OK when the refused allocation was optional),
   leave its outputs empty on failure, and give back every allocation (the
   allocator's live count returns to 0, and no foreign pointer is freed).
   Covered: pc_extract_panel (small synthetic panel, and the gen-line-block
   fixture whose dart exercises the dart path; grey and RGB input; single
   and persistent failures), pc_rough_contour, pc_gvf, pc_snake, the
   kernels with temporaries, pc_bezier_fit/sample, pc_panel_sample; resize:
   pc_panel_transform (similarity, mirroring affine, projective with and
   without curves), pc_warp_fit, pc_panel_warp (landmarks on and off the
   outline) and the body calls pc_body_render / pc_body_girth; the whole
   sheet (pc_find_panels, two panels). The writers
   allocate nothing (documented, and their section of panelcut.c is scanned
   for allocation calls); their analogue, a write callback failing at the
   N-th call, is swept for JSON, SVG and DXF. Then the block allocator
   (pc_extract_workspace_size) and the max_memory cap. The test prints how
   many failure points it covered. */
#define STB_IMAGE_IMPLEMENTATION
#include <stb_image.h>
#include "panelcut.h"
#include "pc_test.h"
#include "pct_synth.h"
#include <math.h>
#include <time.h>

static long g_points;      /* failure points covered, all sweeps */
static long g_ok_despite;  /* failure points where the call still succeeded */

/* ---- extraction sweep --------------------------------------------------- */
typedef struct ex_case {
    const char *name;
    pc_image img;
    pc_point click;
    pc_extract_params p;
} ex_case;

static int panel_empty(const pc_panel *pn)
{
    return !pn->segments && !pn->n_segments && !pn->darts && !pn->n_darts && !pn->boundary && !pn->n_boundary;
}

static void sweep_extract(const ex_case *c, int persistent)
{
    pct_falloc f;
    pc_allocator a = pct_falloc_make(&f, 0);
    pc_panel ref, pn;
    long total, k, nomem = 0, ok = 0, other = 0;
    pc_status s = pc_extract_panel(&c->img, c->click, &c->p, &a, &ref);
    CHECK(s == PC_OK, "%s reference: %s", c->name, pc_status_str(s));
    if (s != PC_OK) return;
    total = f.count;
    for (k = 1; k <= total; k++) {
        a = pct_falloc_make(&f, k);
        f.fail_from = persistent;
        s = pc_extract_panel(&c->img, c->click, &c->p, &a, &pn);
        if (s == PC_ERR_NOMEM) {
            nomem++;
            CHECK(panel_empty(&pn), "%s fail at %ld: outputs not empty", c->name, k);
        } else if (s == PC_OK) {
            ok++;
            CHECK(pn.n_segments > 0 && pn.n_boundary > 0, "%s fail at %ld: OK but empty", c->name, k);
            pc_panel_free(&pn);
        } else {
            other++;
            CHECK(0, "%s fail at %ld: status %s", c->name, k, pc_status_str(s));
        }
        CHECK(f.live == 0, "%s fail at %ld: %ld allocations leaked", c->name, k, f.live);
        CHECK(f.bad_free == 0, "%s fail at %ld: %ld foreign frees", c->name, k, f.bad_free);
    }
    NOTE("%-34s %s: %ld allocations, %ld failure points: %ld NOMEM, %ld OK, %ld other (%d segs, %d darts)",
         c->name, persistent ? "persistent" : "single    ", total, total, nomem, ok, other,
         ref.n_segments, ref.n_darts);
    g_points += total;
    g_ok_despite += ok;
    pc_panel_free(&ref);
    a = pct_falloc_make(&f, 0);
    (void)a;
}

static unsigned char *to_rgb(const unsigned char *g, int w, int h)
{
    unsigned char *p = (unsigned char *)malloc((size_t)w * h * 3);
    size_t i;
    for (i = 0; i < (size_t)w * h; i++) { p[3 * i] = g[i]; p[3 * i + 1] = g[i]; p[3 * i + 2] = (unsigned char)(g[i] / 2 + 100); }
    return p;
}

TEST(extraction_fails_cleanly_at_every_allocation_small_panel)
{
    int w, h;
    pc_point click;
    unsigned char *g = pct_small_panel(&w, &h, &click), *rgb = to_rgb(g, w, h);
    ex_case c;
    memset(&c, 0, sizeof c);
    c.name = "small panel (grey)";
    c.img.width = w; c.img.height = h; c.img.stride = w; c.img.channels = 1; c.img.data = g;
    c.click = click;
    sweep_extract(&c, 0);
    if (!pct_quick()) {   /* the plain build only: ~40% of the sweep's time under ASan */
        sweep_extract(&c, 1);
        c.name = "small panel (RGB)";
        c.img.stride = 3 * w; c.img.channels = 3; c.img.data = rgb;
        sweep_extract(&c, 0);
    }
    c.name = "small panel (no darts)";
    c.img.stride = w; c.img.channels = 1; c.img.data = g;
    c.p.no_darts = 1;
    sweep_extract(&c, 0);
    free(g);
    g = pct_small_panel_kind(&w, &h, &click, 1);
    c.name = "small cut piece (fill mode)";
    c.img.data = g;
    c.p.no_darts = 0;
    sweep_extract(&c, 0);
    c.name = "small cut piece (fill mode forced)";
    c.p.edge = PC_EDGE_FILL;
    sweep_extract(&c, 0);
    free(rgb);
    free(g);
}

TEST(extraction_fails_cleanly_at_every_allocation_fixture_with_dart)
{
    int w, h, ch;
    unsigned char *g = stbi_load(PCT_FIXTURES "gen-line-block.png", &w, &h, &ch, 1);
    ex_case c;
    if (pct_quick()) {   /* the synthetic panel covers the dart path; this is 18 s under ASan */
        NOTE("skipped under sanitizers / PCT_QUICK (the plain build runs it)");
        if (g) stbi_image_free(g);
        return;
    }
    CHECK(g != NULL, "gen-line-block.png");
    if (!g) return;
    memset(&c, 0, sizeof c);
    c.name = "gen-line-block (dart)";
    c.img.width = w; c.img.height = h; c.img.stride = w; c.img.channels = 1; c.img.data = g;
    c.click = pc_point_make(PC_R(44.60), PC_R(78.79));
    c.p.px_per_mm = PC_R(2.4);
    sweep_extract(&c, 0);
    stbi_image_free(g);
}

/* ---- generic sweep for calls whose outputs are caller buffers ---------- */
typedef pc_status (*call_fn)(const pc_allocator *a, pct_falloc *f, void *ctx);

/* Calls fn with the failure at every point; fn arms the allocator itself
   (f->fail_at is the point relative to the allocations fn makes after its
   own setup, see arm()). */
static void sweep_call(const char *name, call_fn fn, void *ctx, int allow_zero)
{
    pct_falloc f;
    pc_allocator a = pct_falloc_make(&f, 0);
    long total, k, nomem = 0, ok = 0;
    pc_status s = fn(&a, &f, ctx);
    CHECK(s == PC_OK, "%s reference: %s", name, pc_status_str(s));
    CHECK(f.live == 0, "%s reference leaked %ld", name, f.live);
    total = f.count - f.base;
    if (!allow_zero) CHECK(total > 0, "%s made no allocation", name);
    for (k = 1; k <= total; k++) {
        a = pct_falloc_make(&f, k);
        s = fn(&a, &f, ctx);
        if (s == PC_ERR_NOMEM) nomem++;
        else if (s == PC_OK) ok++;
        else CHECK(0, "%s fail at %ld: %s", name, k, pc_status_str(s));
        CHECK(f.live == 0, "%s fail at %ld: %ld leaked", name, k, f.live);
        CHECK(f.bad_free == 0, "%s fail at %ld: %ld foreign frees", name, k, f.bad_free);
    }
    NOTE("%-34s %ld failure points: %ld NOMEM, %ld OK", name, total, nomem, ok);
    g_points += total;
    g_ok_despite += ok;
}

/* Setup allocations made through the same allocator are not failed. */
static long disarm(pct_falloc *f) { long k = f->fail_at; f->fail_at = 0; return k; }
static void arm(pct_falloc *f, long k) { f->base = f->count; f->fail_at = k ? f->count + k : 0; }

typedef struct kctx {
    int w, h;
    unsigned char *src, *dst, *edges;
    uint16_t *src16, *dst16;
    pc_real sigma;
    int relative;
} kctx;

static pc_status k_gauss8(const pc_allocator *a, pct_falloc *f, void *v)
{
    kctx *c = (kctx *)v; (void)f;
    return pc_gaussian_u8(c->src, c->w, c->h, c->w, c->dst, c->w, c->sigma, a);
}
static pc_status k_gauss8_inplace(const pc_allocator *a, pct_falloc *f, void *v)
{
    kctx *c = (kctx *)v; (void)f;
    memcpy(c->dst, c->src, (size_t)c->w * c->h);
    return pc_gaussian_u8(c->dst, c->w, c->h, c->w, c->dst, c->w, c->sigma, a);
}
static pc_status k_gauss16(const pc_allocator *a, pct_falloc *f, void *v)
{
    kctx *c = (kctx *)v; (void)f;
    return pc_gaussian_u16(c->src16, c->w, c->h, c->w, c->dst16, c->w, c->sigma, a);
}
static pc_status k_gradblur(const pc_allocator *a, pct_falloc *f, void *v)
{
    kctx *c = (kctx *)v; (void)f;
    return pc_gradient_blurred(c->src, c->w, c->h, c->w, c->sigma, c->dst16, c->w, a);
}
static pc_status k_canny8(const pc_allocator *a, pct_falloc *f, void *v)
{
    kctx *c = (kctx *)v;
    pc_canny_params p;
    (void)f;
    memset(&p, 0, sizeof p);
    p.sigma = c->sigma; p.relative = c->relative; p.low = PC_RI(40); p.high = PC_RI(100);
    return pc_canny_u8(c->src, c->w, c->h, c->w, &p, c->edges, c->w, a);
}
static pc_status k_canny16(const pc_allocator *a, pct_falloc *f, void *v)
{
    kctx *c = (kctx *)v;
    pc_canny_params p;
    (void)f;
    memset(&p, 0, sizeof p);
    p.sigma = c->sigma; p.relative = c->relative; p.low = PC_RI(40); p.high = PC_RI(100);
    return pc_canny_u16(c->src16, c->w, c->h, c->w, &p, c->edges, c->w, a);
}
static pc_status k_harris(const pc_allocator *a, pct_falloc *f, void *v)
{
    kctx *c = (kctx *)v;
    pc_harris_params p;
    pc_corner out[64];
    int n = 0;
    (void)f;
    memset(&p, 0, sizeof p);
    p.sigma = c->sigma;
    return pc_harris(c->src, c->w, c->h, c->w, c->relative ? c->src : NULL, c->w, &p, out, 64, &n, a);
}
static pc_status k_hough(const pc_allocator *a, pct_falloc *f, void *v)
{
    kctx *c = (kctx *)v;
    pc_hough_params p;
    pc_line out[32];
    int n = 0;
    (void)f;
    memset(&p, 0, sizeof p);
    p.min_votes = 10;
    return pc_hough_lines(c->edges, c->w, c->h, c->w, NULL, 0, &p, out, 32, &n, a);
}

TEST(kernels_fail_cleanly_at_every_allocation)
{
    int w, h, i;
    pc_point click;
    kctx c;
    pc_canny_params cp;
    memset(&c, 0, sizeof c);
    c.src = pct_small_panel(&w, &h, &click);
    c.w = w; c.h = h;
    c.dst = (unsigned char *)malloc((size_t)w * h);
    c.edges = (unsigned char *)malloc((size_t)w * h);
    c.src16 = (uint16_t *)malloc((size_t)w * h * 2);
    c.dst16 = (uint16_t *)malloc((size_t)w * h * 2);
    for (i = 0; i < w * h; i++) c.src16[i] = (uint16_t)(c.src[i] * 4);
    memset(&cp, 0, sizeof cp);
    cp.low = PC_RI(40); cp.high = PC_RI(100);
    pc_canny_u8(c.src, w, h, w, &cp, c.edges, w, NULL);

    c.sigma = PC_RQ(3, 2);
    sweep_call("pc_gaussian_u8 sigma 1.5", k_gauss8, &c, 1);
    sweep_call("pc_gaussian_u16 sigma 1.5", k_gauss16, &c, 1);
    sweep_call("pc_gaussian_u8 sigma 1.5 in place", k_gauss8_inplace, &c, 1);
    c.sigma = PC_RI(12);
    sweep_call("pc_gaussian_u8 sigma 12", k_gauss8, &c, 0);
    sweep_call("pc_gaussian_u16 sigma 12", k_gauss16, &c, 0);
    sweep_call("pc_gaussian_u8 sigma 12 in place", k_gauss8_inplace, &c, 0);
    c.sigma = PC_RI(2);
    sweep_call("pc_gradient_blurred sigma 2", k_gradblur, &c, 0);
    c.sigma = PC_RI(20);
    sweep_call("pc_gradient_blurred sigma 20", k_gradblur, &c, 0);
    c.sigma = 0; c.relative = 0;
    sweep_call("pc_canny_u8 absolute", k_canny8, &c, 1);
    sweep_call("pc_canny_u16 absolute", k_canny16, &c, 1);
    c.sigma = PC_RI(2); c.relative = 1;
    sweep_call("pc_canny_u8 relative sigma 2", k_canny8, &c, 0);
    sweep_call("pc_canny_u16 relative sigma 2", k_canny16, &c, 0);
    c.sigma = PC_RI(6);
    sweep_call("pc_canny_u8 relative sigma 6", k_canny8, &c, 0);
    c.sigma = 0; c.relative = 0;
    sweep_call("pc_harris", k_harris, &c, 1);
    c.sigma = PC_RI(5); c.relative = 1;
    sweep_call("pc_harris sigma 5, mask", k_harris, &c, 1);
    sweep_call("pc_hough_lines", k_hough, &c, 1);
    free(c.src); free(c.dst); free(c.edges); free(c.src16); free(c.dst16);
}

/* ---- stages ------------------------------------------------------------- */
typedef struct sctx { const unsigned char *g; int w, h; pc_point click; } sctx;

static pc_status s_rough(const pc_allocator *a, pct_falloc *f, void *v)
{
    sctx *c = (sctx *)v;
    pc_contour ct;
    pc_status s;
    (void)f;
    s = pc_rough_contour(c->g, c->w, c->h, c->w, c->click, NULL, a, &ct, NULL);
    if (s != PC_OK) { if (ct.pts || ct.n) return PC_ERR_ARG; return s; }
    pc_contour_free(&ct);
    return s;
}

static pc_status s_gvf(const pc_allocator *a, pct_falloc *f, void *v)
{
    sctx *c = (sctx *)v;
    size_t n = (size_t)c->w * c->h, i;
    pc_real *fm = (pc_real *)malloc(n * sizeof *fm), *u = (pc_real *)malloc(n * sizeof *u),
            *vv = (pc_real *)malloc(n * sizeof *vv);
    pc_status s;
    (void)f;
    for (i = 0; i < n; i++) fm[i] = c->g[i] < 128 ? PC_RI(1) : 0;
    s = pc_gvf(fm, c->w, c->h, PC_RQ(1, 5), 10, u, vv, a, NULL, NULL);
    free(fm); free(u); free(vv);
    return s;
}

/* pc_snake moves a contour made by pc_rough_contour (whose points carry
   panelcut's allocation header) in a GVF field; the contour stays the
   caller's on failure. */
static pc_status s_snake(const pc_allocator *a, pct_falloc *f, void *v)
{
    sctx *c = (sctx *)v;
    size_t n = (size_t)c->w * c->h, i;
    pc_real *fm = (pc_real *)malloc(n * sizeof *fm), *u = (pc_real *)malloc(n * sizeof *u),
            *vv = (pc_real *)malloc(n * sizeof *vv);
    pc_contour ct;
    pc_snake_params sp;
    pc_status s;
    int it;
    pc_real mo;
    long k = disarm(f);
    for (i = 0; i < n; i++) fm[i] = c->g[i] < 128 ? PC_RI(1) : 0;
    s = pc_gvf(fm, c->w, c->h, PC_RQ(1, 5), 10, u, vv, NULL, NULL, NULL);
    if (s == PC_OK) s = pc_rough_contour(c->g, c->w, c->h, c->w, c->click, NULL, a, &ct, NULL);
    if (s != PC_OK) { free(fm); free(u); free(vv); return PC_ERR_ARG; }
    arm(f, k);
    memset(&sp, 0, sizeof sp);
    sp.iterations = 20;
    s = pc_snake(&ct, u, vv, c->w, c->h, 0, 0, &sp, &it, &mo);
    f->fail_at = 0;
    if (s == PC_OK && ct.n < 8) s = PC_ERR_ARG;
    pc_contour_free(&ct);
    free(fm); free(u); free(vv);
    return s;
}

/* The later stages on the rough contour and levels of pc_rough_contour:
   pc_edge_map over the GVF region, pc_refine_boundary and pc_find_darts
   (which rewrite the contour through its allocator: on failure it stays
   a contour that pc_contour_free frees, and the dart set stays empty). */
static pc_status s_later(const pc_allocator *a, pct_falloc *f, void *v)
{
    sctx *c = (sctx *)v;
    pc_contour ct;
    pc_extract_diag d;
    pc_dart_set ds;
    pc_real *fm;
    pc_status s;
    long k = disarm(f);
    s = pc_rough_contour(c->g, c->w, c->h, c->w, c->click, NULL, a, &ct, &d);
    if (s != PC_OK) return PC_ERR_ARG;
    fm = (pc_real *)malloc(sizeof *fm * (size_t)d.region_w * (size_t)d.region_h);
    arm(f, k);
    s = pc_edge_map(c->g, c->w, c->h, c->w, &d, d.region_x, d.region_y, d.region_w, d.region_h, a, fm);
    if (s == PC_OK) s = pc_refine_boundary(c->g, c->w, c->h, c->w, &d, &ct, NULL);
    if (s == PC_OK) {
        s = pc_find_darts(c->g, c->w, c->h, c->w, &d, NULL, &ct, &ds);
        if (s != PC_OK && (ds.darts || ds.breaks || ds.notches || ds.n_breaks)) s = PC_ERR_ARG;
        if (s == PC_OK && ds.n_darts != 1) s = PC_ERR_ARG;
        pc_dart_set_free(&ds);
    }
    f->fail_at = 0;
    pc_contour_free(&ct);
    free(fm);
    return s;
}

static pc_status s_bezier(const pc_allocator *a, pct_falloc *f, void *v)
{
    pc_point pts[200];
    int i, brk[2] = {0, 100}, ns = 0, np = 0;
    pc_bezier *segs = NULL;
    pc_point *sp = NULL;
    pc_status s;
    (void)v; (void)f;
    for (i = 0; i < 200; i++) {   /* a D: a straight side, then a wavy half circle */
        if (i < 100) { pts[i].x = 0; pts[i].y = PC_RI(i); }
        else {
            double t = 3.14159265358979 * (i - 100) / 100.0, r = 50 + 3 * sin(6 * t);
            pts[i].x = PC_R(r * sin(t));
            pts[i].y = PC_R(50 + r * cos(t));
        }
    }
    s = pc_bezier_fit(pts, 200, brk, 2, PC_RQ(1, 4), a, &segs, &ns, NULL);
    if (s != PC_OK) { if (segs) return PC_ERR_ARG; return s; }
    s = pc_bezier_sample(segs, ns, PC_RQ(1, 2), a, &sp, &np);
    if (s != PC_OK && sp) s = PC_ERR_ARG;
    pc_free(a, sp);
    pc_free(a, segs);
    return s;
}

static pc_status s_panel_sample(const pc_allocator *a, pct_falloc *f, void *v)
{
    const pc_panel *pn = (const pc_panel *)v;
    pc_point *sp = NULL;
    int n = 0;
    pc_status s;
    (void)f;
    s = pc_panel_sample(pn, PC_RQ(1, 3), a, &sp, &n);
    if (s != PC_OK && (sp || n)) return PC_ERR_ARG;
    pc_free(a, sp);
    return s;
}

TEST(stages_fail_cleanly_at_every_allocation)
{
    sctx c;
    pc_panel pn;
    pc_image img;
    unsigned char *g = pct_small_panel(&c.w, &c.h, &c.click);
    c.g = g;
    sweep_call("pc_rough_contour", s_rough, &c, 0);
    sweep_call("pc_gvf", s_gvf, &c, 0);
    sweep_call("pc_snake", s_snake, &c, 0);
    sweep_call("pc_edge_map, refine, find_darts", s_later, &c, 0);
    sweep_call("pc_bezier_fit + pc_bezier_sample", s_bezier, NULL, 0);
    img.width = c.w; img.height = c.h; img.stride = c.w; img.channels = 1; img.data = g;
    CHECK(pc_extract_panel(&img, c.click, NULL, NULL, &pn) == PC_OK, "extract");
    sweep_call("pc_panel_sample", s_panel_sample, &pn, 0);
    pc_panel_free(&pn);
    free(g);
}

/* ---- resize: panel transforms, landmark warps, bodies ------------------ */
/* The panel maps of `panelcut resize` (pc_panel_transform for --tape and the
   similarity / affine / projective --pairs models, pc_panel_warp for
   --model warp, pc_warp_fit underneath) and the body calls that give its
   target tape (pc_body_render, pc_body_girth). On failure the output panel
   must hold no array (nothing for pc_panel_free to free); a call that still
   succeeds must give the reference result exactly. */
#ifdef PANELCUT_FIXED
#define AF_R2D(v) ((double)(v) / 65536.0)
#else
#define AF_R2D(v) ((double)(v))
#endif

typedef struct rctx {
    const pc_panel *in;
    pc_transform t;
    const pc_point *src, *dst;
    int n;
    pc_panel ref;       /* the reference output (first, unfailed call) */
    int have_ref;
    long mismatch;      /* OK results that differ from the reference */
} rctx;

static int panel_same(const pc_panel *x, const pc_panel *y)
{
    return x->n_segments == y->n_segments && x->n_boundary == y->n_boundary && x->n_darts == y->n_darts &&
           (!x->n_segments || !memcmp(x->segments, y->segments, sizeof *x->segments * (size_t)x->n_segments)) &&
           (!x->n_boundary || !memcmp(x->boundary, y->boundary, sizeof *x->boundary * (size_t)x->n_boundary)) &&
           (!x->n_darts || !memcmp(x->darts, y->darts, sizeof *x->darts * (size_t)x->n_darts));
}

/* a malloc'd copy of p's arrays (outside the counting allocator) */
static void *dup_arr(const void *p, size_t n)
{
    void *q = n ? malloc(n) : NULL;
    if (q) memcpy(q, p, n);
    return q;
}
static void ref_free(pc_panel *r)
{
    free(r->segments); free(r->boundary); free(r->darts);
    memset(r, 0, sizeof *r);
}

/* common tail: empty on failure (as pc_panel_free leaves a panel: no arrays,
   zero counts), equal to the reference on success */
static pc_status r_finish(rctx *c, pc_status s, pc_panel *out)
{
    if (s != PC_OK) return panel_empty(out) ? s : PC_ERR_ARG;
    if (out->n_segments <= 0 || out->n_boundary <= 0) { pc_panel_free(out); return PC_ERR_ARG; }
    if (!c->have_ref) {
        c->ref = *out;
        c->ref.segments = (pc_bezier *)dup_arr(out->segments, sizeof *out->segments * (size_t)out->n_segments);
        c->ref.boundary = (pc_point *)dup_arr(out->boundary, sizeof *out->boundary * (size_t)out->n_boundary);
        c->ref.darts = (pc_dart *)dup_arr(out->darts, sizeof *out->darts * (size_t)out->n_darts);
        c->have_ref = 1;
    } else if (!panel_same(out, &c->ref)) c->mismatch++;
    pc_panel_free(out);
    return s;
}

static pc_status r_transform(const pc_allocator *a, pct_falloc *f, void *v)
{
    rctx *c = (rctx *)v;
    pc_panel out;
    (void)f;
    return r_finish(c, pc_panel_transform(c->in, &c->t, 0, a, &out), &out);
}

static pc_status r_panel_warp(const pc_allocator *a, pct_falloc *f, void *v)
{
    rctx *c = (rctx *)v;
    pc_panel out;
    (void)f;
    return r_finish(c, pc_panel_warp(c->in, c->src, c->dst, c->n, 0, a, &out), &out);
}

static pc_status r_warp_fit(const pc_allocator *a, pct_falloc *f, void *v)
{
    rctx *c = (rctx *)v;
    pc_warp w;
    pc_status s;
    (void)f;
    s = pc_warp_fit(c->src, c->dst, c->n, a, &w);
    if (s != PC_OK) return (!w.c && !w.wx && !w.wy && !w.n) ? s : PC_ERR_ARG;
    if (w.n != c->n) s = PC_ERR_ARG;
    pc_warp_free(&w);
    return s;
}

/* One sweep of a resize call; the reference result is freed here, and the
   results at failure points that still succeeded must equal it. */
static void sweep_resize(const char *name, call_fn fn, rctx *c)
{
    c->have_ref = 0;
    c->mismatch = 0;
    sweep_call(name, fn, c, 0);
    CHECK(c->mismatch == 0, "%s: %ld successful calls differ from the reference", name, c->mismatch);
    CHECK(c->have_ref, "%s: no reference result", name);
    if (c->have_ref) ref_free(&c->ref);
    c->have_ref = 0;
}

/* an axis-aligned box, x -100..100, y 0..200, z -50..50 mm: 8 vertices,
   12 triangles; its girth at any height between is 2 * (200 + 100) mm */
static const int32_t body_tris[36] = {
    0, 1, 2, 0, 2, 3,   4, 6, 5, 4, 7, 6,   0, 4, 5, 0, 5, 1,
    1, 5, 6, 1, 6, 2,   2, 6, 7, 2, 7, 3,   3, 7, 4, 3, 4, 0 };
typedef struct bctx { pc_real verts[24]; pc_body_view view; double girth; } bctx;

static pc_status b_render(const pc_allocator *a, pct_falloc *f, void *v)
{
    bctx *c = (bctx *)v;
    unsigned char *px = NULL;
    int w = 0, h = 0;
    pc_body_map map;
    pc_status s;
    (void)f;
    s = pc_body_render(c->verts, 8, body_tris, 12, c->view, PC_RQ(1, 2), 4, a, &px, &w, &h, &map);
    if (s != PC_OK) return px ? PC_ERR_ARG : s;
    /* front: 200 x 200 mm at 0.5 px/mm + 2 x 4 px; side: 100 x 200 mm */
    if (w < (c->view == PC_VIEW_FRONT ? 100 : 50) || h < 100 || px[(size_t)(h / 2) * w + w / 2] != PC_BODY_INK)
        s = PC_ERR_ARG;
    pc_free(a, px);
    return s;
}

static pc_status b_girth(const pc_allocator *a, pct_falloc *f, void *v)
{
    bctx *c = (bctx *)v;
    pc_body_slice sl;
    pc_status s;
    (void)f;
    s = pc_body_girth(c->verts, 8, body_tris, 12, PC_RI(100), a, &sl);
    if (s == PC_OK) c->girth = AF_R2D(sl.girth);
    return s;
}

TEST(resize_fails_cleanly_at_every_allocation)
{
    int w, h, i;
    pc_point click;
    unsigned char *g = pct_small_panel(&w, &h, &click);
    pc_image img;
    pc_panel pn, bare;
    rctx c;
    bctx b;
    /* corners of the block outline in pct_small_xy, and where they go */
    pc_point corners[4], moved[4], off[5], off_to[5];
    pc_point s3[3], d3[3];
    img.width = w; img.height = h; img.stride = w; img.channels = 1; img.data = g;
    CHECK(pc_extract_panel(&img, click, NULL, NULL, &pn) == PC_OK, "extract");
    CHECK(pn.n_darts >= 1, "the small panel has its dart (%d)", pn.n_darts);
    memset(&c, 0, sizeof c);
    c.in = &pn;

    CHECK(pc_transform_similarity_2pt(pc_point_make(PC_RI(12), PC_RI(148)), pc_point_make(PC_RI(148), PC_RI(148)),
                                      pc_point_make(PC_RI(20), PC_RI(180)), pc_point_make(PC_RI(180), PC_RI(170)),
                                      &c.t) == PC_OK, "similarity");
    sweep_resize("pc_panel_transform similarity", r_transform, &c);

    /* an affine map that mirrors: segments and boundary are reversed */
    s3[0] = pc_point_make(PC_RI(12), PC_RI(12)); d3[0] = pc_point_make(PC_RI(150), PC_RI(10));
    s3[1] = pc_point_make(PC_RI(148), PC_RI(12)); d3[1] = pc_point_make(PC_RI(10), PC_RI(14));
    s3[2] = pc_point_make(PC_RI(12), PC_RI(148)); d3[2] = pc_point_make(PC_RI(152), PC_RI(160));
    {
        int refl = 0;
        CHECK(pc_transform_affine_3pt(s3, d3, &c.t, &refl) == PC_OK && refl == 1, "affine (reflects %d)", refl);
    }
    sweep_resize("pc_panel_transform affine, mirror", r_transform, &c);

    corners[0] = pc_point_make(PC_RI(12), PC_RI(12));   moved[0] = pc_point_make(PC_RI(20), PC_RI(15));
    corners[1] = pc_point_make(PC_RI(148), PC_RI(12));  moved[1] = pc_point_make(PC_RI(150), PC_RI(10));
    corners[2] = pc_point_make(PC_RI(148), PC_RI(148)); moved[2] = pc_point_make(PC_RI(160), PC_RI(165));
    corners[3] = pc_point_make(PC_RI(12), PC_RI(148));  moved[3] = pc_point_make(PC_RI(8), PC_RI(150));
    CHECK(pc_transform_fit_projective(corners, moved, 4, &c.t, NULL, NULL) == PC_OK, "projective");
    sweep_resize("pc_panel_transform projective", r_transform, &c);
    bare = pn;            /* boundary only: the refit starts from it */
    bare.segments = NULL; bare.n_segments = 0;
    c.in = &bare;
    sweep_resize("pc_panel_transform projective, bare", r_transform, &c);
    c.in = &pn;

    /* warps: 4 landmarks on the outline (arcs + spline), 2 on it (arcs
       only), 5 off it (spline only) */
    c.src = corners; c.dst = moved; c.n = 4;
    sweep_call("pc_warp_fit 4 landmarks", r_warp_fit, &c, 0);
    sweep_resize("pc_panel_warp 4 on the outline", r_panel_warp, &c);
    c.n = 2;
    sweep_resize("pc_panel_warp 2 on the outline", r_panel_warp, &c);
    for (i = 0; i < 5; i++) {
        off[i] = pc_point_make(PC_RI(40 + 20 * i), PC_RI(50 + 15 * (i % 3)));
        off_to[i] = pc_point_make(PC_RI(42 + 21 * i), PC_RI(48 + 16 * (i % 3)));
    }
    c.src = off; c.dst = off_to; c.n = 5;
    sweep_resize("pc_panel_warp 5 off the outline", r_panel_warp, &c);

    memset(&b, 0, sizeof b);
    for (i = 0; i < 8; i++) {
        b.verts[3 * i] = PC_RI((i & 1) ^ ((i >> 1) & 1) ? 100 : -100);
        b.verts[3 * i + 1] = PC_RI(i & 4 ? 200 : 0);
        b.verts[3 * i + 2] = PC_RI(i & 2 ? 50 : -50);
    }
    b.view = PC_VIEW_FRONT;
    sweep_call("pc_body_render front", b_render, &b, 0);
    b.view = PC_VIEW_SIDE;
    sweep_call("pc_body_render side", b_render, &b, 0);
    sweep_call("pc_body_girth", b_girth, &b, 0);
    CHECK(fabs(b.girth - 600) < 0.5, "box girth %.3f mm, want 600", b.girth);
    pc_panel_free(&pn);
    free(g);
}

/* ---- whole sheet: pc_find_panels on two small panels side by side ----- */
typedef struct shctx { pc_image img; int want; } shctx;

static pc_status s_sheet(const pc_allocator *a, pct_falloc *f, void *v)
{
    shctx *c = (shctx *)v;
    pc_sheet_params p;
    pc_sheet_result info;
    pc_panel *pans = NULL;
    int n = -1;
    pc_status s;
    (void)f;
    memset(&p, 0, sizeof p);
    memset(&info, 0, sizeof info);
    s = pc_find_panels(&c->img, &p, a, &pans, &n, &info);
    if (s != PC_OK) return (pans || n > 0 || info.boxes) ? PC_ERR_ARG : s;
    if (n != c->want || !info.boxes) s = PC_ERR_ARG;
    pc_sheet_free(pans, n, &info);
    return s;
}

TEST(sheet_fails_cleanly_at_every_allocation)
{
    int w, h, x, y;
    pc_point click;
    unsigned char *one = pct_small_panel(&w, &h, &click), *two = pct_canvas(2 * w, h, 240);
    shctx c;
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) two[(size_t)y * 2 * w + x] = two[(size_t)y * 2 * w + w + x] = one[(size_t)y * w + x];
    memset(&c, 0, sizeof c);
    c.img.width = 2 * w; c.img.height = h; c.img.stride = 2 * w; c.img.channels = 1; c.img.data = two;
    c.want = 2;
    sweep_call("pc_find_panels (2 panels)", s_sheet, &c, 0);
    free(one);
    free(two);
}

/* The writers take no allocator; their section of panelcut.c (between the
   WRITERS-BEGIN and WRITERS-END markers) must not allocate either, so the
   write-failure sweep below is their whole failure surface. */
TEST(writers_section_makes_no_allocation)
{
    FILE *fp = fopen("panelcut.c", "rb");
    char line[4096];
    int in = 0, seen_begin = 0, seen_end = 0, lines = 0, bad = 0, k;
    static const char *const spell[] = { "malloc(", "calloc(", "realloc(", "PANELCUT_MALLOC", "pc__alloc",
                                         "pc__mem_make", "->alloc(", ".alloc(" };
    CHECK(fp != NULL, "panelcut.c (tests run from the repository root)");
    if (!fp) return;
    while (fgets(line, sizeof line, fp)) {
        if (strstr(line, "==== WRITERS-BEGIN")) { in = 1; seen_begin = 1; continue; }
        if (strstr(line, "==== WRITERS-END")) { in = 0; seen_end = 1; continue; }
        if (!in) continue;
        lines++;
        for (k = 0; k < (int)(sizeof spell / sizeof *spell); k++)
            if (strstr(line, spell[k])) { bad++; NOTE("allocation in the writers: %s", line); }
    }
    fclose(fp);
    CHECK(seen_begin && seen_end && lines > 100, "writers section found (%d lines)", lines);
    CHECK(bad == 0, "%d allocating lines in the writers", bad);
    NOTE("writers section: %d lines of panelcut.c, no allocation", lines);
}

/* ---- writers: no allocation; a write failure at every call ------------- */
/* which: 0/2 JSON (px, px_per_mm), 1/3 SVG (px, mm), 4/5 DXF (px, mm) */
static pc_status write_which(int which, const pc_sheet_info *sh, const pc_panel *pn, pct_buf *b)
{
    if (which >= 4) return pc_write_dxf(sh, pn, 2, pct_buf_write, b);
    return which & 1 ? pc_write_svg(sh, pn, 2, pct_buf_write, b) : pc_write_json(sh, pn, 2, pct_buf_write, b);
}

TEST(writers_stop_at_every_write_failure)
{
    int w, h, which;
    pc_point click;
    unsigned char *g = pct_small_panel(&w, &h, &click);
    pc_image img;
    pc_panel pn[2];
    pc_sheet_info sh;
    img.width = w; img.height = h; img.stride = w; img.channels = 1; img.data = g;
    CHECK(pc_extract_panel(&img, click, NULL, NULL, &pn[0]) == PC_OK, "extract");
    pn[1] = pn[0];
    pn[1].n_segments = 0;   /* a panel with only its boundary */
    sh.width = w; sh.height = h; sh.px_per_mm = 0;
    for (which = 0; which < 6; which++) {
        pct_buf b;
        long total, k, bad = 0;
        pc_status s;
        sh.px_per_mm = (which >= 4 ? which & 1 : which & 2) ? PC_R(2.4) : 0;
        memset(&b, 0, sizeof b);
        s = write_which(which, &sh, pn, &b);
        CHECK(s == PC_OK, "reference %s", pc_status_str(s));
        total = b.calls;
        pct_buf_free(&b);
        for (k = 1; k <= total; k++) {
            memset(&b, 0, sizeof b);
            b.fail_at = k;
            s = write_which(which, &sh, pn, &b);
            if (s != PC_ERR_WRITE || b.calls != k) bad++;
            pct_buf_free(&b);
        }
        CHECK(bad == 0, "%ld of %ld failure points misbehaved", bad, total);
        NOTE("%-34s %ld write-failure points, PC_ERR_WRITE and no write after at each",
             which >= 4 ? (which & 1 ? "pc_write_dxf (mm)" : "pc_write_dxf (px)")
             : which & 1 ? (which & 2 ? "pc_write_svg (mm)" : "pc_write_svg (px)")
                         : (which & 2 ? "pc_write_json (px_per_mm)" : "pc_write_json"), total);
        g_points += total;
    }
    pc_panel_free(&pn[0]);
    free(g);
}

/* ---- block allocator and memory cap ------------------------------------ */
static void block_case(const char *name, const pc_image *img, pc_point click, const pc_extract_params *p,
                       int steps)
{
    size_t ws = 0, peak, sz;
    pc_block_allocator b;
    pc_allocator a;
    pc_panel pn;
    pc_status s;
    unsigned char *block;
    int i, ok = 0, nomem = 0, left = 0;
    CHECK(pc_extract_workspace_size(img->width, img->height, p, &ws) == PC_OK, "workspace size");
    block = (unsigned char *)malloc(ws);
    a = pc_block_allocator_init(&b, block, ws);
    s = pc_extract_panel(img, click, p, &a, &pn);
    CHECK(s == PC_OK, "%s in a block of %zu: %s", name, ws, pc_status_str(s));
    CHECK(b.peak <= ws, "peak %zu > block %zu", b.peak, ws);
    peak = b.peak;
    NOTE("%-34s workspace %zu bytes, peak used %zu (%.0f%%)", name, ws, peak, 100.0 * (double)peak / (double)ws);
    if (s == PC_OK) pc_panel_free(&pn);
    /* smaller blocks: NOMEM, outputs empty, nothing past the block's end
       (the block is the end of a heap allocation, so ASan sees an overrun).
       A bump allocator only reclaims stack-ordered frees, so after a failure
       the block may still count some bytes as used: it is re-initialised
       for the next call, as the header's usage implies (noted, not a leak). */
    for (i = 1; i <= steps; i++) {
        sz = peak - peak * (size_t)i / (size_t)steps;
        if (i == 1) sz = peak - 1;
        a = pc_block_allocator_init(&b, block + ((ws - sz) & ~(size_t)15), sz);
        s = pc_extract_panel(img, click, p, &a, &pn);
        if (s == PC_OK) { ok++; pc_panel_free(&pn); }
        else if (s == PC_ERR_NOMEM) { nomem++; if (b.used != 0) left++; CHECK(panel_empty(&pn), "outputs"); }
        else { CHECK(0, "block %zu: %s", sz, pc_status_str(s)); }
        CHECK(b.peak <= sz, "block %zu: peak %zu", sz, b.peak);
    }
    CHECK(ok == 0, "%d smaller blocks still worked (peak not the peak?)", ok);
    NOTE("%-34s %d smaller blocks: %d NOMEM, %d OK (%d left bytes marked used)", name, steps, nomem, ok, left);
    a = pc_block_allocator_init(&b, block, ws);
    s = pc_extract_panel(img, click, p, &a, &pn);
    CHECK(s == PC_OK, "re-initialised block: %s", pc_status_str(s));
    if (s == PC_OK) pc_panel_free(&pn);
    g_points += steps;
    free(block);
}

TEST(extraction_runs_in_a_block_of_the_stated_size_and_fails_cleanly_in_a_smaller_one)
{
    int w, h, ch;
    pc_point click;
    unsigned char *g = pct_small_panel(&w, &h, &click), *rgb = to_rgb(g, w, h), *fx;
    pc_image img;
    pc_extract_params p;
    img.width = w; img.height = h; img.stride = w; img.channels = 1; img.data = g;
    memset(&p, 0, sizeof p);
    block_case("small panel", &img, click, &p, 64);
    img.stride = 3 * w; img.channels = 3; img.data = rgb;
    block_case("small panel RGB", &img, click, &p, 64);
    fx = pct_quick() ? NULL : stbi_load(PCT_FIXTURES "gen-line-block.png", &w, &h, &ch, 1);
    CHECK(fx != NULL || pct_quick(), "fixture");
    if (fx) {
        img.width = w; img.height = h; img.stride = w; img.channels = 1; img.data = fx;
        p.px_per_mm = PC_R(2.4);
        block_case("gen-line-block", &img, pc_point_make(PC_R(44.60), PC_R(78.79)), &p, 8);
        stbi_image_free(fx);
    }
    free(rgb);
    free(g);
}

TEST(max_memory_caps_the_working_memory_with_nomem)
{
    int w, h, i, ok = 0, nomem = 0, over = 0;
    pc_point click;
    unsigned char *g = pct_small_panel(&w, &h, &click);
    pc_image img;
    pc_extract_params p;
    pc_panel pn;
    pct_falloc f;
    pc_allocator a;
    pc_status s;
    size_t peak;
    img.width = w; img.height = h; img.stride = w; img.channels = 1; img.data = g;
    memset(&p, 0, sizeof p);
    a = pct_falloc_make(&f, 0);
    s = pc_extract_panel(&img, click, &p, &a, &pn);
    CHECK(s == PC_OK, "reference");
    peak = pn.diag.peak_memory;
    NOTE("uncapped: diag.peak_memory %zu, allocator peak %zu bytes", peak, f.peak_bytes);
    if (s == PC_OK) pc_panel_free(&pn);
    p.max_memory = 1;
    s = pc_extract_panel(&img, click, &p, NULL, &pn);
    CHECK(s == PC_ERR_NOMEM, "cap 1 byte: %s", pc_status_str(s));
    CHECK(panel_empty(&pn), "outputs");
    p.max_memory = peak;
    a = pct_falloc_make(&f, 0);
    s = pc_extract_panel(&img, click, &p, &a, &pn);
    CHECK(s == PC_OK, "cap = peak %zu: %s", peak, pc_status_str(s));
    if (s == PC_OK) pc_panel_free(&pn);
    /* everything the call allocates, temporaries of the kernels it calls
       included, stays within the cap */
    CHECK(f.peak_bytes <= peak, "cap %zu: the allocator saw a peak of %zu bytes", peak, f.peak_bytes);
    for (i = 0; i <= 64; i++) {
        p.max_memory = 1 + peak * (size_t)i / 64 + (i == 64 ? 0 : 0);
        if (i == 64) p.max_memory = peak - 1;
        a = pct_falloc_make(&f, 0);
        s = pc_extract_panel(&img, click, &p, &a, &pn);
        if (s == PC_OK) { ok++; pc_panel_free(&pn); }
        else if (s == PC_ERR_NOMEM || s == PC_ERR_SIZE) { nomem++; CHECK(panel_empty(&pn), "outputs"); }
        else CHECK(0, "cap %zu: %s", p.max_memory, pc_status_str(s));
        if (f.peak_bytes > p.max_memory) over++;
        CHECK(f.live == 0, "cap %zu: %ld leaked", p.max_memory, f.live);
    }
    CHECK(ok == 0, "%d caps below the peak succeeded", ok);
    NOTE("65 caps below the peak: %d NOMEM/SIZE, %d OK; %d calls allocated past their cap "
         "(allocator-level peak above max_memory)", nomem, ok, over);
    g_points += 65;
    free(g);
}

#define TRUN(name) do { clock_t t0_ = clock(); RUN(name); \
    printf("    (%.1f s cpu)\n", (double)(clock() - t0_) / CLOCKS_PER_SEC); } while (0)

int main(void)
{
    TRUN(extraction_fails_cleanly_at_every_allocation_small_panel);
    TRUN(extraction_fails_cleanly_at_every_allocation_fixture_with_dart);
    TRUN(kernels_fail_cleanly_at_every_allocation);
    TRUN(stages_fail_cleanly_at_every_allocation);
    TRUN(resize_fails_cleanly_at_every_allocation);
    TRUN(sheet_fails_cleanly_at_every_allocation);
    TRUN(writers_section_makes_no_allocation);
    TRUN(writers_stop_at_every_write_failure);
    TRUN(extraction_runs_in_a_block_of_the_stated_size_and_fails_cleanly_in_a_smaller_one);
    TRUN(max_memory_caps_the_working_memory_with_nomem);
    printf("failure points covered: %ld (%ld of them succeeded without the refused allocation)\n",
           g_points, g_ok_despite);
    return TEST_SUMMARY();
}
