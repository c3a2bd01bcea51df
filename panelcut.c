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
     ==== writers         pc_write_json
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
/* ==== WRITERS-END */
