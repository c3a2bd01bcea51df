/* test_png.c - examples/pc_png.h, the CLI's PNG pHYs reader: exact values
   from a hand-built chunk stream, what it must ignore (bad CRC, wrong
   length, pHYs after IDAT, no signature, unit 0, x != y, out of range), and
   that no input makes it read outside the bytes it is given: every prefix
   of a PNG head and 20 000 mutated copies, each in a malloc'd buffer of
   exactly its size (the ASan build, tests-san/, turns any read past it
   into a failure). */
#include <stdint.h>
#include "panelcut.h"
#include "pc_test.h"
#include "../examples/pc_png.h"
#include "../examples/pc_jpeg.h"

static size_t put32(unsigned char *p, uint32_t v)
{
    p[0] = (unsigned char)(v >> 24); p[1] = (unsigned char)(v >> 16);
    p[2] = (unsigned char)(v >> 8); p[3] = (unsigned char)v;
    return 4;
}

/* appends a chunk (type, data of len bytes) with its CRC (bad_crc: off by one) */
static size_t chunk(unsigned char *p, const char *type, const unsigned char *data, uint32_t len, int bad_crc)
{
    size_t k = put32(p, len);
    memcpy(p + k, type, 4);
    if (len) memcpy(p + k + 4, data, len);
    k += 4 + len;
    k += put32(p + k, pc_png_crc(p + 4, 4 + (size_t)len) + (bad_crc ? 1u : 0u));
    return k;
}

/* signature, IHDR, [tEXt], pHYs (x, y, unit; phys_len bytes of it), IDAT,
   IEND; phys_after: pHYs after IDAT */
static size_t png_head(unsigned char *p, uint32_t x, uint32_t y, int unit, uint32_t phys_len, int bad_crc,
                       int phys_after)
{
    static const unsigned char sig[8] = { 137, 80, 78, 71, 13, 10, 26, 10 };
    unsigned char ihdr[13] = { 0, 0, 0, 8, 0, 0, 0, 8, 8, 0, 0, 0, 0 }, phys[9], idat[3] = { 1, 2, 3 };
    static const unsigned char text[] = "Software\0panelcut test";
    size_t k = 8;
    memcpy(p, sig, 8);
    put32(phys, x); put32(phys + 4, y); phys[8] = (unsigned char)unit;
    k += chunk(p + k, "IHDR", ihdr, 13, 0);
    k += chunk(p + k, "tEXt", text, (uint32_t)sizeof text - 1, 0);
    if (!phys_after) k += chunk(p + k, "pHYs", phys, phys_len, bad_crc);
    k += chunk(p + k, "IDAT", idat, 3, 0);
    if (phys_after) k += chunk(p + k, "pHYs", phys, phys_len, bad_crc);
    k += chunk(p + k, "IEND", NULL, 0, 0);
    return k;
}

/* pc_png_phys on a copy of d[0..n) in a buffer of exactly n bytes */
static int phys_exact(const unsigned char *d, size_t n, uint32_t *x, uint32_t *y, int *unit)
{
    unsigned char *b = (unsigned char *)malloc(n ? n : 1);
    int r;
    if (!b) return -1;
    if (n) memcpy(b, d, n);
    r = pc_png_phys(b, n, x, y, unit);
    free(b);
    return r;
}

TEST(crc_is_pngs)
{
    /* the CRC of an IEND chunk (type only), as in every PNG file */
    uint32_t c = pc_png_crc((const unsigned char *)"IEND", 4);
    CHECK(c == 0xae426082u, "crc %08lx", (unsigned long)c);
}

TEST(reads_phys_exactly)
{
    unsigned char p[256];
    uint32_t x = 0, y = 0;
    int unit = -1, r;
    double ppm = 0;
    size_t n = png_head(p, 5906, 5906, 1, 9, 0, 0);
    r = phys_exact(p, n, &x, &y, &unit);
    CHECK(r == 1 && x == 5906 && y == 5906 && unit == 1, "r %d x %lu y %lu unit %d", r, (unsigned long)x,
          (unsigned long)y, unit);
    CHECK(pc_png_phys_px_per_mm(x, y, unit, &ppm) == 1 && ppm == 5.906, "ppm %.9f", ppm);
    NOTE("5906 px/m -> %.6f px/mm", ppm);
}

TEST(ignores_bad_phys)
{
    unsigned char p[256];
    uint32_t x, y;
    int unit;
    double ppm = 0;
    size_t n;
    n = png_head(p, 2000, 2000, 1, 9, 1, 0);
    CHECK(phys_exact(p, n, &x, &y, &unit) == 0, "bad CRC read");
    n = png_head(p, 2000, 2000, 1, 8, 0, 0);
    CHECK(phys_exact(p, n, &x, &y, &unit) == 0, "8-byte pHYs read");
    n = png_head(p, 2000, 2000, 1, 9, 0, 1);
    CHECK(phys_exact(p, n, &x, &y, &unit) == 0, "pHYs after IDAT read");
    n = png_head(p, 2000, 2000, 1, 9, 0, 0);
    p[1] = 'Q';
    CHECK(phys_exact(p, n, &x, &y, &unit) == 0, "no signature read");
    CHECK(pc_png_phys_px_per_mm(2000, 2000, 0, &ppm) == 0, "unit 0 taken");
    CHECK(pc_png_phys_px_per_mm(2000, 2001, 1, &ppm) == 0, "x != y taken");
    CHECK(pc_png_phys_px_per_mm(499, 499, 1, &ppm) == 0, "0.499 px/mm taken");
    CHECK(pc_png_phys_px_per_mm(1000001, 1000001, 1, &ppm) == 0, "1000.001 px/mm taken");
    CHECK(pc_png_phys_px_per_mm(0xffffffffu, 0xffffffffu, 1, &ppm) == 0, "2^32-1 px/m taken");
    CHECK(pc_png_phys_px_per_mm(500, 500, 1, &ppm) == 1 && ppm == 0.5, "0.5 px/mm refused");
    CHECK(phys_exact(p, 0, &x, &y, &unit) == 0 && pc_png_phys(NULL, 0, &x, &y, &unit) == 0, "empty input");
}

TEST(every_prefix_is_safe)
{
    unsigned char p[256];
    uint32_t x, y;
    int unit, found = 0;
    size_t n = png_head(p, 2835, 2835, 1, 9, 0, 0), k, need = 0;
    for (k = 0; k <= n; k++) {
        int r = phys_exact(p, k, &x, &y, &unit);
        CHECK(r == 0 || r == 1, "prefix %lu: %d", (unsigned long)k, r);
        if (r == 1 && !found) { found = 1; need = k; }
        if (found) CHECK(r == 1 && x == 2835, "prefix %lu lost pHYs", (unsigned long)k);
    }
    NOTE("%lu prefixes; pHYs read from a %lu-byte prefix on (the chunk's end)", (unsigned long)n + 1,
         (unsigned long)need);
    CHECK(found && need == 8 + 25 + 12 + 22 + 21, "found %d at %lu", found, (unsigned long)need);
}

TEST(mutations_are_safe)
{
    unsigned char p[256], q[256];
    uint32_t x, y, s = 12345;
    int unit, i, hits = 0;
    size_t n = png_head(p, 2835, 2835, 1, 9, 0, 0);
    for (i = 0; i < 20000; i++) {
        size_t len = n, j;
        int m, r;
        memcpy(q, p, n);
        for (m = 0; m < 1 + i % 4; m++) {   /* 1-4 random bytes, often a length field */
            s = s * 1103515245u + 12345u;
            j = (s >> 8) % n;
            if (m == 0 && i % 3 == 0) j = 8 + (s >> 20) % 4 + (i % 2 ? 33 : 0);
            q[j] = (unsigned char)(s >> 16);
        }
        if (i % 5 == 0) { s = s * 1103515245u + 12345u; len = (s >> 8) % (n + 1); }
        r = phys_exact(q, len, &x, &y, &unit);
        CHECK(r == 0 || r == 1, "mutation %d: %d", i, r);
        hits += r == 1;
    }
    NOTE("20000 mutated heads read without a fault; %d still gave a pHYs", hits);
}

/* pc_jpeg_dht_ok on a minimal JPEG skeleton: SOI, one DHT table, SOS, data, EOI */
static size_t jpeg_with_dht(unsigned char *b, unsigned total)
{
    size_t n = 0;
    unsigned k, len = 2 + 17 + (total > 256 ? 256 : total);
    b[n++] = 0xFF; b[n++] = 0xD8;
    b[n++] = 0xFF; b[n++] = 0xC4; b[n++] = (unsigned char)(len >> 8); b[n++] = (unsigned char)len;
    b[n++] = 0x00;
    for (k = 0; k < 16; k++) b[n++] = (unsigned char)(k < 15 ? (total / 16 > 255 ? 255 : total / 16) : total - 15 * (total / 16));
    for (k = 0; k + 19 < len; k++) b[n++] = (unsigned char)k;
    b[n++] = 0xFF; b[n++] = 0xDA; b[n++] = 0; b[n++] = 2; /* SOS, then entropy data with a stuffed FF */
    b[n++] = 0x12; b[n++] = 0xFF; b[n++] = 0x00; b[n++] = 0x34;
    b[n++] = 0xFF; b[n++] = 0xD9;
    return n;
}

TEST(jpeg_huffman_precheck_refuses_only_overflowing_tables)
{
    unsigned char b[600];
    size_t n, cut;
    unsigned t;
    int ok_256, ok_257, prefixes = 0;
    n = jpeg_with_dht(b, 256); ok_256 = pc_jpeg_dht_ok(b, n);
    n = jpeg_with_dht(b, 257); ok_257 = pc_jpeg_dht_ok(b, n);
    NOTE("counts summing to 256: %s; to 257: %s", ok_256 ? "accepted" : "refused", ok_257 ? "accepted" : "refused");
    CHECK(ok_256 == 1 && ok_257 == 0, "%d %d", ok_256, ok_257);
    CHECK(pc_jpeg_dht_ok((const unsigned char *)"\x89PNG", 4) == 1, "not a JPEG is not refused");
    /* every prefix of each, in a buffer of exactly its size (ASan sees any overread) */
    for (t = 250; t <= 260; t++) {
        n = jpeg_with_dht(b, t);
        for (cut = 0; cut <= n; cut++) {
            unsigned char *q = (unsigned char *)malloc(cut ? cut : 1);
            memcpy(q, b, cut);
            (void)pc_jpeg_dht_ok(q, cut);
            free(q);
            prefixes++;
        }
    }
    NOTE("%d prefixes checked", prefixes);
}

int main(void)
{
    RUN(crc_is_pngs);
    RUN(reads_phys_exactly);
    RUN(ignores_bad_phys);
    RUN(every_prefix_is_safe);
    RUN(mutations_are_safe);
    RUN(jpeg_huffman_precheck_refuses_only_overflowing_tables);
    return TEST_SUMMARY();
}
