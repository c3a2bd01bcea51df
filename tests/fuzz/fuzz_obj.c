/* fuzz_obj.c - libFuzzer harness (d): the OBJ reader of the body commands
   (examples/pc_obj.h: pc_obj_load, which reads a path: the bytes are put in
   a memfd and read through /proc/self/fd). Every mesh it accepts goes on
   through pc_body_girth at five heights across its extent and
   pc_body_render of both views at a scale that keeps the image within
   256 px, then pc_body_tape. */
#ifndef _GNU_SOURCE
#define _GNU_SOURCE /* memfd_create */
#endif
#include <sys/mman.h>
#include <unistd.h>
#include "fuzz_common.h"
#include "../../examples/pc_obj.h"

#ifndef PCT_FUZZ_ENTRY
#define PCT_FUZZ_ENTRY LLVMFuzzerTestOneInput
#endif

static double fo_d(pc_real r) { return (double)r / (double)PC_REAL_ONE; }

int PCT_FUZZ_ENTRY(const uint8_t *d, size_t n);
int PCT_FUZZ_ENTRY(const uint8_t *d, size_t n)
{
    const char *H = "fuzz_obj";
    char path[64];
    int fd, i, v;
    pc_obj o;
    double lo[3], hi[3];
    if (n > (size_t)1 << 20) return 0;
    fd = memfd_create("fuzz_obj", 0);
    if (fd < 0) return 0;
    if (n && write(fd, d, n) != (ssize_t)n) { close(fd); return 0; }
    snprintf(path, sizeof path, "/proc/self/fd/%d", fd);
    i = pc_obj_load(path, &o);
    close(fd);
    if (i != 0) { PCT_FUZZ_REQUIRE(H, !o.verts && !o.tris && !o.nv && !o.nt); return 0; }
    PCT_FUZZ_REQUIRE(H, o.nv > 0 && o.nt > 0);
    for (i = 0; i < 3 * o.nt; i++) PCT_FUZZ_REQUIRE(H, o.tris[i] >= 0 && o.tris[i] < o.nv);
    for (i = 0; i < 3; i++) { lo[i] = 1e300; hi[i] = -1e300; }
    for (v = 0; v < o.nv; v++)
        for (i = 0; i < 3; i++) {
            double c = fo_d(o.verts[3 * v + i]);
            if (c < lo[i]) lo[i] = c;
            if (c > hi[i]) hi[i] = c;
        }
    for (i = 0; i <= 4; i++) {
        pc_body_slice sl;
        pct_falloc f;
        pc_allocator a = pct_falloc_make(&f, 0);
        double y = lo[1] + (hi[1] - lo[1]) * i / 4.0;
        pc_status s;
        if (!(y == y) || y > 1e9 || y < -1e9) break;
        s = pc_body_girth(o.verts, o.nv, o.tris, o.nt, PC_R(y), &a, &sl);
        PCT_FUZZ_REQUIRE(H, (int)s >= 0 && s < PC_STATUS_COUNT);
        PCT_FUZZ_REQUIRE(H, f.live == 0);
        if (s == PC_OK) {
            pc_body_map map;
            pc_point sp, ep;
            double ext = 0;
            int k;
            for (k = 0; k < 3; k++) if (hi[k] - lo[k] > ext) ext = hi[k] - lo[k];
            if (ext > 0 && ext < 1e7) {
                int view;
                for (view = 0; view < 2; view++) {
                    unsigned char *px = NULL;
                    int bw = 0, bh = 0;
                    double sc = 256.0 / ext;
                    s = pc_body_render(o.verts, o.nv, o.tris, o.nt, (pc_body_view)view, PC_R(sc), 2, &a, &px, &bw, &bh, &map);
                    PCT_FUZZ_REQUIRE(H, (int)s >= 0 && s < PC_STATUS_COUNT);
                    if (s == PC_OK) {
                        PCT_FUZZ_REQUIRE(H, px != NULL && bw > 0 && bh > 0 && bw <= 300 && bh <= 300);
                        (void)pc_body_tape(&sl, &map, PC_RQ(1, 4), PC_RI(10), &sp, &ep);
                        pc_free(&a, px);
                    } else PCT_FUZZ_REQUIRE(H, px == NULL);
                }
            }
            PCT_FUZZ_REQUIRE(H, f.live == 0);
        }
    }
    pc_obj_free(&o);
    return 0;
}
