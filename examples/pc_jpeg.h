/* pc_jpeg.h - a pre-check of JPEG Huffman tables before stb_image decodes
   a file (the panelcut CLI and the decode fuzz harness).

   Debian's stb_image (v2.27) does not check that a DHT table's 16 code
   counts sum to at most 256 before filling its 257-entry size array, so a
   hostile JPEG writes past it (undefined behaviour; found by
   tests/fuzz/fuzz_decode.c, tests/regress/stb/). pc_jpeg_dht_ok walks the
   markers (skipping entropy-coded data, which may hold DHT segments
   between progressive scans) and returns 0 for a DHT table that would
   overflow or run past its segment, 1 otherwise (also for anything that is
   not a JPEG: stb_image's own checks apply). Reads only d[0 .. n-1]. */
#ifndef PC_JPEG_H
#define PC_JPEG_H
#include <stddef.h>

static int pc_jpeg_dht_ok(const unsigned char *d, size_t n)
{
    size_t i = 2;
    if (n < 2 || d[0] != 0xFF || d[1] != 0xD8) return 1;
    while (i + 1 < n) {
        unsigned m;
        size_t len, end, p;
        if (d[i] != 0xFF) { i++; continue; }            /* entropy-coded data */
        m = d[i + 1];
        if (m == 0xFF) { i++; continue; }               /* fill byte */
        if (m == 0x00 || m == 0x01 || m == 0xD8 || (m >= 0xD0 && m <= 0xD7)) { i += 2; continue; }
        if (m == 0xD9) return 1;                        /* end of image */
        if (i + 3 >= n) return 1;                       /* truncated: stb refuses it */
        len = ((size_t)d[i + 2] << 8) | d[i + 3];
        if (len < 2) return 1;
        end = i + 2 + len;
        if (m == 0xC4) {
            for (p = i + 4; p < end; ) {
                unsigned sum = 0, k;
                if (p + 17 > end || p + 17 > n) return 0;  /* a table header past its segment */
                for (k = 0; k < 16; k++) sum += d[p + 1 + k];
                if (sum > 256) return 0;                   /* would overflow stb's size[257] */
                p += 17 + sum;
            }
        }
        i = end;
    }
    return 1;
}
#endif
