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
    /* blocks made under another context (a caller's panel) are not counted here */
    m->used = m->used >= n + PC__HDR ? m->used - (n + PC__HDR) : 0;
    m->a.free(m->a.user, p);
}

/* Frees memory that a panelcut call returned (arrays from pc_panel_sample,
   pc_bezier_fit, pc_bezier_sample), given the allocator passed to it. */
PCDEF void pc_free(const pc_allocator *a, void *ptr)
{
    pc__mem m = pc__mem_make(a, 0);
    pc__free(&m, ptr);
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

/* round(sqrt(n)) for n < 2^22, branch-free (vectorises). */
static uint32_t pc__rsqrt32(uint32_t n)
{
    uint32_t r = 0, b = 1u << 20;
    int i;
    for (i = 0; i < 11; i++) {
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
    for (x0 = 0; x0 < w; x0 += PC__CH) {
        int n = w - x0 < PC__CH ? w - x0 : PC__CH;
        pc__sobel_chunk(src, is16, w, h, stride, y, x0, n, gx + x0, gy + x0);
    }
    if (!is16) {
        for (x = 0; x < w; x++) mag[x] = pc__rsqrt32((uint32_t)(gx[x] * gx[x] + gy[x] * gy[x]));
    } else {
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

/* Sampled Gaussian taps (2r+1 of them), summing exactly to 2^PC_GAUSS_SHIFT. */
static void pc__gauss_make_taps(int32_t s8, int r, int32_t *taps)
{
    int64_t g[PC__GAUSS_RMAX + 1], total = 0;
    int32_t side = 0;
    int x;
    for (x = 0; x <= r; x++) {
        int64_t t = ((int64_t)x * x << 45) / ((int64_t)s8 * s8); /* x^2 / (2 sigma^2), Q30 */
        g[x] = pc__exp_neg_q30(t);
        total += x ? 2 * g[x] : g[x];
    }
    for (x = 1; x <= r; x++) {
        int32_t v = (int32_t)((g[x] * (1 << PC_GAUSS_SHIFT) + total / 2) / total);
        taps[r + x] = taps[r - x] = v;
        side += 2 * v;
    }
    taps[r] = (1 << PC_GAUSS_SHIFT) - side;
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

/* pad[r..r+w-1] = row << shl, replicated r to the left and r+1 to the right. */
static void pc__load_pad(const void *src, int is16, size_t off, int w, int r, int shl, uint16_t *pad)
{
    int i;
    uint16_t *p = pad + r;
    if (is16) {
        const uint16_t *s = (const uint16_t *)src + off;
        for (i = 0; i < w; i++) p[i] = s[i];
    } else {
        const unsigned char *s = (const unsigned char *)src + off;
        for (i = 0; i < w; i++) p[i] = (uint16_t)(s[i] << shl);
    }
    for (i = 0; i < r; i++) pad[i] = p[0];
    for (i = 0; i <= r; i++) p[w + i] = p[w - 1];
}

/* Running-sum box of width 2r+1 over a padded row, normalised (Q24 reciprocal). */
static void pc__box_row(const uint16_t *pad, int w, int r, uint16_t *out)
{
    int width = 2 * r + 1, i, x;
    uint64_t recip = (((uint64_t)1 << 24) + (uint64_t)width / 2) / (uint64_t)width;
    uint32_t s = 0;
    for (i = 0; i < width; i++) s += pad[i];
    for (x = 0; x < w; x++) {
        out[x] = (uint16_t)(((uint64_t)s * recip + ((uint64_t)1 << 23)) >> 24);
        s += (uint32_t)pad[x + width] - (uint32_t)pad[x];
    }
}

/* Vertical running-sum box over a u16 plane (stride w) into out rows; each
   output row goes to orow (which may be a row of out) then to store. */
static void pc__box_col(const uint16_t *in, int w, int h, int r, int sh, uint32_t *acc,
                        uint16_t *out, void *dst, int is16, size_t ds, uint16_t *orow)
{
    int width = 2 * r + 1, x, y, k;
    uint64_t recip = (((uint64_t)1 << 24) + (uint64_t)width / 2) / (uint64_t)width;
    uint64_t half = (uint64_t)1 << (sh - 1);
    for (x = 0; x < w; x++) acc[x] = 0;
    for (k = -r; k <= r; k++) {
        int yy = k < 0 ? 0 : k >= h ? h - 1 : k;
        const uint16_t *s = in + (size_t)yy * (size_t)w;
        for (x = 0; x < w; x++) acc[x] += s[x];
    }
    for (y = 0; y < h; y++) {
        int lo = y - r < 0 ? 0 : y - r, hi = y + r + 1 >= h ? h - 1 : y + r + 1;
        const uint16_t *sl = in + (size_t)lo * (size_t)w, *sh_ = in + (size_t)hi * (size_t)w;
        uint16_t *o = out ? out + (size_t)y * (size_t)w : orow;
        for (x = 0; x < w; x++) o[x] = (uint16_t)(((uint64_t)acc[x] * recip + half) >> sh);
        if (!out) {
            if (is16) {
                memcpy((uint16_t *)dst + (size_t)y * ds, o, (size_t)w * sizeof(uint16_t));
            } else {
                unsigned char *d = (unsigned char *)dst + (size_t)y * ds;
                for (x = 0; x < w; x++) d[x] = (unsigned char)o[x];
            }
        }
        for (x = 0; x < w; x++) acc[x] += (uint32_t)sh_[x] - (uint32_t)sl[x];
    }
}

/* Gaussian blur of a u8 (is16 = 0) or u16 plane; dst may be src. s8 is the
   range-checked Q8 sigma. Exact sampled kernel up to PC_GAUSS_EXACT_MAX,
   three running-sum box passes above. */
static pc_status pc__gauss(pc__mem *m, const void *src, size_t ss, void *dst, size_t ds,
                           int is16, int w, int h, int32_t s8)
{
    size_t n = (size_t)w * (size_t)h;
    uint16_t *A, *B = NULL, *pad, *rowb, *orow;
    uint32_t *acc;
    int x, y, k;
    pc_status st = PC_OK;
    if (s8 <= PC_GAUSS_EXACT_MAX * 256) {
        int32_t taps[2 * 9 + 1];
        int r = pc__gauss_radius(s8);
        int hs = is16 ? PC_GAUSS_SHIFT : PC_GAUSS_SHIFT - 8, vs = is16 ? PC_GAUSS_SHIFT : PC_GAUSS_SHIFT + 8;
        pc__gauss_make_taps(s8, r, taps);
        A = (uint16_t *)pc__alloc_n(m, n, sizeof(uint16_t));
        pad = (uint16_t *)pc__alloc_n(m, (size_t)w + 2 * (size_t)r + 1, sizeof(uint16_t));
        acc = (uint32_t *)pc__alloc_n(m, (size_t)w, sizeof(uint32_t));
        orow = (uint16_t *)pc__alloc_n(m, (size_t)w, sizeof(uint16_t));
        if (!A || !pad || !acc || !orow) { st = PC_ERR_NOMEM; goto done_exact; }
        for (y = 0; y < h; y++) {
            const uint16_t *c = pad + r;
            uint16_t *o = A + (size_t)y * (size_t)w;
            uint32_t t0 = (uint32_t)taps[r];
            pc__load_pad(src, is16, (size_t)y * ss, w, r, 0, pad);
            for (x = 0; x < w; x++) acc[x] = t0 * c[x];
            for (k = 1; k <= r; k++) {
                uint32_t tk = (uint32_t)taps[r + k];
                for (x = 0; x < w; x++) acc[x] += tk * ((uint32_t)c[x - k] + c[x + k]);
            }
            for (x = 0; x < w; x++) o[x] = (uint16_t)((acc[x] + (1u << (hs - 1))) >> hs);
        }
        for (y = 0; y < h; y++) {
            const uint16_t *c = A + (size_t)y * (size_t)w;
            uint32_t t0 = (uint32_t)taps[r];
            for (x = 0; x < w; x++) acc[x] = t0 * c[x];
            for (k = 1; k <= r; k++) {
                int ya = y - k < 0 ? 0 : y - k, yb = y + k >= h ? h - 1 : y + k;
                const uint16_t *pa = A + (size_t)ya * (size_t)w, *pb = A + (size_t)yb * (size_t)w;
                uint32_t tk = (uint32_t)taps[r + k];
                for (x = 0; x < w; x++) acc[x] += tk * ((uint32_t)pa[x] + pb[x]);
            }
            if (is16) {
                uint16_t *d = (uint16_t *)dst + (size_t)y * ds;
                for (x = 0; x < w; x++) d[x] = (uint16_t)((acc[x] + (1u << (vs - 1))) >> vs);
            } else {
                unsigned char *d = (unsigned char *)dst + (size_t)y * ds;
                for (x = 0; x < w; x++) d[x] = (unsigned char)((acc[x] + (1u << (vs - 1))) >> vs);
            }
        }
    done_exact:
        pc__free(m, orow);
        pc__free(m, acc);
        pc__free(m, pad);
        pc__free(m, A);
        return st;
    } else {
        int rad[3], rmax;
        pc__box_radii(s8, rad);
        rmax = rad[0] > rad[1] ? rad[0] : rad[1];
        if (rad[2] > rmax) rmax = rad[2];
        A = (uint16_t *)pc__alloc_n(m, n, sizeof(uint16_t));
        B = (uint16_t *)pc__alloc_n(m, n, sizeof(uint16_t));
        pad = (uint16_t *)pc__alloc_n(m, (size_t)w + 2 * (size_t)rmax + 1, sizeof(uint16_t));
        rowb = (uint16_t *)pc__alloc_n(m, (size_t)w, sizeof(uint16_t));
        orow = (uint16_t *)pc__alloc_n(m, (size_t)w, sizeof(uint16_t));
        acc = (uint32_t *)pc__alloc_n(m, (size_t)w, sizeof(uint32_t));
        if (!A || !B || !pad || !rowb || !orow || !acc) { st = PC_ERR_NOMEM; goto done_box; }
        for (y = 0; y < h; y++) {
            pc__load_pad(src, is16, (size_t)y * ss, w, rad[0], is16 ? 0 : 8, pad);
            pc__box_row(pad, w, rad[0], rowb);
            pc__load_pad(rowb, 1, 0, w, rad[1], 0, pad);
            pc__box_row(pad, w, rad[1], rowb);
            pc__load_pad(rowb, 1, 0, w, rad[2], 0, pad);
            pc__box_row(pad, w, rad[2], A + (size_t)y * (size_t)w);
        }
        pc__box_col(A, w, h, rad[0], 24, acc, B, NULL, 0, 0, NULL);
        pc__box_col(B, w, h, rad[1], 24, acc, A, NULL, 0, 0, NULL);
        pc__box_col(A, w, h, rad[2], is16 ? 24 : 32, acc, NULL, dst, is16, ds, orow);
    done_box:
        pc__free(m, acc);
        pc__free(m, orow);
        pc__free(m, rowb);
        pc__free(m, pad);
        pc__free(m, B);
        pc__free(m, A);
        return st;
    }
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
    int32_t bx[PC__CH], by[PC__CH];
    int x0, x, y;
    if (!src) return PC_ERR_ARG;
    if (!pc__plane_ok(w, h, stride)) return PC_ERR_SIZE;
    if ((gx || gy || mag) && !pc__plane_ok(w, h, out_stride)) return PC_ERR_SIZE;
    if (!gx && !gy && !mag) return PC_OK;
    for (y = 0; y < h; y++) {
        size_t o = (size_t)y * (size_t)out_stride;
        for (x0 = 0; x0 < w; x0 += PC__CH) {
            int n = w - x0 < PC__CH ? w - x0 : PC__CH;
            pc__sobel_chunk(src, 0, w, h, (size_t)stride, y, x0, n, bx, by);
            if (gx) for (x = 0; x < n; x++) gx[o + (size_t)(x0 + x)] = (int16_t)bx[x];
            if (gy) for (x = 0; x < n; x++) gy[o + (size_t)(x0 + x)] = (int16_t)by[x];
            if (mag)
                for (x = 0; x < n; x++)
                    mag[o + (size_t)(x0 + x)] = (uint16_t)pc__rsqrt32((uint32_t)(bx[x] * bx[x] + by[x] * by[x]));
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
    int x;
    for (x = 0; x < w; x++) {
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
    size_t *stack = NULL, cand = 0, sp;
    size_t wp = (size_t)w + 2;
    int x, y;
    pc_status st = PC_OK;

    if (s8 > 0) {
        sm = pc__alloc_n(m, (size_t)w * (size_t)h, is16 ? 2 : 1);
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

    /* hysteresis: flood 8-connected weak pixels from strong ones */
    if (cand > 0) {
        stack = (size_t *)pc__alloc_n(m, cand, sizeof(size_t));
        if (!stack) { st = PC_ERR_NOMEM; goto done; }
        for (y = 0; y < h; y++) {
            unsigned char *er = edges + (size_t)y * es;
            for (x = 0; x < w; x++) {
                if (er[x] != 2) continue;
                er[x] = 255;
                sp = 0;
                stack[sp++] = (size_t)y * (size_t)w + (size_t)x;
                while (sp > 0) {
                    size_t p = stack[--sp];
                    int px = (int)(p % (size_t)w), py = (int)(p / (size_t)w), dx, dy;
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
                                stack[sp++] = (size_t)ny * (size_t)w + (size_t)nx;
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

PCDEF pc_status pc_hough_lines(const unsigned char *edges, int w, int h, int stride,
                               const unsigned char *mask, int mask_stride,
                               const pc_hough_params *p, pc_line *out, int max_out, int *n_out,
                               const pc_allocator *a)
{
    pc__mem m;
    int nt = 180, minv = 20, nmt = 2, nmr = 2, nb, nrho, t, b, x, y, n = 0, i;
    int32_t rr16 = 65536;
    int32_t *acc = NULL;
    int64_t *ct = NULL, *stt = NULL, dmax;
    int32_t *bins = NULL;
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
    ct = (int64_t *)pc__alloc_n(&m, (size_t)nt, sizeof(int64_t));
    stt = (int64_t *)pc__alloc_n(&m, (size_t)nt, sizeof(int64_t));
    bins = (int32_t *)pc__alloc_n(&m, (size_t)nt, sizeof(int32_t));
    if (!acc || !ct || !stt || !bins) { st = PC_ERR_NOMEM; goto done; }
    memset(acc, 0, cells * sizeof(int32_t));
    /* per-theta steps in Q20 rho bins per px: cos(theta) * 2^20 / rho_res */
    for (t = 0; t < nt; t++) {
        int64_t c, s;
        pc__sincos_q30((int64_t)t * PC__PI_Q30 / nt, &c, &s);
        ct[t] = pc__div_round(c * 64, rr16);
        stt[t] = pc__div_round(s * 64, rr16);
    }
    {
        int64_t off = ((int64_t)nb << 20) + ((int64_t)1 << 19);
        for (y = 0; y < h; y++) {
            const unsigned char *er = edges + (size_t)y * (size_t)stride;
            const unsigned char *mk = mask ? mask + (size_t)y * (size_t)mask_stride : NULL;
            for (x = 0; x < w; x++) {
                if (!er[x] || (mk && !mk[x])) continue;
                for (t = 0; t < nt; t++) bins[t] = (int32_t)((x * ct[t] + y * stt[t] + off) >> 20);
                for (t = 0; t < nt; t++) acc[(size_t)t * (size_t)nrho + (size_t)bins[t]]++;
            }
        }
    }
    for (t = 0; t < nt; t++) {
        const int32_t *row = acc + (size_t)t * (size_t)nrho;
        for (b = 0; b < nrho; b++) {
            int32_t v = row[b];
            int ok = 1, dt, db;
            if (v < minv) continue;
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
static void pc__bz_eval(const pc__wp *c, pc__w t, pc__wp *p, pc__wp *d1, pc__wp *d2)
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
   Gaussian elimination with partial pivoting. 0 when singular. */
#define PC__BZ_TDM_LAMBDA 256
static int pc__bz_tdm(const pc__wp *z, const pc__w *t, int m, const pc__wp *tan0,
                      const pc__wp *tan3, const pc__wp *prev, pc__wp *d1, pc__wp *d2)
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
        pc__wp p, d, col[4], mc;
        pc__bz_eval(prev, ti, &p, &d, NULL);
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
   curve, refine it by pc__bz_tdm (falling back to eq. 15). */
static void pc__bz_solve(const pc__wp *z, const pc__w *t, int m, const pc__wp *tan0,
                         const pc__wp *tan3, pc__w ext, int refine, pc__wp *c)
{
    pc__w a1 = 0, a2 = 0, a3 = 0, det, lim, chord = pc__wp_len(c[3]), al1, al2;
    pc__wp c1 = pc__wp_make(0, 0), c2 = pc__wp_make(0, 0), p3 = c[3], d1, d2, t1, t2;
    int i, mi = m - 2, ok = 0;
    t1 = tan0 ? *tan0 : pc__wp_make(0, 0);
    t2 = tan3 ? pc__wp_make(-tan3->x, -tan3->y) : pc__wp_make(0, 0);
    d1 = d2 = pc__wp_make(0, 0);
    for (i = 1; i <= mi; i++) {
        pc__w ti = t[i], u = PC__W_ONE - ti, tu = pc__w_mul(ti, u);
        pc__w b1 = 3 * pc__w_mul(tu, u), b2 = 3 * pc__w_mul(tu, ti), b3 = pc__w_mul(pc__w_mul(ti, ti), ti);
        pc__w wx = z[i].x - pc__w_mul(b2 + b3, p3.x), wy = z[i].y - pc__w_mul(b2 + b3, p3.y);
        a1 += pc__w_mul(b1, b1);
        a2 += pc__w_mul(b1, b2);
        a3 += pc__w_mul(b2, b2);
        c1.x += pc__w_mul(b1, wx); c1.y += pc__w_mul(b1, wy);
        c2.x += pc__w_mul(b2, wx); c2.y += pc__w_mul(b2, wy);
    }
    if (refine && pc__bz_tdm(z, t, m, tan0, tan3, c, &d1, &d2)) {
        ok = 1;
    } else if (mi > 0) {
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

typedef struct pc__bzfit {
    const pc_point *q; /* the closed polyline, no duplicates */
    int n;
    pc__w *arc;        /* arc[i] = length from q[0] to q[i]; arc[n] = perimeter */
    pc__w *t;          /* work: n + 1 parameters */
    pc__wp *z;         /* work: n + 1 local points */
} pc__bzfit;

/* Fits the m >= 2 points q[s], q[s+1], ... (indices modulo n) with one cubic
   from q[s] to q[s+m-1]. Writes the curve, its error in px (largest distance
   from an interior point to the curve at its parameter after the last
   Newton step) and the offset (1..m-2) of the worst point, -1 if none. */
static void pc__bz_fit_seg(const pc__bzfit *f, int s, int m, const pc__wp *tan0,
                           const pc__wp *tan3, pc__w err_max, int polish, pc_bezier *out,
                           pc__w *err, int *worst)
{
    const pc_point *q = f->q;
    pc__wp *z = f->z, c[4], best[4], o = pc__wp_of(q[s]);
    pc__w *t = f->t, ext = 0, lim = (pc__w)PC__BZ_LOCAL * PC__W_ONE, tot, emax_l;
    pc__w best_err = -1;
    int n = f->n, i, k = 0, r, stall, best_worst = -1;

    for (i = 0; i < m; i++) {
        z[i] = pc__wp_sub(pc__wp_of(q[(s + i) % n]), o);
        if (pc__w_abs(z[i].x) > ext) ext = pc__w_abs(z[i].x);
        if (pc__w_abs(z[i].y) > ext) ext = pc__w_abs(z[i].y);
    }
    while (ext > lim && k < 30) { ext /= 2; k++; }
    if (k) for (i = 0; i < m; i++) z[i] = pc__wp_make(pc__w_ldexp(z[i].x, -k), pc__w_ldexp(z[i].y, -k));
    emax_l = pc__w_ldexp(err_max, -k);
    /* chord-length parameters */
    t[0] = 0;
    for (i = 1; i < m; i++) t[i] = t[i - 1] + pc__wp_len(pc__wp_sub(z[i], z[i - 1]));
    tot = t[m - 1];
    for (i = 1; i < m - 1; i++) t[i] = tot > 0 ? pc__w_div(t[i], tot) : pc__w_q(i, m - 1);
    t[m - 1] = PC__W_ONE;
    c[3] = z[m - 1];
    for (i = 0; i < 4; i++) best[i] = pc__wp_make(0, 0);
    for (r = 0, stall = 0; r < PC__BZ_ROUNDS && stall < 3; r++) {
        pc__w e = 0;
        int wi = -1, it;
        pc__bz_solve(z, t, m, tan0, tan3, ext, r > 0, c);
        for (i = 1; i < m - 1; i++) {
            pc__wp p, d1, d2, dz;
            pc__w num, den, d;
            /* Newton steps on |B(t) - z|^2 (Schneider) */
            for (it = 0; it < 2; it++) {
                pc__bz_eval(c, t[i], &p, &d1, &d2);
                dz = pc__wp_sub(p, z[i]);
                num = pc__wp_dot(dz, d1);
                den = pc__wp_dot(d1, d1) + pc__wp_dot(dz, d2);
                if (den <= 0) break;
                den = t[i] - pc__w_div(num, den);
                t[i] = den < 0 ? 0 : den > PC__W_ONE ? PC__W_ONE : den;
            }
            pc__bz_eval(c, t[i], &p, NULL, NULL);
            d = pc__wp_len(pc__wp_sub(p, z[i]));
            if (d > e) { e = d; wi = i; }
        }
        if (best_err < 0 || e < best_err) {
            stall = best_err >= 0 && e > best_err - best_err / 64 ? stall + 1 : 0;
            best_err = e;
            best_worst = wi;
            for (i = 0; i < 4; i++) best[i] = c[i];
        } else stall++;
        if (best_err <= emax_l && !polish) break;
        if (r >= 5 && best_err > 8 * emax_l) break; /* hopeless: split it */
    }
    out->p[0] = q[s];
    out->p[3] = q[(s + m - 1) % n];
    for (i = 1; i <= 2; i++) {
        out->p[i].x = pc__w_to_r(pc__w_ldexp(best[i].x, k) + o.x);
        out->p[i].y = pc__w_to_r(pc__w_ldexp(best[i].y, k) + o.y);
    }
    *err = pc__w_ldexp(best_err, k);
    *worst = best_worst;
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
} pc__bzbrk;

static int pc__bz_seg_len(int nq, int nb, int s, int e) { return nb == 1 ? nq + 1 : (e - s + nq) % nq + 1; }

static void pc__bz_fit_brk(const pc__bzfit *f, pc__bzbrk *b, int nb, int j, pc__w err_max,
                           int polish)
{
    pc__bzbrk *x = &b[j], *y = &b[(j + 1) % nb];
    pc__bz_fit_seg(f, x->at, pc__bz_seg_len(f->n, nb, x->at, y->at),
                   x->kind == PC__BZ_SMOOTH ? &x->tan : NULL,
                   y->kind == PC__BZ_SMOOTH ? &y->tan : NULL, err_max, polish, &x->seg, &x->err,
                   &x->worst);
    x->dirty = 0;
}

PCDEF pc_status pc_bezier_fit(const pc_point *pts, int n, const int *breaks, int n_breaks,
                              pc_real err_max, const pc_allocator *a,
                              pc_bezier **segs, int *n_segs, pc_real *max_error)
{
    pc__mem mem;
    pc_allocator al;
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
    f.arc = f.t = NULL;
    f.z = NULL;
    q = (pc_point *)pc__alloc_n(&mem, (size_t)n, sizeof *q);
    map = (int *)pc__alloc_n(&mem, (size_t)n, sizeof *map);
    mark = (unsigned char *)pc__alloc_n(&mem, (size_t)n, 1);
    b = (pc__bzbrk *)pc__alloc_n(&mem, (size_t)n, sizeof *b);
    f.arc = (pc__w *)pc__alloc_n(&mem, (size_t)n + 1, sizeof *f.arc);
    f.t = (pc__w *)pc__alloc_n(&mem, (size_t)n + 1, sizeof *f.t);
    f.z = (pc__wp *)pc__alloc_n(&mem, (size_t)n + 1, sizeof *f.z);
    if (!q || !map || !mark || !b || !f.arc || !f.t || !f.z) { st = PC_ERR_NOMEM; goto done; }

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
        if (mark[i]) { b[nb].at = i; b[nb].kind = mark[i]; b[nb].dirty = 1; nb++; }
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
            if (b[j].kind == PC__BZ_CORNER) continue;
            pc__bz_fit_seg(&f, b[pj].at, pc__bz_seg_len(nq, nb, b[pj].at, b[nj].at),
                           b[pj].kind == PC__BZ_SMOOTH ? &b[pj].tan : NULL,
                           b[nj].kind == PC__BZ_SMOOTH ? &b[nj].tan : NULL, em, 0, &sg, &e, &w);
            if (e > em) continue;
            b[pj].seg = sg;
            b[pj].err = e;
            b[pj].worst = w;
            memmove(&b[j], &b[j + 1], (size_t)(nb - j - 1) * sizeof *b);
            nb--;
            j--;
            iter = 1;
        }
    }

    /* polish: each final segment refitted until the error stops falling
       (keeps the better of the two fits) */
    for (j = 0; j < nb; j++) {
        pc__bzbrk keep = b[j];
        pc__bz_fit_brk(&f, b, nb, j, em, 1);
        if (b[j].err > keep.err) b[j] = keep;
    }

    al = pc__allocator(a);
    *segs = (pc_bezier *)(pc__mul_size((size_t)nb, sizeof **segs)
                          ? al.alloc(al.user, (size_t)nb * sizeof **segs) : NULL);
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
    pc_allocator al;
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
    al = pc__allocator(a);
    *pts = (pc_point *)al.alloc(al.user, (size_t)total * sizeof **pts);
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

PCDEF pc_real pc_bezier_chain_area(const pc_bezier *segs, int n)
{
    pc__wp o, c[4];
    pc__w ext = 0, lim = (pc__w)4096 * PC__W_ONE, sum = 0, s;
    int i, j, k = 0;
    if (!segs || n < 1) return 0;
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
    return pc__w_to_r(pc__w_ldexp(sum, 2 * k));
}

/* Arc length of cubic c by adaptive subdivision: (chord + control polygon)
   / 2 once they agree within tol (Gravesen's estimate for a cubic). */
static pc__w pc__bz_length_rec(const pc__wp *c, pc__w tol, int depth)
{
    pc__w chord = pc__wp_len(pc__wp_sub(c[3], c[0]));
    pc__w poly = pc__wp_len(pc__wp_sub(c[1], c[0])) + pc__wp_len(pc__wp_sub(c[2], c[1])) +
                 pc__wp_len(pc__wp_sub(c[3], c[2]));
    pc__wp l[4], r[4], m01, m12, m23, m012, m123;
    if (depth >= 16 || poly - chord <= tol) return (chord + poly) / 2;
    m01 = pc__wp_make((c[0].x + c[1].x) / 2, (c[0].y + c[1].y) / 2);
    m12 = pc__wp_make((c[1].x + c[2].x) / 2, (c[1].y + c[2].y) / 2);
    m23 = pc__wp_make((c[2].x + c[3].x) / 2, (c[2].y + c[3].y) / 2);
    m012 = pc__wp_make((m01.x + m12.x) / 2, (m01.y + m12.y) / 2);
    m123 = pc__wp_make((m12.x + m23.x) / 2, (m12.y + m23.y) / 2);
    l[0] = c[0]; l[1] = m01; l[2] = m012;
    l[3] = r[0] = pc__wp_make((m012.x + m123.x) / 2, (m012.y + m123.y) / 2);
    r[1] = m123; r[2] = m23; r[3] = c[3];
    return pc__bz_length_rec(l, tol, depth + 1) + pc__bz_length_rec(r, tol, depth + 1);
}

PCDEF pc_real pc_bezier_chain_length(const pc_bezier *segs, int n)
{
    pc__wp c[4];
    pc__w sum = 0;
    int i;
    if (!segs || n < 1) return 0;
    for (i = 0; i < n; i++) {
        pc__bz_local(&segs[i], pc__wp_of(segs[i].p[0]), 0, c);
        sum += pc__bz_length_rec(c, pc__w_q(1, 10000), 0);
    }
    return pc__w_to_r(sum);
}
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
