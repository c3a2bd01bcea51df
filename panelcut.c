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
     ==== corners and darts  notches, closed darts, corners, open darts
     ==== bezier          pc_bezier_fit
     ==== panel           pc_extract_panel; the later stages as public calls
                          (pc_edge_map, pc_refine_boundary, pc_find_darts);
                          pc_panel_*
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

/* C99 restrict (or the compilers' spelling elsewhere): loops over arrays that
   never alias vectorise without run-time overlap checks. */
#if defined(__STDC_VERSION__) && __STDC_VERSION__ >= 199901L
#define PC__RESTRICT restrict
#elif defined(__GNUC__) || defined(_MSC_VER)
#define PC__RESTRICT __restrict
#else
#define PC__RESTRICT
#endif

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
    /* blocks made under another context (a caller's panel) are not counted here */
    m->used = m->used >= n + PC__HDR ? m->used - (n + PC__HDR) : 0;
    m->a.free(m->a.user, p);
}

/* An allocator that allocates through m, for the calls that make their own
   temporaries (kernels, GVF, Bezier fit): they count against the cap. */
static void *pc__mem_cb_alloc(void *user, size_t n) { return pc__alloc((pc__mem *)user, n); }
static void pc__mem_cb_free(void *user, void *p) { pc__free((pc__mem *)user, p); }
static pc_allocator pc__mem_view(pc__mem *m)
{
    pc_allocator a;
    a.alloc = pc__mem_cb_alloc; a.free = pc__mem_cb_free; a.user = m;
    return a;
}

/* Frees memory that a panelcut call returned (arrays from pc_panel_sample,
   pc_bezier_fit, pc_bezier_sample), given the allocator passed to it. */
PCDEF void pc_free(const pc_allocator *a, void *ptr)
{
    pc_allocator d = pc__allocator(a);
    if (ptr) d.free(d.user, ptr);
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

/* What a call hands to the caller is a plain allocation of the caller's
   allocator (pc_free frees it); the size header is for temporaries only. */
static void *pc__alloc_out(pc__mem *m, size_t count, size_t size)
{
    size_t n = pc__mul_size(count, size);
    return n ? m->a.alloc(m->a.user, n) : NULL;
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

/* ---- threads within one call (pc_extract_params.parallel) -------------
   A stage whose steps are independent (the GVF iteration's segments, the
   refinement's points, the Hough's theta rows) is cut into up to
   PC__PAR_PARTS parts of about equal work and handed to the caller's
   "parallel for"; each part writes only its own cells, so the result is the
   same whatever runs where. Below PC__PAR_MIN steps a stage runs in turn
   (handing out the parts would cost more than they save). */
#define PC__PAR_PARTS 8
#define PC__PAR_MIN 32768

static void pc__par_run(const pc_parallel *par, int parts, pc_job_fn job, void *ctx)
{
    int k;
    if (parts > 1 && par && par->run) par->run(par->user, parts, job, ctx);
    else for (k = 0; k < parts; k++) job(ctx, k);
}

/* How many parts a stage of `work` units (at least `min` to be worth it)
   and n items is cut into: PC__PAR_PARTS, or 1 without a parallel for. */
static int pc__par_parts(const pc_parallel *par, size_t work, size_t min, int n)
{
    return par && par->run && work >= min && n >= PC__PAR_PARTS ? PC__PAR_PARTS : 1;
}

/* Part k of `parts` even parts of [0, n): [*b, *e). */
static void pc__par_range(int n, int k, int parts, int *b, int *e)
{
    *b = (int)((int64_t)n * k / parts);
    *e = (int)((int64_t)n * (k + 1) / parts);
}

/* cut[0..parts]: the first item of each part, parts of about equal cells
   (items: 4 int32 each, the first its length in cells); returns parts (1
   without a parallel for or below PC__PAR_MIN cells). */
static int pc__par_cut(const pc_parallel *par, const int32_t *items, int n, size_t cells, int *cut)
{
    int parts = pc__par_parts(par, cells, PC__PAR_MIN, n), k, i = 0;
    size_t acc = 0;
    cut[0] = 0;
    for (k = 1; k < parts; k++) {
        size_t want = cells / (size_t)parts * (size_t)k;
        while (i < n && acc < want) acc += (size_t)items[4 * (size_t)i++];
        cut[k] = i;
    }
    cut[parts] = n;
    return parts;
}

/* ==== KERNELS-BEGIN (grey, gaussian, gradient, canny, harris, hough, nearest edge) */
/* Shared kernel helpers. Everything below is integer arithmetic; pc_real is
   only read at entry (parameters) and written at exit (positions, angles). */

#define PC__CH 256 /* column chunk of the stack-buffered row kernels */

/* round(v * 2^bits) of a range-checked, non-negative v (bits <= 16). */
static int32_t pc__r_fix(pc_real v, int bits)
{
#ifdef PANELCUT_FIXED
    if (bits >= 16) return (int32_t)v;
    return (int32_t)(((int64_t)v + ((int64_t)1 << (15 - bits))) >> (16 - bits));
#else
    return pc_r_round(v * (pc_real)(1L << bits));
#endif
}

/* ceil(v) clamped to [0, cap] (NaN gives 0). */
static int32_t pc__r_ceil_cap(pc_real v, int32_t cap)
{
    int32_t f;
    if (!(v > 0)) return 0;
    if (!(v < pc_r_from_int(cap))) return cap;
    f = pc_r_floor(v);
    return pc_r_from_int(f) < v ? f + 1 : f;
}

/* sigma in [0.5, 32] to Q8 (sigma * 256). */
static pc_status pc__sigma_q8(pc_real sigma, int32_t *s8)
{
    if (!(sigma >= PC_RQ(1, 2)) || sigma > PC_RI(32)) return PC_ERR_RANGE;
    *s8 = pc__r_fix(sigma, 8);
    return PC_OK;
}

/* n / d rounded to nearest (d > 0). */
static int64_t pc__div_round(int64_t n, int64_t d)
{
    return n >= 0 ? (n + d / 2) / d : -((-n + d / 2) / d);
}

/* round(sqrt(n)) for any 32-bit n, branch-free. */
static uint32_t pc__rsqrt32w(uint32_t n)
{
    uint32_t r = 0, b = 1u << 30;
    int i;
    for (i = 0; i < 16; i++) {
        uint32_t t = r + b, ge = 0u - (uint32_t)(n >= t);
        n -= t & ge;
        r = (r >> 1) + (b & ge);
        b >>= 2;
    }
    return r + (uint32_t)(n > r);
}

/* round(sqrt(n)) for n < 2^40, branch-free. */
static uint32_t pc__rsqrt64(uint64_t n)
{
    uint64_t r = 0, b = (uint64_t)1 << 38;
    int i;
    for (i = 0; i < 20; i++) {
        uint64_t t = r + b, ge = (uint64_t)0 - (uint64_t)(n >= t);
        n -= t & ge;
        r = (r >> 1) + (b & ge);
        b >>= 2;
    }
    return (uint32_t)(r + (uint64_t)(n > r));
}

/* round(sqrt(n)) for n < 2^21 (u8 Sobel: n <= 2 * 1020^2) in 16-bit lanes
   (vectorises 16 wide): the top 7 bits s = floor(sqrt(n >> 8)) bit by bit
   (signed: t^2 < 2^14, q < 2^13), then the low 4 bits d of floor(sqrt(n))
   = 16 s + d from e = n - 256 s^2 < 256 (2 s + 1) < 2^16, testing
   32 s t + t^2 <= e (< 2^16 for t <= 15), then the rounding: + 1 when
   n - r^2 > r. Equal to the 11-step bitwise square root it replaces
   (checked for every n < 2^21). */
static uint16_t pc__rsqrt21(uint32_t n)
{
    int16_t q = (int16_t)(n >> 8), s = 0;
    uint16_t e = (uint16_t)n, d = 0, us, s32, r, rem;
    int k;
    for (k = 6; k >= 0; k--) {
        int16_t t = (int16_t)(s | (1 << k));
        s = (int16_t)(t * t) <= q ? t : s;
    }
    us = (uint16_t)s;
    e = (uint16_t)(e - (uint16_t)((uint32_t)us * us << 8));
    s32 = (uint16_t)(us << 5);
    for (k = 3; k >= 0; k--) {
        uint16_t t = (uint16_t)(d | (1u << k));
        d = (uint16_t)(t * (uint16_t)(s32 + t)) <= e ? t : d;
    }
    r = (uint16_t)((us << 4) + d);
    rem = (uint16_t)(e - (uint16_t)(d * (uint16_t)(s32 + d)));
    return (uint16_t)(r + (rem > r));
}

/* round(sqrt(n)) for 0 <= n < 2^14, all in 16-bit lanes (7 steps): the
   common case of small gradients. Equal to pc__rsqrt21 there. */
static int16_t pc__rsqrt14(int16_t n)
{
    int16_t s = 0;
    int k;
    for (k = 6; k >= 0; k--) {
        int16_t t = (int16_t)(s | (1 << k));
        s = (int16_t)(t * t) <= n ? t : s;
    }
    return (int16_t)(s + ((int16_t)(n - s * s) > s));
}

#ifndef PANELCUT_FIXED
#define PC__SQT (2048 + 2046)
/* Square-root table for pc__rsqrt_tab (16 KB on pc_gradient's stack, so
   only in the default build; fixed-point builds, for small stacks, keep
   pc__rsqrt21, which gives the same results): entries 0..2047 floor(sqrt(n)) << 4;
   entry 2046 + j (j = 2..2047, n in [1024 j, 1024 j + 1023]) the Q4 root
   b = floor(512 sqrt(j)) of the bucket's start and, << 16, the step to the
   next bucket's. */
static void pc__sqrt_table(int32_t *tab)
{
    uint32_t j, r = 0, b = 0, bn = 0;
    for (j = 0; j < 2048; j++) {
        while ((r + 1) * (r + 1) <= j) r++;
        tab[j] = (int32_t)(r << 4);
    }
    while ((b + 1) * (b + 1) <= 2u * 262144u) b++;
    for (j = 2; j < 2048; j++) {
        bn = b;
        while ((bn + 1) * (bn + 1) <= 262144u * (j + 1)) bn++;
        tab[2046 + j] = (int32_t)(b | ((bn - b) << 16));
        b = bn;
    }
}

/* round(sqrt(n)), n < 2^21: the table's interpolated estimate is at most 1
   below floor(sqrt(n)) (checked for every n < 2^21), one correction, the
   rounding. */
static uint32_t pc__rsqrt_tab(const int32_t *tab, uint32_t n)
{
    uint32_t idx = n < 2048 ? n : (n >> 10) + 2046, fr = n < 2048 ? 0 : n & 1023;
    uint32_t e = (uint32_t)tab[idx];
    uint32_t f = ((e & 0xffffu) + ((fr * (e >> 16)) >> 10)) >> 4;
    f += (f + 1) * (f + 1) <= n;
    return f + (n > f * f + f);
}
#endif

/* Sobel of u8 rows a, b, c (y-1, y, y+1, clamped) at columns x0..x0+n-1
   (n <= PC__CH) in 16-bit lanes: per column S = a + 2b + c and D = c - a
   (columns x0-1..x0+n, clamped), then gx = S[x+1] - S[x-1],
   gy = D[x-1] + 2 D[x] + D[x+1] and round(|grad|). */
static void pc__sobel16(const unsigned char *PC__RESTRICT a, const unsigned char *PC__RESTRICT b,
                        const unsigned char *PC__RESTRICT c, int w, int x0, int n,
                        int16_t *PC__RESTRICT gx, int16_t *PC__RESTRICT gy, uint16_t *PC__RESTRICT mag,
                        const int32_t *tab)
{
    int16_t S[PC__CH + 2], D[PC__CH + 2];
    int i, l = x0 > 0 ? x0 - 1 : 0, rr = x0 + n < w ? x0 + n : w - 1;
    const unsigned char *pa = a + x0, *pb = b + x0, *pc = c + x0;
    (void)tab; /* NULL: pc__rsqrt21 */
    for (i = 0; i < n; i++) {
        S[i + 1] = (int16_t)(pa[i] + 2 * pb[i] + pc[i]);
        D[i + 1] = (int16_t)(pc[i] - pa[i]);
    }
    S[0] = (int16_t)(a[l] + 2 * b[l] + c[l]);
    D[0] = (int16_t)(c[l] - a[l]);
    S[n + 1] = (int16_t)(a[rr] + 2 * b[rr] + c[rr]);
    D[n + 1] = (int16_t)(c[rr] - a[rr]);
    for (i = 0; i < n; i++) {
        gx[i] = (int16_t)(S[i + 2] - S[i]);
        gy[i] = (int16_t)(D[i] + 2 * D[i + 1] + D[i + 2]);
    }
    /* magnitudes in blocks of 16: |gx|, |gy| <= 90 (gx^2 + gy^2 < 2^14)
       take the short square root */
    for (i = 0; i < n; i += 16) {
        int e = n - i < 16 ? n - i : 16, j, big = 0;
        const int16_t *bx = gx + i, *by = gy + i;
        uint16_t *bm = mag + i;
        for (j = 0; j < e; j++) {
            int ax = bx[j] < 0 ? -bx[j] : bx[j], ay = by[j] < 0 ? -by[j] : by[j];
            big = ax > big ? ax : big;
            big = ay > big ? ay : big;
        }
        if (big <= 90)
            for (j = 0; j < e; j++) bm[j] = (uint16_t)pc__rsqrt14((int16_t)(bx[j] * bx[j] + by[j] * by[j]));
#ifndef PANELCUT_FIXED
        else if (tab)
            for (j = 0; j < e; j++) bm[j] = (uint16_t)pc__rsqrt_tab(tab, (uint32_t)(bx[j] * bx[j] + by[j] * by[j]));
#endif
        else
            for (j = 0; j < e; j++) bm[j] = pc__rsqrt21((uint32_t)(bx[j] * bx[j] + by[j] * by[j]));
    }
}

/* o[i] = row[clamp(x0 - 1 + i)] for i = 0..n+1 (row of u8 or u16). */
static void pc__load_chunk(const void *src, int is16, size_t off, int w, int x0, int n, int32_t *o)
{
    int i;
    if (is16) {
        const uint16_t *r = (const uint16_t *)src + off;
        for (i = 0; i < n; i++) o[i + 1] = r[x0 + i];
        o[0] = r[x0 > 0 ? x0 - 1 : 0];
        o[n + 1] = r[x0 + n < w ? x0 + n : w - 1];
    } else {
        const unsigned char *r = (const unsigned char *)src + off;
        for (i = 0; i < n; i++) o[i + 1] = r[x0 + i];
        o[0] = r[x0 > 0 ? x0 - 1 : 0];
        o[n + 1] = r[x0 + n < w ? x0 + n : w - 1];
    }
}

/* Sobel gx, gy of row y, columns x0..x0+n-1 (n <= PC__CH + 2), clamp-to-edge. */
static void pc__sobel_chunk(const void *src, int is16, int w, int h, size_t stride, int y,
                            int x0, int n, int32_t *gx, int32_t *gy)
{
    int32_t a[PC__CH + 4], b[PC__CH + 4], c[PC__CH + 4];
    int ya = y > 0 ? y - 1 : 0, yc = y + 1 < h ? y + 1 : h - 1, i;
    pc__load_chunk(src, is16, stride * (size_t)ya, w, x0, n, a);
    pc__load_chunk(src, is16, stride * (size_t)y, w, x0, n, b);
    pc__load_chunk(src, is16, stride * (size_t)yc, w, x0, n, c);
    for (i = 0; i < n; i++) {
        int32_t l = a[i] + 2 * b[i] + c[i], r = a[i + 2] + 2 * b[i + 2] + c[i + 2];
        gx[i] = r - l;
        gy[i] = (c[i] + 2 * c[i + 1] + c[i + 2]) - (a[i] + 2 * a[i + 1] + a[i + 2]);
    }
}

/* Sobel of a whole row into gx, gy, and round(|grad|) into mag. */
static void pc__grad_row(const void *src, int is16, int w, int h, size_t stride, int y,
                         int32_t *gx, int32_t *gy, uint32_t *mag)
{
    int x0, x;
    if (!is16) {
        const unsigned char *s8 = (const unsigned char *)src;
        const unsigned char *a = s8 + stride * (size_t)(y > 0 ? y - 1 : 0), *b = s8 + stride * (size_t)y;
        const unsigned char *c = s8 + stride * (size_t)(y + 1 < h ? y + 1 : h - 1);
        int16_t bx[PC__CH], by[PC__CH];
        uint16_t bm[PC__CH];
        for (x0 = 0; x0 < w; x0 += PC__CH) {
            int n = w - x0 < PC__CH ? w - x0 : PC__CH;
            pc__sobel16(a, b, c, w, x0, n, bx, by, bm, NULL);
            for (x = 0; x < n; x++) {
                gx[x0 + x] = bx[x];
                gy[x0 + x] = by[x];
                mag[x0 + x] = bm[x];
            }
        }
    } else {
        for (x0 = 0; x0 < w; x0 += PC__CH) {
            int n = w - x0 < PC__CH ? w - x0 : PC__CH;
            pc__sobel_chunk(src, is16, w, h, stride, y, x0, n, gx + x0, gy + x0);
        }
        int32_t big = 0;
        for (x = 0; x < w; x++) {
            int32_t ax = gx[x] < 0 ? -gx[x] : gx[x], ay = gy[x] < 0 ? -gy[x] : gy[x];
            big = ax > big ? ax : big;
            big = ay > big ? ay : big;
        }
        if (big < 46340) /* gx^2 + gy^2 < 2^32: eight 32-bit lanes */
            for (x = 0; x < w; x++)
                mag[x] = pc__rsqrt32w((uint32_t)gx[x] * (uint32_t)gx[x] + (uint32_t)gy[x] * (uint32_t)gy[x]);
        else
            for (x = 0; x < w; x++)
                mag[x] = pc__rsqrt64((uint64_t)((int64_t)gx[x] * gx[x] + (int64_t)gy[x] * gy[x]));
    }
}

/* ==== grey ============================================================== */

PCDEF pc_status pc_grey(const pc_image *img, unsigned char *out, int out_stride)
{
    pc_status s = pc_image_check(img);
    int x, y, w, c;
    if (s != PC_OK) return s;
    if (!out) return PC_ERR_ARG;
    w = img->width;
    c = img->channels;
    if (!pc__plane_ok(w, img->height, out_stride)) return PC_ERR_SIZE;
    for (y = 0; y < img->height; y++) {
        const unsigned char *r = img->data + (size_t)y * (size_t)img->stride;
        unsigned char *o = out + (size_t)y * (size_t)out_stride;
        if (c == 1) {
            memcpy(o, r, (size_t)w);
        } else if (c == 2) {
            for (x = 0; x < w; x++) o[x] = r[2 * x];
        } else if (c == 3) {
            for (x = 0; x < w; x++)
                o[x] = (unsigned char)((77u * r[3 * x] + 150u * r[3 * x + 1] + 29u * r[3 * x + 2] + 128u) >> 8);
        } else {
            for (x = 0; x < w; x++)
                o[x] = (unsigned char)((77u * r[4 * x] + 150u * r[4 * x + 1] + 29u * r[4 * x + 2] + 128u) >> 8);
        }
    }
    return PC_OK;
}

/* ==== gaussian ========================================================== */

/* exp(-t), t >= 0, both Q30: halve t to <= 0.5, Taylor series, square back. */
static int64_t pc__exp_neg_q30(int64_t t)
{
    const int64_t one = (int64_t)1 << 30;
    int64_t sum = one, term = one;
    int halvings = 0, i;
    if (t > 40 * one) return 0;
    while (t > (one >> 1)) { t = (t + 1) >> 1; halvings++; }
    for (i = 1; i <= 14; i++) {
        term = (term * t) / ((int64_t)i << 30);
        sum += (i & 1) ? -term : term;
    }
    while (halvings-- > 0) sum = (sum * sum + (one >> 1)) >> 30;
    return sum;
}

#define PC__GAUSS_RMAX 96 /* radius of the exact kernel at sigma 32 */

/* Radius of the exact kernel: ceil(3 sigma), at least 1. */
static int pc__gauss_radius(int32_t s8)
{
    int r = (3 * s8 + 255) >> 8;
    return r < 1 ? 1 : r;
}

/* Sampled Gaussian taps (2r+1 of them), summing exactly to 2^PC_GAUSS_SHIFT:
   floors of the exact values, the deficit given to the largest remainders
   (the centre for an odd unit, symmetric pairs for the rest), so no tap is
   a whole unit off its exact value. */
static void pc__gauss_make_taps(int32_t s8, int r, int32_t *taps)
{
    int64_t g[PC__GAUSS_RMAX + 1], rem[PC__GAUSS_RMAX + 1], total = 0;
    int32_t sum = 0, deficit;
    int x;
    for (x = 0; x <= r; x++) {
        int64_t t = ((int64_t)x * x << 45) / ((int64_t)s8 * s8); /* x^2 / (2 sigma^2), Q30 */
        g[x] = pc__exp_neg_q30(t);
        total += x ? 2 * g[x] : g[x];
    }
    for (x = 0; x <= r; x++) {
        int64_t q = g[x] * (1 << PC_GAUSS_SHIFT);
        taps[r + x] = taps[r - x] = (int32_t)(q / total);
        rem[x] = q % total;
        sum += x ? 2 * taps[r + x] : taps[r];
    }
    deficit = (1 << PC_GAUSS_SHIFT) - sum; /* 0 <= deficit <= 2r + 1 */
    if (deficit & 1) { taps[r]++; deficit--; rem[0] = -1; }
    while (deficit >= 2) {
        int best = -1;
        for (x = 1; x <= r; x++) if (rem[x] >= 0 && (best < 0 || rem[x] > rem[best])) best = x;
        if (best < 0) { taps[r] += deficit; break; }
        taps[r + best]++;
        taps[r - best]++;
        rem[best] = -1;
        deficit -= 2;
    }
}

PCDEF pc_status pc_gaussian_taps(pc_real sigma, int32_t *taps, int max_taps, int *radius)
{
    int32_t s8;
    int r;
    pc_status s;
    if (!taps || !radius) return PC_ERR_ARG;
    s = pc__sigma_q8(sigma, &s8);
    if (s != PC_OK) return s;
    r = pc__gauss_radius(s8);
    if (max_taps < 2 * r + 1) return PC_ERR_SIZE;
    pc__gauss_make_taps(s8, r, taps);
    *radius = r;
    return PC_OK;
}

/* Three odd box widths whose variances sum closest to sigma^2 (Q8 sigma),
   widths at most 4 apart; returned as radii. */
static void pc__box_radii(int32_t s8, int *rad)
{
    int64_t target = 12 * (int64_t)s8 * s8; /* 12 sigma^2, Q16 */
    int64_t best = -1;
    int wl = (int)(pc__isqrt64((uint64_t)(4 * (int64_t)s8 * s8 + 65536)) >> 8), a, b, c;
    if ((wl & 1) == 0) wl--;
    rad[0] = rad[1] = rad[2] = (wl - 1) / 2;
    for (a = wl - 4 < 1 ? 1 : wl - 4; a <= wl + 4; a += 2)
        for (b = a; b <= a + 4; b += 2)
            for (c = b; c <= a + 4; c += 2) {
                int64_t v = ((int64_t)a * a + (int64_t)b * b + (int64_t)c * c - 3) * 65536;
                int64_t e = (v > target ? v - target : target - v) * 8 + (c - a);
                if (best < 0 || e < best) {
                    best = e;
                    rad[0] = (a - 1) / 2; rad[1] = (b - 1) / 2; rad[2] = (c - 1) / 2;
                }
            }
}

/* The padded source row of the exact kernel (u16 for either plane, so the
   kernels load 16-bit lanes): pad[r..r+w-1] = the row, replicated r to
   the left and r to the right. */
static void pc__load_pad(const void *src, int is16, size_t off, int w, int r, uint16_t *pad)
{
    int i;
    uint16_t *p = pad + r;
    if (is16) {
        const uint16_t *s = (const uint16_t *)src + off;
        for (i = 0; i < w; i++) p[i] = s[i];
    } else {
        const unsigned char *s = (const unsigned char *)src + off;
        for (i = 0; i < w; i++) p[i] = s[i];
    }
    for (i = 0; i < r; i++) { pad[i] = p[0]; p[w + i] = p[w - 1]; }
}

/* Box normalisation: floor((s recip + 2^(sh-1)) / 2^sh), recip the Q24
   reciprocal of the odd width W (sh = 24, or 32 to fold a final / 2^8), s
   a sum of W values < 2^16, in two 32-bit products: recip = rh 2^8 + rl,
   floor((s recip + 2^(sh-1)) / 2^8) = s rh + 2^(sh-9) + floor(s rl / 2^8),
   then >> (sh - 8). s rl < W 2^24, and the sum is at most (65535 2^24 +
   32768 W + 2^23) / 2^8 = 2^32 - 2^15 + 128 W: below 2^32 for W < 256 (the
   widths are at most 67 for sigma <= 32). With the shift a constant the
   compiler sees the result fit 16 bits. */
#define PC__BOX_NORM(sx, rh, rl, c, s3) ((((sx) * (rl)) >> 8) + (sx) * (rh) + (c)) >> (s3)

/* The horizontal box passes run on tiles of PC__BT rows in lock step:
   the tile is transposed (column x of row j at t[x PC__BT + j]), so a
   running sum per row is one lane of a vector over the tile's rows and the
   loop over a column's lanes vectorises. Columns -r..w+r of a pass's input
   are present (the edge columns replicated); out is the box sum normalised
   as above (sh = 24). */
#define PC__BT 16

#define PC__BOX_TSETUP                                                                         \
    int width = 2 * r + 1, j, x, k;                                                            \
    uint32_t recip = (uint32_t)((((uint64_t)1 << 24) + (uint64_t)width / 2) / (uint64_t)width);\
    uint32_t rl = recip & 255u, rh = recip >> 8, c = 1u << 15;                                 \
    uint32_t acc[PC__BT];                                                                      \
    for (j = 0; j < PC__BT; j++) acc[j] = 0;                                                   \
    for (k = -r; k <= r; k++)                                                                  \
        for (j = 0; j < PC__BT; j++) acc[j] += in[k * PC__BT + j];
#define PC__BOX_TLOOP(TI, TO)                                                                  \
    for (x = 0; x < w; x++) {                                                                  \
        const TI *a = in + (x + r + 1) * PC__BT, *b = in + (x - r) * PC__BT;                   \
        TO *o = out + x * PC__BT;                                                              \
        for (j = 0; j < PC__BT; j++) {                                                         \
            uint32_t sx = acc[j];                                                              \
            o[j] = (TO)(PC__BOX_NORM(sx, rh, rl, c, 16));                                      \
            acc[j] = sx + a[j] - b[j];                                                         \
        }                                                                                      \
    }

static void pc__box_tpass(const uint16_t *PC__RESTRICT in, int w, int r, int q8, uint16_t *PC__RESTRICT out)
{
    PC__BOX_TSETUP
    if (q8) { /* u8 pixels, not yet << 8: floor((2^8 s recip + 2^23) / 2^24) =
                 floor((s recip + 2^15) / 2^16), s <= 255 width < 2^16: 16-bit lanes.
                 recip = rh 2^16 + rl: s rh + floor((s rl + 2^15) / 2^16), the
                 latter the high half of s rl plus bit 15 of its low half; s rh
                 <= out < 2^16 */
        uint16_t a16[PC__BT], rh16 = (uint16_t)(recip >> 16), rl16 = (uint16_t)(recip & 65535u);
        for (j = 0; j < PC__BT; j++) a16[j] = (uint16_t)acc[j];
        for (x = 0; x < w; x++) {
            const uint16_t *a = in + (x + r + 1) * PC__BT, *b = in + (x - r) * PC__BT;
            uint16_t *o = out + x * PC__BT;
            for (j = 0; j < PC__BT; j++) {
                uint16_t sx = a16[j];
                uint32_t pl = (uint32_t)sx * rl16;
                o[j] = (uint16_t)((uint16_t)(sx * rh16) + (uint16_t)(pl >> 16) + (uint16_t)((uint16_t)pl >> 15));
                a16[j] = (uint16_t)(sx + a[j] - b[j]);
            }
        }
        return;
    }
    PC__BOX_TLOOP(uint16_t, uint16_t)
}

/* The same for the second pass (u32 out) and the third (u32 in): the tile
   between them needs no packing or widening. */
static void pc__box_tpass_to32(const uint16_t *PC__RESTRICT in, int w, int r, uint32_t *PC__RESTRICT out)
{
    PC__BOX_TSETUP
    PC__BOX_TLOOP(uint16_t, uint32_t)
}

static void pc__box_tpass_from32(const uint32_t *PC__RESTRICT in, int w, int r, uint16_t *PC__RESTRICT out)
{
    PC__BOX_TSETUP
    PC__BOX_TLOOP(uint32_t, uint16_t)
}

/* Tile transposes as four rounds of two-stream interleaves (each a plain
   loop that vectorises). Forward, rows S_0..S_15: U_j = S_j, S_j+8
   interleaved (j < 8), V_j = U_j, U_j+4 (j < 4), W_j = V_j, V_j+2, then
   W_0, W_1, which puts S_j[x] at 16 x + j. PC__TCH columns at a time,
   through two stack buffers of 16 PC__TCH values. */
#define PC__TCH 32

static void pc__ilv16(const uint16_t *PC__RESTRICT a, const uint16_t *PC__RESTRICT b, int n,
                      uint16_t *PC__RESTRICT o)
{
    int i;
    for (i = 0; i < n; i++) { o[2 * i] = a[i]; o[2 * i + 1] = b[i]; }
}

static void pc__ilv8(const unsigned char *PC__RESTRICT a, const unsigned char *PC__RESTRICT b, int n,
                     uint16_t *PC__RESTRICT o)
{
    int i;
    for (i = 0; i < n; i++) { o[2 * i] = a[i]; o[2 * i + 1] = b[i]; }
}

/* Columns x0..x0+n-1 (n <= PC__TCH) of the PC__BT rows at rows[j] (u8 if
   !is16) into the tile t (column 0 at t). */
static void pc__tile_in(const void *const *rows, int is16, int x0, int n, uint16_t *t)
{
    uint16_t X[PC__BT * PC__TCH], Y[PC__BT * PC__TCH];
    int j;
    for (j = 0; j < 8; j++) {
        if (is16)
            pc__ilv16((const uint16_t *)rows[j] + x0, (const uint16_t *)rows[j + 8] + x0, n, X + 2 * j * n);
        else
            pc__ilv8((const unsigned char *)rows[j] + x0, (const unsigned char *)rows[j + 8] + x0, n, X + 2 * j * n);
    }
    for (j = 0; j < 4; j++) pc__ilv16(X + 2 * j * n, X + 2 * (j + 4) * n, 2 * n, Y + 4 * j * n);
    for (j = 0; j < 2; j++) pc__ilv16(Y + 4 * j * n, Y + 4 * (j + 2) * n, 4 * n, X + 8 * j * n);
    pc__ilv16(X, X + 8 * n, 8 * n, t + (size_t)x0 * PC__BT);
}

/* The inverse, columns x0..x0+15 of tile t to rows[j], j < nrows: a 16 x 16
   block is its own transpose under the same four rounds (the perfect
   shuffle of 256 values moves index i to 16 i mod 255, so 16 x + j to
   16 j + x); fewer columns (the right end) one by one. */
static void pc__tile_out(const uint16_t *t, int x0, int n, uint16_t *const *rows, int nrows)
{
    const uint16_t *blk = t + (size_t)x0 * PC__BT;
    int j, x;
    if (n == PC__BT) {
        uint16_t X[PC__BT * PC__BT], Y[PC__BT * PC__BT];
        pc__ilv16(blk, blk + 128, 128, X);
        pc__ilv16(X, X + 128, 128, Y);
        pc__ilv16(Y, Y + 128, 128, X);
        pc__ilv16(X, X + 128, 128, Y);
        for (j = 0; j < nrows; j++) memcpy(rows[j] + x0, Y + PC__BT * j, PC__BT * sizeof(uint16_t));
        return;
    }
    for (j = 0; j < nrows; j++)
        for (x = 0; x < n; x++) rows[j][x0 + x] = blk[x * PC__BT + j];
}

/* In-register tile transposes (x86: AVX2, else SSE2; PANELCUT_NO_SIMD, or
   another target, keeps the interleave loops above): the same values
   moved, so the same outputs. A 16 x 16 block of u16 as two 8 x 8 ones per 256-bit
   register (128-bit lane 0: rows or columns 0..7, lane 1: 8..15), each
   transposed within its lanes by three rounds of unpacks. */
#if defined(__AVX2__) && !defined(PANELCUT_NO_SIMD)
#include <immintrin.h>
#define PC__GAUSS_AVX2 1
#define PC__GAUSS_TR16 1

/* v[j] = element j of each lane's 8 x 8 block as rows: afterwards v[k] =
   column k (in each 128-bit lane on its own). */
static void pc__tr8x2(__m256i *v)
{
    __m256i a0 = _mm256_unpacklo_epi16(v[0], v[1]), a1 = _mm256_unpackhi_epi16(v[0], v[1]);
    __m256i a2 = _mm256_unpacklo_epi16(v[2], v[3]), a3 = _mm256_unpackhi_epi16(v[2], v[3]);
    __m256i a4 = _mm256_unpacklo_epi16(v[4], v[5]), a5 = _mm256_unpackhi_epi16(v[4], v[5]);
    __m256i a6 = _mm256_unpacklo_epi16(v[6], v[7]), a7 = _mm256_unpackhi_epi16(v[6], v[7]);
    __m256i b0 = _mm256_unpacklo_epi32(a0, a2), b1 = _mm256_unpackhi_epi32(a0, a2);
    __m256i b2 = _mm256_unpacklo_epi32(a1, a3), b3 = _mm256_unpackhi_epi32(a1, a3);
    __m256i b4 = _mm256_unpacklo_epi32(a4, a6), b5 = _mm256_unpackhi_epi32(a4, a6);
    __m256i b6 = _mm256_unpacklo_epi32(a5, a7), b7 = _mm256_unpackhi_epi32(a5, a7);
    v[0] = _mm256_unpacklo_epi64(b0, b4); v[1] = _mm256_unpackhi_epi64(b0, b4);
    v[2] = _mm256_unpacklo_epi64(b1, b5); v[3] = _mm256_unpackhi_epi64(b1, b5);
    v[4] = _mm256_unpacklo_epi64(b2, b6); v[5] = _mm256_unpackhi_epi64(b2, b6);
    v[6] = _mm256_unpacklo_epi64(b3, b7); v[7] = _mm256_unpackhi_epi64(b3, b7);
}

static __m256i pc__ld2x128(const void *lo, const void *hi)
{
    return _mm256_inserti128_si256(_mm256_castsi128_si256(_mm_loadu_si128((const __m128i *)lo)),
                                   _mm_loadu_si128((const __m128i *)hi), 1);
}

/* Columns x0..x0+15 of the PC__BT rows (u8 if !is16) to t (column x0 at t): A[j] =
   columns 0..7 of rows j, j + 8, B[j] columns 8..15; transposed, A[k] is
   column k and B[k] column k + 8. */
static void pc__tile_in16(const void *const *rows, int is16, int x0, uint16_t *t)
{
    __m256i A[8], B[8];
    int j;
    if (is16) {
        for (j = 0; j < 8; j++) {
            const uint16_t *p = (const uint16_t *)rows[j] + x0, *q = (const uint16_t *)rows[j + 8] + x0;
            A[j] = pc__ld2x128(p, q);
            B[j] = pc__ld2x128(p + 8, q + 8);
        }
    } else {
        const __m256i z = _mm256_setzero_si256();
        for (j = 0; j < 8; j++) {
            __m256i v = pc__ld2x128((const unsigned char *)rows[j] + x0, (const unsigned char *)rows[j + 8] + x0);
            A[j] = _mm256_unpacklo_epi8(v, z);
            B[j] = _mm256_unpackhi_epi8(v, z);
        }
    }
    pc__tr8x2(A);
    pc__tr8x2(B);
    for (j = 0; j < 8; j++) {
        _mm256_storeu_si256((__m256i *)(void *)(t + j * PC__BT), A[j]);
        _mm256_storeu_si256((__m256i *)(void *)(t + (j + 8) * PC__BT), B[j]);
    }
}

/* pc__box_tpass for u8 pixels (q8) in 16-bit lanes, one register per
   column, the same operations as the portable loop (which gcc widens to
   32-bit lanes for pl). */
static void pc__box_tpass8v(const uint16_t *in, int w, int r, uint16_t *out)
{
    int width = 2 * r + 1, x, k;
    uint32_t recip = (uint32_t)((((uint64_t)1 << 24) + (uint64_t)width / 2) / (uint64_t)width);
    const __m256i rh = _mm256_set1_epi16((short)(recip >> 16)), rl = _mm256_set1_epi16((short)(recip & 65535u));
    __m256i s = _mm256_setzero_si256();
    for (k = -r; k <= r; k++) s = _mm256_add_epi16(s, _mm256_loadu_si256((const __m256i *)(const void *)(in + k * PC__BT)));
    for (x = 0; x < w; x++) {
        __m256i a = _mm256_loadu_si256((const __m256i *)(const void *)(in + (x + r + 1) * PC__BT));
        __m256i b = _mm256_loadu_si256((const __m256i *)(const void *)(in + (x - r) * PC__BT));
        __m256i o = _mm256_add_epi16(_mm256_add_epi16(_mm256_mullo_epi16(s, rh), _mm256_mulhi_epu16(s, rl)),
                                     _mm256_srli_epi16(_mm256_mullo_epi16(s, rl), 15));
        _mm256_storeu_si256((__m256i *)(void *)(out + x * PC__BT), o);
        s = _mm256_add_epi16(s, _mm256_sub_epi16(a, b));
    }
}

/* The inverse for a whole 16 x 16 block blk (to columns x0..x0+15): A[i] = rows 0..7 of columns i,
   i + 8, B[i] rows 8..15; transposed, A[k] is row k, B[k] row k + 8. */
static void pc__tile_out16(const uint16_t *blk, int x0, uint16_t *const *rows, int nrows)
{
    __m256i A[8], B[8];
    int j;
    for (j = 0; j < 8; j++) {
        A[j] = pc__ld2x128(blk + j * PC__BT, blk + (j + 8) * PC__BT);
        B[j] = pc__ld2x128(blk + j * PC__BT + 8, blk + (j + 8) * PC__BT + 8);
    }
    pc__tr8x2(A);
    pc__tr8x2(B);
    for (j = 0; j < nrows; j++)
        _mm256_storeu_si256((__m256i *)(void *)(rows[j] + x0), j < 8 ? A[j] : B[j - 8]);
}
#elif defined(__SSE2__) && !defined(PANELCUT_NO_SIMD)
/* x86 without AVX2 (SSE2 is part of x86-64): the 16 x 16 block as four
   8 x 8 ones, each transposed by the same three rounds of unpacks. */
#include <emmintrin.h>
#define PC__GAUSS_TR16 1

/* v[j] = row j of an 8 x 8 block; afterwards v[k] = column k. */
static void pc__tr8(__m128i *v)
{
    __m128i a0 = _mm_unpacklo_epi16(v[0], v[1]), a1 = _mm_unpackhi_epi16(v[0], v[1]);
    __m128i a2 = _mm_unpacklo_epi16(v[2], v[3]), a3 = _mm_unpackhi_epi16(v[2], v[3]);
    __m128i a4 = _mm_unpacklo_epi16(v[4], v[5]), a5 = _mm_unpackhi_epi16(v[4], v[5]);
    __m128i a6 = _mm_unpacklo_epi16(v[6], v[7]), a7 = _mm_unpackhi_epi16(v[6], v[7]);
    __m128i b0 = _mm_unpacklo_epi32(a0, a2), b1 = _mm_unpackhi_epi32(a0, a2);
    __m128i b2 = _mm_unpacklo_epi32(a1, a3), b3 = _mm_unpackhi_epi32(a1, a3);
    __m128i b4 = _mm_unpacklo_epi32(a4, a6), b5 = _mm_unpackhi_epi32(a4, a6);
    __m128i b6 = _mm_unpacklo_epi32(a5, a7), b7 = _mm_unpackhi_epi32(a5, a7);
    v[0] = _mm_unpacklo_epi64(b0, b4); v[1] = _mm_unpackhi_epi64(b0, b4);
    v[2] = _mm_unpacklo_epi64(b1, b5); v[3] = _mm_unpackhi_epi64(b1, b5);
    v[4] = _mm_unpacklo_epi64(b2, b6); v[5] = _mm_unpackhi_epi64(b2, b6);
    v[6] = _mm_unpacklo_epi64(b3, b7); v[7] = _mm_unpackhi_epi64(b3, b7);
}

/* As the AVX2 pc__tile_in16: columns x0..x0+15 of the rows to t (column x0
   at t), sub-block (rows rb..rb+7, columns cb..cb+7) by sub-block. */
static void pc__tile_in16(const void *const *rows, int is16, int x0, uint16_t *t)
{
    __m128i v[8];
    const __m128i z = _mm_setzero_si128();
    int rb, cb, j;
    for (rb = 0; rb < PC__BT; rb += 8)
        for (cb = 0; cb < PC__BT; cb += 8) {
            for (j = 0; j < 8; j++)
                v[j] = is16 ? _mm_loadu_si128((const __m128i *)(const void *)((const uint16_t *)rows[rb + j] + x0 + cb))
                            : _mm_unpacklo_epi8(_mm_loadl_epi64((const __m128i *)(const void *)(
                                                    (const unsigned char *)rows[rb + j] + x0 + cb)), z);
            pc__tr8(v);
            for (j = 0; j < 8; j++) _mm_storeu_si128((__m128i *)(void *)(t + (cb + j) * PC__BT + rb), v[j]);
        }
}

/* As the AVX2 pc__tile_out16 (blk: the block's column 0). */
static void pc__tile_out16(const uint16_t *blk, int x0, uint16_t *const *rows, int nrows)
{
    __m128i v[8];
    int rb, cb, j;
    for (rb = 0; rb < nrows; rb += 8)
        for (cb = 0; cb < PC__BT; cb += 8) {
            for (j = 0; j < 8; j++) v[j] = _mm_loadu_si128((const __m128i *)(const void *)(blk + (cb + j) * PC__BT + rb));
            pc__tr8(v);
            for (j = 0; j < 8 && rb + j < nrows; j++) _mm_storeu_si128((__m128i *)(void *)(rows[rb + j] + x0 + cb), v[j]);
        }
}
#endif

/* Replicates columns 0 and w-1 of a transposed tile to -r..-1 and w..w+r
   (one body for the 16- and 32-bit tiles). */
#define PC__BOX_TEDGE(name, T)                                                          \
    static void name(T *t, int w, int r)                                                \
    {                                                                                   \
        int i, j;                                                                       \
        for (i = 1; i <= r; i++)                                                        \
            for (j = 0; j < PC__BT; j++) t[-i * PC__BT + j] = t[j];                     \
        for (i = 0; i <= r; i++)                                                        \
            for (j = 0; j < PC__BT; j++) t[(w + i) * PC__BT + j] = t[(w - 1) * PC__BT + j]; \
    }
PC__BOX_TEDGE(pc__box_tedge, uint16_t)
PC__BOX_TEDGE(pc__box_tedge32, uint32_t)

/* The box path as a row pipeline: horizontal passes (three running sums
   per row, PC__BT rows at a time), then three vertical running-sum stages,
   each keeping a ring of the input rows it still needs. Memory is O(w r),
   never a plane, and the cost per pixel does not depend on sigma. The last
   stage's rounding folds the u8 plane's / 2^8 (sh = 32, else 24). */
typedef struct pc__vstage {
    int r, L, got, out;
    uint16_t *ring;   /* stage 0: input row i at slot i % L */
    uint32_t *ring32; /* stages 1, 2 */
    uint32_t *acc;
    uint64_t recip;
} pc__vstage;

typedef struct pc__boxpipe {
    const void *src;
    size_t ss;
    int is16, w, h;
    void *dst; /* the output plane, stride ds */
    size_t ds;
    int rad[3], toff; /* toff: columns before column 0 in ta, tb */
    uint16_t *ta, *tb; /* transposed tiles, (w + 2 toff) PC__BT */
    uint32_t *tc;
    pc__vstage st[3];
} pc__boxpipe;

/* Makes source rows up to upto (< h) available to the first vertical stage:
   the three horizontal passes of each row, PC__BT rows at a time (lanes
   past the last row repeat it). */
static void pc__box_feed_src(pc__boxpipe *p, int upto)
{
    pc__vstage *v = &p->st[0];
    int w = p->w, off = p->toff, x, j;
    uint16_t *ta = p->ta + (size_t)off * PC__BT, *tb = p->tb + (size_t)off * PC__BT;
    uint32_t *tc = p->tc + (size_t)off * PC__BT;
    while (v->got <= upto) {
        int n = p->h - v->got < PC__BT ? p->h - v->got : PC__BT;
        const void *rows[PC__BT];
        uint16_t *orows[PC__BT];
        for (j = 0; j < PC__BT; j++) {
            size_t y = (size_t)(v->got + (j < n ? j : n - 1));
            rows[j] = p->is16 ? (const void *)((const uint16_t *)p->src + y * p->ss)
                              : (const void *)((const unsigned char *)p->src + y * p->ss);
            orows[j] = v->ring + (size_t)((v->got + j) % v->L) * (size_t)w;
        }
        x = 0;
#ifdef PC__GAUSS_TR16
        for (; x + PC__BT <= w; x += PC__BT) pc__tile_in16(rows, p->is16, x, ta + (size_t)x * PC__BT);
#endif
        for (; x < w; x += PC__TCH) pc__tile_in(rows, p->is16, x, w - x < PC__TCH ? w - x : PC__TCH, ta);
        pc__box_tedge(ta, w, p->rad[0]);
#ifdef PC__GAUSS_AVX2
        if (!p->is16) pc__box_tpass8v(ta, w, p->rad[0], tb);
        else
#endif
        pc__box_tpass(ta, w, p->rad[0], !p->is16, tb);
        pc__box_tedge(tb, w, p->rad[1]);
        pc__box_tpass_to32(tb, w, p->rad[1], tc);
        pc__box_tedge32(tc, w, p->rad[2]);
        pc__box_tpass_from32(tc, w, p->rad[2], tb);
        x = 0;
#ifdef PC__GAUSS_TR16
        for (; x + PC__BT <= w; x += PC__BT) pc__tile_out16(tb + (size_t)x * PC__BT, x, orows, n);
#endif
        for (; x < w; x += PC__BT) pc__tile_out(tb, x, w - x < PC__BT ? w - x : PC__BT, orows, n);
        v->got += n;
    }
}

/* Output rows a vertical stage makes per step (fewer at the bottom): the
   running sums stay in registers across them. */
#define PC__VK 4

/* The last input row stage s needs for its next step. */
static int pc__box_need(const pc__boxpipe *p, int s)
{
    const pc__vstage *v = &p->st[s];
    return v->out + v->r + PC__VK >= p->h ? p->h - 1 : v->out + v->r + PC__VK;
}

/* Vertical stage kernels, per input type TI (u16: stage 0's ring, from the
   tile transposes; u32: the rings of stages 1 and 2, so their loads and
   stores need no widening or packing) and output type TO (u32 ring, u16
   plane, u8 plane with sh = 32: constants C, S3 of PC__BOX_NORM). The four
   row one: row k is acc + the rows a_j - b_j added for j < k, normalised.
   Functions, so that the compiler takes the pointers' restrict. */
#define PC__BOX_VKERNELS(name, TI, TO, C, S3)                                                  \
static void name##4(const TI *PC__RESTRICT a0, const TI *PC__RESTRICT a1,                     \
                    const TI *PC__RESTRICT a2, const TI *PC__RESTRICT a3,                     \
                    const TI *PC__RESTRICT b0, const TI *PC__RESTRICT b1,                     \
                    const TI *PC__RESTRICT b2, const TI *PC__RESTRICT b3,                     \
                    TO *PC__RESTRICT o0, TO *PC__RESTRICT o1, TO *PC__RESTRICT o2,            \
                    TO *PC__RESTRICT o3, uint32_t *PC__RESTRICT acc, int w, uint32_t rh,      \
                    uint32_t rl)                                                               \
{                                                                                              \
    int x;                                                                                     \
    for (x = 0; x < w; x++) {                                                                  \
        uint32_t sx = acc[x];                                                                  \
        o0[x] = (TO)(PC__BOX_NORM(sx, rh, rl, C, S3)); sx += (uint32_t)a0[x] - b0[x];          \
        o1[x] = (TO)(PC__BOX_NORM(sx, rh, rl, C, S3)); sx += (uint32_t)a1[x] - b1[x];          \
        o2[x] = (TO)(PC__BOX_NORM(sx, rh, rl, C, S3)); sx += (uint32_t)a2[x] - b2[x];          \
        o3[x] = (TO)(PC__BOX_NORM(sx, rh, rl, C, S3)); sx += (uint32_t)a3[x] - b3[x];          \
        acc[x] = sx;                                                                           \
    }                                                                                          \
}                                                                                              \
static void name##1(const TI *PC__RESTRICT a, const TI *PC__RESTRICT b, TO *PC__RESTRICT o,   \
                    uint32_t *PC__RESTRICT acc, int w, uint32_t rh, uint32_t rl)              \
{                                                                                              \
    int x;                                                                                     \
    for (x = 0; x < w; x++) {                                                                  \
        uint32_t sx = acc[x];                                                                  \
        o[x] = (TO)(PC__BOX_NORM(sx, rh, rl, C, S3));                                          \
        acc[x] = sx + a[x] - b[x];                                                             \
    }                                                                                          \
}

PC__BOX_VKERNELS(pc__box_v16to32_, uint16_t, uint32_t, 1u << 15, 16)
PC__BOX_VKERNELS(pc__box_v32to32_, uint32_t, uint32_t, 1u << 15, 16)
PC__BOX_VKERNELS(pc__box_v32to16_, uint32_t, uint16_t, 1u << 15, 16)
PC__BOX_VKERNELS(pc__box_v32to8_, uint32_t, unsigned char, 1u << 23, 24)

/* Ring row i of stage s (u16 for stage 0, else u32). */
static void *pc__box_ring(const pc__boxpipe *p, int s, int i)
{
    const pc__vstage *v = &p->st[s];
    size_t off = (size_t)(i % v->L) * (size_t)p->w;
    if (s == 0) return v->ring + off;
    return v->ring32 + off;
}

/* Next step of vertical stage s: output rows out..out+n-1 (n = PC__VK, or
   what is left) into the ring of stage s + 1 or the plane (u8 for a u8
   plane, sh = 32, else u16); its input rows up to pc__box_need(p, s) are in
   its ring. Per row: the normalised sum (as in pc__box_tpass), then acc
   moves one row down. */
static void pc__box_emit(pc__boxpipe *p, int s)
{
    pc__vstage *v = &p->st[s];
    int y = v->out, r = v->r, h = p->h, w = p->w, x, k, n = h - y < PC__VK ? h - y : PC__VK;
    uint32_t rl = (uint32_t)v->recip & 255u, rh = (uint32_t)(v->recip >> 8);
    uint32_t *PC__RESTRICT acc = v->acc;
    void *ra[PC__VK], *rb[PC__VK], *ro[PC__VK];
    if (y == 0) {
        for (x = 0; x < w; x++) acc[x] = 0;
        for (k = -r; k <= r; k++) {
            int yy = k < 0 ? 0 : k >= h ? h - 1 : k;
            if (s == 0) {
                const uint16_t *q = (const uint16_t *)pc__box_ring(p, 0, yy);
                for (x = 0; x < w; x++) acc[x] += q[x];
            } else {
                const uint32_t *q = (const uint32_t *)pc__box_ring(p, s, yy);
                for (x = 0; x < w; x++) acc[x] += q[x];
            }
        }
    }
    for (k = 0; k < n; k++) {
        int hi = y + k + r + 1 >= h ? h - 1 : y + k + r + 1, lo = y + k - r < 0 ? 0 : y + k - r;
        ra[k] = pc__box_ring(p, s, hi);
        rb[k] = pc__box_ring(p, s, lo);
        if (s < 2) ro[k] = pc__box_ring(p, s + 1, p->st[s + 1].got + k);
        else if (p->is16) ro[k] = (uint16_t *)p->dst + (size_t)(y + k) * p->ds;
        else ro[k] = (unsigned char *)p->dst + (size_t)(y + k) * p->ds;
    }
#define PC__BOX_CALL(name, TI, TO)                                                              \
    if (n == PC__VK)                                                                           \
        name##4((const TI *)ra[0], (const TI *)ra[1], (const TI *)ra[2], (const TI *)ra[3],    \
                (const TI *)rb[0], (const TI *)rb[1], (const TI *)rb[2], (const TI *)rb[3],    \
                (TO *)ro[0], (TO *)ro[1], (TO *)ro[2], (TO *)ro[3], acc, w, rh, rl);           \
    else                                                                                       \
        for (k = 0; k < n; k++) name##1((const TI *)ra[k], (const TI *)rb[k], (TO *)ro[k], acc, w, rh, rl);
    if (s == 0) { PC__BOX_CALL(pc__box_v16to32_, uint16_t, uint32_t) }
    else if (s == 1) { PC__BOX_CALL(pc__box_v32to32_, uint32_t, uint32_t) }
    else if (p->is16) { PC__BOX_CALL(pc__box_v32to16_, uint32_t, uint16_t) }
    else { PC__BOX_CALL(pc__box_v32to8_, uint32_t, unsigned char) }
#undef PC__BOX_CALL
    v->out += n;
    if (s < 2) p->st[s + 1].got += n;
}

/* The whole pipeline: each stage steps when the stage below waits for it
   (a loop, not recursion: bounded stack for embedded builds). Stage s's
   ring holds the rows it still needs and the next step's: 2r + 2 PC__VK + 1
   (stage 0: 2r + PC__VK + PC__BT + 2, it gets PC__BT rows at a time). */
static void pc__box_run(pc__boxpipe *p)
{
    while (p->st[2].out < p->h) {
        int s = 2;
        while (s > 0 && p->st[s].got <= pc__box_need(p, s)) s--;
        if (s == 0 && p->st[0].got <= pc__box_need(p, 0)) pc__box_feed_src(p, pc__box_need(p, 0));
        pc__box_emit(p, s);
    }
}

/* Exact kernel (sigma <= PC_GAUSS_EXACT_MAX), taps t[0..R] (t[0] the
   centre), one set of kernels per radius R (a constant: the tap loop
   unrolls, the pixel loop vectorises), picked from tables by R. The rows
   between the passes are u32 (the horizontal results, < 2^16): the vertical
   kernel's loads then need no widening (with u16 rows gcc widens every load
   by halves, in more instructions than the arithmetic).

   Horizontal, u16 pixels: one padded row pc[-R..w+R-1], the tap sum in a
   32-bit register, rounded >> 14 into o.

   Horizontal, u8 pixels (in pc as u16), in 16-bit lanes and exact: with
   s_0 = p[x], s_k = p[x-k] + p[x+k] <= 510 and S = sum t_k s_k < 2^22, the
   result is (S + 2^5) >> 6. The low 16 bits of S are lo = sum t_k s_k mod
   2^16 (16-bit products and sums, wrapping); e = sum floor(t_k s_k / 2^7)
   (the high halves of (4 t_k) (s_k 2^7): both factors < 2^16, as every tap
   is below 2^14: the centre is 2^14 minus the others, and t_1 > 1000 for
   sigma >= 0.5) is at most R below F = floor(S / 2^7), and F = e + ((lo >>
   7) - e mod 2^9), since lo >> 7 = F mod 2^9. Then (S + 2^5) >> 6 = 2 F +
   ((lo mod 2^7 + 2^5) >> 6) < 2^16. e < 2^15 and no sum but lo wraps.

   Vertical: rows y-R..y+R+1 of the ring (at ring + off[0..2R+1]), two
   output rows (y, y+1) per step from the same loads, rounded >> VS (14 for
   u16 planes, 22 for u8: the u8 horizontal pass kept 8 more bits). Sums <
   2^30: no overflow, the same sums in any order, so the same results as
   one row at a time. */
#define PC__GAUSS_HKERNELS(R)                                                                  \
static void pc__gauss_h##R(const uint16_t *PC__RESTRICT pc, int w, const uint32_t *tp,        \
                           uint32_t *PC__RESTRICT o)                                           \
{                                                                                              \
    uint32_t t[R + 1];                                                                         \
    int x, k;                                                                                  \
    for (k = 0; k <= R; k++) t[k] = tp[k];                                                     \
    for (x = 0; x < w; x++) {                                                                  \
        uint32_t sum = t[0] * pc[x];                                                           \
        for (k = 1; k <= R; k++) sum += t[k] * ((uint32_t)pc[x - k] + pc[x + k]);             \
        o[x] = (sum + (1u << (PC_GAUSS_SHIFT - 1))) >> PC_GAUSS_SHIFT;                         \
    }                                                                                          \
}                                                                                              \
static void pc__gauss_hb##R(const uint16_t *PC__RESTRICT pc, int w, const uint32_t *tp,       \
                            uint32_t *PC__RESTRICT o)                                          \
{                                                                                              \
    uint16_t tl[R + 1], th[R + 1];                                                             \
    int x, k;                                                                                  \
    for (k = 0; k <= R; k++) { tl[k] = (uint16_t)tp[k]; th[k] = (uint16_t)(tp[k] << 2); }     \
    for (x = 0; x < w; x++) {                                                                  \
        uint16_t s = pc[x], lo, e, d;                                                          \
        lo = (uint16_t)((uint32_t)tl[0] * s);                                                  \
        e = (uint16_t)(((uint32_t)th[0] * (uint16_t)(s << 7)) >> 16);                          \
        for (k = 1; k <= R; k++) {                                                             \
            s = (uint16_t)(pc[x - k] + pc[x + k]);                                             \
            lo = (uint16_t)(lo + (uint16_t)((uint32_t)tl[k] * s));                             \
            e = (uint16_t)(e + (uint16_t)(((uint32_t)th[k] * (uint16_t)(s << 7)) >> 16));      \
        }                                                                                      \
        d = (uint16_t)((uint16_t)((lo >> 7) - e) & 511u);                                      \
        o[x] = (uint16_t)(2u * (uint16_t)(e + d) + (((lo & 127u) + 32u) >> 6));                \
    }                                                                                          \
}
#define PC__GAUSS_VKERNEL(R, SFX, TO, VS)                                                      \
static void pc__gauss_v##SFX##R(const uint32_t *PC__RESTRICT ring, const size_t *off, int w,   \
                                const uint32_t *tp, TO *PC__RESTRICT d0, TO *PC__RESTRICT d1)  \
{                                                                                              \
    const uint32_t *q[2 * R + 2];                                                              \
    uint32_t t[R + 1];                                                                         \
    int x, k;                                                                                  \
    for (k = 0; k <= R; k++) t[k] = tp[k];                                                     \
    for (k = 0; k <= 2 * R + 1; k++) q[k] = ring + off[k];                                     \
    for (x = 0; x < w; x++) {                                                                  \
        uint32_t a = t[0] * q[R][x], b = t[0] * q[R + 1][x];                                   \
        for (k = 1; k <= R; k++) {                                                             \
            a += t[k] * (q[R - k][x] + q[R + k][x]);                                           \
            b += t[k] * (q[R + 1 - k][x] + q[R + 1 + k][x]);                                   \
        }                                                                                      \
        d0[x] = (TO)((a + (1u << (VS - 1))) >> VS);                                            \
        d1[x] = (TO)((b + (1u << (VS - 1))) >> VS);                                            \
    }                                                                                          \
}
#define PC__GAUSS_KERNELS(R) PC__GAUSS_HKERNELS(R)                                             \
    PC__GAUSS_VKERNEL(R, 16_, uint16_t, PC_GAUSS_SHIFT)                                        \
    PC__GAUSS_VKERNEL(R, 8_, unsigned char, (PC_GAUSS_SHIFT + 8))
PC__GAUSS_KERNELS(1) PC__GAUSS_KERNELS(2) PC__GAUSS_KERNELS(3)
PC__GAUSS_KERNELS(4) PC__GAUSS_KERNELS(5) PC__GAUSS_KERNELS(6)
PC__GAUSS_KERNELS(7) PC__GAUSS_KERNELS(8) PC__GAUSS_KERNELS(9)

typedef void (*pc__gauss_hfn)(const uint16_t *, int, const uint32_t *, uint32_t *);
typedef pc__gauss_hfn pc__gauss_hbfn;
typedef void (*pc__gauss_v16fn)(const uint32_t *, const size_t *, int, const uint32_t *, uint16_t *, uint16_t *);
typedef void (*pc__gauss_v8fn)(const uint32_t *, const size_t *, int, const uint32_t *, unsigned char *,
                               unsigned char *);
#define PC__GAUSS_TABLE(type, name, pre)                                                       \
    static const type name[9] = { pre##1, pre##2, pre##3, pre##4, pre##5, pre##6, pre##7, pre##8, pre##9 };
PC__GAUSS_TABLE(pc__gauss_hfn, pc__gauss_htab, pc__gauss_h)
PC__GAUSS_TABLE(pc__gauss_hbfn, pc__gauss_hbtab, pc__gauss_hb)
PC__GAUSS_TABLE(pc__gauss_v16fn, pc__gauss_v16tab, pc__gauss_v16_)
PC__GAUSS_TABLE(pc__gauss_v8fn, pc__gauss_v8tab, pc__gauss_v8_)

/* Gaussian blur of a u8 (is16 = 0) or u16 plane; dst may be src. s8 is the
   range-checked Q8 sigma. Exact sampled kernel up to PC_GAUSS_EXACT_MAX
   (a ring of 2r+2 horizontally filtered rows), three running-sum box passes
   above. Both stream rows, so in-place works: row y of dst is written after
   every source row it depends on has been read, and later reads are below. */
static pc_status pc__gauss(pc__mem *m, const void *src, size_t ss, void *dst, size_t ds,
                           int is16, int w, int h, int32_t s8)
{
    uint16_t *ring = NULL, *pad = NULL, *rowb = NULL;
    uint32_t *acc = NULL;
    int y, k, i;
    pc_status st = PC_OK;
    if (s8 <= PC_GAUSS_EXACT_MAX * 256) {
        int32_t taps[2 * 9 + 1];
        uint32_t tp[9 + 1];
        size_t off[2 * 9 + 2];
        uint32_t *ring32;
        int r = pc__gauss_radius(s8), L = 2 * r + 2, got = 0;
        pc__gauss_hfn hf = pc__gauss_htab[r - 1];
        pc__gauss_hbfn hbf = pc__gauss_hbtab[r - 1];
        pc__gauss_v16fn v16 = pc__gauss_v16tab[r - 1];
        pc__gauss_v8fn v8 = pc__gauss_v8tab[r - 1];
        pc__gauss_make_taps(s8, r, taps);
        for (k = 0; k <= r; k++) tp[k] = (uint32_t)taps[r + k];
        ring = (uint16_t *)pc__alloc_n(m, (size_t)L * (size_t)w, sizeof(uint32_t));
        pad = (uint16_t *)pc__alloc_n(m, (size_t)w + 2 * (size_t)r + 1, sizeof(uint16_t));
        if (!ring || !pad) { st = PC_ERR_NOMEM; goto done; }
        ring32 = (uint32_t *)(void *)ring;
        /* two output rows a step (rows y, y + 1; a ring of 2r + 2 rows);
           when h is odd the last step's second row goes to pad, which the
           horizontal passes no longer need */
        for (y = 0; y < h; y += 2) {
            int need = y + 1 + r < h - 1 ? y + 1 + r : h - 1;
            while (got <= need) { /* horizontal pass of source row got */
                uint32_t *o = ring32 + (size_t)(got % L) * (size_t)w;
                pc__load_pad(src, is16, (size_t)got * ss, w, r, pad);
                if (is16) hf(pad + r, w, tp, o);
                else hbf(pad + r, w, tp, o);
                got++;
            }
            for (k = -r; k <= r + 1; k++) {
                int yy = y + k < 0 ? 0 : y + k >= h ? h - 1 : y + k;
                off[r + k] = (size_t)(yy % L) * (size_t)w;
            }
            if (is16) {
                uint16_t *d0 = (uint16_t *)dst + (size_t)y * ds;
                v16(ring32, off, w, tp, d0, y + 1 < h ? d0 + ds : pad);
            } else {
                unsigned char *d0 = (unsigned char *)dst + (size_t)y * ds;
                v8(ring32, off, w, tp, d0, y + 1 < h ? d0 + ds : (unsigned char *)(void *)pad);
            }
        }
    } else {
        pc__boxpipe p;
        size_t rows = 0;
        int rmax;
        pc__box_radii(s8, p.rad);
        rmax = p.rad[0] > p.rad[1] ? p.rad[0] : p.rad[1];
        if (p.rad[2] > rmax) rmax = p.rad[2];
        p.src = src; p.ss = ss; p.is16 = is16; p.w = w; p.h = h;
        for (i = 0; i < 3; i++) {
            pc__vstage *v = &p.st[i];
            int width = 2 * p.rad[i] + 1;
            v->r = p.rad[i];
            v->L = 2 * p.rad[i] + (i == 0 ? PC__VK + PC__BT + 2 : 2 * PC__VK + 1);
            v->got = v->out = 0;
            v->recip = (((uint64_t)1 << 24) + (uint64_t)width / 2) / (uint64_t)width;
            rows += (size_t)v->L * (i == 0 ? 1u : 2u); /* in u16 rows */
        }
        /* same allocation order as the exact path, freed in reverse (stack
           order, for pc_block_allocator) */
        /* u32 rings of stages 1 and 2 first (aligned), then stage 0's u16 one */
        ring = (uint16_t *)pc__alloc_n(m, rows, (size_t)w * sizeof(uint16_t));
        p.toff = rmax + 1;
        pad = (uint16_t *)pc__alloc_n(m, (size_t)w + 2 * (size_t)p.toff, PC__BT * sizeof(uint16_t));
        acc = (uint32_t *)pc__alloc_n(m, 3 * (size_t)w, sizeof(uint32_t));
        /* rowb: the u32 tile tc, then the u16 tile tb */
        rowb = (uint16_t *)pc__alloc_n(m, 3 * ((size_t)w + 2 * (size_t)p.toff), PC__BT * sizeof(uint16_t));
        if (!ring || !pad || !rowb || !acc) { st = PC_ERR_NOMEM; goto done; }
        p.ta = pad;
        p.tc = (uint32_t *)(void *)rowb;
        p.tb = (uint16_t *)(void *)(p.tc + ((size_t)w + 2 * (size_t)p.toff) * PC__BT);
        {
            uint32_t *q32 = (uint32_t *)(void *)ring;
            for (i = 1; i < 3; i++) {
                p.st[i].ring32 = q32;
                q32 += (size_t)p.st[i].L * (size_t)w;
            }
            p.st[0].ring = (uint16_t *)(void *)q32;
            p.st[0].ring32 = NULL;
            for (i = 0; i < 3; i++) p.st[i].acc = acc + (size_t)i * (size_t)w;
        }
        p.dst = dst; p.ds = ds;
        pc__box_run(&p);
    }
done:
    pc__free(m, rowb);
    pc__free(m, acc);
    pc__free(m, pad);
    pc__free(m, ring);
    return st;
}

static pc_status pc__gauss_entry(const void *src, int w, int h, int ss, void *dst, int ds,
                                 pc_real sigma, const pc_allocator *a, int is16)
{
    pc__mem m;
    int32_t s8;
    pc_status s;
    if (!src || !dst) return PC_ERR_ARG;
    if (!pc__plane_ok(w, h, ss) || !pc__plane_ok(w, h, ds)) return PC_ERR_SIZE;
    s = pc__sigma_q8(sigma, &s8);
    if (s != PC_OK) return s;
    m = pc__mem_make(a, 0);
    return pc__gauss(&m, src, (size_t)ss, dst, (size_t)ds, is16, w, h, s8);
}

PCDEF pc_status pc_gaussian_u8(const unsigned char *src, int w, int h, int src_stride,
                               unsigned char *dst, int dst_stride, pc_real sigma,
                               const pc_allocator *a)
{
    return pc__gauss_entry(src, w, h, src_stride, dst, dst_stride, sigma, a, 0);
}

PCDEF pc_status pc_gaussian_u16(const uint16_t *src, int w, int h, int src_stride,
                                uint16_t *dst, int dst_stride, pc_real sigma,
                                const pc_allocator *a)
{
    return pc__gauss_entry(src, w, h, src_stride, dst, dst_stride, sigma, a, 1);
}

/* ==== gradient ========================================================== */

PCDEF pc_status pc_gradient(const unsigned char *src, int w, int h, int stride,
                            int16_t *gx, int16_t *gy, uint16_t *mag, int out_stride)
{
    int16_t bx[PC__CH], by[PC__CH];
    uint16_t bm[PC__CH];
#ifndef PANELCUT_FIXED
    int32_t tab[PC__SQT];
#else
    const int32_t *tab = NULL;
#endif
    int x0, y;
    if (!src) return PC_ERR_ARG;
    if (!pc__plane_ok(w, h, stride)) return PC_ERR_SIZE;
    if ((gx || gy || mag) && !pc__plane_ok(w, h, out_stride)) return PC_ERR_SIZE;
    if (!gx && !gy && !mag) return PC_OK;
#ifndef PANELCUT_FIXED
    pc__sqrt_table(tab);
#endif
    for (y = 0; y < h; y++) {
        size_t o = (size_t)y * (size_t)out_stride;
        const unsigned char *a = src + (size_t)stride * (size_t)(y > 0 ? y - 1 : 0);
        const unsigned char *b = src + (size_t)stride * (size_t)y;
        const unsigned char *c = src + (size_t)stride * (size_t)(y + 1 < h ? y + 1 : h - 1);
        for (x0 = 0; x0 < w; x0 += PC__CH) {
            int n = w - x0 < PC__CH ? w - x0 : PC__CH;
            size_t off = o + (size_t)x0;
            pc__sobel16(a, b, c, w, x0, n, gx ? gx + off : bx, gy ? gy + off : by, mag ? mag + off : bm, tab);
        }
    }
    return PC_OK;
}

PCDEF pc_status pc_gradient_blurred(const unsigned char *src, int w, int h, int stride,
                                    pc_real sigma, uint16_t *out, int out_stride,
                                    const pc_allocator *a)
{
    pc__mem m;
    int32_t s8;
    pc_status s;
    if (!src || !out) return PC_ERR_ARG;
    if (!pc__plane_ok(w, h, stride) || !pc__plane_ok(w, h, out_stride)) return PC_ERR_SIZE;
    s = pc__sigma_q8(sigma, &s8);
    if (s != PC_OK) return s;
    s = pc_gradient(src, w, h, stride, NULL, NULL, out, out_stride);
    if (s != PC_OK) return s;
    m = pc__mem_make(a, 0);
    s = pc__gauss(&m, out, (size_t)out_stride, out, (size_t)out_stride, 1, w, h, s8);
    if (s != PC_OK) {
        int y;
        for (y = 0; y < h; y++) memset(out + (size_t)y * (size_t)out_stride, 0, (size_t)w * sizeof(uint16_t));
    }
    return s;
}

/* ==== canny ============================================================= */

/* Non-maximum suppression of row y: mp, mc, mn are the magnitudes of rows
   y-1, y, y+1 padded with a zero on each side. Direction quantised to 4
   sectors by integer tangent tests (tan 22.5 deg = 13573 / 2^15). A pixel
   must exceed the neighbour before it (raster order) and equal or exceed
   the one after it. Writes 0, 1 (weak) or 2 (strong); returns the count of
   non-zero. */
static size_t pc__canny_nms_row(const uint32_t *mp, const uint32_t *mc, const uint32_t *mn,
                                const int32_t *gx, const int32_t *gy, int w,
                                uint32_t lo, uint32_t hi, unsigned char *er)
{
    size_t count = 0;
    int x, x0;
    for (x0 = 0; x0 < w; x0 += 16) {
        int xe = w - x0 < 16 ? w : x0 + 16;
        uint32_t big = 0;
        for (x = x0; x < xe; x++) big = mc[x + 1] > big ? mc[x + 1] : big;
        if (big < lo) { /* the common case: a run below the low threshold */
            for (x = x0; x < xe; x++) er[x] = 0;
            continue;
        }
        for (x = x0; x < xe; x++) {
            uint32_t mv = mc[x + 1];
            unsigned char e = 0;
            if (mv >= lo) {
                int64_t ax = gx[x] < 0 ? -(int64_t)gx[x] : gx[x], ay = gy[x] < 0 ? -(int64_t)gy[x] : gy[x];
                uint32_t n1, n2;
                if (ay * 32768 < ax * 13573) { n1 = mc[x]; n2 = mc[x + 2]; }
                else if (ay * 32768 > ax * 79109) { n1 = mp[x + 1]; n2 = mn[x + 1]; }
                else if ((gx[x] < 0) == (gy[x] < 0)) { n1 = mp[x]; n2 = mn[x + 2]; }
                else { n1 = mp[x + 2]; n2 = mn[x]; }
                if (mv > n1 && mv >= n2) { e = mv >= hi ? 2 : 1; count++; }
            }
            er[x] = e;
        }
    }
    return count;
}

#define PC__MAG_MAX_U8 1443u
#define PC__MAG_MAX_U16 370727u

static pc_status pc__canny(pc__mem *m, const void *src, int is16, int w, int h, size_t stride,
                           int32_t s8, int relative, uint32_t lo, uint32_t hi,
                           int32_t pct16, int32_t ratio16, unsigned char *edges, size_t es)
{
    void *sm = NULL;
    int32_t *gxr = NULL, *gyr = NULL;
    uint32_t *mr = NULL, *hist = NULL, *zero;
    uint32_t *stack = NULL;
    size_t cand = 0, sp;
    size_t wp = (size_t)w + 2;
    int x, y;
    pc_status st = PC_OK;

    if (s8 > 0 && !is16) {
        /* the smoothed u8 image lives in the edge buffer: NMS writes row y
           only after the last gradient row that reads smoothed row y */
        st = pc__gauss(m, src, stride, edges, es, 0, w, h, s8);
        if (st != PC_OK) goto done;
        src = edges;
        stride = es;
    } else if (s8 > 0) {
        sm = pc__alloc_n(m, (size_t)w * (size_t)h, 2);
        if (!sm) return PC_ERR_NOMEM;
        st = pc__gauss(m, src, stride, sm, (size_t)w, is16, w, h, s8);
        if (st != PC_OK) goto done;
        src = sm;
        stride = (size_t)w;
    }
    gxr = (int32_t *)pc__alloc_n(m, 3 * (size_t)w, sizeof(int32_t));
    gyr = (int32_t *)pc__alloc_n(m, 3 * (size_t)w, sizeof(int32_t));
    mr = (uint32_t *)pc__alloc_n(m, 4 * wp, sizeof(uint32_t));
    if (!gxr || !gyr || !mr) { st = PC_ERR_NOMEM; goto done; }
    memset(mr, 0, 4 * wp * sizeof(uint32_t));
    zero = mr + 3 * wp;

    if (relative) {
        uint32_t top = is16 ? PC__MAG_MAX_U16 : PC__MAG_MAX_U8;
        uint64_t total = 0, need, run = 0;
        uint32_t v;
        hist = (uint32_t *)pc__alloc_n(m, (size_t)top + 1, sizeof(uint32_t));
        if (!hist) { st = PC_ERR_NOMEM; goto done; }
        memset(hist, 0, ((size_t)top + 1) * sizeof(uint32_t));
        for (y = 0; y < h; y++) {
            pc__grad_row(src, is16, w, h, stride, y, gxr, gyr, mr + 1);
            for (x = 0; x < w; x++) hist[mr[x + 1] > top ? top : mr[x + 1]]++;
        }
        for (v = 1; v <= top; v++) total += hist[v];
        if (total == 0) { hi = lo = 1; }
        else {
            need = (total * (uint64_t)pct16 + 65535) >> 16;
            if (need < 1) need = 1;
            for (v = 1; v <= top; v++) { run += hist[v]; if (run >= need) break; }
            hi = v > top ? top : v;
            lo = (uint32_t)(((uint64_t)hi * (uint64_t)ratio16 + 32768) >> 16);
            if (lo < 1) lo = 1;
        }
        pc__free(m, hist);
        hist = NULL;
    }

    pc__grad_row(src, is16, w, h, stride, 0, gxr, gyr, mr + 1);
    for (y = 0; y < h; y++) {
        int sc = y % 3;
        const uint32_t *mp = y > 0 ? mr + (size_t)((y + 2) % 3) * wp : zero;
        const uint32_t *mn = zero;
        if (y + 1 < h) {
            int sn = (y + 1) % 3;
            pc__grad_row(src, is16, w, h, stride, y + 1, gxr + (size_t)sn * (size_t)w,
                         gyr + (size_t)sn * (size_t)w, mr + (size_t)sn * wp + 1);
            mn = mr + (size_t)sn * wp;
        }
        cand += pc__canny_nms_row(mp, mr + (size_t)sc * wp, mn, gxr + (size_t)sc * (size_t)w,
                                  gyr + (size_t)sc * (size_t)w, w, lo, hi, edges + (size_t)y * es);
    }
    pc__free(m, mr); mr = NULL;
    pc__free(m, gyr); gyr = NULL;
    pc__free(m, gxr); gxr = NULL;

    /* hysteresis: flood 8-connected weak pixels from strong ones (the
       result is the set reachable from a strong pixel, whatever the order);
       the stack holds (x, y) pairs, each pixel is pushed at most once */
    if (cand > 0) {
        stack = (uint32_t *)pc__alloc_n(m, cand, 2 * sizeof(uint32_t));
        if (!stack) { st = PC_ERR_NOMEM; goto done; }
        for (y = 0; y < h; y++) {
            unsigned char *er = edges + (size_t)y * es;
            for (x = 0; x < w; x++) {
                if (x + 8 <= w) { /* skip 8 empty pixels at once */
                    uint64_t z;
                    memcpy(&z, er + x, 8);
                    if (z == 0) { x += 7; continue; }
                }
                if (er[x] != 2) continue;
                er[x] = 255;
                sp = 0;
                stack[sp++] = (uint32_t)x;
                stack[sp++] = (uint32_t)y;
                while (sp > 0) {
                    int py = (int)stack[--sp], px = (int)stack[--sp], dx, dy;
                    unsigned char *c = edges + (size_t)py * es + (size_t)px;
                    if (px > 0 && px + 1 < w && py > 0 && py + 1 < h) {
                        for (dy = -1; dy <= 1; dy++) {
                            unsigned char *q = dy < 0 ? c - es : dy > 0 ? c + es : c;
                            for (dx = -1; dx <= 1; dx++) {
                                if ((unsigned)(q[dx] - 1) < 2u) {
                                    q[dx] = 255;
                                    stack[sp++] = (uint32_t)(px + dx);
                                    stack[sp++] = (uint32_t)(py + dy);
                                }
                            }
                        }
                        continue;
                    }
                    for (dy = -1; dy <= 1; dy++) {
                        int ny = py + dy;
                        if (ny < 0 || ny >= h) continue;
                        for (dx = -1; dx <= 1; dx++) {
                            int nx = px + dx;
                            unsigned char *q;
                            if (nx < 0 || nx >= w) continue;
                            q = edges + (size_t)ny * es + (size_t)nx;
                            if (*q == 1 || *q == 2) {
                                *q = 255;
                                stack[sp++] = (uint32_t)nx;
                                stack[sp++] = (uint32_t)ny;
                            }
                        }
                    }
                }
            }
        }
    }
    for (y = 0; y < h; y++) {
        unsigned char *er = edges + (size_t)y * es;
        for (x = 0; x < w; x++) er[x] = er[x] == 255 ? 255 : 0;
    }
done:
    pc__free(m, stack);
    pc__free(m, hist);
    pc__free(m, mr);
    pc__free(m, gyr);
    pc__free(m, gxr);
    pc__free(m, sm);
    if (st != PC_OK)
        for (y = 0; y < h; y++) memset(edges + (size_t)y * es, 0, (size_t)w);
    return st;
}

/* Canny: optional Gaussian smoothing (u8: into the edge buffer), Sobel
   gradients (32-bit), rounded integer magnitude, NMS in 4 quantised
   directions, hysteresis by an 8-connected flood from strong pixels. A pixel
   is strong when its magnitude >= ceil(high) and weak when >= ceil(low)
   (at least 1). Relative mode: high = the smallest magnitude m such that at
   least high_percentile of the non-zero magnitudes are <= m (histogram),
   low = round(low_ratio * high). */
static pc_status pc__canny_entry(const void *src, int is16, int w, int h, int stride,
                                 const pc_canny_params *p, unsigned char *edges, int es,
                                 const pc_allocator *a)
{
    pc__mem m;
    int32_t s8 = 0, pct16 = 0, ratio16 = 0;
    uint32_t lo = 0, hi = 0;
    pc_status s;
    if (!src || !p || !edges) return PC_ERR_ARG;
    if (!pc__plane_ok(w, h, stride) || !pc__plane_ok(w, h, es)) return PC_ERR_SIZE;
    if ((uint64_t)w * (uint64_t)h > UINT32_MAX) return PC_ERR_SIZE;
    if (p->sigma != 0) {
        s = pc__sigma_q8(p->sigma, &s8);
        if (s != PC_OK) return s;
    }
    if (p->relative == 0) {
        if (!(p->low >= 0) || !(p->high >= p->low) || !(p->high > 0)) return PC_ERR_RANGE;
        lo = (uint32_t)pc__r_ceil_cap(p->low, 1 << 30);
        hi = (uint32_t)pc__r_ceil_cap(p->high, 1 << 30);
        if (lo < 1) lo = 1;
        if (hi < 1) hi = 1;
    } else if (p->relative == 1) {
        pc_real pct = p->high_percentile == 0 ? PC_RQ(7, 10) : p->high_percentile;
        pc_real ratio = p->low_ratio == 0 ? PC_RQ(2, 5) : p->low_ratio;
        if (!(pct > 0) || !(pct <= PC_RI(1)) || !(ratio > 0) || !(ratio <= PC_RI(1))) return PC_ERR_RANGE;
        pct16 = pc__r_fix(pct, 16);
        ratio16 = pc__r_fix(ratio, 16);
    } else {
        return PC_ERR_RANGE;
    }
    m = pc__mem_make(a, 0);
    return pc__canny(&m, src, is16, w, h, (size_t)stride, s8, p->relative, lo, hi, pct16, ratio16,
                     edges, (size_t)es);
}

PCDEF pc_status pc_canny_u8(const unsigned char *src, int w, int h, int stride,
                            const pc_canny_params *p, unsigned char *edges, int edge_stride,
                            const pc_allocator *a)
{
    return pc__canny_entry(src, 0, w, h, stride, p, edges, edge_stride, a);
}

PCDEF pc_status pc_canny_u16(const uint16_t *src, int w, int h, int stride,
                             const pc_canny_params *p, unsigned char *edges, int edge_stride,
                             const pc_allocator *a)
{
    return pc__canny_entry(src, 1, w, h, stride, p, edges, edge_stride, a);
}

/* ==== harris ============================================================ */

/* Harris response of row y, columns x0..x0+n-1 (n <= PC__CH): Sobel
   gradients, 3x3 box of the structure tensor (clamp-to-edge), R = det -
   k/1024 trace^2, all integers (products < 2^24, sums < 2^27, R in 64 bits). */
static void pc__harris_chunk(const unsigned char *src, int w, int h, size_t stride, int y,
                             int x0, int n, int k, int64_t *R)
{
    int32_t gx[PC__CH + 2], gy[PC__CH + 2];
    int32_t pxx[PC__CH + 2], pxy[PC__CH + 2], pyy[PC__CH + 2];
    int32_t sxx[PC__CH], sxy[PC__CH], syy[PC__CH];
    int cl = x0 > 0 ? x0 - 1 : 0, cr = x0 + n < w ? x0 + n : w - 1;
    int mcount = cr - cl + 1, i, dy;
    for (i = 0; i < n; i++) sxx[i] = sxy[i] = syy[i] = 0;
    for (dy = -1; dy <= 1; dy++) {
        int yy = y + dy < 0 ? 0 : y + dy >= h ? h - 1 : y + dy;
        int il = x0 - 1 - cl < 0 ? 0 : x0 - 1 - cl, ir = x0 + n - cl > mcount - 1 ? mcount - 1 : x0 + n - cl;
        pc__sobel_chunk(src, 0, w, h, stride, yy, cl, mcount, gx, gy);
        /* products at columns clamp(x0 - 1 + i), i = 0..n+1 */
        pxx[0] = gx[il] * gx[il]; pxy[0] = gx[il] * gy[il]; pyy[0] = gy[il] * gy[il];
        pxx[n + 1] = gx[ir] * gx[ir]; pxy[n + 1] = gx[ir] * gy[ir]; pyy[n + 1] = gy[ir] * gy[ir];
        {
            const int32_t *ax = gx + (x0 - cl), *ay = gy + (x0 - cl);
            for (i = 0; i < n; i++) {
                pxx[i + 1] = ax[i] * ax[i];
                pxy[i + 1] = ax[i] * ay[i];
                pyy[i + 1] = ay[i] * ay[i];
            }
        }
        for (i = 0; i < n; i++) {
            sxx[i] += pxx[i] + pxx[i + 1] + pxx[i + 2];
            sxy[i] += pxy[i] + pxy[i + 1] + pxy[i + 2];
            syy[i] += pyy[i] + pyy[i + 1] + pyy[i + 2];
        }
    }
    for (i = 0; i < n; i++) {
        int64_t a = sxx[i], b = sxy[i], c = syy[i], tr = a + c;
        R[i] = a * c - b * b - ((k * tr * tr) >> 10);
    }
}

static void pc__harris_row(const unsigned char *src, int w, int h, size_t stride, int y, int k,
                           int64_t *R)
{
    int x0;
    for (x0 = 0; x0 < w; x0 += PC__CH) {
        int n = w - x0 < PC__CH ? w - x0 : PC__CH;
        pc__harris_chunk(src, w, h, stride, y, x0, n, k, R + x0);
    }
}

PCDEF pc_status pc_harris_response(const unsigned char *src, int w, int h, int stride,
                                   int64_t *resp, int resp_stride, int k_num)
{
    int y;
    if (!src || !resp) return PC_ERR_ARG;
    if (!pc__plane_ok(w, h, stride) || !pc__plane_ok(w, h, resp_stride)) return PC_ERR_SIZE;
    if (k_num == 0) k_num = 41;
    if (k_num < 1 || k_num > 256) return PC_ERR_RANGE;
    for (y = 0; y < h; y++)
        pc__harris_row(src, w, h, (size_t)stride, y, k_num, resp + (size_t)y * (size_t)resp_stride);
    return PC_OK;
}

/* Corner order: larger response first, then smaller y, then smaller x. */
static int pc__corner_before(const pc_corner *a, const pc_corner *b)
{
    if (a->response != b->response) return a->response > b->response;
    if (a->y != b->y) return a->y < b->y;
    return a->x < b->x;
}

/* Min-heap (weakest at the root) of corners. */
static void pc__corner_down(pc_corner *hp, int n, int i)
{
    for (;;) {
        int l = 2 * i + 1, r = l + 1, s = i;
        pc_corner t;
        if (l < n && pc__corner_before(&hp[s], &hp[l])) s = l;
        if (r < n && pc__corner_before(&hp[s], &hp[r])) s = r;
        if (s == i) return;
        t = hp[i]; hp[i] = hp[s]; hp[s] = t;
        i = s;
    }
}

static void pc__corner_offer(pc_corner *hp, int *n, int cap, const pc_corner *c)
{
    if (*n < cap) {
        int i = (*n)++;
        hp[i] = *c;
        while (i > 0) {
            int p = (i - 1) / 2;
            pc_corner t;
            if (!pc__corner_before(&hp[p], &hp[i])) break;
            t = hp[i]; hp[i] = hp[p]; hp[p] = t;
            i = p;
        }
    } else if (pc__corner_before(c, &hp[0])) {
        hp[0] = *c;
        pc__corner_down(hp, *n, 0);
    }
}

/* Offset in [-0.5, 0.5] (Q16) of the vertex of the parabola through
   (-1, a), (0, b), (1, c). */
static int32_t pc__parabola_q16(int64_t a, int64_t b, int64_t c)
{
    int64_t num = a - c, den = 2 * (a - 2 * b + c), off;
    if (den >= 0) return 0;
    while (den < -((int64_t)1 << 40) || num > ((int64_t)1 << 40) || num < -((int64_t)1 << 40)) {
        num /= 2;
        den /= 2;
    }
    if (den >= 0) return 0;
    off = (num * 65536) / den;
    return (int32_t)(off > 32768 ? 32768 : off < -32768 ? -32768 : off);
}

/* Harris: one streaming pass; responses kept in a ring of 2 nms_radius + 1
   rows. The threshold is threshold_ratio times the largest response over the
   allowed (mask) pixels; plateaus keep their first pixel in raster order.
   Positions get a sub-pixel offset (separable parabola fit, within 0.5). */
PCDEF pc_status pc_harris(const unsigned char *src, int w, int h, int stride,
                          const unsigned char *mask, int mask_stride,
                          const pc_harris_params *p, pc_corner *out, int max_out, int *n_out,
                          const pc_allocator *a)
{
    pc__mem m;
    unsigned char *sm = NULL;
    int64_t *ring = NULL, maxr = 0, thr = 0;
    int k = 41, nr = 2, rows, y, x, n = 0, i, have_max = 0;
    int32_t ratio16 = 655; /* 0.01 */
    int32_t s8 = 0;
    size_t ss = (size_t)stride;
    pc_status st = PC_OK;
    if (n_out) *n_out = 0;
    if (!src || !out || !n_out) return PC_ERR_ARG;
    if (!pc__plane_ok(w, h, stride)) return PC_ERR_SIZE;
    if (mask && !pc__plane_ok(w, h, mask_stride)) return PC_ERR_SIZE;
    if (max_out < 1) return PC_ERR_SIZE;
    if (p) {
        if (p->k_num) k = p->k_num;
        if (p->nms_radius) nr = p->nms_radius;
        if (k < 1 || k > 256 || nr < 1 || nr > 64) return PC_ERR_RANGE;
        if (p->threshold_ratio != 0) {
            if (!(p->threshold_ratio > 0) || !(p->threshold_ratio <= PC_RI(1))) return PC_ERR_RANGE;
            ratio16 = pc__r_fix(p->threshold_ratio, 16);
        }
        if (p->sigma != 0) {
            st = pc__sigma_q8(p->sigma, &s8);
            if (st != PC_OK) return st;
        }
    }
    m = pc__mem_make(a, 0);
    if (s8 > 0) {
        sm = (unsigned char *)pc__alloc_n(&m, (size_t)w * (size_t)h, 1);
        if (!sm) return PC_ERR_NOMEM;
        st = pc__gauss(&m, src, ss, sm, (size_t)w, 0, w, h, s8);
        if (st != PC_OK) goto done;
        src = sm;
        ss = (size_t)w;
    }
    rows = 2 * nr + 1;
    ring = (int64_t *)pc__alloc_n(&m, (size_t)rows * (size_t)w, sizeof(int64_t));
    if (!ring) { st = PC_ERR_NOMEM; goto done; }
    for (y = 0; y < h + nr; y++) {
        int c = y - nr;
        if (y < h) {
            int64_t *R = ring + (size_t)(y % rows) * (size_t)w;
            const unsigned char *mk = mask ? mask + (size_t)y * (size_t)mask_stride : NULL;
            pc__harris_row(src, w, h, ss, y, k, R);
            if (!mk) {
                int64_t rm = R[0];
                for (x = 1; x < w; x++) rm = R[x] > rm ? R[x] : rm;
                if (!have_max || rm > maxr) maxr = rm;
                have_max = 1;
            } else {
                for (x = 0; x < w; x++)
                    if (mk[x] && (!have_max || R[x] > maxr)) { maxr = R[x]; have_max = 1; }
            }
            /* maxr only grows, so thr never exceeds the final threshold */
            thr = maxr > 0 ? (maxr >> 16) * ratio16 + (((maxr & 0xffff) * ratio16) >> 16) : 0;
        }
        if (c < 0) continue;
        {
            const int64_t *Rc = ring + (size_t)(c % rows) * (size_t)w;
            const unsigned char *mk = mask ? mask + (size_t)c * (size_t)mask_stride : NULL;
            int ya = c - nr < 0 ? 0 : c - nr, yb = c + nr >= h ? h - 1 : c + nr;
            for (x = 0; x < w; x++) {
                int64_t v = Rc[x];
                int ok = 1, yy, xx, xa, xb;
                if (v <= 0 || v <= thr || (mk && !mk[x])) continue;
                xa = x - nr < 0 ? 0 : x - nr;
                xb = x + nr >= w ? w - 1 : x + nr;
                for (yy = ya; yy <= yb && ok; yy++) {
                    const int64_t *Rn = ring + (size_t)(yy % rows) * (size_t)w;
                    for (xx = xa; xx <= xb; xx++) {
                        if (Rn[xx] > v || (Rn[xx] == v && (yy < c || (yy == c && xx < x)))) { ok = 0; break; }
                    }
                }
                if (ok) {
                    pc_corner cn;
                    int32_t ox = 0, oy = 0;
                    if (x > 0 && x + 1 < w) ox = pc__parabola_q16(Rc[x - 1], v, Rc[x + 1]);
                    if (c > 0 && c + 1 < h)
                        oy = pc__parabola_q16(ring[(size_t)((c - 1) % rows) * (size_t)w + (size_t)x], v,
                                              ring[(size_t)((c + 1) % rows) * (size_t)w + (size_t)x]);
                    cn.x = pc_r_add(PC_RI(x), PC_RQ(ox, 65536));
                    cn.y = pc_r_add(PC_RI(c), PC_RQ(oy, 65536));
                    cn.response = v;
                    pc__corner_offer(out, &n, max_out, &cn);
                }
            }
        }
    }
    /* drop what the final threshold rejects, then sort strongest first */
    {
        int j = 0;
        for (i = 0; i < n; i++) if (out[i].response > thr) out[j++] = out[i];
        n = j;
        for (i = n / 2 - 1; i >= 0; i--) pc__corner_down(out, n, i);
        for (i = n - 1; i > 0; i--) {
            pc_corner t = out[0]; out[0] = out[i]; out[i] = t;
            pc__corner_down(out, i, 0);
        }
    }
    *n_out = n;
done:
    pc__free(&m, ring);
    pc__free(&m, sm);
    return st;
}

/* ==== hough ============================================================= */

#define PC__PI_Q30 ((int64_t)3373259426)

/* cos and sin (Q30) of a in [0, pi/4] (Q30 radians), Taylor series. */
static void pc__sincos_small(int64_t a, int64_t *c, int64_t *s)
{
    int64_t a2 = (a * a) >> 30, tc = (int64_t)1 << 30, ts = a, sc = tc, ss = ts;
    int i;
    for (i = 1; i <= 10; i++) {
        tc = (tc * a2 >> 30) / ((2 * i - 1) * (2 * i));
        ts = (ts * a2 >> 30) / ((2 * i) * (2 * i + 1));
        if (i & 1) { sc -= tc; ss -= ts; } else { sc += tc; ss += ts; }
    }
    *c = sc;
    *s = ss;
}

/* cos and sin (Q30) of a in [0, pi) (Q30 radians), by symmetry. */
static void pc__sincos_q30(int64_t a, int64_t *c, int64_t *s)
{
    const int64_t half = PC__PI_Q30 / 2, quarter = PC__PI_Q30 / 4;
    int neg = 0;
    if (a > half) { a = PC__PI_Q30 - a; neg = 1; }
    if (a > quarter) pc__sincos_small(half - a, s, c);
    else pc__sincos_small(a, c, s);
    if (neg) *c = -*c;
}

/* Line order: more votes first, then smaller theta, then smaller rho. */
static int pc__line_before(const pc_line *a, const pc_line *b)
{
    if (a->votes != b->votes) return a->votes > b->votes;
    if (a->theta != b->theta) return a->theta < b->theta;
    return a->rho < b->rho;
}

static void pc__line_down(pc_line *hp, int n, int i)
{
    for (;;) {
        int l = 2 * i + 1, r = l + 1, s = i;
        pc_line t;
        if (l < n && pc__line_before(&hp[s], &hp[l])) s = l;
        if (r < n && pc__line_before(&hp[s], &hp[r])) s = r;
        if (s == i) return;
        t = hp[i]; hp[i] = hp[s]; hp[s] = t;
        i = s;
    }
}

static void pc__line_offer(pc_line *hp, int *n, int cap, const pc_line *c)
{
    if (*n < cap) {
        int i = (*n)++;
        hp[i] = *c;
        while (i > 0) {
            int p = (i - 1) / 2;
            pc_line t;
            if (!pc__line_before(&hp[p], &hp[i])) break;
            t = hp[i]; hp[i] = hp[p]; hp[p] = t;
            i = p;
        }
    } else if (pc__line_before(c, &hp[0])) {
        hp[0] = *c;
        pc__line_down(hp, *n, 0);
    }
}

/* Accumulator cell (t, b) with theta wrapping: theta + pi is theta with
   rho negated (bin b -> 2 nb - b). */
static int32_t pc__hough_at(const int32_t *acc, int nt, int nrho, int nb, int t, int b)
{
    while (t < 0) { t += nt; b = 2 * nb - b; }
    while (t >= nt) { t -= nt; b = 2 * nb - b; }
    if (b < 0 || b >= nrho) return 0;
    return acc[(size_t)t * (size_t)nrho + (size_t)b];
}

/* The votes of theta rows [nt k / parts, nt (k + 1) / parts) (part k of
   job.parts): each part writes only its rows of acc and its cells of ys and
   bins, so the parts may run on any threads in any order. */
#define PC__HOUGH_PAR_MIN 65536
#define PC__HOUGH_PAD 16
typedef struct pc__hough_job {
    const unsigned char *edges, *mask;
    int w, h, stride, mask_stride, nt, nrho, q, fold, parts;
    int32_t off;
    const int32_t *ct, *stt, *tro;
    int32_t *ys, *bins, *acc;
} pc__hough_job;

static void pc__hough_vote(void *ctx, int part)
{
    const pc__hough_job *J = (const pc__hough_job *)ctx;
    const int w = J->w, q = J->q, nrho = J->nrho;
    const int32_t *ct = J->ct, *stt = J->stt, *tro = J->tro;
    /* each part's ys and bins PC__HOUGH_PAD cells past the last part's, so
       that no two parts write one cache line */
    int32_t *ys = J->ys + PC__HOUGH_PAD * part, *bins = J->bins + PC__HOUGH_PAD * part, *acc = J->acc;
    int x, y, t, t0, t1;
    pc__par_range(J->nt, part, J->parts, &t0, &t1);
    for (y = 0; y < J->h; y++) {
        const unsigned char *er = J->edges + (size_t)y * (size_t)J->stride;
        const unsigned char *mk = J->mask ? J->mask + (size_t)y * (size_t)J->mask_stride : NULL;
        int row_done = 0, xe;
        for (x = 0; x < w; ) {
            /* edge maps are mostly zero: skip 8 bare pixels at a time */
            if (x <= w - 8) {
                uint64_t wd;
                memcpy(&wd, er + x, 8);
                if (!wd) { x += 8; continue; }
                xe = x + 8;
            } else xe = w;
            for (; x < xe; x++) {
                if (!er[x] || (mk && !mk[x])) continue;
                if (!row_done) {
                    /* y sin + offset once per row; x cos + this is the same
                       sum (the value at x = 0, in int32 like any pixel's) */
                    for (t = t0; t < t1; t++) ys[t] = y * stt[t] + J->off;
                    row_done = 1;
                }
                if (J->fold) {
                    for (t = t0; t < t1; t++) bins[t] = ((x * ct[t] + ys[t]) >> q) + tro[t];
                    /* unrolled: the loop's own steps were half of a vote */
                    for (t = t0; t + 4 <= t1; t += 4) {
                        acc[bins[t]]++; acc[bins[t + 1]]++;
                        acc[bins[t + 2]]++; acc[bins[t + 3]]++;
                    }
                    for (; t < t1; t++) acc[bins[t]]++;
                } else {
                    int32_t *ar = acc + (size_t)t0 * (size_t)nrho;
                    for (t = t0; t < t1; t++) bins[t] = (x * ct[t] + ys[t]) >> q;
                    for (t = t0; t < t1; t++, ar += nrho) ar[bins[t]]++;
                }
            }
        }
    }
}

/* Hough: cos/sin of theta_t = t pi / theta_steps by integer Taylor series
   (Q30, no floating point), turned into per-theta steps in fixed-point rho
   bins; votes in int32. Peaks refined by parabola fits in theta and rho. */
PCDEF pc_status pc_hough_lines(const unsigned char *edges, int w, int h, int stride,
                               const unsigned char *mask, int mask_stride,
                               const pc_hough_params *p, pc_line *out, int max_out, int *n_out,
                               const pc_allocator *a)
{
    pc__mem m;
    int nt = 180, minv = 20, nmt = 2, nmr = 2, nb, nrho, t, b, n = 0, i;
    int32_t rr16 = 65536;
    int32_t *acc = NULL;
    int32_t *ct = NULL, *stt = NULL;
    int64_t dmax;
    int q = 20;
    int32_t *bins = NULL, *ys = NULL, *tro = NULL;
    size_t cells;
    pc_status st = PC_OK;
    if (n_out) *n_out = 0;
    if (!edges || !out || !n_out) return PC_ERR_ARG;
    if (!pc__plane_ok(w, h, stride)) return PC_ERR_SIZE;
    if (mask && !pc__plane_ok(w, h, mask_stride)) return PC_ERR_SIZE;
    if (max_out < 1) return PC_ERR_SIZE;
    if (p) {
        if (p->theta_steps) nt = p->theta_steps;
        if (p->min_votes) minv = p->min_votes;
        if (p->nms_theta) nmt = p->nms_theta;
        if (p->nms_rho) nmr = p->nms_rho;
        if (nt < 2 || nt > 32768 || minv < 1 || nmt < 1 || nmt > 64 || nmr < 1 || nmr > 64)
            return PC_ERR_RANGE;
        if (p->rho_res != 0) {
            if (!(p->rho_res >= PC_RQ(1, 16)) || !(p->rho_res <= PC_RI(1024))) return PC_ERR_RANGE;
            rr16 = pc__r_fix(p->rho_res, 16);
        }
    }
    if (nmt > (nt - 1) / 2) nmt = (nt - 1) / 2 < 1 ? 1 : (nt - 1) / 2;
    /* rho bins: |rho| <= dmax px, bin = round(rho / rho_res) + nb */
    dmax = (int64_t)pc__isqrt64((uint64_t)((int64_t)(w - 1) * (w - 1) + (int64_t)(h - 1) * (h - 1))) + 1;
    nb = (int)((dmax * 65536 + rr16 - 1) / rr16) + 2;
    nrho = 2 * nb + 1;
    cells = pc__mul_size((size_t)nt, (size_t)nrho);
    if (cells == 0) return PC_ERR_SIZE;
    m = pc__mem_make(a, 0);
    acc = (int32_t *)pc__alloc_n(&m, cells, sizeof(int32_t));
    ct = (int32_t *)pc__alloc_n(&m, (size_t)nt, sizeof(int32_t));
    stt = (int32_t *)pc__alloc_n(&m, (size_t)nt, sizeof(int32_t));
    bins = (int32_t *)pc__alloc_n(&m, (size_t)nt + PC__HOUGH_PAD * PC__PAR_PARTS, sizeof(int32_t));
    ys = (int32_t *)pc__alloc_n(&m, (size_t)nt + PC__HOUGH_PAD * PC__PAR_PARTS, sizeof(int32_t));
    tro = (int32_t *)pc__alloc_n(&m, (size_t)nt, sizeof(int32_t));
    if (!acc || !ct || !stt || !bins || !ys || !tro) { st = PC_ERR_NOMEM; goto done; }
    memset(acc, 0, cells * sizeof(int32_t));
    /* per-theta steps in Qq rho bins per px: cos(theta) * 2^q / rho_res, q
       as large as keeps x cos + y sin + offset (< 2 nb + 2 bins) in int32 */
    while (q > 8 && ((int64_t)nb + 2) << (q + 1) > INT32_MAX) q--;
    for (t = 0; t < nt; t++) {
        int64_t c, s;
        pc__sincos_q30((int64_t)t * PC__PI_Q30 / nt, &c, &s);
        ct[t] = (int32_t)pc__div_round(c * ((int64_t)1 << (q - 14)), rr16);
        stt[t] = (int32_t)pc__div_round(s * ((int64_t)1 << (q - 14)), rr16);
    }
    {
        pc__hough_job job;
        job.edges = edges; job.mask = mask; job.w = w; job.h = h; job.stride = stride;
        job.mask_stride = mask_stride; job.nt = nt; job.nrho = nrho; job.q = q;
        job.off = (int32_t)(((int64_t)nb << q) + ((int64_t)1 << (q - 1)));
        /* the cell index t nrho + bin folded into the bin when every cell
           index fits in int32 (one load and an add per vote); otherwise a
           row pointer per theta */
        job.fold = cells <= (size_t)INT32_MAX;
        if (job.fold) for (t = 0; t < nt; t++) tro[t] = t * nrho;
        job.ct = ct; job.stt = stt; job.tro = tro; job.ys = ys; job.bins = bins; job.acc = acc;
        /* theta rows in parts when a "parallel for" is given and the map is
           big enough to be worth it */
        job.parts = pc__par_parts(p ? &p->parallel : NULL, (size_t)w * (size_t)h, PC__HOUGH_PAR_MIN, nt);
        pc__par_run(p ? &p->parallel : NULL, job.parts, pc__hough_vote, &job);
    }
    for (t = 0; t < nt; t++) {
        const int32_t *row = acc + (size_t)t * (size_t)nrho;
        for (b = 0; b < nrho; b++) {
            int32_t v;
            int ok = 1, dt, db;
            if ((b & 15) == 0 && b <= nrho - 16) {
                /* most cells are below min_votes: skip 16 at a time */
                int32_t mx = row[b];
                int k;
                for (k = 1; k < 16; k++) mx = row[b + k] > mx ? row[b + k] : mx;
                if (mx < minv) { b += 15; continue; }
            }
            v = row[b];
            if (v < minv) continue;
            if (t >= nmt && t + nmt < nt && b >= nmr && b + nmr < nrho) {
                /* the window inside the accumulator: no wrapping, and an
                   equal neighbour wins when it comes first in (t, b) order */
                const int32_t *cr = row - (size_t)nmt * (size_t)nrho;
                for (dt = -nmt; dt <= nmt && ok; dt++, cr += nrho) {
                    for (db = -nmr; db <= nmr; db++) {
                        int32_t u = cr[b + db];
                        if (u > v || (u == v && (dt < 0 || (dt == 0 && db < 0)))) { ok = 0; break; }
                    }
                }
            } else {
                for (dt = -nmt; dt <= nmt && ok; dt++) {
                    for (db = -nmr; db <= nmr; db++) {
                        int32_t u;
                        int tt = t + dt, bb = b + db;
                        if (!dt && !db) continue;
                        u = pc__hough_at(acc, nt, nrho, nb, tt, bb);
                        if (u > v) { ok = 0; break; }
                        if (u == v) {
                            /* equal: the first in (theta, rho) order after wrapping wins */
                            while (tt < 0) { tt += nt; bb = 2 * nb - bb; }
                            while (tt >= nt) { tt -= nt; bb = 2 * nb - bb; }
                            if (tt < t || (tt == t && bb < b)) { ok = 0; break; }
                        }
                    }
                }
            }
            if (ok) {
                pc_line ln;
                int32_t ot = pc__parabola_q16(pc__hough_at(acc, nt, nrho, nb, t - 1, b), v,
                                              pc__hough_at(acc, nt, nrho, nb, t + 1, b));
                int32_t ob = pc__parabola_q16(row[b > 0 ? b - 1 : b], v, row[b + 1 < nrho ? b + 1 : b]);
                int64_t tq = (int64_t)t * 65536 + ot;  /* theta in bins, Q16 */
                int64_t bq = (int64_t)(b - nb) * 65536 + ob; /* rho in bins, Q16 */
                int64_t th;
                if (tq < 0) { tq += (int64_t)nt * 65536; bq = -bq; }
                if (tq >= (int64_t)nt * 65536) { tq -= (int64_t)nt * 65536; bq = -bq; }
                th = (tq * PC__PI_Q30 / nt) >> 30; /* radians, Q16 */
                ln.theta = PC_RQ(th, 65536);
                ln.rho = PC_RQ((bq * rr16) >> 16, 65536);
                ln.votes = v;
                pc__line_offer(out, &n, max_out, &ln);
            }
        }
    }
    for (i = n / 2 - 1; i >= 0; i--) pc__line_down(out, n, i);
    for (i = n - 1; i > 0; i--) {
        pc_line tl = out[0]; out[0] = out[i]; out[i] = tl;
        pc__line_down(out, i, 0);
    }
    *n_out = n;
done:
    pc__free(&m, tro);
    pc__free(&m, ys);
    pc__free(&m, bins);
    pc__free(&m, stt);
    pc__free(&m, ct);
    pc__free(&m, acc);
    return st;
}

/* ==== nearest edge ====================================================== */

PCDEF pc_status pc_nearest_edge(const unsigned char *edges, int w, int h, int stride,
                                pc_point at, int radius, int *ex, int *ey)
{
    int cx, cy, x, y, ya, yb, xa, xb, bx = -1, by = -1;
    int64_t best = -1, r2;
    if (!edges || !ex || !ey) return PC_ERR_ARG;
    if (!pc__plane_ok(w, h, stride)) return PC_ERR_SIZE;
    if (radius < 0) return PC_ERR_RANGE;
    if (!(at.x >= PC_RQ(-1, 2)) || !(at.y >= PC_RQ(-1, 2)) ||
        !(at.x < pc_r_sub(pc_r_from_int(w), PC_RQ(1, 2))) ||
        !(at.y < pc_r_sub(pc_r_from_int(h), PC_RQ(1, 2))))
        return PC_ERR_OUTSIDE;
    cx = pc_r_round(at.x);
    cy = pc_r_round(at.y);
    if (cx < 0) cx = 0;
    if (cx >= w) cx = w - 1;
    if (cy < 0) cy = 0;
    if (cy >= h) cy = h - 1;
    r2 = (int64_t)radius * radius;
    ya = cy - radius < 0 ? 0 : cy - radius;
    yb = cy + radius >= h ? h - 1 : cy + radius;
    xa = cx - radius < 0 ? 0 : cx - radius;
    xb = cx + radius >= w ? w - 1 : cx + radius;
    for (y = ya; y <= yb; y++) {
        const unsigned char *er = edges + (size_t)y * (size_t)stride;
        int64_t dy2 = (int64_t)(y - cy) * (y - cy);
        if (dy2 > r2 || (best >= 0 && dy2 > best)) continue;
        for (x = xa; x <= xb; x++) {
            int64_t d;
            if (!er[x]) continue;
            d = dy2 + (int64_t)(x - cx) * (x - cx);
            if (d <= r2 && (best < 0 || d < best)) { best = d; bx = x; by = y; }
        }
    }
    if (best < 0) return PC_ERR_NO_EDGE;
    *ex = bx;
    *ey = by;
    return PC_OK;
}

/* ==== KERNELS-END */

/* ==== EXTRACTION-BEGIN (trace, gvf, snake, refine, darts) */
/* ==== trace: Moore-neighbour boundary tracing (Sec. 2, step 3) =========== */

/* 8 directions clockwise on screen (y down), starting east. */
static const int pc__dx8[8] = {1, 1, 0, -1, -1, -1, 0, 1};
static const int pc__dy8[8] = {0, 1, 1, 1, 0, -1, -1, -1};

static int pc__dir_of(int dx, int dy)
{
    int d;
    for (d = 0; d < 8; d++)
        if (pc__dx8[d] == dx && pc__dy8[d] == dy) return d;
    return -1;
}

static int pc__is_on(const unsigned char *mask, int w, int h, int stride, int x, int y)
{
    return x >= 0 && y >= 0 && x < w && y < h && mask[(size_t)y * stride + x] != 0;
}

PCDEF pc_status pc_trace_boundary(const unsigned char *mask, int w, int h, int stride,
                                  int sx, int sy, int *xs, int *ys, int max_pts, int *n_pts)
{
    int cx = sx, cy = sy, back = -1, first_dir = -1, n = 0, k, d;
    static const int order4[4] = {4, 6, 0, 2}; /* W, N, E, S */
    if (n_pts) *n_pts = 0;
    if (!mask || !xs || !ys || !n_pts || max_pts < 1) return PC_ERR_ARG;
    if (!pc__plane_ok(w, h, stride)) return PC_ERR_SIZE;
    if (!pc__is_on(mask, w, h, stride, sx, sy)) return PC_ERR_ARG;
    for (k = 0; k < 4; k++) {
        d = order4[k];
        if (!pc__is_on(mask, w, h, stride, sx + pc__dx8[d], sy + pc__dy8[d])) { back = d; break; }
    }
    if (back < 0) return PC_ERR_ARG; /* an interior pixel is not on the boundary */
    xs[n] = sx; ys[n] = sy; n++;
    for (;;) {
        int found = -1, bx = cx + pc__dx8[back], by = cy + pc__dy8[back];
        for (k = 1; k <= 8; k++) {
            d = (back + k) & 7;
            if (pc__is_on(mask, w, h, stride, cx + pc__dx8[d], cy + pc__dy8[d])) { found = d; break; }
            bx = cx + pc__dx8[d]; by = cy + pc__dy8[d];
        }
        if (found < 0) { *n_pts = n; return PC_ERR_OPEN_TRACE; } /* isolated pixel */
        if (cx == sx && cy == sy) {
            if (first_dir < 0) first_dir = found;
            else if (found == first_dir) break; /* Jacob's criterion: same entry again */
        }
        cx += pc__dx8[found]; cy += pc__dy8[found];
        back = pc__dir_of(bx - cx, by - cy);
        if (back < 0) back = (found + 4) & 7;
        if (cx == sx && cy == sy) continue;
        if (n >= max_pts) { *n_pts = n; return PC_ERR_OPEN_TRACE; }
        xs[n] = cx; ys[n] = cy; n++;
    }
    *n_pts = n;
    return n >= 2 ? PC_OK : PC_ERR_OPEN_TRACE;
}

PCDEF void pc_contour_free(pc_contour *c)
{
    pc__mem m;
    if (!c) return;
    if (c->pts) { m = pc__mem_make(&c->alloc, 0); pc__free(&m, c->pts); }
    c->pts = NULL;
    c->n = 0;
}

/* ---- small geometry helpers (pc_real) ---- */
#define PC__MUL(a, b) pc_r_mul((a), (b))
#define PC__DIV(a, b) pc_r_div((a), (b))
/* PC__SUBS: saturating in the fixed build (a cross product of a unit
   vector and an image-sized offset can pass 32767 on a 32767 px image);
   PC__MID: the midpoint of two coordinates without overflow. Plain in the
   float build. */
#ifdef PANELCUT_FIXED
#define PC__SUBS(a, b) pc_r_sub((a), (b))
#define PC__MID(a, b) ((pc_real)(((int64_t)(a) + (b)) / 2)) /* two coordinates past 16383 */
#else
#define PC__SUBS(a, b) ((a) - (b))
#define PC__MID(a, b) (((a) + (b)) / 2)
#endif
/* pc__len: a sum of lengths or other pc_real values (a polyline's length,
   px): Q16.16 in 64 bits in the fixed build, where a pc_real sum would wrap
   past 32767; pc_real in the float build. */
#ifdef PANELCUT_FIXED
typedef int64_t pc__len;
#else
typedef pc_real pc__len;
#endif

static pc_real pc__hypot(pc_real dx, pc_real dy)
{
#ifdef PANELCUT_FIXED
    /* Q32 sum of squares in 64 bits: dx^2 overflows Q16.16 past 181 px */
    uint64_t s = (uint64_t)((int64_t)dx * dx) + (uint64_t)((int64_t)dy * dy);
    uint32_t r = pc__isqrt64(s);
    return r > (uint32_t)INT32_MAX ? PC_REAL_MAX : (pc_real)r;
#else
    return pc_r_sqrt(dx * dx + dy * dy);
#endif
}

/* Bilinear sample of a u8 plane at (x, y), clamped to the plane. inline:
   the refinement calls it about 300 times a point, and the calls were 10 %
   of a 60-dpi click. */
static inline pc_real pc__sample_u8(const unsigned char *g, int w, int h, int stride, pc_real x, pc_real y)
{
    int ix = pc_r_floor(x), iy = pc_r_floor(y), ix1, iy1;
    pc_real fx = x - PC_RI(ix), fy = y - PC_RI(iy), a, b;
    if (ix < 0) { ix = 0; fx = 0; }
    if (iy < 0) { iy = 0; fy = 0; }
    if (ix >= w - 1) { ix = w - 1; fx = 0; }
    if (iy >= h - 1) { iy = h - 1; fy = 0; }
    ix1 = ix + 1 < w ? ix + 1 : ix;
    iy1 = iy + 1 < h ? iy + 1 : iy;
    a = PC_RI(g[(size_t)iy * stride + ix]) + PC__MUL(fx, PC_RI(g[(size_t)iy * stride + ix1]) - PC_RI(g[(size_t)iy * stride + ix]));
    b = PC_RI(g[(size_t)iy1 * stride + ix]) + PC__MUL(fx, PC_RI(g[(size_t)iy1 * stride + ix1]) - PC_RI(g[(size_t)iy1 * stride + ix]));
    return a + PC__MUL(fy, b - a);
}

/* Bilinear sample of a pc_real field. */
static pc_real pc__sample_r(const pc_real *f, int w, int h, pc_real x, pc_real y)
{
    int ix = pc_r_floor(x), iy = pc_r_floor(y), ix1, iy1;
    pc_real fx = x - PC_RI(ix), fy = y - PC_RI(iy), a, b;
    if (ix < 0) { ix = 0; fx = 0; }
    if (iy < 0) { iy = 0; fy = 0; }
    if (ix >= w - 1) { ix = w - 1; fx = 0; }
    if (iy >= h - 1) { iy = h - 1; fy = 0; }
    ix1 = ix + 1 < w ? ix + 1 : ix;
    iy1 = iy + 1 < h ? iy + 1 : iy;
    a = f[(size_t)iy * w + ix] + PC__MUL(fx, f[(size_t)iy * w + ix1] - f[(size_t)iy * w + ix]);
    b = f[(size_t)iy1 * w + ix] + PC__MUL(fx, f[(size_t)iy1 * w + ix1] - f[(size_t)iy1 * w + ix]);
    return a + PC__MUL(fy, b - a);
}

/* Resample a closed polyline to n' points at uniform arc length ~ spacing.
   Writes into a new block; frees the old one. */
static pc_status pc__resample_closed(pc__mem *m, pc_point **pts, int *n, pc_real spacing, int max_n)
{
    pc_point *p = *pts, *q;
    pc__len total = 0, at, acc;
    pc_real step, seg;
    int i, j, cnt, np = *n;
    if (np < 3) return PC_ERR_DEGENERATE;
    for (i = 0; i < np; i++) {
        pc_point a = p[i], b = p[(i + 1) % np];
        total += pc__hypot(b.x - a.x, b.y - a.y);
    }
    if (total <= PC_RI(3)) return PC_ERR_DEGENERATE;
#ifdef PANELCUT_FIXED
    /* the length in 64 bits: a boundary past 32767 px would wrap Q16.16 */
    cnt = spacing > 0 && total / spacing < (int64_t)max_n ? (int)(total / spacing) : max_n;
    if (cnt < 8) cnt = 8;
    if (cnt > max_n) cnt = max_n;
    step = (pc_real)(total / cnt);
#else
    cnt = pc_r_floor(PC__DIV(total, spacing));
    if (cnt < 8) cnt = 8;
    if (cnt > max_n) cnt = max_n;
    step = PC__DIV(total, PC_RI(cnt));
#endif
    q = (pc_point *)pc__alloc_n(m, (size_t)cnt, sizeof *q);
    if (!q) return PC_ERR_NOMEM;
    q[0] = p[0];
    j = 0; acc = 0; at = step;
    seg = pc__hypot(p[1 % np].x - p[0].x, p[1 % np].y - p[0].y);
    for (i = 1; i < cnt; i++) {
        while (acc + seg < at && j < np) {
            acc += seg; j++;
            seg = pc__hypot(p[(j + 1) % np].x - p[j % np].x, p[(j + 1) % np].y - p[j % np].y);
        }
        {
            pc_point a = p[j % np], b = p[(j + 1) % np];
            pc_real t = seg > 0 ? PC__DIV((pc_real)(at - acc), seg) : 0;
            if (t < 0) t = 0;
            if (t > PC_REAL_ONE) t = PC_REAL_ONE;
            q[i].x = a.x + PC__MUL(t, b.x - a.x);
            q[i].y = a.y + PC__MUL(t, b.y - a.y);
        }
        at += step;
    }
    pc__free(m, p);
    *pts = q;
    *n = cnt;
    return PC_OK;
}

/* ---- rough boundary over a window of the grey image (Sec. 2, steps 2-3) ----
   The paper traces Canny(G_sigma * |grad I|) from the edge pixel nearest the
   click. Tracing an edge map follows every line attached to the outline
   (inner brackets, labels, notch rings). We keep the paper's P_e and Moore
   trace but trace a region instead: the stroke (line mode) or the piece
   (fill mode) nearest the click, with its holes filled (its inside), opened
   by about a line width so thin attachments (text, ticks) fall away. The
   trace of that region is closed by construction; the snake and the
   refinement then move it onto the line's centre or the step edge. */

#define PC__FILL_OPEN 2 /* px: opening of a cut piece's mask */
#define PC__FILL_CLOSE 6 /* px: closing of a cut piece's region */
#define PC__ROUGH_MARGIN 64 /* px: margin of the crop around a line's extent */
#define PC__L_OUT 0
#define PC__L_MASK 1
#define PC__L_COMP 2
#define PC__L_DONE 3
#define PC__L_BG 4
#define PC__L_BG_DONE 6 /* outside, and retired (5 marks a dilation step) */

typedef struct pc__rough {
    int x0, y0, w, h;          /* window in the image */
    unsigned char *gs;         /* window grey, lightly smoothed (w*h) */
    pc_edge_kind kind;
    int paper, ink;            /* background and line (or piece/table) levels */
    pc_real line_w;            /* stroke width estimate, px */
    pc_point *pts; int n;      /* rough contour in IMAGE coordinates */
    int lim_x, lim_y, lim_thr; /* PC_ERR_LIMIT: seed (image coords) and threshold of the
                                  line-mode component that reached the window's edge */
    int crop[4];               /* crop[2] > 0: after the levels, work on this part
                                  (x0, y0, w, h in the image) of the window only */
} pc__rough;

static void pc__rough_free(pc__mem *m, pc__rough *r)
{
    pc__free(m, r->pts); r->pts = NULL;
    pc__free(m, r->gs); r->gs = NULL;
}

/* Histogram of n bytes: counted into four tables (pc__hist_u8_add), then
   summed into hist[256] (cleared here). Four tables: paper is one grey
   level over most of a sheet, and one table would make every increment
   wait for the previous one's store (about 5x slower). */
static void pc__hist_u8_add(const unsigned char *a, size_t n, uint32_t h4[4][256])
{
    size_t k;
    for (k = 0; k + 4 <= n; k += 4) {
        h4[0][a[k]]++; h4[1][a[k + 1]]++; h4[2][a[k + 2]]++; h4[3][a[k + 3]]++;
    }
    for (; k < n; k++) h4[0][a[k]]++;
}

static void pc__hist_sum(uint32_t h4[4][256], uint32_t *hist)
{
    int i;
    for (i = 0; i < 256; i++) hist[i] = h4[0][i] + h4[1][i] + h4[2][i] + h4[3][i];
}

static void pc__hist_u8(const unsigned char *a, size_t n, uint32_t *hist)
{
    uint32_t h4[4][256];
    memset(h4, 0, sizeof h4);
    pc__hist_u8_add(a, n, h4);
    pc__hist_sum(h4, hist);
}

/* What pc_find_panels has made of the whole image, lent to each panel's
   extraction: the grey (stride = the image's width), that grey smoothed at
   sigma 1 (as the rough stage smooths a window) and its histogram. */
typedef struct pc__sheet_planes {
    const unsigned char *grey, *sm;
    const uint32_t *hist;
} pc__sheet_planes;

static int pc__otsu(const uint32_t *hist, uint32_t total)
{
    uint64_t sum = 0, sum_b = 0, w_b = 0;
    uint64_t best = 0;
    int t, best_t = 128;
    for (t = 0; t < 256; t++) sum += (uint64_t)t * hist[t];
    for (t = 0; t < 256; t++) {
        uint64_t w_f, mb, mf, between;
        w_b += hist[t];
        if (w_b == 0) continue;
        w_f = total - w_b;
        if (w_f == 0) break;
        sum_b += (uint64_t)t * hist[t];
        /* between-class variance scaled: w_b w_f (m_b - m_f)^2; use 256-scaled means */
        mb = (sum_b << 8) / w_b;
        mf = ((sum - sum_b) << 8) / w_f;
        between = (mb > mf ? mb - mf : mf - mb);
        between = (between * between) >> 8;
        between = between * (uint64_t)(((w_b << 10) / total) * ((w_f << 10) / total)) >> 10;
        if (between > best) { best = between; best_t = t; }
    }
    return best_t;
}

/* Largest e in [x, w) with r[x + 1..e] all v: the index stepping while
   r[e + 1] == v stops at, 8 bytes a step where all are v. */
static int pc__run_end(const unsigned char *r, int x, int w, unsigned char v)
{
    const uint64_t pat = (uint64_t)v * UINT64_C(0x0101010101010101);
    int e = x;
    while (e < w - 8) {
        uint64_t wd;
        memcpy(&wd, r + e + 1, 8);
        if (wd != pat) break;
        e += 8;
    }
    while (e < w - 1 && r[e + 1] == v) e++;
    return e;
}

/* First index in [i, end) with r[i] == v, else end; skips 8 bytes a step
   where none is v (the zero-byte test is exact for whether there is one). */
static int pc__find_u8(const unsigned char *r, int i, int end, unsigned char v)
{
    const uint64_t ones = UINT64_C(0x0101010101010101), pat = (uint64_t)v * ones;
    while (i <= end - 8) {
        uint64_t wd;
        memcpy(&wd, r + i, 8);
        wd ^= pat;
        if ((wd - ones) & ~wd & (ones << 7)) break;
        i += 8;
    }
    while (i < end && r[i] != v) i++;
    return i;
}

/* 8-connected flood of mask value `from` pixels from seed, writing `to`.
   Returns the count; *touch set when the region reaches the window edge.
   Scanline form: a run is filled when found and its start index pushed;
   popped, its extent is the run of `to` there (to-pixels beside it are of
   the same component), and the rows above and below are scanned one pixel
   beyond it. At most one push per run, so stack (w*h entries) suffices. */
static size_t pc__flood8(unsigned char *lab, int w, int h, int seed, unsigned char from,
                         unsigned char to, int32_t *stack, int *touch)
{
    size_t cnt = 0;
    int sp = 0, xl, xr;
    unsigned char *row;
    if (lab[seed] != from) return 0;
    {   /* fill the seed's run */
        int y = seed / w, x = seed - y * w;
        row = lab + (size_t)y * w;
        for (xl = x; xl > 0 && row[xl - 1] == from; xl--) {}
        xr = pc__run_end(row, x, w, from);
        memset(row + xl, to, (size_t)(xr - xl + 1));
        cnt += (size_t)(xr - xl + 1);
        stack[sp++] = y * w + xl;
    }
    while (sp > 0) {
        int p = stack[--sp], y = p / w, x = p - y * w, dy;
        row = lab + (size_t)y * w;
        for (xl = x; xl > 0 && row[xl - 1] == to; xl--) {}
        xr = pc__run_end(row, x, w, to);
        if (xl < 5 || y < 5 || xr >= w - 5 || y >= h - 5) *touch = 1; /* closing erodes the edge */
        for (dy = -1; dy <= 1; dy += 2) {
            int ny = y + dy, a, b, i;
            unsigned char *nr;
            if (ny < 0 || ny >= h) continue;
            nr = lab + (size_t)ny * w;
            a = xl > 0 ? xl - 1 : 0;
            b = xr < w - 1 ? xr + 1 : w - 1;
            for (i = pc__find_u8(nr, a, b + 1, from); i <= b; i = pc__find_u8(nr, i + 1, b + 1, from)) {
                int l, e;
                for (l = i; l > 0 && nr[l - 1] == from; l--) {}
                e = pc__run_end(nr, i, w, from);
                memset(nr + l, to, (size_t)(e - l + 1));
                cnt += (size_t)(e - l + 1);
                stack[sp++] = ny * w + l;
                i = e;
            }
        }
    }
    return cnt;
}

/* 4-connected flood over pixels != stop from every window edge pixel:
   marks the outside of a region, PC__L_BG, or PC__L_BG_DONE where the pixel
   was PC__L_DONE (a retired component stays retired). */
static unsigned char pc__outside_label(unsigned char v) { return v == PC__L_DONE ? PC__L_BG_DONE : PC__L_BG; }
static int pc__is_outside(unsigned char v) { return v == PC__L_BG || v == PC__L_BG_DONE; }
static int pc__outside_open(unsigned char v, unsigned char stop) { return v != stop && !pc__is_outside(v); }

/* Labels the run of open pixels through (x, y) of row and pushes its left
   end. The pixels just beyond the run are stop pixels or the row's ends: a
   run labelled earlier cannot touch it, for that run would have taken
   these pixels in, open as they were then. So a popped run's extent is its
   outside-labelled pixels from its left end. */
static int pc__outside_run(unsigned char *row, int w, int y, int x, unsigned char stop, int32_t *stack, int sp)
{
    int l = x, e = x, i;
    while (l > 0 && pc__outside_open(row[l - 1], stop)) l--;
    while (e < w - 1 && pc__outside_open(row[e + 1], stop)) e++;
    for (i = l; i <= e; i++) row[i] = pc__outside_label(row[i]);
    stack[sp++] = y * w + l;
    return sp;
}

/* Scanline flood: one stack entry per run (at most one per pixel: the
   caller's stack of w h entries holds them), the same pixels and labels as
   a pixel-by-pixel 4-connected flood. */
static void pc__flood_outside(unsigned char *lab, int w, int h, unsigned char stop, int32_t *stack)
{
    int sp = 0, x, y;
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x += (y == 0 || y == h - 1 || x == w - 1) ? 1 : w - 1) { /* the border */
            if (!pc__outside_open(lab[(size_t)y * w + x], stop)) continue;
            sp = pc__outside_run(lab + (size_t)y * w, w, y, x, stop, stack, sp);
            while (sp > 0) {
                int q = stack[--sp], qy = q / w, xl = q - qy * w, xr = xl, dy, i;
                const unsigned char *row = lab + (size_t)qy * w;
                while (xr < w - 1 && pc__is_outside(row[xr + 1])) xr++;
                for (dy = -1; dy <= 1; dy += 2) {
                    int ny = qy + dy;
                    unsigned char *nr;
                    if (ny < 0 || ny >= h) continue;
                    nr = lab + (size_t)ny * w;
                    for (i = xl; i <= xr; i++)
                        if (pc__outside_open(nr[i], stop)) sp = pc__outside_run(nr, w, ny, i, stop, stack, sp);
                }
            }
        }
}

/* Chamfer (3-4) distance to the nearest pixel where in[p] == 0, in thirds of
   a pixel, capped at cap: min(distance, cap), so any test "dist <= T" or
   "dist > T" with T < cap is the uncapped one's. Each sweep takes the row
   above (below) first, a loop the compiler vectorises, then the left
   (right) neighbours: d[x] = min_k d[x - k] + 3k, by doubling steps (k < 2s
   after the step of s, each step reading the old values: the loop runs
   against the step's direction) up to the k that can still beat the cap;
   min is order-free, so this is the two-pass transform exactly.
   The sums stay below 2 cap. With cap <= 127 (every opening and closing up
   to a 41 px line) they fit unsigned 8-bit lanes (SSE2's unsigned byte
   min): half the memory and twice the lanes of the 16-bit ones, which
   serve larger caps (signed: SSE2 has a signed 16-bit min, not an unsigned
   one). One body, instantiated for both lane types. */
#define PC__CHAMFER_DEF(T, S)                                                                        \
static T pc__min_##S(T a, T b) { return b < a ? b : a; }                                             \
/* d[x] = min(start, n[x] + 3, n[x-1] + 4, n[x+1] + 4), start = big where                            \
   r[x] (0 elsewhere), or d[x] itself when r is NULL. */                                            \
static void pc__chamfer_row_##S(T *PC__RESTRICT d, const unsigned char *PC__RESTRICT r,              \
                                const T *PC__RESTRICT nb, int w, T big)                              \
{                                                                                                    \
    int x;                                                                                           \
    T v0 = r ? (r[0] ? big : 0) : d[0], vl;                                                          \
    if (w == 1) { d[0] = pc__min_##S(v0, (T)(nb[0] + 3)); return; }                                 \
    vl = r ? (r[w - 1] ? big : 0) : d[w - 1];                                                        \
    vl = pc__min_##S(pc__min_##S(vl, (T)(nb[w - 1] + 3)), (T)(nb[w - 2] + 4));                       \
    d[0] = pc__min_##S(pc__min_##S(v0, (T)(nb[0] + 3)), (T)(nb[1] + 4));                             \
    /* the inner columns without a branch, so the loop vectorises */                                 \
    if (r)                                                                                           \
        for (x = 1; x < w - 1; x++) {                                                                \
            T v = r[x] ? big : 0;                                                                    \
            v = pc__min_##S(v, (T)(nb[x] + 3));                                                      \
            v = pc__min_##S(v, (T)(nb[x - 1] + 4));                                                  \
            d[x] = pc__min_##S(v, (T)(nb[x + 1] + 4));                                               \
        }                                                                                            \
    else                                                                                             \
        for (x = 1; x < w - 1; x++) {                                                                \
            T v = pc__min_##S(d[x], (T)(nb[x] + 3));                                                 \
            v = pc__min_##S(v, (T)(nb[x - 1] + 4));                                                  \
            d[x] = pc__min_##S(v, (T)(nb[x + 1] + 4));                                               \
        }                                                                                            \
    d[w - 1] = vl;                                                                                   \
}                                                                                                    \
/* One doubling step along a row: d[x] = min(d[x], d[x -+ s] + 3s) from the                         \
   old values (kept in tmp, w entries), from the left (left = 1) or right. */                        \
static void pc__chamfer_step_##S(T *PC__RESTRICT d, T *PC__RESTRICT tmp, int w, int s, int left)     \
{                                                                                                    \
    int x;                                                                                           \
    T c = (T)(3 * s);                                                                                \
    memcpy(tmp, d, (size_t)w * sizeof *tmp);                                                         \
    if (left) for (x = s; x < w; x++) d[x] = pc__min_##S(tmp[x], (T)(tmp[x - s] + c));               \
    else for (x = 0; x + s < w; x++) d[x] = pc__min_##S(tmp[x], (T)(tmp[x + s] + c));                \
}                                                                                                    \
static void pc__chamfer_##S(const unsigned char *in, T *dist, int w, int h, T big, T *tmp)           \
{                                                                                                    \
    int x, y, sx, kmax = (int)((big - 1) / 3); /* d[x - k] + 3k < cap needs k <= kmax */             \
    if (kmax > w) kmax = w;                                                                          \
    for (y = 0; y < h; y++) {                                                                        \
        T *d = dist + (size_t)y * w;                                                                 \
        const unsigned char *r = in + (size_t)y * w;                                                 \
        const T *u = d - w;                                                                          \
        if (y == 0) for (x = 0; x < w; x++) d[x] = r[x] ? 3 : 0; /* border */                        \
        else {                                                                                       \
            if ((const void *)r != (const void *)d) pc__chamfer_row_##S(d, r, u, w, big);            \
            else { /* in place (u8): the row's start values first */                                 \
                for (x = 0; x < w; x++) d[x] = d[x] ? big : 0;                                       \
                pc__chamfer_row_##S(d, NULL, u, w, big);                                             \
            }                                                                                        \
            if (y == h - 1) { for (x = 0; x < w; x++) if (d[x] > 3) d[x] = 3; }                      \
            else {                                                                                   \
                if (d[0] > 3) d[0] = 3;                                                              \
                for (sx = 1; sx <= kmax; sx *= 2) {                                                  \
                    pc__chamfer_step_##S(d, tmp, w, sx, 1);                                          \
                    if (2 * sx - 1 >= kmax) break;                                                   \
                }                                                                                    \
                if (d[w - 1] > 3) d[w - 1] = 3;                                                      \
            }                                                                                        \
        }                                                                                            \
    }                                                                                                \
    for (y = h - 1; y >= 0; y--) {                                                                   \
        T *d = dist + (size_t)y * w;                                                                 \
        const T *b = d + w;                                                                          \
        if (y < h - 1) pc__chamfer_row_##S(d, NULL, b, w, 0);                                        \
        for (sx = 1; sx <= kmax; sx *= 2) {                                                          \
            pc__chamfer_step_##S(d, tmp, w, sx, 0);                                                  \
            if (2 * sx - 1 >= kmax) break;                                                           \
        }                                                                                            \
    }                                                                                                \
}
PC__CHAMFER_DEF(unsigned char, u8)
PC__CHAMFER_DEF(int16_t, s16)

/* The chamfer cap of a disc of radius r px (distances in thirds of a px). */
static unsigned pc__disc_cap(int r) { return 3u * (unsigned)r + 1; }

/* Whether pc__chamfer_classes needs its work plane (16-bit lanes) for cap. */
static int pc__chamfer_wide(unsigned cap) { return cap > 127; }

/* The work plane (n uint16_t) for pc__chamfer_classes at cap, allocated
   into *work only when cap needs it and it is not there yet. */
static pc_status pc__chamfer_work(pc__mem *m, size_t n, unsigned cap, uint16_t **work)
{
    if (*work || !pc__chamfer_wide(cap)) return PC_OK;
    *work = (uint16_t *)pc__alloc_n(m, n, sizeof **work);
    return *work ? PC_OK : PC_ERR_NOMEM;
}

/* The one question every caller asks of the transform, answered in place:
   lab becomes vz where it was 0, vn where the chamfer distance from its
   zeros is under cap, vf where it is cap or more (a disc of radius
   (cap - 1) / 3 px around the pixel holds no zero). With cap <= 127 the 8-bit lanes
   work in lab itself (its distance is 0 exactly where it was 0), so work
   is not used (it may be NULL; callers allocate it only when
   pc__chamfer_wide(cap): 2 B a pixel, 46 MB on a 300-dpi panel's window);
   larger caps use the 16-bit lanes in work (w * h uint16_t). tmp holds w
   uint16_t. Caps below 4 or above 16383 test the same pixels against the
   transform's own cap. */
static void pc__chamfer_classes(unsigned char *lab, uint16_t *work, int w, int h, unsigned cap, uint16_t *tmp,
                                unsigned char vz, unsigned char vn, unsigned char vf)
{
    size_t i, n = (size_t)w * h;
    unsigned lanes = cap > 16383 ? 16383 : cap < 4 ? 4 : cap;
    if (!pc__chamfer_wide(lanes)) {
        unsigned char t = (unsigned char)cap; /* cap <= lanes */
        pc__chamfer_u8(lab, lab, w, h, (unsigned char)lanes, (unsigned char *)(void *)tmp);
        for (i = 0; i < n; i++) lab[i] = lab[i] >= t ? vf : lab[i] ? vn : vz;
    } else {
        int16_t *d = (int16_t *)(void *)work;
        pc__chamfer_s16(lab, d, w, h, (int16_t)lanes, (int16_t *)(void *)tmp);
        for (i = 0; i < n; i++) lab[i] = (unsigned)d[i] >= cap ? vf : lab[i] ? vn : vz;
    }
}

/* Visits the frame of the w x h plane, the pixels fw px or less from its
   edge, in one fixed order: save (the byte of lab == 2 into fr) or restore
   (lab = 0 where fr is set). */
static void pc__frame_flags(unsigned char *lab, unsigned char *fr, int w, int h, int fw, int save)
{
    int x, y;
    size_t k = 0;
    for (y = 0; y < h; y++) {
        int mid = y > fw && y < h - 1 - fw;
        for (x = 0; x < w; x++) {
            size_t q;
            if (mid && x == fw + 1 && w - 1 - fw > x) x = w - 1 - fw;
            q = (size_t)y * w + x;
            if (save) fr[k++] = (unsigned char)(lab[q] == 2);
            else if (fr[k++]) lab[q] = 0;
        }
    }
}

/* Morphological opening of the binary region (lab != 0) by a disc of
   radius r px (chamfer metric): erosion then dilation. The dilation's
   "outside the region" test is needed only on the frame: an outside pixel
   is as far from every core pixel as that core pixel is from it (more than
   3r), so only the window's border, which the chamfer counts as a source
   one px beyond it, can bring it within 3r, and only within r px of it
   (that would add a frame of r px along the border and join a panel drawn
   near it to it). fr holds the frame's flags: w * h bytes at most. */
static void pc__open_region(unsigned char *lab, uint16_t *dist, uint16_t *tmp, unsigned char *fr, int w, int h,
                            int r)
{
    unsigned cap = pc__disc_cap(r);
    /* 0 = eroded core, 1 = the rest of the region, 2 = outside it */
    pc__chamfer_classes(lab, dist, w, h, cap, tmp, 2, 1, 0);
    pc__frame_flags(lab, fr, w, h, r, 1);
    pc__chamfer_classes(lab, dist, w, h, cap, tmp, 1, 1, 0);   /* within r of the core */
    pc__frame_flags(lab, fr, w, h, r, 0);
}

/* Morphological closing of the mask (lab == PC__L_MASK, others 0): bridges
   printed marks inside a cut piece that would otherwise cut into it. */
static void pc__close_mask(unsigned char *lab, uint16_t *dist, uint16_t *tmp, int w, int h, int r)
{
    size_t i, n = (size_t)w * h;
    unsigned cap = pc__disc_cap(r);
    for (i = 0; i < n; i++) lab[i] = lab[i] == PC__L_MASK ? 0 : 1; /* 0 = mask */
    pc__chamfer_classes(lab, dist, w, h, cap, tmp, 1, 1, 0);                /* near the mask: dilated */
    pc__chamfer_classes(lab, dist, w, h, cap, tmp, PC__L_OUT, PC__L_OUT, PC__L_MASK); /* far from outside: eroded */
}

/* Estimate the stroke width at a seed pixel of the ink mask from run lengths
   in a small neighbourhood (the shortest of the 4 directional runs). */
static pc_real pc__stroke_width(const unsigned char *lab, int w, int h, int seed, unsigned char v)
{
    int sx = seed % w, sy = seed / w, x, y, best = 1000, cnt = 0, acc = 0;
    static const int ddx[4] = {1, 0, 1, 1}, ddy[4] = {0, 1, 1, -1};
    for (y = sy - 3; y <= sy + 3; y++)
        for (x = sx - 3; x <= sx + 3; x++) {
            int d, m = 1000;
            if (x < 0 || y < 0 || x >= w || y >= h || lab[y * w + x] != v) continue;
            for (d = 0; d < 4; d++) {
                int run = 1, k;
                for (k = 1; k < 40; k++) {
                    int nx = x + k * ddx[d], ny = y + k * ddy[d];
                    if (nx < 0 || ny < 0 || nx >= w || ny >= h || lab[ny * w + nx] != v) break;
                    run++;
                }
                for (k = 1; k < 40; k++) {
                    int nx = x - k * ddx[d], ny = y - k * ddy[d];
                    if (nx < 0 || ny < 0 || nx >= w || ny >= h || lab[ny * w + nx] != v) break;
                    run++;
                }
                if (d >= 2) run = run * 7 / 5; /* diagonal steps are sqrt2 long */
                if (run < m) m = run;
            }
            if (m < best) best = m;
            acc += m; cnt++;
        }
    if (!cnt) return PC_RI(2);
    (void)best;
    return PC_RQ(acc, cnt);
}


/* The stroke width at the seed, unless a mark there (a notch ring, text
   touching the line) makes it an outlier: then the median of the widths at
   32 points spread down the component (its leftmost pixel on 32 rows). A
   click beside a notch measured a width twice the line's and every radius
   derived from it followed. */
static pc_real pc__stroke_width_robust(const unsigned char *lab, int w, int h, int seed, unsigned char v)
{
    pc_real local = pc__stroke_width(lab, w, h, seed, v), est[32], med;
    int y0 = -1, y1 = -1, x, y, k, j, ne = 0;
    for (y = 0; y < h; y++) {
        const unsigned char *row = lab + (size_t)y * w;
        for (x = 0; x < w && row[x] != v; x++) {}
        if (x < w) { if (y0 < 0) y0 = y; y1 = y; }
    }
    if (y0 < 0) return local;
    for (k = 0; k < 32; k++) {
        const unsigned char *row;
        y = y0 + (int)((int64_t)(y1 - y0) * (2 * k + 1) / 64);
        row = lab + (size_t)y * w;
        for (x = 0; x < w && row[x] != v; x++) {}
        if (x < w) est[ne++] = pc__stroke_width(lab, w, h, y * w + x, v);
    }
    if (ne < 8) return local;
    for (k = 1; k < ne; k++) { /* insertion sort */
        pc_real t = est[k];
        for (j = k; j > 0 && est[j - 1] > t; j--) est[j] = est[j - 1];
        est[j] = t;
    }
    med = est[ne / 2];
    if (PC__MUL(local, PC_RI(10)) > PC__MUL(med, PC_RI(13)) || PC__MUL(local, PC_RI(13)) < PC__MUL(med, PC_RI(10)))
        return med;
    return local;
}

#define PC__LEVEL_STRIP 256
#define PC__LEVEL_HALO 12

/* The window's sigma-1 grey and histogram read from the sheet's (sp): the
   same pixels but within PC__LEVEL_HALO px of a window edge that lies
   inside the image, where the window's smoothing clamps and the sheet's
   does not; those bands are smoothed again from the grey, each as a strip
   twice that wide, and replace the sheet's values in gs and in the counts.
   gs: the part (ox, oy, cw, ch) of the window, window coordinates. Needs a
   window at least 4 halos wide and high (pc__levels_from_sheet). */
static int pc__levels_from_sheet(const pc__sheet_planes *sp, int w, int h)
{
    return sp && w >= 4 * PC__LEVEL_HALO && h >= 4 * PC__LEVEL_HALO;
}

static pc_status pc__window_levels_sheet(pc__mem *m, const pc__sheet_planes *sp, const unsigned char *grey,
                                         int gstride, int W, int H, const pc__rough *r, int ox, int oy,
                                         int cw, int ch, unsigned char *gs, uint32_t *hist)
{
    const int B = PC__LEVEL_HALO;
    int x0 = r->x0, y0 = r->y0, w = r->w, h = r->h, y, x, e;
    int top = y0 > 0, bot = y0 + h < H, lef = x0 > 0, rig = x0 + w < W;
    unsigned char *bs = NULL;
    pc_status st = PC_OK;
    pc_allocator ma = pc__mem_view(m);
    for (y = oy; y < oy + ch; y++)
        memcpy(gs + (size_t)(y - oy) * cw, sp->sm + (size_t)(y0 + y) * W + x0 + ox, (size_t)cw);
    if (!top && !bot && !lef && !rig) { memcpy(hist, sp->hist, 256 * sizeof *hist); return PC_OK; }
    {
        uint32_t h4[4][256];
        memset(h4, 0, sizeof h4);
        for (y = 0; y < h; y++) pc__hist_u8_add(sp->sm + (size_t)(y0 + y) * W + x0, (size_t)w, h4);
        pc__hist_sum(h4, hist);
    }
    bs = (unsigned char *)pc__alloc_n(m, (size_t)2 * B, (size_t)(w > h ? w : h));
    if (!bs) return PC_ERR_NOMEM;
    for (e = 0; e < 4; e++) {
        /* e: 0 top, 1 bottom (rows B x w), 2 left, 3 right (columns h x B,
           but the rows of the top and bottom bands) */
        int horiz = e < 2, sx, sy, sw, sh, bx, by, bw, bh;
        if (!(e == 0 ? top : e == 1 ? bot : e == 2 ? lef : rig)) continue;
        sw = horiz ? w : 2 * B; sh = horiz ? 2 * B : h;
        sx = e == 3 ? w - 2 * B : 0; sy = e == 1 ? h - 2 * B : 0;
        st = pc_gaussian_u8(grey + (size_t)(y0 + sy) * gstride + x0 + sx, sw, sh, gstride, bs, sw, PC_RI(1), &ma);
        if (st != PC_OK) break;
        bx = e == 3 ? B : 0; by = e == 1 ? B : 0;             /* the kept half, strip coordinates */
        bw = horiz ? w : B; bh = horiz ? B : h;
        for (y = by; y < by + bh; y++) {
            int wy = sy + y;                                      /* window row */
            if (!horiz && ((top && wy < B) || (bot && wy >= h - B))) continue;
            for (x = bx; x < bx + bw; x++) {
                int wx = sx + x;
                unsigned char v = bs[(size_t)y * sw + x];
                hist[sp->sm[(size_t)(y0 + wy) * W + x0 + wx]]--;
                hist[v]++;
                if (wx >= ox && wx < ox + cw && wy >= oy && wy < oy + ch) gs[(size_t)(wy - oy) * cw + (wx - ox)] = v;
            }
        }
    }
    pc__free(m, bs);
    return st;
}

/* The sigma-1 grey of the window (r->x0, y0, w, h) for its histogram, kept
   only on the crop (r->crop), which then becomes the window: strips of
   PC__LEVEL_STRIP rows, each smoothed with PC__LEVEL_HALO rows of its
   neighbours (more than the kernel's radius, so each row equals the whole
   window's), instead of a window-sized buffer that is mostly thrown away
   (on a 300-dpi sheet that buffer is the whole sheet: its first touch cost
   more than the smoothing). In sheet mode (sp) read from the sheet's. */
static pc_status pc__rough_levels_crop(pc__mem *m, const unsigned char *grey, int gstride, int W, int H,
                                       const pc__sheet_planes *sp, pc__rough *r, uint32_t *hist)
{
    int w = r->w, h = r->h, ys, i, from_sheet = pc__levels_from_sheet(sp, w, h);
    int ox = r->crop[0] - r->x0, oy = r->crop[1] - r->y0, cw = r->crop[2], ch = r->crop[3];
    size_t rows = PC__LEVEL_STRIP + 2 * PC__LEVEL_HALO;
    unsigned char *strip = from_sheet ? NULL : (unsigned char *)pc__alloc_n(m, rows, (size_t)w);
    uint32_t part[256];
    pc_status st = PC_OK;
    pc_allocator ma = pc__mem_view(m);
    memset(hist, 0, 256 * sizeof *hist);
    r->gs = (unsigned char *)pc__alloc_n(m, (size_t)cw, (size_t)ch);
    if ((!strip && !from_sheet) || !r->gs) { st = PC_ERR_NOMEM; goto done; }
    if (from_sheet) {
        st = pc__window_levels_sheet(m, sp, grey, gstride, W, H, r, ox, oy, cw, ch, r->gs, hist);
        if (st != PC_OK) goto done;
    } else for (ys = 0; ys < h; ys += PC__LEVEL_STRIP) {
        int ye = ys + PC__LEVEL_STRIP < h ? ys + PC__LEVEL_STRIP : h, y;
        int a = ys - PC__LEVEL_HALO > 0 ? ys - PC__LEVEL_HALO : 0;
        int b = ye + PC__LEVEL_HALO < h ? ye + PC__LEVEL_HALO : h;
        st = pc_gaussian_u8(grey + (size_t)(r->y0 + a) * gstride + r->x0, w, b - a, gstride, strip, w,
                            PC_RI(1), &ma);
        if (st != PC_OK) goto done;
        pc__hist_u8(strip + (size_t)(ys - a) * w, (size_t)(ye - ys) * w, part);
        for (i = 0; i < 256; i++) hist[i] += part[i];
        for (y = ys > oy ? ys : oy; y < ye && y < oy + ch; y++)
            memcpy(r->gs + (size_t)(y - oy) * cw, strip + (size_t)(y - a) * w + ox, (size_t)cw);
    }
    r->x0 = r->crop[0]; r->y0 = r->crop[1];
    r->w = cw; r->h = ch;
done:
    pc__free(m, strip);
    if (st != PC_OK) { pc__free(m, r->gs); r->gs = NULL; }
    return st;
}

/* lab = PC__L_MASK where g is below thr (above: above thr), else
   PC__L_OUT; restrict pointers so the loop vectorises. */
static void pc__threshold_u8(const unsigned char *PC__RESTRICT g, unsigned char *PC__RESTRICT lab, size_t n,
                             int thr, int above)
{
    size_t k;
    if (above) for (k = 0; k < n; k++) lab[k] = g[k] > thr ? PC__L_MASK : PC__L_OUT;
    else for (k = 0; k < n; k++) lab[k] = g[k] < thr ? PC__L_MASK : PC__L_OUT;
}

/* One attempt in window win. Returns PC_OK with r filled, PC_ERR_LIMIT when
   the panel reaches the window edge (grow and retry), or an error. */
static pc_status pc__rough_window(pc__mem *m, const unsigned char *grey, int gstride,
                                  int W, int H, const pc__sheet_planes *sp, pc_point click,
                                  const pc_extract_params *p, pc__rough *r, int dilate)
{
    int w = r->w, h = r->h, x, y, i, cx, cy, radius, best_seed = -1, attempts;
    size_t n = (size_t)w * h, k, nwin = n;
    unsigned char *lab = NULL;
    int32_t *stack = NULL;
    uint16_t *dist = NULL, *crow = NULL;
    uint32_t hist[256];
    pc_status st = PC_OK;
    int *xs = NULL, *ys = NULL, npts = 0, max_pts;
    int thr = 0, touch_img = 0;
    pc_real lw = PC_RI(2);

    if (r->kind == PC_EDGE_LINE && r->crop[2] > 0) {
        /* the window's levels, the crop's grey (the same pixels, so the
           same result as smoothing the whole window) */
        st = pc__rough_levels_crop(m, grey, gstride, W, H, sp, r, hist);
        if (st != PC_OK) goto done;
        w = r->w; h = r->h;
        n = (size_t)w * h;   /* the histogram still counts nwin pixels */
    } else {
        r->gs = (unsigned char *)pc__alloc(m, n);
        if (!r->gs) { st = PC_ERR_NOMEM; goto done; }
        if (pc__levels_from_sheet(sp, w, h)) {
            st = pc__window_levels_sheet(m, sp, grey, gstride, W, H, r, 0, 0, w, h, r->gs, hist);
            if (st != PC_OK) goto done;
        } else {
            pc_allocator ma = pc__mem_view(m);
            st = pc_gaussian_u8(grey + (size_t)r->y0 * gstride + r->x0, w, h, gstride, r->gs, w, PC_RI(1), &ma);
            if (st != PC_OK) goto done;
            pc__hist_u8(r->gs, n, hist);
        }
    }
    cx = pc_r_round(click.x) - r->x0;
    cy = pc_r_round(click.y) - r->y0;
    radius = p->search_radius;

    if (r->kind == PC_EDGE_LINE) {
        uint32_t acc = 0;
        int med = 255, mn = 255;
        for (i = 0; i < 256; i++) { acc += hist[i]; if (acc * 2 >= nwin) { med = i; break; } }
        for (y = cy - radius; y <= cy + radius; y++)
            for (x = cx - radius; x <= cx + radius; x++) {
                if (x < 0 || y < 0 || x >= w || y >= h) continue;
                if ((x - cx) * (x - cx) + (y - cy) * (y - cy) > radius * radius) continue;
                if (r->gs[y * w + x] < mn) mn = r->gs[y * w + x];
            }
        r->paper = med; r->ink = mn;
        if (med - mn < 24) { st = PC_ERR_NO_EDGE; goto done; }
        thr = (med + mn + 1) / 2;
    }
    /* the work buffers: window (or crop) size */
    lab = (unsigned char *)pc__alloc(m, n);
    stack = (int32_t *)pc__alloc_n(m, n, sizeof *stack);
    crow = (uint16_t *)pc__alloc_n(m, (size_t)w, sizeof *crow);
    if (!lab || !stack || !crow) { st = PC_ERR_NOMEM; goto done; }
    /* dist: the chamfer's 16-bit plane, only for a line over 41 px wide
       (below, in place in lab: see pc__chamfer_classes) */
    if (r->kind == PC_EDGE_LINE) {
        pc__threshold_u8(r->gs, lab, n, thr, 0);
    } else {
        int lo = 0, hi = 255;
        thr = pc__otsu(hist, (uint32_t)n);
        {   /* levels: medians of the two classes */
            uint32_t a = 0, ta = 0, b = 0, tb = 0;
            for (i = 0; i < 256; i++) { if (i <= thr) ta += hist[i]; else tb += hist[i]; }
            for (i = 0; i <= thr; i++) { a += hist[i]; if (a * 2 >= ta) { lo = i; break; } }
            for (i = thr + 1; i < 256; i++) { b += hist[i]; if (b * 2 >= tb) { hi = i; break; } }
            if (!ta || !tb) lo = hi = thr; /* one class empty (a flat window): no contrast */
        }
        r->paper = hi; r->ink = lo;
        if (hi - lo < 16) { st = PC_ERR_NO_EDGE; goto done; }
        thr = (hi + lo + 1) / 2;
        pc__threshold_u8(r->gs, lab, n, thr, 1);
        /* drop bright streaks of the table (wood grain, mat lines), then
           bridge print inside the piece */
        st = pc__chamfer_work(m, n, pc__disc_cap(PC__FILL_OPEN), &dist);
        if (st != PC_OK) goto done;
        pc__open_region(lab, dist, crow, (unsigned char *)(void *)stack, w, h, PC__FILL_OPEN);
        pc__close_mask(lab, dist, crow, w, h, 1);
    }
    /* bridge small gaps of a worn line: dilate the mask */
    for (i = 0; i < dilate; i++) {
        for (y = 0; y < h; y++)
            for (x = 0; x < w; x++) {
                size_t q = (size_t)y * w + x;
                if (lab[q] != PC__L_OUT) continue;
                if ((x > 0 && lab[q - 1] == PC__L_MASK) || (x < w - 1 && lab[q + 1] == PC__L_MASK) ||
                    (y > 0 && lab[q - w] == PC__L_MASK) || (y < h - 1 && lab[q + w] == PC__L_MASK))
                    lab[q] = 5;
            }
        for (k = 0; k < n; k++) if (lab[k] == 5) lab[k] = PC__L_MASK;
    }

    /* P_e: the mask pixels nearest the click, tried in order of distance until
       one belongs to a closed region (one with a real inside). */
    for (attempts = 0; attempts < 12; attempts++) {
        int64_t bd = -1;
        int touch = 0;
        size_t area_c, area_f = 0;
        best_seed = -1;
        for (y = cy - radius; y <= cy + radius; y++)
            for (x = cx - radius; x <= cx + radius; x++) {
                int64_t d2;
                if (x < 0 || y < 0 || x >= w || y >= h) continue;
                if (lab[y * w + x] != PC__L_MASK) continue;
                d2 = (int64_t)(x - cx) * (x - cx) + (int64_t)(y - cy) * (y - cy);
                if (d2 > (int64_t)radius * radius) continue;
                if (bd < 0 || d2 < bd) { bd = d2; best_seed = y * w + x; }
            }
        if (best_seed < 0) { st = attempts ? PC_ERR_OPEN_TRACE : PC_ERR_NO_EDGE; goto done; }
        area_c = pc__flood8(lab, w, h, best_seed, PC__L_MASK, PC__L_COMP, stack, &touch);
        if (touch) {
            int sx = best_seed % w, sy = best_seed / w;
            (void)sx; (void)sy;
            /* does it reach the image border, or only the window's? */
            for (y = 0; y < h && !touch_img; y++)
                for (x = 0; x < w; x++) {
                    if (lab[y * w + x] != PC__L_COMP) continue;
                    if ((x < 5 && r->x0 == 0) || (y < 5 && r->y0 == 0) ||
                        (x >= w - 5 && r->x0 + w == W) || (y >= h - 5 && r->y0 + h == H)) { touch_img = 1; break; }
                }
            if (!touch_img || r->w < W || r->h < H) {
                r->lim_x = r->x0 + best_seed % w; r->lim_y = r->y0 + best_seed / w;
                r->lim_thr = r->kind == PC_EDGE_LINE ? thr : -1;
                st = PC_ERR_LIMIT; goto done;
            }
        }
        /* fill holes: everything not reachable from the window edge */
        pc__flood_outside(lab, w, h, PC__L_COMP, stack);
        for (k = 0; k < n; k++) area_f += !pc__is_outside(lab[k]);
        if ((r->kind == PC_EDGE_FILL ? area_f > 2000 : area_f > area_c + area_c / 2) && area_f > 400) {
            /* line mode: the stroke's width; fill mode: the edge's blur scale */
            lw = r->kind == PC_EDGE_LINE ? pc__stroke_width_robust(lab, w, h, best_seed, PC__L_COMP) : PC_RI(2);
            for (k = 0; k < n; k++) lab[k] = (unsigned char)!pc__is_outside(lab[k]);
            break;
        }
        if (touch_img) { st = PC_ERR_BORDER; goto done; }
        /* not closed: retire this component and try the next nearest (the
           ones retired before stay so: trying them again made the search
           swing between two dashes of a seam line beside the outline) */
        for (k = 0; k < n; k++) {
            if (lab[k] == PC__L_COMP || lab[k] == PC__L_BG_DONE) lab[k] = PC__L_DONE;
            else if (lab[k] == PC__L_BG) lab[k] = PC__L_OUT;
        }
        /* PC__L_BG pixels that were PC__L_MASK are lost: restore from gs */
        for (k = 0; k < n; k++)
            if (lab[k] == PC__L_OUT &&
                (r->kind == PC_EDGE_LINE ? r->gs[k] < thr : r->gs[k] > thr)) lab[k] = PC__L_MASK;
    }
    if (attempts == 12) { st = PC_ERR_OPEN_TRACE; goto done; }
    r->line_w = lw;

    /* opening removes attachments thinner than about two line widths */
    {
        int ro = r->kind == PC_EDGE_LINE ? pc_r_round(lw) + 1 : PC__FILL_OPEN;
        size_t best_area = 0, area;
        int best = -1, touch = 0;
        st = pc__chamfer_work(m, n, pc__disc_cap(ro > PC__FILL_CLOSE ? ro : PC__FILL_CLOSE), &dist);
        if (st != PC_OK) goto done;
        /* a cut piece: print touching its edge is as dark as the table and
           eats into the region; closing bridges such bites */
        if (r->kind == PC_EDGE_FILL) pc__close_mask(lab, dist, crow, w, h, PC__FILL_CLOSE);
        pc__open_region(lab, dist, crow, (unsigned char *)(void *)stack, w, h, ro);
        /* keep the largest piece: each flood turns its piece's 1s to 3s
           (so the next piece starts at the next 1), and a piece that is
           not the largest so far, or no longer is, to 2s; the largest is
           flooded once. Its seed is its first pixel in raster order, where
           the trace starts. */
        for (k = (size_t)pc__find_u8(lab, 0, (int)n, 1); k < n; k = (size_t)pc__find_u8(lab, (int)k + 1, (int)n, 1)) {
            area = pc__flood8(lab, w, h, (int)k, 1, 3, stack, &touch);
            if (area > best_area) {
                if (best >= 0) pc__flood8(lab, w, h, best, 3, 2, stack, &touch);
                best_area = area; best = (int)k;
            } else pc__flood8(lab, w, h, (int)k, 3, 2, stack, &touch);
        }
        if (best < 0) { st = PC_ERR_OPEN_TRACE; goto done; }
        for (k = 0; k < n; k++) lab[k] = (unsigned char)(lab[k] == 3);
        best_seed = best;
    }

    /* Moore trace of the region's outer boundary from its first raster pixel */
    max_pts = (int)(4 * (size_t)(w + h) * 4 < (size_t)INT_MAX / 4 ? 4 * (w + h) * 4 : INT_MAX / 4);
    if ((size_t)max_pts > n) max_pts = (int)n;
    xs = (int *)pc__alloc_n(m, (size_t)max_pts, sizeof *xs);
    ys = (int *)pc__alloc_n(m, (size_t)max_pts, sizeof *ys);
    if (!xs || !ys) { st = PC_ERR_NOMEM; goto done; }
    st = pc_trace_boundary(lab, w, h, w, best_seed % w, best_seed / w, xs, ys, max_pts, &npts);
    if (st != PC_OK) goto done;
    if (npts < 16) { st = PC_ERR_OPEN_TRACE; goto done; }
    r->pts = (pc_point *)pc__alloc_n(m, (size_t)npts, sizeof *r->pts);
    if (!r->pts) { st = PC_ERR_NOMEM; goto done; }
    for (i = 0; i < npts; i++) {
        r->pts[i].x = PC_RI(xs[i] + r->x0);
        r->pts[i].y = PC_RI(ys[i] + r->y0);
    }
    r->n = npts;
done:
    pc__free(m, ys);
    pc__free(m, xs);
    pc__free(m, dist);
    pc__free(m, crow);
    pc__free(m, stack);
    pc__free(m, lab);
    if (st != PC_OK) { pc__free(m, r->gs); r->gs = NULL; }
    return st;
}

/* Line or fill, decided where the user clicked: around a drawn line the
   pixels darker than mid-way between the box's extremes are a thin stroke
   (a line 3 px wide crosses a 41 px box in under a fifth of it); at a cut
   piece's edge they are the table, about half the box. */
static pc_edge_kind pc__guess_edge_kind(const unsigned char *grey, int gstride, int W, int H, pc_point click)
{
    int cx = pc_r_round(click.x), cy = pc_r_round(click.y), x, y, lo = 255, hi = 0, t;
    int x0 = cx - 20 < 0 ? 0 : cx - 20, x1 = cx + 20 >= W ? W - 1 : cx + 20;
    int y0 = cy - 20 < 0 ? 0 : cy - 20, y1 = cy + 20 >= H ? H - 1 : cy + 20;
    uint32_t dark = 0, total = 0;
    for (y = y0; y <= y1; y++)
        for (x = x0; x <= x1; x++) {
            int v = grey[(size_t)y * gstride + x];
            if (v < lo) lo = v;
            if (v > hi) hi = v;
        }
    if (hi - lo < 48) return PC_EDGE_LINE; /* blank paper: line mode reports no edge */
    t = (lo + hi) / 2;
    for (y = y0; y <= y1; y++)
        for (x = x0; x <= x1; x++) {
            total++;
            if (grey[(size_t)y * gstride + x] < t) dark++;
        }
    return dark * 100u < total * 25u ? PC_EDGE_LINE : PC_EDGE_FILL;
}

/* The window grey at one pixel (x, y) of the image: the sigma-1 Gaussian of
   pc__rough_window computed for one pixel, clamped at the image border (it
   equals the window's value wherever the window's clamping is 3+ px away). */
static int pc__gs_at(const unsigned char *g, size_t gs, int W, int H, int x, int y, const int32_t *taps)
{
    int k, j;
    uint32_t acc = 0;
    for (k = -3; k <= 3; k++) {
        int yy = y + k < 0 ? 0 : y + k >= H ? H - 1 : y + k;
        const unsigned char *row = g + (size_t)yy * gs;
        uint32_t hacc = 0;
        for (j = -3; j <= 3; j++) {
            int xx = x + j < 0 ? 0 : x + j >= W ? W - 1 : x + j;
            hacc += (uint32_t)taps[3 + j] * row[xx];
        }
        acc += (uint32_t)taps[3 + k] * ((hacc + (1u << 5)) >> 6);
    }
    return (int)((acc + (1u << 21)) >> 22);
}

/* Extent of the line-mode component (8-connected pixels of the smoothed grey
   below thr) holding (sx, sy), over the whole image, by a flood that smooths
   only the pixels it meets. PC_OK with the bounding box; *edge set when it
   comes within 5 px of the image border. PC_ERR_LIMIT when the component is
   larger than cap pixels (a window that holds it is then the image). */
static pc_status pc__rough_extent(pc__mem *m, const unsigned char *grey, int gstride, int W, int H,
                                  int sx, int sy, int thr, size_t cap, int *box, int *edge)
{
    size_t n = (size_t)W * H, nw = (n + 31) / 32, sp = 0, scap = 4096, cnt = 0;
    uint32_t *seen = (uint32_t *)pc__alloc_n(m, nw, sizeof *seen);
    int32_t *stack = (int32_t *)pc__alloc_n(m, scap, sizeof *stack);
    int32_t taps[7];
    pc_status st = PC_OK;
    size_t s0;
    *edge = 0;
    if (!seen || !stack) { st = PC_ERR_NOMEM; goto done; }
    if (n > (size_t)INT32_MAX) { st = PC_ERR_LIMIT; goto done; }
    memset(seen, 0, nw * sizeof *seen);
    pc__gauss_make_taps(256, 3, taps);
    s0 = (size_t)sy * W + sx;
    seen[s0 >> 5] |= 1u << (s0 & 31);
    if (pc__gs_at(grey, (size_t)gstride, W, H, sx, sy, taps) >= thr) { st = PC_ERR_ARG; goto done; }
    stack[sp++] = (int32_t)s0;
    box[0] = box[2] = sx; box[1] = box[3] = sy;
    while (sp > 0) {
        int q = stack[--sp], x = q % W, y = q / W, d;
        if (++cnt > cap) { st = PC_ERR_LIMIT; goto done; }
        if (x < box[0]) box[0] = x;
        if (x > box[2]) box[2] = x;
        if (y < box[1]) box[1] = y;
        if (y > box[3]) box[3] = y;
        if (x < 5 || y < 5 || x >= W - 5 || y >= H - 5) *edge = 1;
        for (d = 0; d < 8; d++) {
            int nx = x + pc__dx8[d], ny = y + pc__dy8[d];
            size_t t;
            if (nx < 0 || ny < 0 || nx >= W || ny >= H) continue;
            t = (size_t)ny * W + nx;
            if (seen[t >> 5] & (1u << (t & 31))) continue;
            seen[t >> 5] |= 1u << (t & 31);
            if (pc__gs_at(grey, (size_t)gstride, W, H, nx, ny, taps) >= thr) continue;
            if (sp == scap) { /* grow the stack */
                int32_t *ns = (int32_t *)pc__alloc_n(m, 2 * scap, sizeof *ns);
                if (!ns) { st = PC_ERR_NOMEM; goto done; }
                memcpy(ns, stack, sp * sizeof *ns);
                pc__free(m, stack);
                stack = ns; scap *= 2;
            }
            stack[sp++] = (int32_t)t;
        }
    }
done:
    pc__free(m, stack);
    pc__free(m, seen);
    return st;
}

static void pc__rough_centred(pc__rough *r, int cx, int cy, int half, int W, int H)
{
    int x1, y1;
    r->x0 = cx - half < 0 ? 0 : cx - half;
    r->y0 = cy - half < 0 ? 0 : cy - half;
    x1 = cx + half >= W ? W - 1 : cx + half;
    y1 = cy + half >= H ? H - 1 : cy + half;
    r->w = x1 - r->x0 + 1; r->h = y1 - r->y0 + 1;
}

/* The rough stage: windows of 641, 1281, 2561, ... px centred on the click,
   until the panel's line no longer reaches the window's edge. When it does,
   the line's whole extent is measured by a flood over the image
   (pc__rough_extent, at the window's threshold) and the loop jumps to the
   first window that holds it, skipping the attempts that would fail. (A
   window fitted tightly to the extent would be cheaper still, but the
   window's median sets the paper level and so the threshold, and the stroke
   width estimate is sensitive to that threshold: measured, one dart of the
   dev set is lost.) */
static pc_status pc__rough_find(pc__mem *m, const unsigned char *grey, int gstride, int W, int H,
                                const pc__sheet_planes *sp, pc_point click, const pc_extract_params *p,
                                pc__rough *r)
{
    int half = 320, dil;
    pc_status st = PC_ERR_LIMIT;
    int cx = pc_r_round(click.x), cy = pc_r_round(click.y);
    memset(r, 0, sizeof *r);
    for (dil = 0; dil <= 2; dil++) {
        int est = 0;
        half = 320;
        for (;;) {
            int box[4] = {0, 0, 0, 0}, edge = 0, next = 2 * half;
            pc__rough_centred(r, cx, cy, half, W, H);
            if (p->edge == PC_EDGE_AUTO) {
                if (r->kind == PC_EDGE_AUTO)
                    r->kind = pc__guess_edge_kind(grey, gstride, W, H, click);
            } else r->kind = p->edge;
            r->lim_thr = -1;
            st = pc__rough_window(m, grey, gstride, W, H, sp, click, p, r, dil);
            if (st != PC_ERR_LIMIT) break;
            if (r->w >= W && r->h >= H) { st = PC_ERR_BORDER; break; }
            if (dil == 0 && r->lim_thr >= 0 && est < 4) {
                pc_status es = pc__rough_extent(m, grey, gstride, W, H, r->lim_x, r->lim_y, r->lim_thr,
                                                (size_t)W * H / 4, box, &edge);
                est++;
                if (es == PC_ERR_NOMEM) { st = es; break; }
                if (es == PC_OK && !edge) {
                    /* the first doubling whose window keeps the line 5 px from its edges
                       (edges at the image border are safe: the line is 5+ px from it) */
                    while (next < 4 * PC_MAX_SIDE &&
                           !((cx - next <= 0 || box[0] - (cx - next) >= 5) &&
                             (cy - next <= 0 || box[1] - (cy - next) >= 5) &&
                             (cx + next >= W - 1 || (cx + next) - box[2] >= 5) &&
                             (cy + next >= H - 1 || (cy + next) - box[3] >= 5)))
                        next *= 2;
                    /* that window sets the levels; the work is done on the
                       line's box plus a margin inside it */
                    pc__rough_centred(r, cx, cy, next, W, H);
                    {   /* the crop also holds the click's search disc */
                        int sr = p->search_radius;
                        if (cx - sr < box[0]) box[0] = cx - sr;
                        if (cy - sr < box[1]) box[1] = cy - sr;
                        if (cx + sr > box[2]) box[2] = cx + sr;
                        if (cy + sr > box[3]) box[3] = cy + sr;
                    }
                    r->crop[0] = box[0] - PC__ROUGH_MARGIN > r->x0 ? box[0] - PC__ROUGH_MARGIN : r->x0;
                    r->crop[1] = box[1] - PC__ROUGH_MARGIN > r->y0 ? box[1] - PC__ROUGH_MARGIN : r->y0;
                    r->crop[2] = (box[2] + PC__ROUGH_MARGIN < r->x0 + r->w - 1 ? box[2] + PC__ROUGH_MARGIN : r->x0 + r->w - 1) - r->crop[0] + 1;
                    r->crop[3] = (box[3] + PC__ROUGH_MARGIN < r->y0 + r->h - 1 ? box[3] + PC__ROUGH_MARGIN : r->y0 + r->h - 1) - r->crop[1] + 1;
                    st = pc__rough_window(m, grey, gstride, W, H, sp, click, p, r, dil);
                    r->crop[2] = 0;
                    if (st != PC_ERR_LIMIT) break;
                    /* not expected (the same component at the same threshold):
                       go on doubling without a crop */
                } else if (es == PC_OK || es == PC_ERR_LIMIT) { /* at the border, or huge: the image */
                    while (next < 4 * PC_MAX_SIDE && !(cx - next <= 0 && cy - next <= 0 &&
                                                       cx + next >= W - 1 && cy + next >= H - 1))
                        next *= 2;
                }
            }
            half = next;
        }
        if (st != PC_ERR_OPEN_TRACE) break;
    }
    return st;
}

/* Does the rough contour pass within radius px of the click, and keep
   PC__FILL_CLOSE + 2 px from the image border (a fill-mode region cut off
   by the border comes back closed along it, that far in: a drawn panel
   running off the image is no cut piece)? */
static int pc__rough_near(const pc__rough *r, pc_point click, int radius, int W, int H)
{
    pc_real r2 = PC_RI(radius), lim = PC__MUL(r2, r2), e = PC_RI(PC__FILL_CLOSE + 2);
    int i, near = 0;
    for (i = 0; i < r->n; i++) {
        pc_real dx = r->pts[i].x - click.x, dy = r->pts[i].y - click.y;
        if (r->pts[i].x < e || r->pts[i].y < e ||
            r->pts[i].x > PC_RI(W - 1) - e || r->pts[i].y > PC_RI(H - 1) - e) return 0;
        if (pc_r_abs(dx) <= r2 && pc_r_abs(dy) <= r2 && PC__MUL(dx, dx) + PC__MUL(dy, dy) <= lim) near = 1;
    }
    return near;
}

/* pc__rough_find, and in AUTO mode the other edge kind when the one guessed
   from the click's box fails: when it cannot close a trace (print on a cut
   piece can look like a drawn line in a small box, dense print on paper
   like a cut edge), and when it finds no edge or runs along the border (a
   click 10 px inside a cut piece sees mostly the piece: taken for paper,
   the piece has no line; 10 px out on the table, the table is taken for
   ink) as long as the other kind's contour passes within the search
   radius of the click and keeps off the image border (else a click far
   inside a drawn panel, or in one running off the image, would come back
   as its inner flank). */
static pc_status pc__rough_find_any(pc__mem *m, const unsigned char *grey, int gstride, int W, int H,
                                    const pc__sheet_planes *sp, pc_point click, const pc_extract_params *p,
                                    pc__rough *r)
{
    pc_status st = pc__rough_find(m, grey, gstride, W, H, sp, click, p, r);
    if ((st == PC_ERR_OPEN_TRACE || st == PC_ERR_NO_EDGE || st == PC_ERR_BORDER) && p->edge == PC_EDGE_AUTO &&
        (r->kind == PC_EDGE_LINE || r->kind == PC_EDGE_FILL)) {
        pc_extract_params q = *p;
        pc_status st2;
        q.edge = r->kind == PC_EDGE_LINE ? PC_EDGE_FILL : PC_EDGE_LINE;
        pc__rough_free(m, r);
        memset(r, 0, sizeof *r);
        st2 = pc__rough_find(m, grey, gstride, W, H, sp, click, &q, r);
        if (st2 == PC_OK && st != PC_ERR_OPEN_TRACE && !pc__rough_near(r, click, p->search_radius, W, H)) {
            pc__rough_free(m, r);   /* the first kind's error stands */
            st2 = st;
        }
        if (st2 == PC_OK || st2 == PC_ERR_NOMEM || st2 == PC_ERR_CANCELLED) st = st2;
    }
    return st;
}

/* Margin (px) of the GVF region around the rough contour's bounding box. */
static int pc__region_margin(pc_real line_w) { return 3 * pc_r_round(line_w) + 8; }

/* What the rough stage measured, as the later stages read it: the edge kind
   and levels, and the GVF region (the contour's box plus a margin, inside
   the stage's window). */
static void pc__rough_diag(const pc__rough *r, pc_extract_diag *d)
{
    pc_real minx = r->pts[0].x, maxx = minx, miny = r->pts[0].y, maxy = miny;
    int i, margin = pc__region_margin(r->line_w), rx, ry, rw, rh;
    for (i = 1; i < r->n; i++) {
        if (r->pts[i].x < minx) minx = r->pts[i].x;
        if (r->pts[i].x > maxx) maxx = r->pts[i].x;
        if (r->pts[i].y < miny) miny = r->pts[i].y;
        if (r->pts[i].y > maxy) maxy = r->pts[i].y;
    }
    rx = pc_r_floor(minx) - margin; ry = pc_r_floor(miny) - margin;
    rw = pc_r_floor(maxx) + margin - rx + 1; rh = pc_r_floor(maxy) + margin - ry + 1;
    if (rx < r->x0) { rw -= r->x0 - rx; rx = r->x0; }
    if (ry < r->y0) { rh -= r->y0 - ry; ry = r->y0; }
    if (rx + rw > r->x0 + r->w) rw = r->x0 + r->w - rx;
    if (ry + rh > r->y0 + r->h) rh = r->y0 + r->h - ry;
    d->edge_used = r->kind;
    d->rough_points = r->n;
    d->line_width = r->line_w;
    d->paper_level = r->paper; d->ink_level = r->ink;
    d->region_x = rx; d->region_y = ry; d->region_w = rw; d->region_h = rh;
}

PCDEF pc_status pc_rough_contour(const unsigned char *grey, int w, int h, int stride,
                                 pc_point click, const pc_extract_params *p,
                                 const pc_allocator *a, pc_contour *out, pc_extract_diag *diag)
{
    pc_extract_params d;
    pc__mem m;
    pc__rough r;
    pc_status st;
    if (!out) return PC_ERR_ARG;
    memset(out, 0, sizeof *out);
    if (!grey) return PC_ERR_ARG;
    if (!pc__plane_ok(w, h, stride)) return PC_ERR_SIZE;
    memset(&d, 0, sizeof d);
    if (p) d = *p;
    if (d.search_radius <= 0) d.search_radius = 25;
    if (!(click.x >= PC_RQ(-1, 2)) || !(click.y >= PC_RQ(-1, 2)) ||
        !(click.x < PC_RI(w) - PC_RQ(1, 2)) || !(click.y < PC_RI(h) - PC_RQ(1, 2)))
        return PC_ERR_OUTSIDE;
    m = pc__mem_make(a, d.max_memory);
    st = pc__rough_find_any(&m, grey, stride, w, h, NULL, click, &d, &r);
    if (st != PC_OK) return st;
    if (diag) pc__rough_diag(&r, diag);
    out->pts = r.pts; out->n = r.n; out->alloc = m.a;
    r.pts = NULL;
    pc__rough_free(&m, &r);
    return PC_OK;
}

/* ==== gvf: gradient vector flow (Xu & Prince 1998; paper eq. (6)) ======== */
/* u <- (1 - b) u + mu * lap(u) + c1,  v likewise, with dt = dx = dy = 1,
   b = fx^2 + fy^2, c = b * grad f. Stable for mu <= 1/4 (and b <= 1, which
   holds for f in [0,1] with central differences). Neumann borders. */
PCDEF pc_status pc_gvf(const pc_real *f, int w, int h, pc_real mu, int iterations,
                       pc_real *u, pc_real *v, const pc_allocator *a,
                       pc_progress_fn progress, void *progress_user)
{
    pc__mem m;
    pc_real *b, *c1, *c2, *un, *vn, *u0 = u, *v0 = v;
    size_t n;
    int x, y, it;
    pc_status st = PC_OK;
    if (!f || !u || !v) return PC_ERR_ARG;
    if (w < 2 || h < 2 || w > PC_MAX_SIDE || h > PC_MAX_SIDE) return PC_ERR_SIZE;
    if (!(mu > 0) || mu > PC_RQ(1, 4)) return PC_ERR_RANGE;
    if (iterations < 0 || iterations > 100000) return PC_ERR_RANGE;
    n = (size_t)w * h;
    m = pc__mem_make(a, 0);
    b = (pc_real *)pc__alloc_n(&m, n, sizeof *b);
    c1 = (pc_real *)pc__alloc_n(&m, n, sizeof *c1);
    c2 = (pc_real *)pc__alloc_n(&m, n, sizeof *c2);
    un = (pc_real *)pc__alloc_n(&m, n, sizeof *un);
    vn = (pc_real *)pc__alloc_n(&m, n, sizeof *vn);
    if (!b || !c1 || !c2 || !un || !vn) { st = PC_ERR_NOMEM; goto done; }
    for (y = 0; y < h; y++) {
        int ym = y > 0 ? y - 1 : 0, yp = y < h - 1 ? y + 1 : h - 1;
        for (x = 0; x < w; x++) {
            int xm = x > 0 ? x - 1 : 0, xp = x < w - 1 ? x + 1 : w - 1;
            size_t i = (size_t)y * w + x;
            pc_real fx = (f[(size_t)y * w + xp] - f[(size_t)y * w + xm]) / 2;
            pc_real fy = (f[(size_t)yp * w + x] - f[(size_t)ym * w + x]) / 2;
            pc_real bb = PC__MUL(fx, fx) + PC__MUL(fy, fy);
            b[i] = bb; c1[i] = PC__MUL(bb, fx); c2[i] = PC__MUL(bb, fy);
            u[i] = fx; v[i] = fy;
        }
    }
    for (it = 0; it < iterations; it++) {
        pc_real *t;
        for (y = 0; y < h; y++) {
            const pc_real *ur = u + (size_t)y * w, *vr = v + (size_t)y * w;
            const pc_real *uu = u + (size_t)(y > 0 ? y - 1 : 0) * w, *vu = v + (size_t)(y > 0 ? y - 1 : 0) * w;
            const pc_real *ud = u + (size_t)(y < h - 1 ? y + 1 : h - 1) * w, *vd = v + (size_t)(y < h - 1 ? y + 1 : h - 1) * w;
            pc_real *uo = un + (size_t)y * w, *vo = vn + (size_t)y * w;
            const pc_real *br = b + (size_t)y * w, *c1r = c1 + (size_t)y * w, *c2r = c2 + (size_t)y * w;
            for (x = 0; x < w; x++) {
                int xm = x > 0 ? x - 1 : 0, xp = x < w - 1 ? x + 1 : w - 1;
                pc_real lu = ur[xm] + ur[xp] + uu[x] + ud[x] - 4 * ur[x];
                pc_real lv = vr[xm] + vr[xp] + vu[x] + vd[x] - 4 * vr[x];
                uo[x] = ur[x] - PC__MUL(br[x], ur[x]) + PC__MUL(mu, lu) + c1r[x];
                vo[x] = vr[x] - PC__MUL(br[x], vr[x]) + PC__MUL(mu, lv) + c2r[x];
            }
        }
        /* swap by copy so the caller's buffers hold the result */
        t = un; un = u; u = t; t = vn; vn = v; v = t;
        if (progress && (it & 7) == 7 && progress(progress_user, PC_STAGE_GVF, it + 1, iterations)) {
            st = PC_ERR_CANCELLED; break;
        }
    }
    if (u != u0) { /* the last result sits in our buffers: copy it back */
        memcpy(u0, u, n * sizeof *u);
        memcpy(v0, v, n * sizeof *v);
        un = u; vn = v;
    }
done:
    pc__free(&m, vn);
    pc__free(&m, un);
    pc__free(&m, c2);
    pc__free(&m, c1);
    pc__free(&m, b);
    return st;
}

/* A drawn line this many px wide or more (a 300-dpi scan's) gets its GVF
   field (pc__gvf_half) and its closed-dart votes at half resolution: the
   stroke is still 2.5 px wide there. 5, not 6: a 300-dpi line measures 5 or
   6 px depending on where it is measured (a click's point, a sheet's seed),
   and the two paths then cost 1.3x apart for the same accuracy. */
#define PC__HALF_LW 5

/* ---- GVF on a band around the rough contour --------------------------------
   The snake only samples the field near where it starts, so the extraction
   runs GVF on the pixels within d px (Chebyshev) of the rough contour rather
   than over the whole region: the band's rows are spans packed one after
   another, each with a ghost cell either side (Neumann borders, as pc_gvf's
   at the region's edge), and the up/down neighbours of each run of a span
   are found once (segments), so an iteration is a plain stencil loop. */
typedef struct pc__band {
    int w, h;                  /* region */
    int32_t *row0;             /* h + 1: first span of each row */
    int32_t *sx;               /* 2 per span: x begin, x end (exclusive) */
    int32_t *soff;             /* per span: data index of its first pixel */
    int32_t *seg;              /* 4 per segment: length, centre, up, down (data indices) */
    int nspan, nseg;
    size_t nd;                 /* data cells, ghosts included */
} pc__band;

static void pc__band_free(pc__mem *m, pc__band *b)
{
    pc__free(m, b->seg); pc__free(m, b->soff); pc__free(m, b->sx); pc__free(m, b->row0);
    memset(b, 0, sizeof *b);
}

/* Data index of pixel (x, y), or -1 outside the band. */
static inline int32_t pc__band_at(const pc__band *b, int x, int y)
{
    int s;
    if (x < 0 || y < 0 || x >= b->w || y >= b->h) return -1;
    for (s = b->row0[y]; s < b->row0[y + 1]; s++)
        if (x >= b->sx[2 * s] && x < b->sx[2 * s + 1]) return b->soff[s] + (x - b->sx[2 * s]);
    return -1;
}

/* The band of mask (rw x rh, 1 = in, else 0). */
static pc_status pc__band_make(pc__mem *m, const unsigned char *mask, int w, int h, pc__band *b)
{
    int x, y, ns = 0, pass;
    size_t nd = 0;
    memset(b, 0, sizeof *b);
    b->w = w; b->h = h;
    /* the spans: runs of 1 in each row (mask is 0 or 1; 8 px a step) */
    for (y = 0; y < h; y++) {
        const unsigned char *r = mask + (size_t)y * w;
        for (x = pc__find_u8(r, 0, w, 1); x < w; x = pc__find_u8(r, pc__run_end(r, x, w, 1) + 1, w, 1)) ns++;
    }
    if (ns == 0) return PC_ERR_DEGENERATE;
    b->row0 = (int32_t *)pc__alloc_n(m, (size_t)h + 1, sizeof *b->row0);
    b->sx = (int32_t *)pc__alloc_n(m, 2 * (size_t)ns, sizeof *b->sx);
    b->soff = (int32_t *)pc__alloc_n(m, (size_t)ns, sizeof *b->soff);
    if (!b->row0 || !b->sx || !b->soff) return PC_ERR_NOMEM;
    ns = 0;
    for (y = 0; y < h; y++) {
        const unsigned char *r = mask + (size_t)y * w;
        b->row0[y] = ns;
        for (x = pc__find_u8(r, 0, w, 1); x < w; ) {
            int e = pc__run_end(r, x, w, 1) + 1;
            b->sx[2 * ns] = x; b->sx[2 * ns + 1] = e;
            b->soff[ns] = (int32_t)(nd + 1);
            nd += (size_t)(e - x) + 2;
            if (nd > (size_t)INT32_MAX / 2) return PC_ERR_SIZE;
            ns++;
            x = pc__find_u8(r, e, w, 1);
        }
    }
    b->row0[h] = ns;
    b->nspan = ns; b->nd = nd;
    /* segments: runs of a span over which the up and down neighbours are each
       inside one span of the next row, or outside the band (then the centre) */
    for (pass = 0; pass < 2; pass++) {
        int ng = 0, s;
        for (y = 0; y < h; y++)
            for (s = b->row0[y]; s < b->row0[y + 1]; s++) {
                int xa = b->sx[2 * s], xb = b->sx[2 * s + 1];
                int su = y > 0 ? b->row0[y - 1] : 0, eu = y > 0 ? b->row0[y] : 0;
                int sd = y < h - 1 ? b->row0[y + 1] : 0, ed = y < h - 1 ? b->row0[y + 2] : 0;
                x = xa;
                while (x < xb) {
                    int e = xb, k;
                    int32_t c = b->soff[s] + (x - xa), up = c, dn = c;
                    for (k = su; k < eu; k++) {
                        int ua = b->sx[2 * k], ub = b->sx[2 * k + 1];
                        if (ub <= x) continue;
                        if (ua <= x) { up = b->soff[k] + (x - ua); if (ub < e) e = ub; }
                        else if (ua < e) e = ua;
                        break;
                    }
                    for (k = sd; k < ed; k++) {
                        int da = b->sx[2 * k], db = b->sx[2 * k + 1];
                        if (db <= x) continue;
                        if (da <= x) { dn = b->soff[k] + (x - da); if (db < e) e = db; }
                        else if (da < e) e = da;
                        break;
                    }
                    if (pass) {
                        int32_t *g = b->seg + 4 * (size_t)ng;
                        g[0] = e - x; g[1] = c; g[2] = up; g[3] = dn;
                    }
                    ng++;
                    x = e;
                }
            }
        if (!pass) {
            b->seg = (int32_t *)pc__alloc_n(m, 4 * (size_t)ng, sizeof *b->seg);
            if (!b->seg) return PC_ERR_NOMEM;
        }
        b->nseg = ng;
    }
    return PC_OK;
}

/* Ghost cells take their span's end values (Neumann). */
static void pc__band_ghosts(const pc__band *b, pc_real *a)
{
    int s;
    for (s = 0; s < b->nspan; s++) {
        int32_t o = b->soff[s], n = b->sx[2 * s + 1] - b->sx[2 * s];
        a[o - 1] = a[o];
        a[o + n] = a[o + n - 1];
    }
}

/* Bilinear sample of a band field (zero outside the band, clamped to the
   region as pc__sample_r); inline, as pc__sample_u8, for the snake's loop. */
static inline pc_real pc__band_sample(const pc__band *b, const pc_real *f, pc_real x, pc_real y)
{
    int ix = pc_r_floor(x), iy = pc_r_floor(y), ix1, iy1;
    pc_real fx = x - PC_RI(ix), fy = y - PC_RI(iy), a, c, v00, v01, v10, v11;
    int32_t k;
    if (ix < 0) { ix = 0; fx = 0; }
    if (iy < 0) { iy = 0; fy = 0; }
    if (ix >= b->w - 1) { ix = b->w - 1; fx = 0; }
    if (iy >= b->h - 1) { iy = b->h - 1; fy = 0; }
    ix1 = ix + 1 < b->w ? ix + 1 : ix;
    iy1 = iy + 1 < b->h ? iy + 1 : iy;
    k = pc__band_at(b, ix, iy); v00 = k >= 0 ? f[k] : 0;
    k = pc__band_at(b, ix1, iy); v01 = k >= 0 ? f[k] : 0;
    k = pc__band_at(b, ix, iy1); v10 = k >= 0 ? f[k] : 0;
    k = pc__band_at(b, ix1, iy1); v11 = k >= 0 ? f[k] : 0;
    a = v00 + PC__MUL(fx, v01 - v00);
    c = v10 + PC__MUL(fx, v11 - v10);
    return a + PC__MUL(fy, c - a);
}

/* pc_gvf on the band: f (band layout, ghosts free) in; u, v (band layout)
   out. Same update and borders as pc_gvf, the band's edge a border. */
/* One span of eq. (6) for both components: o = x - b x + mu lap(x) + c,
   x the span (with ghost cells at -1 and n), xu/xd the rows above/below;
   b = |grad f|^2 and c = b grad f from f's span and rows (the same
   products as pc_gvf's set-up, made again each iteration rather than kept:
   three planes fewer to fault in and stream). The pointers never alias,
   which lets the compiler vectorise the loop. */
static void pc__gvf_span(int n, const pc_real *PC__RESTRICT f, const pc_real *PC__RESTRICT fu,
                         const pc_real *PC__RESTRICT fd, const pc_real *PC__RESTRICT x,
                         const pc_real *PC__RESTRICT xu, const pc_real *PC__RESTRICT xd,
                         const pc_real *PC__RESTRICT y, const pc_real *PC__RESTRICT yu,
                         const pc_real *PC__RESTRICT yd, pc_real mu,
                         pc_real *PC__RESTRICT ox, pc_real *PC__RESTRICT oy)
{
    int i;
    for (i = 0; i < n; i++) {
        pc_real fx = (f[i + 1] - f[i - 1]) / 2, fy = (fd[i] - fu[i]) / 2;
        pc_real b = PC__MUL(fx, fx) + PC__MUL(fy, fy);
        pc_real lx = x[i - 1] + x[i + 1] + xu[i] + xd[i] - 4 * x[i];
        pc_real ly = y[i - 1] + y[i + 1] + yu[i] + yd[i] - 4 * y[i];
        ox[i] = x[i] - PC__MUL(b, x[i]) + PC__MUL(mu, lx) + PC__MUL(b, fx);
        oy[i] = y[i] - PC__MUL(b, y[i]) + PC__MUL(mu, ly) + PC__MUL(b, fy);
    }
}

/* One iteration's segments [cut[k], cut[k+1]) of part k: the parts write
   disjoint cells, so they may run on any threads in any order. */
typedef struct pc__gvf_job {
    const pc__band *bd;
    const int *cut;
    const pc_real *u, *v, *f;
    pc_real *un, *vn, mu;
} pc__gvf_job;

static void pc__gvf_part(void *ctx, int k)
{
    const pc__gvf_job *J = (const pc__gvf_job *)ctx;
    const int32_t *seg = J->bd->seg;
    int g, nseg = J->bd->nseg;
    for (g = J->cut[k]; g < J->cut[k + 1]; g++) {
        const int32_t *sg = seg + 4 * (size_t)g;
        int32_t n = sg[0], c = sg[1];
        pc__gvf_span(n, J->f + c, J->f + sg[2], J->f + sg[3], J->u + c, J->u + sg[2], J->u + sg[3],
                     J->v + c, J->v + sg[2], J->v + sg[3], J->mu, J->un + c, J->vn + c);
        /* the ghost cells of the output (what pc__band_ghosts would write),
           here while their lines are in cache: segments of one span are
           contiguous, a span's ends have a ghost cell beyond them */
        if (g == 0 || sg[-4] + sg[-3] != c) { J->un[c - 1] = J->un[c]; J->vn[c - 1] = J->vn[c]; }
        if (g == nseg - 1 || sg[5] != c + n) { J->un[c + n] = J->un[c + n - 1]; J->vn[c + n] = J->vn[c + n - 1]; }
    }
}

static pc_status pc__gvf_band(pc__mem *m, const pc__band *bd, pc_real *f, pc_real mu, int iterations,
                              pc_real *u, pc_real *v, const pc_extract_params *p)
{
    size_t nd = bd->nd;
    pc_real *un, *vn, *u0 = u, *v0 = v;
    int it, g, cut[PC__PAR_PARTS + 1], parts;
    pc__gvf_job job;
    pc_status st = PC_OK;
    un = (pc_real *)pc__alloc_n(m, nd, sizeof *un);
    vn = (pc_real *)pc__alloc_n(m, nd, sizeof *vn);
    if (!un || !vn) { st = PC_ERR_NOMEM; goto done; }
    pc__band_ghosts(bd, f);
    for (g = 0; g < bd->nseg; g++) {
        const int32_t *sg = bd->seg + 4 * (size_t)g;
        int n = sg[0], i;
        const pc_real *fc = f + sg[1], *fu = f + sg[2], *fd = f + sg[3];
        for (i = 0; i < n; i++) {
            size_t k = (size_t)sg[1] + i;
            u[k] = (fc[i + 1] - fc[i - 1]) / 2; v[k] = (fd[i] - fu[i]) / 2;
        }
    }
    parts = pc__par_cut(&p->parallel, bd->seg, bd->nseg, nd, cut);
    job.bd = bd; job.cut = cut; job.f = f; job.mu = mu;
    pc__band_ghosts(bd, u);   /* later iterations write their own (pc__gvf_part) */
    pc__band_ghosts(bd, v);
    for (it = 0; it < iterations; it++) {
        pc_real *t;
        job.u = u; job.v = v; job.un = un; job.vn = vn;
        pc__par_run(&p->parallel, parts, pc__gvf_part, &job);
        t = un; un = u; u = t; t = vn; vn = v; v = t;
        if (p->progress && (it & 7) == 7 && p->progress(p->progress_user, PC_STAGE_GVF, it + 1, iterations)) {
            st = PC_ERR_CANCELLED; break;
        }
    }
    if (u != u0) {
        memcpy(u0, u, nd * sizeof *u);
        memcpy(v0, v, nd * sizeof *v);
        un = u; vn = v;
    }
done:
    pc__free(m, vn);
    pc__free(m, un);
    return st;
}

/* ==== snake: eq. (9), semi-implicit =====================================
   (A + gamma I) x_{t+1} = gamma x_t + kappa v(x_t), A the cyclic
   pentadiagonal matrix of alpha c'' - beta c'''' (Kass, Witkin, Terzopoulos).
   A + gamma I is symmetric positive definite; its Cholesky factor is banded
   except for the last two rows (the cyclic corners), so each solve is O(n). */

typedef struct pc__penta {
    int n;
    pc_real *l0, *l1, *l2;   /* L[i][i], L[i][i-1], L[i][i-2] for i < n-2 */
    pc_real *r1, *r2;        /* dense rows L[n-2][*], L[n-1][*] */
} pc__penta;

static pc_real pc__penta_coef(int n, int i, int j, pc_real c0, pc_real c1, pc_real c2)
{
    int d = i > j ? i - j : j - i;
    if (n - d < d) d = n - d;
    return d == 0 ? c0 : d == 1 ? c1 : d == 2 ? c2 : 0;
}

static pc_status pc__penta_factor(pc__mem *m, pc__penta *P, int n, pc_real alpha, pc_real beta, pc_real gamma)
{
    pc_real c0 = 2 * alpha + 6 * beta + gamma, c1 = -alpha - 4 * beta, c2 = beta;
    int i, j, rr;
    memset(P, 0, sizeof *P);
    if (n < 8) return PC_ERR_DEGENERATE;
    P->n = n;
    P->l0 = (pc_real *)pc__alloc_n(m, (size_t)n, sizeof(pc_real));
    P->l1 = (pc_real *)pc__alloc_n(m, (size_t)n, sizeof(pc_real));
    P->l2 = (pc_real *)pc__alloc_n(m, (size_t)n, sizeof(pc_real));
    P->r1 = (pc_real *)pc__alloc_n(m, (size_t)n, sizeof(pc_real));
    P->r2 = (pc_real *)pc__alloc_n(m, (size_t)n, sizeof(pc_real));
    if (!P->l0 || !P->l1 || !P->l2 || !P->r1 || !P->r2) return PC_ERR_NOMEM;
    for (i = 0; i < n - 2; i++) {
        pc_real s;
        P->l2[i] = i >= 2 ? PC__DIV(c2, P->l0[i - 2]) : 0;
        P->l1[i] = i >= 1 ? PC__DIV(c1 - (i >= 2 ? PC__MUL(P->l2[i], P->l1[i - 1]) : 0), P->l0[i - 1]) : 0;
        s = c0 - PC__MUL(P->l1[i], P->l1[i]) - PC__MUL(P->l2[i], P->l2[i]);
        if (!(s > 0)) return PC_ERR_SINGULAR;
        P->l0[i] = pc_r_sqrt(s);
    }
    for (rr = 0; rr < 2; rr++) {
        int r = n - 2 + rr;
        pc_real *row = rr ? P->r2 : P->r1, s;
        for (j = 0; j < r; j++) {
            pc_real acc = pc__penta_coef(n, r, j, c0, c1, c2), diag;
            if (j < n - 2) {
                if (j >= 1) acc -= PC__MUL(row[j - 1], P->l1[j]);
                if (j >= 2) acc -= PC__MUL(row[j - 2], P->l2[j]);
                diag = P->l0[j];
            } else { /* j == n-2, r == n-1: the dense row above */
                int k;
                for (k = 0; k < j; k++) acc -= PC__MUL(row[k], P->r1[k]);
                diag = P->r1[j];
            }
            row[j] = PC__DIV(acc, diag);
        }
        s = c0;
        for (j = 0; j < r; j++) s -= PC__MUL(row[j], row[j]);
        if (!(s > 0)) return PC_ERR_SINGULAR;
        row[r] = pc_r_sqrt(s);
    }
    return PC_OK;
}

static void pc__penta_free(pc__mem *m, pc__penta *P)
{
    pc__free(m, P->r2); pc__free(m, P->r1); pc__free(m, P->l2); pc__free(m, P->l1); pc__free(m, P->l0);
    memset(P, 0, sizeof *P);
}

/* Solves L L^T x = b and L L^T y = c in place (b becomes x, c becomes y),
   each with the same operations as a solve of its own: the two recurrences
   interleaved keep two divisions in flight instead of one. */
static void pc__penta_solve(const pc__penta *P, pc_real *b, pc_real *c)
{
    int n = P->n, i, k;
    for (i = 0; i < n - 2; i++) {
        pc_real acc = b[i], acd = c[i];
        if (i >= 1) { acc -= PC__MUL(P->l1[i], b[i - 1]); acd -= PC__MUL(P->l1[i], c[i - 1]); }
        if (i >= 2) { acc -= PC__MUL(P->l2[i], b[i - 2]); acd -= PC__MUL(P->l2[i], c[i - 2]); }
        b[i] = PC__DIV(acc, P->l0[i]);
        c[i] = PC__DIV(acd, P->l0[i]);
    }
    for (i = n - 2; i < n; i++) {
        const pc_real *row = i == n - 2 ? P->r1 : P->r2;
        pc_real acc = b[i], acd = c[i];
        for (k = 0; k < i; k++) { acc -= PC__MUL(row[k], b[k]); acd -= PC__MUL(row[k], c[k]); }
        b[i] = PC__DIV(acc, row[i]);
        c[i] = PC__DIV(acd, row[i]);
    }
    b[n - 1] = PC__DIV(b[n - 1], P->r2[n - 1]);
    c[n - 1] = PC__DIV(c[n - 1], P->r2[n - 1]);
    b[n - 2] = PC__DIV(b[n - 2] - PC__MUL(P->r2[n - 2], b[n - 1]), P->r1[n - 2]);
    c[n - 2] = PC__DIV(c[n - 2] - PC__MUL(P->r2[n - 2], c[n - 1]), P->r1[n - 2]);
    for (i = n - 3; i >= 0; i--) {
        pc_real acc = b[i], acd = c[i];
        if (i + 1 < n - 2) { acc -= PC__MUL(P->l1[i + 1], b[i + 1]); acd -= PC__MUL(P->l1[i + 1], c[i + 1]); }
        if (i + 2 < n - 2) { acc -= PC__MUL(P->l2[i + 2], b[i + 2]); acd -= PC__MUL(P->l2[i + 2], c[i + 2]); }
        acc -= PC__MUL(P->r1[i], b[n - 2]);
        acd -= PC__MUL(P->r1[i], c[n - 2]);
        acc -= PC__MUL(P->r2[i], b[n - 1]);
        acd -= PC__MUL(P->r2[i], c[n - 1]);
        b[i] = PC__DIV(acc, P->l0[i]);
        c[i] = PC__DIV(acd, P->l0[i]);
    }
}

/* (A x)_i for the snake's internal-force matrix A (alpha c'' - beta c''''),
   on coordinate 0 (x) or 1 (y), from differences so that large coordinates
   cancel before any rounding. */
static pc_real pc__penta_apply_x(const pc_point *p, int n, int i, pc_real alpha, pc_real beta, int coord)
{
    pc_real xm2, xm1, x0, xp1, xp2, d2, d4;
    x0 = coord ? p[i].y : p[i].x;
    xm1 = (coord ? p[(i - 1 + n) % n].y : p[(i - 1 + n) % n].x) - x0;
    xm2 = (coord ? p[(i - 2 + n) % n].y : p[(i - 2 + n) % n].x) - x0;
    xp1 = (coord ? p[(i + 1) % n].y : p[(i + 1) % n].x) - x0;
    xp2 = (coord ? p[(i + 2) % n].y : p[(i + 2) % n].x) - x0;
    d2 = xm1 + xp1;                        /* x[i-1] - 2x[i] + x[i+1] */
    d4 = xm2 - 4 * xm1 - 4 * xp1 + xp2;    /* x[i-2] - 4x[i-1] + 6x[i] - 4x[i+1] + x[i+2] */
    return PC__MUL(beta, d4) - PC__MUL(alpha, d2);
}

static void pc__snake_defaults(pc_snake_params *s)
{
    if (s->alpha <= 0) s->alpha = PC_RQ(5, 100);
    if (s->beta <= 0) s->beta = PC_RQ(2, 100);
    if (s->gamma <= 0) s->gamma = PC_RI(1);
    if (s->kappa <= 0) s->kappa = PC_RQ(6, 10);
    if (s->spacing <= 0) s->spacing = PC_RI(1);
    if (s->iterations <= 0) s->iterations = 300;
    if (s->tolerance <= 0) s->tolerance = PC_RQ(5, 100);
}

static pc_status pc__snake_run(pc__mem *mp, pc_contour *c, const pc_real *u, const pc_real *v,
                               int w, int h, int ox, int oy, const pc_snake_params *sp,
                               int *iterations_used, pc_real *last_motion, const pc__band *band, int half)
{
    pc_snake_params s;
    pc__mem m = *mp;
    pc__penta P;
    pc_real *bx = NULL, *by = NULL, motion = 0;
    int it = 0, i, n, max_n;
    pc_status st = PC_OK;
    if (iterations_used) *iterations_used = 0;
    if (last_motion) *last_motion = 0;
    if (!c || !c->pts || !u || !v) return PC_ERR_ARG;
    if (c->n < 8) return PC_ERR_SIZE;
    if (w < 2 || h < 2) return PC_ERR_SIZE;
    memset(&s, 0, sizeof s);
    if (sp) s = *sp;
    pc__snake_defaults(&s);
    max_n = 200000;
    memset(&P, 0, sizeof P);
    st = pc__resample_closed(&m, &c->pts, &c->n, s.spacing, max_n);
    if (st != PC_OK) return st;
    for (it = 0; it < s.iterations; it++) {
        n = c->n;
        if (P.n != n) {
            pc__free(&m, by); pc__free(&m, bx); bx = by = NULL;
            pc__penta_free(&m, &P);
            st = pc__penta_factor(&m, &P, n, s.alpha, s.beta, s.gamma);
            if (st != PC_OK) break;
            bx = (pc_real *)pc__alloc_n(&m, (size_t)n, sizeof *bx);
            by = (pc_real *)pc__alloc_n(&m, (size_t)n, sizeof *by);
            if (!bx || !by) { st = PC_ERR_NOMEM; break; }
        }
        for (i = 0; i < n; i++) {
            pc_real fx = c->pts[i].x - PC_RI(ox), fy = c->pts[i].y - PC_RI(oy), su, sv;
            if (half) {   /* a field of half the resolution: its pixel i spans 2i, 2i + 1 */
                fx = (fx - PC_RQ(1, 2)) / 2; fy = (fy - PC_RQ(1, 2)) / 2;
            }
            su = band ? pc__band_sample(band, u, fx, fy) : pc__sample_r(u, w, h, fx, fy);
            sv = band ? pc__band_sample(band, v, fx, fy) : pc__sample_r(v, w, h, fx, fy);
            if (half) { su /= 2; sv /= 2; }   /* per px of the image, not of the field */
            /* solved for the step d = x' - x: (A + gamma I) d = kappa v - A x.
               Same x' as the textbook form, but rounding acts on the small
               step, not on coordinates of thousands of px (Q16.16 drifted). */
            bx[i] = PC__MUL(s.kappa, su) - pc__penta_apply_x(c->pts, n, i, s.alpha, s.beta, 0);
            by[i] = PC__MUL(s.kappa, sv) - pc__penta_apply_x(c->pts, n, i, s.alpha, s.beta, 1);
        }
        pc__penta_solve(&P, bx, by);
        motion = 0;
        for (i = 0; i < n; i++) {
            pc_real dx = pc_r_abs(bx[i]), dy = pc_r_abs(by[i]);
            pc_real d = dx > dy ? dx : dy;
            if (d > motion) motion = d;
            c->pts[i].x += bx[i];
            c->pts[i].y += by[i];
        }
        if (motion < s.tolerance) { it++; break; }
        if ((it % 5) == 4) {
            st = pc__resample_closed(&m, &c->pts, &c->n, s.spacing, max_n);
            if (st != PC_OK) break;
        }
    }
    if (st == PC_OK) st = pc__resample_closed(&m, &c->pts, &c->n, s.spacing, max_n);
    pc__free(&m, by);
    pc__free(&m, bx);
    pc__penta_free(&m, &P);
    if (iterations_used) *iterations_used = it;
    if (last_motion) *last_motion = motion;
    if (m.peak > mp->peak) mp->peak = m.peak;
    mp->used = m.used;
    return st;
}

PCDEF pc_status pc_snake(pc_contour *c, const pc_real *u, const pc_real *v, int w, int h,
                         int ox, int oy, const pc_snake_params *sp, int *iterations_used,
                         pc_real *last_motion)
{
    pc__mem m;
    if (!c) return PC_ERR_ARG;
    m = pc__mem_make(&c->alloc, 0);
    return pc__snake_run(&m, c, u, v, w, h, ox, oy, sp, iterations_used, last_motion, NULL, 0);
}

/* ==== refine: sub-pixel boundary (beyond the paper) =====================
   The snake settles near the ridge of the edge map. Each point then moves
   along its normal to the darkness centroid of the stroke (line mode: the
   line's centre, unbiased by blur since a symmetric blur keeps centroids) or
   to the centroid of |dI/dn| (fill mode: the step edge). */

typedef struct pc__img {
    const unsigned char *g; int w, h, stride; /* smoothed window grey */
    int x0, y0;                                /* window origin in the image */
    int paper, ink;
    pc_edge_kind kind;
} pc__img;

/* Profile value at image point (x, y) offset t along n. */
static inline pc_real pc__profile(const pc__img *im, pc_point p, pc_point nrm, pc_real t)
{
#ifdef PANELCUT_FIXED
    /* saturating: p + t n can pass 32767 at the edge of a 32767 px image
       (the sample clamps to the window anyway) */
    pc_real x = pc_r_add(p.x - PC_RI(im->x0), PC__MUL(t, nrm.x)), y = pc_r_add(p.y - PC_RI(im->y0), PC__MUL(t, nrm.y));
    if (x > PC_RI(im->w)) x = PC_RI(im->w);
    if (x < -PC_RI(1)) x = -PC_RI(1);
    if (y > PC_RI(im->h)) y = PC_RI(im->h);
    if (y < -PC_RI(1)) y = -PC_RI(1);
#else
    pc_real x = p.x + PC__MUL(t, nrm.x) - PC_RI(im->x0), y = p.y + PC__MUL(t, nrm.y) - PC_RI(im->y0);
#endif
    pc_real g = pc__sample_u8(im->g, im->w, im->h, im->stride, x, y), d;
    if (im->kind == PC_EDGE_LINE) {
        d = PC__DIV(PC_RI(im->paper) - g, PC_RI(im->paper - im->ink));
    } else {
        pc_real h2 = PC_RQ(1, 2);
        pc_real a = pc__sample_u8(im->g, im->w, im->h, im->stride, x + PC__MUL(h2, nrm.x), y + PC__MUL(h2, nrm.y));
        pc_real b = pc__sample_u8(im->g, im->w, im->h, im->stride, x - PC__MUL(h2, nrm.x), y - PC__MUL(h2, nrm.y));
        d = PC__DIV(pc_r_abs(a - b), PC_RI(im->paper - im->ink));
    }
    return d < 0 ? 0 : d;
}

static pc_point pc__normal_at(const pc_point *p, int n, int i, int k)
{
    pc_point a = p[(i - k + n) % n], b = p[(i + k) % n], r;
    pc_real tx = b.x - a.x, ty = b.y - a.y, l = pc__hypot(tx, ty);
    if (l <= 0) { r.x = 0; r.y = 0; return r; }
    r.x = PC__DIV(-ty, l); r.y = PC__DIV(tx, l);
    return r;
}

/* Point i of p moved to the centroid of the profile near it, into *q;
   returns 1 when it moved. reach: how far (px) a point may move; hw: the
   centroid's half window; pmin0: the weakest response taken. */
#define PC__PROFILE_KEEP 256
static int pc__refine_point(const pc__img *im, const pc_point *p, int n, int i, pc_real reach, pc_real hw,
                            pc_real pmin0, pc_real step, pc_point *q)
{
    pc_real prof[PC__PROFILE_KEEP];
    pc_point nrm = pc__normal_at(p, n, i, 2), nrm4 = pc__normal_at(p, n, i, 5);
    pc_real c = 0, peak = 0, t, pmin = pmin0, cn;
    int it, ns = 0, kc = 0, k, read_back;
    *q = p[i];
    if (nrm.x == 0 && nrm.y == 0) return 0;
    /* near a corner the normal is a guess: strong responses only */
    if (PC__MUL(nrm.x, nrm4.x) + PC__MUL(nrm.y, nrm4.y) < PC_RQ(9, 10)) pmin = PC_RQ(35, 100);
    /* start from the response peak nearest the point (not the
       strongest: the other leg of a narrow dart may be in reach) */
    {
        pc_real prev2 = -PC_RI(1), prev = -PC_RI(1), tp = -reach - step, bestd = PC_REAL_MAX, top = 0, lim;
        /* the profile once (kept for the second scan when it fits) */
        for (t = -reach; t <= reach; t += step) {
            pc_real d = pc__profile(im, p[i], nrm, t);
            if (ns < PC__PROFILE_KEEP) prof[ns] = d;
            ns++;
            if (d > top) top = d;
        }
        lim = PC__MUL(top, PC_RQ(7, 10));
        if (lim < pmin) lim = pmin;
        for (t = -reach, k = 0; t <= reach + step; t += step, k++) {
            pc_real d = t > reach ? -PC_RI(1) :
                        k < ns && ns <= PC__PROFILE_KEEP ? prof[k] : pc__profile(im, p[i], nrm, t);
            if (prev >= prev2 && prev >= d && prev >= lim && pc_r_abs(tp) < bestd) {
                bestd = pc_r_abs(tp); peak = prev; c = tp; kc = k - 1;
            }
            prev2 = prev; prev = d; tp = t;
        }
    }
    if (peak < pmin) return 0;
    /* the first round starts on the scan's grid: with quarter-pixel steps
       and a window of whole quarters its samples are the scan's, exactly
       (every t a multiple of 1/4, no rounding), so they are read back */
    read_back = step == PC_RQ(1, 4) && ns <= PC__PROFILE_KEEP && PC_RI(pc_r_floor(4 * hw)) == 4 * hw &&
                PC_RI(pc_r_floor(4 * reach)) == 4 * reach;
    kc -= pc_r_round(4 * hw);
    for (it = 0; it < 4; it++) {
        pc_real sw = 0, st = 0, floor_ = PC__MUL(peak, PC_RQ(25, 100));
        for (t = c - hw, k = kc; t <= c + hw; t += step, k++) {
            pc_real d = (it == 0 && read_back && k >= 0 && k < ns ? prof[k] : pc__profile(im, p[i], nrm, t)) - floor_;
            if (d <= 0) continue;
            sw += d; st += PC__MUL(d, t);
        }
        if (sw <= 0) break;
        cn = PC__DIV(st, sw);
        /* the fourth round only where the third still moved the centroid
           by 1/256 px or more (3 points in 100 at 60 dpi, 3 in 1000 at
           300). Ending after the second left the dev set's accuracy as it
           was but parted the fixed and float builds by 1.5 px where label
           letters touch a line (a bump removed in one build only) */
        if (it > 1 && pc_r_abs(cn - c) < PC_RQ(1, 256)) { c = cn; break; }
        c = cn;
    }
    if (im->kind != PC_EDGE_LINE) {   /* fill: no step in the point's place (see pmin0) */
        if (c > reach) c = reach;
        if (c < -reach) c = -reach;
    }
    if (pc_r_abs(c) > reach) return 0;
    if (im->kind != PC_EDGE_LINE && peak < pmin + PC_RQ(1, 10))
        c = PC__DIV(PC__MUL(c, peak - pmin), PC_RQ(1, 10));
    q->x = p[i].x + PC__MUL(c, nrm.x);
    q->y = p[i].y + PC__MUL(c, nrm.y);
    return 1;
}

/* One pass over the points [k n / parts, (k + 1) n / parts) of part k:
   each reads p and writes only its own tmp cells and count. */
typedef struct pc__refine_job {
    const pc__img *im;
    const pc_point *p;
    pc_point *tmp;
    int n, parts, moved[PC__PAR_PARTS];
    pc_real reach, hw, pmin0, step;
} pc__refine_job;

static void pc__refine_part(void *ctx, int k)
{
    pc__refine_job *J = (pc__refine_job *)ctx;
    int i, e, moved = 0;
    pc__par_range(J->n, k, J->parts, &i, &e);
    for (; i < e; i++) moved += pc__refine_point(J->im, J->p, J->n, i, J->reach, J->hw, J->pmin0, J->step, &J->tmp[i]);
    J->moved[k] = moved;
}

/* Moves each point to the centroid of the profile near it (two passes, the
   second within the stroke); returns the moves of both passes.
   reach: how far (px) a point may move. */
static int pc__refine_points(const pc__img *im, pc_point *p, int n, pc_real line_w, pc_real reach, pc_point *tmp,
                             const pc_parallel *par)
{
    pc__refine_job job;
    int pass, k, moved = 0;
    pc_real hw = im->kind == PC_EDGE_LINE ? PC__MUL(line_w, PC_RQ(3, 4)) : PC_RQ(3, 2);
    if (hw < PC_RI(1)) hw = PC_RI(1);
    job.im = im; job.p = p; job.tmp = tmp; job.n = n; job.hw = hw;
    /* the profile's step: 1/4 px, or 1/16 of a line wider than 4 px (the
       centroid of a wide stroke needs no finer samples, and the cost per
       point then stays that of a 4 px line) */
    job.step = hw > PC_RI(3) ? hw / 12 : PC_RQ(1, 4);
    /* the weakest response taken: a drawn stroke's, or a cut edge's
       steepest step (fill mode; a photo's edge blurred over 3-4 px steps
       by a quarter of the contrast per px, and was left where the snake
       put it, 1-1.3 px inside). In fill mode the move ramps in over the
       first 0.1 above it, so no threshold decides a point's place (the
       fixed and the float build differ in the last bits of a response). */
    job.pmin0 = im->kind == PC_EDGE_LINE ? PC_RQ(35, 100) : PC_RQ(15, 100);
    /* about 300 profile samples a point: parts worth handing out from
       PC__PAR_MIN / 64 points */
    job.parts = pc__par_parts(par, (size_t)n, PC__PAR_MIN / 64, n);
    for (pass = 0; pass < 2; pass++) {
        job.reach = reach;
        pc__par_run(par, job.parts, pc__refine_part, &job);
        for (k = 0; k < job.parts; k++) moved += job.moved[k];
        memcpy(p, tmp, (size_t)n * sizeof *p);
        reach = hw;
    }
    return moved;
}

/* Distance of p from the line through a and b (len = |b - a| > 0). */
static pc_real pc__chord_dist(pc_point a, pc_point b, pc_real len, pc_point p)
{
    return PC__DIV(pc_r_abs(PC__MUL(b.x - a.x, p.y - a.y) - PC__MUL(b.y - a.y, p.x - a.x)), len);
}

/* Distance of p from the line through a along the unit direction d. */
static pc_real pc__line_dist(pc_point a, pc_point d, pc_point p)
{
    return pc_r_abs(PC__MUL(d.x, p.y - a.y) - PC__MUL(d.y, p.x - a.x));
}

/* One point standing out of a straight run of the boundary (a T-junction
   where an inner line meets the outline pulls the stroke's centroid along
   that line): narrower than any drawn feature, it goes back on the chord of
   its neighbours. Corners are untouched: the runs either side must agree. */
static void pc__refine_despike(pc_point *p, int n)
{
    int i;
    if (n < 8) return;
    for (i = 0; i < n; i++) {
        pc_point a = p[(i - 1 + n) % n], b = p[(i + 1) % n], c = p[i];
        pc_point a2 = p[(i - 3 + n) % n], b2 = p[(i + 3) % n];
        pc_real ux = b.x - a.x, uy = b.y - a.y, l = pc__hypot(ux, uy);
        pc_real ix = a.x - a2.x, iy = a.y - a2.y, ox = b2.x - b.x, oy = b2.y - b.y;
        pc_real li = pc__hypot(ix, iy), lo = pc__hypot(ox, oy), dev;
        if (l <= 0 || l > PC_RI(2) || li <= 0 || lo <= 0) continue;
        dev = pc__chord_dist(a, b, l, c);
        if (dev <= PC_RQ(1, 2)) continue;
        /* the runs in and out agree with each other and with the chord
           (within about 30 degrees) */
        if (PC__MUL(ix, ox) + PC__MUL(iy, oy) < PC__MUL(PC__MUL(li, lo), PC_RQ(87, 100))) continue;
        if (PC__MUL(ix, ux) + PC__MUL(iy, uy) < PC__MUL(PC__MUL(li, l), PC_RQ(87, 100))) continue;
        p[i].x = a.x + ux / 2;
        p[i].y = a.y + uy / 2;
    }
}

/* Unit direction from a to b, 0 when they coincide; *len gets |b - a|. */
static pc_point pc__unit(pc_point a, pc_point b, pc_real *len)
{
    pc_point u; pc_real l = pc__hypot(b.x - a.x, b.y - a.y);
    u.x = 0; u.y = 0;
    if (len) *len = l;
    if (l > 0) { u.x = PC__DIV(b.x - a.x, l); u.y = PC__DIV(b.y - a.y, l); }
    return u;
}

/* Cubic Hermite from a (tangent ta) to b (tangent tb), both scaled by len;
   taken from a, whose step to b is short (saturating in the fixed build:
   a curve bulging past 32767 px at the image's edge). */
static pc_point pc__hermite(pc_point a, pc_point ta, pc_point b, pc_point tb, pc_real len, pc_real t)
{
    pc_real t2 = PC__MUL(t, t), t3 = PC__MUL(t2, t);
    pc_real h01 = 3 * t2 - 2 * t3;
    pc_real h10 = PC__MUL(t3 - 2 * t2 + t, len), h11 = PC__MUL(t3 - t2, len);
    pc_point r;
    r.x = pc_r_add(a.x, PC__MUL(h01, b.x - a.x) + PC__MUL(h10, ta.x) + PC__MUL(h11, tb.x));
    r.y = pc_r_add(a.y, PC__MUL(h01, b.y - a.y) + PC__MUL(h10, ta.y) + PC__MUL(h11, tb.y));
    return r;
}

/* Whether p[k-f..k] lie within 0.3 px of their chord (indices mod n). */
static int pc__run_straight(const pc_point *p, int n, int k, int f)
{
    pc_point a = p[((k - f) % n + n) % n], b = p[((k % n) + n) % n];
    pc_real l = pc__hypot(b.x - a.x, b.y - a.y);
    int q;
    if (l < PC_RI(f) / 2) return 0;
    for (q = k - f + 1; q < k; q++)
        if (pc__chord_dist(a, b, l, p[((q % n) + n) % n]) > PC_RQ(3, 10)) return 0;
    return 1;
}

/* How far (0..1) the points between p[i] and p[i + s] are to move onto the
   Hermite from p[i] to p[i + s]; -1 where the far run is not straight or
   does not carry on the near one. */
static pc_real pc__bump_weight(const pc_point *p, int n, int i, int s, int f, int smax, pc_real dmax,
                               pc_point d1, pc_point *d2o, pc_real *lco)
{
    pc_point a = p[i], b = p[(i + s) % n], d2, c;
    pc_real lc, worst = 0, off = 0, agree = PC_RQ(94, 100), al, bl;
    int q;
    if (!pc__run_straight(p, n, i + s + f, f)) return -PC_RI(1);
    d2 = pc__unit(b, p[(i + s + f) % n], NULL);
    c = pc__unit(a, b, &lc);
    if (lc <= 0 || lc > PC_RI(smax)) return -PC_RI(1);
    if (PC__MUL(d1.x, d2.x) + PC__MUL(d1.y, d2.y) < agree ||
        PC__MUL(d1.x, c.x) + PC__MUL(d1.y, c.y) < agree ||
        PC__MUL(d2.x, c.x) + PC__MUL(d2.y, c.y) < agree) return -PC_RI(1);
    {   /* and the far run goes on where the near one would (as far as their
           turn takes it): a run stepped sideways onto a parallel stroke (a
           letter's stem) is no return */
        pc_real turn = pc_r_abs(PC__MUL(d1.x, d2.y) - PC__MUL(d1.y, d2.x));
        pc_real slack = PC_RQ(1, 2) + PC__MUL(lc, turn);
        if (pc__line_dist(a, d1, b) > slack || pc__line_dist(a, d2, b) > slack) return -PC_RI(1);
    }
    /* off both runs' lines (a corner turning less than 20 degrees keeps its
       points on them); where no point is 0.4 px off, nothing moves */
    for (q = 1; q < s; q++) {
        pc_point z = p[(i + q) % n];
        pc_real e1 = pc__line_dist(a, d1, z), e2 = pc__line_dist(b, d2, z);
        if (e2 < e1) e1 = e2;
        if (e1 > off) off = e1;
    }
    *d2o = d2; *lco = lc;
    if (off <= PC_RQ(4, 10)) return 0;
    /* and off the curve joining the runs */
    for (q = 1; q < s && worst <= dmax; q++) {
        pc_point z = p[(i + q) % n];
        pc_real best = PC_REAL_MAX;
        int k, ns = 2 * s;
        for (k = 0; k <= ns; k++) {
            pc_point h = pc__hermite(a, d1, b, d2, lc, PC_RQ(k, ns));
            pc_real dd = pc__hypot(z.x - h.x, z.y - h.y);
            if (dd < best) best = dd;
        }
        if (best > worst) worst = best;
    }
    /* the move ramps in from 0.4 to 0.8 px off (and out over the last
       0.5 px below dmax), so no threshold decides a point's place (the two
       builds differ in the last bits) */
    al = PC__DIV((worst < off ? worst : off) - PC_RQ(4, 10), PC_RQ(4, 10));
    bl = PC__DIV(dmax - worst, PC_RQ(1, 2));
    if (al > PC_RI(1)) al = PC_RI(1);
    if (bl < al) al = bl;
    if (al < 0) al = 0;
    return al;
}

/* A short bump out of a smooth run (a letter, an arrow head or a notch
   touching the line pulls the stroke's centroid towards its own ink for a
   few px): where the runs either side are straight, agree in direction
   (within 20 degrees) and the points between them leave the smooth curve
   joining them (a cubic Hermite on the runs' tangents) and both runs'
   lines by 0.8 px (fully; from 0.4 px in part) up to a line width + 2.5 px,
   those points go back on that curve. A drawn cutting line has no such
   feature: its corners turn the runs, and a dart or notch cut goes deeper.
   Spans up to 12 line widths (24 px at least). */
static void pc__refine_debump(pc_point *p, int n, pc_real line_w)
{
    int f = pc_r_round(line_w) + 2, smax = pc_r_round(PC__MUL(line_w, PC_RI(12))), i, s, q;
    pc_real dmax = line_w + PC_RQ(5, 2);
    if (f < 4) f = 4;
    if (smax < 24) smax = 24;
    if (n < 4 * (smax + 2 * f)) return;
    for (i = 0; i < n; i++) {
        pc_point d1, d2, bd2, a = p[i];
        pc_real lc, blc = 0, al, best = -PC_RI(1);
        int s0 = 0, bs = 0;
        if (!pc__run_straight(p, n, i, f)) continue;
        d1 = pc__unit(p[(i - f + n) % n], a, NULL);
        bd2 = d1;
        /* the first span whose far run is straight and carries on, and the
           next f spans (where the far run's test flips from one build to
           the other at the bump's end, both builds see the same best) */
        for (s = 2; s <= smax && (!s0 || s <= s0 + f); s++) {
            al = pc__bump_weight(p, n, i, s, f, smax, dmax, d1, &d2, &lc);
            if (al < 0) continue;
            if (!s0) s0 = s;
            if (al > best) { best = al; bs = s; bd2 = d2; blc = lc; }
        }
        if (!s0) continue;
        for (q = 1; q < bs && best > 0; q++) {
            pc_point h = pc__hermite(a, d1, p[(i + bs) % n], bd2, blc, PC_RQ(q, bs)), *z = &p[(i + q) % n];
            z->x += PC__MUL(best, h.x - z->x);
            z->y += PC__MUL(best, h.y - z->y);
        }
        i += (best > 0 ? bs : s0) - 1;   /* the next span starts at this one's end */
    }
}

/* ==== corners and darts (Sec. 2, dart steps 1-7, and beyond) ============
   The paper finds dart legs as Hough lines inside z that meet at a small
   angle near a Harris corner, and splices b_i -> q_p -> b_j into z. Here a
   corner is where the contour turns sharply at the scale of the line width;
   its exact position is the intersection of lines fitted to the two sides
   beyond the zone that the stroke (or the region opening) rounds. A dart is
   a concave corner of interior angle below T1 whose legs meet at that
   intersection, which is the paper's q_p; its leg ends b_i, b_j are the
   nearest corners along each leg. */

typedef struct pc__corner { int i; pc_point at; int concave; pc_real cosang; int dart; } pc__corner;

/* Total least-squares line through points p[a..b] (indices mod n). */
static int pc__fit_line(const pc_point *p, int n, int a, int b, pc_point *c, pc_point *dir)
{
    int k, cnt = 0;
    pc__len sx = 0, sy = 0; /* 64-bit in the fixed build: past 255 points the sum passes 32767 */
    pc_real sxx = 0, syy = 0, sxy = 0, mx, my, l;
    pc_point o = p[((a % n) + n) % n];
    for (k = a; k <= b; k++) {
        pc_point q = p[((k % n) + n) % n];
        pc_real dx = q.x - o.x, dy = q.y - o.y;
        sx += dx; sy += dy; cnt++;
    }
    if (cnt < 3) return 0;
    mx = (pc_real)(sx / cnt); my = (pc_real)(sy / cnt);
#ifdef PANELCUT_FIXED
    {   /* second moments as Q32 sums in 64 bits, then means (Q16) */
        int64_t axx = 0, ayy = 0, axy = 0;
        for (k = a; k <= b; k++) {
            pc_point q = p[((k % n) + n) % n];
            int64_t dx = q.x - o.x - mx, dy = q.y - o.y - my;
            axx += dx * dx; ayy += dy * dy; axy += dx * dy;
        }
        sxx = pc_r_sat64(axx / cnt / 65536); syy = pc_r_sat64(ayy / cnt / 65536); sxy = pc_r_sat64(axy / cnt / 65536);
    }
#else
    for (k = a; k <= b; k++) {
        pc_point q = p[((k % n) + n) % n];
        pc_real dx = q.x - o.x - mx, dy = q.y - o.y - my;
        sxx += dx * dx; syy += dy * dy; sxy += dx * dy;
    }
#endif
    {   /* principal direction of the 2x2 scatter matrix */
        pc_real tr = sxx - syy, disc = pc__hypot(tr, 2 * sxy);
        pc_real ex = sxy * 2, ey = disc - tr; /* eigenvector for the largest eigenvalue */
        if (pc_r_abs(ex) + pc_r_abs(ey) <= 0) { ex = PC_RI(1); ey = 0; if (syy > sxx) { ex = 0; ey = PC_RI(1); } }
        l = pc__hypot(ex, ey);
        if (tr > 0 && pc_r_abs(sxy) <= 0) { ex = PC_RI(1); ey = 0; l = PC_RI(1); }
        dir->x = PC__DIV(ex, l); dir->y = PC__DIV(ey, l);
    }
    c->x = o.x + mx; c->y = o.y + my;
    return 1;
}

static int pc__intersect(pc_point c1, pc_point d1, pc_point c2, pc_point d2, pc_point *x)
{
    pc_real den = PC__MUL(d1.x, d2.y) - PC__MUL(d1.y, d2.x), t;
    if (pc_r_abs(den) < PC_RQ(1, 200)) return 0;
    t = PC__DIV(PC__MUL(c2.x - c1.x, d2.y) - PC__MUL(c2.y - c1.y, d2.x), den);
    x->x = c1.x + PC__MUL(t, d1.x);
    x->y = c1.y + PC__MUL(t, d1.y);
    return 1;
}

/* Even-odd test: is x inside the closed polygon p? */
static int pc__inside(const pc_point *p, int n, pc_point x)
{
    int i, j, in = 0;
    for (i = 0, j = n - 1; i < n; j = i++) {
        if ((p[i].y > x.y) != (p[j].y > x.y)) {
            pc_real t = PC__DIV(x.y - p[i].y, p[j].y - p[i].y);
            if (x.x < p[i].x + PC__MUL(t, p[j].x - p[i].x)) in = !in;
        }
    }
    return in;
}

static pc_real pc__cos_at(const pc_point *p, int n, int i, int k, int *concave)
{
    pc_point a = p[(i - k % n + n) % n], b = p[(i + k) % n], o = p[i];
    pc_real ax = a.x - o.x, ay = a.y - o.y, bx = b.x - o.x, by = b.y - o.y;
    pc_real la = pc__hypot(ax, ay), lb = pc__hypot(bx, by), cr;
    if (la <= 0 || lb <= 0) { *concave = 0; return PC_RI(-1); }
    /* turn direction: cross of incoming (o - a) and outgoing (b - o) */
    cr = PC__MUL(-ax, by) - PC__MUL(-ay, bx);
    *concave = cr < 0;
    return PC__DIV(PC__MUL(ax, bx) + PC__MUL(ay, by), PC__MUL(la, lb));
}

/* cos of an angle in degrees, by its Taylor series (no libm, both builds),
   on the angle reduced to [0, 90] first (cos is even, 360-periodic and
   cos(180 - a) = -cos a): up to x^12 the series is within 1e-8 there, but
   0.95 off at 345 degrees, which once bent the notch search's rays. */
static pc_real pc__cos_deg(pc_real deg)
{
    pc_real a = pc_r_abs(deg), x, x2, term = PC_RI(1), sum = PC_RI(1);
    int k, neg = 0;
    /* the callers' angles are within +-360 (parameters are checked to 170
       degrees); far beyond, or NaN, counts as 0 (no overflow in the floor) */
    if (!(a < PC_RI(32000))) a = 0;
    if (a >= PC_RI(360)) a -= PC_RI(360) * pc_r_floor(PC__DIV(a, PC_RI(360)));
    if (a < 0 || a >= PC_RI(360)) a = 0; /* rounding at a multiple of 360 */
    if (a > PC_RI(180)) a = PC_RI(360) - a;
    if (a > PC_RI(90)) { a = PC_RI(180) - a; neg = 1; }
    x = PC__MUL(a, PC_RQ(31416, 1800000));
    x2 = PC__MUL(x, x);
    for (k = 1; k <= 6; k++) {
        term = PC__DIV(PC__MUL(-term, x2), PC_RI((2 * k - 1) * (2 * k)));
        sum += term;
    }
    return neg ? -sum : sum;
}

/* Fits both sides of corner i over [k1, k2] points away; *x the meeting point,
   *cosang the cosine of the angle between the sides. 0: a side has no fit;
   2: the sides are parallel (no meeting point; *x untouched). */
static int pc__corner_fit(const pc_point *p, int n, int i, int k1, int k2, pc_point *x,
                          pc_point *ca, pc_point *da, pc_point *cb, pc_point *db, pc_real *cosang)
{
    if (!pc__fit_line(p, n, i - k2, i - k1, ca, da)) return 0;
    if (!pc__fit_line(p, n, i + k1, i + k2, cb, db)) return 0;
    /* orient da from side A towards the corner, db from the corner into B */
    {
        pc_point pa = p[((i - k2) % n + n) % n], pb = p[(i + k2) % n];
        if (PC__MUL(da->x, p[i].x - pa.x) + PC__MUL(da->y, p[i].y - pa.y) < 0) { da->x = -da->x; da->y = -da->y; }
        if (PC__MUL(db->x, pb.x - p[i].x) + PC__MUL(db->y, pb.y - p[i].y) < 0) { db->x = -db->x; db->y = -db->y; }
    }
    *cosang = -(PC__MUL(da->x, db->x) + PC__MUL(da->y, db->y)); /* interior angle between the sides */
    return pc__intersect(*ca, *da, *cb, *db, x) ? 1 : 2;
}

/* Is there ink (line mode) or an edge (fill mode) all along a -> b? Each
   sample (best of five across the segment) must reach half the line's
   darkness, or a tenth of the piece/table step per px, except in runs of at
   most `gap` samples inside the segment (a notch on a straight side). Keeps
   a corner snap that two curved sides would throw off the line. */
static int pc__ink_at(const pc__img *im, pc_point a, pc_point b, pc_point n, int s, int steps)
{
    pc_point p;
    pc_real best = 0, d, o, t = PC_RQ(s, 1) / steps;
    p.x = a.x + PC__MUL(t, b.x - a.x);
    p.y = a.y + PC__MUL(t, b.y - a.y);
    for (o = -PC_RI(1); o <= PC_RI(1); o += PC_RQ(1, 2)) {
        d = pc__profile(im, p, n, o);
        if (d > best) best = d;
    }
    /* fill mode: the profile is the edge's step across the segment (a
       photo's soft edge steps by 0.2-0.35 of the contrast per px, the
       piece's or the table's texture by under 0.05) */
    return best >= (im->kind == PC_EDGE_LINE ? PC_RQ(1, 2) : PC_RQ(1, 10));
}

static int pc__ink_gap(const pc__img *im, pc_point a, pc_point b, int gap)
{
    pc_real len = pc__hypot(b.x - a.x, b.y - a.y);
    pc_point n;
    int steps, s, run = 0;
    steps = pc_r_round(len) + 1;
    n.x = len > 0 ? PC__DIV(-(b.y - a.y), len) : 0;
    n.y = len > 0 ? PC__DIV(b.x - a.x, len) : 0;
    /* with no gap allowed any bare sample decides: the middle one first,
       where a chord that leaves the line is farthest from it */
    if (gap <= 0 && !pc__ink_at(im, a, b, n, steps / 2, steps)) return 0;
    for (s = 0; s <= steps; s++) {
        if (pc__ink_at(im, a, b, n, s, steps)) run = 0;
        else if (++run > gap || s == 0 || s == steps) return 0;
    }
    return 1;
}

static int pc__ink_along(const pc__img *im, pc_point a, pc_point b)
{
    return pc__ink_gap(im, a, b, 0);
}

/* Quadratic side s(t) = a + b t + c t^2 in the frame (o, d) of the side's
   line fit over p[i0..i1]; t is scaled by 1/64 to keep sums in range. */
typedef struct pc__quad { pc_point o, d; pc_real a, b, c; } pc__quad;

static int pc__fit_quad(const pc_point *p, int n, int i0, int i1, pc_point o, pc_point d, pc__quad *q)
{
    pc__len s0 = 0, s1 = 0, s2 = 0, s3 = 0, s4 = 0, r0 = 0, r1 = 0, r2 = 0;
    pc_real m[3][4], det;
    int k, r, c, cnt = 0;
    for (k = i0; k <= i1; k++) {
        pc_point v = p[((k % n) + n) % n];
        pc_real dx = v.x - o.x, dy = v.y - o.y;
        pc_real t = PC__DIV(PC__MUL(dx, d.x) + PC__MUL(dy, d.y), PC_RI(64));
        pc_real sv = PC__MUL(dx, -d.y) + PC__MUL(dy, d.x), t2 = PC__MUL(t, t);
        s0 += PC_RI(1); s1 += t; s2 += t2; s3 += PC__MUL(t2, t); s4 += PC__MUL(t2, t2);
        r0 += sv; r1 += PC__MUL(sv, t); r2 += PC__MUL(sv, t2);
        cnt++;
    }
    if (cnt < 6) return 0;
#ifdef PANELCUT_FIXED
    { /* sums in 64 bits: past Q16.16 (long legs: t^4 passes 32767 at 861 px
         from o) there is no quadratic fit and the legs meet as lines */
        const pc__len lim = PC_REAL_MAX, v[8] = { s0, s1, s2, s3, s4, r0, r1, r2 };
        for (k = 0; k < 8; k++) if (v[k] >= lim || v[k] <= -lim) return 0;
    }
#endif
    m[0][0] = (pc_real)s0; m[0][1] = (pc_real)s1; m[0][2] = (pc_real)s2; m[0][3] = (pc_real)r0;
    m[1][0] = (pc_real)s1; m[1][1] = (pc_real)s2; m[1][2] = (pc_real)s3; m[1][3] = (pc_real)r1;
    m[2][0] = (pc_real)s2; m[2][1] = (pc_real)s3; m[2][2] = (pc_real)s4; m[2][3] = (pc_real)r2;
    for (c = 0; c < 3; c++) {     /* Gauss-Jordan with partial pivoting */
        int piv = c;
        for (r = c + 1; r < 3; r++) if (pc_r_abs(m[r][c]) > pc_r_abs(m[piv][c])) piv = r;
        if (pc_r_abs(m[piv][c]) <= 0) return 0;
        if (piv != c) for (k = 0; k < 4; k++) { pc_real t = m[c][k]; m[c][k] = m[piv][k]; m[piv][k] = t; }
        for (r = 0; r < 3; r++) {
            pc_real f;
            if (r == c) continue;
            f = PC__DIV(m[r][c], m[c][c]);
            for (k = c; k < 4; k++) m[r][k] -= PC__MUL(f, m[c][k]);
        }
    }
    det = m[0][0];
    if (pc_r_abs(det) <= 0 || pc_r_abs(m[1][1]) <= 0 || pc_r_abs(m[2][2]) <= 0) return 0;
    q->o = o; q->d = d;
    q->a = PC__DIV(m[0][3], m[0][0]);
    q->b = PC__DIV(m[1][3], m[1][1]);
    q->c = PC__DIV(m[2][3], m[2][2]);
    /* an ill-conditioned fit (a near-degenerate side) is no use */
    if (pc_r_abs(q->a) > PC_RI(1000) || pc_r_abs(q->b) > PC_RI(1000) || pc_r_abs(q->c) > PC_RI(1000)) return 0;
    return 1;
}

static pc_point pc__quad_at(const pc__quad *q, pc_real t)
{
    pc_real ts = PC__DIV(t, PC_RI(64)), s = q->a + PC__MUL(q->b, ts) + PC__MUL(q->c, PC__MUL(ts, ts));
    pc_point r;
    r.x = q->o.x + PC__MUL(t, q->d.x) - PC__MUL(s, q->d.y);
    r.y = q->o.y + PC__MUL(t, q->d.y) + PC__MUL(s, q->d.x);
    return r;
}

/* Where two quadratic sides meet, by Newton from the lines' meeting point x. */
static int pc__quad_meet(const pc__quad *qa, const pc__quad *qb, pc_point *x)
{
    pc_real ta = PC__MUL(x->x - qa->o.x, qa->d.x) + PC__MUL(x->y - qa->o.y, qa->d.y);
    pc_real tb = PC__MUL(x->x - qb->o.x, qb->d.x) + PC__MUL(x->y - qb->o.y, qb->d.y);
    pc_real h = PC_RQ(1, 4);
    int it;
    if (pc_r_abs(ta) > PC_RI(4000) || pc_r_abs(tb) > PC_RI(4000)) return 0;
    for (it = 0; it < 8; it++) {
        pc_point pa = pc__quad_at(qa, ta), pb = pc__quad_at(qb, tb);
        pc_point pa2 = pc__quad_at(qa, ta + h), pb2 = pc__quad_at(qb, tb + h);
        /* saturating differences: a wild step must not overflow Q16.16 */
        pc_real fx = pc_r_sub(pa.x, pb.x), fy = pc_r_sub(pa.y, pb.y);
        pc_real j11 = PC__DIV(pc_r_sub(pa2.x, pa.x), h), j12 = -PC__DIV(pc_r_sub(pb2.x, pb.x), h);
        pc_real j21 = PC__DIV(pc_r_sub(pa2.y, pa.y), h), j22 = -PC__DIV(pc_r_sub(pb2.y, pb.y), h);
        pc_real det = pc_r_sub(PC__MUL(j11, j22), PC__MUL(j12, j21)), da, db;
        if (pc_r_abs(det) < PC_RQ(1, 10000)) return 0;
        da = PC__DIV(pc_r_sub(PC__MUL(j22, fx), PC__MUL(j12, fy)), det);
        db = PC__DIV(pc_r_sub(PC__MUL(j11, fy), PC__MUL(j21, fx)), det);
        /* a diverging step (nearly parallel sides) gives up before the
           parameters leave any sane range (and Q16.16's) */
        if (pc_r_abs(da) > PC_RI(1000) || pc_r_abs(db) > PC_RI(1000)) return 0;
        ta -= da; tb -= db;
        if (pc_r_abs(ta) > PC_RI(4000) || pc_r_abs(tb) > PC_RI(4000)) return 0;
        if (pc_r_abs(da) + pc_r_abs(db) < PC_RQ(1, 1000)) break;
    }
    {
        pc_point pa = pc__quad_at(qa, ta), pb = pc__quad_at(qb, tb);
        if (pc__hypot(pc_r_sub(pa.x, pb.x), pc_r_sub(pa.y, pb.y)) > PC_RQ(1, 2)) return 0;
        x->x = PC__MID(pa.x, pb.x); x->y = PC__MID(pa.y, pb.y);
    }
    return 1;
}

/* ---- fill mode: a dart's apex from the wedge's width (beyond the paper) ----
   A dart cut into a piece is a wedge of table colour whose tip the snake
   cannot follow (the rough region's closing fills it where it is narrower
   than 2 PC__FILL_CLOSE, and the last pixels are sub-pixel wide). From the
   traced tip q, along the legs' bisector u, the wedge's width at distance s
   is its darkness integrated across it (blur keeps the integral), between
   the piece's level at the window's ends and the table's level inside this
   wedge; the window shrinks with the width, so a level error does not add
   a constant. The width falls linearly to zero at the apex: fit w(s) =
   a + b s where PC__WEDGE_LO <= w <= w(0) / 2 (the part nearest the apex,
   which curved legs also fit) and extrapolate to w = 0. The walk stops
   where the width has run out, or where it widens again past a minimum (a
   printed line going on from the tip). 1 with *apex when the fit is a clear
   taper that ends within 6 px of the walk, 0 otherwise. Measured on the 9
   cut-piece darts of the fixtures and patterns-dev: 8 apexes within 1 px
   (the ninth, a shoulder dart the snake never enters, has no tip to start
   from). */
#define PC__WEDGE_STEP PC_RQ(1, 2)
#define PC__WEDGE_LO PC_RQ(1, 2)
#define PC__WEDGE_MAX 512 /* samples along the axis (256 px) */
#define PC__WEDGE_PROF 160 /* samples across it (hw up to 40 px) */
static pc_real pc__wedge_width(const pc__img *im, pc_point c, pc_point v, pc_real hw, pc_real table,
                               pc_real *centre)
{
    pc_real g[PC__WEDGE_PROF], t, sum = 0, mom = 0, lvl = 0, span;
    int k, n = 0, ne = 0;
    for (t = -hw; t <= hw && n < PC__WEDGE_PROF; t += PC_RQ(1, 2)) {
        pc_real x = c.x + PC__MUL(t, v.x) - PC_RI(im->x0), y = c.y + PC__MUL(t, v.y) - PC_RI(im->y0);
        g[n++] = pc__sample_u8(im->g, im->w, im->h, im->stride, x, y);
    }
    /* the piece's own level from both ends (light falls off across a table) */
    for (k = 0; k < n; k++) if (k < 3 || k >= n - 3) { lvl += g[k]; ne++; }
    lvl = ne ? lvl / ne : PC_RI(im->paper);
    span = lvl - table;
    if (span < PC_RI(8)) { *centre = 0; return 0; }
    for (k = 0; k < n; k++) {
        pc_real d = PC__DIV(lvl - g[k], span);
        if (d < 0) d = 0;
        if (d > PC_RI(1)) d = PC_RI(1);
        sum += d / 2;
        mom += PC__MUL(d / 2, PC__MUL(PC_RI(k), PC_RQ(1, 2)) - hw);
    }
    *centre = sum > PC_RQ(1, 8) ? PC__DIV(mom, sum) : 0;
    return sum;
}

static int pc__fill_dart_apex(const pc__img *im, pc_point q, pc_point da, pc_point db, pc_real reach,
                              pc_point *apex)
{
    pc_point u, v, c = q, at[PC__WEDGE_MAX];
    pc_real wv[PC__WEDGE_MAX], l, w0, hw, cen, wmax = 0, wmin = PC_RI(1000), table = PC_RI(im->ink);
    pc_real s0 = 0, s1 = 0, s2 = 0, r0 = 0, r1 = 0, det, a, b, sa;
    int k, n = 0, low = 0, cnt = 0, kmax = pc_r_round(PC__DIV(reach, PC__WEDGE_STEP));
    u.x = da.x - db.x; u.y = da.y - db.y;
    l = pc__hypot(u.x, u.y);
    if (l < PC_RQ(1, 10)) return 0;
    u.x = PC__DIV(u.x, l); u.y = PC__DIV(u.y, l);
    v.x = -u.y; v.y = u.x;
    if (kmax > PC__WEDGE_MAX) kmax = PC__WEDGE_MAX;
    w0 = pc__wedge_width(im, c, v, PC_RI(16), PC_RI(im->ink), &cen);
    if (w0 < PC_RI(1)) return 0;
    if (w0 > PC_RI(4)) {   /* the table's level inside this wedge, from its middle */
        pc_real t, g = 0;
        int ng = 0;
        for (t = cen - w0 / 4; t <= cen + w0 / 4; t += PC_RQ(1, 2)) {
            g += pc__sample_u8(im->g, im->w, im->h, im->stride, c.x + PC__MUL(t, v.x) - PC_RI(im->x0),
                               c.y + PC__MUL(t, v.y) - PC_RI(im->y0));
            ng++;
        }
        if (ng) table = g / ng;
        w0 = pc__wedge_width(im, c, v, PC_RI(16), table, &cen);
        if (w0 < PC_RI(1)) return 0;
    }
    hw = w0 + PC_RI(3);
    if (hw > PC_RI(39)) hw = PC_RI(39);
    for (k = 0; k < kmax; k++) {
        pc_real w;
        if (k > 0) {   /* the window follows the wedge's width: no level error grows with it */
            hw = wv[n - 1] + PC_RI(3);
            if (hw > PC_RI(39)) hw = PC_RI(39);
        }
        w = pc__wedge_width(im, c, v, hw, table, &cen);
        c.x += PC__MUL(cen, v.x) / 2; c.y += PC__MUL(cen, v.y) / 2;   /* follow a curved leg */
        at[n] = c; wv[n] = w; n++;
        if (w > wmax) wmax = w;
        if (w < wmin) wmin = w;
        if (w < PC_RQ(1, 4) || w < w0 / 10) { if (++low >= 4) break; } else low = 0;
        /* past the taper's end something else (a printed line) widens it again */
        if (wmin < PC__MUL(w0, PC_RQ(3, 10)) && w > wmin + PC_RQ(1, 2) + w0 / 10) { n--; break; }
        c.x += PC__MUL(PC__WEDGE_STEP, u.x); c.y += PC__MUL(PC__WEDGE_STEP, u.y);
    }
    /* the taper: least squares of w on s (s / 64, w / 16 keep sums in range) */
    for (k = 0; k < n; k++) {
        pc_real sv = PC__DIV(PC__MUL(PC_RI(k), PC__WEDGE_STEP), PC_RI(64)), w = wv[k] / 16;
        if (wv[k] < PC__WEDGE_LO || wv[k] > w0 / 2) continue;
        s0 += PC_RI(1); s1 += sv; s2 += PC__MUL(sv, sv); r0 += w; r1 += PC__MUL(sv, w);
        cnt++;
    }
    if (cnt < 4) return 0;
    det = PC__MUL(s0, s2) - PC__MUL(s1, s1);
    if (det <= 0) return 0;
    b = PC__DIV(PC__MUL(s0, r1) - PC__MUL(s1, r0), det);   /* (w/16) per (s/64) */
    a = PC__DIV(r0 - PC__MUL(b, s1), s0);
    if (b >= -PC_RQ(1, 20) || a <= 0) return 0;           /* no clear taper */
    sa = PC__MUL(PC__DIV(a, -b), PC_RI(64));              /* px from q to the apex */
    if (sa < 0 || sa > PC__MUL(PC_RI(n), PC__WEDGE_STEP) + PC_RI(6)) return 0;
    k = pc_r_floor(PC__DIV(sa, PC__WEDGE_STEP));
    if (k >= n - 1) {
        pc_real e = sa - PC__MUL(PC_RI(n - 1), PC__WEDGE_STEP);
        apex->x = at[n - 1].x + PC__MUL(e, u.x); apex->y = at[n - 1].y + PC__MUL(e, u.y);
    } else {
        pc_real f = PC__DIV(sa - PC__MUL(PC_RI(k), PC__WEDGE_STEP), PC__WEDGE_STEP);
        apex->x = at[k].x + PC__MUL(f, at[k + 1].x - at[k].x);
        apex->y = at[k].y + PC__MUL(f, at[k + 1].y - at[k].y);
    }
    return 1;
}

/* A corner's side fit (pc__corner_fit) with the ranges it used, as one
   value: the corner stage fits again farther out in three places (a U-turn
   inside a dart's merge zone, a meeting point on the wrong side of the
   trace, a sharp corner's merge zone). */
typedef struct pc__sidefit { int ok, k1, k2; pc_point x, ca, da, cb, db; pc_real cang; } pc__sidefit;
static pc__sidefit pc__side_fit(const pc_point *q, int n, int ci, int k1, int k2)
{
    pc__sidefit f;
    memset(&f, 0, sizeof f);
    f.k1 = k1; f.k2 = k2;
    f.ok = pc__corner_fit(q, n, ci, k1, k2, &f.x, &f.ca, &f.da, &f.cb, &f.db, &f.cang);
    return f;
}

/* Both sides of a fit run straight: every fitted point within a px of its
   side's line (a range reaching round the next corner does not). */
static int pc__side_straight(const pc_point *q, int n, int ci, const pc__sidefit *f)
{
    int k;
    for (k = f->k1; k <= f->k2; k++) {
        pc_point a = q[((ci - k) % n + n) % n], b = q[(ci + k) % n];
        pc_real ea = PC__MUL(a.x - f->ca.x, -f->da.y) + PC__MUL(a.y - f->ca.y, f->da.x);
        pc_real eb = PC__MUL(b.x - f->cb.x, -f->db.y) + PC__MUL(b.y - f->cb.y, f->db.x);
        if (pc_r_abs(ea) > PC_RI(1) || pc_r_abs(eb) > PC_RI(1)) return 0;
    }
    return 1;
}

typedef struct pc__cornerset {
    pc__corner *c; int n, cap;
} pc__cornerset;

/* Finds corners, snaps each to its sides' intersection, splices them into
   the contour (the paper's b_i -> q_p -> b_j for darts) and marks darts. */
/* A narrow dart's legs, fitted outside the zone where their strokes merge,
   meet a little past the apex when a fit tilts (at 15 degrees a tilt of 0.1
   degree moves the meeting point 1 px along the bisector) and the splice
   then leaves the ink there. The apex is on the bisector: from *x back
   towards the trace's turn c, the first point both legs reach on the ink. */
static int pc__dart_apex_back(const pc__img *im, pc_point c, pc_point sa, pc_point sb, pc_point *x)
{
    pc_real len = pc__hypot(x->x - c.x, x->y - c.y), t;
    pc_point y;
    if (len <= PC_RQ(1, 2)) return 0;
    for (t = len - PC_RQ(1, 2); t > 0; t -= PC_RQ(1, 2)) {
        pc_real f = PC__DIV(t, len);
        y.x = c.x + PC__MUL(f, x->x - c.x);
        y.y = c.y + PC__MUL(f, x->y - c.y);
        if (pc__ink_along(im, sa, y) && pc__ink_along(im, y, sb)) { *x = y; return 1; }
    }
    return 0;
}

/* A convex corner sharper than 60 degrees whose sides curve towards the
   tip (a bodice's side point): straight fits of the sides meet short of
   the apex, inside the merged strokes, and their bisector u can be 45
   degrees off the tip's. A drawn line's round join ends the ink in a half
   disc of half a stroke round the apex, so the ink's extreme point along
   any u within that disc's arc lies half a stroke beyond the apex along u.
   Rays along u from *x and from points beside it (up to 2 widths + 4 px
   either way) give where the stroke's darkness falls below half; the
   farthest end (parabolic between the rays) less a third of the measured
   width (a run of pixels counted at the half level of the blurred stroke,
   about 1.5 times its true width: on the seven convex tips under 60
   degrees in patterns-dev the ink ends 0.96-1.59 px past the truth's apex,
   0.58-0.80 of half the measured width) is the apex. The point moves
   there in full when it lies 2 px or more ahead of *x along u, not at all
   under 1 px (a ramp between, so that no threshold decides the place). No
   move when a ray ends on ink (another mark beyond the tip). */
#define PC__TIP_RAYS 129
/* The ink's farthest end along u from rays starting back px behind x and
   up to reach px beside it: *tip, along u from x, less a third of the
   measured width; *lat, across (v = u turned +90). 0 when no ray leaves the
   ink or one ends on it. */
static int pc__ink_tip(const pc__img *im, pc_point x, pc_point u, pc_real line_w, pc_real back, pc_real reach,
                       pc_real *tip, pc_real *lat)
{
    pc_real step = PC_RQ(1, 4), lim = PC__MUL(line_w, PC_RI(3)) + PC_RI(4) + back, half = PC_RQ(1, 2);
    pc_real ends[PC__TIP_RAYS], l, best = -PC_RI(1);
    pc_point v, o;
    int nr = 0, kb = -1;
    v.x = -u.y; v.y = u.x;
    for (l = -reach; l <= reach && nr < PC__TIP_RAYS; l += step, nr++) {
        pc_real prev, t, end = -PC_RI(1);
        o.x = x.x + PC__MUL(l, v.x) - PC__MUL(back, u.x); o.y = x.y + PC__MUL(l, v.y) - PC__MUL(back, u.y);
        prev = pc__profile(im, o, u, 0);
        for (t = step; t <= lim; t += step) {
            pc_real d = pc__profile(im, o, u, t);
            if (prev >= half && d < half)   /* a crossing, linear between the samples */
                end = t - step + PC__DIV(PC__MUL(prev - half, step), prev - d);
            prev = d;
        }
        if (prev >= half) return 0;
        ends[nr] = end;
        if (end > best) { best = end; kb = nr; }
    }
    if (kb < 0 || best < 0) return 0;
    l = -reach + PC__MUL(PC_RI(kb), step);
    if (kb > 0 && kb < nr - 1 && ends[kb - 1] >= 0 && ends[kb + 1] >= 0) {
        pc_real a = ends[kb - 1], c = ends[kb + 1], den = a - 2 * best + c;
        if (den < 0) {
            pc_real off = PC__DIV(a - c, 2 * den);   /* in steps, within +-1/2 */
            if (off > half) off = half;
            if (off < -half) off = -half;
            l -= PC__MUL(off, step);
        }
    }
    *tip = best - back - PC__DIV(line_w, PC_RI(3));
    *lat = l;
    return 1;
}

static int pc__tip_forward(const pc__img *im, pc_point u, pc_real line_w, pc_point *x)
{
    pc_real tip, lat, wgt;
    pc_point v;
    if (!pc__ink_tip(im, *x, u, line_w, 0, PC__MUL(line_w, PC_RI(2)) + PC_RI(4), &tip, &lat)) return 0;
    if (tip <= PC_RI(1)) return 0;
    v.x = -u.y; v.y = u.x;
    wgt = tip >= PC_RI(2) ? PC_RI(1) : tip - PC_RI(1);
    x->x += PC__MUL(PC__MUL(tip, u.x) + PC__MUL(lat, v.x), wgt);
    x->y += PC__MUL(PC__MUL(tip, u.y) + PC__MUL(lat, v.y), wgt);
    return 1;
}

/* A drawn dart's apex x moved along u (unit, towards the apex) to where
   its legs' ink ends (rays within 1 px of u, less a third of the width),
   when that lies within a line width + 3 px of x. w: the rounded width. */
static int pc__dart_apex_along(const pc__img *im, pc_point x, pc_point u, pc_real line_w, int w, pc_point *y)
{
    pc_real tip, lat;
    if (!pc__ink_tip(im, x, u, line_w, PC_RI(w + 4), PC_RI(1), &tip, &lat) || pc_r_abs(tip) > PC_RI(w + 3))
        return 0;
    y->x = x.x + PC__MUL(tip, u.x);
    y->y = x.y + PC__MUL(tip, u.y);
    return 1;
}

static pc_status pc__corners_and_darts(pc__mem *m, pc_point **pts, int *np, const pc__img *im,
                                       pc_real line_w, pc_real round_r, const pc_extract_params *p,
                                       pc__cornerset *cs)
{
    pc_point *q = *pts, *out = NULL;
    int n = *np, i, j, k, nout = 0, cap;
    pc_real *cosv = NULL;
    int *order = NULL, *k1s = NULL;
    pc_real cthr = -pc__cos_deg(p->corner_deg);   /* cos of (180 - corner_deg) */
    pc_real cdart = pc__cos_deg(p->dart_t1_deg);  /* interior angle below T1 */
    /* sides fitted away from the turn that meet within half the corner angle
       of straight: a bump or notch, not a corner (their near-parallel
       intersection is ill-conditioned and lands anywhere along the side) */
    pc_real cside = -pc__cos_deg(p->corner_deg / 2);
    int w = pc_r_round(line_w) < 1 ? 1 : pc_r_round(line_w);
    int rr = pc_r_round(round_r);
    pc_status st = PC_OK;

    k = 2 * w + 2;
    if (k < 5) k = 5;
    cs->n = 0;
    cosv = (pc_real *)pc__alloc_n(m, (size_t)n, sizeof *cosv);
    order = (int *)pc__alloc_n(m, (size_t)n, sizeof *order);
    k1s = (int *)pc__alloc_n(m, (size_t)n, sizeof *k1s);
    cs->cap = 256;
    cs->c = (pc__corner *)pc__alloc_n(m, (size_t)cs->cap, sizeof *cs->c);
    if (!cosv || !order || !k1s || !cs->c) { st = PC_ERR_NOMEM; goto done; }
    for (i = 0; i < n; i++) { int cc; cosv[i] = pc__cos_at(q, n, i, k, &cc); (void)cc; }
    /* candidates: local maxima of the cosine (sharpest turns) above threshold */
    {
        int nc = 0;
        for (i = 0; i < n; i++) {
            int best = 1;
            if (cosv[i] <= cthr) continue;
            for (j = 1; j <= k && best; j++) {
                if (cosv[(i + j) % n] > cosv[i]) best = 0;
                if (cosv[(i - j + n) % n] >= cosv[i]) best = 0;
            }
            if (best) order[nc++] = i;
        }
        /* sharpest first (insertion sort; few candidates) */
        for (i = 1; i < nc; i++) {
            int v = order[i];
            for (j = i - 1; j >= 0 && cosv[order[j]] < cosv[v]; j--) order[j + 1] = order[j];
            order[j + 1] = v;
        }
        for (j = 0; j < nc && cs->n < cs->cap; j++) {
            int ci = order[j], concave, ok, t, clash = 0, dartlike, have_q = 0;
            pc_point xq;
            pc_real reach;
            pc__sidefit f;
            {
                int k1 = 2 * w + 2 + rr, k2 = k1 + (k1 > 12 ? k1 : 12);
                if (k2 * 4 > n) continue;
                f = pc__side_fit(q, n, ci, k1, k2);
            }
            ok = f.ok;
            /* a U-turn whose sides are fitted inside a dart's merge zone is
               one line (the bisector): move out along the legs until they part */
            while ((!ok || f.cang > PC_RQ(998, 1000)) && (f.k1 + 40) * 4 <= n && f.k1 < 200) {
                f = pc__side_fit(q, n, ci, f.k1 + 10, f.k1 + 40);
                ok = f.ok;
            }
            if (!ok || (ok == 2 && f.cang > cside)) continue;
            if (f.cang <= cside) {
                /* near-parallel sides: a bump or notch on a straight run.
                   Their intersection is ill-conditioned (it slides along the
                   side with the fit's last bits); take the middle of the
                   turn point's feet on both sides instead */
                pc_real ta = PC__MUL(q[ci].x - f.ca.x, f.da.x) + PC__MUL(q[ci].y - f.ca.y, f.da.y);
                pc_real tb = PC__MUL(q[ci].x - f.cb.x, f.db.x) + PC__MUL(q[ci].y - f.cb.y, f.db.y);
                f.x.x = (f.ca.x + PC__MUL(ta, f.da.x) + f.cb.x + PC__MUL(tb, f.db.x)) / 2;
                f.x.y = (f.ca.y + PC__MUL(ta, f.da.y) + f.cb.y + PC__MUL(tb, f.db.y)) / 2;
            }
            /* the true corner lies inside the traced polygon exactly when the
               panel's corner is concave (the trace rounds it outwards) */
            concave = pc__inside(q, n, f.x);
            if (pc__hypot(f.x.x - q[ci].x, f.x.y - q[ci].y) < PC_RQ(1, 2)) {
                /* on the trace itself (a spliced dart's apex): the even-odd
                   test is a coin toss there. Test 1 px on, past the turn
                   (away from the middle of its sides): inside the polygon
                   beyond a concave turn, outside beyond a convex one */
                pc_point sa = q[((ci - f.k1) % n + n) % n], sb = q[(ci + f.k1) % n], mid, u, pt;
                pc_real lu;
                mid.x = (sa.x + sb.x) / 2; mid.y = (sa.y + sb.y) / 2;
                u = pc__unit(mid, f.x, &lu);
                pt.x = f.x.x + u.x; pt.y = f.x.y + u.y;
                if (lu > 0) concave = pc__inside(q, n, pt);
            }
            if (f.cang <= PC_RQ(1, 2)) {
                /* ... and so on the side the trace's own turn says: where
                   not, a side's fit reached into the rounding (a shadow or
                   print at a cut piece's corner rounds it over 10 px):
                   fit the sides twice as far out */
                int tc, k1b = 2 * f.k1, k2b = 2 * f.k1 + (f.k2 - f.k1);
                (void)pc__cos_at(q, n, ci, k, &tc);
                if (tc != concave && k2b * 4 <= n) {
                    pc__sidefit fb = pc__side_fit(q, n, ci, k1b, k2b);
                    if (fb.ok == 1 && pc__inside(q, n, fb.x) == tc) { f = fb; concave = tc; }
                }
            }
            dartlike = concave && f.cang > cdart; /* legs meet at less than T1 */
            if (dartlike || f.cang > PC_RQ(1, 2)) { /* a dart, or any corner sharper than 60 deg */
                pc_real s2, c2, tanh2;
                int lm;
                /* merge zone where the two legs' strokes touch: w / (2 tan(theta/2)) */
                s2 = PC__DIV(PC_RI(1) - f.cang, PC_RI(2)); /* sin^2(theta/2) */
                c2 = PC_RI(1) - s2; tanh2 = s2 > 0 ? pc_r_sqrt(PC__DIV(s2, c2)) : 0;
                lm = tanh2 > PC_RQ(1, 100) ? pc_r_round(PC__DIV(PC_RI(w), 2 * tanh2)) : 200;
                if (lm + 2 * w > f.k1) {
                    int span;
                    if ((lm + 2 * w + 30) * 4 > n) continue;
                    /* the sides beyond the merge zone, over 30 points or, where
                       that runs round the next corner (a short dart's leg),
                       fewer */
                    for (span = 30; span >= 10; span -= 10) {
                        f = pc__side_fit(q, n, ci, lm + 2 * w, lm + 2 * w + span);
                        if (f.ok == 1 && pc__side_straight(q, n, ci, &f)) break;
                    }
                    if (span < 10) f = pc__side_fit(q, n, ci, lm + 2 * w, lm + 2 * w + 30);
                    ok = f.ok == 1;
                }
                if (ok) {   /* legs may curve (waistcoat darts): meet as quadratics */
                    pc__quad qa, qb;
                    int e2 = f.k1 + 3 * (f.k2 - f.k1);
                    xq = f.x;
                    if (e2 * 3 < n && pc__fit_quad(q, n, ci - e2, ci - f.k1, f.ca, f.da, &qa) &&
                        pc__fit_quad(q, n, ci + f.k1, ci + e2, f.cb, f.db, &qb) && pc__quad_meet(&qa, &qb, &xq) &&
                        pc__hypot(xq.x - f.x.x, xq.y - f.x.y) < PC_RI(2 * w + 4))
                        have_q = 1;
                }
                reach = PC_RI(2 * f.k1 + 3 * w); /* the trace may stop short of the apex */
            } else {
                reach = PC_RI(f.k1 + 2 * w);
            }
            if (!ok) continue;
            if (im->kind == PC_EDGE_FILL && dartlike) {
                /* a cut wedge: the apex where its width runs out */
                pc_point xa;
                if (!pc__fill_dart_apex(im, q[ci], f.da, f.db, PC_RI(256), &xa)) continue;
                f.x = xa;
            } else if (pc__hypot(f.x.x - q[ci].x, f.x.y - q[ci].y) > reach) continue;
            else {   /* the splice S -> X -> E must run on the stroke; straight
                   legs first, then the quadratic meeting point */
                pc_point sa = q[((ci - f.k1) % n + n) % n], sb = q[(ci + f.k1) % n];
                if (f.cang <= cside ? !pc__ink_gap(im, sa, sb, f.k1)
                                  : !pc__ink_along(im, sa, f.x) || !pc__ink_along(im, f.x, sb)) {
                    if (have_q && pc__ink_along(im, sa, xq) && pc__ink_along(im, xq, sb)) f.x = xq;
                    else if (!dartlike || !pc__dart_apex_back(im, q[ci], sa, sb, &f.x)) continue;
                }
            }
            if (im->kind == PC_EDGE_LINE && !concave && f.cang > PC_RQ(1, 2)) {
                pc_point u, y = f.x, sa = q[((ci - f.k1) % n + n) % n], sb = q[(ci + f.k1) % n];
                pc_real lu;
                u.x = f.da.x - f.db.x; u.y = f.da.y - f.db.y;   /* the outward bisector */
                u = pc__unit(pc_point_make(0, 0), u, &lu);
                if (lu > 0 && pc__tip_forward(im, u, line_w, &y) &&
                    pc__ink_along(im, sa, y) && pc__ink_along(im, y, sb)) f.x = y;
            } else if (im->kind == PC_EDGE_LINE && dartlike) {
                /* a drawn dart's apex is the tip of its legs' ink too (a
                   round join): the ink's end places it along the bisector,
                   where the legs' meeting point slides with their fits'
                   last bits (across it, the legs place it better) */
                pc_point u, y, sa = q[((ci - f.k1) % n + n) % n], sb = q[(ci + f.k1) % n];
                pc_real lu;
                u.x = f.da.x - f.db.x; u.y = f.da.y - f.db.y;   /* from the mouth to the apex */
                u = pc__unit(pc_point_make(0, 0), u, &lu);
                if (lu > 0 && pc__dart_apex_along(im, f.x, u, line_w, w, &y) &&
                    pc__ink_along(im, sa, y) && pc__ink_along(im, y, sb)) f.x = y;
            }
            for (t = 0; t < cs->n; t++) {
                int d = cs->c[t].i - ci;
                if (d < 0) d = -d;
                if (n - d < d) d = n - d;
                if (d <= f.k1 + k1s[t] + 2) clash = 1;
            }
            if (clash) continue;
            cs->c[cs->n].i = ci;
            cs->c[cs->n].at = f.x;
            cs->c[cs->n].concave = concave;
            cs->c[cs->n].cosang = f.cang;
            cs->c[cs->n].dart = dartlike && f.cang > cdart && !p->no_darts;
            k1s[cs->n] = f.k1;
            cs->n++;
        }
    }
    /* sort accepted corners by index */
    for (i = 1; i < cs->n; i++) {
        pc__corner v = cs->c[i]; int vk = k1s[i];
        for (j = i - 1; j >= 0 && cs->c[j].i > v.i; j--) { cs->c[j + 1] = cs->c[j]; k1s[j + 1] = k1s[j]; }
        cs->c[j + 1] = v; k1s[j + 1] = vk;
    }
    if (cs->n == 0) goto done;
    /* splice: replace (i - k1, i + k1) around each corner by straight runs
       to its intersection point; rotate so that no range wraps */
    cap = n + 64 * cs->n + 16;
    for (i = 0; i < cs->n; i++) cap += 4 * k1s[i] + 8 + (int)pc_r_round(pc__hypot(cs->c[i].at.x - q[cs->c[i].i].x, cs->c[i].at.y - q[cs->c[i].i].y)) * 2;
    out = (pc_point *)pc__alloc_n(m, (size_t)cap, sizeof *out);
    if (!out) { st = PC_ERR_NOMEM; goto done; }
    {
        int start = (cs->c[0].i - k1s[0] + n) % n; /* begin at the first range's start */
        int pos = 0, ci = 0;
        while (pos < n && nout < cap - 4) {
            int idx = (start + pos) % n;
            if (ci < cs->n && idx == (cs->c[ci].i - k1s[ci] + n) % n) {
                pc_point a = q[idx], b = q[(cs->c[ci].i + k1s[ci]) % n], x = cs->c[ci].at;
                int seg, s, len;
                for (seg = 0; seg < 2; seg++) {
                    pc_point from = seg ? x : a, to = seg ? b : x;
                    len = pc_r_round(pc__hypot(to.x - from.x, to.y - from.y)) + 1;
                    if (len < 1) len = 1;
                    for (s = 0; s < len && nout < cap - 2; s++) {
                        pc_real t = PC_RQ(s, 1) / len;
                        if (seg == 1 && s == 0) { cs->c[ci].i = nout; }
                        out[nout].x = from.x + PC__MUL(t, to.x - from.x);
                        out[nout].y = from.y + PC__MUL(t, to.y - from.y);
                        nout++;
                    }
                }
                pos += 2 * k1s[ci];
                ci++;
                continue;
            }
            out[nout++] = q[idx];
            pos++;
        }
    }
    pc__free(m, q);
    *pts = out; *np = nout; out = NULL;
done:
    pc__free(m, out);
    pc__free(m, k1s);
    pc__free(m, order);
    pc__free(m, cosv);
    return st;
}

/* ---- notch marks (beyond the paper) ----
   A notch is a small ring (or dot) centred on the cutting line. Seen from a
   point P of the outline, rays leaving P at least 40 degrees off the
   outline's direction, between 1.6 line widths and 5 line widths + 2 px,
   all meet the ring's ink, on both sides of the line; a line crossing the
   outline, a parallel seam line or text meets only some rays, or rays on
   one side only. Score of P: over each side, the second weakest ray's
   strongest darkness; then the weaker side. Notches are the score's peaks
   above PC__NOTCH_MIN along the outline, a ring's width apart. */
#define PC__MAX_NOTCHES 64 /* notches kept per panel */
#define PC__NOTCH_RAYS 24
#define PC__NOTCH_MIN PC_RQ(1, 5)
static pc_real pc__notch_score(const pc__img *im, const pc_point *z, int n, int k, pc_real lw,
                               const pc_point *ray, pc_point *nrm)
{
    pc_point t = pc__normal_at(z, n, k, 2), tg;
    pc_real r0 = PC__MUL(lw, PC_RQ(16, 10)), r1 = PC__MUL(lw, PC_RI(5)) + PC_RI(2), side[2][2];
    /* the radii's step: 1/2 px, or 1/8 of a line wider than 4 px (as the
       refinement's profile: the cost per point stays that of a 4 px line) */
    pc_real rs = lw > PC_RI(4) ? lw / 8 : PC_RQ(1, 2);
    int j, s;
    if (t.x == 0 && t.y == 0) return 0;
    tg.x = t.y; tg.y = -t.x; /* the outline's direction (normal_at turns it by +90) */
    *nrm = t;
    if (r0 < PC_RI(2)) r0 = PC_RI(2);
    pc_real at[PC__NOTCH_RAYS], lo[2], hi[2];
    int na = 0, weak[2] = {0, 0};
    for (s = 0; s < 2; s++) side[s][0] = side[s][1] = PC_RI(2);
    for (j = 0; j < PC__NOTCH_RAYS; j++) {
        pc_real c = PC__MUL(ray[j].x, tg.x) + PC__MUL(ray[j].y, tg.y), best = 0, bestr = r0, rr;
        pc_real on = PC__MUL(ray[j].x, t.x) + PC__MUL(ray[j].y, t.y);
        if (pc_r_abs(c) > PC_RQ(766, 1000)) continue; /* within 40 degrees of the outline */
        for (rr = r0; rr <= r1; rr += rs) {
            pc_real d = pc__profile(im, z[k], ray[j], rr);
            if (d > best) { best = d; bestr = rr; }
        }
        at[na++] = bestr;
        s = on > 0;
        /* two rays of a side under half the notch threshold: the score (the
           sides' second-weakest ray) is below it too, and a score that low
           neither makes a peak nor widens one (pc__find_notches), so stop */
        if (best < PC__NOTCH_MIN / 2 && ++weak[s] >= 2) return 0;
        if (best < side[s][0]) { side[s][1] = side[s][0]; side[s][0] = best; }
        else if (best < side[s][1]) side[s][1] = best;
    }
    if (side[0][1] > PC_RI(1) || side[1][1] > PC_RI(1) || na < 6) return 0;
    /* a ring: every ray meets the ink at about the same radius (text and
       crossing strokes at any); the spread of the radii without the two
       extremes each way must stay within 2 px */
    lo[0] = lo[1] = r1 + PC_RI(1); hi[0] = hi[1] = 0;
    for (j = 0; j < na; j++) {
        if (at[j] < lo[0]) { lo[1] = lo[0]; lo[0] = at[j]; } else if (at[j] < lo[1]) lo[1] = at[j];
        if (at[j] > hi[0]) { hi[1] = hi[0]; hi[0] = at[j]; } else if (at[j] > hi[1]) hi[1] = at[j];
    }
    if (hi[1] - lo[1] > PC_RI(2)) return 0;
    return side[0][1] < side[1][1] ? side[0][1] : side[1][1];
}

/* Notches along the outline z, at most max: the scores' peaks that are the
   largest within a ring's reach either side. *found is how many. */
static pc_status pc__find_notches(pc__mem *m, const pc__img *im, const pc_point *z, int n, pc_real lw,
                                  pc_notch *out, int max, int *found)
{
    pc_point ray[PC__NOTCH_RAYS];
    pc_point *nrm = NULL;
    pc_real *sc = NULL;
    int i, k, gap = pc_r_round(PC__MUL(lw, PC_RI(5))) + 2;
    *found = 0;
    if (im->kind != PC_EDGE_LINE || n < 4 * gap + 8) return PC_OK;
    sc = (pc_real *)pc__alloc_n(m, (size_t)n, sizeof *sc);
    nrm = (pc_point *)pc__alloc_n(m, (size_t)n, sizeof *nrm);
    if (!sc || !nrm) { pc__free(m, nrm); pc__free(m, sc); return PC_ERR_NOMEM; }
    for (i = 0; i < PC__NOTCH_RAYS; i++) {
        ray[i].x = pc__cos_deg(PC_RI(i * 360 / PC__NOTCH_RAYS));
        ray[i].y = pc__cos_deg(PC_RI(90 - i * 360 / PC__NOTCH_RAYS));
    }
    for (k = 0; k < n; k++) {
        nrm[k].x = nrm[k].y = 0;
        sc[k] = pc__notch_score(im, z, n, k, lw, ray, &nrm[k]);
    }
    for (k = 0; k < n && *found < max; k++) {
        int j, kc = k, peak = sc[k] >= PC__NOTCH_MIN;
        for (j = 1; j <= gap && peak; j++) {
            pc_real a = sc[(k - j + n) % n], b = sc[(k + j) % n];
            if (a > sc[k] || b >= sc[k]) peak = 0; /* ties: the first of them */
        }
        if (!peak) continue;
        {   /* the centre: the middle of the stretch scoring half the peak */
            int a = 0, b = 0;
            while (a < gap && sc[(k - a - 1 + n) % n] * 2 >= sc[k]) a++;
            while (b < gap && sc[(k + b + 1) % n] * 2 >= sc[k]) b++;
            kc = (k + (b - a) / 2 + n) % n;
        }
        out[*found].at = z[kc];
        /* into the piece: the side whose point 2 px off the line is inside
           (an even-odd test: no area sum to overflow Q16.16) */
        out[*found].dir = pc__inside(z, n, pc_point_make(z[kc].x + 2 * nrm[kc].x, z[kc].y + 2 * nrm[kc].y))
                              ? nrm[kc] : pc_point_make(-nrm[kc].x, -nrm[kc].y);
        (*found)++;
    }
    pc__free(m, nrm);
    pc__free(m, sc);
    return PC_OK;
}

/* ---- notches (beyond the paper) ----
   A notch drawn as a ring (or a dot) centred on the outline makes the trace
   go round its outer half. Where the path between two points is more than
   4/3 of their distance and the straight chord between them runs on ink (the
   cutting line continues under the notch), the chord replaces the detour.
   An open dart's mouth is paper, so darts are left alone. On a cut piece
   (fill mode) a notch is a snip, a small V cut into the edge: its mouth is
   cut straight across (pc__snip_at). */
/* The points of z[ia..ib] farther from the chord z[ia] z[ib] than half a
   line width + 1 px are the detour; the cut's ends move to s points before
   and after it (s = line width + 2: clear of the junction), twice, kept only
   when the new chord still runs on ink. ib stays below n (no wrap). */
static void pc__cut_tighten(const pc_point *z, int n, const pc__img *im, pc_real lw, int *ia, int *ib)
{
    int pass, s = pc_r_round(lw) + 2;
    pc_real thr = lw / 2 + PC_RI(1);
    for (pass = 0; pass < 2; pass++) {
        pc_point a = z[*ia], b = z[*ib];
        pc_real ch = pc__hypot(b.x - a.x, b.y - a.y);
        int j, f = -1, l = -1, na, nb;
        if (ch <= 0) return;
        for (j = *ia + 1; j < *ib; j++) {
            pc_real dev = pc__chord_dist(a, b, ch, z[j]);
            if (dev > thr) { if (f < 0) f = j; l = j; }
        }
        if (f < 0) return;
        na = f - s; nb = l + s;
        if (na < *ia) na = *ia;
        if (nb > n - 1) nb = n - 1;
        if (nb - na < 8 || (na == *ia && nb == *ib)) return;
        if (!pc__ink_along(im, z[na], z[nb])) return;
        *ia = na; *ib = nb;
    }
}

/* Does the outline run on along the chord a = z[i] -> b = z[i + L] on both
   sides (its 4 points before a and after b within 32 degrees of it)? Not
   the two sides of an acute corner, whose tip is all ink. */
static int pc__cut_runs_on(const pc_point *z, int n, int i, int L, pc_real chord)
{
    pc_point a = z[i], b = z[i + L], a0 = z[(i - 4 + n) % n], b1 = z[(i + L + 4) % n];
    pc_real ux = PC__DIV(b.x - a.x, chord), uy = PC__DIV(b.y - a.y, chord);
    pc_real la = pc__hypot(a.x - a0.x, a.y - a0.y), lb = pc__hypot(b1.x - b.x, b1.y - b.y);
    if (la <= 0 || lb <= 0) return 0;
    return PC__DIV(PC__MUL(a.x - a0.x, ux) + PC__MUL(a.y - a0.y, uy), la) >= PC_RQ(85, 100) &&
           PC__DIV(PC__MUL(b1.x - b.x, ux) + PC__MUL(b1.y - b.y, uy), lb) >= PC_RQ(85, 100);
}

/* The chord a -> b (a included, b not) written at out[no..], returning the
   new count: points about 1 px apart, but never past out[cap - 2], cap the
   index after the points the chord replaces. So the output never runs
   ahead of the input (a chord longer than its detour's point count, as a
   snip on a sparse outline can be, gets fewer points) and out needs no
   more room than z. */
static int pc__cut_emit(pc_point a, pc_point b, pc_real chord, pc_point *out, int no, int cap)
{
    int k, len = pc_r_round(chord);
    out[no++] = a;
    for (k = 1; k < len && no < cap - 1; k++) {
        pc_real t = PC_RQ(k, 1) / len;
        out[no].x = a.x + PC__MUL(t, b.x - a.x);
        out[no].y = a.y + PC__MUL(t, b.y - a.y);
        no++;
    }
    return no;
}

/* A cut piece's snip (fill mode): a V cut into the edge, where the outline
   dips 2 px and a quarter of the mouth or more; its mouth at most `snip` px
   and not much deeper than wide (a dart is 4x and more: the dart stage's);
   the outline running on along the chord both sides, the chord's middle
   outside the piece (into it only), and the piece's edge along the chord
   but across the mouth. */
static int pc__snip_at(const pc_point *z, int n, const pc__img *im, int i, int L, pc_real chord, pc_real snip)
{
    pc_point a = z[i], b = z[i + L], c = z[i + L / 2];
    pc_real dev;
    if (chord < PC_RI(2) || chord > snip) return 0;
    dev = pc__chord_dist(a, b, chord, c);
    if (dev < PC_RI(2) || dev < chord / 4 || dev > PC__MUL(chord, PC_RQ(3, 2)) + PC_RI(2)) return 0;
    if (!pc__cut_runs_on(z, n, i, L, chord)) return 0;
    if (pc__inside(z, n, pc_point_make((a.x + b.x) / 2, (a.y + b.y) / 2))) return 0;
    return pc__ink_gap(im, a, b, pc_r_round(chord) - 4);
}

/* One pass over z[0..n-1] (no wrap) into out; returns the points written.
   lw: the line width (line mode) or the largest snip's mouth (fill mode).
   *mark: in, an index of z; out, where that point (or the cut that took
   it) landed in out. */
static int pc__cut_pass(const pc_point *z, int n, const pc__img *im, int lmax, pc_real lw,
                        pc_point *out, int *cuts, int *mark)
{
    int i, no = 0, mk = *mark;
    for (i = 0; i < n; ) {
        int L, cut = 0;
        for (L = lmax; L >= 8 && i + L < n; L--) {
            pc_point a = z[i], b = z[i + L];
            pc_real chord = pc__hypot(b.x - a.x, b.y - a.y);
            if (im->kind == PC_EDGE_FILL) {
                if (!pc__snip_at(z, n, im, i, L, chord, lw)) continue;
                if (mk >= i && mk < i + L) *mark = no;
                no = pc__cut_emit(a, b, chord, out, no, i + L);
                i += L; cut = 1; (*cuts)++;
                break;
            }
            /* a half ring is pi/2 times its chord: cut below 3/4; a filled
               dot on the line makes a flatter detour, as far from the chord
               at its middle as a line width + 1 px (a true curve that far
               from its chord leaves the stroke there: the ink test below,
               which looks 1 px either side of the chord, keeps it) */
            if (chord < PC_RI(2)) continue;
            if (PC__MUL(chord, PC_RI(4)) >= PC_RI(3 * L)) {
                pc_point c = z[i + L / 2];
                pc_real dev = pc__chord_dist(a, b, chord, c);
                if (dev < lw + PC_RI(1)) continue;
            }
            if (!pc__cut_runs_on(z, n, i, L, chord)) continue;
            if (!pc__ink_along(im, a, b)) continue;
            {   /* the first fit is as long as lmax allows, so its ends can
                   sit in the blob where the notch meets the line: tighten
                   it to the detour, ends a little beyond it on the line */
                int ia = i, ib = i + L, k;
                pc__cut_tighten(z, n, im, lw, &ia, &ib);
                for (k = i; k < ia; k++) {
                    if (k == mk) *mark = no;
                    out[no++] = z[k];
                }
                i = ia; L = ib - ia;
                a = z[ia]; b = z[ib];
                chord = pc__hypot(b.x - a.x, b.y - a.y);
            }
            if (mk >= i && mk < i + L) *mark = no;
            no = pc__cut_emit(a, b, chord, out, no, i + L); /* z[i+1 .. i+L-1] -> the chord */
            i += L; cut = 1; (*cuts)++;
            break;
        }
        if (!cut) {
            if (i == mk) *mark = no;
            out[no++] = z[i++];
        }
    }
    return no;
}

static pc_status pc__cut_notches(pc__mem *m, const pc__img *im, pc_point **pts, int *np, int lmax, pc_real lw)
{
    pc_point *z = *pts, *out, *rot;
    int n = *np, no, cuts = 0, cuts2 = 0, h, k, mark = 0;
    if (n < 4 * lmax) return PC_OK;
    out = (pc_point *)pc__alloc_n(m, (size_t)n, sizeof *out);
    rot = (pc_point *)pc__alloc_n(m, (size_t)n, sizeof *rot);
    if (!out || !rot) { pc__free(m, out); pc__free(m, rot); return PC_ERR_NOMEM; }
    no = pc__cut_pass(z, n, im, lmax, lw, out, &cuts, &mark);
    /* a pass does not wrap: a notch where z starts is cut by a second pass
       over the points rotated by half, then turned back so that z starts
       where it did (or at the cut that took its first point) */
    h = no / 2;
    for (k = 0; k < no; k++) rot[k] = out[(k + h) % no];
    mark = no - h;
    n = no;
    no = pc__cut_pass(rot, n, im, lmax, lw, z, &cuts2, &mark);
    if (!cuts && !cuts2) { pc__free(m, out); pc__free(m, rot); return PC_OK; }
    if (cuts2) {
        for (k = 0; k < no; k++) out[k] = z[(k + mark) % no];
    } else {
        no = n; /* out holds the first pass */
    }
    pc__free(m, rot);
    pc__free(m, z);
    *pts = out; *np = no;
    return PC_OK;
}

/* ---- closed darts (Sec. 2, dart steps 1-7) ----
   A dart whose mouth the outline closes (a shoulder dart under a straight
   shoulder line) leaves z untouched: its legs are ink inside z. As the paper
   does: Hough lines of the ink inside z (away from z itself), pairs at an
   angle below T1 whose intersection p lies inside z with ink along both legs
   from p to z; b_i, b_j are where the legs cross z. z is cut at b_i, b_j, the
   longer part kept, and b_i -> p -> b_j inserted. The corner stage then
   snaps p, b_i and b_j on the strokes. */

/* Boxes of the contour's sides in chunks of PC__CHUNK (side i: z[i] ->
   z[i+1]), so the ray and inside tests skip the chunks that cannot matter. */
#define PC__CHUNK 32
static void pc__chunk_boxes(const pc_point *z, int n, pc_real *cb)
{
    int c, i;
    for (c = 0; c * PC__CHUNK < n; c++) {
        pc_real *b = cb + 4 * (size_t)c;
        int e = (c + 1) * PC__CHUNK < n ? (c + 1) * PC__CHUNK : n;
        b[0] = b[2] = z[c * PC__CHUNK].x; b[1] = b[3] = z[c * PC__CHUNK].y;
        for (i = c * PC__CHUNK + 1; i <= e; i++) {
            pc_point q = z[i % n];
            if (q.x < b[0]) b[0] = q.x;
            if (q.y < b[1]) b[1] = q.y;
            if (q.x > b[2]) b[2] = q.x;
            if (q.y > b[3]) b[3] = q.y;
        }
    }
}

/* Even-odd test with chunk boxes: a chunk wholly above or below x crosses
   no row through x (the same comparisons as pc__inside). */
static int pc__inside_cb(const pc_point *p, int n, const pc_real *cb, pc_point x)
{
    int c, i, in = 0;
    for (c = 0; c * PC__CHUNK < n; c++) {
        const pc_real *b = cb + 4 * (size_t)c;
        int e = (c + 1) * PC__CHUNK < n ? (c + 1) * PC__CHUNK : n;
        if (b[1] > x.y || b[3] <= x.y) continue;
        for (i = c * PC__CHUNK; i < e; i++) {
            pc_point a = p[i], q = p[(i + 1) % n];
            if ((a.y > x.y) != (q.y > x.y)) {
                pc_real t = PC__DIV(x.y - a.y, q.y - a.y);
                if (x.x < a.x + PC__MUL(t, q.x - a.x)) in = !in;
            }
        }
    }
    return in;
}

/* Nearest crossing of the ray o + t d (t > 0) with the contour's sides. */
static int pc__ray_hit(const pc_point *z, int n, const pc_real *cb, pc_point o, pc_point d,
                       pc_point *hit, int *seg, pc_real *tout)
{
    int c, i, best = -1;
    pc_real bt = PC_REAL_MAX;
    const pc_real eps = PC_RQ(1, 64);
    for (c = 0; c * PC__CHUNK < n; c++) {
        const pc_real *b = cb + 4 * (size_t)c;
        int e = (c + 1) * PC__CHUNK < n ? (c + 1) * PC__CHUNK : n, k, pos = 0, neg = 0;
        pc_real sa, sb;
        /* a chunk whose box lies on one side of the ray's line cannot cross
           it (the sign at the box's corners bounds it; the margin keeps
           rounding out of it) */
        for (k = 0; k < 4; k++) {
            pc_real sx = b[k & 1 ? 2 : 0] - o.x, sy = b[k & 2 ? 3 : 1] - o.y;
            pc_real sd = PC__SUBS(PC__MUL(d.x, sy), PC__MUL(d.y, sx));
            if (sd > eps) pos++;
            else if (sd < -eps) neg++;
        }
        if (pos == 4 || neg == 4) continue;
        sa = PC__SUBS(PC__MUL(d.x, z[c * PC__CHUNK].y - o.y), PC__MUL(d.y, z[c * PC__CHUNK].x - o.x));
        for (i = c * PC__CHUNK; i < e; i++) {
            pc_point a = z[i], q = z[(i + 1) % n];
            pc_real ex = q.x - a.x, ey = q.y - a.y, den, t, u;
            sb = PC__SUBS(PC__MUL(d.x, q.y - o.y), PC__MUL(d.y, q.x - o.x));
            if ((sa > eps && sb > eps) || (sa < -eps && sb < -eps)) { sa = sb; continue; }
            sa = sb;
            den = PC__MUL(d.x, ey) - PC__MUL(d.y, ex);
            if (pc_r_abs(den) < PC_RQ(1, 1000)) continue;
            t = PC__DIV(PC__SUBS(PC__MUL(a.x - o.x, ey), PC__MUL(a.y - o.y, ex)), den);
            u = PC__DIV(PC__SUBS(PC__MUL(a.x - o.x, d.y), PC__MUL(a.y - o.y, d.x)), den);
            if (t <= 0 || u < 0 || u > PC_RI(1)) continue;
            if (t < bt) { bt = t; best = i; }
        }
    }
    if (best < 0) return 0;
    hit->x = o.x + PC__MUL(bt, d.x); hit->y = o.y + PC__MUL(bt, d.y);
    *seg = best; *tout = bt;
    return 1;
}

/* A dart leg from the apex p along d for length len, re-fitted on the ink:
   darkness centroids across the leg where it is well clear of the other
   leg (35 % to 90 % of its length), then a total least-squares line. */
static int pc__refine_leg(const pc__img *im, pc_point p, pc_point d, pc_real len, int w,
                          pc_point *c, pc_point *dir)
{
    pc_point pts[256], nrm;
    int cnt = 0, k, steps = 60;
    nrm.x = -d.y; nrm.y = d.x;
    for (k = 0; k <= steps && cnt < 256; k++) {
        pc_real t = PC__MUL(len, PC_RQ(35, 100) + PC_RQ(55 * k, 100 * steps)), o, sw = 0, so = 0, peak = 0;
        pc_point q;
        q.x = p.x + PC__MUL(t, d.x); q.y = p.y + PC__MUL(t, d.y);
        for (o = -PC_RI(w + 1); o <= PC_RI(w + 1); o += PC_RQ(1, 4)) {
            pc_real v = pc__profile(im, q, nrm, o);
            if (v > peak) peak = v;
        }
        if (peak < PC_RQ(1, 2)) continue;
        for (o = -PC_RI(w + 1); o <= PC_RI(w + 1); o += PC_RQ(1, 4)) {
            pc_real v = pc__profile(im, q, nrm, o) - PC__MUL(peak, PC_RQ(1, 4));
            if (v <= 0) continue;
            sw += v; so += PC__MUL(v, o);
        }
        if (sw <= 0) continue;
        o = PC__DIV(so, sw);
        pts[cnt].x = q.x + PC__MUL(o, nrm.x); pts[cnt].y = q.y + PC__MUL(o, nrm.y);
        cnt++;
    }
    if (cnt < 8 || !pc__fit_line(pts, cnt, 0, cnt - 1, c, dir)) return 0;
    if (PC__MUL(dir->x, d.x) + PC__MUL(dir->y, d.y) < 0) { dir->x = -dir->x; dir->y = -dir->y; }
    return 1;
}

/* r[x] = r[0] ^ ... ^ r[x] along a row of 0/1 bytes (the even-odd fill),
   8 bytes a step: within a word, XOR-shifting by 1, 2 and 4 bytes towards
   the row's end gives each byte the XOR of those before it (no carries
   cross bytes), and the last byte carries into the next word. */
static void pc__row_parity(unsigned char *r, int n)
{
    const uint64_t ones = UINT64_C(0x0101010101010101);
    const uint16_t probe = 1;
    unsigned char first;
    uint64_t carry = 0;
    int x = 0, j;
    memcpy(&first, &probe, 1);   /* 1: little-endian (byte 0 the low one) */
    for (; x <= n - 8; x += 8) {
        uint64_t wd;
        memcpy(&wd, r + x, 8);
        if (first) { wd ^= wd << 8; wd ^= wd << 16; wd ^= wd << 32; }
        else { wd ^= wd >> 8; wd ^= wd >> 16; wd ^= wd >> 32; }
        wd ^= carry;
        memcpy(r + x, &wd, 8);
        carry = ((first ? wd >> 56 : wd) & 1) * ones;
    }
    for (j = (int)(carry & 1); x < n; x++) { j ^= r[x]; r[x] = (unsigned char)j; }
}

/* m = 255 where m is set (deep enough inside z) and the pixel is ink
   (g < ti), else 0. */
static void pc__deep_ink_row(unsigned char *PC__RESTRICT m, const unsigned char *PC__RESTRICT g, int n, int ti)
{
    int x;
    /* & rather than &&: no branch, so the loop vectorises */
    for (x = 0; x < n; x++) m[x] = (unsigned char)(((m[x] != 0) & (g[x] < ti)) ? 255 : 0);
}

/* bare = 0 where the grey is below ti (ink), else kept (a half-resolution
   row's second full-resolution row adds its ink to the first's). */
static void pc__bare_row(unsigned char *PC__RESTRICT bare, const unsigned char *PC__RESTRICT g, int n, int ti)
{
    int x;
    for (x = 0; x < n; x++) bare[x] = (unsigned char)(bare[x] & (g[x] < ti ? 0 : 255));
}

static pc_status pc__closed_darts(pc__mem *m, const pc__img *im, pc_point **pts, int *np,
                                  pc_real line_w, const pc_extract_params *p, int *found)
{
    pc_point *z = *pts, *out = NULL;
    int n = *np, i, j, y, bx0, by0, bw, bh, nl = 0, w = pc_r_round(line_w);
    size_t nb;
    unsigned char *mask = NULL;
    unsigned cap;
    uint16_t *dist = NULL, *crow = NULL;
    pc_real *cb = NULL;
    pc_line lines[48];
    pc_hough_params hp;
    pc_status st = PC_OK;
    pc_real minx = z[0].x, maxx = z[0].x, miny = z[0].y, maxy = z[0].y;
    pc_real tcos = pc__cos_deg(p->dart_t1_deg);
    int half, mw, mh;   /* half: the votes' mask at half resolution (a wide line, as the GVF) */
    unsigned char *bare = NULL;
    *found = 0;
    if (w < 1) w = 1;
    half = w >= PC__HALF_LW;
    /* ink at least 2w + 3 px inside z (at half resolution, half that) */
    cap = pc__disc_cap(half ? w + 2 : 2 * w + 3);
    if (im->kind != PC_EDGE_LINE) return PC_OK;
    for (i = 1; i < n; i++) {
        if (z[i].x < minx) minx = z[i].x;
        if (z[i].x > maxx) maxx = z[i].x;
        if (z[i].y < miny) miny = z[i].y;
        if (z[i].y > maxy) maxy = z[i].y;
    }
    bx0 = pc_r_floor(minx); by0 = pc_r_floor(miny);
    bw = pc_r_floor(maxx) - bx0 + 2; bh = pc_r_floor(maxy) - by0 + 2;
    if (bw < 8 || bh < 8) return PC_OK;
    /* the mask's pixel (x, y) is the box's (x, y), or at half resolution
       its 2 x 2 block from (2 x, 2 y) */
    mw = half ? (bw + 1) / 2 : bw; mh = half ? (bh + 1) / 2 : bh;
    nb = (size_t)mw * mh;
    mask = (unsigned char *)pc__alloc(m, nb);
    /* the chamfer's 16-bit plane only for caps over 127, w >= 41 (below,
       in place) */
    st = pc__chamfer_work(m, nb, cap, &dist);
    cb = (pc_real *)pc__alloc_n(m, 4 * ((size_t)n / PC__CHUNK + 1), sizeof *cb);
    crow = (uint16_t *)pc__alloc_n(m, (size_t)mw, sizeof *crow);
    bare = half ? (unsigned char *)pc__alloc(m, (size_t)bw) : NULL;
    if (!mask || st != PC_OK || !cb || !crow || (half && !bare)) { st = PC_ERR_NOMEM; goto done; }
    pc__chunk_boxes(z, n, cb);
    /* inside of z, by even-odd crossings of each row (through the pixels'
       centres: at half resolution y = 2 y' + 1/2, x = 2 x' + 1/2) */
    memset(mask, 0, nb);
    for (i = 0; i < n; i++) { /* each side toggles the rows it crosses */
        pc_point a = z[i], b = z[(i + 1) % n];
        pc_real lo = a.y < b.y ? a.y : b.y, hi = a.y < b.y ? b.y : a.y;
        /* a row more each way */
        int y0 = ((pc_r_floor(lo) - by0) >> half) - 1, y1 = ((pc_r_floor(hi) - by0) >> half) + 1;
        if (y0 < 0) y0 = 0;
        if (y1 > mh - 1) y1 = mh - 1;
        for (y = y0; y <= y1; y++) {
            pc_real yy = half ? PC_RI(by0 + 2 * y) + PC_RQ(1, 2) : PC_RI(by0 + y);
            if ((a.y > yy) != (b.y > yy)) {
                pc_real t = PC__DIV(yy - a.y, b.y - a.y), xf = a.x + PC__MUL(t, b.x - a.x) - PC_RI(bx0);
                int xc = half ? pc_r_round((xf - PC_RQ(1, 2)) / 2) : pc_r_round(xf);
                if (xc < 0) xc = 0;
                if (xc >= mw) xc = mw - 1;
                mask[(size_t)y * mw + xc] ^= 1;
            }
        }
    }
    for (y = 0; y < mh; y++) pc__row_parity(mask + (size_t)y * mw, mw);
    /* keep ink at least 2w + 3 px inside z, so z itself casts no votes */
    pc__chamfer_classes(mask, dist, mw, mh, cap, crow, 0, 0, 1);
    {   /* ink: grey below the mid level (an integer, so compared as one);
           at half resolution any ink in the pixel's 2 x 2 block */
        int ti = (im->paper + im->ink) / 2, x;
        int xa = im->x0 - bx0, xb = im->x0 + im->w - bx0; /* columns inside the window */
        if (xa < 0) xa = 0;
        if (xb > bw) xb = bw;
        for (y = 0; y < mh; y++) {
            unsigned char *mr = mask + (size_t)y * mw;
            int gy = by0 + (y << half) - im->y0, gy2 = gy + 1;
            if (gy < 0 || gy >= im->h || xa >= xb) { memset(mr, 0, (size_t)mw); continue; }
            if (!half) {
                memset(mr, 0, (size_t)xa);
                memset(mr + xb, 0, (size_t)(bw - xb));
                pc__deep_ink_row(mr + xa, im->g + (size_t)gy * im->stride + (bx0 + xa - im->x0), xb - xa, ti);
                continue;
            }
            /* bare: 255 where the block has no ink, 0 where it has */
            memset(bare, 255, (size_t)bw);
            pc__bare_row(bare + xa, im->g + (size_t)gy * im->stride + (bx0 + xa - im->x0), xb - xa, ti);
            if (gy2 < im->h && (y << 1) + 1 < bh)
                pc__bare_row(bare + xa, im->g + (size_t)gy2 * im->stride + (bx0 + xa - im->x0), xb - xa, ti);
            for (x = 0; x < bw / 2; x++) bare[x] = (unsigned char)(bare[2 * x] & bare[2 * x + 1]);
            if (bw & 1) bare[x] = bare[2 * x];
            pc__deep_ink_row(mr, bare, mw, 1);   /* set and ink: bare < 1 */
        }
    }
    {   /* a wide line (as the GVF, pc__gvf_half): the votes at half
           resolution; the legs are fitted on the full-resolution ink below */
        int vw = half ? (w + 1) / 2 : w;
        pc_allocator ma = pc__mem_view(m);
        memset(&hp, 0, sizeof hp);
        hp.theta_steps = 360;
        hp.nms_theta = 3; hp.parallel = p->parallel;
        hp.min_votes = 24 * vw > 60 ? 24 * vw : 60;
        hp.nms_rho = vw + 2;
        st = pc_hough_lines(mask, mw, mh, mw, NULL, 0, &hp, lines, 48, &nl, &ma);
        if (st != PC_OK) goto done;
        for (i = 0; half && i < nl; i++) {   /* x = 2 x' + 1/2: rho = 2 rho' + (cos + sin) / 2 */
            pc_real deg = PC__MUL(lines[i].theta, PC_RQ(18000000, 314159));
            lines[i].rho = 2 * lines[i].rho + (pc__cos_deg(deg) + pc__cos_deg(PC_RI(90) - deg)) / 2;
        }
    }
    for (i = 0; i < nl && !*found; i++)
        for (j = i + 1; j < nl && !*found; j++) {
            pc_real ci_ = pc__cos_deg(PC__MUL(lines[i].theta, PC_RQ(18000000, 314159)));
            pc_real si_ = pc__cos_deg(PC_RI(90) - PC__MUL(lines[i].theta, PC_RQ(18000000, 314159)));
            pc_real cj = pc__cos_deg(PC__MUL(lines[j].theta, PC_RQ(18000000, 314159)));
            pc_real sj = pc__cos_deg(PC_RI(90) - PC__MUL(lines[j].theta, PC_RQ(18000000, 314159)));
            pc_real dot = PC__MUL(ci_, cj) + PC__MUL(si_, sj), den, px, py;
            pc_point apex, di, dj, bi, bj;
            int si, sj2, segi, segj, leg;
            pc_real ti, tj;
            if (pc_r_abs(dot) < tcos || pc_r_abs(dot) > PC_RQ(9998, 10000)) continue; /* 0 < angle < T1 */
            den = PC__MUL(ci_, sj) - PC__MUL(si_, cj);
            if (pc_r_abs(den) < PC_RQ(1, 1000)) continue;
            px = PC__DIV(PC__MUL(lines[i].rho, sj) - PC__MUL(lines[j].rho, si_), den);
            py = PC__DIV(PC__MUL(lines[j].rho, ci_) - PC__MUL(lines[i].rho, cj), den);
            /* the apex must lie inside z, so inside its box (also keeps Q16.16 in range) */
            if (px < 0 || py < 0 || px > PC_RI(bw) || py > PC_RI(bh)) continue;
            apex.x = px + PC_RI(bx0); apex.y = py + PC_RI(by0);
            if (!pc__inside_cb(z, n, cb, apex)) continue;
            di.x = -si_; di.y = ci_; dj.x = -sj; dj.y = cj;
            /* each leg runs from the apex to z with ink all the way */
            for (leg = 0; leg < 2; leg++) {
                pc_point *d = leg ? &dj : &di, probe;
                int sgn, ok_sign = 0;
                for (sgn = -1; sgn <= 1; sgn += 2) {
                    pc_point dd, h; int sg; pc_real tt;
                    dd.x = sgn * d->x; dd.y = sgn * d->y;
                    if (!pc__ray_hit(z, n, cb, apex, dd, &h, &sg, &tt)) continue;
                    if (tt < PC_RI(10 * w)) continue;
                    probe.x = apex.x + PC__MUL(PC_RI(2 * w), dd.x);
                    probe.y = apex.y + PC__MUL(PC_RI(2 * w), dd.y);
                    if (!pc__ink_along(im, probe, h)) continue;
                    ok_sign = sgn;
                }
                if (!ok_sign) break;
                d->x = ok_sign * d->x; d->y = ok_sign * d->y;
            }
            if (leg < 2) continue;
            if (!pc__ray_hit(z, n, cb, apex, di, &bi, &segi, &ti) || !pc__ray_hit(z, n, cb, apex, dj, &bj, &segj, &tj)) continue;
            {   /* Hough lines are coarse: re-fit both legs on the ink and meet them */
                pc_point c1, d1, c2, d2, x2;
                if (pc__refine_leg(im, apex, di, ti, w, &c1, &d1) && pc__refine_leg(im, apex, dj, tj, w, &c2, &d2) &&
                    pc__intersect(c1, d1, c2, d2, &x2) && pc__hypot(x2.x - apex.x, x2.y - apex.y) < PC_RI(4 * w + 4) &&
                    pc__inside_cb(z, n, cb, x2)) {
                    apex = x2; di = d1; dj = d2;
                    if (!pc__ray_hit(z, n, cb, apex, di, &bi, &segi, &ti) || !pc__ray_hit(z, n, cb, apex, dj, &bj, &segj, &tj)) continue;
                }
            }
            {   /* along the bisector the legs' ink ends past the apex: its
                   end places it there (see pc__corners_and_darts) */
                pc_point u, x3;
                pc_real lu;
                u.x = -(di.x + dj.x); u.y = -(di.y + dj.y);
                u = pc__unit(pc_point_make(0, 0), u, &lu);
                if (lu > 0 && pc__dart_apex_along(im, apex, u, line_w, w, &x3) && pc__inside_cb(z, n, cb, x3)) {
                    apex = x3;
                    if (!pc__ray_hit(z, n, cb, apex, di, &bi, &segi, &ti) || !pc__ray_hit(z, n, cb, apex, dj, &bj, &segj, &tj)) continue;
                }
            }
            si = segi; sj2 = segj;
            if (si == sj2) continue;
            {   /* splice. The ground truth of such sheets (and a cutter) keeps
                   the mouth: the path runs F -> mouth -> S -> apex -> F ->
                   mouth -> S, F and S the legs' crossings in path order. */
                int fs, ss, k, s, len, no = 0, cnt, mouth;
                pc_point F, S, from[3];
                if ((sj2 - si + n) % n <= (si - sj2 + n) % n) { fs = si; ss = sj2; F = bi; S = bj; }
                else { fs = sj2; ss = si; F = bj; S = bi; }
                mouth = (ss - fs + n) % n;
                cnt = n + mouth + 16 + 2 * (pc_r_round(ti) + pc_r_round(tj) + 4);
                out = (pc_point *)pc__alloc_n(m, (size_t)cnt, sizeof *out);
                if (!out) { st = PC_ERR_NOMEM; goto done; }
                for (k = (ss + 1) % n; k != (fs + 1) % n; k = (k + 1) % n) out[no++] = z[k];
                out[no++] = F;
                for (k = (fs + 1) % n; k != (ss + 1) % n; k = (k + 1) % n) out[no++] = z[k];
                from[0] = S; from[1] = apex; from[2] = F;
                for (s = 0; s < 2; s++) {
                    pc_point pa = from[s], pb = from[s + 1];
                    len = pc_r_round(pc__hypot(pb.x - pa.x, pb.y - pa.y));
                    if (len < 1) len = 1;
                    for (k = 0; k < len && no < cnt; k++) {
                        pc_real t = PC_RQ(k, 1) / len;
                        out[no].x = pa.x + PC__MUL(t, pb.x - pa.x);
                        out[no].y = pa.y + PC__MUL(t, pb.y - pa.y);
                        no++;
                    }
                }
                if (no < cnt) out[no++] = F;
                for (k = (fs + 1) % n; k != (ss + 1) % n && no < cnt; k = (k + 1) % n) out[no++] = z[k];
                pc__free(m, z);
                z = out; n = no; out = NULL;
                *found = 1;
            }
        }
    *pts = z; *np = n;
done:
    pc__free(m, out);
    pc__free(m, bare);
    pc__free(m, crow);
    pc__free(m, cb);
    pc__free(m, dist);
    pc__free(m, mask);
    return st;
}

/* ---- fill mode: print at a cut edge (beyond the paper) ----
   Print reaching a cut piece's edge from inside (a title the piece's
   outline clips) darkens the piece's last pixels between the letters, so
   the step's centroid lies up to 1.5 px inside along the print, never
   outside: print only darkens a bright piece. Points with print just
   inside them are moved out onto the line (or quadratic) fitted to the
   clean points either side of their run, when that fit holds the clean
   points within PC__UNPRINT_RMS px; corners, darts and notches bound the
   runs and are never moved. The px figures are for 50 dpi (where they
   were measured) and scale with a finer scan's px/mm when it is known. */
#define PC__UNPRINT_DEPTH 8      /* px inside the edge searched for print */
#define PC__UNPRINT_GROW 8       /* px of arc a run is widened by, each end */
#define PC__UNPRINT_CONTEXT 40   /* px of arc of clean points taken each side */
#define PC__UNPRINT_KEEP 8       /* px from a corner or notch: not moved */
#define PC__UNPRINT_RMS PC_RQ(15, 100)
#define PC__UNPRINT_CTX 640      /* context points kept (every sc-th point) */

/* Arc length at index j of a closed polyline, j taken round the loop
   (s: n + 1 prefix sums, s[n] the perimeter). */
static pc__len pc__arc_at(const pc__len *s, int n, int j)
{
    int q = j >= 0 ? j / n : -((n - 1 - j) / n);
    return s[j - q * n] + (pc__len)q * s[n];
}

/* The clean points either side of run [a, b] (indices round the loop, at
   most sc PC__UNPRINT_CONTEXT px of arc each side, stopping at a flagged
   point, a notch's or a corner; a corner's neighbours count; every
   stride-th point) into ctx; 0 when a side has fewer than 5 points or
   under 6 sc px. */
static int pc__unprint_context(const pc_point *p, int n, const pc__len *s, const unsigned char *fl,
                               int a, int b, pc_real sc, int stride, pc_point *ctx, int cap, int *cnt,
                               pc__len *side)
{
    int j, k = 0, e;
    pc__len lim = (pc__len)PC__MUL(sc, PC_RI(PC__UNPRINT_CONTEXT));
    for (e = 0; e < 2; e++) {
        int c0 = k, step = e ? 1 : -1, from = e ? b : a;
        for (j = from + step; k < cap && (e ? j - b : a - j) < n / 4; j += step) {
            int q = ((j % n) + n) % n;
            pc__len d = e ? pc__arc_at(s, n, j) - pc__arc_at(s, n, b) : pc__arc_at(s, n, a) - pc__arc_at(s, n, j);
            if ((fl[q] && fl[q] != 5) || d > lim) break;
            if ((e ? j - b : a - j) % stride == 0) ctx[k++] = p[q];
            side[e] = d;
        }
        if (k - c0 < 5 || side[e] < (pc__len)PC__MUL(sc, PC_RI(6))) return 0;
    }
    *cnt = k;
    return 1;
}

/* How far the fit q lies outside point j (along the point's normal; flip:
   the inside's side of pc__normal_at), and in *f the fit's point there. */
static pc_real pc__unprint_gap(const pc_point *p, int n, int j, const pc__quad *q, pc_real flip, pc_point *f)
{
    pc_point pt = p[j], nr = pc__normal_at(p, n, j, 4);
    *f = pc__quad_at(q, PC__MUL(pt.x - q->o.x, q->d.x) + PC__MUL(pt.y - q->o.y, q->d.y));
    return -PC__MUL(flip, PC__MUL(f->x - pt.x, nr.x) + PC__MUL(f->y - pt.y, nr.y));
}

static pc_status pc__fill_unprint(pc__mem *m, const pc__img *im, pc_point *p, int n,
                                  const pc__cornerset *cs, const pc_notch *notch, int n_notch, pc_real px_per_mm)
{
    pc_point ctx[PC__UNPRINT_CTX];
    pc__len *s;
    pc_real flip, ink_lim = PC_RI(im->paper) - PC__MUL(PC_RI(im->paper - im->ink), PC_RQ(35, 100));
    /* the scan's scale against 50 dpi (1.97 px/mm), when known and finer */
    pc_real sc = px_per_mm > PC_RQ(197, 100) ? PC__DIV(px_per_mm, PC_RQ(197, 100)) : PC_RI(1);
    pc_real grow, rms;
    unsigned char *fl;
    int i, k, bright = 0, probes = 0, start, stride, inner = 0;
    if (sc > PC_RI(16)) sc = PC_RI(16);
    stride = pc_r_round(sc);
    grow = PC__MUL(sc, PC_RI(PC__UNPRINT_GROW));
    rms = PC__MUL(sc, PC__UNPRINT_RMS);
    if (n < 32) return PC_OK;
    s = (pc__len *)pc__alloc_n(m, (size_t)n + 1, sizeof *s);
    fl = (unsigned char *)pc__alloc(m, (size_t)n);
    if (!s || !fl) { pc__free(m, fl); pc__free(m, s); return PC_ERR_NOMEM; }
    s[0] = 0;
    for (i = 0; i < n; i++) {
        pc_point a = p[i], b = p[(i + 1) % n];
        s[i + 1] = s[i] + pc__hypot(b.x - a.x, b.y - a.y);
    }
    for (k = 0; k < 8; k++) {   /* the inside: flip times pc__normal_at (2 px off z, as for notches) */
        pc_point nr = pc__normal_at(p, n, k * (n / 8), 4);
        inner += pc__inside(p, n, pc_point_make(p[k * (n / 8)].x + 2 * nr.x, p[k * (n / 8)].y + 2 * nr.y));
    }
    flip = inner >= 4 ? PC_RI(1) : -PC_RI(1);
    /* flags: 1 = print inside the point, 2 = near one, 3 = by a notch,
       4 = a corner, 5 = by a corner (3-5 are never moved) */
    memset(fl, 0, (size_t)n);
    for (i = 0; i < n; i++) {
        pc_point nr = pc__normal_at(p, n, i, 4);
        pc_real x = p[i].x - PC_RI(im->x0), y = p[i].y - PC_RI(im->y0), d;
        nr.x = PC__MUL(flip, nr.x); nr.y = PC__MUL(flip, nr.y);
        if ((i & 7) == 0) {   /* print darkens only a bright piece: is the inside the bright side? */
            pc_real gin = pc__sample_u8(im->g, im->w, im->h, im->stride, x + 4 * nr.x, y + 4 * nr.y);
            pc_real gout = pc__sample_u8(im->g, im->w, im->h, im->stride, x - 4 * nr.x, y - 4 * nr.y);
            probes++;
            bright += gin > gout;
        }
        for (d = PC__MUL(sc, PC_RI(3)); d <= PC__MUL(sc, PC_RI(PC__UNPRINT_DEPTH)) && !fl[i]; d += sc)
            if (pc__sample_u8(im->g, im->w, im->h, im->stride, x + PC__MUL(d, nr.x), y + PC__MUL(d, nr.y)) < ink_lim)
                fl[i] = 1;
    }
    if (2 * bright <= probes || s[n] < (pc__len)PC__MUL(sc, PC_RI(4 * PC__UNPRINT_CONTEXT))) goto done;
    for (i = 0; i < n; i++) {   /* widen the runs */
        pc__len s0 = s[i];
        if (fl[i] != 1) continue;
        for (k = 1; k < n / 4 && s0 - pc__arc_at(s, n, i - k) <= (pc__len)grow; k++)
            if (!fl[(i - k + n) % n]) fl[(i - k + n) % n] = 2;
        for (k = 1; k < n / 4 && pc__arc_at(s, n, i + k) - s0 <= (pc__len)grow; k++)
            if (!fl[(i + k) % n]) fl[(i + k) % n] = 2;
    }
    for (start = 0; start < n && fl[start]; start++) {}
    for (k = 0; k < n && start < n;) {   /* and join runs a few px apart */
        int a = start + k, b;
        if (fl[a % n]) { k++; continue; }
        for (b = a; b + 1 < start + n && !fl[(b + 1) % n]; b++) {}
        k = b - start + 1;
        if (fl[(a - 1 + n) % n] && fl[(b + 1) % n] &&
            pc__arc_at(s, n, b + 1) - pc__arc_at(s, n, a - 1) <= 2 * (pc__len)grow)
            for (; a <= b; a++) fl[a % n] = 2;
    }
    for (i = 0; i < n; i++) {
        pc_real keep = PC__MUL(sc, PC_RI(PC__UNPRINT_KEEP));
        for (k = 0; k < cs->n; k++)
            if (pc__hypot(cs->c[k].at.x - p[i].x, cs->c[k].at.y - p[i].y) < keep) fl[i] = 5;
        for (k = 0; k < n_notch; k++)
            if (pc__hypot(notch[k].at.x - p[i].x, notch[k].at.y - p[i].y) < keep) fl[i] = 3;
    }
    for (k = 0; k < cs->n; k++) if (cs->c[k].i >= 0 && cs->c[k].i < n) fl[cs->c[k].i] = 4;
    /* runs of flagged points (1 or 2), from a clean point so none wraps */
    for (start = 0; start < n && fl[start]; start++) {}
    if (start == n) goto done;
    for (k = 0; k < n;) {
        int a = start + k, b, cnt = 0, j, ok = 1;
        pc__len side[2] = {0, 0}, run;
        pc_point o, dir;
        pc__quad q;
        if (fl[a % n] != 1 && fl[a % n] != 2) { k++; continue; }
        for (b = a; b + 1 < start + n && (fl[(b + 1) % n] == 1 || fl[(b + 1) % n] == 2); b++) {}
        k = b - start + 1;
        run = pc__arc_at(s, n, b) - pc__arc_at(s, n, a);
        if (!pc__unprint_context(p, n, s, fl, a, b, sc, stride, ctx, PC__UNPRINT_CTX, &cnt, side)) continue;
        if (!pc__fit_line(ctx, cnt, 0, cnt - 1, &o, &dir)) continue;
        {   /* once more without the clean points well inside the line (print
               the flags missed) */
            int kept = 0, mid = ((a + b) / 2) % n;
            pc_point nr = pc__normal_at(p, n, mid, 4);
            pc_real in = PC__MUL(flip, PC__MUL(nr.x, -dir.y) + PC__MUL(nr.y, dir.x)) > 0 ? PC_RI(1) : -PC_RI(1);
            for (j = 0; j < cnt; j++) {
                pc_real e = PC__MUL(in, PC__MUL(ctx[j].x - o.x, -dir.y) + PC__MUL(ctx[j].y - o.y, dir.x));
                if (e < PC__MUL(sc, PC_RQ(3, 10))) ctx[kept++] = ctx[j];
            }
            if (kept >= 10 && kept < cnt) { cnt = kept; if (!pc__fit_line(ctx, cnt, 0, cnt - 1, &o, &dir)) continue; }
        }
        q.o = o; q.d = dir; q.a = q.b = q.c = 0;
        {   /* a quadratic when both sides are long enough to bend it (a
               line's sagitta on a gentle curve is as large as the print's
               pull), else the line; either must hold the clean points */
            pc__len e2 = 0;
            if (4 * side[0] >= run && 4 * side[1] >= run && !pc__fit_quad(ctx, cnt, 0, cnt - 1, o, dir, &q))
                continue;
            for (j = 0; j < cnt; j++) {
                pc_real t = PC__MUL(ctx[j].x - o.x, dir.x) + PC__MUL(ctx[j].y - o.y, dir.y);
                pc_point f = pc__quad_at(&q, t);
                pc_real e = pc__hypot(ctx[j].x - f.x, ctx[j].y - f.y);
                e2 += (pc__len)PC__MUL(e, e);
            }
            if ((pc_real)(e2 / cnt) > PC__MUL(rms, rms)) continue;
        }
        /* each run point out onto the fit along the fit's normal (which way
           is out: the inside normal's side); a fit 3+ px out of any point
           does not describe the run */
        for (j = a; j <= b && ok; j++) {
            pc_point f;
            if (pc__unprint_gap(p, n, j % n, &q, flip, &f) > PC__MUL(sc, PC_RI(3))) ok = 0;
        }
        if (!ok) continue;
        for (j = a; j <= b; j++) {
            pc_point *pt = &p[j % n], f;
            pc_real out = pc__unprint_gap(p, n, j % n, &q, flip, &f), w;
            if (out <= 0) continue;                       /* outward points stay */
            w = out <= PC__MUL(sc, PC_RQ(3, 2)) ? PC_RI(1) : out >= PC__MUL(sc, PC_RQ(5, 2)) ? 0
              : PC__DIV(PC__MUL(sc, PC_RQ(5, 2)) - out, sc);
            pt->x += PC__MUL(w, f.x - pt->x);
            pt->y += PC__MUL(w, f.y - pt->y);
        }
    }
done:
    pc__free(m, fl);
    pc__free(m, s);
    return PC_OK;
}

/* ==== EXTRACTION-END */

/* ==== BEZIER-BEGIN */
/* ==== bezier ============================================================= */
/* Cubic Bezier fit (eqs. 10-15, steps a-h) with chord-length parameters,
   Newton re-parameterisation, tangent-continuous joins at breakpoints that
   are not corners, and a merge pass that drops breakpoints not needed.

   Numbers: the fit works in "wide" reals, pc__w: float in the float build,
   Q32.32 in an int64_t in the fixed build (no floating point there). Each
   segment is fitted in local coordinates: relative to its first point and
   scaled by 2^-k so that its points lie within PC__BZ_LOCAL units, which
   bounds every sum and product below well inside the Q32.32 range. */

#define PC__BZ_MAX_POINTS (1 << 20) /* input points accepted */
#define PC__BZ_MAX_SEGS (1 << 16)   /* segments produced at most */
#define PC__BZ_ROUNDS 32            /* least squares + Newton rounds per fit, at most */
#define PC__BZ_LOCAL 512            /* local extent of a segment, units */
#define PC__BZ_TAN_WIN 5            /* px each side for tangent estimates */

#ifdef PANELCUT_FIXED
typedef int64_t pc__w; /* Q32.32 */
#define PC__W_ONE ((pc__w)1 << 32)
#define PC__W_MAX ((pc__w)INT64_MAX)
static pc__w pc__w_r(pc_real r) { return (pc__w)r * 65536; }
static pc_real pc__w_to_r(pc__w w)
{
    if (w >= (pc__w)INT32_MAX * 65536) return PC_REAL_MAX;
    if (w <= (pc__w)INT32_MIN * 65536) return PC_REAL_MIN;
    return (pc_real)(w >= 0 ? (w + 32768) / 65536 : -((-w + 32768) / 65536));
}
static pc__w pc__w_q(int32_t num, int32_t den) { return (pc__w)num * PC__W_ONE / den; }
static pc__w pc__w_sat(uint64_t mag, int neg)
{
    if (mag > (uint64_t)INT64_MAX) mag = (uint64_t)INT64_MAX;
    return neg ? -(pc__w)mag : (pc__w)mag;
}
static uint64_t pc__w_mag(pc__w a) { return a < 0 ? (uint64_t)0 - (uint64_t)a : (uint64_t)a; }
/* a * b, saturating */
static pc__w pc__w_mul(pc__w a, pc__w b)
{
    int neg = (a < 0) != (b < 0);
    uint64_t ua = pc__w_mag(a), ub = pc__w_mag(b);
    uint64_t ah = ua >> 32, al = ua & 0xffffffffu, bh = ub >> 32, bl = ub & 0xffffffffu;
    uint64_t hh = ah * bh, m1 = ah * bl, m2 = al * bh, ll = al * bl, r;
    if (hh >= ((uint64_t)1 << 31)) return pc__w_sat(UINT64_MAX, neg);
    r = hh << 32;
    r += m1; if (r < m1) return pc__w_sat(UINT64_MAX, neg);
    r += m2; if (r < m2) return pc__w_sat(UINT64_MAX, neg);
    r += (ll >> 32) + ((ll >> 31) & 1u); if (r < (ll >> 32)) return pc__w_sat(UINT64_MAX, neg);
    return pc__w_sat(r, neg);
}
/* a / b, saturating; by zero gives the numerator's sign at full scale */
static pc__w pc__w_div(pc__w a, pc__w b)
{
    int neg = (a < 0) != (b < 0), i;
    uint64_t ua = pc__w_mag(a), ub = pc__w_mag(b), q, r, f = 0;
    if (b == 0) return a > 0 ? PC__W_MAX : a < 0 ? -PC__W_MAX : 0;
    q = ua / ub;
    r = ua % ub;
    if (q >= ((uint64_t)1 << 31)) return pc__w_sat(UINT64_MAX, neg);
    for (i = 0; i < 32; i++) {
        f <<= 1;
        if (r >= ub - r) { r = r - (ub - r); f |= 1u; } /* r*2 >= ub without overflow */
        else r <<= 1;
    }
    return pc__w_sat((q << 32) | f, neg);
}
/* a / b where the caller drops the result when b is 0 */
static pc__w pc__w_quot(pc__w a, pc__w b) { return pc__w_div(a, b); }
/* a * 2^k (k may be negative) */
static pc__w pc__w_ldexp(pc__w a, int k)
{
    if (k >= 0) return pc__w_mul(a, (pc__w)1 << (32 + k < 62 ? 32 + k : 62));
    return a / ((pc__w)1 << (-k < 62 ? -k : 62));
}
/* sqrt(a^2 + b^2), about 31 significant bits */
static pc__w pc__w_hypot(pc__w a, pc__w b)
{
    uint64_t ua = pc__w_mag(a), ub = pc__w_mag(b), mx = ua > ub ? ua : ub;
    int s = 0;
    while ((mx >> s) >= ((uint64_t)1 << 31)) s++;
    ua >>= s; ub >>= s;
    return pc__w_sat((uint64_t)pc__isqrt64(ua * ua + ub * ub) << s, 0);
}
#else
typedef float pc__w;
#define PC__W_ONE 1.0f
#define PC__W_MAX 3.402823466e+38f
static pc__w pc__w_r(pc_real r) { return r; }
static pc_real pc__w_to_r(pc__w w) { return w; }
static pc__w pc__w_q(int32_t num, int32_t den) { return (pc__w)num / (pc__w)den; }
static pc__w pc__w_mul(pc__w a, pc__w b) { return a * b; }
static pc__w pc__w_div(pc__w a, pc__w b)
{ return b != 0.0f ? a / b : (a > 0 ? PC__W_MAX : a < 0 ? -PC__W_MAX : 0.0f); }
/* a / b where the caller drops the result when b is 0: no branch, so that
   loops calling it vectorise */
static pc__w pc__w_quot(pc__w a, pc__w b) { return a / b; }
static pc__w pc__w_ldexp(pc__w a, int k) { return ldexpf(a, k); }
static pc__w pc__w_hypot(pc__w a, pc__w b) { return sqrtf(a * a + b * b); }
#endif

static pc__w pc__w_abs(pc__w a) { return a < 0 ? -a : a; }

typedef struct pc__wp { pc__w x, y; } pc__wp;

static pc__wp pc__wp_make(pc__w x, pc__w y) { pc__wp p; p.x = x; p.y = y; return p; }
static pc__wp pc__wp_of(pc_point p) { return pc__wp_make(pc__w_r(p.x), pc__w_r(p.y)); }
static pc__wp pc__wp_sub(pc__wp a, pc__wp b) { return pc__wp_make(a.x - b.x, a.y - b.y); }
static pc__wp pc__wp_scale(pc__wp a, pc__w s) { return pc__wp_make(pc__w_mul(a.x, s), pc__w_mul(a.y, s)); }
static pc__w pc__wp_dot(pc__wp a, pc__wp b) { return pc__w_mul(a.x, b.x) + pc__w_mul(a.y, b.y); }
static pc__w pc__wp_len(pc__wp a) { return pc__w_hypot(a.x, a.y); }

/* Point, first and second derivative of the cubic c at t. */
static inline void pc__bz_eval(const pc__wp *c, pc__w t, pc__wp *p, pc__wp *d1, pc__wp *d2)
{
    pc__w u = PC__W_ONE - t, uu = pc__w_mul(u, u), tt = pc__w_mul(t, t), tu = pc__w_mul(t, u);
    pc__w b0 = pc__w_mul(uu, u), b1 = 3 * pc__w_mul(uu, t), b2 = 3 * pc__w_mul(tu, t);
    pc__w b3 = pc__w_mul(tt, t);
    p->x = pc__w_mul(b0, c[0].x) + pc__w_mul(b1, c[1].x) + pc__w_mul(b2, c[2].x) + pc__w_mul(b3, c[3].x);
    p->y = pc__w_mul(b0, c[0].y) + pc__w_mul(b1, c[1].y) + pc__w_mul(b2, c[2].y) + pc__w_mul(b3, c[3].y);
    if (d1) {
        d1->x = 3 * (pc__w_mul(uu, c[1].x - c[0].x) + 2 * pc__w_mul(tu, c[2].x - c[1].x) +
                     pc__w_mul(tt, c[3].x - c[2].x));
        d1->y = 3 * (pc__w_mul(uu, c[1].y - c[0].y) + 2 * pc__w_mul(tu, c[2].y - c[1].y) +
                     pc__w_mul(tt, c[3].y - c[2].y));
    }
    if (d2) {
        d2->x = 6 * (pc__w_mul(u, c[2].x - 2 * c[1].x + c[0].x) + pc__w_mul(t, c[3].x - 2 * c[2].x + c[1].x));
        d2->y = 6 * (pc__w_mul(u, c[2].y - 2 * c[1].y + c[0].y) + pc__w_mul(t, c[3].y - 2 * c[2].y + c[1].y));
    }
}

/* Refinement rounds: the inner control points minimising the distance
   along the normals of the previous curve prev at each point's foot
   parameter (tangent-distance minimisation, a Gauss-Newton step for the
   orthogonal distance), plus 1/PC__BZ_TDM_LAMBDA of the tangential part for
   stability. Converges far faster than re-solving eq. (15) with the new
   parameters. Unknowns: d1 = c[1] (x, y, or alpha1 along tan0), d2 = c[2] -
   c[3] (x, y, or alpha2 against tan3); k <= 4 normal equations solved by
   Gaussian elimination with partial pivoting. 0 when singular. dprev[i]:
   prev's derivative at t[i] (the last Newton pass evaluated it there). */
#define PC__BZ_TDM_LAMBDA 256
static int pc__bz_tdm(const pc__wp *z, const pc__w *t, int m, const pc__wp *tan0,
                      const pc__wp *tan3, const pc__wp *prev, const pc__wp *dprev, pc__wp *d1,
                      pc__wp *d2)
{
    pc__w A[4][5], x[4], big = 0;
    pc__wp p3 = prev[3], t1 = tan0 ? *tan0 : pc__wp_make(0, 0);
    pc__wp t2 = tan3 ? pc__wp_make(-tan3->x, -tan3->y) : pc__wp_make(0, 0);
    int i, j, l, r, k = (tan0 ? 1 : 2) + (tan3 ? 1 : 2), mi = m - 2, k1 = tan0 ? 1 : 2;
    pc__w keep = PC__W_ONE - pc__w_q(1, PC__BZ_TDM_LAMBDA);
    if (mi < 1) return 0;
    for (j = 0; j < 4; j++) for (l = 0; l < 5; l++) A[j][l] = 0;
    for (i = 1; i <= mi; i++) {
        pc__w ti = t[i], u = PC__W_ONE - ti, tu = pc__w_mul(ti, u), tl, mxx, mxy, myy;
        pc__w b1 = 3 * pc__w_mul(tu, u), b2 = 3 * pc__w_mul(tu, ti), b3 = pc__w_mul(pc__w_mul(ti, ti), ti);
        pc__wp w = pc__wp_make(z[i].x - pc__w_mul(b2 + b3, p3.x), z[i].y - pc__w_mul(b2 + b3, p3.y));
        pc__wp d = dprev[i], col[4], mc;
        tl = pc__wp_len(d);
        /* M = I - (1 - lambda) tau tau^T */
        mxx = myy = PC__W_ONE;
        mxy = 0;
        if (tl > 0) {
            pc__wp tau = pc__wp_make(pc__w_div(d.x, tl), pc__w_div(d.y, tl));
            mxx -= pc__w_mul(keep, pc__w_mul(tau.x, tau.x));
            myy -= pc__w_mul(keep, pc__w_mul(tau.y, tau.y));
            mxy = -pc__w_mul(keep, pc__w_mul(tau.x, tau.y));
        }
        if (tan0) col[0] = pc__wp_scale(t1, b1);
        else { col[0] = pc__wp_make(b1, 0); col[1] = pc__wp_make(0, b1); }
        if (tan3) col[k1] = pc__wp_scale(t2, b2);
        else { col[k1] = pc__wp_make(b2, 0); col[k1 + 1] = pc__wp_make(0, b2); }
        for (j = 0; j < k; j++) {
            mc = pc__wp_make(pc__w_mul(mxx, col[j].x) + pc__w_mul(mxy, col[j].y),
                             pc__w_mul(mxy, col[j].x) + pc__w_mul(myy, col[j].y));
            for (l = j; l < k; l++) A[j][l] += pc__wp_dot(mc, col[l]);
            A[j][k] += pc__wp_dot(mc, w);
        }
    }
    for (j = 0; j < k; j++) {
        for (l = j; l <= k; l++) A[j][l] /= mi;
        for (l = 0; l < j; l++) A[j][l] = A[l][j];
        if (A[j][j] > big) big = A[j][j];
    }
    if (big <= 0) return 0;
    for (j = 0; j < k; j++) {
        int piv = j;
        for (r = j + 1; r < k; r++) if (pc__w_abs(A[r][j]) > pc__w_abs(A[piv][j])) piv = r;
        if (pc__w_abs(A[piv][j]) <= pc__w_mul(big, pc__w_q(1, 100000))) return 0;
        if (piv != j) for (l = 0; l <= k; l++) { pc__w s = A[j][l]; A[j][l] = A[piv][l]; A[piv][l] = s; }
        for (r = j + 1; r < k; r++) {
            pc__w fct = pc__w_div(A[r][j], A[j][j]);
            for (l = j; l <= k; l++) A[r][l] -= pc__w_mul(fct, A[j][l]);
        }
    }
    for (j = k - 1; j >= 0; j--) {
        pc__w s = A[j][k];
        for (l = j + 1; l < k; l++) s -= pc__w_mul(A[j][l], x[l]);
        x[j] = pc__w_div(s, A[j][j]);
    }
    *d1 = tan0 ? pc__wp_scale(t1, x[0]) : pc__wp_make(x[0], x[1]);
    *d2 = tan3 ? pc__wp_scale(t2, x[k1]) : pc__wp_make(x[k1], x[k1 + 1]);
    if (tan0 && x[0] <= 0) return 0;
    if (tan3 && x[k1] <= 0) return 0;
    return 1;
}

/* Inner control points c[1], c[2] by least squares with c[0] = 0 and c[3]
   fixed (eq. 15 with the corrected P2), over the interior points z[1..m-2]
   at parameters t. An end with a tangent (tan0: direction of travel at the
   start, tan3: at the end) has its control point constrained along it
   (Schneider's alpha), otherwise it is free. A (near) singular system, a
   non-positive alpha or a runaway control point falls back to thirds of the
   chord. ext: the local extent of the points. refine: c holds the previous
   curve (its derivative at t[i] in dprev[i]), refine it by pc__bz_tdm
   (falling back to eq. 15). */
static void pc__bz_solve(const pc__wp *z, const pc__w *t, int m, const pc__wp *tan0,
                         const pc__wp *tan3, pc__w ext, int refine, const pc__wp *dprev, pc__wp *c)
{
    pc__w a1 = 0, a2 = 0, a3 = 0, det, lim, chord = pc__wp_len(c[3]), al1, al2;
    pc__wp c1 = pc__wp_make(0, 0), c2 = pc__wp_make(0, 0), p3 = c[3], d1, d2, t1, t2;
    int i, mi = m - 2, ok = 0;
    t1 = tan0 ? *tan0 : pc__wp_make(0, 0);
    t2 = tan3 ? pc__wp_make(-tan3->x, -tan3->y) : pc__wp_make(0, 0);
    d1 = d2 = pc__wp_make(0, 0);
    if (refine && pc__bz_tdm(z, t, m, tan0, tan3, c, dprev, &d1, &d2)) {
        ok = 1;
    } else if (mi > 0) {
        for (i = 1; i <= mi; i++) {   /* eq. (15)'s sums */
            pc__w ti = t[i], u = PC__W_ONE - ti, tu = pc__w_mul(ti, u);
            pc__w b1 = 3 * pc__w_mul(tu, u), b2 = 3 * pc__w_mul(tu, ti), b3 = pc__w_mul(pc__w_mul(ti, ti), ti);
            pc__w wx = z[i].x - pc__w_mul(b2 + b3, p3.x), wy = z[i].y - pc__w_mul(b2 + b3, p3.y);
            a1 += pc__w_mul(b1, b1);
            a2 += pc__w_mul(b1, b2);
            a3 += pc__w_mul(b2, b2);
            c1.x += pc__w_mul(b1, wx); c1.y += pc__w_mul(b1, wy);
            c2.x += pc__w_mul(b2, wx); c2.y += pc__w_mul(b2, wy);
        }
        a1 /= mi; a2 /= mi; a3 /= mi;
        c1.x /= mi; c1.y /= mi; c2.x /= mi; c2.y /= mi;
        det = pc__w_mul(a1, a3) - pc__w_mul(a2, a2);
        if (a1 > 0 && a3 > 0 && det > pc__w_mul(pc__w_mul(a1, a3), pc__w_q(1, 10000))) {
            ok = 1;
            if (!tan0 && !tan3) {
                d1.x = pc__w_div(pc__w_mul(a3, c1.x) - pc__w_mul(a2, c2.x), det);
                d1.y = pc__w_div(pc__w_mul(a3, c1.y) - pc__w_mul(a2, c2.y), det);
                d2.x = pc__w_div(pc__w_mul(a1, c2.x) - pc__w_mul(a2, c1.x), det);
                d2.y = pc__w_div(pc__w_mul(a1, c2.y) - pc__w_mul(a2, c1.y), det);
            } else if (!tan0) {
                al2 = pc__w_div(pc__w_mul(a1, pc__wp_dot(t2, c2)) - pc__w_mul(a2, pc__wp_dot(t2, c1)), det);
                d2 = pc__wp_scale(t2, al2);
                d1.x = pc__w_div(c1.x - pc__w_mul(a2, d2.x), a1);
                d1.y = pc__w_div(c1.y - pc__w_mul(a2, d2.y), a1);
                ok = al2 > pc__w_mul(chord, pc__w_q(1, 1000));
            } else if (!tan3) {
                al1 = pc__w_div(pc__w_mul(a3, pc__wp_dot(t1, c1)) - pc__w_mul(a2, pc__wp_dot(t1, c2)), det);
                d1 = pc__wp_scale(t1, al1);
                d2.x = pc__w_div(c2.x - pc__w_mul(a2, d1.x), a3);
                d2.y = pc__w_div(c2.y - pc__w_mul(a2, d1.y), a3);
                ok = al1 > pc__w_mul(chord, pc__w_q(1, 1000));
            } else {
                pc__w kk = pc__wp_dot(t1, t2), a2k = pc__w_mul(a2, kk);
                pc__w dc = pc__w_mul(a1, a3) - pc__w_mul(a2k, a2k);
                al1 = pc__w_div(pc__w_mul(a3, pc__wp_dot(t1, c1)) - pc__w_mul(a2k, pc__wp_dot(t2, c2)), dc);
                al2 = pc__w_div(pc__w_mul(a1, pc__wp_dot(t2, c2)) - pc__w_mul(a2k, pc__wp_dot(t1, c1)), dc);
                d1 = pc__wp_scale(t1, al1);
                d2 = pc__wp_scale(t2, al2);
                ok = al1 > pc__w_mul(chord, pc__w_q(1, 1000)) && al2 > pc__w_mul(chord, pc__w_q(1, 1000));
            }
        }
    }
    lim = 4 * (ext > chord ? ext : chord);
    if (ok && (pc__w_abs(d1.x) > lim || pc__w_abs(d1.y) > lim || pc__w_abs(d2.x) > lim ||
               pc__w_abs(d2.y) > lim))
        ok = 0;
    if (!ok) { /* thirds of the chord, along the tangents where there are */
        pc__w third = chord / 3;
        d1 = tan0 ? pc__wp_scale(t1, third) : pc__wp_make(p3.x / 3, p3.y / 3);
        d2 = tan3 ? pc__wp_scale(t2, third) : pc__wp_make(-p3.x / 3, -p3.y / 3);
    }
    c[0] = pc__wp_make(0, 0);
    c[1] = d1;
    c[2] = pc__wp_make(p3.x + d2.x, p3.y + d2.y);
}

/* Step f's re-parameterisation: two Newton steps on |B(t) - z|^2
   (Schneider) for each interior point z[1..m-2], then the curve's
   derivative there (dv, for the next round's pc__bz_tdm) and the offset
   B(t) - z (dz). A step with a non-positive denominator leaves t as it is,
   and so does every later one (the same t gives the same denominator):
   the points need no branch and the loop vectorises. */
static inline pc__w pc__bz_newton_step(const pc__wp *c, pc__wp zi, pc__w ti)
{
    pc__wp p, d1, d2, o;
    pc__w num, den, tn;
    int lo, hi, bad;
    pc__bz_eval(c, ti, &p, &d1, &d2);
    o = pc__wp_sub(p, zi);
    num = pc__wp_dot(o, d1);
    den = pc__wp_dot(d1, d1) + pc__wp_dot(o, d2);
    tn = ti - pc__w_quot(num, den);
    lo = tn < 0; hi = tn > PC__W_ONE; bad = den <= 0;
    tn = hi ? PC__W_ONE : tn;  /* every test before any choice (an ordered
                                   comparison under a condition could trap,
                                   which would block vectorisation) */
    tn = lo ? 0 : tn;
    return bad ? ti : tn;
}
static void pc__bz_newton(const pc__wp *c, const pc__wp *PC__RESTRICT z, int m, pc__w *PC__RESTRICT t,
                          pc__wp *PC__RESTRICT dv, pc__wp *PC__RESTRICT dz)
{
    int i, it;
    for (it = 0; it < 2; it++) /* a step a pass: nothing in one pass waits on a choice */
        for (i = 1; i < m - 1; i++) t[i] = pc__bz_newton_step(c, z[i], t[i]);
    for (i = 1; i < m - 1; i++) {
        pc__wp p;
        pc__bz_eval(c, t[i], &p, &dv[i], NULL);
        dz[i] = pc__wp_sub(p, z[i]);
    }
}

typedef struct pc__bzfit {
    const pc_point *q; /* the closed polyline, no duplicates */
    int n;
    pc__w *arc;        /* arc[i] = length from q[0] to q[i]; arc[n] = perimeter */
    pc__w *t;          /* work: n + 1 parameters */
    pc__wp *z;         /* work: n + 1 local points */
    pc__wp *d;         /* work: n + 1 derivatives of the current curve at t */
    pc__wp *e;         /* work: n + 1 offsets from the points to the curve */
    pc__w *tk;         /* n: the parameters of each point in the fit its
                          segment kept (pc__bz_keep_t), for polishing */
} pc__bzfit;

/* Where a fit stopped, so that polishing it goes on from there instead of
   repeating its rounds (the same rounds: the same numbers). open: it
   stopped because its error reached err_max; then its current curve is its
   best (the round that reached err_max improved on every earlier one). */
typedef struct pc__bzrun {
    pc__wp c1, c2;   /* its best curve's inner control points (local) */
    pc__w err;       /* its best error (local units) */
    int worst, r, stall, open;
} pc__bzrun;

/* Fits the m >= 2 points q[s], q[s+1], ... (indices modulo n) with one cubic
   from q[s] to q[s+m-1]. Writes the curve, its error in px (largest distance
   from an interior point to the curve at its parameter after the last
   Newton step) and the offset (1..m-2) of the worst point, -1 if none.
   polish: go on from run (open, its parameters in f->tk) until the error
   stops falling, instead of stopping at err_max; else a fresh fit, its
   state into run. */
static void pc__bz_fit_seg(const pc__bzfit *f, int s, int m, const pc__wp *tan0,
                           const pc__wp *tan3, pc__w err_max, int polish, pc__bzrun *run,
                           pc_bezier *out, pc__w *err, int *worst)
{
    const pc_point *q = f->q;
    pc__wp *z = f->z, *dv = f->d, c[4], best[4], o = pc__wp_of(q[s]);
    pc__w *t = f->t, ext = 0, lim = (pc__w)PC__BZ_LOCAL * PC__W_ONE, tot, emax_l;
    pc__w best_err = -1;
    int n = f->n, i, k = 0, r = 0, stall = 0, best_worst = -1, open = 0;

    for (i = 0; i < m; i++) {
        z[i] = pc__wp_sub(pc__wp_of(q[(s + i) % n]), o);
        if (pc__w_abs(z[i].x) > ext) ext = pc__w_abs(z[i].x);
        if (pc__w_abs(z[i].y) > ext) ext = pc__w_abs(z[i].y);
    }
    while (ext > lim && k < 30) { ext /= 2; k++; }
    if (k) for (i = 0; i < m; i++) z[i] = pc__wp_make(pc__w_ldexp(z[i].x, -k), pc__w_ldexp(z[i].y, -k));
    emax_l = pc__w_ldexp(err_max, -k);
    t[0] = 0;
    c[3] = z[m - 1];
    for (i = 0; i < 4; i++) best[i] = pc__wp_make(0, 0);
    if (polish) { /* on from the kept fit */
        for (i = 1; i < m - 1; i++) t[i] = f->tk[(s + i) % n];
        c[0] = best[0] = pc__wp_make(0, 0);
        c[1] = best[1] = run->c1;
        c[2] = best[2] = run->c2;
        best[3] = c[3];
        best_err = run->err;
        best_worst = run->worst;
        r = run->r;
        stall = run->stall;
        for (i = 1; i < m - 1; i++) { pc__wp p; pc__bz_eval(c, t[i], &p, &dv[i], NULL); }
    } else { /* chord-length parameters */
        for (i = 1; i < m; i++) t[i] = t[i - 1] + pc__wp_len(pc__wp_sub(z[i], z[i - 1]));
        tot = t[m - 1];
        for (i = 1; i < m - 1; i++) t[i] = tot > 0 ? pc__w_div(t[i], tot) : pc__w_q(i, m - 1);
    }
    t[m - 1] = PC__W_ONE;
    for (; r < PC__BZ_ROUNDS && stall < 3; r++) {
        pc__w e = 0, sum = 0;
        int wi = -1;
        pc__bz_solve(z, t, m, tan0, tan3, ext, r > 0, dv, c);
        pc__bz_newton(c, z, m, t, dv, f->e);
        for (i = 1; i < m - 1; i++) {
            pc__w d = pc__wp_len(f->e[i]);
            sum += d;
            if (d > e) { e = d; wi = i; }
        }
        /* a segment's error is also 4 times its mean distance: a long one
           within err_max of z everywhere can still lie err_max off it
           all along (a cubic across a straight run and a bend) */
        if (m > 2 && 4 * (sum / (m - 2)) > e) e = 4 * (sum / (m - 2));
        if (best_err < 0 || e < best_err) {
            stall = best_err >= 0 && e > best_err - best_err / 64 ? stall + 1 : 0;
            best_err = e;
            best_worst = wi;
            for (i = 0; i < 4; i++) best[i] = c[i];
        } else stall++;
        if (best_err <= emax_l && !polish) { open = 1; r++; break; }
        if (r >= 5 && best_err > 8 * emax_l) break; /* hopeless: split it */
    }
    if (!polish) {
        run->c1 = best[1]; run->c2 = best[2];
        run->err = best_err; run->worst = best_worst;
        run->r = r; run->stall = stall; run->open = open;
    }
    out->p[0] = q[s];
    out->p[3] = q[(s + m - 1) % n];
    *err = pc__w_ldexp(best_err, k);
    for (i = 1; i <= 2; i++) {
        pc__w cx = pc__w_ldexp(best[i].x, k) + o.x, cy = pc__w_ldexp(best[i].y, k) + o.y;
#ifdef PANELCUT_FIXED
        /* a control point Q16.16 cannot hold (|x| >= 32768: a curve near the
           edge of a 32767 px image bulging outwards) would saturate and bend
           the curve: the segment counts as not fitting, so it is split
           (shorter segments keep their control points nearer the curve) */
        pc__w rlim = (pc__w)INT32_MAX * 65536;
        if (cx >= rlim || cx <= -rlim || cy >= rlim || cy <= -rlim) *err = PC__W_MAX;
#endif
        out->p[i].x = pc__w_to_r(cx);
        out->p[i].y = pc__w_to_r(cy);
    }
    *worst = best_worst;
    if (m >= 3 && best_worst >= 1) {
        /* a handle longer than the chord lets the curve loop between the
           points it was fitted to (a few zigzag points at a spliced corner),
           which the pointwise error does not see: such a fit counts as
           failed, so the segment is split (an arc of up to 218 degrees has
           shorter handles) */
        pc__w chord = pc__wp_len(best[3]), h1 = pc__wp_len(best[1]);
        pc__w h2 = pc__wp_len(pc__wp_sub(best[2], best[3]));
        /* a handle pointing back against the first (last) points or the
           chord makes a hook behind the segment's end, which the pointwise
           error does not see either: failed too when the hook could be
           longer than err_max (shorter segments then follow the points) */
        pc__w e_l = pc__w_ldexp(err_max, -k);
        pc__w back1 = pc__wp_dot(best[1], z[1]), back2 = pc__wp_dot(pc__wp_sub(best[2], best[3]), pc__wp_sub(z[m - 2], z[m - 1]));
        pc__w cb1 = pc__wp_dot(best[1], best[3]), cb2 = pc__wp_dot(pc__wp_sub(best[3], best[2]), best[3]);
        if (cb1 < back1) back1 = cb1;
        if (cb2 < back2) back2 = cb2;
        if (h1 > chord || h2 > chord || (back1 < 0 && h1 > e_l) || (back2 < 0 && h2 > e_l)) {
            pc__w big = 4 * err_max + PC__W_ONE;
            if (*err < big) *err = big;
        }
    }
}

/* Forward arc length from q[i] to q[j] around the closed polyline (the
   perimeter when i == j). */
static pc__w pc__bz_arcd(const pc__bzfit *f, int i, int j)
{
    return j > i ? f->arc[j] - f->arc[i] : f->arc[f->n] - f->arc[i] + f->arc[j];
}

/* Unit tangent at q[k] from the points within PC__BZ_TAN_WIN px on each
   side (at most half way to the neighbouring breakpoints pb, nx): the two
   one-sided directions, averaged. 0 when they differ by more than about 45
   degrees (a corner nobody marked) or are degenerate. */
static int pc__bz_tangent(const pc__bzfit *f, int k, int pb, int nx, pc__wp *tan)
{
    const pc_point *q = f->q;
    int n = f->n, j;
    pc__w h = (pc__w)PC__BZ_TAN_WIN * PC__W_ONE, hb = pc__bz_arcd(f, pb, k) / 2;
    pc__w hf = pc__bz_arcd(f, k, nx) / 2, lb, lf, l;
    pc__wp sb = pc__wp_make(0, 0), sf = pc__wp_make(0, 0), qk = pc__wp_of(q[k]), d, ub, uf;
    if (hb < h) h = hb;
    if (hf < h) h = hf;
    j = k;
    do {
        j = (j + n - 1) % n;
        d = pc__wp_sub(qk, pc__wp_of(q[j]));
        sb.x += d.x; sb.y += d.y;
    } while (j != pb && pc__bz_arcd(f, j, k) < h);
    j = k;
    do {
        j = (j + 1) % n;
        d = pc__wp_sub(pc__wp_of(q[j]), qk);
        sf.x += d.x; sf.y += d.y;
    } while (j != nx && pc__bz_arcd(f, k, j) < h);
    lb = pc__wp_len(sb);
    lf = pc__wp_len(sf);
    if (lb <= 0 || lf <= 0) return 0;
    ub = pc__wp_make(pc__w_div(sb.x, lb), pc__w_div(sb.y, lb));
    uf = pc__wp_make(pc__w_div(sf.x, lf), pc__w_div(sf.y, lf));
    if (pc__wp_dot(ub, uf) < pc__w_q(7, 10)) return 0;
    d = pc__wp_make(ub.x + uf.x, ub.y + uf.y);
    l = pc__wp_len(d);
    if (l <= 0) return 0;
    *tan = pc__wp_make(pc__w_div(d.x, l), pc__w_div(d.y, l));
    return 1;
}

/* Breakpoint kinds */
#define PC__BZ_SMOOTH 1 /* inserted, tangent-continuous */
#define PC__BZ_FREE 2   /* inserted at a corner nobody marked: free ends */
#define PC__BZ_CORNER 3 /* given: a corner, stays */

typedef struct pc__bzbrk {
    int at;          /* index into q */
    int kind;        /* PC__BZ_* */
    pc__wp tan;      /* direction of travel (PC__BZ_SMOOTH) */
    pc_bezier seg;   /* the segment from this breakpoint to the next */
    pc__w err;       /* its error, px */
    int worst;       /* its worst point (offset from at) */
    int dirty;       /* needs a fit */
    pc__bzrun run;   /* where that fit stopped */
    int nomerge[2];  /* merge pass: the neighbours' at with which dropping
                        this breakpoint failed (the same fit would fail):
                        its insertion's, or a failed merge's; -1 none */
} pc__bzbrk;

static int pc__bz_seg_len(int nq, int nb, int s, int e) { return nb == 1 ? nq + 1 : (e - s + nq) % nq + 1; }

/* Keeps the parameters of the fit just made of the m points from q[s] as
   their segment's (f->tk), for polishing: the fit was taken. */
static void pc__bz_keep_t(const pc__bzfit *f, int s, int m)
{
    int i;
    for (i = 1; i < m - 1; i++) f->tk[(s + i) % f->n] = f->t[i];
}

static void pc__bz_fit_brk(const pc__bzfit *f, pc__bzbrk *b, int nb, int j, pc__w err_max,
                           int polish)
{
    pc__bzbrk *x = &b[j], *y = &b[(j + 1) % nb];
    int m = pc__bz_seg_len(f->n, nb, x->at, y->at);
    pc__bz_fit_seg(f, x->at, m, x->kind == PC__BZ_SMOOTH ? &x->tan : NULL,
                   y->kind == PC__BZ_SMOOTH ? &y->tan : NULL, err_max, polish, &x->run, &x->seg,
                   &x->err, &x->worst);
    if (!polish) pc__bz_keep_t(f, x->at, m);
    x->dirty = 0;
}

PCDEF pc_status pc_bezier_fit(const pc_point *pts, int n, const int *breaks, int n_breaks,
                              pc_real err_max, const pc_allocator *a,
                              pc_bezier **segs, int *n_segs, pc_real *max_error)
{
    pc__mem mem;
    pc__bzfit f;
    pc_point *q = NULL;
    int *map = NULL, i, j, nq, nb = 0, iter;
    unsigned char *mark = NULL;
    pc__bzbrk *b = NULL;
    pc__w em, emax = 0;
    pc_status st = PC_OK;

    if (segs) *segs = NULL;
    if (n_segs) *n_segs = 0;
    if (max_error) *max_error = 0;
    if (!pts || !segs || !n_segs || n_breaks < 0 || (n_breaks > 0 && !breaks)) return PC_ERR_ARG;
    if (n < 2 || n > PC__BZ_MAX_POINTS) return PC_ERR_SIZE;
    if (err_max < 0) return PC_ERR_RANGE;
    for (i = 0; i < n_breaks; i++)
        if (breaks[i] < 0 || breaks[i] >= n) return PC_ERR_ARG;
    em = err_max > 0 ? pc__w_r(err_max) : pc__w_q(1, 2);

    mem = pc__mem_make(a, 0);
    f.arc = f.t = f.tk = NULL;
    f.z = f.d = f.e = NULL;
    q = (pc_point *)pc__alloc_n(&mem, (size_t)n, sizeof *q);
    map = (int *)pc__alloc_n(&mem, (size_t)n, sizeof *map);
    mark = (unsigned char *)pc__alloc_n(&mem, (size_t)n, 1);
    b = (pc__bzbrk *)pc__alloc_n(&mem, (size_t)n, sizeof *b);
    f.arc = (pc__w *)pc__alloc_n(&mem, (size_t)n + 1, sizeof *f.arc);
    f.t = (pc__w *)pc__alloc_n(&mem, (size_t)n + 1, sizeof *f.t);
    f.z = (pc__wp *)pc__alloc_n(&mem, (size_t)n + 1, sizeof *f.z);
    f.d = (pc__wp *)pc__alloc_n(&mem, (size_t)n + 1, sizeof *f.d);
    f.e = (pc__wp *)pc__alloc_n(&mem, (size_t)n + 1, sizeof *f.e);
    f.tk = (pc__w *)pc__alloc_n(&mem, (size_t)n, sizeof *f.tk);
    if (!q || !map || !mark || !b || !f.arc || !f.t || !f.z || !f.d || !f.e || !f.tk) { st = PC_ERR_NOMEM; goto done; }

    /* duplicate points out (the first is not repeated at the end) */
    nq = 0;
    for (i = 0; i < n; i++) {
        if (nq == 0 || pts[i].x != q[nq - 1].x || pts[i].y != q[nq - 1].y) q[nq++] = pts[i];
        map[i] = nq - 1;
    }
    while (nq > 1 && q[nq - 1].x == q[0].x && q[nq - 1].y == q[0].y) nq--;
    if (nq < 2) { st = PC_ERR_DEGENERATE; goto done; }
    f.q = q;
    f.n = nq;
    f.arc[0] = 0;
    for (i = 1; i <= nq; i++)
        f.arc[i] = f.arc[i - 1] + pc__wp_len(pc__wp_sub(pc__wp_of(q[i % nq]), pc__wp_of(q[i - 1])));
    if (f.arc[nq] <= 0) { st = PC_ERR_DEGENERATE; goto done; }

    /* step b: the given breakpoints; with fewer than two, evenly spaced ones
       (by arc length) from the first */
    memset(mark, 0, (size_t)nq);
    for (i = 0; i < n_breaks; i++) mark[map[breaks[i]] < nq ? map[breaks[i]] : 0] = PC__BZ_CORNER;
    for (i = 0; i < nq; i++) if (mark[i]) nb++;
    if (nb < 2) {
        int anchor = 0, k0 = nb ? 1 : 0, kk;
        if (nb) for (i = 0; i < nq; i++) if (mark[i]) { anchor = i; break; }
        for (kk = k0; kk < 4; kk++) {
            pc__w want = pc__w_mul(f.arc[nq], pc__w_q(kk, 4)), bestd = -1;
            int bi = anchor;
            for (i = 0; i < nq; i++) {
                int idx = (anchor + i) % nq;
                pc__w d = pc__w_abs((i ? pc__bz_arcd(&f, anchor, idx) : 0) - want);
                if (bestd < 0 || d < bestd) { bestd = d; bi = idx; }
            }
            if (!mark[bi]) mark[bi] = PC__BZ_SMOOTH;
        }
        nb = 0;
        for (i = 0; i < nq; i++) if (mark[i]) nb++;
        if (nb < 2) mark[(anchor + nq / 2) % nq] = PC__BZ_SMOOTH;
    }
    nb = 0;
    for (i = 0; i < nq; i++)
        if (mark[i]) {
            b[nb].at = i; b[nb].kind = mark[i]; b[nb].dirty = 1;
            b[nb].nomerge[0] = b[nb].nomerge[1] = -1;
            nb++;
        }
    for (j = 0; j < nb; j++)
        if (b[j].kind == PC__BZ_SMOOTH &&
            !pc__bz_tangent(&f, b[j].at, b[(j + nb - 1) % nb].at, b[(j + 1) % nb].at, &b[j].tan))
            b[j].kind = PC__BZ_FREE;

    /* steps c-h: fit, split the worst segment at its worst point, repeat */
    for (iter = 0;; iter++) {
        int wj = -1, k;
        for (j = 0; j < nb; j++) if (b[j].dirty) pc__bz_fit_brk(&f, b, nb, j, em, 0);
        for (j = 0; j < nb; j++)
            if (b[j].err > em && (wj < 0 || b[j].err > b[wj].err)) wj = j;
        if (wj < 0) break;
        if (nb >= PC__BZ_MAX_SEGS || nb >= nq || iter > 4 * nq || b[wj].worst < 1) {
            st = PC_ERR_LIMIT;
            goto done;
        }
        k = (b[wj].at + b[wj].worst) % nq;
        memmove(&b[wj + 2], &b[wj + 1], (size_t)(nb - wj - 1) * sizeof *b);
        nb++;
        b[wj + 1].at = k;
        b[wj + 1].kind = pc__bz_tangent(&f, k, b[wj].at, b[(wj + 2) % nb].at, &b[wj + 1].tan)
                       ? PC__BZ_SMOOTH : PC__BZ_FREE;
        /* dropping it again between the same two is the fit that just
           failed (same ends, kinds and tangents: the same numbers) */
        b[wj + 1].nomerge[0] = b[wj].at;
        b[wj + 1].nomerge[1] = b[(wj + 2) % nb].at;
        b[wj].dirty = b[wj + 1].dirty = 1;
    }

    /* merge pass: drop each breakpoint that is not a given corner when the
       two segments it joins fit as one within err_max */
    for (iter = 1; iter && nb > 2;) {
        iter = 0;
        for (j = 0; j < nb && nb > 2; j++) {
            int pj = (j + nb - 1) % nb, nj = (j + 1) % nb, w;
            pc_bezier sg;
            pc__w e;
            pc__bzrun run;
            int m;
            if (b[j].kind == PC__BZ_CORNER) continue;
            if (b[j].nomerge[0] == b[pj].at && b[j].nomerge[1] == b[nj].at) continue;
            m = pc__bz_seg_len(nq, nb, b[pj].at, b[nj].at);
            pc__bz_fit_seg(&f, b[pj].at, m, b[pj].kind == PC__BZ_SMOOTH ? &b[pj].tan : NULL,
                           b[nj].kind == PC__BZ_SMOOTH ? &b[nj].tan : NULL, em, 0, &run, &sg, &e, &w);
            if (e > em) { b[j].nomerge[0] = b[pj].at; b[j].nomerge[1] = b[nj].at; continue; }
            pc__bz_keep_t(&f, b[pj].at, m);
            b[pj].seg = sg;
            b[pj].err = e;
            b[pj].worst = w;
            b[pj].run = run;
            memmove(&b[j], &b[j + 1], (size_t)(nb - j - 1) * sizeof *b);
            nb--;
            j--;
            iter = 1;
        }
    }

    /* polish: each final segment's fit goes on until the error stops
       falling (keeps the better of the two). A fit that stopped short of
       err_max would only repeat itself. */
    for (j = 0; j < nb; j++) {
        pc__bzbrk keep = b[j];
        if (!b[j].run.open) continue;
        pc__bz_fit_brk(&f, b, nb, j, em, 1);
        if (b[j].err > keep.err) b[j] = keep;
    }

    *segs = (pc_bezier *)pc__alloc_out(&mem, (size_t)nb, sizeof **segs);
    if (!*segs) { st = PC_ERR_NOMEM; goto done; }
    for (j = 0; j < nb; j++) {
        (*segs)[j] = b[j].seg;
        (*segs)[j].p[0] = q[b[j].at];
        (*segs)[j].p[3] = q[b[(j + 1) % nb].at];
        if (b[j].err > emax) emax = b[j].err;
    }
    *n_segs = nb;
    if (max_error) *max_error = pc__w_to_r(emax);
done:
    pc__free(&mem, f.tk);
    pc__free(&mem, f.e);
    pc__free(&mem, f.d);
    pc__free(&mem, f.z);
    pc__free(&mem, f.t);
    pc__free(&mem, f.arc);
    pc__free(&mem, b);
    pc__free(&mem, mark);
    pc__free(&mem, map);
    pc__free(&mem, q);
    return st;
}

/* ---- evaluation, sampling, area, length --------------------------------- */

/* The control points of b relative to its first point, times 2^-k. */
static void pc__bz_local(const pc_bezier *b, pc__wp o, int k, pc__wp *c)
{
    int i;
    for (i = 0; i < 4; i++) {
        pc__wp d = pc__wp_sub(pc__wp_of(b->p[i]), o);
        c[i] = pc__wp_make(pc__w_ldexp(d.x, -k), pc__w_ldexp(d.y, -k));
    }
}

PCDEF pc_point pc_bezier_point(const pc_bezier *b, pc_real t)
{
    pc__wp c[4], p, o;
    if (!b) return pc_point_make(0, 0);
    o = pc__wp_of(b->p[0]);
    pc__bz_local(b, o, 0, c);
    pc__bz_eval(c, pc__w_r(t), &p, NULL, NULL);
    return pc_point_make(pc__w_to_r(p.x + o.x), pc__w_to_r(p.y + o.y));
}

#define PC__BZ_MAX_SAMPLES (1 << 24)

/* Smallest integer >= w (w >= 0), PC__BZ_MAX_SAMPLES + 1 when larger. */
static int pc__w_ceil_int(pc__w w)
{
    if (w >= (pc__w)PC__BZ_MAX_SAMPLES * PC__W_ONE) return PC__BZ_MAX_SAMPLES + 1;
#ifdef PANELCUT_FIXED
    return w <= 0 ? 0 : (int)((w + PC__W_ONE - 1) / PC__W_ONE);
#else
    {
        int i = (int)w;
        return w <= 0 ? 0 : (pc__w)i < w ? i + 1 : i;
    }
#endif
}

/* Largest distance between the k + 1 points at t = i/k on curve c. */
static pc__w pc__bz_max_gap(const pc__wp *c, int k)
{
    pc__wp p, prev = c[0];
    pc__w g = 0, d;
    int i;
    for (i = 1; i <= k; i++) {
        pc__bz_eval(c, pc__w_q(i, k), &p, NULL, NULL);
        d = pc__wp_len(pc__wp_sub(p, prev));
        if (d > g) g = d;
        prev = p;
    }
    return g;
}

/* Uniform steps in t for curve b so that points are at most sp apart: a
   length estimate, grown until the gaps are measured within sp, never more
   than the bound from |B'| <= 3 max |P[i+1] - P[i]|. -1 when too many. */
static int pc__bz_steps(const pc_bezier *b, pc__w sp)
{
    pc__wp c[4];
    pc__w leg = 0, l;
    int i, k, kmax;
    pc__bz_local(b, pc__wp_of(b->p[0]), 0, c);
    for (i = 0; i < 3; i++) {
        l = pc__wp_len(pc__wp_sub(c[i + 1], c[i]));
        if (l > leg) leg = l;
    }
    kmax = pc__w_ceil_int(pc__w_div(3 * leg, sp));
    if (kmax > PC__BZ_MAX_SAMPLES) return -1;
    if (kmax < 1) return 1;
    l = 0;
    {
        pc__wp p, prev = c[0];
        for (i = 1; i <= 16; i++) {
            pc__bz_eval(c, pc__w_q(i, 16), &p, NULL, NULL);
            l += pc__wp_len(pc__wp_sub(p, prev));
            prev = p;
        }
    }
    k = pc__w_ceil_int(pc__w_div(l, sp));
    if (k < 1) k = 1;
    while (k < kmax && pc__bz_max_gap(c, k) > sp) k += k / 8 + 1;
    return k < kmax ? k : kmax;
}

PCDEF pc_status pc_bezier_sample(const pc_bezier *segs, int n_segs, pc_real spacing,
                                 const pc_allocator *a, pc_point **pts, int *n)
{
    pc__mem mem;
    pc__w sp;
    int i, j, total = 0, at = 0;
    if (pts) *pts = NULL;
    if (n) *n = 0;
    if (!segs || !pts || !n) return PC_ERR_ARG;
    if (n_segs < 1) return PC_ERR_SIZE;
    if (!(spacing > 0)) return PC_ERR_RANGE;
    sp = pc__w_r(spacing);
    for (i = 0; i < n_segs; i++) {
        int k = pc__bz_steps(&segs[i], sp);
        if (k < 0 || k > PC__BZ_MAX_SAMPLES - total) return PC_ERR_LIMIT;
        total += k;
    }
    mem = pc__mem_make(a, 0);
    *pts = (pc_point *)pc__alloc_out(&mem, (size_t)total, sizeof **pts);
    if (!*pts) return PC_ERR_NOMEM;
    for (i = 0; i < n_segs; i++) {
        int k = pc__bz_steps(&segs[i], sp);
        pc__wp c[4], o = pc__wp_of(segs[i].p[0]), p;
        pc__bz_local(&segs[i], o, 0, c);
        (*pts)[at++] = segs[i].p[0];
        for (j = 1; j < k; j++) {
            pc__bz_eval(c, pc__w_q(j, k), &p, NULL, NULL);
            (*pts)[at++] = pc_point_make(pc__w_to_r(p.x + o.x), pc__w_to_r(p.y + o.y));
        }
    }
    *n = total;
    return PC_OK;
}

static pc__w pc__wp_cross(pc__wp a, pc__wp b) { return pc__w_mul(a.x, b.y) - pc__w_mul(a.y, b.x); }

/* The chain's signed area in the wide type (Q32.32 in the fixed build: no
   saturation below 2^31 px^2). */
static pc__w pc__bz_chain_area_w(const pc_bezier *segs, int n)
{
    pc__wp o, c[4];
    pc__w ext = 0, lim = (pc__w)4096 * PC__W_ONE, sum = 0, s;
    int i, j, k = 0;
    o = pc__wp_of(segs[0].p[0]);
    for (i = 0; i < n; i++)
        for (j = 0; j < 4; j++) {
            pc__wp d = pc__wp_sub(pc__wp_of(segs[i].p[j]), o);
            if (pc__w_abs(d.x) > ext) ext = pc__w_abs(d.x);
            if (pc__w_abs(d.y) > ext) ext = pc__w_abs(d.y);
        }
    while (ext > lim && k < 30) { ext /= 2; k++; }
    /* Green: the integral of (x dy - y dx) / 2 over a cubic is
       (6 P0xP1 + 3 P0xP2 + P0xP3 + 3 P1xP2 + 3 P1xP3 + 6 P2xP3) / 20 */
    for (i = 0; i < n; i++) {
        pc__bz_local(&segs[i], o, k, c);
        s = 6 * pc__wp_cross(c[0], c[1]) + 3 * pc__wp_cross(c[0], c[2]) + pc__wp_cross(c[0], c[3]) +
            3 * pc__wp_cross(c[1], c[2]) + 3 * pc__wp_cross(c[1], c[3]) + 6 * pc__wp_cross(c[2], c[3]);
        sum += s / 20;
    }
    return pc__w_ldexp(sum, 2 * k);
}

PCDEF pc_real pc_bezier_chain_area(const pc_bezier *segs, int n)
{
    if (!segs || n < 1) return 0;
    return pc__w_to_r(pc__bz_chain_area_w(segs, n));
}

/* Arc length of cubic c by adaptive subdivision: (chord + control polygon)
   / 2 once they agree within tol (Gravesen's estimate for a cubic), at most
   16 halvings deep. Depth-first with an explicit stack instead of recursion
   (bounded stack for embedded builds); each piece's length is the sum of
   its halves', added in the same order as the recursive form would. */
#define PC__BZ_LEN_DEPTH 16
typedef struct pc__bzlen { pc__wp c[4]; pc__w left; int stage; } pc__bzlen;

static void pc__bz_halves(const pc__wp *c, pc__wp *l, pc__wp *r)
{
    pc__wp m01 = pc__wp_make((c[0].x + c[1].x) / 2, (c[0].y + c[1].y) / 2);
    pc__wp m12 = pc__wp_make((c[1].x + c[2].x) / 2, (c[1].y + c[2].y) / 2);
    pc__wp m23 = pc__wp_make((c[2].x + c[3].x) / 2, (c[2].y + c[3].y) / 2);
    pc__wp m012 = pc__wp_make((m01.x + m12.x) / 2, (m01.y + m12.y) / 2);
    pc__wp m123 = pc__wp_make((m12.x + m23.x) / 2, (m12.y + m23.y) / 2);
    l[0] = c[0]; l[1] = m01; l[2] = m012;
    l[3] = r[0] = pc__wp_make((m012.x + m123.x) / 2, (m012.y + m123.y) / 2);
    r[1] = m123; r[2] = m23; r[3] = c[3];
}

static pc__w pc__bz_length(const pc__wp *c0, pc__w tol)
{
    pc__bzlen st[PC__BZ_LEN_DEPTH + 1];
    pc__w ret = 0;
    int sp = 0;
    memcpy(st[0].c, c0, sizeof st[0].c);
    st[0].stage = 0;
    for (;;) {
        pc__bzlen *f = &st[sp];
        if (f->stage == 0) {
            const pc__wp *c = f->c;
            pc__w chord = pc__wp_len(pc__wp_sub(c[3], c[0]));
            pc__w poly = pc__wp_len(pc__wp_sub(c[1], c[0])) + pc__wp_len(pc__wp_sub(c[2], c[1])) +
                         pc__wp_len(pc__wp_sub(c[3], c[2]));
            if (sp >= PC__BZ_LEN_DEPTH || poly - chord <= tol) ret = (chord + poly) / 2;
            else { /* descend into the left half */
                f->stage = 1;
                pc__wp whole[4];
                memcpy(whole, f->c, sizeof whole);
                pc__bz_halves(whole, st[sp + 1].c, f->c); /* f->c keeps the right half */
                st[++sp].stage = 0;
                continue;
            }
        } else if (f->stage == 1) { /* left half done: the right half next */
            f->left = ret;
            f->stage = 2;
            memcpy(st[sp + 1].c, f->c, sizeof f->c);
            st[++sp].stage = 0;
            continue;
        } else ret = f->left + ret;
        if (sp == 0) return ret;
        sp--;
    }
}

/* The chain's length in the wide type (Q32.32 in the fixed build: no
   saturation below 2^31 px). */
static pc__w pc__bz_chain_length_w(const pc_bezier *segs, int n)
{
    pc__wp c[4];
    pc__w sum = 0;
    int i;
    for (i = 0; i < n; i++) {
        pc__bz_local(&segs[i], pc__wp_of(segs[i].p[0]), 0, c);
        sum += pc__bz_length(c, pc__w_q(1, 10000));
    }
    return sum;
}

PCDEF pc_real pc_bezier_chain_length(const pc_bezier *segs, int n)
{
    if (!segs || n < 1) return 0;
    return pc__w_to_r(pc__bz_chain_length_w(segs, n));
}
/* ==== BEZIER-END */

/* ==== PANEL-BEGIN */
/* ==== panel: the whole job ============================================== */

static pc_status pc__progress(const pc_extract_params *p, int stage, int done, int total)
{
    if (p->progress && p->progress(p->progress_user, stage, done, total)) return PC_ERR_CANCELLED;
    return PC_OK;
}

static pc_status pc__params_resolve(const pc_extract_params *in, pc_extract_params *p)
{
    memset(p, 0, sizeof *p);
    if (in) *p = *in;
    if ((unsigned)p->edge > (unsigned)PC_EDGE_FILL) /* AUTO = 0: a negative value wraps */ return PC_ERR_RANGE;
    if (p->px_per_mm < 0 || p->px_per_mm > PC_RI(1000)) return PC_ERR_RANGE;
    if (p->search_radius < 0 || p->search_radius > 1000) return PC_ERR_RANGE;
    if (p->gvf_mu < 0 || p->gvf_mu > PC_RQ(1, 4)) return PC_ERR_RANGE;
    if (p->gvf_iterations < 0 || p->gvf_iterations > 10000) return PC_ERR_RANGE;
    if (p->snake_iterations < 0 || p->snake_iterations > 100000) return PC_ERR_RANGE;
    if (p->err_max < 0 || p->err_max > PC_RI(100)) return PC_ERR_RANGE;
    if (p->dart_t1_deg < 0 || p->dart_t1_deg > PC_RI(90)) return PC_ERR_RANGE;
    if (p->corner_deg < 0 || p->corner_deg > PC_RI(170)) return PC_ERR_RANGE;
    if (p->snake_alpha < 0 || p->snake_beta < 0 || p->snake_gamma < 0 || p->snake_tolerance < 0) return PC_ERR_RANGE;
#ifndef PANELCUT_FIXED
    if (p->px_per_mm != p->px_per_mm || p->err_max != p->err_max || p->gvf_mu != p->gvf_mu ||
        p->dart_t1_deg != p->dart_t1_deg || p->corner_deg != p->corner_deg ||
        p->snake_alpha != p->snake_alpha || p->snake_beta != p->snake_beta ||
        p->snake_gamma != p->snake_gamma || p->snake_tolerance != p->snake_tolerance ||
        p->rough_sigma != p->rough_sigma) return PC_ERR_RANGE;
#endif
    if (p->search_radius == 0) p->search_radius = 25;
    if (p->gvf_mu == 0) p->gvf_mu = PC_RQ(2, 10);
    if (p->err_max == 0) p->err_max = PC_RQ(1, 2);
    if (p->dart_t1_deg == 0) p->dart_t1_deg = PC_RI(40);
    if (p->corner_deg == 0) p->corner_deg = PC_RI(35);
    return PC_OK;
}

PCDEF void pc_panel_free(pc_panel *panel)
{
    pc__mem m;
    if (!panel) return;
    m = pc__mem_make(&panel->alloc, 0);
    if (panel->segments) m.a.free(m.a.user, panel->segments);
    if (panel->darts) m.a.free(m.a.user, panel->darts);
    if (panel->notches) m.a.free(m.a.user, panel->notches);
    if (panel->boundary) m.a.free(m.a.user, panel->boundary);
    panel->segments = NULL; panel->darts = NULL; panel->notches = NULL; panel->boundary = NULL;
    panel->n_segments = panel->n_darts = panel->n_notches = panel->n_boundary = 0;
}

/* Edge map f over the region (Sec. 2: f normalised to [0, 1]), written on
   the band bd (its layout). Line mode: the stroke's darkness, whose ridge is
   the line's centre (the paper's |grad I|^2 would put the snake on a flank).
   Fill mode: |grad I|, normalised over the whole region. */
/* Line mode's edge map on the band only: a 300-dpi panel's region is 20
   Mpx and more, its band about a tenth of it. Strips of PC__EM_STRIP rows;
   in each, the runs of columns within the kernel's radius of a span are
   smoothed as one box with that radius of rows and columns around it: each
   output pixel sees the same inputs, clamped at the same region edges, so
   the values are the whole region's to the bit. */
#define PC__EM_STRIP 64
/* Line mode's edge map at one pixel: the smoothed grey's darkness between
   the paper's and the ink's levels, in [0, 1]. */
static pc_real pc__line_darkness(int paper, pc_real span, unsigned char g)
{
    pc_real d = PC__DIV(PC_RI(paper - g), span);
    return d < 0 ? 0 : d > PC_RI(1) ? PC_RI(1) : d;
}

static pc_status pc__edge_map_line_band(pc__mem *m, const pc__rough *r, int rx, int ry, int rw, int rh,
                                        const pc__band *bd, int32_t s8, pc_real *f)
{
    int R = pc__gauss_radius(s8), ys, y, s, x;
    int hmax = rh < PC__EM_STRIP + 2 * R ? rh : PC__EM_STRIP + 2 * R;
    const unsigned char *src = r->gs + (size_t)(ry - r->y0) * r->w + (rx - r->x0);
    pc_real span = PC_RI(r->paper - r->ink);
    unsigned char *need = (unsigned char *)pc__alloc(m, (size_t)rw);
    unsigned char *tmp = (unsigned char *)pc__alloc_n(m, (size_t)rw, (size_t)hmax);
    pc_status st = PC_OK;
    if (!need || !tmp) { st = PC_ERR_NOMEM; goto done; }
    for (ys = 0; ys < rh && st == PC_OK; ys += PC__EM_STRIP) {
        int ye = ys + PC__EM_STRIP < rh ? ys + PC__EM_STRIP : rh, xa = 0;
        int ya = ys - R > 0 ? ys - R : 0, yb = ye + R < rh ? ye + R : rh;
        memset(need, 0, (size_t)rw);
        for (y = ys; y < ye; y++)
            for (s = bd->row0[y]; s < bd->row0[y + 1]; s++) {
                int a = bd->sx[2 * s] - R, b = bd->sx[2 * s + 1] + R;
                if (a < 0) a = 0;
                if (b > rw) b = rw;
                if (a < b) memset(need + a, 1, (size_t)(b - a));
            }
        while (xa < rw && st == PC_OK) {   /* each run [xa, xb) of needed columns */
            int xb, sw;
            while (xa < rw && !need[xa]) xa++;
            if (xa >= rw) break;
            for (xb = xa; xb < rw && need[xb]; xb++) {}
            sw = xb - xa;
            st = pc__gauss(m, src + (size_t)ya * r->w + xa, (size_t)r->w, tmp, (size_t)sw, 0, sw, yb - ya, s8);
            for (y = ys; y < ye && st == PC_OK; y++)
                for (s = bd->row0[y]; s < bd->row0[y + 1]; s++) {
                    pc_real *fo = f + bd->soff[s] - bd->sx[2 * s];
                    const unsigned char *g = tmp + (size_t)(y - ya) * sw - xa;
                    if (bd->sx[2 * s] < xa || bd->sx[2 * s + 1] > xb) continue;   /* another run's */
                    for (x = bd->sx[2 * s]; x < bd->sx[2 * s + 1]; x++) fo[x] = pc__line_darkness(r->paper, span, g[x]);
                }
            xa = xb;
        }
    }
done:
    pc__free(m, tmp);
    pc__free(m, need);
    return st;
}

static pc_status pc__edge_map(pc__mem *m, const pc__rough *r, int rx, int ry, int rw, int rh,
                              const pc__band *bd, pc_real *f)
{
    size_t n = (size_t)rw * rh, k, nb = 0;
    unsigned char *b;
    uint16_t *mag = NULL;
    const unsigned char *src = r->gs + (size_t)(ry - r->y0) * r->w + (rx - r->x0);
    pc_status st;
    int x, y, s;
    /* line mode: sigma half the stroke (1 at least); fill mode: 1 */
    pc_real sig = r->kind == PC_EDGE_LINE ? PC__DIV(r->line_w, PC_RI(2)) : PC_RI(1);
    if (sig < PC_RI(1)) sig = PC_RI(1);
    if (r->kind == PC_EDGE_LINE) {   /* the band alone when it is under half the region */
        int32_t s8;
        for (s = 0; s < bd->nspan; s++) nb += (size_t)(bd->sx[2 * s + 1] - bd->sx[2 * s]);
        if (nb < n / 2 && pc__sigma_q8(sig, &s8) == PC_OK && s8 <= PC_GAUSS_EXACT_MAX * 256)
            return pc__edge_map_line_band(m, r, rx, ry, rw, rh, bd, s8, f);
    }
    b = (unsigned char *)pc__alloc(m, n);
    if (!b) return PC_ERR_NOMEM;
    { pc_allocator ma = pc__mem_view(m); st = pc_gaussian_u8(src, rw, rh, r->w, b, rw, sig, &ma); }
    if (st != PC_OK) { pc__free(m, b); return st; }
    if (r->kind == PC_EDGE_LINE) {
        pc_real span = PC_RI(r->paper - r->ink);
        for (y = 0; y < rh; y++)
            for (s = bd->row0[y]; s < bd->row0[y + 1]; s++) {
                pc_real *fo = f + bd->soff[s] - bd->sx[2 * s];
                for (x = bd->sx[2 * s]; x < bd->sx[2 * s + 1]; x++)
                    fo[x] = pc__line_darkness(r->paper, span, b[(size_t)y * rw + x]);
            }
    } else {
        uint16_t mx = 1;
        mag = (uint16_t *)pc__alloc_n(m, n, sizeof *mag);
        if (!mag) { pc__free(m, b); return PC_ERR_NOMEM; }
        st = pc_gradient(b, rw, rh, rw, NULL, NULL, mag, rw);
        if (st == PC_OK) {
            uint16_t lim = (uint16_t)((r->paper - r->ink) * 4);
            for (k = 0; k < n; k++) if (mag[k] > mx) mx = mag[k];
            if (lim > 0 && lim < mx) mx = lim;
            for (y = 0; y < rh; y++)
                for (s = bd->row0[y]; s < bd->row0[y + 1]; s++) {
                    pc_real *fo = f + bd->soff[s] - bd->sx[2 * s];
                    for (x = bd->sx[2 * s]; x < bd->sx[2 * s + 1]; x++) {
                        pc_real d = PC_RQ(mag[(size_t)y * rw + x], 1) / mx;
                        fo[x] = d > PC_RI(1) ? PC_RI(1) : d;
                    }
                }
        }
        pc__free(m, mag);
    }
    pc__free(m, b);
    return st;
}

/* The band the GVF runs on: region pixels within d px (Chebyshev) of the
   rough contour. */
static pc_status pc__contour_band(pc__mem *m, const pc_point *pts, int n, int rx, int ry, int rw, int rh,
                                  int d, pc__band *bd)
{
    unsigned char *mask = (unsigned char *)pc__alloc_n(m, (size_t)rw, (size_t)rh);
    int step = d / 4 > 1 ? d / 4 : 1, rr = d + (3 * step + 1) / 2, i;
    pc_status st;
    memset(bd, 0, sizeof *bd);
    if (!mask) return PC_ERR_NOMEM;
    memset(mask, 0, (size_t)rw * rh);
    for (i = 0; n > 0; i = i + step < n - 1 ? i + step : n - 1) { /* every step-th point, and the last */
        int px = pc_r_round(pts[i].x) - rx, py = pc_r_round(pts[i].y) - ry, y;
        int x0 = px - rr < 0 ? 0 : px - rr, x1 = px + rr >= rw ? rw - 1 : px + rr;
        int y0 = py - rr < 0 ? 0 : py - rr, y1 = py + rr >= rh ? rh - 1 : py + rr;
        for (y = y0; y <= y1 && x0 <= x1; y++) memset(mask + (size_t)y * rw + x0, 1, (size_t)(x1 - x0 + 1));
        if (i == n - 1) break;
    }
    st = pc__band_make(m, mask, rw, rh, bd);
    pc__free(m, mask);
    return st;
}

/* Stage 2: the band of the rough contour pts in the region (rx, ry, rw,
   rh) of r's grey, the edge map on it, and the GVF field (Eqs. 4-5) in the
   band's layout u, v; f lives only as long as the iteration. */
static pc_status pc__gvf_stage(pc__mem *m, const pc__rough *r, const pc_point *pts, int n, int rx, int ry, int rw,
                               int rh, pc_extract_params *p, pc__band *band, pc_real **u, pc_real **v)
{
    pc_real *f;
    pc_status st = pc__contour_band(m, pts, n, rx, ry, rw, rh, pc__region_margin(r->line_w), band);
    if (st != PC_OK) return st;
    f = (pc_real *)pc__alloc_n(m, band->nd, sizeof *f);
    *u = (pc_real *)pc__alloc_n(m, band->nd, sizeof **u);
    *v = (pc_real *)pc__alloc_n(m, band->nd, sizeof **v);
    if (!f || !*u || !*v) st = PC_ERR_NOMEM;
    if (st == PC_OK) st = pc__edge_map(m, r, rx, ry, rw, rh, band, f);
    if (st == PC_OK && p->gvf_iterations == 0) p->gvf_iterations = 20 + 6 * pc_r_round(r->line_w);
    if (st == PC_OK) st = pc__gvf_band(m, band, f, p->gvf_mu, p->gvf_iterations, *u, *v, p);
    pc__free(m, f);
    return st;
}

/* Stage 2 at half resolution, for a line PC__HALF_LW px wide or more (a
   300-dpi scan): pc__gvf_stage on the region's grey averaged over 2 x 2
   px, where the stroke is still 3 px wide or more. Four times fewer
   cells, and the same reach in image px with fewer iterations; the snake
   samples this field (pc__snake_run's half) and the refinement after it
   works at full resolution. u, v: the band's layout. */
static pc_status pc__gvf_half(pc__mem *m, const pc__rough *r, int rx, int ry, int rw, int rh,
                              pc_extract_params *p, pc__band *band, pc_real **u, pc_real **v)
{
    int w2 = (rw + 1) / 2, h2 = (rh + 1) / 2, x, y, i;
    unsigned char *g2 = (unsigned char *)pc__alloc_n(m, (size_t)w2, (size_t)h2);
    pc_point *pts = (pc_point *)pc__alloc_n(m, (size_t)r->n, sizeof *pts);
    pc__rough r2;
    pc_status st = PC_ERR_NOMEM;
    if (g2 && pts) {
        for (y = 0; y < h2; y++) {
            const unsigned char *a = r->gs + (size_t)(ry - r->y0 + 2 * y) * r->w + (rx - r->x0);
            const unsigned char *b = 2 * y + 1 < rh ? a + r->w : a;
            for (x = 0; x < w2; x++) {
                int x1 = 2 * x + 1 < rw ? 2 * x + 1 : 2 * x;
                g2[(size_t)y * w2 + x] = (unsigned char)((a[2 * x] + a[x1] + b[2 * x] + b[x1] + 2) >> 2);
            }
        }
        for (i = 0; i < r->n; i++) {
            pts[i].x = (r->pts[i].x - PC_RI(rx) - PC_RQ(1, 2)) / 2;
            pts[i].y = (r->pts[i].y - PC_RI(ry) - PC_RQ(1, 2)) / 2;
        }
        r2 = *r;
        r2.gs = g2; r2.w = w2; r2.h = h2; r2.x0 = 0; r2.y0 = 0;
        r2.line_w = r->line_w / 2;
        r2.pts = NULL;
        st = pc__gvf_stage(m, &r2, pts, r->n, 0, 0, w2, h2, p, band, u, v);
    }
    pc__free(m, pts);
    pc__free(m, g2);
    return st;
}

/* Bezier fit of the final boundary with the corners as breakpoints. */
static pc_status pc__fit_panel(pc__mem *m, pc_panel *out, const pc_point *pts, int n,
                               const pc__cornerset *cs, pc_real err_max)
{
    int *brk = NULL, i, nb = 0, nseg = 0;
    pc_bezier *segs = NULL;
    pc_real maxe = 0;
    pc_status st;
    if (cs->n) {
        brk = (int *)pc__alloc_n(m, (size_t)cs->n, sizeof *brk);
        if (!brk) return PC_ERR_NOMEM;
        for (i = 0; i < cs->n; i++) brk[nb++] = cs->c[i].i;
    }
    { pc_allocator ma = pc__mem_view(m);
      st = pc_bezier_fit(pts, n, brk, nb, err_max, &ma, &segs, &nseg, &maxe); }
    pc__free(m, brk);
    if (st != PC_OK) return st;
    /* segs was counted in m; the panel's copy is a plain allocation */
    out->segments = (pc_bezier *)pc__alloc_out(m, (size_t)nseg, sizeof *segs);
    if (out->segments) memcpy(out->segments, segs, (size_t)nseg * sizeof *segs);
    pc__free(m, segs);
    if (!out->segments) return PC_ERR_NOMEM;
    out->n_segments = nseg;
    out->diag.bezier_segments = nseg;
    out->diag.bezier_max_error = maxe;
    return PC_OK;
}

/* Stage 4 (beyond the paper): each point of z to the stroke's centre (line
   mode) or the step edge (fill mode); line mode then drops lone spikes. */
static pc_status pc__refine_stage(pc__mem *m, const pc__img *im, pc_real line_w, pc_point *pts, int n,
                                  const pc_parallel *par, int *refined)
{
    pc_point *tmp = (pc_point *)pc__alloc_n(m, (size_t)n, sizeof *tmp);
    if (!tmp) return PC_ERR_NOMEM;
    *refined = pc__refine_points(im, pts, n, line_w, PC_RI(pc_r_round(line_w) + 2), tmp, par);
    if (im->kind == PC_EDGE_LINE) { pc__refine_despike(pts, n); pc__refine_debump(pts, n, line_w); }
    pc__free(m, tmp);
    return PC_OK;
}

/* Stage 5: notches cut across (line mode's rings, a cut piece's snips),
   closed darts spliced in, then corners and open darts (Sec. 2, steps 1-7),
   then the notches' positions on the final z. */
static pc_status pc__dart_stage(pc__mem *m, const pc__img *im, pc_real line_w, const pc_extract_params *p,
                                pc_point **pts, int *n, pc__cornerset *cs, pc_notch *notch, int *n_notch)
{
    pc_status st;
    {
        int lmax = p->px_per_mm > 0 ? pc_r_round(PC__MUL(p->px_per_mm, PC_RI(14)))
                                    : pc_r_round(PC__MUL(line_w, PC_RI(28)));
        /* a cut piece's snips: mouths up to 8 mm (24 px without a scale) */
        pc_real snip = p->px_per_mm > 0 ? PC__MUL(p->px_per_mm, PC_RI(8)) : PC_RI(24);
        if (lmax < 30) lmax = 30;
        if (im->kind == PC_EDGE_FILL) lmax = 3 * pc_r_round(snip);
        st = pc__cut_notches(m, im, pts, n, lmax, im->kind == PC_EDGE_FILL ? snip : line_w);
        if (st != PC_OK) return st;
    }
    if (!p->no_darts) {
        int nclosed = 0, pass;
        for (pass = 0; pass < 4; pass++) {   /* one closed dart per pass, legs fitted on the ink */
            st = pc__closed_darts(m, im, pts, n, line_w, p, &nclosed);
            if (st != PC_OK) return st;
            if (!nclosed) break;
        }
    }
    if ((st = pc__progress(p, PC_STAGE_DARTS, 0, 1)) != PC_OK) return st;
    {
        pc_real round_r = im->kind == PC_EDGE_LINE ? PC_RI(pc_r_round(line_w) + 1) : PC_RI(PC__FILL_OPEN);
        st = pc__corners_and_darts(m, pts, n, im, line_w, round_r, p, cs);
        if (st != PC_OK) return st;
    }
    st = pc__find_notches(m, im, *pts, *n, line_w, notch, PC__MAX_NOTCHES, n_notch);
    if (st != PC_OK || im->kind != PC_EDGE_FILL) return st;
    return pc__fill_unprint(m, im, *pts, *n, cs, notch, *n_notch, p->px_per_mm);
}

/* The darts of a corner set: each dart's apex, and the nearest corners
   either side as its leg ends (a plain allocation of m's allocator). */
static pc_status pc__darts_of_corners(pc__mem *m, const pc__cornerset *cs, pc_dart **darts, int *n_darts)
{
    int nd = 0, i;
    *darts = NULL; *n_darts = 0;
    for (i = 0; i < cs->n; i++) nd += cs->c[i].dart;
    if (!nd) return PC_OK;
    *darts = (pc_dart *)pc__alloc_out(m, (size_t)nd, sizeof **darts);
    if (!*darts) return PC_ERR_NOMEM;
    for (i = 0; i < cs->n; i++) {
        const pc__corner *pv = &cs->c[(i - 1 + cs->n) % cs->n], *nx = &cs->c[(i + 1) % cs->n];
        pc_dart *d = &(*darts)[*n_darts];
        if (!cs->c[i].dart) continue;
        d->apex = cs->c[i].at;
        d->legs[0] = cs->n > 1 ? pv->at : cs->c[i].at;
        d->legs[1] = cs->n > 1 ? nx->at : cs->c[i].at;
        (*n_darts)++;
    }
    return PC_OK;
}

/* The whole job; planes: pc_find_panels's planes of the image, or NULL. */
static pc_status pc__extract(const pc_image *img, pc_point click, const pc_extract_params *params,
                             const pc_allocator *a, pc_panel *out, const pc__sheet_planes *planes)
{
    pc_extract_params p;
    pc__mem m;
    pc__rough r;
    pc_status st;
    unsigned char *greybuf = NULL;
    const unsigned char *grey;
    int gstride, W, H, rx, ry, rw, rh, half;
    pc_real *u = NULL, *v = NULL;
    pc_contour c;
    pc__cornerset cs;
    pc__img im;
    pc__band band;
    pc_notch notch[PC__MAX_NOTCHES];
    int n_notch = 0;

    if (!out) return PC_ERR_ARG;
    memset(out, 0, sizeof *out);
    memset(&band, 0, sizeof band);
    memset(&r, 0, sizeof r);
    memset(&cs, 0, sizeof cs);
    memset(&c, 0, sizeof c);
    st = pc_image_check(img);
    if (st != PC_OK) return st;
    st = pc__params_resolve(params, &p);
    if (st != PC_OK) return st;
#ifndef PANELCUT_FIXED
    if (click.x != click.x || click.y != click.y) return PC_ERR_ARG;
#endif
    W = img->width; H = img->height;
    if (!(click.x >= PC_RQ(-1, 2)) || !(click.y >= PC_RQ(-1, 2)) ||
        !(click.x < PC_RI(W) - PC_RQ(1, 2)) || !(click.y < PC_RI(H) - PC_RQ(1, 2)))
        return PC_ERR_OUTSIDE;
    m = pc__mem_make(a, p.max_memory);
    out->alloc = m.a;
    out->click = click;
    if (planes) { grey = planes->grey; gstride = W; }
    else if (img->channels == 1) { grey = img->data; gstride = img->stride; }
    else {
        greybuf = (unsigned char *)pc__alloc_n(&m, (size_t)W, (size_t)H);
        if (!greybuf) { st = PC_ERR_NOMEM; goto fail; }
        st = pc_grey(img, greybuf, W);
        if (st != PC_OK) goto fail;
        grey = greybuf; gstride = W;
    }

    /* Stage 1: rough boundary */
    if ((st = pc__progress(&p, PC_STAGE_ROUGH, 0, 1)) != PC_OK) goto fail;
    st = pc__rough_find_any(&m, grey, gstride, W, H, planes, click, &p, &r);
    if (st != PC_OK) goto fail;
    pc__rough_diag(&r, &out->diag);

    /* Stage 2: GVF over a band of the panel's region (at half resolution
       for a wide line; a region under 64 px has too few cells to gain) */
    if ((st = pc__progress(&p, PC_STAGE_GVF, 0, 1)) != PC_OK) goto fail;
    rx = out->diag.region_x; ry = out->diag.region_y; rw = out->diag.region_w; rh = out->diag.region_h;
    half = r.kind == PC_EDGE_LINE && pc_r_round(r.line_w) >= PC__HALF_LW && rw >= 64 && rh >= 64;
    st = half ? pc__gvf_half(&m, &r, rx, ry, rw, rh, &p, &band, &u, &v)
              : pc__gvf_stage(&m, &r, r.pts, r.n, rx, ry, rw, rh, &p, &band, &u, &v);
    if (st != PC_OK) goto fail;
    out->diag.gvf_iterations = p.gvf_iterations;

    /* Stage 3: snake */
    if ((st = pc__progress(&p, PC_STAGE_SNAKE, 0, 1)) != PC_OK) goto fail;
    c.pts = r.pts; c.n = r.n; c.alloc = m.a; r.pts = NULL;
    {
        pc_snake_params sp;
        memset(&sp, 0, sizeof sp);
        sp.alpha = p.snake_alpha; sp.beta = p.snake_beta; sp.gamma = p.snake_gamma;
        sp.iterations = p.snake_iterations; sp.tolerance = p.snake_tolerance;
        st = pc__snake_run(&m, &c, u, v, half ? (rw + 1) / 2 : rw, half ? (rh + 1) / 2 : rh, rx, ry, &sp,
                           &out->diag.snake_iterations, &out->diag.snake_motion, &band, half);
        if (st != PC_OK) goto fail;
    }
    pc__free(&m, v); v = NULL;
    pc__free(&m, u); u = NULL;
    pc__band_free(&m, &band);

    /* Stage 4: sub-pixel refinement */
    if ((st = pc__progress(&p, PC_STAGE_REFINE, 0, 1)) != PC_OK) goto fail;
    im.g = r.gs; im.w = r.w; im.h = r.h; im.stride = r.w; im.x0 = r.x0; im.y0 = r.y0;
    im.paper = r.paper; im.ink = r.ink; im.kind = r.kind;
    st = pc__refine_stage(&m, &im, r.line_w, c.pts, c.n, &p.parallel, &out->diag.refine_points);
    if (st != PC_OK) goto fail;

    /* Stage 5: notches, closed darts, corners and darts */
    st = pc__dart_stage(&m, &im, r.line_w, &p, &c.pts, &c.n, &cs, notch, &n_notch);
    if (st != PC_OK) goto fail;

    /* Stage 6: Bezier fit */
    if ((st = pc__progress(&p, PC_STAGE_BEZIER, 0, 1)) != PC_OK) goto fail;
    st = pc__fit_panel(&m, out, c.pts, c.n, &cs, p.err_max);
    if (st != PC_OK) goto fail;
    st = pc__darts_of_corners(&m, &cs, &out->darts, &out->n_darts);
    if (st != PC_OK) goto fail;
    if (n_notch) {
        out->notches = (pc_notch *)pc__alloc_out(&m, (size_t)n_notch, sizeof *out->notches);
        if (!out->notches) { st = PC_ERR_NOMEM; goto fail; }
        memcpy(out->notches, notch, (size_t)n_notch * sizeof *notch);
        out->n_notches = n_notch;
    }
    out->boundary = (pc_point *)pc__alloc_out(&m, (size_t)c.n, sizeof *out->boundary);
    if (!out->boundary) { st = PC_ERR_NOMEM; goto fail; }
    memcpy(out->boundary, c.pts, (size_t)c.n * sizeof *c.pts);
    out->n_boundary = c.n;
    pc__free(&m, c.pts); c.pts = NULL;
    out->area = pc_bezier_chain_area(out->segments, out->n_segments);
    out->perimeter = pc_bezier_chain_length(out->segments, out->n_segments);
    out->diag.dart_candidates = cs.n;
    pc__free(&m, cs.c);
    pc__rough_free(&m, &r);
    pc__free(&m, greybuf);
    out->diag.peak_memory = m.peak;
    return PC_OK;
fail:
    pc__free(&m, cs.c);
    pc__free(&m, c.pts);
    pc__free(&m, v);
    pc__free(&m, u);
    pc__band_free(&m, &band);
    pc__rough_free(&m, &r);
    pc__free(&m, greybuf);
    pc_panel_free(out);
    memset(out, 0, sizeof *out);
    return st;
}

PCDEF pc_status pc_extract_panel(const pc_image *img, pc_point click,
                                 const pc_extract_params *params, const pc_allocator *a,
                                 pc_panel *out)
{
    return pc__extract(img, click, params, a, out, NULL);
}

/* ---- the later stages as public calls ------------------------------------
   Each builds what the whole job keeps from its rough stage (the sigma-1
   grey of a window, the edge kind and levels) from the grey image and the
   rough stage's pc_extract_diag, then runs the whole job's own code. */

/* The levels a later stage reads, checked. */
static pc_status pc__levels_ok(const pc_extract_diag *d)
{
    if (!d) return PC_ERR_ARG;
    if (d->edge_used != PC_EDGE_LINE && d->edge_used != PC_EDGE_FILL) return PC_ERR_RANGE;
    if (!(d->line_width > 0) || d->line_width > PC_RI(255)) return PC_ERR_RANGE;
    if (d->ink_level < 0 || d->paper_level > 255 || d->ink_level >= d->paper_level) return PC_ERR_RANGE;
    return PC_OK;
}

/* The sigma-1 grey of the box (x0, y0)-(x1, y1) grown by margin, inside the
   image, as the rough stage keeps it: its pixels farther than the kernel's
   reach from a cut edge of the window are the whole job's. */
static pc_status pc__stage_window(pc__mem *m, const unsigned char *grey, int W, int H, int stride,
                                  const pc_extract_diag *d, int x0, int y0, int x1, int y1, int margin,
                                  pc__img *im, unsigned char **buf)
{
    pc_status st;
    int w, h;
    *buf = NULL;
    x0 = x0 - margin < 0 ? 0 : x0 - margin; y0 = y0 - margin < 0 ? 0 : y0 - margin;
    x1 = x1 + margin > W - 1 ? W - 1 : x1 + margin; y1 = y1 + margin > H - 1 ? H - 1 : y1 + margin;
    if (x1 < x0 || y1 < y0) return PC_ERR_OUTSIDE;
    w = x1 - x0 + 1; h = y1 - y0 + 1;
    *buf = (unsigned char *)pc__alloc_n(m, (size_t)w, (size_t)h);
    if (!*buf) return PC_ERR_NOMEM;
    { pc_allocator ma = pc__mem_view(m);
      st = pc_gaussian_u8(grey + (size_t)y0 * stride + x0, w, h, stride, *buf, w, PC_RI(1), &ma); }
    if (st != PC_OK) { pc__free(m, *buf); *buf = NULL; return st; }
    im->g = *buf; im->w = w; im->h = h; im->stride = w; im->x0 = x0; im->y0 = y0;
    im->paper = d->paper_level; im->ink = d->ink_level; im->kind = d->edge_used;
    return PC_OK;
}

/* The contour's points checked, and their box (pixels, may lie outside). */
static pc_status pc__contour_box(const pc_contour *z, int *box)
{
    int i;
    if (!z || !z->pts) return PC_ERR_ARG;
    if (z->n < 3 || z->n > (1 << 20)) return PC_ERR_SIZE;
    for (i = 0; i < z->n; i++) {
        int x, y;
#ifndef PANELCUT_FIXED
        if (!(z->pts[i].x > -PC_RI(PC_MAX_SIDE) && z->pts[i].x < PC_RI(PC_MAX_SIDE) &&
              z->pts[i].y > -PC_RI(PC_MAX_SIDE) && z->pts[i].y < PC_RI(PC_MAX_SIDE))) return PC_ERR_ARG;
#endif
        x = pc_r_floor(z->pts[i].x); y = pc_r_floor(z->pts[i].y);
        if (i == 0 || x < box[0]) box[0] = x;
        if (i == 0 || y < box[1]) box[1] = y;
        if (i == 0 || x + 1 > box[2]) box[2] = x + 1;
        if (i == 0 || y + 1 > box[3]) box[3] = y + 1;
    }
    return PC_OK;
}

PCDEF pc_status pc_contour_make(const pc_point *pts, int n, const pc_allocator *a, pc_contour *out)
{
    pc__mem m;
    if (!out) return PC_ERR_ARG;
    memset(out, 0, sizeof *out);
    if (!pts) return PC_ERR_ARG;
    if (n < 1 || n > (1 << 24)) return PC_ERR_SIZE;
    m = pc__mem_make(a, 0);
    out->pts = (pc_point *)pc__alloc_n(&m, (size_t)n, sizeof *pts);
    if (!out->pts) return PC_ERR_NOMEM;
    memcpy(out->pts, pts, (size_t)n * sizeof *pts);
    out->n = n;
    out->alloc = m.a;
    return PC_OK;
}

PCDEF pc_status pc_edge_map(const unsigned char *grey, int w, int h, int stride, const pc_extract_diag *rough,
                            int rx, int ry, int rw, int rh, const pc_allocator *a, pc_real *f)
{
    pc__mem m;
    pc__rough r;
    pc__band bd;
    pc__img im;
    unsigned char *buf = NULL;
    pc_status st;
    int y;
    if (!grey || !f) return PC_ERR_ARG;
    if (!pc__plane_ok(w, h, stride)) return PC_ERR_SIZE;
    if ((st = pc__levels_ok(rough)) != PC_OK) return st;
    if (rw < 2 || rh < 2 || rx < 0 || ry < 0 || rx > w - rw || ry > h - rh) return PC_ERR_RANGE;
    m = pc__mem_make(a, 0);
    memset(&bd, 0, sizeof bd);
    st = pc__stage_window(&m, grey, w, h, stride, rough, rx, ry, rx + rw - 1, ry + rh - 1, PC__LEVEL_HALO,
                          &im, &buf);
    if (st != PC_OK) return st;
    /* the band as plain rows: f is rw x rh, row-major */
    bd.w = rw; bd.h = rh; bd.nspan = rh; bd.nd = (size_t)rw * rh;
    bd.row0 = (int32_t *)pc__alloc_n(&m, (size_t)rh + 1, sizeof *bd.row0);
    bd.sx = (int32_t *)pc__alloc_n(&m, 2 * (size_t)rh, sizeof *bd.sx);
    bd.soff = (int32_t *)pc__alloc_n(&m, (size_t)rh, sizeof *bd.soff);
    if (!bd.row0 || !bd.sx || !bd.soff) { st = PC_ERR_NOMEM; goto done; }
    for (y = 0; y <= rh; y++) bd.row0[y] = y;
    for (y = 0; y < rh; y++) { bd.sx[2 * y] = 0; bd.sx[2 * y + 1] = rw; bd.soff[y] = (int32_t)((size_t)y * rw); }
    memset(&r, 0, sizeof r);
    r.x0 = im.x0; r.y0 = im.y0; r.w = im.w; r.h = im.h; r.gs = buf;
    r.kind = rough->edge_used; r.paper = rough->paper_level; r.ink = rough->ink_level;
    r.line_w = rough->line_width;
    st = pc__edge_map(&m, &r, rx, ry, rw, rh, &bd, f);
done:
    pc__band_free(&m, &bd);
    pc__free(&m, buf);
    return st;
}

PCDEF pc_status pc_refine_boundary(const unsigned char *grey, int w, int h, int stride,
                                   const pc_extract_diag *rough, pc_contour *z, int *n_refined)
{
    pc__mem m;
    pc__img im;
    unsigned char *buf = NULL;
    int box[4], refined = 0;
    pc_status st;
    if (n_refined) *n_refined = 0;
    if (!grey) return PC_ERR_ARG;
    if (!pc__plane_ok(w, h, stride)) return PC_ERR_SIZE;
    if ((st = pc__levels_ok(rough)) != PC_OK) return st;
    if ((st = pc__contour_box(z, box)) != PC_OK) return st;
    m = pc__mem_make(&z->alloc, 0);
    st = pc__stage_window(&m, grey, w, h, stride, rough, box[0], box[1], box[2], box[3],
                          PC__ROUGH_MARGIN + PC__LEVEL_HALO, &im, &buf);
    if (st != PC_OK) return st;
    st = pc__refine_stage(&m, &im, rough->line_width, z->pts, z->n, NULL, &refined);
    pc__free(&m, buf);
    if (n_refined) *n_refined = refined;
    return st;
}

PCDEF void pc_dart_set_free(pc_dart_set *s)
{
    if (!s) return;
    if (s->breaks) s->alloc.free(s->alloc.user, s->breaks);
    if (s->darts) s->alloc.free(s->alloc.user, s->darts);
    if (s->notches) s->alloc.free(s->alloc.user, s->notches);
    memset(s, 0, sizeof *s);
}

PCDEF pc_status pc_find_darts(const unsigned char *grey, int w, int h, int stride,
                              const pc_extract_diag *rough, const pc_extract_params *params,
                              pc_contour *z, pc_dart_set *out)
{
    pc_extract_params p;
    pc__mem m;
    pc__img im;
    pc__cornerset cs;
    pc_notch notch[PC__MAX_NOTCHES];
    unsigned char *buf = NULL;
    int box[4], n_notch = 0, i;
    pc_status st;
    if (!out) return PC_ERR_ARG;
    memset(out, 0, sizeof *out);
    memset(&cs, 0, sizeof cs);
    if (!grey) return PC_ERR_ARG;
    if (!pc__plane_ok(w, h, stride)) return PC_ERR_SIZE;
    if ((st = pc__levels_ok(rough)) != PC_OK) return st;
    if ((st = pc__params_resolve(params, &p)) != PC_OK) return st;
    if ((st = pc__contour_box(z, box)) != PC_OK) return st;
    m = pc__mem_make(&z->alloc, p.max_memory);
    out->alloc = m.a;
    st = pc__stage_window(&m, grey, w, h, stride, rough, box[0], box[1], box[2], box[3],
                          PC__ROUGH_MARGIN + PC__LEVEL_HALO, &im, &buf);
    if (st != PC_OK) return st;
    st = pc__dart_stage(&m, &im, rough->line_width, &p, &z->pts, &z->n, &cs, notch, &n_notch);
    if (st == PC_OK) st = pc__darts_of_corners(&m, &cs, &out->darts, &out->n_darts);
    if (st == PC_OK && cs.n) {
        out->breaks = (int *)pc__alloc_out(&m, (size_t)cs.n, sizeof *out->breaks);
        if (!out->breaks) st = PC_ERR_NOMEM;
        else for (i = 0; i < cs.n; i++) out->breaks[i] = cs.c[i].i;
        out->n_breaks = out->breaks ? cs.n : 0;
    }
    if (st == PC_OK && n_notch) {
        out->notches = (pc_notch *)pc__alloc_out(&m, (size_t)n_notch, sizeof *out->notches);
        if (!out->notches) st = PC_ERR_NOMEM;
        else { memcpy(out->notches, notch, (size_t)n_notch * sizeof *notch); out->n_notches = n_notch; }
    }
    pc__free(&m, cs.c);
    pc__free(&m, buf);
    if (st != PC_OK) pc_dart_set_free(out);
    return st;
}

PCDEF pc_status pc_panel_sample(const pc_panel *panel, pc_real spacing, const pc_allocator *a,
                                pc_point **pts, int *n)
{
    if (pts) *pts = NULL;
    if (n) *n = 0;
    if (!panel || !pts || !n || !panel->segments || panel->n_segments < 1) return PC_ERR_ARG;
    return pc_bezier_sample(panel->segments, panel->n_segments, spacing, a, pts, n);
}

PCDEF pc_status pc_extract_workspace_size(int w, int h, const pc_extract_params *p, size_t *bytes)
{
    size_t px, per;
    (void)p;
    if (!bytes) return PC_ERR_ARG;
    *bytes = 0;
    if (w < 1 || h < 1 || w > PC_MAX_SIDE || h > PC_MAX_SIDE) return PC_ERR_SIZE;
    px = (size_t)w * h;
    /* grey copy 1 + window (gs 1, labels 1, stack 4, dist 2 for lines over
       41 px, trace 8) + region (f, u, v 12; GVF temporaries 20; blur 1+2)
       per pixel, plus contour work */
    per = 1 + 16 + 35;
    if (px > ((size_t)-1 - 65536) / per / 2) return PC_ERR_SIZE;
    *bytes = px * per + (size_t)(w + h) * 4096 + 65536;
    return PC_OK;
}
/* ==== PANEL-END */

/* ==== TRANSFORMS-BEGIN */
/* ==== transforms: section 3 of the paper. 3.1: the nonreflective
   similarity H_s = [h1 h2 tx; -h2 h1 ty; 0 0 1] from two tapes; 3.2: the
   affine H_a = [a1 a2 tx; a3 a4 ty; 0 0 1] from three pairs. Beyond it:
   least squares over N pairs, projective by normalised DLT, inverse,
   composition, panels mapped exactly (control points) or refitted, and the
   landmark warps. Arithmetic in pc__w (the Bezier section's wide real:
   float, or Q32.32 in the fixed build) on coordinates normalised to
   [-1, 1] (centroid, largest offset), so Q16.16 keeps its range. */

#define PC__TF_MAX_PAIRS 65536
#define PC__TF_MAX_WARP 1024
#define PC__TF_PSHIFT_MAX 14

#ifdef PANELCUT_FIXED
#define PC__TF_LN2 ((pc__w)2977044472LL) /* ln 2 in Q32.32 */
static pc__w pc__tf_sqrt(pc__w x)
{
    uint64_t u;
    int e = 0;
    if (x <= 0) return 0;
    u = (uint64_t)x;
    while (e < 32 && u < ((uint64_t)1 << 60)) { u <<= 2; e += 2; }
    return (pc__w)((uint64_t)pc__isqrt64(u) << ((32 - e) / 2));
}
/* natural log of x > 0: x = m 2^e, m in [1, 2), ln m = 2 atanh((m-1)/(m+1)) */
static pc__w pc__tf_log(pc__w x)
{
    pc__w m = x, z, z2, term, sum = 0;
    int e = 0, k;
    if (x <= 0) return 0;
    while (m >= 2 * PC__W_ONE) { m /= 2; e++; }
    while (m < PC__W_ONE) { m *= 2; e--; }
    z = pc__w_div(m - PC__W_ONE, m + PC__W_ONE);
    z2 = pc__w_mul(z, z);
    term = z;
    for (k = 1; k < 64 && term != 0; k += 2) { sum += term / k; term = pc__w_mul(term, z2); }
    return 2 * sum + (pc__w)e * PC__TF_LN2;
}
static int pc__tf_finite(pc_real v) { (void)v; return 1; }
#else
static pc__w pc__tf_sqrt(pc__w x) { return x > 0.0f ? sqrtf(x) : 0.0f; }
static pc__w pc__tf_log(pc__w x) { return x > 0.0f ? logf(x) : 0.0f; }
static int pc__tf_finite(pc_real v) { return v == v && v <= PC_REAL_MAX && v >= PC_REAL_MIN; }
#endif

static int pc__tf_pts_ok(const pc_point *p, int n)
{
    int i;
    for (i = 0; i < n; i++)
        if (!pc__tf_finite(p[i].x) || !pc__tf_finite(p[i].y)) return 0;
    return 1;
}

/* Normalisation of a point set: centre (mean) and the largest offset. */
typedef struct pc__tfnorm { pc__wp c; pc__w r; } pc__tfnorm;

static pc__tfnorm pc__tf_norm(const pc_point *p, int n)
{
    pc__tfnorm nm;
    int i;
#ifdef PANELCUT_FIXED
    int64_t sx = 0, sy = 0;
    for (i = 0; i < n; i++) { sx += p[i].x; sy += p[i].y; }
    nm.c.x = (sx / n) * 65536 + ((sx % n) * 65536) / n;
    nm.c.y = (sy / n) * 65536 + ((sy % n) * 65536) / n;
#else
    pc__w sx = 0, sy = 0;
    for (i = 0; i < n; i++) { sx += p[i].x; sy += p[i].y; }
    nm.c.x = sx / (pc__w)n;
    nm.c.y = sy / (pc__w)n;
#endif
    nm.r = 0;
    for (i = 0; i < n; i++) {
        pc__w dx = pc__w_abs(pc__w_r(p[i].x) - nm.c.x), dy = pc__w_abs(pc__w_r(p[i].y) - nm.c.y);
        if (dx > nm.r) nm.r = dx;
        if (dy > nm.r) nm.r = dy;
    }
    return nm;
}

static pc__wp pc__tf_nrm(const pc__tfnorm *nm, pc_point p)
{
    return pc__wp_make(pc__w_div(pc__w_r(p.x) - nm->c.x, nm->r), pc__w_div(pc__w_r(p.y) - nm->c.y, nm->r));
}

/* Gaussian elimination with partial pivoting: A (n x n, row-major) x = B
   (n x nrhs, row-major), in place (the solution replaces B). -1 singular. */
static int pc__tf_gauss(pc__w *A, pc__w *B, int n, int nrhs)
{
    int c, r, k, p;
    pc__w mx = 0, tol;
    for (k = 0; k < n * n; k++) if (pc__w_abs(A[k]) > mx) mx = pc__w_abs(A[k]);
    if (mx == 0) return -1;
    tol = pc__w_ldexp(mx, -22);
    for (c = 0; c < n; c++) {
        p = c;
        for (r = c + 1; r < n; r++) if (pc__w_abs(A[r * n + c]) > pc__w_abs(A[p * n + c])) p = r;
        if (pc__w_abs(A[p * n + c]) <= tol) return -1;
        if (p != c) {
            for (k = 0; k < n; k++) { pc__w t = A[c * n + k]; A[c * n + k] = A[p * n + k]; A[p * n + k] = t; }
            for (k = 0; k < nrhs; k++) { pc__w t = B[c * nrhs + k]; B[c * nrhs + k] = B[p * nrhs + k]; B[p * nrhs + k] = t; }
        }
        for (r = c + 1; r < n; r++) {
            pc__w f = pc__w_div(A[r * n + c], A[c * n + c]);
            if (f == 0) continue;
            for (k = c; k < n; k++) A[r * n + k] -= pc__w_mul(f, A[c * n + k]);
            for (k = 0; k < nrhs; k++) B[r * nrhs + k] -= pc__w_mul(f, B[c * nrhs + k]);
        }
    }
    for (c = n - 1; c >= 0; c--)
        for (k = 0; k < nrhs; k++) {
            pc__w s = B[c * nrhs + k];
            for (r = c + 1; r < n; r++) s -= pc__w_mul(A[c * n + r], B[r * nrhs + k]);
            B[c * nrhs + k] = pc__w_div(s, A[c * n + c]);
        }
    return 0;
}

/* 3x3 product C = A B (C may not alias). */
static void pc__tf_mul3(const pc__w *A, const pc__w *B, pc__w *C)
{
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            C[i * 3 + j] = pc__w_mul(A[i * 3], B[j]) + pc__w_mul(A[i * 3 + 1], B[3 + j]) +
                           pc__w_mul(A[i * 3 + 2], B[6 + j]);
}

static void pc__tf_scale_max(pc__w *M, pc__w target)
{
    pc__w mx = 0;
    int k;
    for (k = 0; k < 9; k++) if (pc__w_abs(M[k]) > mx) mx = pc__w_abs(M[k]);
    if (mx == 0) return;
    for (k = 0; k < 9; k++) M[k] = pc__w_mul(pc__w_div(M[k], mx), target);
}

/* The matrix of t in units of 2^s px (wide). Projective ones are scaled so
   that the largest entry is 1. */
static void pc__tf_units(const pc_transform *t, int s, pc__w *M)
{
    int k, d = s - t->shift;
    for (k = 0; k < 9; k++) M[k] = pc__w_r(t->m[k]);
    if (t->kind == PC_TRANSFORM_PROJECTIVE) pc__tf_scale_max(M, PC__W_ONE);
    if (d != 0) {
        M[2] = pc__w_ldexp(M[2], -d); M[5] = pc__w_ldexp(M[5], -d);
        M[6] = pc__w_ldexp(M[6], d); M[7] = pc__w_ldexp(M[7], d);
    }
}

/* Rounds M (units of 2^s px) into out. */
static void pc__tf_store(pc__w *M, int s, pc_transform_kind kind, pc_transform *out)
{
    int k;
    if (kind == PC_TRANSFORM_PROJECTIVE) {
#ifdef PANELCUT_FIXED
        pc__tf_scale_max(M, (pc__w)4096 * PC__W_ONE);
#else
        pc__w mx = 0;
        for (k = 0; k < 9; k++) if (pc__w_abs(M[k]) > mx) mx = pc__w_abs(M[k]);
        if (pc__w_abs(M[8]) > mx * 1e-6f) { pc__w d = M[8]; for (k = 0; k < 9; k++) M[k] /= d; }
        else pc__tf_scale_max(M, PC__W_ONE);
#endif
    }
    for (k = 0; k < 9; k++) out->m[k] = pc__w_to_r(M[k]);
    out->shift = kind == PC_TRANSFORM_PROJECTIVE ? s : 0;
    out->kind = kind;
    if (kind != PC_TRANSFORM_PROJECTIVE) {
        out->m[6] = out->m[7] = 0;
        out->m[8] = PC_REAL_ONE;
    }
    if (kind == PC_TRANSFORM_SIMILARITY) { out->m[3] = -out->m[1]; out->m[4] = out->m[0]; }
}

/* Shift for a projective fit: 2^s about the data's extent (fixed build). */
static int pc__tf_pshift(const pc_point *a, const pc_point *b, int n)
{
#ifdef PANELCUT_FIXED
    int32_t mx = PC_RI(1);
    int i, s = 0;
    for (i = 0; i < n; i++) {
        int32_t v[4];
        int k;
        v[0] = pc_r_abs(a[i].x); v[1] = pc_r_abs(a[i].y); v[2] = pc_r_abs(b[i].x); v[3] = pc_r_abs(b[i].y);
        for (k = 0; k < 4; k++) if (v[k] > mx) mx = v[k];
    }
    while (s < PC__TF_PSHIFT_MAX && ((int64_t)PC_RI(1) << s) < mx) s++;
    return s;
#else
    (void)a; (void)b; (void)n;
    return 0;
#endif
}

static pc__wp pc__tf_apply_w(const pc_transform *t, pc__wp p)
{
    pc__w M[9], w;
    int k;
    pc__wp q;
    for (k = 0; k < 9; k++) M[k] = pc__w_r(t->m[k]);
    if (t->kind != PC_TRANSFORM_PROJECTIVE) {
        q.x = pc__w_mul(M[0], p.x) + pc__w_mul(M[1], p.y) + M[2];
        q.y = pc__w_mul(M[3], p.x) + pc__w_mul(M[4], p.y) + M[5];
        return q;
    }
    if (t->shift) { p.x = pc__w_ldexp(p.x, -t->shift); p.y = pc__w_ldexp(p.y, -t->shift); }
    w = pc__w_mul(M[6], p.x) + pc__w_mul(M[7], p.y) + M[8];
    q.x = pc__w_div(pc__w_mul(M[0], p.x) + pc__w_mul(M[1], p.y) + M[2], w);
    q.y = pc__w_div(pc__w_mul(M[3], p.x) + pc__w_mul(M[4], p.y) + M[5], w);
    if (t->shift) { q.x = pc__w_ldexp(q.x, t->shift); q.y = pc__w_ldexp(q.y, t->shift); }
    return q;
}

PCDEF pc_point pc_transform_apply(const pc_transform *t, pc_point p)
{
    pc__wp q;
    if (!t) return p;
    q = pc__tf_apply_w(t, pc__wp_of(p));
    return pc_point_make(pc__w_to_r(q.x), pc__w_to_r(q.y));
}

PCDEF pc_transform pc_transform_identity(void)
{
    pc_transform t;
    memset(&t, 0, sizeof t);
    t.m[0] = t.m[4] = t.m[8] = PC_REAL_ONE;
    t.kind = PC_TRANSFORM_SIMILARITY;
    return t;
}

/* sqrt(mean |t(src) - dst|^2) */
static pc_real pc__tf_rms(const pc_transform *t, const pc_point *src, const pc_point *dst, int n)
{
    int i;
#ifdef PANELCUT_FIXED
    uint64_t acc = 0;
    for (i = 0; i < n; i++) {
        pc__wp q = pc__tf_apply_w(t, pc__wp_of(src[i]));
        pc__w dx = q.x - pc__w_r(dst[i].x), dy = q.y - pc__w_r(dst[i].y);
        uint64_t d2 = (uint64_t)pc__w_mul(dx, dx) + (uint64_t)pc__w_mul(dy, dy);
        acc = acc + d2 < acc ? UINT64_MAX : acc + d2;
    }
    acc /= (uint64_t)n;
    if (acc > (uint64_t)INT64_MAX) acc = (uint64_t)INT64_MAX;
    return pc__w_to_r(pc__tf_sqrt((pc__w)acc));
#else
    pc__w acc = 0;
    for (i = 0; i < n; i++) {
        pc__wp q = pc__tf_apply_w(t, pc__wp_of(src[i]));
        pc__w dx = q.x - dst[i].x, dy = q.y - dst[i].y;
        acc += dx * dx + dy * dy;
    }
    return pc__tf_sqrt(acc / (pc__w)n);
#endif
}

static pc_status pc__tf_args(const pc_point *src, const pc_point *dst, int n, int need, const void *out)
{
    if (!src || !dst || !out || n < need) return PC_ERR_ARG;
    if (n > PC__TF_MAX_PAIRS) return PC_ERR_SIZE;
    if (!pc__tf_pts_ok(src, n) || !pc__tf_pts_ok(dst, n)) return PC_ERR_ARG;
    return PC_OK;
}

/* 2x2 scatter of normalised points: returns 1 when they are collinear */
static int pc__tf_collinear(const pc_point *p, int n, const pc__tfnorm *nm)
{
    pc__w sxx = 0, sxy = 0, syy = 0, det, tr;
    int i;
    for (i = 0; i < n; i++) {
        pc__wp u = pc__tf_nrm(nm, p[i]);
        sxx += pc__w_mul(u.x, u.x); sxy += pc__w_mul(u.x, u.y); syy += pc__w_mul(u.y, u.y);
    }
    det = pc__w_mul(sxx, syy) - pc__w_mul(sxy, sxy);
    tr = sxx + syy;
    return det <= pc__w_ldexp(pc__w_mul(tr, tr), -20);
}

/* Pixel matrix from a normalised linear part A (2x2) between norms ns, nd:
   q = cd + (rd / rs) A (p - cs). */
static void pc__tf_denorm_affine(const pc__w *A, const pc__tfnorm *ns, const pc__tfnorm *nd, pc__w *M)
{
    pc__w k = pc__w_div(nd->r, ns->r);
    M[0] = pc__w_mul(A[0], k); M[1] = pc__w_mul(A[1], k);
    M[3] = pc__w_mul(A[2], k); M[4] = pc__w_mul(A[3], k);
    M[2] = nd->c.x - pc__w_mul(M[0], ns->c.x) - pc__w_mul(M[1], ns->c.y);
    M[5] = nd->c.y - pc__w_mul(M[3], ns->c.x) - pc__w_mul(M[4], ns->c.y);
    M[6] = M[7] = 0;
    M[8] = PC__W_ONE;
}

PCDEF pc_status pc_transform_fit_similarity(const pc_point *src, const pc_point *dst, int n,
                                            pc_transform *out, pc_real *rms)
{
    pc__tfnorm ns, nd;
    pc__w sa = 0, sc = 0, ss = 0, A[4], M[9];
    int i;
    pc_status st = pc__tf_args(src, dst, n, 2, out);
    if (rms) *rms = 0;
    if (st != PC_OK) return st;
    ns = pc__tf_norm(src, n);
    nd = pc__tf_norm(dst, n);
    if (ns.r == 0 || nd.r == 0) return PC_ERR_DEGENERATE;
    for (i = 0; i < n; i++) {
        pc__wp u = pc__tf_nrm(&ns, src[i]), v = pc__tf_nrm(&nd, dst[i]);
        sa += pc__w_mul(u.x, u.x) + pc__w_mul(u.y, u.y);
        sc += pc__w_mul(u.x, v.x) + pc__w_mul(u.y, v.y);
        ss += pc__w_mul(u.x, v.y) - pc__w_mul(u.y, v.x);
    }
    if (sa == 0) return PC_ERR_DEGENERATE;
    A[0] = pc__w_div(sc, sa); A[1] = -pc__w_div(ss, sa);
    A[2] = -A[1]; A[3] = A[0];
    if (A[0] == 0 && A[1] == 0) return PC_ERR_DEGENERATE;
    pc__tf_denorm_affine(A, &ns, &nd, M);
    pc__tf_store(M, 0, PC_TRANSFORM_SIMILARITY, out);
    if (rms) *rms = pc__tf_rms(out, src, dst, n);
    return PC_OK;
}

PCDEF pc_status pc_transform_similarity_2pt(pc_point sp1, pc_point ep1, pc_point sp2, pc_point ep2,
                                            pc_transform *out)
{
    pc_point s[2], d[2];
    s[0] = sp1; s[1] = ep1; d[0] = sp2; d[1] = ep2;
    return pc_transform_fit_similarity(s, d, 2, out, NULL);
}

static int pc__tf_reflects_affine(const pc_transform *t)
{
    return pc__w_mul(pc__w_r(t->m[0]), pc__w_r(t->m[4])) - pc__w_mul(pc__w_r(t->m[1]), pc__w_r(t->m[3])) < 0;
}

PCDEF pc_status pc_transform_fit_affine(const pc_point *src, const pc_point *dst, int n,
                                        pc_transform *out, pc_real *rms, int *reflects)
{
    pc__tfnorm ns, nd;
    pc__w sxx = 0, sxy = 0, syy = 0, sxu = 0, syu = 0, sxv = 0, syv = 0, det, A[4], M[9];
    int i;
    pc_status st = pc__tf_args(src, dst, n, 3, out);
    if (rms) *rms = 0;
    if (reflects) *reflects = 0;
    if (st != PC_OK) return st;
    ns = pc__tf_norm(src, n);
    nd = pc__tf_norm(dst, n);
    if (ns.r == 0 || nd.r == 0) return PC_ERR_DEGENERATE;
    if (pc__tf_collinear(src, n, &ns) || pc__tf_collinear(dst, n, &nd)) return PC_ERR_DEGENERATE;
    for (i = 0; i < n; i++) {
        pc__wp u = pc__tf_nrm(&ns, src[i]), v = pc__tf_nrm(&nd, dst[i]);
        sxx += pc__w_mul(u.x, u.x); sxy += pc__w_mul(u.x, u.y); syy += pc__w_mul(u.y, u.y);
        sxu += pc__w_mul(u.x, v.x); syu += pc__w_mul(u.y, v.x);
        sxv += pc__w_mul(u.x, v.y); syv += pc__w_mul(u.y, v.y);
    }
    det = pc__w_mul(sxx, syy) - pc__w_mul(sxy, sxy);
    if (det == 0) return PC_ERR_SINGULAR;
    A[0] = pc__w_div(pc__w_mul(syy, sxu) - pc__w_mul(sxy, syu), det);
    A[1] = pc__w_div(pc__w_mul(sxx, syu) - pc__w_mul(sxy, sxu), det);
    A[2] = pc__w_div(pc__w_mul(syy, sxv) - pc__w_mul(sxy, syv), det);
    A[3] = pc__w_div(pc__w_mul(sxx, syv) - pc__w_mul(sxy, sxv), det);
    pc__tf_denorm_affine(A, &ns, &nd, M);
    pc__tf_store(M, 0, PC_TRANSFORM_AFFINE, out);
    if (reflects) *reflects = pc__tf_reflects_affine(out);
    if (rms) *rms = pc__tf_rms(out, src, dst, n);
    return PC_OK;
}

PCDEF pc_status pc_transform_affine_3pt(const pc_point src[3], const pc_point dst[3],
                                        pc_transform *out, int *reflects)
{
    return pc_transform_fit_affine(src, dst, 3, out, NULL, reflects);
}

/* 1 when the three points are (nearly) collinear, relative to their spread */
static int pc__tf_tri_flat(pc_point a, pc_point b, pc_point c)
{
    pc_point p[3];
    pc__tfnorm nm;
    p[0] = a; p[1] = b; p[2] = c;
    nm = pc__tf_norm(p, 3);
    return nm.r == 0 || pc__tf_collinear(p, 3, &nm);
}

/* orientation of projective t at point p: sign of det(H) / w(p)^3 */
static int pc__tf_reflects_at(const pc_transform *t, pc_point p)
{
    pc__w M[9], det, w;
    pc__wp u;
    if (t->kind != PC_TRANSFORM_PROJECTIVE) return pc__tf_reflects_affine(t);
    pc__tf_units(t, t->shift, M);
    det = pc__w_mul(M[0], pc__w_mul(M[4], M[8]) - pc__w_mul(M[5], M[7])) -
          pc__w_mul(M[1], pc__w_mul(M[3], M[8]) - pc__w_mul(M[5], M[6])) +
          pc__w_mul(M[2], pc__w_mul(M[3], M[7]) - pc__w_mul(M[4], M[6]));
    u = pc__wp_of(p);
    u.x = pc__w_ldexp(u.x, -t->shift); u.y = pc__w_ldexp(u.y, -t->shift);
    w = pc__w_mul(M[6], u.x) + pc__w_mul(M[7], u.y) + M[8];
    return (det < 0) != (w < 0);
}

PCDEF pc_status pc_transform_fit_projective(const pc_point *src, const pc_point *dst, int n,
                                            pc_transform *out, pc_real *rms, int *reflects)
{
    pc__tfnorm ns, nd;
    pc__w N[64], b[8], Hn[9], Ts[9], Tdi[9], T1[9], H[9];
    int i, j, k, s;
    pc_status st = pc__tf_args(src, dst, n, 4, out);
    if (rms) *rms = 0;
    if (reflects) *reflects = 0;
    if (st != PC_OK) return st;
    ns = pc__tf_norm(src, n);
    nd = pc__tf_norm(dst, n);
    if (ns.r == 0 || nd.r == 0) return PC_ERR_DEGENERATE;
    if (n == 4) {
        for (i = 0; i < 4; i++) {
            int a0 = (i + 1) % 4, a1 = (i + 2) % 4, a2 = (i + 3) % 4;
            if (pc__tf_tri_flat(src[a0], src[a1], src[a2]) || pc__tf_tri_flat(dst[a0], dst[a1], dst[a2]))
                return PC_ERR_DEGENERATE;
        }
    } else if (pc__tf_collinear(src, n, &ns) || pc__tf_collinear(dst, n, &nd)) return PC_ERR_DEGENERATE;
    for (k = 0; k < 64; k++) N[k] = 0;
    for (k = 0; k < 8; k++) b[k] = 0;
    for (i = 0; i < n; i++) {
        pc__wp u = pc__tf_nrm(&ns, src[i]), v = pc__tf_nrm(&nd, dst[i]);
        pc__w r[2][8], rb[2];
        int q;
        r[0][0] = u.x; r[0][1] = u.y; r[0][2] = PC__W_ONE; r[0][3] = r[0][4] = r[0][5] = 0;
        r[0][6] = -pc__w_mul(u.x, v.x); r[0][7] = -pc__w_mul(u.y, v.x); rb[0] = v.x;
        r[1][0] = r[1][1] = r[1][2] = 0; r[1][3] = u.x; r[1][4] = u.y; r[1][5] = PC__W_ONE;
        r[1][6] = -pc__w_mul(u.x, v.y); r[1][7] = -pc__w_mul(u.y, v.y); rb[1] = v.y;
        for (q = 0; q < 2; q++)
            for (j = 0; j < 8; j++) {
                if (r[q][j] == 0) continue;
                for (k = 0; k < 8; k++) N[j * 8 + k] += pc__w_mul(r[q][j], r[q][k]);
                b[j] += pc__w_mul(r[q][j], rb[q]);
            }
    }
    if (pc__tf_gauss(N, b, 8, 1)) return PC_ERR_SINGULAR;
    for (k = 0; k < 8; k++) Hn[k] = b[k];
    Hn[8] = PC__W_ONE;
    /* H = Td^-1 Hn Ts, Ts: p -> (p - cs) / rs, Td^-1: v -> cd + rd v */
    for (k = 0; k < 9; k++) Ts[k] = Tdi[k] = 0;
    Ts[0] = Ts[4] = pc__w_div(PC__W_ONE, ns.r);
    Ts[2] = -pc__w_div(ns.c.x, ns.r); Ts[5] = -pc__w_div(ns.c.y, ns.r); Ts[8] = PC__W_ONE;
    Tdi[0] = Tdi[4] = nd.r; Tdi[2] = nd.c.x; Tdi[5] = nd.c.y; Tdi[8] = PC__W_ONE;
    pc__tf_mul3(Hn, Ts, T1);
    pc__tf_mul3(Tdi, T1, H);
    s = pc__tf_pshift(src, dst, n);
    if (s) {
        H[2] = pc__w_ldexp(H[2], -s); H[5] = pc__w_ldexp(H[5], -s);
        H[6] = pc__w_ldexp(H[6], s); H[7] = pc__w_ldexp(H[7], s);
    }
    pc__tf_store(H, s, PC_TRANSFORM_PROJECTIVE, out);
    if (reflects) {
        pc_point c;
        c.x = pc__w_to_r(ns.c.x); c.y = pc__w_to_r(ns.c.y);
        *reflects = pc__tf_reflects_at(out, c);
    }
    if (rms) *rms = pc__tf_rms(out, src, dst, n);
    return PC_OK;
}

PCDEF pc_status pc_transform_invert(const pc_transform *t, pc_transform *out)
{
    pc__w M[9], R[9], det;
    if (!t || !out) return PC_ERR_ARG;
    if (t->kind < PC_TRANSFORM_SIMILARITY || t->kind > PC_TRANSFORM_PROJECTIVE) return PC_ERR_ARG;
    pc__tf_units(t, t->shift, M);
    if (t->kind != PC_TRANSFORM_PROJECTIVE) {
        det = pc__w_mul(M[0], M[4]) - pc__w_mul(M[1], M[3]);
        if (det == 0) return PC_ERR_SINGULAR;
        R[0] = pc__w_div(M[4], det); R[1] = -pc__w_div(M[1], det);
        R[3] = -pc__w_div(M[3], det); R[4] = pc__w_div(M[0], det);
        R[2] = -(pc__w_mul(R[0], M[2]) + pc__w_mul(R[1], M[5]));
        R[5] = -(pc__w_mul(R[3], M[2]) + pc__w_mul(R[4], M[5]));
        R[6] = R[7] = 0; R[8] = PC__W_ONE;
        pc__tf_store(R, 0, t->kind, out);
        return PC_OK;
    }
    /* adjugate (the inverse up to scale) of the balanced matrix */
    R[0] = pc__w_mul(M[4], M[8]) - pc__w_mul(M[5], M[7]);
    R[1] = pc__w_mul(M[2], M[7]) - pc__w_mul(M[1], M[8]);
    R[2] = pc__w_mul(M[1], M[5]) - pc__w_mul(M[2], M[4]);
    R[3] = pc__w_mul(M[5], M[6]) - pc__w_mul(M[3], M[8]);
    R[4] = pc__w_mul(M[0], M[8]) - pc__w_mul(M[2], M[6]);
    R[5] = pc__w_mul(M[2], M[3]) - pc__w_mul(M[0], M[5]);
    R[6] = pc__w_mul(M[3], M[7]) - pc__w_mul(M[4], M[6]);
    R[7] = pc__w_mul(M[1], M[6]) - pc__w_mul(M[0], M[7]);
    R[8] = pc__w_mul(M[0], M[4]) - pc__w_mul(M[1], M[3]);
    det = pc__w_mul(M[0], R[0]) + pc__w_mul(M[1], R[3]) + pc__w_mul(M[2], R[6]);
    if (pc__w_abs(det) <= pc__w_ldexp(PC__W_ONE, -24)) return PC_ERR_SINGULAR;
    pc__tf_store(R, t->shift, PC_TRANSFORM_PROJECTIVE, out);
    return PC_OK;
}

PCDEF pc_status pc_transform_compose(const pc_transform *a, const pc_transform *b, pc_transform *out)
{
    pc__w A[9], B[9], C[9];
    pc_transform_kind kind;
    int s;
    if (!a || !b || !out) return PC_ERR_ARG;
    if (a->kind < PC_TRANSFORM_SIMILARITY || a->kind > PC_TRANSFORM_PROJECTIVE ||
        b->kind < PC_TRANSFORM_SIMILARITY || b->kind > PC_TRANSFORM_PROJECTIVE) return PC_ERR_ARG;
    kind = a->kind > b->kind ? a->kind : b->kind;
    s = a->shift > b->shift ? a->shift : b->shift;
    pc__tf_units(a, s, A);
    pc__tf_units(b, s, B);
    pc__tf_mul3(B, A, C);
    pc__tf_store(C, s, kind, out);
    return PC_OK;
}

/* ---- panels under a transform ------------------------------------------ */

static void pc__tf_panel_init(pc_panel *out, const pc_panel *in, const pc_allocator *a)
{
    memset(out, 0, sizeof *out);
    out->alloc = pc__allocator(a);
    out->diag = in->diag;
}

/* nearest point index of pts to q (brute force) */
static int pc__tf_nearest(const pc_point *pts, int n, pc_point q, pc__w *dist2)
{
    int i, best = 0;
    pc__w bd = PC__W_MAX;
    pc__wp w = pc__wp_of(q);
    for (i = 0; i < n; i++) {
        pc__wp d = pc__wp_sub(pc__wp_of(pts[i]), w);
        pc__w d2;
        if (pc__w_abs(d.x) > PC__W_ONE * 4096 || pc__w_abs(d.y) > PC__W_ONE * 4096) continue;
        d2 = pc__wp_dot(d, d);
        if (d2 < bd) { bd = d2; best = i; }
    }
    if (dist2) *dist2 = bd;
    return best;
}

static int pc__tf_cmp_int(const void *x, const void *y)
{
    int a = *(const int *)x, b = *(const int *)y;
    return a < b ? -1 : a > b;
}

/* sorts and dedupes an int array, returns the new count */
static int pc__tf_uniq(int *v, int n)
{
    int i, m = 0;
    if (n <= 0) return 0;
    qsort(v, (size_t)n, sizeof *v, pc__tf_cmp_int);
    for (i = 0; i < n; i++) if (m == 0 || v[m - 1] != v[i]) v[m++] = v[i];
    return m;
}

/* Fits out's curves to pts (owned by out->boundary), given breakpoints. */
/* Fixed build: 1 when every point of the mapped panel is inside Q16.16's
   range (|x|, |y| < 32767.99998 px); a mapped coordinate at PC_REAL_MAX or
   PC_REAL_MIN has saturated (the panel was mapped past the range), and the
   panel calls give PC_ERR_RANGE instead of a clipped outline. Always 1 in
   the float build. */
#ifdef PANELCUT_FIXED
static int pc__pt_in_range(pc_point p)
{ return p.x < PC_REAL_MAX && p.x > PC_REAL_MIN && p.y < PC_REAL_MAX && p.y > PC_REAL_MIN; }
static int pc__panel_in_range(const pc_panel *p)
{
    int i, k;
    for (i = 0; i < p->n_segments; i++)
        for (k = 0; k < 4; k++) if (!pc__pt_in_range(p->segments[i].p[k])) return 0;
    for (i = 0; i < p->n_boundary; i++) if (!pc__pt_in_range(p->boundary[i])) return 0;
    for (i = 0; i < p->n_darts; i++)
        if (!pc__pt_in_range(p->darts[i].apex) || !pc__pt_in_range(p->darts[i].legs[0]) ||
            !pc__pt_in_range(p->darts[i].legs[1])) return 0;
    for (i = 0; i < p->n_notches; i++) if (!pc__pt_in_range(p->notches[i].at)) return 0;
    return 1;
}
/* the notch's tip 4 px into the piece, saturating at the range's edge */
static pc_point pc__notch_tip4(const pc_notch *q)
{ return pc_point_make(pc_r_add(q->at.x, 4 * q->dir.x), pc_r_add(q->at.y, 4 * q->dir.y)); }
#else
static int pc__panel_in_range(const pc_panel *p) { (void)p; return 1; }
static pc_point pc__notch_tip4(const pc_notch *q)
{ return pc_point_make(q->at.x + 4 * q->dir.x, q->at.y + 4 * q->dir.y); }
#endif

static pc_status pc__tf_refit(pc_panel *out, const pc_allocator *a, int *brk, int nb, pc_real err_max)
{
    pc_bezier *segs = NULL;
    int nseg = 0;
    pc_real maxe = 0;
    pc_status st;
    if (!pc__panel_in_range(out)) return PC_ERR_RANGE; /* mapped past Q16.16 */
    nb = pc__tf_uniq(brk, nb);
    st = pc_bezier_fit(out->boundary, out->n_boundary, brk, nb, err_max, a, &segs, &nseg, &maxe);
    if (st != PC_OK) return st;
    out->segments = segs;
    out->n_segments = nseg;
    out->diag.bezier_segments = nseg;
    out->diag.bezier_max_error = maxe;
    out->area = pc_bezier_chain_area(segs, nseg);
    out->perimeter = pc_bezier_chain_length(segs, nseg);
    return PC_OK;
}

/* The panel's outline polyline: its boundary, or its curves at 0.5 px. *own
   = 1 when *pts was allocated (free with pc_free(a, *pts)). */
static pc_status pc__tf_outline(const pc_panel *in, const pc_allocator *a, const pc_point **pts, int *n,
                                pc_point **own)
{
    *own = NULL;
    if (in->segments && in->n_segments > 0) {
        pc_status st = pc_bezier_sample(in->segments, in->n_segments, PC_RQ(1, 2), a, own, n);
        if (st != PC_OK) return st;
        *pts = *own;
        return PC_OK;
    }
    if (!in->boundary || in->n_boundary < 3) return PC_ERR_ARG;
    *pts = in->boundary;
    *n = in->n_boundary;
    return PC_OK;
}

/* A notch's direction after a map: the image of a point 4 px inward, from
   the notch's image, made a unit vector again. */
static pc_point pc__notch_dir(pc_point at2, pc_point tip2, pc_point fallback)
{
    pc_real dx = pc_r_sub(tip2.x, at2.x), dy = pc_r_sub(tip2.y, at2.y), l = pc__hypot(dx, dy);
    if (!(l > 0)) return fallback;
    return pc_point_make(PC__DIV(dx, l), PC__DIV(dy, l));
}

PCDEF pc_status pc_panel_transform(const pc_panel *in, const pc_transform *t, pc_real err_max,
                                   const pc_allocator *a, pc_panel *out)
{
    pc__mem m;
    int i, k, refl;
    if (out) memset(out, 0, sizeof *out);
    if (!in || !t || !out) return PC_ERR_ARG;
    if (t->kind < PC_TRANSFORM_SIMILARITY || t->kind > PC_TRANSFORM_PROJECTIVE) return PC_ERR_ARG;
    if (in->n_segments < 0 || in->n_darts < 0 || in->n_boundary < 0) return PC_ERR_ARG;
    if ((in->n_segments && !in->segments) || (in->n_darts && !in->darts) || (in->n_boundary && !in->boundary))
        return PC_ERR_ARG;
    m = pc__mem_make(a, 0);
    pc__tf_panel_init(out, in, a);
    out->click = pc_transform_apply(t, in->click);
    if (in->n_darts) {
        out->darts = (pc_dart *)pc__alloc_out(&m, (size_t)in->n_darts, sizeof *out->darts);
        if (!out->darts) { pc_panel_free(out); return PC_ERR_NOMEM; }
        for (i = 0; i < in->n_darts; i++) {
            out->darts[i].apex = pc_transform_apply(t, in->darts[i].apex);
            out->darts[i].legs[0] = pc_transform_apply(t, in->darts[i].legs[0]);
            out->darts[i].legs[1] = pc_transform_apply(t, in->darts[i].legs[1]);
        }
        out->n_darts = in->n_darts;
    }
    if (in->n_notches > 0 && in->notches) {
        out->notches = (pc_notch *)pc__alloc_out(&m, (size_t)in->n_notches, sizeof *out->notches);
        if (!out->notches) { pc_panel_free(out); return PC_ERR_NOMEM; }
        for (i = 0; i < in->n_notches; i++) {
            const pc_notch *q = &in->notches[i];
            pc_point tip = pc__notch_tip4(q);
            out->notches[i].at = pc_transform_apply(t, q->at);
            out->notches[i].dir = pc__notch_dir(out->notches[i].at, pc_transform_apply(t, tip), q->dir);
        }
        out->n_notches = in->n_notches;
    }
    if (t->kind != PC_TRANSFORM_PROJECTIVE) {
        refl = pc__tf_reflects_affine(t);
        if (in->n_segments) {
            int ns = in->n_segments;
            out->segments = (pc_bezier *)pc__alloc_out(&m, (size_t)ns, sizeof *out->segments);
            if (!out->segments) { pc_panel_free(out); return PC_ERR_NOMEM; }
            for (i = 0; i < ns; i++) {
                const pc_bezier *b = &in->segments[refl ? ns - 1 - i : i];
                for (k = 0; k < 4; k++) out->segments[i].p[k] = pc_transform_apply(t, b->p[refl ? 3 - k : k]);
            }
            out->n_segments = ns;
            out->area = pc_bezier_chain_area(out->segments, ns);
            out->perimeter = pc_bezier_chain_length(out->segments, ns);
        }
        if (in->n_boundary) {
            int nb = in->n_boundary;
            out->boundary = (pc_point *)pc__alloc_out(&m, (size_t)nb, sizeof *out->boundary);
            if (!out->boundary) { pc_panel_free(out); return PC_ERR_NOMEM; }
            for (i = 0; i < nb; i++) out->boundary[i] = pc_transform_apply(t, in->boundary[refl ? nb - 1 - i : i]);
            out->n_boundary = nb;
        }
        if (!pc__panel_in_range(out)) { pc_panel_free(out); return PC_ERR_RANGE; }
        return PC_OK;
    }
    {
        const pc_point *src;
        pc_point *own = NULL;
        int n = 0, nb = 0, *brk = NULL;
        pc_status st = pc__tf_outline(in, a, &src, &n, &own);
        pc__w sx = 0, sy = 0;
        if (st != PC_OK) { pc_panel_free(out); return st; }
        out->boundary = (pc_point *)pc__alloc_out(&m, (size_t)n, sizeof *out->boundary);
        brk = (int *)pc__alloc_n(&m, (size_t)in->n_segments + 1, sizeof *brk);
        if (!out->boundary || !brk) { pc__free(&m, brk); pc_free(a, own); pc_panel_free(out); return PC_ERR_NOMEM; }
        for (i = 0; i < in->n_segments; i++) brk[nb++] = pc__tf_nearest(src, n, in->segments[i].p[0], NULL);
        for (i = 0; i < n; i++) {
            sx += pc__w_div(pc__w_r(src[i].x), pc__w_q(n, 1));
            sy += pc__w_div(pc__w_r(src[i].y), pc__w_q(n, 1));
        }
        refl = pc__tf_reflects_at(t, pc_point_make(pc__w_to_r(sx), pc__w_to_r(sy)));
        for (i = 0; i < n; i++) out->boundary[i] = pc_transform_apply(t, src[refl ? n - 1 - i : i]);
        if (refl) for (i = 0; i < nb; i++) brk[i] = n - 1 - brk[i];
        out->n_boundary = n;
        pc_free(a, own);
        st = pc__tf_refit(out, a, brk, nb, err_max);
        pc__free(&m, brk);
        if (st == PC_OK && !pc__panel_in_range(out)) st = PC_ERR_RANGE;
        if (st != PC_OK) { pc_panel_free(out); return st; }
        return PC_OK;
    }
}

/* ---- landmark warps: thin-plate spline and the arc warp ---------------- */

/* TPS kernel on a squared normalised distance: U = r^2 ln r = r2 ln(r2) / 2 */
static pc__w pc__tf_tps_u(pc__w r2)
{
    if (r2 <= 0) return 0;
    return pc__w_mul(r2, pc__tf_log(r2)) / 2;
}

PCDEF void pc_warp_free(pc_warp *w)
{
    pc_allocator d;
    if (!w) return;
    d = pc__allocator(&w->alloc);
    if (w->c) d.free(d.user, w->c);
    if (w->wx) d.free(d.user, w->wx);
    if (w->wy) d.free(d.user, w->wy);
    w->c = NULL; w->wx = w->wy = NULL; w->n = 0;
}

PCDEF pc_status pc_warp_fit(const pc_point *src, const pc_point *dst, int n,
                            const pc_allocator *a, pc_warp *out)
{
    pc__mem m;
    pc__tfnorm ns, nd;
    pc__w *A = NULL, *B = NULL;
    pc_point *us = NULL, *ud = NULL;
    int *cnt = NULL, i, j, k, N;
    pc_status st;
    if (out) memset(out, 0, sizeof *out);
    if (!src || !dst || !out || n < 3) return PC_ERR_ARG;
    if (n > PC__TF_MAX_WARP) return PC_ERR_SIZE;
    if (!pc__tf_pts_ok(src, n) || !pc__tf_pts_ok(dst, n)) return PC_ERR_ARG;
    m = pc__mem_make(a, 0);
    out->alloc = m.a;
    us = (pc_point *)pc__alloc_n(&m, (size_t)n, sizeof *us);
    ud = (pc_point *)pc__alloc_n(&m, (size_t)n, sizeof *ud);
    cnt = (int *)pc__alloc_n(&m, (size_t)n, sizeof *cnt);
    if (!us || !ud || !cnt) { st = PC_ERR_NOMEM; goto done; }
    /* merge coincident sources (within 2^-8 px), averaging their targets */
    k = 0;
    for (i = 0; i < n; i++) {
        for (j = 0; j < k; j++)
            if (pc_r_abs(pc_r_sub(us[j].x, src[i].x)) <= PC_RQ(1, 256) &&
                pc_r_abs(pc_r_sub(us[j].y, src[i].y)) <= PC_RQ(1, 256)) break;
        if (j < k) {
            int c = cnt[j];
            ud[j].x = pc__w_to_r(pc__w_div(pc__w_mul(pc__w_r(ud[j].x), pc__w_q(c, 1)) + pc__w_r(dst[i].x), pc__w_q(c + 1, 1)));
            ud[j].y = pc__w_to_r(pc__w_div(pc__w_mul(pc__w_r(ud[j].y), pc__w_q(c, 1)) + pc__w_r(dst[i].y), pc__w_q(c + 1, 1)));
            cnt[j]++;
            continue;
        }
        us[k] = src[i]; ud[k] = dst[i]; cnt[k] = 1; k++;
    }
    if (k < 3) { st = PC_ERR_DEGENERATE; goto done; }
    ns = pc__tf_norm(us, k);
    nd = pc__tf_norm(ud, k);
    if (ns.r == 0 || pc__tf_collinear(us, k, &ns)) { st = PC_ERR_DEGENERATE; goto done; }
    N = k + 3;
    A = (pc__w *)pc__alloc_n(&m, (size_t)N * N, sizeof *A);
    B = (pc__w *)pc__alloc_n(&m, (size_t)N * 2, sizeof *B);
    out->c = (pc_point *)pc__alloc_out(&m, (size_t)k, sizeof *out->c);
    out->wx = (pc_real *)pc__alloc_out(&m, (size_t)N, sizeof *out->wx);
    out->wy = (pc_real *)pc__alloc_out(&m, (size_t)N, sizeof *out->wy);
    if (!A || !B || !out->c || !out->wx || !out->wy) { st = PC_ERR_NOMEM; goto done; }
    for (i = 0; i < k; i++) {
        pc__wp u = pc__tf_nrm(&ns, us[i]);
        out->c[i] = pc_point_make(pc__w_to_r(u.x), pc__w_to_r(u.y));
    }
    for (i = 0; i < N * N; i++) A[i] = 0;
    for (i = 0; i < k; i++) {
        pc__wp ui = pc__wp_of(out->c[i]);
        for (j = 0; j < k; j++) {
            pc__wp d = pc__wp_sub(ui, pc__wp_of(out->c[j]));
            A[i * N + j] = pc__tf_tps_u(pc__wp_dot(d, d));
        }
        A[i * N + k] = A[k * N + i] = PC__W_ONE;
        A[i * N + k + 1] = A[(k + 1) * N + i] = ui.x;
        A[i * N + k + 2] = A[(k + 2) * N + i] = ui.y;
        B[i * 2] = pc__w_r(ud[i].x) - nd.c.x;
        B[i * 2 + 1] = pc__w_r(ud[i].y) - nd.c.y;
    }
    for (i = k; i < N; i++) B[i * 2] = B[i * 2 + 1] = 0;
    if (pc__tf_gauss(A, B, N, 2)) { st = PC_ERR_SINGULAR; goto done; }
    {   /* kernel weights of landmarks a pixel apart reach 1e5-1e6 (they
           cancel in pairs): past Q16.16 they are stored divided by 2^shift */
        out->shift = 0;
#ifdef PANELCUT_FIXED
        {
            pc__w big = 0;
            for (i = 0; i < 2 * k; i++) if (pc__w_abs(B[i]) > big) big = pc__w_abs(B[i]);
            while (out->shift < 30 && pc__w_ldexp(big, -out->shift) > pc__w_q(16383, 1)) out->shift++;
        }
#endif
    }
    for (i = 0; i < k; i++) {
        out->wx[i] = pc__w_to_r(pc__w_ldexp(B[i * 2], -out->shift));
        out->wy[i] = pc__w_to_r(pc__w_ldexp(B[i * 2 + 1], -out->shift));
    }
    for (i = k; i < N; i++) { out->wx[i] = pc__w_to_r(B[i * 2]); out->wy[i] = pc__w_to_r(B[i * 2 + 1]); }
    out->wx[k] = pc__w_to_r(B[k * 2] + nd.c.x);
    out->wy[k] = pc__w_to_r(B[k * 2 + 1] + nd.c.y);
    out->center = pc_point_make(pc__w_to_r(ns.c.x), pc__w_to_r(ns.c.y));
    out->scale = pc__w_to_r(ns.r);
    out->n = k;
    st = PC_OK;
done:
    pc__free(&m, B); pc__free(&m, A);
    pc__free(&m, cnt); pc__free(&m, ud); pc__free(&m, us);
    if (st != PC_OK) pc_warp_free(out);
    return st;
}

PCDEF pc_point pc_warp_apply(const pc_warp *w, pc_point p)
{
    pc__wp u;
    pc__w sx, sy, sc;
    int i, k;
    if (!w || w->n < 3 || !w->c || !w->wx || !w->wy) return p;
    k = w->n;
    sc = pc__w_r(w->scale);
    u = pc__wp_make(pc__w_div(pc__w_r(p.x) - pc__w_r(w->center.x), sc),
                    pc__w_div(pc__w_r(p.y) - pc__w_r(w->center.y), sc));
    sx = pc__w_r(w->wx[k]) + pc__w_mul(pc__w_r(w->wx[k + 1]), u.x) + pc__w_mul(pc__w_r(w->wx[k + 2]), u.y);
    sy = pc__w_r(w->wy[k]) + pc__w_mul(pc__w_r(w->wy[k + 1]), u.x) + pc__w_mul(pc__w_r(w->wy[k + 2]), u.y);
    for (i = 0; i < k; i++) {
        pc__wp d = pc__wp_sub(u, pc__wp_of(w->c[i]));
        pc__w U = pc__w_ldexp(pc__tf_tps_u(pc__wp_dot(d, d)), w->shift);
        sx += pc__w_mul(pc__w_r(w->wx[i]), U);
        sy += pc__w_mul(pc__w_r(w->wy[i]), U);
    }
    return pc_point_make(pc__w_to_r(sx), pc__w_to_r(sy));
}

/* one landmark on the outline: its vertex index and pair */
typedef struct pc__tfmark { int idx; pc_point s, d; } pc__tfmark;

static int pc__tf_cmp_mark(const void *x, const void *y)
{
    const pc__tfmark *a = (const pc__tfmark *)x, *b = (const pc__tfmark *)y;
    return a->idx < b->idx ? -1 : a->idx > b->idx;
}

/* the arc (index into marks) that vertex i lies on: marks sorted by idx */
static int pc__tf_arc_of(const pc__tfmark *mk, int nm, int i)
{
    int lo = 0, hi = nm - 1;
    if (i < mk[0].idx || i >= mk[nm - 1].idx) return nm - 1;
    while (lo < hi) {
        int mid = (lo + hi + 1) / 2;
        if (mk[mid].idx <= i) lo = mid; else hi = mid - 1;
    }
    return lo;
}

/* Grading arcs (beyond the paper): a drafted curve keeps the directions of
   its ends from size to size (its Bezier handles turn only with the sheet),
   while the similarity that maps an arc's chord turns them with the chord:
   where an armhole's chord turns by 18 degrees between two sizes, that puts
   the curve up to 30 px off. So the arc's map becomes L = S + v n^T (n the
   chord's unit normal: the chord still maps exactly), v fitted by least
   squares so that L turns both end tangents by the panel's overall
   rotation `rot` (cos, sin; see pc_panel_warp), plus lambda |v / scale|^2
   (lambda 1/256): a nearly straight arc, whose tangents lie along the
   chord and say nothing, keeps S. Tangents are secants over 1/32 of the
   chord (at least 3 px) measured along the outline from each end. */
static pc__wp pc__tf_end_tangent(const pc_point *pts, int np, int i0, int len, int dir, pc__w h2)
{
    pc__wp o = pc__wp_of(pts[i0]), d = pc__wp_make(0, 0);
    int k;
    for (k = 1; k < len; k++) {
        d = pc__wp_sub(pc__wp_of(pts[((i0 + dir * k) % np + np) % np]), o);
        if (pc__wp_dot(d, d) >= h2) break;
    }
    if (dir < 0) d = pc__wp_make(-d.x, -d.y);
    return d;
}

static void pc__tf_arc_tangents(const pc_point *pts, int np, const pc__tfmark *p0, const pc__tfmark *p1,
                                pc__wp rot, pc_transform *arc)
{
    pc__wp c = pc__wp_sub(pc__wp_of(p1->s), pc__wp_of(p0->s)), t[2], nrm;
    pc__w cl = pc__wp_len(c), h, sc, A00, A01 = 0, A11, b0 = 0, b1 = 0, det, vx, vy;
    pc__w S0 = pc__w_r(arc->m[0]), S1 = pc__w_r(arc->m[1]), S3 = pc__w_r(arc->m[3]), S4 = pc__w_r(arc->m[4]);
    pc__w l0, l1, l3, l4;
    int len = (p1->idx - p0->idx + np) % np, e;
    if (len < 4 || cl < pc__w_q(4, 1)) return;
    h = cl / 32;
    if (h < pc__w_q(3, 1)) h = pc__w_q(3, 1);
    t[0] = pc__tf_end_tangent(pts, np, p0->idx, len, 1, pc__w_mul(h, h));
    t[1] = pc__tf_end_tangent(pts, np, p1->idx, len, -1, pc__w_mul(h, h));
    sc = pc__w_hypot(S0, S1);
    if (sc <= 0) return;
    nrm = pc__wp_make(pc__w_div(-c.y, cl), pc__w_div(c.x, cl));
    A00 = A11 = pc__w_q(1, 256);
    for (e = 0; e < 2; e++) {
        pc__w tl = pc__wp_len(t[e]), g, r, ax, ay;
        pc__wp u, st, tu;
        if (tl <= 0) return;
        tu = pc__wp_make(pc__w_div(t[e].x, tl), pc__w_div(t[e].y, tl));
        u = pc__wp_make(pc__w_mul(rot.x, tu.x) - pc__w_mul(rot.y, tu.y), pc__w_mul(rot.y, tu.x) + pc__w_mul(rot.x, tu.y));
        st = pc__wp_make(pc__w_div(pc__w_mul(S0, tu.x) + pc__w_mul(S1, tu.y), sc),
                         pc__w_div(pc__w_mul(S3, tu.x) + pc__w_mul(S4, tu.y), sc));
        r = pc__w_mul(st.x, u.y) - pc__w_mul(st.y, u.x);  /* sine of S's error at this end */
        g = pc__wp_dot(nrm, tu);                          /* how far v can turn this tangent */
        ax = pc__w_mul(g, u.y); ay = -pc__w_mul(g, u.x);  /* residual r + a . (v / sc) */
        A00 += pc__w_mul(ax, ax); A01 += pc__w_mul(ax, ay); A11 += pc__w_mul(ay, ay);
        b0 -= pc__w_mul(ax, r); b1 -= pc__w_mul(ay, r);
    }
    det = pc__w_mul(A00, A11) - pc__w_mul(A01, A01);
    if (det <= 0) return;
    vx = pc__w_mul(pc__w_div(pc__w_mul(A11, b0) - pc__w_mul(A01, b1), det), sc);
    vy = pc__w_mul(pc__w_div(pc__w_mul(A00, b1) - pc__w_mul(A01, b0), det), sc);
    l0 = S0 + pc__w_mul(vx, nrm.x); l1 = S1 + pc__w_mul(vx, nrm.y);
    l3 = S3 + pc__w_mul(vy, nrm.x); l4 = S4 + pc__w_mul(vy, nrm.y);
    arc->m[0] = pc__w_to_r(l0); arc->m[1] = pc__w_to_r(l1);
    arc->m[3] = pc__w_to_r(l3); arc->m[4] = pc__w_to_r(l4);
    arc->m[2] = pc__w_to_r(pc__w_r(p0->d.x) - pc__w_mul(l0, pc__w_r(p0->s.x)) - pc__w_mul(l1, pc__w_r(p0->s.y)));
    arc->m[5] = pc__w_to_r(pc__w_r(p0->d.y) - pc__w_mul(l3, pc__w_r(p0->s.x)) - pc__w_mul(l4, pc__w_r(p0->s.y)));
    arc->kind = PC_TRANSFORM_AFFINE;
}

PCDEF pc_status pc_panel_warp(const pc_panel *in, const pc_point *src, const pc_point *dst, int n,
                              pc_real err_max, const pc_allocator *a, pc_panel *out)
{
    pc__mem m;
    const pc_point *pts;
    pc_point *own = NULL;
    pc__tfmark *mk = NULL;
    pc_transform *arc = NULL;
    char *arc_ok = NULL;
    int *brk = NULL, np = 0, nm = 0, nb = 0, i, j, have_tps = 0, have_rot = 0;
    pc_warp tps;
    pc_transform glob;
    pc__wp rot = pc__wp_make(0, 0);
    pc_status st;
    if (out) memset(out, 0, sizeof *out);
    memset(&tps, 0, sizeof tps);
    if (!in || !src || !dst || !out || n < 2) return PC_ERR_ARG;
    if (n > PC__TF_MAX_WARP) return PC_ERR_SIZE;
    if (!pc__tf_pts_ok(src, n) || !pc__tf_pts_ok(dst, n)) return PC_ERR_ARG;
    if (in->n_darts < 0 || (in->n_darts && !in->darts)) return PC_ERR_ARG;
    m = pc__mem_make(a, 0);
    pc__tf_panel_init(out, in, a);
    st = pc__tf_outline(in, a, &pts, &np, &own);
    if (st != PC_OK) { pc_panel_free(out); return st; }
    if (n >= 3) {
        st = pc_warp_fit(src, dst, n, a, &tps);
        if (st == PC_OK) have_tps = 1;
        else if (st == PC_ERR_NOMEM) goto fail;
    }
    mk = (pc__tfmark *)pc__alloc_n(&m, (size_t)n, sizeof *mk);
    arc = (pc_transform *)pc__alloc_n(&m, (size_t)n, sizeof *arc);
    arc_ok = (char *)pc__alloc_n(&m, (size_t)n, 1);
    brk = (int *)pc__alloc_n(&m, (size_t)n + 3 * (size_t)in->n_darts + 1, sizeof *brk);
    if (!mk || !arc || !arc_ok || !brk) { st = PC_ERR_NOMEM; goto fail; }
    for (i = 0; i < n; i++) {
        pc__w d2;
        int k = pc__tf_nearest(pts, np, src[i], &d2);
        if (d2 > PC__W_ONE) continue; /* more than 1 px off the outline */
        mk[nm].idx = k; mk[nm].s = src[i]; mk[nm].d = dst[i]; nm++;
    }
    qsort(mk, (size_t)nm, sizeof *mk, pc__tf_cmp_mark);
    for (i = j = 0; i < nm; i++) if (j == 0 || mk[j - 1].idx != mk[i].idx) mk[j++] = mk[i];
    nm = j;
    if (nm < 2 && !have_tps) { st = n < 3 ? PC_ERR_DEGENERATE : PC_ERR_DEGENERATE; goto fail; }
    if (nm >= 2 && ((n >= 3 && pc_transform_fit_affine(src, dst, n, &glob, NULL, NULL) == PC_OK) ||
                    pc_transform_fit_similarity(src, dst, n, &glob, NULL) == PC_OK)) {
        /* the panel's overall rotation: the rotation factor of the least-
           squares affine map [a b; c d] (polar decomposition: the nearest
           rotation turns by (a + d, c - b)), so that grading wider than
           tall does not count as a turn; the similarity with 2 landmarks */
        pc__w rc = pc__w_r(glob.m[0]) + pc__w_r(glob.m[4]), rs = pc__w_r(glob.m[3]) - pc__w_r(glob.m[1]);
        pc__w rl = pc__w_hypot(rc, rs);
        if (rl > 0) { rot = pc__wp_make(pc__w_div(rc, rl), pc__w_div(rs, rl)); have_rot = 1; }
    }
    for (i = 0; i < nm; i++) {
        const pc__tfmark *p0 = &mk[i], *p1 = &mk[(i + 1) % nm];
        arc_ok[i] = nm >= 2 && pc_transform_similarity_2pt(p0->s, p1->s, p0->d, p1->d, &arc[i]) == PC_OK;
        if (arc_ok[i] && have_rot) pc__tf_arc_tangents(pts, np, p0, p1, rot, &arc[i]);
        brk[nb++] = p0->idx;
    }
    out->boundary = (pc_point *)pc__alloc_out(&m, (size_t)np, sizeof *out->boundary);
    if (!out->boundary) { st = PC_ERR_NOMEM; goto fail; }
    for (i = 0; i < np; i++) {
        int q = nm >= 2 ? pc__tf_arc_of(mk, nm, i) : -1;
        if (q >= 0 && arc_ok[q]) out->boundary[i] = pc_transform_apply(&arc[q], pts[i]);
        else if (have_tps) out->boundary[i] = pc_warp_apply(&tps, pts[i]);
        else out->boundary[i] = pc_point_make(pc_r_add(pts[i].x, pc_r_sub(mk[q].d.x, mk[q].s.x)),
                                              pc_r_add(pts[i].y, pc_r_sub(mk[q].d.y, mk[q].s.y)));
    }
    out->n_boundary = np;
    out->click = out->boundary[pc__tf_nearest(pts, np, in->click, NULL)];
    if (in->n_darts) {
        out->darts = (pc_dart *)pc__alloc_out(&m, (size_t)in->n_darts, sizeof *out->darts);
        if (!out->darts) { st = PC_ERR_NOMEM; goto fail; }
        for (i = 0; i < in->n_darts; i++) {
            const pc_dart *d = &in->darts[i];
            int k0 = pc__tf_nearest(pts, np, d->legs[0], NULL), k1 = pc__tf_nearest(pts, np, d->legs[1], NULL);
            int ka = pc__tf_nearest(pts, np, d->apex, NULL);
            out->darts[i].legs[0] = out->boundary[k0];
            out->darts[i].legs[1] = out->boundary[k1];
            out->darts[i].apex = have_tps ? pc_warp_apply(&tps, d->apex) : out->boundary[ka];
            brk[nb++] = k0; brk[nb++] = k1; brk[nb++] = ka;
        }
        out->n_darts = in->n_darts;
    }
    if (in->n_notches > 0 && in->notches) {
        out->notches = (pc_notch *)pc__alloc_out(&m, (size_t)in->n_notches, sizeof *out->notches);
        if (!out->notches) { st = PC_ERR_NOMEM; goto fail; }
        for (i = 0; i < in->n_notches; i++) {
            const pc_notch *q = &in->notches[i];
            pc_point tip = pc__notch_tip4(q);
            int kq = pc__tf_nearest(pts, np, q->at, NULL);
            out->notches[i].at = out->boundary[kq];
            out->notches[i].dir = have_tps ? pc__notch_dir(pc_warp_apply(&tps, q->at), pc_warp_apply(&tps, tip), q->dir)
                                           : q->dir;
        }
        out->n_notches = in->n_notches;
    }
    st = pc__tf_refit(out, a, brk, nb, err_max);
    if (st == PC_OK && !pc__panel_in_range(out)) st = PC_ERR_RANGE;
    if (st != PC_OK) goto fail;
    pc__free(&m, brk); pc__free(&m, arc_ok); pc__free(&m, arc); pc__free(&m, mk);
    pc_warp_free(&tps);
    pc_free(a, own);
    return PC_OK;
fail:
    pc__free(&m, brk); pc__free(&m, arc_ok); pc__free(&m, arc); pc__free(&m, mk);
    pc_warp_free(&tps);
    pc_free(a, own);
    pc_panel_free(out);
    return st;
}
/* ==== TRANSFORMS-END */

/* ==== BODY-BEGIN */
/* ==== body: the "cross-section" of section 3 (Fig. 3b): the 2D front view
   of the 3D character on which the second tape is drawn, and (beyond the
   paper) its girths from horizontal slices, the tape rule of pc_body_tape. */

static pc_status pc__body_check(const pc_real *verts, int nv, const int32_t *tris, int nt)
{
    int i;
    if (!verts || !tris || nv < 3 || nt < 1) return PC_ERR_ARG;
    if (nv > (1 << 24) || nt > (1 << 24)) return PC_ERR_SIZE;
    for (i = 0; i < 3 * nt; i++) if (tris[i] < 0 || tris[i] >= nv) return PC_ERR_ARG;
    for (i = 0; i < 3 * nv; i++) if (!pc__tf_finite(verts[i])) return PC_ERR_ARG;
    return PC_OK;
}

PCDEF pc_status pc_body_render(const pc_real *verts, int nv, const int32_t *tris, int nt,
                               pc_body_view view, pc_real px_per_mm, int margin,
                               const pc_allocator *a, unsigned char **pixels,
                               int *width, int *height, pc_body_map *map)
{
    pc__mem m;
    pc__w s, hmin = PC__W_MAX, hmax = -PC__W_MAX, ymin = PC__W_MAX, ymax = -PC__W_MAX, ox, oy;
    int i, w, h, ho = view == PC_VIEW_SIDE ? 2 : 0;
    unsigned char *img;
    pc_status st;
    if (pixels) *pixels = NULL;
    if (width) *width = 0;
    if (height) *height = 0;
    if (!pixels || !width || !height || !map) return PC_ERR_ARG;
    if (view != PC_VIEW_FRONT && view != PC_VIEW_SIDE) return PC_ERR_ARG;
    st = pc__body_check(verts, nv, tris, nt);
    if (st != PC_OK) return st;
    if (!(px_per_mm > 0) || margin < 0 || margin > PC_MAX_SIDE) return PC_ERR_RANGE;
    for (i = 0; i < nv; i++) {
        pc__w hv = pc__w_r(verts[3 * i + ho]), yv = pc__w_r(verts[3 * i + 1]);
        if (hv < hmin) hmin = hv;
        if (hv > hmax) hmax = hv;
        if (yv < ymin) ymin = yv;
        if (yv > ymax) ymax = yv;
    }
    s = pc__w_r(px_per_mm);
    {
        pc__w ew = pc__w_mul(hmax - hmin, s), eh = pc__w_mul(ymax - ymin, s);
        if (ew > pc__w_q(PC_MAX_SIDE, 1) || eh > pc__w_q(PC_MAX_SIDE, 1)) return PC_ERR_SIZE;
        w = pc_r_floor(pc__w_to_r(ew)) + 2 + 2 * margin;
        h = pc_r_floor(pc__w_to_r(eh)) + 2 + 2 * margin;
    }
    if (w > PC_MAX_SIDE || h > PC_MAX_SIDE) return PC_ERR_SIZE;
    ox = pc__w_q(margin, 1) - pc__w_mul(hmin, s);
    oy = pc__w_q(margin, 1) + pc__w_mul(ymax, s);
    m = pc__mem_make(a, 0);
    img = (unsigned char *)pc__alloc_out(&m, (size_t)w, (size_t)h);
    if (!img) return PC_ERR_NOMEM;
    memset(img, PC_BODY_PAPER, (size_t)w * h);
    for (i = 0; i < nt; i++) {
        pc__wp p[3];
        pc__w xlo, xhi, ylo, yhi;
        int k, x0, x1, y0, y1, x, y;
        for (k = 0; k < 3; k++) {
            const pc_real *v = verts + 3 * (size_t)tris[3 * i + k];
            p[k].x = ox + pc__w_mul(pc__w_r(v[ho]), s);
            p[k].y = oy - pc__w_mul(pc__w_r(v[1]), s);
        }
        xlo = xhi = p[0].x; ylo = yhi = p[0].y;
        for (k = 1; k < 3; k++) {
            if (p[k].x < xlo) xlo = p[k].x;
            if (p[k].x > xhi) xhi = p[k].x;
            if (p[k].y < ylo) ylo = p[k].y;
            if (p[k].y > yhi) yhi = p[k].y;
        }
        x0 = pc_r_floor(pc__w_to_r(xlo)); x1 = pc_r_floor(pc__w_to_r(xhi)) + 1;
        y0 = pc_r_floor(pc__w_to_r(ylo)); y1 = pc_r_floor(pc__w_to_r(yhi)) + 1;
        if (x0 < 0) x0 = 0;
        if (y0 < 0) y0 = 0;
        if (x1 > w - 1) x1 = w - 1;
        if (y1 > h - 1) y1 = h - 1;
        for (y = y0; y <= y1; y++)
            for (x = x0; x <= x1; x++) {
                pc__wp q = pc__wp_make(pc__w_q(x, 1), pc__w_q(y, 1));
                int pos = 0, neg = 0;
                for (k = 0; k < 3; k++) {
                    pc__wp e = pc__wp_sub(p[(k + 1) % 3], p[k]), d = pc__wp_sub(q, p[k]);
                    pc__w c = pc__w_mul(e.x, d.y) - pc__w_mul(e.y, d.x);
                    if (c > 0) pos = 1; else if (c < 0) neg = 1;
                }
                if (!(pos && neg)) img[(size_t)y * w + x] = PC_BODY_INK;
            }
    }
    *pixels = img;
    *width = w;
    *height = h;
    map->scale = px_per_mm;
    map->ox = pc__w_to_r(ox);
    map->oy = pc__w_to_r(oy);
    map->view = view;
    return PC_OK;
}

typedef struct pc__bend { uint64_t key; int seg; } pc__bend;

static int pc__body_cmp_end(const void *x, const void *y)
{
    const pc__bend *a = (const pc__bend *)x, *b = (const pc__bend *)y;
    return a->key < b->key ? -1 : a->key > b->key;
}

static int pc__body_cmp_pt(const void *x, const void *y)
{
    const pc__wp *a = (const pc__wp *)x, *b = (const pc__wp *)y;
    if (a->x != b->x) return a->x < b->x ? -1 : 1;
    return a->y < b->y ? -1 : a->y > b->y;
}

static pc__w pc__body_cross(pc__wp o, pc__wp a, pc__wp b)
{
    return pc__w_mul(a.x - o.x, b.y - o.y) - pc__w_mul(a.y - o.y, b.x - o.x);
}

/* Convex hull (monotone chain) of p[0..n-1] (sorted in place; hull needs
   room for n + 1 points): its perimeter and area. */
static void pc__body_hull(pc__wp *p, int n, pc__wp *hull, pc__w *perim, pc__w *area)
{
    int i, k = 0, lo;
    qsort(p, (size_t)n, sizeof *p, pc__body_cmp_pt);
    for (i = 0; i < n; i++) {
        while (k >= 2 && pc__body_cross(hull[k - 2], hull[k - 1], p[i]) <= 0) k--;
        hull[k++] = p[i];
    }
    lo = k + 1;
    for (i = n - 2; i >= 0; i--) {
        while (k >= lo && pc__body_cross(hull[k - 2], hull[k - 1], p[i]) <= 0) k--;
        hull[k++] = p[i];
    }
    if (k > 1) k--; /* last equals first */
    *perim = 0;
    *area = 0;
    for (i = 0; i < k; i++) {
        pc__wp u = hull[i], v = hull[(i + 1) % k];
        *perim += pc__w_hypot(v.x - u.x, v.y - u.y);
        *area += (pc__w_mul(u.x, v.y) - pc__w_mul(v.x, u.y)) / 2;
    }
    *area = pc__w_abs(*area);
}

PCDEF pc_status pc_body_girth(const pc_real *verts, int nv, const int32_t *tris, int nt,
                              pc_real height_mm, const pc_allocator *a, pc_body_slice *out)
{
    pc__mem m;
    pc__bend *ends = NULL;
    int *pos = NULL, nseg = 0, i, k;
    char *seen = NULL;
    pc__wp *pts = NULL, *hull = NULL;
    pc__w hy, best_area = -1;
    int best_straddle = -1;
    pc_status st;
    if (out) memset(out, 0, sizeof *out);
    if (!out) return PC_ERR_ARG;
    st = pc__body_check(verts, nv, tris, nt);
    if (st != PC_OK) return st;
    if (!pc__tf_finite(height_mm)) return PC_ERR_ARG;
    out->height = height_mm;
    out->torso = -1;
    m = pc__mem_make(a, 0);
    hy = pc__w_r(height_mm);
    ends = (pc__bend *)pc__alloc_n(&m, 2 * (size_t)nt, sizeof *ends);
    if (!ends) return PC_ERR_NOMEM;
    for (i = 0; i < nt; i++) {
        int c = 0;
        for (k = 0; k < 3; k++) {
            int32_t u = tris[3 * i + k], v = tris[3 * i + (k + 1) % 3];
            int bu = pc__w_r(verts[3 * (size_t)u + 1]) < hy, bv = pc__w_r(verts[3 * (size_t)v + 1]) < hy;
            if (bu == bv) continue;
            if (c < 2) {
                int32_t lo = u < v ? u : v, hi = u < v ? v : u;
                ends[2 * nseg + c].key = (uint64_t)lo * (uint64_t)nv + (uint64_t)hi;
                ends[2 * nseg + c].seg = 2 * nseg + c;
            }
            c++;
        }
        if (c == 2) nseg++;
    }
    if (nseg == 0) { pc__free(&m, ends); return PC_ERR_DEGENERATE; }
    pos = (int *)pc__alloc_n(&m, 2 * (size_t)nseg, sizeof *pos);
    seen = (char *)pc__alloc_n(&m, (size_t)nseg, 1);
    pts = (pc__wp *)pc__alloc_n(&m, (size_t)nseg + 1, sizeof *pts);
    hull = (pc__wp *)pc__alloc_n(&m, 2 * (size_t)nseg + 2, sizeof *hull);
    if (!pos || !seen || !pts || !hull) { st = PC_ERR_NOMEM; goto done; }
    qsort(ends, 2 * (size_t)nseg, sizeof *ends, pc__body_cmp_end);
    for (i = 0; i < 2 * nseg; i += 2)
        if (ends[i].key != ends[i + 1].key || (i + 2 < 2 * nseg && ends[i + 2].key == ends[i].key)) {
            st = PC_ERR_LIMIT; goto done;
        }
    for (i = 0; i < 2 * nseg; i++) pos[ends[i].seg] = i;
    memset(seen, 0, (size_t)nseg);
    for (i = 0; i < nseg; i++) {
        int sgi = i, e = 2 * i + 1, np = 0;
        pc__w len = 0, perim, area, xmn = PC__W_MAX, xmx = -PC__W_MAX, zmn = PC__W_MAX, zmx = -PC__W_MAX;
        if (seen[i]) continue;
        /* walk: leave segment sgi by its end e, enter the segment sharing that edge */
        while (!seen[sgi]) {
            uint64_t key;
            int32_t u, v;
            pc__w yu, yv, t;
            const pc_real *pu, *pv;
            seen[sgi] = 1;
            key = ends[pos[e]].key;
            u = (int32_t)(key / (uint64_t)nv); v = (int32_t)(key % (uint64_t)nv);
            pu = verts + 3 * (size_t)u; pv = verts + 3 * (size_t)v;
            yu = pc__w_r(pu[1]); yv = pc__w_r(pv[1]);
            t = pc__w_div(hy - yu, yv - yu);
            pts[np].x = pc__w_r(pu[0]) + pc__w_mul(t, pc__w_r(pv[0]) - pc__w_r(pu[0]));
            pts[np].y = pc__w_r(pu[2]) + pc__w_mul(t, pc__w_r(pv[2]) - pc__w_r(pu[2]));
            np++;
            e = ends[pos[e] ^ 1].seg;   /* the other segment's end on this edge */
            sgi = e / 2;
            e ^= 1;                     /* leave it by its other end */
        }
        if (sgi != i || np < 3) { st = PC_ERR_LIMIT; goto done; }
        for (k = 0; k < np; k++) {
            pc__wp p = pts[k], q = pts[(k + 1) % np];
            len += pc__w_hypot(q.x - p.x, q.y - p.y);
            if (p.x < xmn) xmn = p.x;
            if (p.x > xmx) xmx = p.x;
            if (p.y < zmn) zmn = p.y;
            if (p.y > zmx) zmx = p.y;
        }
        pc__body_hull(pts, np, hull, &perim, &area);
        out->n_loops++;
        {
            int straddle = xmn < 0 && xmx > 0;
            if (straddle > best_straddle || (straddle == best_straddle && area > best_area)) {
                best_straddle = straddle;
                best_area = area;
                out->torso = out->n_loops - 1;
                out->girth = pc__w_to_r(perim);
                out->loop_length = pc__w_to_r(len);
                out->xmin = pc__w_to_r(xmn); out->xmax = pc__w_to_r(xmx);
                out->zmin = pc__w_to_r(zmn); out->zmax = pc__w_to_r(zmx);
            }
        }
    }
    st = PC_OK;
done:
    pc__free(&m, hull); pc__free(&m, pts); pc__free(&m, seen); pc__free(&m, pos); pc__free(&m, ends);
    if (st != PC_OK) { memset(out, 0, sizeof *out); out->torso = -1; out->height = height_mm; }
    return st;
}

PCDEF pc_status pc_body_tape(const pc_body_slice *s, const pc_body_map *map,
                             pc_real fraction, pc_real ease_mm, pc_point *sp, pc_point *ep)
{
    pc__w L, y;
    if (!s || !map || !sp || !ep) return PC_ERR_ARG;
    if (!(fraction > 0) || !pc__tf_finite(ease_mm)) return PC_ERR_RANGE;
    L = pc__w_mul(pc__w_r(s->girth), pc__w_r(fraction)) + pc__w_r(ease_mm);
    if (L <= 0) return PC_ERR_RANGE;
    y = pc__w_r(map->oy) - pc__w_mul(pc__w_r(map->scale), pc__w_r(s->height));
    sp->x = map->ox;
    sp->y = pc__w_to_r(y);
    ep->x = pc__w_to_r(pc__w_r(map->ox) + pc__w_mul(pc__w_r(map->scale), L));
    ep->y = sp->y;
    return PC_OK;
}
/* ==== BODY-END */

/* ==== SHEET-BEGIN */
/* ==== sheet: every panel of a sheet (pc_find_panels; rules in the header)
   Runs: the thresholded image as horizontal runs, alternately ink and paper,
   covering every row; union-find over runs (8-connected ink, 4-connected
   paper), the root of a set being its raster-first run. */

typedef struct pc__sheet {
    int W, H, nr, cap;
    int32_t *x0, *x1, *par;     /* per run */
    int32_t *row;               /* H + 1: first run of each row */
    unsigned char *ink;         /* per run: 1 ink, 0 paper */
    /* per component (ids in raster order of the first run) */
    int nc;
    int32_t *cid;               /* per run: component */
    int32_t *first, *cx0, *cy0, *cx1, *cy1, *enc; /* enc: hole -> enclosing ink comp, ink -> parent hole */
    int64_t *area, *filled;
    unsigned char *border, *flag;
} pc__sheet;

#define PC__SF_SEED 1
#define PC__SF_FRAME 2
#define PC__SF_BOX 4

static int32_t pc__uf_find(int32_t *par, int32_t i)
{
    while (par[i] != i) { par[i] = par[par[i]]; i = par[i]; }
    return i;
}

static void pc__uf_union(int32_t *par, int32_t a, int32_t b)
{
    a = pc__uf_find(par, a); b = pc__uf_find(par, b);
    if (a < b) par[b] = a; else if (b < a) par[a] = b;
}

static pc_status pc__sheet_grow(pc__mem *m, pc__sheet *s, int max_runs)
{
    int nc = s->cap ? s->cap * 2 : 1 << 16, k;
    int32_t *nx0, *nx1;
    unsigned char *nink;
    if (s->cap >= max_runs) return PC_ERR_LIMIT;
    if (nc > max_runs) nc = max_runs;
    nx0 = (int32_t *)pc__alloc_n(m, (size_t)nc, sizeof *nx0);
    nx1 = (int32_t *)pc__alloc_n(m, (size_t)nc, sizeof *nx1);
    nink = (unsigned char *)pc__alloc_n(m, (size_t)nc, 1);
    if (!nx0 || !nx1 || !nink) { pc__free(m, nink); pc__free(m, nx1); pc__free(m, nx0); return PC_ERR_NOMEM; }
    for (k = 0; k < s->nr; k++) { nx0[k] = s->x0[k]; nx1[k] = s->x1[k]; nink[k] = s->ink[k]; }
    pc__free(m, s->ink); pc__free(m, s->x1); pc__free(m, s->x0);
    s->x0 = nx0; s->x1 = nx1; s->ink = nink; s->cap = nc;
    return PC_OK;
}

static void pc__sheet_free_all(pc__mem *m, pc__sheet *s)
{
    pc__free(m, s->flag); pc__free(m, s->border);
    pc__free(m, s->filled); pc__free(m, s->area);
    pc__free(m, s->enc); pc__free(m, s->cy1); pc__free(m, s->cx1);
    pc__free(m, s->cy0); pc__free(m, s->cx0); pc__free(m, s->first);
    pc__free(m, s->cid); pc__free(m, s->par); pc__free(m, s->row);
    pc__free(m, s->ink); pc__free(m, s->x1); pc__free(m, s->x0);
    memset(s, 0, sizeof *s);
}

/* Runs of the mask (ink where g < thr, or g > thr when light = 1), labelled. */
static pc_status pc__sheet_label(pc__mem *m, pc__sheet *s, const unsigned char *g, int thr, int light,
                                 int max_runs)
{
    int W = s->W, H = s->H, x, y, c, k;
    pc_status st;
    s->row = (int32_t *)pc__alloc_n(m, (size_t)H + 1, sizeof *s->row);
    if (!s->row) return PC_ERR_NOMEM;
    for (y = 0; y < H; y++) {
        const unsigned char *r = g + (size_t)y * W;
        s->row[y] = s->nr;
        x = 0;
        while (x < W) {
            int v = light ? r[x] > thr : r[x] < thr, e = x + 1;
            while (e < W && (light ? r[e] > thr : r[e] < thr) == v) e++;
            if (s->nr == s->cap && (st = pc__sheet_grow(m, s, max_runs)) != PC_OK) return st;
            s->x0[s->nr] = x; s->x1[s->nr] = e - 1; s->ink[s->nr] = (unsigned char)v;
            s->nr++;
            x = e;
        }
    }
    s->row[H] = s->nr;
    s->par = (int32_t *)pc__alloc_n(m, (size_t)s->nr, sizeof *s->par);
    s->cid = (int32_t *)pc__alloc_n(m, (size_t)s->nr, sizeof *s->cid);
    if (!s->par || !s->cid) return PC_ERR_NOMEM;
    for (k = 0; k < s->nr; k++) s->par[k] = k;
    for (y = 1; y < H; y++) {
        int p = s->row[y - 1], pe = s->row[y], j;
        for (j = s->row[y]; j < s->row[y + 1]; j++) {
            int q;
            while (p < pe && s->x1[p] < s->x0[j] - 1) p++;
            for (q = p; q < pe && s->x0[q] <= s->x1[j] + 1; q++) {
                if (s->ink[q] != s->ink[j]) continue;
                if (s->ink[j] ? 1 : (s->x0[q] <= s->x1[j] && s->x0[j] <= s->x1[q]))
                    pc__uf_union(s->par, q, j);
            }
        }
    }
    /* components in raster order of their first run */
    s->nc = 0;
    for (k = 0; k < s->nr; k++) {
        int32_t rt = pc__uf_find(s->par, k);
        if (rt == k) s->cid[k] = s->nc++;
        else s->cid[k] = s->cid[rt];
    }
    c = s->nc;
    s->first = (int32_t *)pc__alloc_n(m, (size_t)c, sizeof(int32_t));
    s->cx0 = (int32_t *)pc__alloc_n(m, (size_t)c, sizeof(int32_t));
    s->cy0 = (int32_t *)pc__alloc_n(m, (size_t)c, sizeof(int32_t));
    s->cx1 = (int32_t *)pc__alloc_n(m, (size_t)c, sizeof(int32_t));
    s->cy1 = (int32_t *)pc__alloc_n(m, (size_t)c, sizeof(int32_t));
    s->enc = (int32_t *)pc__alloc_n(m, (size_t)c, sizeof(int32_t));
    s->area = (int64_t *)pc__alloc_n(m, (size_t)c, sizeof(int64_t));
    s->filled = (int64_t *)pc__alloc_n(m, (size_t)c, sizeof(int64_t));
    s->border = (unsigned char *)pc__alloc_n(m, (size_t)c, 1);
    s->flag = (unsigned char *)pc__alloc_n(m, (size_t)c, 1);
    if (!s->first || !s->cx0 || !s->cy0 || !s->cx1 || !s->cy1 || !s->enc || !s->area ||
        !s->filled || !s->border || !s->flag) return PC_ERR_NOMEM;
    for (k = 0; k < c; k++) {
        s->first[k] = -1; s->cx0[k] = W; s->cy0[k] = H; s->cx1[k] = -1; s->cy1[k] = -1;
        s->enc[k] = -1; s->area[k] = 0; s->border[k] = 0; s->flag[k] = 0;
    }
    for (y = 0; y < H; y++)
        for (k = s->row[y]; k < s->row[y + 1]; k++) {
            int32_t id = s->cid[k];
            if (s->first[id] < 0) s->first[id] = k;
            if (s->x0[k] < s->cx0[id]) s->cx0[id] = s->x0[k];
            if (s->x1[k] > s->cx1[id]) s->cx1[id] = s->x1[k];
            if (y < s->cy0[id]) s->cy0[id] = y;
            if (y > s->cy1[id]) s->cy1[id] = y;
            s->area[id] += s->x1[k] - s->x0[k] + 1;
            if (y == 0 || y == H - 1 || s->x0[k] == 0 || s->x1[k] == W - 1) s->border[id] = 1;
        }
    /* enclosure: the run before a component's first run lies in the same row
       (unless it starts at x = 0) and belongs to the enclosing component */
    for (k = 0; k < c; k++) {
        int32_t f = s->first[k];
        if (s->x0[f] > 0) s->enc[k] = s->cid[f - 1];
    }
    for (k = 0; k < c; k++) {
        s->filled[k] = s->ink[s->first[k]] ? s->area[k] : 0;
        if (!s->ink[s->first[k]] && s->border[k]) s->enc[k] = -1; /* open paper */
    }
    /* accumulate filled areas upwards (children have larger ids) */
    for (k = c - 1; k >= 0; k--) {
        int32_t h = s->enc[k];
        if (h < 0) continue;
        if (s->ink[s->first[k]]) {           /* ink in paper component h */
            if (s->enc[h] >= 0) s->filled[s->enc[h]] += s->filled[k];
        } else s->filled[h] += s->area[k];    /* a hole of ink component h */
    }
    return PC_OK;
}

/* The ink component enclosing ink component c (through its parent hole), -1 at top level. */
static int32_t pc__sheet_parent(const pc__sheet *s, int32_t c)
{
    int32_t h = s->enc[c];
    return h < 0 ? -1 : s->enc[h];
}

/* ---- test box ------------------------------------------------------------ */

/* Sub-pixel position (in 1/256 px along the walk) where the profile from
   (x, y) stepping (dx, dy) first falls below level; -1 if not within len. */
static int32_t pc__sheet_cross(const unsigned char *g, int W, int H, int x, int y, int dx, int dy,
                               int len, int level)
{
    int k, prev;
    if (x < 0 || y < 0 || x >= W || y >= H) return -1;
    prev = g[(size_t)y * W + x];
    if (prev < level) return -1;
    for (k = 1; k <= len; k++) {
        int nx = x + k * dx, ny = y + k * dy, v;
        if (nx < 0 || ny < 0 || nx >= W || ny >= H) return -1;
        v = g[(size_t)ny * W + nx];
        if (v < level) return (int32_t)((k - 1) * 256 + ((prev - level) * 256 + (prev - v) / 2) / (prev - v));
        prev = v;
    }
    return -1;
}

/* One side of a hole: crossings along the side (vertical side: rows t,
   the position is x; horizontal: columns t, the position is y), walking
   from `inner` (inside the hole) in direction dir, fitted by least squares
   pos(t) = a + b (t - tc); a second pass drops residuals > 1 px. a is in
   1/256 px (absolute), b in px per px. Returns the points used (0: none). */
static int pc__sheet_side(const unsigned char *g, int W, int H, int vertical, int inner, int dir,
                          int t0, int t1, int tc, int level, int len, int32_t *a_q8, pc_real *b)
{
    int pass, n = 0, t, step = (t1 - t0) / 96 + 1;
    int64_t a = 0;
    pc_real bb = 0;
    for (pass = 0; pass < 2; pass++) {
        int64_t S = 0, St = 0, Stt = 0, Sp = 0, Stp = 0, den, num;
        for (t = t0; t <= t1; t += step) {
            int32_t c = vertical ? pc__sheet_cross(g, W, H, inner, t, dir, 0, len, level)
                                 : pc__sheet_cross(g, W, H, t, inner, 0, dir, len, level);
            int64_t pos, dt = t - tc;
            if (c < 0) continue;
            pos = (int64_t)dir * c;
            if (pass == 1) {
                int64_t r = pos - (a + pc_r_round(PC__MUL(PC__MUL(bb, PC_RI((int)dt)), PC_RI(256))));
                if (r > 256 || r < -256) continue;
            }
            S++; St += dt; Stt += dt * dt; Sp += pos; Stp += dt * pos;
        }
        if (S < 8) return 0;
        den = S * Stt - St * St;
        if (den <= 0) return 0;
        num = S * Stp - St * Sp;
#ifdef PANELCUT_FIXED
        bb = (pc_real)(num * 256 / den);             /* Q16.16 of num / den / 256 */
#else
        bb = (pc_real)num / (pc_real)den / 256.0f;
#endif
        a = (Sp * Stt - St * Stp) / den;              /* at t = tc */
        n = (int)S;
    }
    *a_q8 = (int32_t)(a + (int64_t)inner * 256);
    *b = bb;
    return n;
}

/* Measures the hole h of ink component c as a rectangle: sides fitted on the
   raw grey at the mid level of the paper inside and the ink. On success
   fills the corners (tl, tr, br, bl) and the inner sides w, h (px, measured
   perpendicular to the sides), returns 1. */
static int pc__sheet_rect(const pc__sheet *s, const unsigned char *g, int32_t h, int ink,
                          pc_point corner[4], pc_real *w_px, pc_real *h_px)
{
    int W = s->W, H = s->H;
    int hx0 = s->cx0[h], hx1 = s->cx1[h], hy0 = s->cy0[h], hy1 = s->cy1[h];
    int hw = hx1 - hx0 + 1, hh = hy1 - hy0 + 1, xc = (hx0 + hx1) / 2, yc = (hy0 + hy1) / 2;
    int64_t sum = 0; int cnt = 0, x, y, paper, level, len = 24;
    int32_t aL, aR, aT, aB;
    pc_real bL, bR, bT, bB, bv, bh, cv, ch;
    if (hw < 24 || hh < 24) return 0;
    /* paper: mean of the hole 4 px inside its sides, at the side centres */
    for (y = yc - 4; y <= yc + 4; y++) { sum += g[(size_t)y * W + hx0 + 4] + g[(size_t)y * W + hx1 - 4]; cnt += 2; }
    for (x = xc - 4; x <= xc + 4; x++) { sum += g[(size_t)(hy0 + 4) * W + x] + g[(size_t)(hy1 - 4) * W + x]; cnt += 2; }
    paper = (int)(sum / cnt);
    if (paper - ink < 24) return 0;
    level = (paper + ink + 1) / 2;
    if (!pc__sheet_side(g, W, H, 1, hx0 + 3, -1, hy0 + hh / 10, hy1 - hh / 10, yc, level, len, &aL, &bL) ||
        !pc__sheet_side(g, W, H, 1, hx1 - 3, 1, hy0 + hh / 10, hy1 - hh / 10, yc, level, len, &aR, &bR) ||
        !pc__sheet_side(g, W, H, 0, hy0 + 3, -1, hx0 + hw / 10, hx1 - hw / 10, xc, level, len, &aT, &bT) ||
        !pc__sheet_side(g, W, H, 0, hy1 - 3, 1, hx0 + hw / 10, hx1 - hw / 10, xc, level, len, &aB, &bB))
        return 0;
    /* the walks start 3 px inside; a crossing at the start itself means
       the walk began on ink (not a clean box) */
    bv = PC__DIV(bL + bR, PC_RI(2));                   /* dx/dy of the vertical sides */
    bh = PC__DIV(bT + bB, PC_RI(2));                   /* dy/dx of the horizontal sides */
    cv = pc_r_sqrt(PC_RI(1) + PC__MUL(bv, bv));
    ch = pc_r_sqrt(PC_RI(1) + PC__MUL(bh, bh));
    *w_px = PC__DIV(PC_RQ(aR - aL, 256), cv);
    *h_px = PC__DIV(PC_RQ(aB - aT, 256), ch);
    {   /* corners: x = xs + bv (y - yc) on a vertical side, y = ys + bh (x - xc) */
        pc_real xl = PC_RQ(aL, 256), xr = PC_RQ(aR, 256), yt = PC_RQ(aT, 256), yb = PC_RQ(aB, 256);
        pc_real X0 = PC_RI(xc), Y0 = PC_RI(yc);
        int i;
        for (i = 0; i < 4; i++) {
            pc_real xs = (i == 0 || i == 3) ? xl : xr, ys = i < 2 ? yt : yb;
            pc_real bx = (i == 0 || i == 3) ? bL : bR, by = i < 2 ? bT : bB;
            /* x = xs + bx (y - Y0), y = ys + by (x - X0): one substitution
               (|bx by| is tiny for a box) */
            pc_real yy = ys + PC__MUL(by, xs - X0);
            pc_real xx = xs + PC__MUL(bx, yy - Y0);
            yy = ys + PC__MUL(by, xx - X0);
            corner[i].x = xx; corner[i].y = yy;
        }
    }
    return *w_px > PC_RI(16) && *h_px > PC_RI(16);
}

/* ---- seeds and clicks ---------------------------------------------------- */

/* Click candidates on the outline of seed component c (line sheets: ink
   component; fill sheets: the piece, a paper-kind component). k-th try:
   rows at 50, 40, 60, 30, 70 % of the height, left side then right side. */
static int pc__sheet_click(const pc__sheet *s, int32_t c, int fill, int k, int max_run, pc_point *click)
{
    static const int pct[5] = {50, 40, 60, 30, 70};
    int y, side = k % 2, j, best = -1;
    if (k < 0 || k >= 10) return 0;
    y = s->cy0[c] + (s->cy1[c] - s->cy0[c]) * pct[k / 2] / 100;
    if (fill) {
        for (j = s->row[y]; j < s->row[y + 1]; j++)
            if (s->cid[j] == c) { if (best < 0 || side) best = j; if (!side) break; }
        if (best < 0) return 0;
        click->x = PC_RI(side ? s->x1[best] : s->x0[best]);
        click->y = PC_RI(y);
        return 1;
    }
    /* interior runs of c: paper runs whose component is a hole of c */
    for (j = s->row[y]; j < s->row[y + 1]; j++) {
        int32_t h = s->cid[j];
        if (s->ink[j] || s->enc[h] != c) continue;
        if (best < 0 || side) best = j;
        if (!side) break;
    }
    if (best < 0) return 0;
    j = side ? best + 1 : best - 1;             /* the ink run next to it */
    if (j < s->row[y] || j >= s->row[y + 1] || !s->ink[j] || s->cid[j] != c) return 0;
    if (s->x1[j] - s->x0[j] + 1 > max_run) return 0;   /* a blob (text), not a stroke */
    click->x = PC_RQ(s->x0[j] + s->x1[j], 2);
    click->y = PC_RI(y);
    return 1;
}

typedef struct pc__seed { int32_t c; int x0, y0, x1, y1; } pc__seed;

/* Reading order: rows opened by the topmost remaining seed, taking every
   seed whose top lies above its vertical middle; left to right in a row. */
static void pc__sheet_order(pc__seed *sd, int n)
{
    int i, j, done = 0;
    for (i = 1; i < n; i++) {                         /* by top edge, then left */
        pc__seed t = sd[i];
        for (j = i - 1; j >= 0 && (sd[j].y0 > t.y0 || (sd[j].y0 == t.y0 && sd[j].x0 > t.x0)); j--) sd[j + 1] = sd[j];
        sd[j + 1] = t;
    }
    while (done < n) {
        int mid = sd[done].y0 + (sd[done].y1 - sd[done].y0) / 2, e = done + 1;
        while (e < n && sd[e].y0 <= mid) e++;
        for (i = done + 1; i < e; i++) {              /* the row by left edge */
            pc__seed t = sd[i];
            for (j = i - 1; j >= done && sd[j].x0 > t.x0; j--) sd[j + 1] = sd[j];
            sd[j + 1] = t;
        }
        done = e;
    }
}

static int pc__sheet_otsu_levels(const uint32_t *hist, uint32_t total, int *lo, int *hi)
{
    int t = pc__otsu(hist, total), i;
    uint32_t a = 0, ta = 0, b = 0, tb = 0;
    *lo = *hi = t;
    for (i = 0; i < 256; i++) { if (i <= t) ta += hist[i]; else tb += hist[i]; }
    for (i = 0; i <= t; i++) { a += hist[i]; if (a * 2 >= ta) { *lo = i; break; } }
    for (i = t + 1; i < 256; i++) { b += hist[i]; if (b * 2 >= tb) { *hi = i; break; } }
    return t;
}

PCDEF void pc_sheet_free(pc_panel *panels, int n_panels, pc_sheet_result *info)
{
    int i;
    pc_allocator a;
    if (!info) return;
    a = pc__allocator(&info->alloc);
    for (i = 0; panels && i < n_panels; i++) pc_panel_free(&panels[i]);
    if (panels) a.free(a.user, panels);
    if (info->boxes) a.free(a.user, info->boxes);
    info->boxes = NULL;
}

/* One seed's extraction, a job of pc_find_panels: clicks at up to ten
   places on the seed until one gives the same panel as the seed (inside its
   box widened by 4 px and an eighth of each side, covering half its sides).
   Writes only slot i (pans, boxes, st). */
typedef struct pc__sheet_job {
    const pc_image *img;
    const pc__sheet *s;
    const pc__seed *sd;
    int fill, max_run, seeds_only, n;
    pc_extract_params ep;
    pc__sheet_planes planes;   /* lent to each extraction (exact: see pc__window_levels_sheet) */
    const pc_allocator *al;
    pc_allocator out_alloc;
    pc_panel *pans;
    pc_sheet_box *boxes;
    pc_status *st;
} pc__sheet_job;

static void pc__sheet_job_run(void *ctx, int i)
{
    pc__sheet_job *J = (pc__sheet_job *)ctx;
    const pc__seed *q;
    pc_sheet_box *bx;
    pc_status last = PC_ERR_NO_EDGE;
    int tries;
    if (i < 0 || i >= J->n) return;
    q = &J->sd[i];
    bx = &J->boxes[i];
    memset(bx, 0, sizeof *bx);
    memset(&J->pans[i], 0, sizeof J->pans[i]);
    if (J->ep.progress && J->ep.progress(J->ep.progress_user, PC_STAGE_SHEET, i, J->n)) {
        J->st[i] = PC_ERR_CANCELLED; return;
    }
    for (tries = 0; tries < 10; tries++) {
        pc_point ck;
        pc_panel pn;
        int j, tx, ty;
        pc_real bx0, by0, bx1, by1;
        if (!pc__sheet_click(J->s, q->c, J->fill, tries, J->max_run, &ck)) continue;
        bx->click = ck;
        bx->seed_x0 = q->x0; bx->seed_y0 = q->y0; bx->seed_x1 = q->x1; bx->seed_y1 = q->y1;
        bx->status = PC_OK;
        if (J->seeds_only) {
            bx->x0 = PC_RI(q->x0); bx->y0 = PC_RI(q->y0); bx->x1 = PC_RI(q->x1); bx->y1 = PC_RI(q->y1);
            memset(&pn, 0, sizeof pn);
            pn.click = ck; pn.alloc = J->out_alloc;
            J->pans[i] = pn;
            J->st[i] = PC_OK;
            return;
        }
        last = pc__extract(J->img, ck, &J->ep, J->al, &pn, &J->planes);
        if (last == PC_ERR_CANCELLED || last == PC_ERR_NOMEM) { J->st[i] = last; return; }
        if (last != PC_OK) continue;
        bx0 = bx1 = pn.boundary[0].x; by0 = by1 = pn.boundary[0].y;
        for (j = 1; j < pn.n_boundary; j++) {
            if (pn.boundary[j].x < bx0) bx0 = pn.boundary[j].x;
            if (pn.boundary[j].x > bx1) bx1 = pn.boundary[j].x;
            if (pn.boundary[j].y < by0) by0 = pn.boundary[j].y;
            if (pn.boundary[j].y > by1) by1 = pn.boundary[j].y;
        }
        /* the seed's ink may miss a piece's edge by a few percent (a cut
           piece's shadowed or printed edge falls below the sheet's
           threshold): 4 px plus an eighth of the seed's side; written
           without passing 32767 (a seed at the far edge of a 32767 px
           image in the fixed build) */
        tx = 4 + (q->x1 - q->x0) / 8; ty = 4 + (q->y1 - q->y0) / 8;
        if (bx0 < PC_RI(q->x0 - tx) || by0 < PC_RI(q->y0 - ty) || bx1 - PC_RI(tx) > PC_RI(q->x1) ||
            by1 - PC_RI(ty) > PC_RI(q->y1) || bx1 - bx0 < PC_RI(q->x1 - q->x0) / 2 ||
            by1 - by0 < PC_RI(q->y1 - q->y0) / 2) {
            pc_panel_free(&pn);
            continue;
        }
        bx->x0 = bx0; bx->y0 = by0; bx->x1 = bx1; bx->y1 = by1;
        J->pans[i] = pn;
        J->st[i] = PC_OK;
        return;
    }
    memset(bx, 0, sizeof *bx);
    J->st[i] = last == PC_OK ? PC_ERR_OPEN_TRACE : last;
}

PCDEF pc_status pc_find_panels(const pc_image *img, const pc_sheet_params *params, const pc_allocator *al,
                               pc_panel **panels_out, int *n_out, pc_sheet_result *info)
{
    pc_sheet_params p;
    pc__mem m;
    pc__sheet s;
    pc_status st;
    unsigned char *greybuf = NULL, *sm = NULL;
    const unsigned char *grey;
    int W, H, i, k, thr, fill, paper, ink, nseed = 0, npan = 0, max_run;
    uint32_t hist[256];
    pc__seed *sd = NULL;
    int32_t *bighole = NULL;
    pc_panel *pans = NULL;
    pc_sheet_box *boxes = NULL;
    pc_real scale, tbw, tbh, min_side, min_area;
    int64_t min_side_px, min_area_px;

    if (!panels_out || !n_out || !info) return PC_ERR_ARG;
    *panels_out = NULL; *n_out = 0;
    memset(info, 0, sizeof *info);
    memset(&s, 0, sizeof s);
    st = pc_image_check(img);
    if (st != PC_OK) return st;
    memset(&p, 0, sizeof p);
    if (params) p = *params;
    if (p.extract.px_per_mm < 0 || p.extract.px_per_mm > PC_RI(1000)) return PC_ERR_RANGE;
    if (p.test_box_w_mm < 0 || p.test_box_h_mm < 0 || p.min_side_mm < 0 || p.min_area_mm2 < 0 ||
        p.max_panels < 0 || p.max_runs < 0) return PC_ERR_RANGE;
    if ((unsigned)p.extract.edge > (unsigned)PC_EDGE_FILL) return PC_ERR_RANGE;
#ifndef PANELCUT_FIXED
    if (p.extract.px_per_mm != p.extract.px_per_mm || p.test_box_w_mm != p.test_box_w_mm ||
        p.test_box_h_mm != p.test_box_h_mm || p.min_side_mm != p.min_side_mm ||
        p.min_area_mm2 != p.min_area_mm2) return PC_ERR_RANGE;
#endif
    tbw = p.test_box_w_mm > 0 ? p.test_box_w_mm : PC_RI(100);
    tbh = p.test_box_h_mm > 0 ? p.test_box_h_mm : PC_RI(50);
    if ((p.test_box_w_mm > 0) != (p.test_box_h_mm > 0)) return PC_ERR_RANGE;
    min_side = p.min_side_mm > 0 ? p.min_side_mm : PC_RI(12);
    min_area = p.min_area_mm2 > 0 ? p.min_area_mm2 : PC_RI(1500);
    if (!p.max_panels) p.max_panels = 256;
    if (!p.max_runs) p.max_runs = 1 << 23;
    W = img->width; H = img->height;
    m = pc__mem_make(al, p.extract.max_memory);
    info->alloc = m.a;
    s.W = W; s.H = H;

    if (p.extract.progress && p.extract.progress(p.extract.progress_user, PC_STAGE_SHEET, 0, 1))
        return PC_ERR_CANCELLED;
    if (img->channels == 1 && img->stride == W) grey = img->data;
    else {
        greybuf = (unsigned char *)pc__alloc_n(&m, (size_t)W, (size_t)H);
        if (!greybuf) { st = PC_ERR_NOMEM; goto fail; }
        st = pc_grey(img, greybuf, W);
        if (st != PC_OK) goto fail;
        grey = greybuf;
    }
    sm = (unsigned char *)pc__alloc_n(&m, (size_t)W, (size_t)H);
    if (!sm) { st = PC_ERR_NOMEM; goto fail; }
    { pc_allocator ma = pc__mem_view(&m);
      st = pc_gaussian_u8(grey, W, H, W, sm, W, PC_RI(1), &ma); }
    if (st != PC_OK) goto fail;

    /* levels and mode */
    pc__hist_u8(sm, (size_t)W * H, hist);   /* W * H < 2^30 by PC_MAX_SIDE */
    {
        uint32_t acc = 0, n = (uint32_t)W * (uint32_t)H, dark = 0;
        int med = 255, p02 = 0, lo, hi, t;
        for (i = 0; i < 256; i++) { acc += hist[i]; if (acc * 2 >= n) { med = i; break; } }
        acc = 0;
        for (i = 0; i < 256; i++) { acc += hist[i]; if ((uint64_t)acc * 1000 >= (uint64_t)n * 2) { p02 = i; break; } }
        t = pc__sheet_otsu_levels(hist, n, &lo, &hi);
        for (i = 0; i <= t; i++) dark += hist[i];
        fill = p.extract.edge == PC_EDGE_FILL ? 1 : p.extract.edge == PC_EDGE_LINE ? 0 :
               (uint64_t)dark * 100 > (uint64_t)n * 20 && hi - lo >= 16;
        if (fill) { paper = hi; ink = lo; }
        else { paper = med; ink = p02; }
        if (paper - ink < (fill ? 16 : 24)) { st = PC_ERR_FLAT; goto fail; }
        thr = (paper + ink + 1) / 2;
    }
    info->edge = fill ? PC_EDGE_FILL : PC_EDGE_LINE;
    info->paper = paper; info->ink = ink; info->threshold = thr;

    /* dark runs (ink, or the table and the print of a fill sheet) */
    st = pc__sheet_label(&m, &s, sm, thr, 0, p.max_runs);
    if (st != PC_OK) goto fail;
    info->runs = s.nr; info->components = s.nc;
    /* fill: a piece's filled area takes in the print nested in it */
    if (fill) {
        for (k = 0; k < s.nc; k++) if (!s.ink[s.first[k]]) s.filled[k] = s.area[k];
        for (k = s.nc - 1; k >= 0; k--)
            if (s.ink[s.first[k]] && s.enc[k] >= 0 && s.enc[s.enc[k]] >= 0) s.filled[s.enc[k]] += s.filled[k];
    }
    if (p.extract.progress && p.extract.progress(p.extract.progress_user, PC_STAGE_SHEET, 0, 1))
        { st = PC_ERR_CANCELLED; goto fail; }

    bighole = (int32_t *)pc__alloc_n(&m, (size_t)s.nc, sizeof *bighole);
    if (!bighole) { st = PC_ERR_NOMEM; goto fail; }
    for (k = 0; k < s.nc; k++) bighole[k] = -1;
    for (k = 0; k < s.nc; k++)
        if (!s.ink[s.first[k]] && s.enc[k] >= 0) {
            int32_t c = s.enc[k];
            if (bighole[c] < 0 || s.area[k] > s.area[bighole[c]]) bighole[c] = k;
        }

    /* test box: a ring of ink round a rectangular paper hole of the aspect */
    {
        pc_real best_err = PC_RI(1);
        pc_real want = PC__DIV(tbw, tbh);
        for (k = 0; k < s.nc; k++) {
            int32_t h = bighole[k];
            int64_t bw, bh;
            pc_point cr[4];
            pc_real wpx, hpx, asp, err;
            if (!s.ink[s.first[k]] || h < 0) continue;
            bw = s.cx1[h] - s.cx0[h] + 1; bh = s.cy1[h] - s.cy0[h] + 1;
            if (bw < 24 || bh < 24 || s.area[h] * 10 < bw * bh * 7) continue;      /* rectangular */
            if (s.area[k] * 5 > s.area[h]) continue;                               /* a thin ring */
            asp = PC_RQ(bw, bh);
            err = PC__DIV(asp - want, want);
            if (pc_r_abs(err) > PC_RQ(1, 10)) continue;
            if (!pc__sheet_rect(&s, grey, h, ink, cr, &wpx, &hpx)) continue;
            asp = PC__DIV(wpx, hpx);
            err = pc_r_abs(PC__DIV(asp - want, want));
            if (err > PC_RQ(15, 1000)) continue;
            if (p.extract.px_per_mm > 0) {
                pc_real e = PC__DIV(wpx, PC__MUL(tbw, p.extract.px_per_mm)) - PC_RI(1);
                if (pc_r_abs(e) > PC_RQ(5, 100)) continue;
            }
            if (err < best_err) {
                best_err = err;
                info->test_box_found = 1;
                for (i = 0; i < 4; i++) info->test_box[i] = cr[i];
                info->test_box_w_px = wpx; info->test_box_h_px = hpx;
                info->test_box_px_per_mm = PC__DIV(PC__DIV(wpx, tbw) + PC__DIV(hpx, tbh), PC_RI(2));
                for (i = 0; i < s.nc; i++) s.flag[i] &= (unsigned char)~PC__SF_BOX;
                s.flag[k] |= PC__SF_BOX;
            }
        }
    }
    if (p.extract.px_per_mm > 0) { scale = p.extract.px_per_mm; info->scale_source = PC_SCALE_CALLER; }
    else if (info->test_box_found) { scale = info->test_box_px_per_mm; info->scale_source = PC_SCALE_TEST_BOX; }
    else { scale = 0; info->scale_source = PC_SCALE_NONE; }
    info->px_per_mm = scale;
    {   /* sizes in px (2 px/mm when the scale is unknown) */
        pc_real sc = scale > 0 ? scale : PC_RI(2);
        min_side_px = pc_r_round(PC__MUL(min_side, sc));
        int64_t s8 = pc_r_round(PC__MUL(sc, PC_RI(16)));          /* px/mm in 1/16 */
        min_area_px = (int64_t)pc_r_round(min_area) * s8 * s8 / 256;
        if (min_side_px < 8) min_side_px = 8;
        if (min_area_px < 200) min_area_px = 200;
        max_run = pc_r_round(PC__MUL(sc, PC_RI(3))) + 6;   /* a stroke is < 3 mm wide */
    }

    /* seeds */
    sd = (pc__seed *)pc__alloc_n(&m, (size_t)p.max_panels + 1, sizeof *sd);
    if (!sd) { st = PC_ERR_NOMEM; goto fail; }
    for (k = 0; k < s.nc; k++) {
        int is_ink = s.ink[s.first[k]];
        int64_t bw = s.cx1[k] - s.cx0[k] + 1, bh = s.cy1[k] - s.cy0[k] + 1;
        if (fill) {
            if (is_ink || s.enc[k] < 0) continue;                 /* a light region off the border */
        } else {
            if (!is_ink || s.filled[k] - s.area[k] < s.area[k] * 3 / 2) continue;   /* closed */
            if (s.flag[k] & PC__SF_BOX) continue;
        }
        info->closed++;
        if (bw < min_side_px || bh < min_side_px || s.filled[k] < min_area_px) { info->rejected_small++; continue; }
        if (!fill && bw * 10 >= (int64_t)W * 9 && bh * 10 >= (int64_t)H * 9 && s.filled[k] * 10 >= bw * bh * 9)
            s.flag[k] |= PC__SF_FRAME;   /* a border, if it holds another seed */
        s.flag[k] |= PC__SF_SEED;
    }
    /* a frame that encloses another seed is the sheet's border, not a panel */
    for (k = 0; k < s.nc && !fill; k++) {
        int32_t q = pc__sheet_parent(&s, k);
        int depth = 0;
        if (!(s.flag[k] & PC__SF_SEED) || (s.flag[k] & PC__SF_FRAME)) continue;
        while (q >= 0 && depth++ < 4096) {
            if (s.flag[q] & PC__SF_FRAME) { s.flag[q] &= (unsigned char)~PC__SF_SEED; break; }
            q = pc__sheet_parent(&s, q);
        }
    }
    for (k = 0; k < s.nc; k++)
        if ((s.flag[k] & PC__SF_FRAME) && !(s.flag[k] & PC__SF_SEED)) continue;
        else s.flag[k] &= (unsigned char)~PC__SF_FRAME;
    /* nesting: drop a seed inside another seed (frames are transparent) */
    for (k = 0; k < s.nc; k++) {
        int32_t q;
        int depth = 0;
        if (!(s.flag[k] & PC__SF_SEED)) continue;
        q = fill ? s.enc[k] : pc__sheet_parent(&s, k);
        while (q >= 0 && depth < 4096) {
            if (fill) {   /* the ink comp enclosing a piece; then the piece holding it */
                int32_t h = s.enc[q];
                if (h >= 0 && (s.flag[h] & PC__SF_SEED)) break;
                q = h >= 0 ? s.enc[h] : -1;
            } else {
                if (s.flag[q] & PC__SF_SEED) break;
                q = pc__sheet_parent(&s, q);
            }
            depth++;
        }
        if (q >= 0 && depth < 4096) { s.flag[k] &= (unsigned char)~PC__SF_SEED; info->rejected_nested++; continue; }
        if (nseed >= p.max_panels) { st = PC_ERR_LIMIT; goto fail; }
        sd[nseed].c = k;
        sd[nseed].x0 = s.cx0[k]; sd[nseed].y0 = s.cy0[k]; sd[nseed].x1 = s.cx1[k]; sd[nseed].y1 = s.cy1[k];
        nseed++;
    }
    info->seeds = nseed;
    pc__sheet_order(sd, nseed);

    /* extraction */
    if (nseed) {
        pans = (pc_panel *)pc__alloc_out(&m, (size_t)nseed, sizeof *pans);
        boxes = (pc_sheet_box *)pc__alloc_out(&m, (size_t)nseed, sizeof *boxes);
        if (!pans || !boxes) { st = PC_ERR_NOMEM; goto fail; }
        memset(pans, 0, (size_t)nseed * sizeof *pans);
        memset(boxes, 0, (size_t)nseed * sizeof *boxes);
    }
    if (nseed) {   /* one job per seed (pc__sheet_job), then the panels in order */
        pc__sheet_job job;
        job.img = img; job.s = &s; job.sd = sd; job.fill = fill; job.max_run = max_run;
        job.ep = p.extract;
        /* panels on threads: each extraction in turn (no parallel for
           inside a job of another) */
        if (p.parallel.run) memset(&job.ep.parallel, 0, sizeof job.ep.parallel);
        job.ep.px_per_mm = scale;
        job.ep.edge = fill ? PC_EDGE_FILL : PC_EDGE_LINE;
        job.planes.grey = grey; job.planes.sm = sm; job.planes.hist = hist;
        job.al = al; job.out_alloc = m.a; job.seeds_only = p.seeds_only; job.n = nseed;
        job.pans = pans; job.boxes = boxes;
        job.st = (pc_status *)pc__alloc_n(&m, (size_t)nseed, sizeof *job.st);
        if (!job.st) { st = PC_ERR_NOMEM; goto fail; }
        for (i = 0; i < nseed; i++) job.st[i] = PC_ERR_CANCELLED;   /* not run */
        if (p.parallel.run) p.parallel.run(p.parallel.user, nseed, pc__sheet_job_run, &job);
        else   /* in turn: the first cancel or lack of memory ends the run */
            for (i = 0; i < nseed; i++) {
                pc__sheet_job_run(&job, i);
                if (job.st[i] == PC_ERR_CANCELLED || job.st[i] == PC_ERR_NOMEM) break;
            }
        for (i = 0; i < nseed; i++)   /* a cancel or no memory in any job fails the call */
            if (job.st[i] == PC_ERR_CANCELLED || job.st[i] == PC_ERR_NOMEM) { st = job.st[i]; break; }
        if (i < nseed) {
            for (i = 0; i < nseed; i++) if (job.st[i] == PC_OK) pc_panel_free(&pans[i]);
            pc__free(&m, job.st);
            goto fail;
        }
        for (i = 0; i < nseed; i++) {
            if (job.st[i] != PC_OK) { info->failed++; continue; }
            pans[npan] = pans[i];
            boxes[npan] = boxes[i];
            boxes[npan].id = npan + 1;
            npan++;
        }
        for (i = npan; i < nseed; i++) { memset(&pans[i], 0, sizeof pans[i]); memset(&boxes[i], 0, sizeof boxes[i]); }
        pc__free(&m, job.st);
    }
    if (p.extract.progress && p.extract.progress(p.extract.progress_user, PC_STAGE_SHEET, nseed, nseed))
        { st = PC_ERR_CANCELLED; goto fail; }
    pc__free(&m, sd);
    pc__free(&m, bighole);
    pc__sheet_free_all(&m, &s);
    pc__free(&m, sm);
    pc__free(&m, greybuf);
    if (!npan) {
        if (pans) m.a.free(m.a.user, pans);
        if (boxes) m.a.free(m.a.user, boxes);
        pans = NULL; boxes = NULL;
    }
    info->boxes = boxes;
    *panels_out = pans; *n_out = npan;
    return PC_OK;
fail:
    for (i = 0; pans && i < npan; i++) pc_panel_free(&pans[i]);
    if (pans) m.a.free(m.a.user, pans);
    if (boxes) m.a.free(m.a.user, boxes);
    pc__free(&m, sd);
    pc__free(&m, bighole);
    pc__sheet_free_all(&m, &s);
    pc__free(&m, sm);
    pc__free(&m, greybuf);
    {
        pc_allocator keep = info->alloc;
        memset(info, 0, sizeof *info);
        info->alloc = keep;
    }
    return st;
}
/* ==== SHEET-END */

/* ==== WRITERS-BEGIN */
/* ==== writers: pc_write_json, pc_write_svg, pc_write_dxf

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

/* area_px: pc_panel.area, except in the fixed build where Q16.16 has
   saturated it (panels over 32767 px^2): the curves' area from its 64-bit
   sum, to 2 decimals (rounded half away from zero). */
#ifdef PANELCUT_FIXED
/* a Q32.32 value to 2 decimals (rounded half away from zero); 0 if too big */
static int pc__out_w2(pc__out *o, pc__w a)
{
    char s[40];
    int neg = a < 0;
    uint64_t u = neg ? (uint64_t)0 - (uint64_t)a : (uint64_t)a;
    uint64_t q = (u >> 32) * 100 + (((u & 0xffffffffu) * 100 + ((uint64_t)1 << 31)) >> 32);
    if (q >= ((uint64_t)1 << 62)) return 0;
    pc__out_mem(o, s, pc__fmt_scaled(neg ? -(int64_t)q : (int64_t)q, 2, s));
    return 1;
}
#endif

static void pc__out_area(pc__out *o, const pc_panel *p)
{
#ifdef PANELCUT_FIXED
    if (p->n_segments > 0 && p->segments && (p->area >= PC_REAL_MAX || p->area <= -PC_REAL_MAX) &&
        pc__out_w2(o, pc__bz_chain_area_w(p->segments, p->n_segments))) return;
#endif
    pc__out_real(o, p->area, 2, "null");
}

/* perimeter_px: pc_panel.perimeter, except in the fixed build where Q16.16
   has saturated it (panels over 32767 px): the curves' length from its
   64-bit sum. */
static void pc__out_perimeter(pc__out *o, const pc_panel *p)
{
#ifdef PANELCUT_FIXED
    if (p->n_segments > 0 && p->segments && p->perimeter >= PC_REAL_MAX &&
        pc__out_w2(o, pc__bz_chain_length_w(p->segments, p->n_segments))) return;
#endif
    pc__out_real(o, p->perimeter, 2, "null");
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
#define PC__WR_MAX_PANEL (1 << 20) /* fine outline samples per panel */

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
/* The outline as a stream of fine samples (consecutive ones at most 0.95 px
   apart, on the curves) thinned greedily: a sample is written only when
   the next one would be more than 0.95 px from the last written one, so the
   written points are fine samples themselves and stay within 0.95 px of
   each other. Forced points (segment joins, boundary vertices) are always
   written; exact repeats are skipped; the closing point is not repeated. */
typedef struct pc__wr_poly {
    pc__out *o;
    int n, has_pend;
    pc_point first, last, pend;
    /* NULL: JSON "[x, y]" items; otherwise called once per written point */
    void (*put)(void *ctx, pc_point q);
    void *ctx;
} pc__wr_poly;

static int pc__wr_far(pc_point a, pc_point b)
{
    pc_real dx = pc_r_sub(b.x, a.x), dy = pc_r_sub(b.y, a.y);
    return pc_r_add(pc_r_mul(dx, dx), pc_r_mul(dy, dy)) > PC_RQ(361, 400); /* 0.95^2 */
}

static void pc__wr_emit(pc__wr_poly *w, pc_point q)
{
    if (w->n > 0) {
        if ((q.x == w->last.x && q.y == w->last.y) || (q.x == w->first.x && q.y == w->first.y))
            return;
        if (!w->put) pc__out_str(w->o, ", ");
    } else w->first = q;
    if (w->put) w->put(w->ctx, q);
    else pc__out_jpt(w->o, q);
    w->last = q;
    w->n++;
}

static void pc__wr_sample(pc__wr_poly *w, pc_point q, int forced)
{
    if (w->n > 0 && w->has_pend && pc__wr_far(w->last, q)) pc__wr_emit(w, w->pend);
    w->has_pend = 0;
    if (forced || w->n == 0) { pc__wr_emit(w, q); return; }
    if (pc__wr_far(w->last, q)) { pc__wr_emit(w, q); return; } /* not expected */
    w->pend = q;
    w->has_pend = 1;
}

static void pc__wr_close(pc__wr_poly *w)
{
    if (w->n > 0 && w->has_pend && pc__wr_far(w->last, w->first)) pc__wr_emit(w, w->pend);
    w->has_pend = 0;
}

static void pc__wr_outline(pc__out *o, const pc_panel *p, void (*put)(void *, pc_point), void *ctx)
{
    int i, j, k;
    pc__wr_poly w;
    w.o = o;
    w.put = put;
    w.ctx = ctx;
    w.n = w.has_pend = 0;
    w.first = w.last = w.pend = pc_point_make(0, 0);
    if (p->n_segments > 0) {
        for (i = 0; i < p->n_segments && !o->failed; i++) {
            const pc_bezier *s = &p->segments[i];
            k = pc__wr_seg_steps(s);
            pc__wr_sample(&w, s->p[0], 1);
            for (j = 1; j < k && !o->failed; j++) pc__wr_sample(&w, pc__wr_cubic(s, j, k), 0);
        }
    } else {
        for (i = 0; i < p->n_boundary && !o->failed; i++) {
            pc_point a = p->boundary[i], b = p->boundary[(i + 1) % p->n_boundary];
            k = pc__wr_steps(pc__wr_len(a, b), 1);
            pc__wr_sample(&w, a, 1);
            for (j = 1; j < k && !o->failed; j++) pc__wr_sample(&w, pc__wr_lerp_pt(a, b, j, k), 0);
        }
    }
    pc__wr_close(&w);
}

static pc_status pc__wr_check(const pc_sheet_info *sheet, const pc_panel *panels, int n_panels,
                              pc_write_fn write)
{
    int i;
    if (!sheet || !write || n_panels < 0 || (n_panels > 0 && !panels)) return PC_ERR_ARG;
    if (sheet->width < 0 || sheet->height < 0) return PC_ERR_ARG;
    for (i = 0; i < n_panels; i++) {
        const pc_panel *p = &panels[i];
        int64_t steps = 0;
        int j;
        if (p->n_segments < 0 || p->n_darts < 0 || p->n_boundary < 0) return PC_ERR_ARG;
        if ((p->n_segments > 0 && !p->segments) || (p->n_darts > 0 && !p->darts) ||
            (p->n_segments == 0 && p->n_boundary > 0 && !p->boundary))
            return PC_ERR_ARG;
        if (p->n_notches < 0 || (p->n_notches > 0 && !p->notches)) return PC_ERR_ARG;
        /* bounded output: a panel's outline takes at most PC__WR_MAX_PANEL
           fine samples (a perimeter of about 330 000 px), checked before
           anything is written; a few wild control points cannot make
           gigabytes */
        for (j = 0; j < p->n_segments && steps <= PC__WR_MAX_PANEL; j++) steps += pc__wr_seg_steps(&p->segments[j]);
        if (p->n_segments == 0)
            for (j = 0; j < p->n_boundary && steps <= PC__WR_MAX_PANEL; j++)
                steps += pc__wr_steps(pc__wr_len(p->boundary[j], p->boundary[(j + 1) % p->n_boundary]), 1);
        if (steps > PC__WR_MAX_PANEL) return PC_ERR_LIMIT;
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
        pc__wr_outline(&o, p, NULL, NULL);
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
        pc__out_str(&o, "],\n   \"notches\": [");
        for (j = 0; j < p->n_notches && p->notches && !o.failed; j++) {
            pc__out_str(&o, j ? ", {\"at\": " : "{\"at\": ");
            pc__out_jpt(&o, p->notches[j].at);
            pc__out_str(&o, ", \"dir\": [");
            pc__out_real(&o, p->notches[j].dir.x, 4, "0");
            pc__out_str(&o, ", ");
            pc__out_real(&o, p->notches[j].dir.y, 4, "0");
            pc__out_str(&o, "]}");
        }
        pc__out_str(&o, "],\n   \"area_px\": ");
        pc__out_area(&o, p);
        pc__out_str(&o, ", \"perimeter_px\": ");
        pc__out_perimeter(&o, p);
        pc__out_str(&o, "}");
    }
    pc__out_str(&o, n_panels ? "]}\n" : "]}\n");
    return pc__out_end(&o);
}

/* A notch as a line from the cutting line into the panel: 5 mm (12 px
   without a scale), as the SVG and DXF writers draw it. */
static pc_real pc__notch_len(const pc_sheet_info *sheet)
{
    return sheet->px_per_mm > 0 ? PC__MUL(sheet->px_per_mm, PC_RI(5)) : PC_RI(12);
}

static pc_point pc__notch_tip(const pc_notch *q, pc_real len)
{
    return pc_point_make(pc_r_add(q->at.x, PC__MUL(len, q->dir.x)), pc_r_add(q->at.y, PC__MUL(len, q->dir.y)));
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
        for (j = 0; j < p->n_notches && p->notches && !g.o.failed; j++) {
            pc_real len = pc__notch_len(sheet);
            pc__out_str(&g.o, "<path id=\"panel-");
            pc__out_int(&g.o, i);
            pc__out_str(&g.o, "-notch-");
            pc__out_int(&g.o, j);
            pc__out_str(&g.o, "\" class=\"notch\" stroke=\"#2ca02c\" d=\"M ");
            pc__svg_pt(&g, p->notches[j].at);
            pc__out_str(&g.o, " L ");
            pc__svg_pt(&g, pc__notch_tip(&p->notches[j], len));
            pc__out_str(&g.o, "\"/>\n");
        }
    }
    pc__out_str(&g.o, "</g>\n</svg>\n");
    return pc__out_end(&g.o);
}
/* DXF R12 (AC1009), ASCII, CR LF line ends, for pattern CAD (AAMA / ASTM
   D6673 layers; see panelcut.h). Coordinates: x / s, (H - 1 - y) / s with
   s = px_per_mm (mm) or 1 (px), 4 decimals. */
typedef struct pc__dxf { pc__out o; pc_real scale, top; int mm; } pc__dxf;

static void pc__dxf_code(pc__dxf *d, int code)
{
    pc__out_str(&d->o, code < 10 ? "  " : code < 100 ? " " : "");
    pc__out_int(&d->o, code);
    pc__out_str(&d->o, "\r\n");
}

static void pc__dxf_str(pc__dxf *d, int code, const char *s)
{
    pc__dxf_code(d, code);
    pc__out_str(&d->o, s);
    pc__out_str(&d->o, "\r\n");
}

static void pc__dxf_int(pc__dxf *d, int code, long v)
{
    pc__dxf_code(d, code);
    pc__out_int(&d->o, v);
    pc__out_str(&d->o, "\r\n");
}

/* A value already in DXF units. */
static void pc__dxf_num(pc__dxf *d, int code, pc_real v)
{
    pc__dxf_code(d, code);
    pc__out_real(&d->o, v, 4, "0");
    pc__out_str(&d->o, "\r\n");
}

static pc_point pc__dxf_map(const pc__dxf *d, pc_point p)
{
    pc_real y = pc_r_sub(d->top, p.y);
    if (!d->mm) return pc_point_make(p.x, y);
    return pc_point_make(pc_r_div(p.x, d->scale), pc_r_div(y, d->scale));
}

/* 10/20/30 (or 11/21/31 with base 11) of an image point. */
static void pc__dxf_xy(pc__dxf *d, int base, pc_point p)
{
    pc_point q = pc__dxf_map(d, p);
    pc__dxf_num(d, base, q.x);
    pc__dxf_num(d, base + 10, q.y);
    pc__dxf_num(d, base + 20, 0);
}

static void pc__dxf_vertex(void *ctx, pc_point q)
{
    pc__dxf *d = (pc__dxf *)ctx;
    pc__dxf_str(d, 0, "VERTEX");
    pc__dxf_str(d, 8, "1");
    pc__dxf_xy(d, 10, q);
}

static void pc__dxf_point(pc__dxf *d, const char *layer, pc_point p)
{
    pc__dxf_str(d, 0, "POINT");
    pc__dxf_str(d, 8, layer);
    pc__dxf_xy(d, 10, p);
}

static void pc__dxf_text(pc__dxf *d, pc_point at_dxf, pc_real height, const char *a, int num)
{
    char s[64];
    size_t n = strlen(a);
    if (n > 40) n = 40;
    memcpy(s, a, n);
    n += pc__fmt_scaled((int64_t)num, 0, s + n);
    s[n] = 0;
    pc__dxf_str(d, 0, "TEXT");
    pc__dxf_str(d, 8, "1");
    pc__dxf_num(d, 10, at_dxf.x);
    pc__dxf_num(d, 20, at_dxf.y);
    pc__dxf_num(d, 30, 0);
    pc__dxf_num(d, 40, height);
    pc__dxf_str(d, 1, s);
}

/* A direction scaled so its larger component is +-1 (0 when it is zero). */
static int pc__dxf_dir(pc_point a, pc_point b, pc_point *u)
{
    pc_real dx = pc_r_sub(b.x, a.x), dy = pc_r_sub(b.y, a.y);
    pc_real m = pc_r_abs(dx) > pc_r_abs(dy) ? pc_r_abs(dx) : pc_r_abs(dy);
    if (!(m > 0)) return 0;
    *u = pc_point_make(pc_r_div(dx, m), pc_r_div(dy, m));
    return 1;
}

/* The chain's direction arriving at the end of segs[i] (from the nearest
   segment before that is not a point) or, out = 1, leaving the start of
   segs[i] (from the nearest one after); 0 when every segment is a point. */
static int pc__dxf_tangent(const pc_bezier *segs, int n, int i, int out, pc_point *u)
{
    int k;
    for (k = 0; k < n; k++) {
        const pc_bezier *b = &segs[((out ? i + k : i - k) % n + n) % n];
        if (out ? pc__dxf_dir(b->p[0], b->p[1], u) || pc__dxf_dir(b->p[0], b->p[2], u) ||
                      pc__dxf_dir(b->p[0], b->p[3], u)
                : pc__dxf_dir(b->p[2], b->p[3], u) || pc__dxf_dir(b->p[1], b->p[3], u) ||
                      pc__dxf_dir(b->p[0], b->p[3], u))
            return 1;
    }
    return 0;
}

/* Is the join at the start of segs[i] smooth (tangents within ~8 degrees)? */
static int pc__dxf_smooth(const pc_bezier *segs, int n, int i)
{
    pc_point u, v;
    pc_real cr, dt, uu, vv;
    if (!pc__dxf_tangent(segs, n, i - 1, 0, &u) || !pc__dxf_tangent(segs, n, i, 1, &v)) return 0;
    cr = pc_r_sub(pc_r_mul(u.x, v.y), pc_r_mul(u.y, v.x));
    dt = pc_r_add(pc_r_mul(u.x, v.x), pc_r_mul(u.y, v.y));
    uu = pc_r_add(pc_r_mul(u.x, u.x), pc_r_mul(u.y, u.y));
    vv = pc_r_add(pc_r_mul(v.x, v.x), pc_r_mul(v.y, v.y));
    /* sin^2 < 0.02 (8.1 degrees); |u|^2, |v|^2 <= 2 so nothing overflows */
    return dt > 0 && pc_r_mul(cr, cr) < pc_r_mul(PC_RQ(2, 100), pc_r_mul(uu, vv));
}

static int pc__dxf_near(pc_point a, pc_point b)
{
    return pc_r_abs(pc_r_sub(a.x, b.x)) < PC_RQ(1, 20) && pc_r_abs(pc_r_sub(a.y, b.y)) < PC_RQ(1, 20);
}

static int pc__dxf_is_dart_point(const pc_panel *p, pc_point q)
{
    int j;
    for (j = 0; j < p->n_darts; j++)
        if (pc__dxf_near(q, p->darts[j].apex) || pc__dxf_near(q, p->darts[j].legs[0]) ||
            pc__dxf_near(q, p->darts[j].legs[1]))
            return 1;
    return 0;
}

static void pc__dxf_bbox_add(pc_point q, int *any, pc_point *lo, pc_point *hi)
{
#ifndef PANELCUT_FIXED
    if (q.x != q.x || q.y != q.y) return; /* NaN */
#endif
    if (!*any) { *lo = *hi = q; *any = 1; return; }
    if (q.x < lo->x) lo->x = q.x;
    if (q.y < lo->y) lo->y = q.y;
    if (q.x > hi->x) hi->x = q.x;
    if (q.y > hi->y) hi->y = q.y;
}

/* Image-px bounding box of a panel's curves' control points (or boundary). */
static int pc__dxf_bbox(const pc_panel *p, pc_point *lo, pc_point *hi)
{
    int any = 0, i, c;
    for (i = 0; i < p->n_segments; i++)
        for (c = 0; c < 4; c++) pc__dxf_bbox_add(p->segments[i].p[c], &any, lo, hi);
    if (p->n_segments == 0)
        for (i = 0; i < p->n_boundary; i++) pc__dxf_bbox_add(p->boundary[i], &any, lo, hi);
    return any;
}

static void pc__dxf_layer(pc__dxf *d, const char *name, int colour)
{
    pc__dxf_str(d, 0, "LAYER");
    pc__dxf_str(d, 2, name);
    pc__dxf_int(d, 70, 0);
    pc__dxf_int(d, 62, colour);
    pc__dxf_str(d, 6, "CONTINUOUS");
}

static void pc__dxf_block(pc__dxf *d, const pc_panel *p, int id)
{
    char name[32] = "PANEL-";
    int j;
    pc_point lo, hi;
    name[6 + pc__fmt_scaled((int64_t)id, 0, name + 6)] = 0;
    pc__dxf_str(d, 0, "BLOCK");
    pc__dxf_str(d, 8, "0");
    pc__dxf_str(d, 2, name);
    pc__dxf_int(d, 70, 0);
    pc__dxf_num(d, 10, 0);
    pc__dxf_num(d, 20, 0);
    pc__dxf_num(d, 30, 0);
    pc__dxf_str(d, 3, name);
    /* layer 1: the cutting line */
    if (p->n_segments > 0 || p->n_boundary > 0) {
        pc__dxf_str(d, 0, "POLYLINE");
        pc__dxf_str(d, 8, "1");
        pc__dxf_int(d, 66, 1);
        pc__dxf_num(d, 10, 0);
        pc__dxf_num(d, 20, 0);
        pc__dxf_num(d, 30, 0);
        pc__dxf_int(d, 70, 1);
        pc__wr_outline(&d->o, p, pc__dxf_vertex, d);
        pc__dxf_str(d, 0, "SEQEND");
        pc__dxf_str(d, 8, "1");
    }
    /* layer 2: turn points (corners, dart apexes and leg ends); layer 3:
       curve points (smooth segment joins) */
    for (j = 0; j < p->n_segments && !d->o.failed; j++) {
        pc_point q = p->segments[j].p[0];
        const pc_bezier *prev = &p->segments[(j + p->n_segments - 1) % p->n_segments];
        if (pc__dxf_is_dart_point(p, q)) continue;
        if (p->n_segments > 1 && pc__dxf_near(prev->p[0], q) && pc__dxf_near(prev->p[1], q) &&
            pc__dxf_near(prev->p[2], q))
            continue; /* the previous segment is a point: its start was this join */
        pc__dxf_point(d, pc__dxf_smooth(p->segments, p->n_segments, j) ? "3" : "2", q);
    }
    for (j = 0; j < p->n_darts && !d->o.failed; j++) {
        const pc_dart *dt = &p->darts[j];
        pc__dxf_point(d, "2", dt->apex);
        if (!pc__dxf_near(dt->legs[0], dt->apex)) pc__dxf_point(d, "2", dt->legs[0]);
        if (!pc__dxf_near(dt->legs[1], dt->apex) && !pc__dxf_near(dt->legs[1], dt->legs[0]))
            pc__dxf_point(d, "2", dt->legs[1]);
    }
    /* layer 8: dart legs */
    for (j = 0; j < p->n_darts && !d->o.failed; j++) {
        int k;
        for (k = 0; k < 2; k++) {
            pc__dxf_str(d, 0, "LINE");
            pc__dxf_str(d, 8, "8");
            pc__dxf_xy(d, 10, p->darts[j].legs[k]);
            pc__dxf_xy(d, 11, p->darts[j].apex);
        }
    }
    /* layer 4: notches, from the cutting line into the piece */
    for (j = 0; j < p->n_notches && p->notches && !d->o.failed; j++) {
        pc_real len = d->mm ? PC__MUL(d->scale, PC_RI(5)) : PC_RI(12);
        pc__dxf_str(d, 0, "LINE");
        pc__dxf_str(d, 8, "4");
        pc__dxf_xy(d, 10, p->notches[j].at);
        pc__dxf_xy(d, 11, pc__notch_tip(&p->notches[j], len));
    }
    /* layer 1: piece name and quantity, at the middle of the piece */
    if (pc__dxf_bbox(p, &lo, &hi)) {
        pc_real h = d->mm ? PC_RI(5) : PC_RI(10);
        pc_point c = pc__dxf_map(d, pc_point_make(pc_r_add(lo.x, pc_r_div(pc_r_sub(hi.x, lo.x), PC_RI(2))),
                                                  pc_r_add(lo.y, pc_r_div(pc_r_sub(hi.y, lo.y), PC_RI(2)))));
        pc__dxf_text(d, c, h, "Piece Name: PANEL-", id);
        c.y = pc_r_sub(c.y, pc_r_add(h, pc_r_div(h, PC_RI(2))));
        pc__dxf_text(d, c, h, "Quantity: ", 1);
    }
    pc__dxf_str(d, 0, "ENDBLK");
    pc__dxf_str(d, 8, "0");
}

PCDEF pc_status pc_write_dxf(const pc_sheet_info *sheet, const pc_panel *panels, int n_panels,
                             pc_write_fn write, void *user)
{
    pc__dxf d;
    int i, any = 0;
    pc_point lo = pc_point_make(0, 0), hi = pc_point_make(0, 0), a, b;
    pc_status s = pc__wr_check(sheet, panels, n_panels, write);
    if (s != PC_OK) return s;
    pc__out_init(&d.o, write, user);
    d.mm = sheet->px_per_mm > 0;
    d.scale = d.mm ? sheet->px_per_mm : PC_RI(1);
    d.top = sheet->height > 0 ? pc_r_from_int(sheet->height - 1) : 0;
    for (i = 0; i < n_panels; i++) {
        pc_point l, h;
        if (!pc__dxf_bbox(&panels[i], &l, &h)) continue;
        pc__dxf_bbox_add(l, &any, &lo, &hi);
        pc__dxf_bbox_add(h, &any, &lo, &hi);
    }
    a = pc__dxf_map(&d, pc_point_make(lo.x, hi.y)); /* y flips: lowest y_dxf from highest row */
    b = pc__dxf_map(&d, pc_point_make(hi.x, lo.y));
    pc__dxf_str(&d, 999, d.mm ? "panelcut " PANELCUT_VERSION ": units mm, x = column / px_per_mm, "
                                "y = (height - 1 - row) / px_per_mm"
                              : "panelcut " PANELCUT_VERSION ": units image px (scale unknown), "
                                "x = column, y = height - 1 - row");
    pc__dxf_str(&d, 0, "SECTION");
    pc__dxf_str(&d, 2, "HEADER");
    pc__dxf_str(&d, 9, "$ACADVER");
    pc__dxf_str(&d, 1, "AC1009");
    pc__dxf_str(&d, 9, "$INSBASE");
    pc__dxf_num(&d, 10, 0);
    pc__dxf_num(&d, 20, 0);
    pc__dxf_num(&d, 30, 0);
    pc__dxf_str(&d, 9, "$EXTMIN");
    pc__dxf_num(&d, 10, a.x);
    pc__dxf_num(&d, 20, a.y);
    pc__dxf_num(&d, 30, 0);
    pc__dxf_str(&d, 9, "$EXTMAX");
    pc__dxf_num(&d, 10, b.x);
    pc__dxf_num(&d, 20, b.y);
    pc__dxf_num(&d, 30, 0);
    pc__dxf_str(&d, 9, "$INSUNITS");
    pc__dxf_int(&d, 70, d.mm ? 4 : 0);
    pc__dxf_str(&d, 0, "ENDSEC");
    pc__dxf_str(&d, 0, "SECTION");
    pc__dxf_str(&d, 2, "TABLES");
    pc__dxf_str(&d, 0, "TABLE");
    pc__dxf_str(&d, 2, "LTYPE");
    pc__dxf_int(&d, 70, 1);
    pc__dxf_str(&d, 0, "LTYPE");
    pc__dxf_str(&d, 2, "CONTINUOUS");
    pc__dxf_int(&d, 70, 0);
    pc__dxf_str(&d, 3, "Solid line");
    pc__dxf_int(&d, 72, 65);
    pc__dxf_int(&d, 73, 0);
    pc__dxf_num(&d, 40, 0);
    pc__dxf_str(&d, 0, "ENDTAB");
    pc__dxf_str(&d, 0, "TABLE");
    pc__dxf_str(&d, 2, "LAYER");
    pc__dxf_int(&d, 70, 6);
    pc__dxf_layer(&d, "0", 7);
    pc__dxf_layer(&d, "1", 7);
    pc__dxf_layer(&d, "2", 1);
    pc__dxf_layer(&d, "3", 3);
    pc__dxf_layer(&d, "4", 2);
    pc__dxf_layer(&d, "8", 5);
    pc__dxf_str(&d, 0, "ENDTAB");
    pc__dxf_str(&d, 0, "TABLE");
    pc__dxf_str(&d, 2, "STYLE");
    pc__dxf_int(&d, 70, 1);
    pc__dxf_str(&d, 0, "STYLE");
    pc__dxf_str(&d, 2, "STANDARD");
    pc__dxf_int(&d, 70, 0);
    pc__dxf_num(&d, 40, 0);
    pc__dxf_num(&d, 41, PC_RI(1));
    pc__dxf_num(&d, 50, 0);
    pc__dxf_int(&d, 71, 0);
    pc__dxf_num(&d, 42, d.mm ? PC_RI(5) : PC_RI(10));
    pc__dxf_str(&d, 3, "txt");
    pc__dxf_str(&d, 4, "");
    pc__dxf_str(&d, 0, "ENDTAB");
    pc__dxf_str(&d, 0, "ENDSEC");
    pc__dxf_str(&d, 0, "SECTION");
    pc__dxf_str(&d, 2, "BLOCKS");
    for (i = 0; i < n_panels && !d.o.failed; i++) pc__dxf_block(&d, &panels[i], i);
    pc__dxf_str(&d, 0, "ENDSEC");
    pc__dxf_str(&d, 0, "SECTION");
    pc__dxf_str(&d, 2, "ENTITIES");
    for (i = 0; i < n_panels && !d.o.failed; i++) {
        char name[32] = "PANEL-";
        name[6 + pc__fmt_scaled((int64_t)i, 0, name + 6)] = 0;
        pc__dxf_str(&d, 0, "INSERT");
        pc__dxf_str(&d, 8, "0");
        pc__dxf_str(&d, 2, name);
        pc__dxf_num(&d, 10, 0);
        pc__dxf_num(&d, 20, 0);
        pc__dxf_num(&d, 30, 0);
    }
    pc__dxf_str(&d, 0, "ENDSEC");
    pc__dxf_str(&d, 0, "EOF");
    return pc__out_end(&d.o);
}
/* ==== WRITERS-END */
