/* pct_synth.h - small synthetic images and a counting, failing allocator for
   the reliability tests (test_alloc_fail, test_adversarial, test_threads,
   test_determinism) and the fuzz harnesses. Header-only, static inline. */
#ifndef PCT_SYNTH_H
#define PCT_SYNTH_H
#include <stdlib.h>
#include <string.h>
#include <stdint.h>
#include "panelcut.h"

/* PCT_SLOW_TOOL: 1 when built with ASan/TSan (gcc or clang), so tests can
   trim their heaviest repetitions; pct_quick(): the same at run time when
   the environment sets PCT_QUICK (make valgrind does). */
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define PCT_SLOW_TOOL 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define PCT_SLOW_TOOL 1
#endif
#endif
#ifndef PCT_SLOW_TOOL
#define PCT_SLOW_TOOL 0
#endif
static inline int pct_quick(void) { return PCT_SLOW_TOOL || getenv("PCT_QUICK") != NULL; }

/* ---- images -------------------------------------------------------------- */
/* A w x h grey image filled with v (malloc; free()). */
static inline unsigned char *pct_canvas(int w, int h, unsigned char v)
{
    unsigned char *p = (unsigned char *)malloc((size_t)w * (size_t)h);
    if (p) memset(p, v, (size_t)w * (size_t)h);
    return p;
}

/* A filled disc of radius r (px, as an integer square) at (cx, cy): a pen. */
static inline void pct_dot(unsigned char *p, int w, int h, int cx, int cy, int r, unsigned char v)
{
    int x, y;
    for (y = cy - r; y <= cy + r; y++)
        for (x = cx - r; x <= cx + r; x++)
            if (x >= 0 && y >= 0 && x < w && y < h && (x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r + r)
                p[(size_t)y * w + x] = v;
}

/* A line of pen radius r from (x0, y0) to (x1, y1), integer DDA. */
static inline void pct_line(unsigned char *p, int w, int h, int x0, int y0, int x1, int y1, int r,
                            unsigned char v)
{
    int dx = x1 - x0, dy = y1 - y0, n = abs(dx) > abs(dy) ? abs(dx) : abs(dy), i;
    if (n == 0) { pct_dot(p, w, h, x0, y0, r, v); return; }
    for (i = 0; i <= n; i++)
        pct_dot(p, w, h, x0 + (dx * i + (dx >= 0 ? n / 2 : -n / 2)) / n,
                y0 + (dy * i + (dy >= 0 ? n / 2 : -n / 2)) / n, r, v);
}

/* A closed polygon outline. */
static inline void pct_poly(unsigned char *p, int w, int h, const int *xy, int n, int r, unsigned char v)
{
    int i;
    for (i = 0; i < n; i++)
        pct_line(p, w, h, xy[2 * i], xy[2 * i + 1], xy[2 * ((i + 1) % n)], xy[2 * ((i + 1) % n) + 1], r, v);
}

/* Fills the polygon (even-odd rule at pixel centres). */
static inline void pct_fill_poly(unsigned char *p, int w, int h, const int *xy, int n, unsigned char v)
{
    int x, y, i, j;
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            int in = 0;
            for (i = 0, j = n - 1; i < n; j = i++) {
                int xi = xy[2 * i], yi = xy[2 * i + 1], xj = xy[2 * j], yj = xy[2 * j + 1];
                if ((yi > y) != (yj > y) &&
                    (double)x < (double)(xj - xi) * (y - yi) / (double)(yj - yi) + xi) in = !in;
            }
            if (in) p[(size_t)y * w + x] = v;
        }
}

/* The small "drafted panel" used by the sweeps: a 3 px black outline of a
   block with a V dart (16 px wide, 68 deep: the extraction finds it) in
   its top edge, on white paper, in a 160 x 160 image. *click is on the
   left edge. With fill != 0: the same shape as a dark cut piece on a light
   table instead (fill mode). */
static const int pct_small_xy[] = {12, 12, 64, 12, 72, 80, 80, 12, 148, 12, 148, 148, 12, 148};
static inline unsigned char *pct_small_panel_kind(int *w, int *h, pc_point *click, int fill)
{
    unsigned char *p;
    *w = 160; *h = 160;
    p = pct_canvas(*w, *h, fill ? 200 : 240);
    if (!p) return NULL;
    if (fill) pct_fill_poly(p, *w, *h, pct_small_xy, 7, 60);
    else pct_poly(p, *w, *h, pct_small_xy, 7, 1, 20);
    *click = pc_point_make(PC_RI(13), PC_RI(80));
    return p;
}
static inline unsigned char *pct_small_panel(int *w, int *h, pc_point *click)
{ return pct_small_panel_kind(w, h, click, 0); }

/* SplitMix64 */
static inline uint64_t pct_rand(uint64_t *s)
{
    uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

/* ---- a counting allocator that fails the fail_at-th allocation ---------- */
typedef struct pct_falloc {
    long count;       /* allocations attempted */
    long fail_at;     /* 1-based; 0 = never fail */
    long fail_from;   /* 1: also fail every allocation after fail_at */
    long live;        /* allocations not yet freed */
    long failed;      /* allocations refused */
    long bad_free;    /* frees of pointers not ours (NULL excluded) */
    long base;        /* count when the test armed it (setup excluded) */
    size_t bytes, peak_bytes; /* live bytes requested, and their peak */
} pct_falloc;

typedef struct pct_fhdr { uint64_t magic; uint64_t size; } pct_fhdr;
#define PCT_FMAGIC 0x70635f616c6c6f63ull

static inline void *pct_falloc_alloc(void *user, size_t n)
{
    pct_falloc *f = (pct_falloc *)user;
    pct_fhdr *h;
    f->count++;
    if (f->fail_at && (f->count == f->fail_at || (f->fail_from && f->count > f->fail_at))) {
        f->failed++;
        return NULL;
    }
    if (n > (size_t)-1 - sizeof *h) return NULL;
    h = (pct_fhdr *)malloc(n + sizeof *h);
    if (!h) return NULL;
    h->magic = PCT_FMAGIC;
    h->size = n;
    f->live++;
    f->bytes += n;
    if (f->bytes > f->peak_bytes) f->peak_bytes = f->bytes;
    return h + 1;
}

static inline void pct_falloc_free(void *user, void *p)
{
    pct_falloc *f = (pct_falloc *)user;
    pct_fhdr *h;
    if (!p) return;
    h = (pct_fhdr *)p - 1;
    if (h->magic != PCT_FMAGIC) { f->bad_free++; return; }
    h->magic = 0;
    f->live--;
    f->bytes -= (size_t)h->size;
    free(h);
}

static inline pc_allocator pct_falloc_make(pct_falloc *f, long fail_at)
{
    pc_allocator a;
    memset(f, 0, sizeof *f);
    f->fail_at = fail_at;
    a.alloc = pct_falloc_alloc;
    a.free = pct_falloc_free;
    a.user = f;
    return a;
}

/* ---- a write callback that collects bytes ------------------------------- */
typedef struct pct_buf { char *p; size_t n, cap; long calls, fail_at; int failed; } pct_buf;

static inline int pct_buf_write(void *user, const void *data, size_t n)
{
    pct_buf *b = (pct_buf *)user;
    b->calls++;
    if (b->failed) return 0;
    if (b->fail_at && b->calls == b->fail_at) { b->failed = 1; return 0; }
    if (b->n + n + 1 > b->cap) {
        size_t c = (b->n + n + 1) * 2;
        char *q = (char *)realloc(b->p, c);
        if (!q) return 0;
        b->p = q; b->cap = c;
    }
    memcpy(b->p + b->n, data, n);
    b->n += n;
    b->p[b->n] = 0;
    return 1;
}

static inline void pct_buf_free(pct_buf *b) { free(b->p); memset(b, 0, sizeof *b); }

#endif
