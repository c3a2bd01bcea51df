/* panelcut.h - v0.1.0 - sewing-pattern scans to cloth panels (closed cubic
   Bezier outlines with darts), and resizing panels to another body.

   What it is
     panelcut implements, and goes beyond, Hussain & Ali, "Automatic Cloth
     Panels Extraction and Resizing". A click near a panel's outline on a
     scanned or photographed pattern gives that panel as a closed chain of
     cubic Bezier segments with its darts. It is two files (this header and
     panelcut.c), C99, no dependencies, no globals, no I/O of its own.

   Usage
       #include "panelcut.h"
       pc_image img = { w, h, w, 1, pixels };      // 8-bit grey, any stride
       pc_extract_params p = {0};                  // zero = measured defaults
       pc_panel panel;
       pc_status s = pc_extract_panel(&img, pc_point_make(x, y), &p, NULL, &panel);
       if (s != PC_OK) { fputs(pc_status_str(s), stderr); return 1; }
       for (int i = 0; i < panel.n_segments; i++) use(panel.segments[i]);
       pc_panel_free(&panel);

   Pipeline (panelcut.c has one section per stage, in this order)
     image view -> grey (pc_grey) -> integer kernels (pc_gaussian_*,
     pc_gradient, pc_canny_*, pc_harris, pc_hough_lines) -> rough contour
     (pc_nearest_edge, pc_trace_boundary, pc_rough_contour) -> edge map
     (pc_edge_map) and GVF over the panel's region (pc_gvf) -> snake
     (pc_snake) -> sub-pixel refinement (pc_refine_boundary) -> notches,
     closed darts, corners and open darts (pc_find_darts) -> Bezier fit
     (pc_bezier_fit) -> pc_panel. Writers (pc_write_json, pc_write_svg,
     pc_write_dxf) go through a write callback. Each stage is a public call
     (an app can tune or replace one): run in turn with the rough stage's
     pc_extract_diag passed on, they give pc_extract_panel's curves (which
     runs GVF on a band of the region only, at half resolution for a line
     6 px wide or more: tests/test_stages.c measures the two 0.000 px apart
     on 13 fixture panels).

   Notes on the method (where panelcut departs from the paper, and why)
     - Rough boundary. The paper traces Canny(G_sigma * |grad I|) from the
       edge pixel nearest the click; an edge trace follows every line
       attached to the outline (inner brackets, labels, notch rings). panelcut
       keeps P_e and the Moore trace but traces a region: the ink stroke
       nearest the click (line mode) or the piece (fill mode), its holes
       filled, opened by about a line width so thin attachments drop off.
       The trace of a region always closes; a stroke that is not closed
       gives PC_ERR_OPEN_TRACE, one that reaches the image edge PC_ERR_BORDER.
     - Edge map. For drawn lines f is the stroke's darkness (its ridge is
       the line's centre, where the ground truth puts the outline); the
       paper's |grad I|^2 puts the snake on a flank. Fill mode uses |grad I|.
     - GVF at half resolution. For a drawn line 5 px wide or more (a
       300-dpi scan) the band, the edge map and the field are made on the
       region's grey averaged over 2 x 2 px (the stroke is still 2.5 px
       wide there), with 20 + 6 x that half width iterations; the snake samples
       that field, and everything after it runs at full resolution (but
       the closed-dart search's Hough votes, on its mask of deep ink
       made at half resolution, a pixel set where its 2 x 2 block has
       ink; the legs are fitted on the full-resolution ink). A quarter
       of the cells and fewer iterations, for the same accuracy
       (bench/README.md, seventh session). gvf_iterations counts the
       iterations at the resolution the field is made at.
     - Refinement. After the snake each point moves along its normal to the
       darkness centroid of the stroke (or of |dI/dn| for a step edge), from
       the strong peak nearest it: sub-pixel and unbiased by blur.
     - Corners. A sharp turn is snapped to the meeting point of lines fitted
       to its two sides beyond the zone the stroke rounds, kept only when
       ink (or the edge step) runs along both spliced sides. A drawn convex
       tip sharper than 60 deg whose sides bend in towards it (fits of the
       sides meet short of it) takes its apex from the ink's end: a round
       join ends half a stroke past the apex along any direction, and the
       measured width (a pixel count at the half level of the blurred
       stroke) is about 1.5 times the stroke's on 50-150 dpi scans, so the
       apex is the farthest half-darkness point of rays along the sides'
       bisector, less a third of the measured width.
     - Darts. An open dart (a V the outline runs into) is a concave corner
       whose sides meet at less than T1 (default 40 deg); its apex is where
       the legs meet (straight, or as quadratics when the legs curve) across
       their bisector and, for a drawn dart, where their ink ends (less a
       third of the measured width, as for a tip) along it, where the
       legs' meeting point is ill-conditioned; its leg ends the
       neighbouring corners. A closed dart (its mouth drawn
       over by the outline) is found as the paper does: Hough lines of the
       ink inside z, pairs below T1 meeting inside z with ink along both
       legs to z; the legs are re-fitted on the ink and spliced in. The
       outline then runs F -> mouth -> S -> apex -> F -> mouth -> S (the
       mouth twice), as the FreeSewing ground truth draws such darts.
     - Notches. A ring or dot centred on the outline is cut by the chord the
       outline runs along under it (chord on ink, and the path > 4/3 of it
       or, for a filled dot's flatter detour, a line width + 1 px from it).
       The cut is then tightened to the detour, its ends a line width + 2
       points beyond the points off the chord (clear of the blob where the
       ring joins the line), and a second pass over the outline turned by
       half cuts a ring where the trace starts. A single refined point off a
       straight run (pulled along an inner line where it meets the outline)
       goes back on its neighbours' chord.
     - Cut-piece darts (fill mode, beyond the paper). A dart cut into a
       piece is a wedge of table colour the snake cannot follow to its tip;
       from the traced tip the wedge's width (its darkness integrated across
       it) is followed along the legs' bisector and its linear taper
       extrapolated to zero width: that is the apex.
     - Print at a cut edge (fill mode, beyond the paper). A title that runs
       past a piece's outline leaves its letters' tops in the piece's last
       pixels; they pull the step's centroid up to 1.5 px in, never out
       (print only darkens a bright piece). Points with print 3-8 px inside
       them are moved out onto a line or quadratic fitted to the clean
       points either side of their run, when it holds those within 0.15 px;
       corners, darts and notches stay where they are.
     - Bezier fit. A fit whose handle is longer than its chord can loop
       between the points it fits, and one whose handle points back against
       its first (last) points or its chord makes a hook behind its end
       (both invisible to the pointwise error): such a fit counts as failed
       (the hook only when the handle is longer than err_max) and the
       segment is split. A segment's error is the larger of its largest
       distance and 4 times its mean distance, so a fit is within err_max
       everywhere and within err_max / 4 on average (a cubic across a long
       straight run and into a bend can otherwise lie err_max off the whole
       run).
     - Bumps. Where a label's letter, an arrow head or a notch tick touches
       a drawn line, the stroke's centroid follows its ink for a few px;
       such a short bump out of a run that carries on straight goes back on
       the curve joining the runs either side (line mode).
     - Threads. The library makes none; pc_find_panels hands its panels'
       extractions to a caller's "parallel for" (pc_parallel) when given one,
       and pc_extract_panel the steps of one extraction (GVF iterations,
       refinement passes, the closed-dart Hough; pc_extract_params.parallel).
       Either way the output is byte-identical to the run in turn.
     - Line or fill is decided in a 41 px box at the click: a stroke fills
       under a quarter of it, a piece's edge about half.

   Coordinates
     x = column, y = row, pixel centres at integer coordinates, origin at the
     centre of the top-left pixel (that pixel covers -0.5..0.5 on both axes).
     Outlines are closed (first point not repeated) and clockwise on screen
     (positive shoelace sum with y pointing down).

   Errors
     Every call that can fail returns a pc_status; PC_OK is 0.
     pc_status_str() names a status in words. There is no global error state.
     The library never prints, exits, aborts or asserts on caller input, and
     never opens files. On failure every output is left empty and every
     allocation the call made is freed.

   Memory
     Every allocation goes through a pc_allocator {alloc, free, user}; a NULL
     allocator pointer means PANELCUT_MALLOC / PANELCUT_FREE (default malloc
     and free). For builds with no heap, pc_block_allocator_init() turns a
     caller block into an allocator, and pc_extract_workspace_size() tells how
     big that block must be for an extraction on an image of a given size.
     Size maths is overflow-checked; PC_MAX_SIDE bounds either side of an image.
     Each call takes and gives back its own working memory (no caches). In a
     loop of calls, what the allocator hands back to the system is touched
     fresh again by the next call (a page fault per 4 KiB page, about 10 us
     on the VMs of bench/README.md); glibc's malloc trims its heap whenever
     its free top exceeds twice the largest block it has unmapped, so how
     much a click re-faults depends on its block sizes. For steady times,
     keep the memory: pc_block_allocator over a block you keep, a pooling
     allocator of your own, or, with glibc, mallopt(M_TRIM_THRESHOLD) and
     mallopt(M_MMAP_THRESHOLD).

   Numbers
     Image kernels are integer arithmetic in every build (8-bit in, 16/32-bit
     intermediates, 64-bit accumulators where sums can overflow). Geometry
     uses one real type, pc_real: float by default, Q16.16 fixed point in an
     int32_t when PANELCUT_FIXED is defined. Q16.16 overflow policy: pc_r_mul
     (rounded to nearest) and pc_r_div (truncated, error < 1 ulp) saturate to
     PC_REAL_MAX / PC_REAL_MIN instead of wrapping;
     pc_r_div by zero saturates by the numerator's sign. Fixed-point range is
     about +-32767, so geometry in pixels is limited to images of PC_MAX_SIDE.

   Configuration (define before including panelcut.h and when compiling
   panelcut.c)
     PANELCUT_FIXED        pc_real is Q16.16 fixed point (no FPU needed)
     PANELCUT_MALLOC(n)    default allocation (malloc)
     PANELCUT_FREE(p)      default free (free)
     PANELCUT_MAX_SIDE     largest accepted image side, default 32767
     PANELCUT_NO_SIMD      portable C only: no x86 intrinsics (otherwise, on
                           x86, the box Gaussian's tile transposes use SSE2,
                           or AVX2 when the compiler targets it, with one
                           more AVX2 kernel); the outputs are the same
     PCDEF                 declaration prefix of every public function
                           (default extern; define as static, or as a DLL
                           export, to suit your build)

   Limits
     Image sides 1..PANELCUT_MAX_SIDE; channels 1..4; Gaussian sigma 0.5..32.
     Size limits of the fixed build (PANELCUT_FIXED; tests/test_fixed_limits.c):
     - images up to 32767 x 32767 px (PC_MAX_SIDE, memory permitting); a
       side of 32768 or more is PC_ERR_SIZE (pc_image_check, every call
       that takes an image). Q16.16 holds |v| < 32768, so every pixel
       coordinate fits.
     - a panel is handled in full when its outline, boundary and curve
       control points lie within +-32767 px, i.e. any panel inside such an
       image: tested with a 32727 px long panel on a 32767 px image and a
       panel filling a 32767 px square (perimeter 131 064 px, area
       1.07e9 px^2). Lengths (boundary resampling, arc lengths, perimeter)
       are summed in 64 bits (exact to 2^31 px), areas in Q32.32 (to 2^31
       px^2, a 46 340 px square), line and quadratic side fits in 64 bits.
       pc_bezier_fit splits a segment whose control point Q16.16 cannot
       hold (a curve near the range's edge bulging outwards); when a split
       is impossible, PC_ERR_LIMIT.
     - pc_panel.area and pc_panel.perimeter are pc_real: they saturate at
       PC_REAL_MAX (32767.99) past 32767 px^2 (a 181 px square) / 32767 px;
       so do pc_bezier_chain_area / _length. pc_write_json's "area_px" and
       "perimeter_px" are exact beyond that (from the 64-bit sums).
     - pc_panel_transform and pc_panel_warp give PC_ERR_RANGE when the
       mapped panel leaves +-32767 px (instead of a clipped outline);
       pc_transform_apply saturates.
     - the writers take an outline of at most 2^20 fine samples (a
       perimeter of 330 000 px at worst, ~996 000 px with control points
       at thirds); past it PC_ERR_LIMIT before writing (both builds).
     - bodies: mm up to 32767 per coordinate; girths saturate past 32767 mm.
     The float build has none of these limits but the image side and the
     writers' sample cap.

   Version history
     0.1.0  first release: kernels, extraction, JSON/SVG/DXF writers,
            transforms and warps, body views, whole-sheet mode, fixed point;
            pc_parallel (a caller's "parallel for" for pc_find_panels),
            cut-piece darts, dot notches, loop- and hook-free Bezier fits,
            notch cuts tightened to the line, snips in straight cut edges
            cut straight across (the same in the fixed build), deep snips
            too, AUTO trying the other edge kind when a trace cannot close,
            graded arcs
            that keep their end directions (pc_panel_warp), bumps where
            text or an arrow head touches a line taken out, Bezier
            segments within err_max / 4 on average, a click beside a
            dashed seam line finding the outline, sharp convex tips whose
            sides curve in keeping their apex, drawn dart apexes placed
            along their bisector by the ink's end, AUTO trying the other
            edge kind on "no edge" and "border" too (clicks 10 px off a
            cut piece), print clipped by a cut edge no longer pulling the
            outline in; one extraction's steps on a caller's parallel for
            (pc_extract_params.parallel, pc_hough_params.parallel); GVF and
            closed-dart votes at half resolution for lines 6 px wide or
            more; the box Gaussian's tile transposes in SSE2/AVX2 registers
            on x86 (PANELCUT_NO_SIMD: portable C only); the refinement's
            centroid ends after three rounds where the third moved it
            under 1/256 px, the snake's x and y solves in one pass; the
            Bezier fit's Newton passes vectorised, the refinement's profile
            and the notch rays' radii stepped by a fraction of a line over
            4 px wide, ring notches found on every side of a panel (the
            rays' cosines were wrong beyond 180 degrees); half resolution
            from lines 5 px wide (was 6); whole-sheet mode lending its grey
            and sigma-1 smoothing to each panel's extraction (the same
            panels, bit for bit).

   License: MIT (see the end of this file).
*/
#ifndef PANELCUT_H
#define PANELCUT_H

#include <stddef.h>
#include <stdint.h>

#ifndef PCDEF
#define PCDEF extern
#endif

#ifndef PANELCUT_MAX_SIDE
#define PANELCUT_MAX_SIDE 32767
#endif
#define PC_MAX_SIDE PANELCUT_MAX_SIDE

#define PANELCUT_VERSION "0.1.0"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- status codes -------------------------------------------------------- */
typedef enum pc_status {
    PC_OK = 0,
    PC_ERR_ARG,        /* a NULL pointer or a malformed argument */
    PC_ERR_NOMEM,      /* the allocator failed, or the memory cap was hit */
    PC_ERR_SIZE,       /* a size is zero, negative, too large or overflows */
    PC_ERR_RANGE,      /* a parameter is outside its documented range */
    PC_ERR_CANCELLED,  /* the progress callback asked to stop */
    PC_ERR_OUTSIDE,    /* a point (e.g. the click) lies outside the image */
    PC_ERR_NO_EDGE,    /* no edge pixel within the search radius */
    PC_ERR_OPEN_TRACE, /* the boundary trace did not close around a panel */
    PC_ERR_BORDER,     /* the panel runs along or off the image border */
    PC_ERR_FLAT,       /* the image has no contrast (all one value) */
    PC_ERR_DEGENERATE, /* geometry is degenerate (coincident points, ...) */
    PC_ERR_SINGULAR,   /* a linear system is singular */
    PC_ERR_WRITE,      /* the write callback reported a failure */
    PC_ERR_PARSE,      /* malformed input text */
    PC_ERR_LIMIT,      /* an iteration or work cap was reached */
    PC_STATUS_COUNT
} pc_status;

PCDEF const char *pc_status_str(pc_status s);

/* ---- real type ----------------------------------------------------------- */
#ifdef PANELCUT_FIXED
typedef int32_t pc_real;                 /* Q16.16 */
#define PC_REAL_ONE   ((pc_real)65536)
#define PC_REAL_MAX   ((pc_real)INT32_MAX)
#define PC_REAL_MIN   ((pc_real)INT32_MIN)
/* PC_R(c): a real constant; c must be a compile-time constant expression. */
#define PC_R(c)       ((pc_real)((c) * 65536.0 + ((c) >= 0 ? 0.5 : -0.5)))
#define PC_RI(i)      ((pc_real)((int32_t)(i) * 65536))
/* PC_RQ(n, d): the ratio n/d of two integer constants, without floating point */
#define PC_RQ(n, d)   ((pc_real)(((int64_t)(n) * 65536) / (d)))
static inline pc_real pc_r_sat64(int64_t v)
{ return v > INT32_MAX ? PC_REAL_MAX : v < INT32_MIN ? PC_REAL_MIN : (pc_real)v; }
static inline pc_real pc_r_add(pc_real a, pc_real b) { return pc_r_sat64((int64_t)a + b); }
static inline pc_real pc_r_sub(pc_real a, pc_real b) { return pc_r_sat64((int64_t)a - b); }
static inline pc_real pc_r_mul(pc_real a, pc_real b)
{   /* rounded to nearest, halves away from zero */
    int64_t p = (int64_t)a * b;
    return pc_r_sat64(p >= 0 ? (p + 32768) / 65536 : -((-p + 32768) / 65536));
}
static inline pc_real pc_r_div(pc_real a, pc_real b)
{
    int64_t n = (int64_t)a * 65536;
    if (b == 0) return a > 0 ? PC_REAL_MAX : a < 0 ? PC_REAL_MIN : 0;
    return pc_r_sat64(n / b);
}
static inline pc_real pc_r_abs(pc_real a) { return a < 0 ? (a == PC_REAL_MIN ? PC_REAL_MAX : -a) : a; }
static inline int32_t pc_r_floor(pc_real a) { return (int32_t)(a >> 16); }
static inline int32_t pc_r_round(pc_real a) { return (int32_t)(((int64_t)a + 32768) >> 16); }
static inline pc_real pc_r_from_int(int32_t i) { return pc_r_sat64((int64_t)i * 65536); }
/* sqrt of a Q16.16 value: integer square root of a << 16, exact to 1 ulp */
static inline pc_real pc_r_sqrt(pc_real a)
{
    uint64_t n, r = 0, bit = (uint64_t)1 << 62;
    if (a <= 0) return 0;
    n = (uint64_t)a << 16;
    while (bit > n) bit >>= 2;
    while (bit) {
        if (n >= r + bit) { n -= r + bit; r = (r >> 1) + bit; } else r >>= 1;
        bit >>= 2;
    }
    return (pc_real)r;
}
#else
typedef float pc_real;
#define PC_REAL_ONE   1.0f
#define PC_REAL_MAX   3.402823466e+38f
#define PC_REAL_MIN   (-3.402823466e+38f)
#define PC_R(c)       ((pc_real)(c))
#define PC_RI(i)      ((pc_real)(i))
#define PC_RQ(n, d)   ((pc_real)(n) / (pc_real)(d))
static inline pc_real pc_r_add(pc_real a, pc_real b) { return a + b; }
static inline pc_real pc_r_sub(pc_real a, pc_real b) { return a - b; }
static inline pc_real pc_r_mul(pc_real a, pc_real b) { return a * b; }
static inline pc_real pc_r_div(pc_real a, pc_real b)
{ return b != 0.0f ? a / b : (a > 0 ? PC_REAL_MAX : a < 0 ? PC_REAL_MIN : 0.0f); }
static inline pc_real pc_r_abs(pc_real a) { return a < 0 ? -a : a; }
static inline int32_t pc_r_floor(pc_real a)
{ int32_t i = (int32_t)a; return (pc_real)i > a ? i - 1 : i; }
static inline int32_t pc_r_round(pc_real a) { return pc_r_floor(a + 0.5f); }
static inline pc_real pc_r_from_int(int32_t i) { return (pc_real)i; }
PCDEF pc_real pc_r_sqrt(pc_real a); /* sqrtf; defined in panelcut.c */
#endif

typedef struct pc_point { pc_real x, y; } pc_point;
static inline pc_point pc_point_make(pc_real x, pc_real y) { pc_point p; p.x = x; p.y = y; return p; }

/* ---- memory -------------------------------------------------------------- */
typedef struct pc_allocator {
    void *(*alloc)(void *user, size_t size); /* NULL result = failure */
    void (*free)(void *user, void *ptr);     /* ptr may be NULL */
    void *user;
} pc_allocator;

/* A bump allocator over a caller block, for builds with no heap. free() only
   gives memory back when it frees the most recent allocation (stack order),
   which is the order panelcut frees its temporaries in. */
typedef struct pc_block_allocator {
    unsigned char *base;
    size_t size, used, peak;
} pc_block_allocator;
PCDEF pc_allocator pc_block_allocator_init(pc_block_allocator *b, void *block, size_t size);
/* Frees an array that a panelcut call returned to you (pc_panel_sample,
   pc_bezier_fit, pc_bezier_sample), with the allocator you passed to it. */
PCDEF void pc_free(const pc_allocator *a, void *ptr);

/* ---- progress and cancellation ------------------------------------------ */
/* Called now and then by long calls; stage names a pc_stage, done/total its
   progress. A non-zero return stops the call with PC_ERR_CANCELLED. */
typedef int (*pc_progress_fn)(void *user, int stage, int done, int total);
typedef enum pc_stage {
    PC_STAGE_ROUGH = 1, PC_STAGE_GVF, PC_STAGE_SNAKE, PC_STAGE_REFINE,
    PC_STAGE_DARTS, PC_STAGE_BEZIER, PC_STAGE_SHEET
} pc_stage;

/* ---- optional threads: a caller-supplied "parallel for" ------------------- */
/* The library creates no threads. A call that has independent jobs hands
   them to run, which must call job(ctx, i) once for every i in [0, n), on
   any threads in any order, and return when all have returned. With run
   NULL the jobs run in turn on the calling thread. The results do not
   depend on the order or the threads (each job writes only its own slot).
   Two kinds of jobs:
   - the panels of pc_find_panels (pc_sheet_params.parallel). While run is
     set, the allocator and the progress callback are called from those
     threads, possibly at once: both must be thread-safe (the C library's
     malloc is; pc_block_allocator is not); each job's working memory is
     capped on its own (max_memory), so the peak is up to the number of
     threads times one job's.
   - the steps of one extraction (pc_extract_params.parallel): each GVF
     iteration's rows, each refinement pass's points, the closed-dart
     Hough's theta rows (pc_hough_params.parallel), in 8 parts when the work
     is large enough (a 60-dpi panel's refinement and up). These jobs neither
     allocate nor report progress; run is called once per iteration (about
     50 times a click), so a pool of waiting threads serves it better than
     threads created per call. Measured on 2 cores: README, Performance. */
typedef void (*pc_job_fn)(void *ctx, int index);
typedef struct pc_parallel {
    void (*run)(void *user, int n, pc_job_fn job, void *ctx);
    void *user;
} pc_parallel;

/* ---- images -------------------------------------------------------------- */
typedef struct pc_image {
    int width, height;
    int stride;                   /* bytes from one row to the next */
    int channels;                 /* 1 grey, 2 grey+alpha, 3 RGB, 4 RGBA */
    const unsigned char *data;
} pc_image;

/* Checks a view: sides 1..PC_MAX_SIDE, channels 1..4, stride >= width *
   channels, stride * height fits in size_t, data not NULL. */
PCDEF pc_status pc_image_check(const pc_image *img);

/* Write callback: returns non-zero on success (as stb_image_write's). */
typedef int (*pc_write_fn)(void *user, const void *data, size_t n);

/* ===========================================================================
   Integer image kernels (every build). Planes are row-major with a stride
   counted in ELEMENTS of the plane's type. Output buffers belong to the
   caller and must hold height * stride elements.
   ======================================================================== */

/* 1. Grey from 1-4 channels, BT.601 weights (77, 150, 29)/256, rounded. Alpha
   is ignored (a scan has none that matters). */
PCDEF pc_status pc_grey(const pc_image *img, unsigned char *out, int out_stride);

/* 2. Gaussian blur, sigma in [0.5, 32] px, separable, clamp-to-edge. For
   sigma <= PC_GAUSS_EXACT_MAX the integer kernel is sampled exactly (taps sum
   to 2^PC_GAUSS_SHIFT); above it three box passes of widths chosen for the
   same variance (cost per pixel independent of sigma). In-place (dst == src)
   is allowed. */
#define PC_GAUSS_SHIFT 14
#define PC_GAUSS_EXACT_MAX 3
PCDEF pc_status pc_gaussian_u8(const unsigned char *src, int w, int h, int src_stride,
                               unsigned char *dst, int dst_stride, pc_real sigma,
                               const pc_allocator *a);
PCDEF pc_status pc_gaussian_u16(const uint16_t *src, int w, int h, int src_stride,
                                uint16_t *dst, int dst_stride, pc_real sigma,
                                const pc_allocator *a);
/* The integer kernel used for a given sigma (exact branch): writes 2r+1 taps
   summing to 2^PC_GAUSS_SHIFT into taps (room for max_taps), sets *radius. */
PCDEF pc_status pc_gaussian_taps(pc_real sigma, int32_t *taps, int max_taps, int *radius);

/* 3. Gradient: Sobel 3x3 (unnormalised: an ideal step of height 1 gives 4),
   clamp-to-edge. Any of gx, gy, mag may be NULL. mag = round(sqrt(gx^2+gy^2))
   by integer square root, at most 1443. */
PCDEF pc_status pc_gradient(const unsigned char *src, int w, int h, int stride,
                            int16_t *gx, int16_t *gy, uint16_t *mag, int out_stride);
/* I_gg = G_sigma * |grad I| (the paper's section 2, step 2), one call. */
PCDEF pc_status pc_gradient_blurred(const unsigned char *src, int w, int h, int stride,
                                    pc_real sigma, uint16_t *out, int out_stride,
                                    const pc_allocator *a);

/* 4. Canny. Thresholds are absolute magnitudes (Sobel units of the input)
   when relative == 0; otherwise high is the given percentile (0..1, default
   0.7) of the non-zero magnitudes and low = low_ratio * high (default 0.4),
   as MATLAB's edge(). sigma 0 = no smoothing. Output: 255 edge, 0 not. */
typedef struct pc_canny_params {
    pc_real sigma;      /* pre-smoothing, 0 = none */
    int relative;       /* 0: low/high absolute; 1: percentile */
    pc_real low, high;  /* absolute thresholds (relative == 0) */
    pc_real high_percentile; /* 0 = 0.7 (relative == 1) */
    pc_real low_ratio;       /* 0 = 0.4 (relative == 1) */
} pc_canny_params;
PCDEF pc_status pc_canny_u8(const unsigned char *src, int w, int h, int stride,
                            const pc_canny_params *p, unsigned char *edges, int edge_stride,
                            const pc_allocator *a);
PCDEF pc_status pc_canny_u16(const uint16_t *src, int w, int h, int stride,
                             const pc_canny_params *p, unsigned char *edges, int edge_stride,
                             const pc_allocator *a);

/* 5. Harris corners: Sobel gradients, 3x3 box window (blockSize 3),
   R = det(M) - k trace(M)^2 with k = k_num / 1024 (default 41, ~0.04), in
   64-bit integers; local maxima over a (2 nms_radius + 1)^2 window, above
   threshold_ratio (0..1, default 0.01) times the largest response; strongest
   first, at most max_out. A mask (non-zero = allowed, may be NULL) limits
   where corners may be reported. */
typedef struct pc_corner { pc_real x, y; int64_t response; } pc_corner;
typedef struct pc_harris_params {
    int k_num;               /* 0 = 41 */
    int nms_radius;          /* 0 = 2 */
    pc_real threshold_ratio; /* 0 = 0.01 */
    pc_real sigma;           /* pre-smoothing of the image, 0 = none */
} pc_harris_params;
PCDEF pc_status pc_harris_response(const unsigned char *src, int w, int h, int stride,
                                   int64_t *resp, int resp_stride, int k_num);
PCDEF pc_status pc_harris(const unsigned char *src, int w, int h, int stride,
                          const unsigned char *mask, int mask_stride,
                          const pc_harris_params *p, pc_corner *out, int max_out, int *n_out,
                          const pc_allocator *a);

/* 6. Hough lines x cos(theta) + y sin(theta) = rho over the edge pixels
   (non-zero) that the mask allows (mask may be NULL). theta in [0, pi),
   theta_steps bins (default 180: 1 degree), rho step rho_res px (default 1).
   Peaks: local maxima with at least min_votes (default 20), suppressed within
   nms_theta bins and nms_rho bins of a stronger one; strongest first. Integer
   trigonometry (Q14 table built without floating point). */
typedef struct pc_line { pc_real theta, rho; int votes; } pc_line;
typedef struct pc_hough_params {
    int theta_steps;  /* 0 = 180 */
    pc_real rho_res;  /* 0 = 1 px */
    int min_votes;    /* 0 = 20 */
    int nms_theta;    /* 0 = 2 bins */
    int nms_rho;      /* 0 = 2 bins */
    pc_parallel parallel; /* the votes in parts of theta rows; zero: in turn */
} pc_hough_params;
PCDEF pc_status pc_hough_lines(const unsigned char *edges, int w, int h, int stride,
                               const unsigned char *mask, int mask_stride,
                               const pc_hough_params *p, pc_line *out, int max_out, int *n_out,
                               const pc_allocator *a);

/* 7. The edge pixel nearest (Euclidean, ties: smallest y then x) to (cx, cy)
   within radius px (the paper's P_e). PC_ERR_NO_EDGE when there is none,
   PC_ERR_OUTSIDE when the point is outside the image. */
PCDEF pc_status pc_nearest_edge(const unsigned char *edges, int w, int h, int stride,
                                pc_point at, int radius, int *ex, int *ey);

/* ===========================================================================
   Panel extraction (section 2 of the paper)
   ======================================================================== */
typedef enum pc_edge_kind { PC_EDGE_AUTO = 0, PC_EDGE_LINE, PC_EDGE_FILL } pc_edge_kind;

typedef struct pc_bezier { pc_point p[4]; } pc_bezier;
typedef struct pc_dart { pc_point apex; pc_point legs[2]; } pc_dart;
/* A notch: where a ring (or dot) drawn on the cutting line marks a match
   point. at is on the cutting line, dir the unit normal into the panel. */
typedef struct pc_notch { pc_point at; pc_point dir; } pc_notch;

typedef struct pc_extract_params {
    pc_edge_kind edge;        /* 0 = decide from the image around the click
                                 (and the other kind when the first one's
                                 boundary trace cannot close, or it finds
                                 no edge or runs along the image border
                                 while the other's contour passes within
                                 search_radius of the click) */
    pc_real px_per_mm;        /* 0 = unknown; scales the defaults when known */
    pc_real rough_sigma;      /* sigma of I_gg; 0 = measured default */
    int search_radius;        /* px around the click for P_e; 0 = 25 */
    pc_real gvf_mu;           /* 0 = 0.2 */
    int gvf_iterations;       /* 0 = measured default (at half
                                 resolution for a line 6+ px wide) */
    pc_real snake_alpha, snake_beta, snake_gamma; /* 0 = defaults */
    int snake_iterations;     /* cap; 0 = default */
    pc_real snake_tolerance;  /* px of largest motion to stop; 0 = 0.05 */
    int no_darts;             /* 1: skip the dart stage */
    pc_real dart_t1_deg;      /* T1: largest angle between dart legs; 0 = default */
    pc_real dart_t2;          /* T2: px from intersection to corner; 0 = default */
    pc_real err_max;          /* Bezier fitting error, px; 0 = 0.5 */
    pc_real corner_deg;       /* turning angle that makes a corner; 0 = default */
    size_t max_memory;        /* cap on working memory, bytes; 0 = none */
    pc_progress_fn progress;  /* may be NULL */
    void *progress_user;
    pc_parallel parallel;     /* a "parallel for" for the steps of one
                                 extraction (GVF iterations, refinement,
                                 the closed-dart Hough); zero: in turn.
                                 Same result either way. */
} pc_extract_params;

/* Diagnostics per stage. */
typedef struct pc_extract_diag {
    pc_edge_kind edge_used;
    int rough_points;         /* length of the rough trace */
    pc_real line_width;       /* stroke width the rough stage measured, px */
    int paper_level, ink_level; /* grey of paper and line (fill mode: the
                                   brighter and darker side of the edge) */
    int region_x, region_y, region_w, region_h; /* GVF region */
    int gvf_iterations;
    int snake_iterations;
    pc_real snake_motion;     /* largest motion at the last iteration */
    int refine_points;        /* boundary points refined to sub-pixel */
    int hough_lines, harris_corners, dart_candidates;
    int bezier_segments;
    pc_real bezier_max_error;
    size_t peak_memory;       /* bytes */
} pc_extract_diag;

typedef struct pc_panel {
    pc_point click;
    pc_bezier *segments; int n_segments;  /* closed chain: seg[i].p[3] == seg[i+1].p[0] */
    pc_dart *darts; int n_darts;
    pc_notch *notches; int n_notches;     /* line mode: ring notches cut from the outline */
    pc_point *boundary; int n_boundary;   /* dense boundary z, closed, clockwise */
    pc_real area, perimeter;              /* px^2, px, of the fitted curves */
    pc_extract_diag diag;
    pc_allocator alloc;                   /* what pc_panel_free uses */
} pc_panel;

/* The whole job: one click to one panel. */
PCDEF pc_status pc_extract_panel(const pc_image *img, pc_point click,
                                 const pc_extract_params *p, const pc_allocator *a,
                                 pc_panel *out);
PCDEF void pc_panel_free(pc_panel *panel);

/* Bytes of workspace an extraction on a w x h image needs at most, for a
   pc_block_allocator (with the default parameters or those given). */
PCDEF pc_status pc_extract_workspace_size(int w, int h, const pc_extract_params *p, size_t *bytes);

/* The panel's curves sampled to a closed polyline with points at most
   spacing px apart (first point not repeated). *pts is allocated with a. */
PCDEF pc_status pc_panel_sample(const pc_panel *panel, pc_real spacing, const pc_allocator *a,
                                pc_point **pts, int *n);

/* ---- stages (public so an app can tune or replace one) ------------------ */

/* Moore-neighbour boundary tracing (as MATLAB's bwtraceboundary) of the
   8-connected object of non-zero pixels of mask that contains (sx, sy), from
   that pixel, until it returns to the start with the same entry direction.
   Writes at most max_pts pixel positions (xs, ys). PC_ERR_OPEN_TRACE when the
   object is a single pixel or the cap is hit. */
PCDEF pc_status pc_trace_boundary(const unsigned char *mask, int w, int h, int stride,
                                  int sx, int sy, int *xs, int *ys, int max_pts, int *n_pts);

/* A contour: n points, closed, with its own allocator. */
typedef struct pc_contour { pc_point *pts; int n; pc_allocator alloc; } pc_contour;
PCDEF void pc_contour_free(pc_contour *c);

/* A contour holding a copy of pts[0..n-1], allocated with a (for a boundary
   an app made itself: the stages below reallocate z->pts through z->alloc,
   so its points must come from panelcut). PC_ERR_SIZE n < 1 or > 2^24. */
PCDEF pc_status pc_contour_make(const pc_point *pts, int n, const pc_allocator *a, pc_contour *out);

/* Stage 1: the rough boundary around the panel near the click (grey image).
   diag (may be NULL) receives what the later stages read: edge_used,
   line_width, paper_level, ink_level, and region_* (the GVF region the whole
   job uses: the contour's box plus 3 line widths + 8 px). An app that
   replaces this stage fills those fields itself. */
PCDEF pc_status pc_rough_contour(const unsigned char *grey, int w, int h, int stride,
                                 pc_point click, const pc_extract_params *p,
                                 const pc_allocator *a, pc_contour *out, pc_extract_diag *diag);

/* Stage 2's edge map f (Sec. 2: normalised to [0, 1]) of the region
   (rx, ry, rw, rh) of the grey image, row-major in f[rw * rh]. Line mode:
   the stroke's darkness (paper_level to ink_level), whose ridge is the
   line's centre; fill mode: |grad I| (capped at 4 x the levels' contrast),
   normalised over the region. rough: the rough stage's diag (edge_used
   LINE or FILL, line_width, paper_level > ink_level; PC_ERR_RANGE
   otherwise). PC_ERR_RANGE also for a region not inside the image or under
   2 x 2. The whole job computes the same values on a band of the region. */
PCDEF pc_status pc_edge_map(const unsigned char *grey, int w, int h, int stride,
                            const pc_extract_diag *rough, int rx, int ry, int rw, int rh,
                            const pc_allocator *a, pc_real *f);

/* Stage 2: GVF (Xu & Prince 1998, eq. (6)) of edge map f (values in [0,1])
   on a w x h grid: u, v (caller buffers of w*h) start at grad f. */
PCDEF pc_status pc_gvf(const pc_real *f, int w, int h, pc_real mu, int iterations,
                       pc_real *u, pc_real *v, const pc_allocator *a,
                       pc_progress_fn progress, void *progress_user);

/* Stage 3: snake, eq. (9), semi-implicit. The contour c (in field
   coordinates: field pixel (0,0) at (ox, oy) of the image) moves in the
   field (u, v) of size w x h; resampled to spacing px. */
typedef struct pc_snake_params {
    pc_real alpha, beta, gamma, kappa; /* 0 = defaults */
    pc_real spacing;                   /* 0 = 1 px */
    int iterations;                    /* cap; 0 = 300 */
    pc_real tolerance;                 /* 0 = 0.05 px */
} pc_snake_params;
PCDEF pc_status pc_snake(pc_contour *c, const pc_real *u, const pc_real *v, int w, int h,
                         int ox, int oy, const pc_snake_params *p, int *iterations_used,
                         pc_real *last_motion);

/* Stage 4 (beyond the paper): sub-pixel refinement of the snake's boundary
   z (image coordinates): each point moves along its normal, by at most the
   line width + 2 px, to the centroid of the stroke's darkness (line mode:
   the line's centre) or of |dI/dn| (fill mode: the step edge); line mode
   then puts lone one-point spikes back on their neighbours' chord.
   *n_refined (may be NULL) = moves made (two passes: up to 2 per point).
   rough as for pc_edge_map.
   Temporaries through z->alloc. PC_ERR_SIZE z->n < 3 or > 2^20,
   PC_ERR_OUTSIDE z entirely outside the image. */
PCDEF pc_status pc_refine_boundary(const unsigned char *grey, int w, int h, int stride,
                                   const pc_extract_diag *rough, pc_contour *z, int *n_refined);

/* Stage 5: corners, darts and notches of the refined boundary z (Sec. 2,
   steps 1-7, and beyond): notches cut straight across (line mode's rings,
   a cut piece's snips), closed darts (both legs drawn inside the panel)
   spliced in, corners snapped to their sides' intersection, open darts
   spliced as b_i -> q_p -> b_j, notch positions found on the result. z is
   rewritten in place (through z->alloc; on failure it stays a valid
   contour, possibly partly processed). breaks are indices into the new z:
   pass them to pc_bezier_fit to keep corners and dart points sharp.
   p as for pc_extract_panel (dart_t1_deg, corner_deg, px_per_mm, no_darts,
   max_memory, progress; NULL = defaults). Everything in the set is a plain
   allocation of z->alloc; pc_dart_set_free frees it. */
typedef struct pc_dart_set {
    int *breaks; int n_breaks;            /* corners, ascending indices into z */
    pc_dart *darts; int n_darts;
    pc_notch *notches; int n_notches;
    pc_allocator alloc;
} pc_dart_set;
PCDEF pc_status pc_find_darts(const unsigned char *grey, int w, int h, int stride,
                              const pc_extract_diag *rough, const pc_extract_params *p,
                              pc_contour *z, pc_dart_set *out);
PCDEF void pc_dart_set_free(pc_dart_set *s);

/* Cubic Bezier fit of a closed polyline (eqs. 10-15, steps a-h) with
   chord-length parameters and Newton re-parameterisation: breakpoints at the
   given indices (corners, dart points) stay; more are inserted at the worst
   point until every point is within err_max (px, 0 = 0.5) and each
   segment's mean distance within err_max / 4, then inserted ones that are
   not needed are dropped again. Joins at inserted breakpoints
   are tangent-continuous (unless the data turns by more than ~45 degrees
   there); given breakpoints are sharp corners with free tangents.
   pts[0..n-1] is closed (first point not repeated); duplicate points are
   ignored. *segs (n_segs curves, a closed chain: seg[i].p[3] ==
   seg[i+1].p[0] exactly, the last ends at the first's start, which is a
   breakpoint) is a plain allocation of a (malloc when a is NULL): free it
   with pc_free(a, *segs). *max_error (may be
   NULL) = largest distance from an input point to its segment, at its
   parameter after Newton re-parameterisation (an upper bound of the
   distance to the curve). PC_ERR_ARG: NULL pts/segs/n_segs, n_breaks < 0,
   breaks NULL with n_breaks > 0, a break index outside 0..n-1;
   PC_ERR_SIZE: n < 2 or n > 2^20; PC_ERR_RANGE: err_max < 0;
   PC_ERR_DEGENERATE: fewer than 2 distinct points; PC_ERR_LIMIT: the
   segment or iteration cap was reached. Fixed build: a segment whose
   control point would pass +-32767 px (Q16.16) is split instead of
   saturated; PC_ERR_LIMIT when that cannot be done. */
PCDEF pc_status pc_bezier_fit(const pc_point *pts, int n, const int *breaks, int n_breaks,
                              pc_real err_max, const pc_allocator *a,
                              pc_bezier **segs, int *n_segs, pc_real *max_error);
/* The point of cubic b at t in [0, 1] (exact end points at t = 0 and 1). */
PCDEF pc_point pc_bezier_point(const pc_bezier *b, pc_real t);
/* The closed chain segs[0..n_segs-1] sampled so that consecutive points
   (and the last and first) are at most spacing px apart; the first point of
   every segment is a sample, the chain's first point is not repeated. *pts
   is a plain allocation of a: free it with pc_free(a, *pts).
   PC_ERR_ARG NULL pointers, PC_ERR_SIZE n_segs < 1, PC_ERR_RANGE spacing
   <= 0, PC_ERR_LIMIT more than 2^24 points. */
PCDEF pc_status pc_bezier_sample(const pc_bezier *segs, int n_segs, pc_real spacing,
                                 const pc_allocator *a, pc_point **pts, int *n);
/* Exact signed area (px^2) of the closed chain by Green's theorem on the
   cubics: positive for clockwise on screen (y down). In the fixed build
   the result saturates at PC_REAL_MAX (~32767 px^2; pc_write_json then
   writes the curves' exact area from the 64-bit sum, valid to 2^31 px^2).
   0 for NULL / n < 1. */
PCDEF pc_real pc_bezier_chain_area(const pc_bezier *segs, int n);
/* Arc length (px) of the chain by adaptive subdivision (Gravesen's
   chord/polygon estimate, relative accuracy far below 1e-4). Saturates at
   PC_REAL_MAX (32767 px) in the fixed build (pc_write_json's perimeter_px
   is then the exact 64-bit sum). 0 for NULL / n < 1. */
PCDEF pc_real pc_bezier_chain_length(const pc_bezier *segs, int n);

/* ==== Transforms (section 3 of the paper) */
/* ===========================================================================
   Transforms, landmark warps and bodies (section 3 of the paper: resizing)
   ======================================================================== */

/* A plane transform: a 3x3 matrix m (row-major) acting on homogeneous
   points. With shift = 0, (x, y) maps to ((m0 x + m1 y + m2) / w,
   (m3 x + m4 y + m5) / w), w = m6 x + m7 y + m8. shift is 0 for every
   similarity and affine transform and for every transform of the float
   build. A projective transform of the fixed build has shift > 0: m then
   acts on coordinates in units of 2^shift px (input divided by 2^shift, the
   result multiplied by it) and is scaled as a whole, so that Q16.16 keeps
   its perspective row (about 1e-4 per px). Build transforms with the calls
   below rather than by hand.
   Similarity: m = [h1 h2 tx; -h2 h1 ty; 0 0 1] (the paper's eq. in 3.1:
   rotation, one scale, translation; never a reflection). Affine:
   [a1 a2 tx; a3 a4 ty; 0 0 1] (3.2). Projective: any invertible matrix.
   Precision: in float, a transform recovered from exact pairs maps them to
   within ~1e-4 px (coordinates up to ~1000 px); in Q16.16 each matrix entry
   is rounded to 2^-16, which bounds the error by about 2^-17 (|x| + |y| + 1)
   px (0.02 px at 1000 px; projective: ~0.05 px). Coordinates must stay
   below PC_REAL_MAX (32767) in the fixed build. */
typedef enum pc_transform_kind {
    PC_TRANSFORM_SIMILARITY = 1, PC_TRANSFORM_AFFINE, PC_TRANSFORM_PROJECTIVE
} pc_transform_kind;
typedef struct pc_transform {
    pc_real m[9];
    int shift;
    pc_transform_kind kind;
} pc_transform;

/* The identity (kind similarity). */
PCDEF pc_transform pc_transform_identity(void);
/* Section 3.1: the nonreflective similarity that maps tape (sp1, ep1) on the
   panel onto tape (sp2, ep2). PC_ERR_DEGENERATE when either tape has zero
   length, PC_ERR_ARG for NULL or NaN/inf input. */
PCDEF pc_status pc_transform_similarity_2pt(pc_point sp1, pc_point ep1, pc_point sp2, pc_point ep2,
                                            pc_transform *out);
/* Section 3.2: the affine transform with src[i] -> dst[i], i = 0..2.
   PC_ERR_DEGENERATE when src or dst is collinear (or has coincident
   points); *reflects (may be NULL) = 1 when the map reverses orientation. */
PCDEF pc_status pc_transform_affine_3pt(const pc_point src[3], const pc_point dst[3],
                                        pc_transform *out, int *reflects);
/* Least squares from n pairs (beyond the paper): similarity needs n >= 2,
   affine n >= 3, projective n >= 4 (normalised DLT: Hartley's
   normalisation, h33 = 1, 8x8 normal equations by Gaussian elimination with
   partial pivoting). *rms (may be NULL) = sqrt(mean |T(src_i) - dst_i|^2),
   px. *reflects (may be NULL): orientation reversed (at the centroid of src
   for a projective map). Errors: PC_ERR_ARG NULL, NaN/inf coordinates or
   n below the model's minimum; PC_ERR_SIZE n > 65536; PC_ERR_DEGENERATE all
   src (or dst) points coincident, or collinear for affine/projective (for
   n = 4, any collinear triple); PC_ERR_SINGULAR the system is singular. */
PCDEF pc_status pc_transform_fit_similarity(const pc_point *src, const pc_point *dst, int n,
                                            pc_transform *out, pc_real *rms);
PCDEF pc_status pc_transform_fit_affine(const pc_point *src, const pc_point *dst, int n,
                                        pc_transform *out, pc_real *rms, int *reflects);
PCDEF pc_status pc_transform_fit_projective(const pc_point *src, const pc_point *dst, int n,
                                            pc_transform *out, pc_real *rms, int *reflects);
/* T(p). A projective point mapped to infinity saturates (PC_REAL_MAX). */
PCDEF pc_point pc_transform_apply(const pc_transform *t, pc_point p);
/* The inverse. PC_ERR_SINGULAR when t is not invertible. */
PCDEF pc_status pc_transform_invert(const pc_transform *t, pc_transform *out);
/* out = first `a`, then `b`: out(p) = b(a(p)); kind is the more general. */
PCDEF pc_status pc_transform_compose(const pc_transform *a, const pc_transform *b, pc_transform *out);

/* The panel mapped by t. Similarity / affine: control points, darts,
   boundary and click mapped exactly (the affine image of a cubic Bezier is
   the cubic of the mapped control points), area and perimeter recomputed.
   Projective: the dense boundary (or, without one, the curves sampled at
   0.5 px) is mapped and refitted with pc_bezier_fit at err_max (px, 0 = 0.5;
   breakpoints at the mapped segment ends); darts mapped pointwise. out is
   allocated with a (NULL = malloc) and freed by pc_panel_free.
   PC_ERR_RANGE (fixed build) when a mapped point leaves +-32767 px. */
PCDEF pc_status pc_panel_transform(const pc_panel *in, const pc_transform *t, pc_real err_max,
                                   const pc_allocator *a, pc_panel *out);

/* ---- landmark warps (beyond the paper) ---------------------------------
   pc_warp: the thin-plate spline through n >= 3 landmark pairs (src[i] ->
   dst[i] exactly; the least-bending smooth map; affine far away).
   Coincident source landmarks are merged (their targets averaged).
   PC_ERR_ARG NULL / NaN / n < 3, PC_ERR_SIZE n > 1024, PC_ERR_DEGENERATE
   fewer than 3 distinct or all collinear source points, PC_ERR_SINGULAR. */
typedef struct pc_warp {
    int n;                 /* distinct landmarks */
    pc_point *c;           /* their source positions, normalised */
    pc_real *wx, *wy;      /* n kernel weights + 3 affine terms, per axis */
    int shift;             /* kernel weights are stored divided by 2^shift
                              (fixed build, where they pass Q16.16; 0 in float) */
    pc_point center; pc_real scale; /* normalisation: (p - center) / scale */
    pc_allocator alloc;
} pc_warp;
PCDEF pc_status pc_warp_fit(const pc_point *src, const pc_point *dst, int n,
                            const pc_allocator *a, pc_warp *out);
PCDEF pc_point pc_warp_apply(const pc_warp *w, pc_point p);
PCDEF void pc_warp_free(pc_warp *w);

/* Grading a panel to another size from n >= 2 landmark pairs (measured on
   patterns-dev/resize.json, see the README: the thin-plate spline alone
   leaves up to ~5 px where a curve's depth changes between sizes). Landmarks
   within 1 px of the panel's outline cut it into arcs; each arc is mapped by
   the similarity that takes its two end landmarks to theirs, plus a stretch
   across the chord (the chord still maps exactly) fitted so that the arc's
   end directions turn only by the panel's overall rotation (the rotation
   factor of the least-squares affine map of all landmarks): drafted curves
   keep their end directions between sizes while their chords turn. The
   stretch is regularised, so a nearly straight arc keeps the similarity.
   Landmarks off the outline, darts'
   apexes and (with fewer than 2 landmarks on the outline) the whole outline
   use the thin-plate spline (n >= 3). The mapped outline is refitted with
   pc_bezier_fit at err_max (0 = 0.5 px), breakpoints at the landmarks. The
   outline is the panel's curves sampled at 0.5 px, or its boundary when it
   has no curves. Errors as pc_warp_fit, plus PC_ERR_ARG n < 2, and
   PC_ERR_RANGE (fixed build) when the mapped panel leaves +-32767 px. */
PCDEF pc_status pc_panel_warp(const pc_panel *in, const pc_point *src, const pc_point *dst, int n,
                              pc_real err_max, const pc_allocator *a, pc_panel *out);

/* ---- bodies: front / side view and girths -------------------------------
   A body is a triangle mesh: verts[3 * nv] (x, y, z in mm as pc_real; +y up,
   the body faces +z, +x its left, as /shared/bodies) and tris[3 * nt]
   (0-based int32 indices). The fixed build holds mm up to 32767 (a body is
   ~1800 mm: fine; squared lengths are taken in 64-bit). */
typedef enum pc_body_view { PC_VIEW_FRONT = 0, PC_VIEW_SIDE = 1 } pc_body_view;
/* mm to px: px = ox + scale * h_mm, py = oy - scale * y_mm, where h is x
   (front view, seen from the front: +x to the right) or z (side view, seen
   from the body's right: the front, +z, to the right). */
typedef struct pc_body_map { pc_real scale, ox, oy; pc_body_view view; } pc_body_map;
/* The silhouette: every triangle's projection filled (pixel centres inside),
   PC_BODY_INK on PC_BODY_PAPER, with margin px round the bounding box. The
   image (width x height, stride = width) is allocated with a: pc_free(a,
   *pixels). PC_ERR_RANGE px_per_mm <= 0 or margin < 0; PC_ERR_SIZE a side
   beyond PC_MAX_SIDE; PC_ERR_ARG bad indices / NULL. Work O(nt + pixels). */
#define PC_BODY_INK 64
#define PC_BODY_PAPER 255
PCDEF pc_status pc_body_render(const pc_real *verts, int nv, const int32_t *tris, int nt,
                               pc_body_view view, pc_real px_per_mm, int margin,
                               const pc_allocator *a, unsigned char **pixels,
                               int *width, int *height, pc_body_map *map);
/* The mesh cut by the plane y = height_mm: its closed loops (a vertex on the
   plane counts as above it). The torso loop is the one that straddles x = 0
   (largest convex-hull area if several; if none does, the largest). girth =
   the perimeter of the torso loop's convex hull in the x-z plane: what a
   tape pulled taut round the body reads (it bridges the hollows between
   the breasts, of the spine, between the buttocks), as the bodies' README
   measures; loop_length is the raw loop's length. PC_ERR_DEGENERATE when
   the plane misses the mesh (n_loops 0), PC_ERR_LIMIT an open loop
   (non-manifold mesh). Work O(nt log nt). */
typedef struct pc_body_slice {
    pc_real height;                      /* mm, the plane */
    int n_loops, torso;
    pc_real girth, loop_length;          /* mm, torso loop */
    pc_real xmin, xmax, zmin, zmax;      /* torso loop's extent, mm */
} pc_body_slice;
PCDEF pc_status pc_body_girth(const pc_real *verts, int nv, const int32_t *tris, int nt,
                              pc_real height_mm, const pc_allocator *a, pc_body_slice *out);
/* Beyond the paper: the target tape on the body's view for a panel that
   covers `fraction` of the girth (0.25 for a quarter panel: a skirt front
   from the centre front to the side seam), with ease_mm added: length L =
   fraction * girth + ease_mm, drawn horizontally at the slice height from
   the centre line (x = 0, or z = 0 in the side view) towards +x:
   sp = map(0, s->height), ep = map(L, s->height). PC_ERR_RANGE fraction <= 0
   or L <= 0. The panel's own tape (e.g. its
   waist line from centre front to side) then resizes it with
   pc_transform_similarity_2pt, no hand-drawn second tape needed. */
PCDEF pc_status pc_body_tape(const pc_body_slice *s, const pc_body_map *map,
                             pc_real fraction, pc_real ease_mm, pc_point *sp, pc_point *ep);

/* ==== Whole sheet */
/* ===========================================================================
   Whole sheet: every panel of a sheet without a click (issue 9)
   ======================================================================== */
/* pc_find_panels seeds every panel itself, then extracts each with
   pc_extract_panel at a click on the seed's outline (same pipeline and
   accuracy as a user's click: the same panel, bit for bit; the sheet's
   grey and sigma-1 smoothing are lent to each extraction, so its rough
   stage smooths only the bands at its window's edges again).
   Seeding (line sheets: dark lines on paper). The grey image, smoothed by a
   Gaussian of sigma 1, is thresholded at the mid level between the paper
   (median) and the ink (0.2 % darkest); ink runs are labelled 8-connected and
   paper runs 4-connected. A paper component that does not reach the image
   border is a hole of the ink component just left of its first pixel; an
   ink component inside a hole is nested in that hole's component.
   An ink component is a panel seed when
     closed:   its holes and what is nested in them cover >= 1.5 times its
               own ink (an outline encloses much; text, arrows, crop marks,
               legend line samples, a filled logo do not);
     large:    its filled box has both sides >= min_side_mm (12 mm) and its
               filled area >= min_area_mm2 (1500 mm^2; the smallest panel of
               patterns-dev is 21 x 110 mm, 3283 mm^2); without a scale the
               sizes are taken at 2 px/mm (the lowest resolution of the
               data), so only smaller marks pass unnoticed;
     on top:   not nested in another seed (an inner closed line - pocket
               placement, fish-eye dart, a label box - belongs to the panel
               it is drawn in). A component spanning >= 90 % of both image
               sides with nothing but other seeds inside is the sheet's
               border: it is not a panel and what it encloses counts as top
               level;
     not the test box (below).
   Fill sheets (cut pieces on a table; extract.edge = PC_EDGE_FILL, or
   decided: more than 20 % of the image darker than the Otsu level of a
   light-on-dark picture): the pieces are the light components that do not
   reach the image border, with the same size rule.
   Click: the centre of the ink run just left (or right) of the seed's
   leftmost (rightmost) interior pixel on a row at 50, 40, 60, 30, 70 % of
   its height (on the outline, not on a label running past it); a result is
   kept when its boundary's box lies within the seed's box (+4 px) and
   covers >= 50 % of each of its sides, else the next click is tried.
   Reading order: the topmost remaining panel (top edge) opens a row, which
   takes every remaining panel whose top edge lies above that panel's
   vertical middle; a row is read left to right (by left edge).
   Scale (px/mm): the caller's extract.px_per_mm, else the printed test box:
   a closed ink ring around a paper hole whose fitted sides (sub-pixel edge
   crossings at the mid level of paper and ink, a least-squares line per
   side, outliers > 1 px dropped) form a rectangle with the aspect ratio of
   test_box_w_mm x test_box_h_mm (default 100 x 50 mm, the inner white box
   of FreeSewing's black 4 x 2 inch box; a 50 mm square: 50 x 50) within
   1.5 %; px/mm = the mean of (inner width / w_mm) and (inner height /
   h_mm). With the caller's scale the box is still measured (and must be
   within 5 % of the expected size). The box is never a panel.
   Work: two passes over the image plus the runs (capped by max_runs), then
   one extraction per seed (capped by max_panels). Progress: extract.progress
   gets the extraction's own stages and PC_STAGE_SHEET (done = panels
   extracted, total = seeds) between panels; non-zero cancels
   (PC_ERR_CANCELLED, every output freed). */
typedef struct pc_sheet_params {
    pc_extract_params extract;  /* for each panel; px_per_mm > 0 = the caller's scale */
    pc_real test_box_w_mm, test_box_h_mm; /* inner box; 0 = 100 x 50 */
    pc_real min_side_mm;        /* 0 = 12 */
    pc_real min_area_mm2;       /* 0 = 1500 */
    int max_panels;             /* 0 = 256; more seeds: PC_ERR_LIMIT */
    int max_runs;               /* 0 = 1 << 23 (about 140 MB); more: PC_ERR_LIMIT */
    int seeds_only;             /* 1: no extraction (boxes and seeds only) */
    pc_parallel parallel;       /* the panels' extractions as jobs; zero: in
                                   turn (then extract.parallel, if set,
                                   serves each extraction; with this set
                                   it is not used) */
} pc_sheet_params;

/* Per panel, parallel to the panels array (index = id - 1). */
typedef struct pc_sheet_box {
    int id;                     /* 1-based, reading order */
    pc_real x0, y0, x1, y1;     /* bounding box of the extracted boundary, px
                                   (seeds_only: of the seed's ink) */
    pc_point click;             /* where the panel was extracted from */
    int seed_x0, seed_y0, seed_x1, seed_y1; /* the seed component's box, px */
    pc_status status;           /* of its extraction (PC_OK when listed) */
} pc_sheet_box;

typedef enum pc_scale_source { PC_SCALE_NONE = 0, PC_SCALE_CALLER, PC_SCALE_TEST_BOX } pc_scale_source;

typedef struct pc_sheet_result {
    pc_real px_per_mm;          /* used for the panels; 0 = unknown */
    pc_scale_source scale_source;
    int test_box_found;
    pc_point test_box[4];       /* inner box corners (tl, tr, br, bl), px */
    pc_real test_box_w_px, test_box_h_px; /* its measured sides */
    pc_real test_box_px_per_mm; /* from the box (0 when not found) */
    pc_edge_kind edge;
    int paper, ink, threshold;  /* grey levels */
    int runs, components, closed, seeds, failed; /* seeds that no click extracted */
    int rejected_small, rejected_nested;
    pc_sheet_box *boxes;        /* n_panels entries; pc_sheet_free */
    pc_allocator alloc;
} pc_sheet_result;

/* Every panel of the sheet in reading order: *panels (n_panels, each a
   pc_panel as pc_extract_panel makes it) and info->boxes are allocated with
   a; free both with pc_sheet_free. info may not be NULL. Errors: those of
   pc_image_check, PC_ERR_RANGE bad parameters, PC_ERR_FLAT no contrast,
   PC_ERR_LIMIT a cap hit, PC_ERR_NOMEM, PC_ERR_CANCELLED. A seed that no
   click extracts is counted in info->failed and left out. */
PCDEF pc_status pc_find_panels(const pc_image *img, const pc_sheet_params *p, const pc_allocator *a,
                               pc_panel **panels, int *n_panels, pc_sheet_result *info);
PCDEF void pc_sheet_free(pc_panel *panels, int n_panels, pc_sheet_result *info);

/* ===========================================================================
   Writers (through a write callback)
   ======================================================================== */
typedef struct pc_sheet_info { int width, height; pc_real px_per_mm; /* 0 = unknown */ } pc_sheet_info;
/* JSON in the documented "panelcut" schema (see README). */
PCDEF pc_status pc_write_json(const pc_sheet_info *sheet, const pc_panel *panels, int n_panels,
                              pc_write_fn write, void *user);
/* SVG: one <path> per panel from its cubic segments (M ... C ... Z; with no
   segments, its dense boundary as M ... L ... Z), id "panel-N"; each dart a
   polyline leg -> apex -> leg as its own <path>, id "panel-N-dart-M"; each
   notch a line from the cutting line 5 mm (12 px without a scale) into the
   piece, id "panel-N-notch-M" (JSON: "notches": [{"at", "dir"}]). Units:
   px with width/height = the image size and viewBox "-0.5 -0.5 W H" (so the
   image's pixel squares are the user space); when px_per_mm > 0, mm (every
   coordinate divided by px_per_mm) with width/height in mm.
   Both writers: numbers rounded half away from zero (2 decimals, 3 in mm;
   JSON px_per_mm 6), without printf or double; NaN, infinities and
   magnitudes >= 2^40 are written as null in JSON (0 in SVG). The JSON
   "outline" is the curves sampled at most 0.95 px apart (a panel with no
   segments: its boundary, densified to the same spacing). Nothing is
   allocated; output goes through write in chunks of at most 512 bytes.
   PC_ERR_LIMIT, before anything is written, when a panel's outline would
   take more than 2^20 fine samples (a perimeter of about 330 000 px: wild
   control points, not a real panel).
   PC_ERR_ARG for NULL sheet/write/panels or negative counts, PC_ERR_WRITE
   when write returns 0 (nothing more is written after that). */
PCDEF pc_status pc_write_svg(const pc_sheet_info *sheet, const pc_panel *panels, int n_panels,
                             pc_write_fn write, void *user);
/* DXF for pattern CAD (Gerber AccuMark, Lectra, Optitex, CLO, Valentina /
   Seamly2D): ASCII DXF R12 ($ACADVER AC1009), CR LF line ends, a 999
   comment line first stating the units. Sections HEADER ($ACADVER,
   $INSBASE, $EXTMIN, $EXTMAX, $INSUNITS 4 = mm or 0 = unitless), TABLES
   (LTYPE CONTINUOUS, LAYER 0 1 2 3 8, STYLE STANDARD), BLOCKS with one
   BLOCK per panel named "PANEL-N" (base point 0,0) and nothing else, and
   ENTITIES with one INSERT of each block at 0,0 (scale 1, layer 0), so
   block coordinates are sheet coordinates.
   Units and axes: DXF is y-up. With px_per_mm = s > 0 the units are mm,
       x_dxf = x / s,  y_dxf = (H - 1 - y) / s      (H = sheet height)
   and without a scale they are image px, x_dxf = x, y_dxf = H - 1 - y
   (H = 0: y_dxf = -y). The bottom-left pixel centre is the origin. The
   flip keeps the picture, so the outline still runs clockwise as seen
   (its signed area is negative in the y-up DXF).
   Numbers have 4 decimals (the writers' exact formatter).
   Layers inside each block (ASTM D6673 / AAMA-DXF, as the public
   descriptions of the standard and Valentina's AAMA exporter agree):
     layer  entity    contents                                   panelcut writes
       1    POLYLINE  cutting line, closed (70 = 1)               yes
       1    TEXT      piece name and quantity                    "Piece Name: PANEL-N",
                                                                 "Quantity: 1" (height 5 mm / 10 px)
       2    POINT     turn points: corners (segment joins whose  yes
                      tangents differ by more than ~8 degrees),
                      dart apexes and dart leg ends
       3    POINT     curve points: smooth segment joins          yes
       4    LINE      notches: from the cutting line 5 mm (12 px  yes (pc_panel.notches)
                      without a scale) into the piece
       7    LINE      grain line                                 no (not known)
       8    LINE      internal lines: dart legs (leg end -> apex) yes
      13    POINT     drill holes                                no
      14    POLYLINE  sew line                                   no (not known)
   The cutting line's vertices are the JSON "outline" points exactly (the
   curves sampled at most 0.95 px apart, every segment join a vertex, first
   point not repeated); corners and curve points are among its vertices,
   dart points are where the panel's darts put them (leg ends on the
   outline are vertices when they are segment joins, as in extracted
   panels). Same arguments, errors, chunking and
   no-allocation rule as the other writers; NaN / infinite coordinates are
   written 0. */
PCDEF pc_status pc_write_dxf(const pc_sheet_info *sheet, const pc_panel *panels, int n_panels,
                             pc_write_fn write, void *user);

#ifdef __cplusplus
}
#endif
#endif /* PANELCUT_H */

/*
MIT License

Copyright (c) 2026 the panelcut authors

Permission is hereby granted, free of charge, to any person obtaining a copy
of this software and associated documentation files (the "Software"), to deal
in the Software without restriction, including without limitation the rights
to use, copy, modify, merge, publish, distribute, sublicense, and/or sell
copies of the Software, and to permit persons to whom the Software is
furnished to do so, subject to the following conditions:

The above copyright notice and this permission notice shall be included in all
copies or substantial portions of the Software.

THE SOFTWARE IS PROVIDED "AS IS", WITHOUT WARRANTY OF ANY KIND, EXPRESS OR
IMPLIED, INCLUDING BUT NOT LIMITED TO THE WARRANTIES OF MERCHANTABILITY,
FITNESS FOR A PARTICULAR PURPOSE AND NONINFRINGEMENT. IN NO EVENT SHALL THE
AUTHORS OR COPYRIGHT HOLDERS BE LIABLE FOR ANY CLAIM, DAMAGES OR OTHER
LIABILITY, WHETHER IN AN ACTION OF CONTRACT, TORT OR OTHERWISE, ARISING FROM,
OUT OF OR IN CONNECTION WITH THE SOFTWARE OR THE USE OR OTHER DEALINGS IN THE
SOFTWARE.
*/
