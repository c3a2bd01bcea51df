/* panelcut.c - the whole implementation of panelcut.h. See the header for
   the API, the conventions and the license.

   Sections (grep for "==== "), in pipeline order:
     ==== common          status strings, allocators, checked sizes, reals
     ==== grey            pc_grey
     ==== gaussian        pc_gaussian_*
     ==== gradient        pc_gradient, pc_gradient_blurred
     ==== canny           pc_canny_*
     ==== harris          pc_harris*
     ==== hough           pc_hough_lines
     ==== nearest edge    pc_nearest_edge
     ==== trace           pc_trace_boundary, pc_rough_contour
     ==== gvf             pc_gvf
     ==== snake           pc_snake
     ==== refine          sub-pixel boundary refinement
     ==== darts           pc_find_darts
     ==== bezier          pc_bezier_fit
     ==== panel           pc_extract_panel, pc_panel_*
     ==== writers         pc_write_json, pc_write_svg
*/
#include "panelcut.h"

#include <string.h>
#include <limits.h>

#if !defined(PANELCUT_MALLOC) || !defined(PANELCUT_FREE)
#include <stdlib.h>
#endif
#ifndef PANELCUT_MALLOC
#define PANELCUT_MALLOC(n) malloc(n)
#endif
#ifndef PANELCUT_FREE
#define PANELCUT_FREE(p) free(p)
#endif
#ifndef PANELCUT_FIXED
#include <math.h>
#endif

/* ==== common ============================================================= */

PCDEF const char *pc_status_str(pc_status s)
{
    switch (s) {
    case PC_OK: return "ok";
    case PC_ERR_ARG: return "invalid argument (NULL pointer or malformed value)";
    case PC_ERR_NOMEM: return "out of memory (allocator failed or memory cap reached)";
    case PC_ERR_SIZE: return "size out of range or overflowing";
    case PC_ERR_RANGE: return "parameter out of range";
    case PC_ERR_CANCELLED: return "cancelled by the progress callback";
    case PC_ERR_OUTSIDE: return "point outside the image";
    case PC_ERR_NO_EDGE: return "no edge near the click";
    case PC_ERR_OPEN_TRACE: return "boundary trace did not close around a panel";
    case PC_ERR_BORDER: return "panel runs along or off the image border";
    case PC_ERR_FLAT: return "image has no contrast";
    case PC_ERR_DEGENERATE: return "degenerate geometry";
    case PC_ERR_SINGULAR: return "singular system";
    case PC_ERR_WRITE: return "write callback failed";
    case PC_ERR_PARSE: return "malformed input";
    case PC_ERR_LIMIT: return "work limit reached";
    case PC_STATUS_COUNT: break;
    }
    return "unknown status";
}

#ifndef PANELCUT_FIXED
PCDEF pc_real pc_r_sqrt(pc_real a) { return a > 0.0f ? sqrtf(a) : 0.0f; }
#endif

static void *pc__default_alloc(void *user, size_t n) { (void)user; return PANELCUT_MALLOC(n); }
static void pc__default_free(void *user, void *p) { (void)user; PANELCUT_FREE(p); }

static pc_allocator pc__allocator(const pc_allocator *a)
{
    pc_allocator d;
    if (a && a->alloc && a->free) return *a;
    d.alloc = pc__default_alloc;
    d.free = pc__default_free;
    d.user = NULL;
    return d;
}

/* Per-call memory context: the caller's allocator, plus accounting for the
   memory cap and the peak reported in diagnostics. Each block carries its
   size in a header so frees can be accounted. */
typedef struct pc__mem {
    pc_allocator a;
    size_t used, peak, cap; /* cap 0 = none */
} pc__mem;

#define PC__HDR 16 /* keeps 16-byte alignment of what we return */

static pc__mem pc__mem_make(const pc_allocator *a, size_t cap)
{
    pc__mem m;
    m.a = pc__allocator(a);
    m.used = m.peak = 0;
    m.cap = cap;
    return m;
}

static void *pc__alloc(pc__mem *m, size_t n)
{
    unsigned char *p;
    if (n > (size_t)-1 - PC__HDR) return NULL;
    if (m->cap && (m->used + n + PC__HDR > m->cap || m->used + n + PC__HDR < m->used)) return NULL;
    p = (unsigned char *)m->a.alloc(m->a.user, n + PC__HDR);
    if (!p) return NULL;
    memcpy(p, &n, sizeof n);
    m->used += n + PC__HDR;
    if (m->used > m->peak) m->peak = m->used;
    return p + PC__HDR;
}

static void pc__free(pc__mem *m, void *q)
{
    unsigned char *p;
    size_t n;
    if (!q) return;
    p = (unsigned char *)q - PC__HDR;
    memcpy(&n, p, sizeof n);
    m->used -= n + PC__HDR;
    m->a.free(m->a.user, p);
}

/* n * size with overflow check; 0 on overflow (callers treat 0 as failure). */
static size_t pc__mul_size(size_t n, size_t size)
{
    if (n == 0 || size == 0) return 0;
    if (n > (size_t)-1 / size) return 0;
    return n * size;
}

/* Allocates count elements of size bytes, overflow-checked. */
static void *pc__alloc_n(pc__mem *m, size_t count, size_t size)
{
    size_t n = pc__mul_size(count, size);
    return n ? pc__alloc(m, n) : NULL;
}

/* Checked w*h element counts for planes. */
static int pc__plane_ok(int w, int h, int stride)
{
    if (w < 1 || h < 1 || w > PC_MAX_SIDE || h > PC_MAX_SIDE) return 0;
    if (stride < w) return 0;
    if (pc__mul_size((size_t)stride, (size_t)h) == 0) return 0;
    return 1;
}

/* Block allocator (no heap): a bump pointer. Each block is preceded by a
   16-byte record {used before it, its end}; freeing the top block gives its
   space back, so stack-ordered frees (panelcut's) reuse memory. */
static void *pc__block_alloc(void *user, size_t n)
{
    pc_block_allocator *b = (pc_block_allocator *)user;
    size_t need = (n + 15u) & ~(size_t)15u, at, end;
    unsigned char *p;
    if (need < n) return NULL;
    at = (b->used + 15u) & ~(size_t)15u;
    end = at + 16u + need;
    if (end < at || end > b->size) return NULL;
    p = b->base + at + 16u;
    memcpy(p - 16, &b->used, sizeof(size_t));
    memcpy(p - 8, &end, sizeof(size_t));
    b->used = end;
    if (b->used > b->peak) b->peak = b->used;
    return p;
}

static void pc__block_free(void *user, void *q)
{
    pc_block_allocator *b = (pc_block_allocator *)user;
    unsigned char *p = (unsigned char *)q;
    size_t prev, end;
    if (!p) return;
    memcpy(&prev, p - 16, sizeof(size_t));
    memcpy(&end, p - 8, sizeof(size_t));
    if (end == b->used) b->used = prev;
}

PCDEF pc_allocator pc_block_allocator_init(pc_block_allocator *b, void *block, size_t size)
{
    pc_allocator a;
    a.alloc = pc__block_alloc;
    a.free = pc__block_free;
    a.user = b;
    if (b) {
        b->base = (unsigned char *)block;
        b->size = block ? size : 0;
        b->used = b->peak = 0;
    }
    return a;
}

PCDEF pc_status pc_image_check(const pc_image *img)
{
    if (!img || !img->data) return PC_ERR_ARG;
    if (img->channels < 1 || img->channels > 4) return PC_ERR_ARG;
    if (img->width < 1 || img->height < 1 || img->width > PC_MAX_SIDE || img->height > PC_MAX_SIDE)
        return PC_ERR_SIZE;
    if (pc__mul_size((size_t)img->width, (size_t)img->channels) == 0) return PC_ERR_SIZE;
    if (img->stride < img->width * img->channels) return PC_ERR_SIZE;
    if (pc__mul_size((size_t)img->stride, (size_t)img->height) == 0) return PC_ERR_SIZE;
    return PC_OK;
}

/* Integer square root of a 64-bit value (floor). */
static uint32_t pc__isqrt64(uint64_t n)
{
    uint64_t r = 0, bit = (uint64_t)1 << 62;
    while (bit > n) bit >>= 2;
    while (bit) {
        if (n >= r + bit) { n -= r + bit; r = (r >> 1) + bit; } else r >>= 1;
        bit >>= 2;
    }
    return (uint32_t)r;
}

/* ==== KERNELS-BEGIN (grey, gaussian, gradient, canny, harris, hough, nearest edge) */

/* ==== KERNELS-END */

/* ==== EXTRACTION-BEGIN (trace, gvf, snake, refine, darts) */
/* ==== EXTRACTION-END */

/* ==== BEZIER-BEGIN */
/* ==== BEZIER-END */

/* ==== PANEL-BEGIN */
/* ==== PANEL-END */

/* ==== WRITERS-BEGIN */
/* ==== writers: pc_write_json, pc_write_svg

   Output goes through a small stack buffer (PC__OUT_BUF bytes) to the
   caller's write callback; nothing is allocated. Numbers are formatted here
   without printf and without any 64-bit floating type:
     - a pc_real is written rounded half away from zero to a fixed number of
       decimals (2 for px, 3 for mm), "-0.00" is written "0.00";
     - float build: the value is split exactly into an integer mantissa and a
       power of two (frexpf/ldexpf are exact), and scaled and rounded in
       int64, so the digits are those of the float's exact value;
     - PANELCUT_FIXED build: digits come exactly from the Q16.16 integer;
     - NaN, infinities and magnitudes of 2^40 (about 1.1e12) or more are
       written as JSON null (SVG: 0).
   The JSON "outline" samples the curves with de Casteljau at equal parameter
   steps, k steps per segment where k > 3 * (longest control leg) / 0.95, so
   consecutive samples are at most 0.95 px apart (|B'| <= 3 * longest leg). */

#define PC__OUT_BUF 512

typedef struct pc__out {
    pc_write_fn write;
    void *user;
    int failed;
    size_t len;
    char buf[PC__OUT_BUF];
} pc__out;

static void pc__out_flush(pc__out *o)
{
    if (o->len && !o->failed && !o->write(o->user, o->buf, o->len)) o->failed = 1;
    o->len = 0;
}

static void pc__out_mem(pc__out *o, const char *s, size_t n)
{
    size_t i;
    if (o->failed) return;
    for (i = 0; i < n; i++) {
        if (o->len == PC__OUT_BUF) {
            pc__out_flush(o);
            if (o->failed) return;
        }
        o->buf[o->len++] = s[i];
    }
}

static void pc__out_str(pc__out *o, const char *s) { pc__out_mem(o, s, strlen(s)); }

/* Digits of q / 10^dec, with a '-' only when q < 0 (so never "-0.00"). */
static size_t pc__fmt_scaled(int64_t q, int dec, char *s)
{
    char tmp[24];
    int n = 0;
    size_t len = 0;
    uint64_t u;
    if (q < 0) { s[len++] = '-'; u = (uint64_t)0 - (uint64_t)q; }
    else u = (uint64_t)q;
    do { tmp[n++] = (char)('0' + (int)(u % 10u)); u /= 10u; } while (u || n <= dec);
    while (n > 0) {
        if (n == dec) s[len++] = '.';
        s[len++] = tmp[--n];
    }
    return len;
}

/* v * 10^dec rounded half away from zero, exactly; 0 when v is NaN,
   infinite or of magnitude >= 2^40. dec is 0..6. */
static int pc__real_scaled(pc_real v, int dec, int64_t *q)
{
    int64_t p10 = 1, r;
    int i;
    for (i = 0; i < dec; i++) p10 *= 10;
#ifdef PANELCUT_FIXED
    {
        int64_t mag = v < 0 ? -(int64_t)v : (int64_t)v; /* <= 2^31, * 10^6 < 2^51 */
        r = (mag * p10 + 32768) >> 16;
    }
#else
    {
        pc_real a, m;
        int e;
        int64_t mi;
        if (v != v) return 0;
        a = v < 0 ? -v : v;
        if (a >= 1099511627776.0f) return 0; /* 2^40, also catches inf */
        if (a == 0) { *q = 0; return 1; }
        m = frexpf(a, &e);                 /* a = m * 2^e, m in [0.5, 1) */
        mi = (int64_t)ldexpf(m, 24);       /* exact: 24-bit significand */
        e -= 24;                           /* a = mi * 2^e, e < 16 */
        mi *= p10;                         /* < 2^44 */
        if (e >= 0) r = mi << e;           /* < 2^60 */
        else if (-e > 40) r = 0;
        else r = (mi + ((int64_t)1 << (-e - 1))) >> -e;
    }
#endif
    *q = v < 0 ? -r : r;
    return 1;
}

static void pc__out_real(pc__out *o, pc_real v, int dec, const char *bad)
{
    char s[40];
    int64_t q;
    if (!pc__real_scaled(v, dec, &q)) { pc__out_str(o, bad); return; }
    pc__out_mem(o, s, pc__fmt_scaled(q, dec, s));
}

static void pc__out_int(pc__out *o, long v)
{
    char s[40];
    pc__out_mem(o, s, pc__fmt_scaled((int64_t)v, 0, s));
}

/* JSON "[x, y]" at 2 decimals. */
static void pc__out_jpt(pc__out *o, pc_point p)
{
    pc__out_str(o, "[");
    pc__out_real(o, p.x, 2, "null");
    pc__out_str(o, ", ");
    pc__out_real(o, p.y, 2, "null");
    pc__out_str(o, "]");
}

/* a + (b - a) * i / k, the sampling parameter being exactly i/k. */
static pc_real pc__wr_lerp(pc_real a, pc_real b, int i, int k)
{
#ifdef PANELCUT_FIXED
    int64_t n = ((int64_t)b - a) * i; /* |b - a| < 2^32, i <= 2^20 */
    int64_t h = k / 2;
    return (pc_real)(a + (n >= 0 ? (n + h) / k : (n - h) / k));
#else
    return a + (b - a) * ((pc_real)i / (pc_real)k);
#endif
}

static pc_point pc__wr_lerp_pt(pc_point a, pc_point b, int i, int k)
{
    return pc_point_make(pc__wr_lerp(a.x, b.x, i, k), pc__wr_lerp(a.y, b.y, i, k));
}

/* A cubic at t = i/k by de Casteljau. */
static pc_point pc__wr_cubic(const pc_bezier *s, int i, int k)
{
    pc_point a = pc__wr_lerp_pt(s->p[0], s->p[1], i, k);
    pc_point b = pc__wr_lerp_pt(s->p[1], s->p[2], i, k);
    pc_point c = pc__wr_lerp_pt(s->p[2], s->p[3], i, k);
    a = pc__wr_lerp_pt(a, b, i, k);
    b = pc__wr_lerp_pt(b, c, i, k);
    return pc__wr_lerp_pt(a, b, i, k);
}

/* An upper bound of |(dx, dy)|: max + min / 2 (at most 12% over). */
static pc_real pc__wr_len(pc_point a, pc_point b)
{
    pc_real dx = pc_r_abs(pc_r_sub(b.x, a.x)), dy = pc_r_abs(pc_r_sub(b.y, a.y));
    pc_real hi = dx > dy ? dx : dy, lo = dx > dy ? dy : dx;
    return pc_r_add(hi, pc_r_div(lo, PC_RI(2)));
}

#define PC__WR_MAX_STEPS (1 << 20)

/* Steps k with len * mult / k <= 0.95 px. */
static int pc__wr_steps(pc_real len, int mult)
{
#ifdef PANELCUT_FIXED
    int64_t k = (int64_t)(len < 0 ? 0 : len) * mult * 20 / ((int64_t)19 * 65536) + 1;
#else
    pc_real f;
    int64_t k;
    if (!(len >= 0)) return 1; /* NaN */
    f = len * (pc_real)mult * PC_RQ(20, 19);
    k = f >= (pc_real)PC__WR_MAX_STEPS ? PC__WR_MAX_STEPS : (int64_t)f + 1;
#endif
    return k > PC__WR_MAX_STEPS ? PC__WR_MAX_STEPS : (int)k;
}

static int pc__wr_seg_steps(const pc_bezier *s)
{
    pc_real a = pc__wr_len(s->p[0], s->p[1]), b = pc__wr_len(s->p[1], s->p[2]);
    pc_real c = pc__wr_len(s->p[2], s->p[3]);
    if (b > a) a = b;
    if (c > a) a = c;
    return pc__wr_steps(a, 3);
}

/* The panel's outline: its curves (or, with no curves, its dense boundary)
   sampled at most 0.95 px apart, first point not repeated. */
typedef struct pc__wr_poly { pc__out *o; int n; pc_point first, last; } pc__wr_poly;

/* Adds a sample, skipping one equal to the previous (degenerate segments) or,
   in the last piece, to the first (the closing point is not repeated). */
static void pc__wr_poly_add(pc__wr_poly *w, pc_point q, int last_piece)
{
    if (w->n > 0) {
        if (q.x == w->last.x && q.y == w->last.y) return;
        if (last_piece && q.x == w->first.x && q.y == w->first.y) return;
        pc__out_str(w->o, ", ");
    } else w->first = q;
    pc__out_jpt(w->o, q);
    w->last = q;
    w->n++;
}

static void pc__wr_outline(pc__out *o, const pc_panel *p)
{
    int i, j, k;
    pc__wr_poly w;
    w.o = o;
    w.n = 0;
    w.first = w.last = pc_point_make(0, 0);
    if (p->n_segments > 0) {
        for (i = 0; i < p->n_segments && !o->failed; i++) {
            const pc_bezier *s = &p->segments[i];
            k = pc__wr_seg_steps(s);
            for (j = 0; j < k && !o->failed; j++)
                pc__wr_poly_add(&w, j == 0 ? s->p[0] : pc__wr_cubic(s, j, k), i == p->n_segments - 1);
        }
    } else {
        for (i = 0; i < p->n_boundary && !o->failed; i++) {
            pc_point a = p->boundary[i], b = p->boundary[(i + 1) % p->n_boundary];
            k = pc__wr_steps(pc__wr_len(a, b), 1);
            for (j = 0; j < k && !o->failed; j++)
                pc__wr_poly_add(&w, j == 0 ? a : pc__wr_lerp_pt(a, b, j, k), i == p->n_boundary - 1);
        }
    }
}

static pc_status pc__wr_check(const pc_sheet_info *sheet, const pc_panel *panels, int n_panels,
                              pc_write_fn write)
{
    int i;
    if (!sheet || !write || n_panels < 0 || (n_panels > 0 && !panels)) return PC_ERR_ARG;
    if (sheet->width < 0 || sheet->height < 0) return PC_ERR_ARG;
    for (i = 0; i < n_panels; i++) {
        const pc_panel *p = &panels[i];
        if (p->n_segments < 0 || p->n_darts < 0 || p->n_boundary < 0) return PC_ERR_ARG;
        if ((p->n_segments > 0 && !p->segments) || (p->n_darts > 0 && !p->darts) ||
            (p->n_segments == 0 && p->n_boundary > 0 && !p->boundary))
            return PC_ERR_ARG;
    }
    return PC_OK;
}

static void pc__out_init(pc__out *o, pc_write_fn write, void *user)
{
    o->write = write;
    o->user = user;
    o->failed = 0;
    o->len = 0;
}

static pc_status pc__out_end(pc__out *o)
{
    pc__out_flush(o);
    return o->failed ? PC_ERR_WRITE : PC_OK;
}

PCDEF pc_status pc_write_json(const pc_sheet_info *sheet, const pc_panel *panels, int n_panels,
                              pc_write_fn write, void *user)
{
    pc__out o;
    int i, j, c;
    pc_status s = pc__wr_check(sheet, panels, n_panels, write);
    if (s != PC_OK) return s;
    pc__out_init(&o, write, user);
    pc__out_str(&o, "{\"panelcut\": \"" PANELCUT_VERSION "\",\n \"image\": {\"width\": ");
    pc__out_int(&o, sheet->width);
    pc__out_str(&o, ", \"height\": ");
    pc__out_int(&o, sheet->height);
    pc__out_str(&o, ", \"px_per_mm\": ");
    if (sheet->px_per_mm > 0) pc__out_real(&o, sheet->px_per_mm, 6, "null");
    else pc__out_str(&o, "null");
    pc__out_str(&o, "},\n \"panels\": [");
    for (i = 0; i < n_panels && !o.failed; i++) {
        const pc_panel *p = &panels[i];
        pc__out_str(&o, i ? ",\n  {\"id\": " : "\n  {\"id\": ");
        pc__out_int(&o, i);
        pc__out_str(&o, ", \"click\": ");
        pc__out_jpt(&o, p->click);
        pc__out_str(&o, ",\n   \"segments\": [");
        for (j = 0; j < p->n_segments && !o.failed; j++) {
            pc__out_str(&o, j ? ", [" : "[");
            for (c = 0; c < 4; c++) {
                if (c) pc__out_str(&o, ", ");
                pc__out_real(&o, p->segments[j].p[c].x, 2, "null");
                pc__out_str(&o, ", ");
                pc__out_real(&o, p->segments[j].p[c].y, 2, "null");
            }
            pc__out_str(&o, "]");
        }
        pc__out_str(&o, "],\n   \"outline\": [");
        pc__wr_outline(&o, p);
        pc__out_str(&o, "],\n   \"darts\": [");
        for (j = 0; j < p->n_darts && !o.failed; j++) {
            pc__out_str(&o, j ? ", {\"apex\": " : "{\"apex\": ");
            pc__out_jpt(&o, p->darts[j].apex);
            pc__out_str(&o, ", \"legs\": [");
            pc__out_jpt(&o, p->darts[j].legs[0]);
            pc__out_str(&o, ", ");
            pc__out_jpt(&o, p->darts[j].legs[1]);
            pc__out_str(&o, "]}");
        }
        pc__out_str(&o, "],\n   \"area_px\": ");
        pc__out_real(&o, p->area, 2, "null");
        pc__out_str(&o, ", \"perimeter_px\": ");
        pc__out_real(&o, p->perimeter, 2, "null");
        pc__out_str(&o, "}");
    }
    pc__out_str(&o, n_panels ? "]}\n" : "]}\n");
    return pc__out_end(&o);
}

/* SVG: px user units (3 decimals in mm) */
typedef struct pc__svg { pc__out o; pc_real scale; int mm; } pc__svg;

static void pc__svg_num(pc__svg *g, pc_real v)
{
    if (g->mm) pc__out_real(&g->o, pc_r_div(v, g->scale), 3, "0");
    else pc__out_real(&g->o, v, 2, "0");
}

static void pc__svg_pt(pc__svg *g, pc_point p)
{
    pc__svg_num(g, p.x);
    pc__out_str(&g->o, " ");
    pc__svg_num(g, p.y);
}

static void pc__svg_id(pc__svg *g, int panel, int dart)
{
    pc__out_str(&g->o, "id=\"panel-");
    pc__out_int(&g->o, panel);
    if (dart >= 0) {
        pc__out_str(&g->o, "-dart-");
        pc__out_int(&g->o, dart);
    }
    pc__out_str(&g->o, "\"");
}

PCDEF pc_status pc_write_svg(const pc_sheet_info *sheet, const pc_panel *panels, int n_panels,
                             pc_write_fn write, void *user)
{
    pc__svg g;
    int i, j;
    pc_status s = pc__wr_check(sheet, panels, n_panels, write);
    if (s != PC_OK) return s;
    pc__out_init(&g.o, write, user);
    g.mm = sheet->px_per_mm > 0;
    g.scale = g.mm ? sheet->px_per_mm : PC_RI(1);
    pc__out_str(&g.o, "<?xml version=\"1.0\" encoding=\"UTF-8\" standalone=\"no\"?>\n"
                      "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\"");
    if (sheet->width > 0 && sheet->height > 0) {
        pc_real w = pc_r_from_int(sheet->width), h = pc_r_from_int(sheet->height);
        pc_real half = PC_RQ(1, 2);
        const char *unit = g.mm ? "mm\"" : "\"";
        pc__out_str(&g.o, " width=\"");
        pc__svg_num(&g, w);
        pc__out_str(&g.o, unit);
        pc__out_str(&g.o, " height=\"");
        pc__svg_num(&g, h);
        pc__out_str(&g.o, unit);
        pc__out_str(&g.o, " viewBox=\"");
        pc__svg_num(&g, -half);
        pc__out_str(&g.o, " ");
        pc__svg_num(&g, -half);
        pc__out_str(&g.o, " ");
        pc__svg_pt(&g, pc_point_make(w, h));
        pc__out_str(&g.o, "\"");
    }
    pc__out_str(&g.o, ">\n<!-- panelcut " PANELCUT_VERSION ": ");
    pc__out_str(&g.o, g.mm ? "coordinates in mm (image px / px_per_mm)"
                           : "coordinates in image px");
    pc__out_str(&g.o, ", x = column, y = row, pixel centres at integers -->\n"
                      "<g fill=\"none\" stroke-linejoin=\"round\" stroke-linecap=\"round\" stroke-width=\"");
    pc__svg_num(&g, PC_RI(1));
    pc__out_str(&g.o, "\">\n");
    for (i = 0; i < n_panels && !g.o.failed; i++) {
        const pc_panel *p = &panels[i];
        pc__out_str(&g.o, "<path ");
        pc__svg_id(&g, i, -1);
        pc__out_str(&g.o, " class=\"panel\" stroke=\"#d62728\" d=\"");
        if (p->n_segments > 0) {
            pc__out_str(&g.o, "M ");
            pc__svg_pt(&g, p->segments[0].p[0]);
            for (j = 0; j < p->n_segments && !g.o.failed; j++) {
                const pc_bezier *b = &p->segments[j];
                pc__out_str(&g.o, " C ");
                pc__svg_pt(&g, b->p[1]);
                pc__out_str(&g.o, " ");
                pc__svg_pt(&g, b->p[2]);
                pc__out_str(&g.o, " ");
                pc__svg_pt(&g, b->p[3]);
            }
            pc__out_str(&g.o, " Z");
        } else if (p->n_boundary > 0) {
            for (j = 0; j < p->n_boundary && !g.o.failed; j++) {
                pc__out_str(&g.o, j ? " L " : "M ");
                pc__svg_pt(&g, p->boundary[j]);
            }
            pc__out_str(&g.o, " Z");
        }
        pc__out_str(&g.o, "\"/>\n");
        for (j = 0; j < p->n_darts && !g.o.failed; j++) {
            pc__out_str(&g.o, "<path ");
            pc__svg_id(&g, i, j);
            pc__out_str(&g.o, " class=\"dart\" stroke=\"#1f77b4\" d=\"M ");
            pc__svg_pt(&g, p->darts[j].legs[0]);
            pc__out_str(&g.o, " L ");
            pc__svg_pt(&g, p->darts[j].apex);
            pc__out_str(&g.o, " L ");
            pc__svg_pt(&g, p->darts[j].legs[1]);
            pc__out_str(&g.o, "\"/>\n");
        }
    }
    pc__out_str(&g.o, "</g>\n</svg>\n");
    return pc__out_end(&g.o);
}
/* ==== WRITERS-END */
