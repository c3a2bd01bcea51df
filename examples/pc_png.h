/* pc_png.h - the scale of a PNG file from its pHYs chunk, which stb_image
   does not read. Header-only, static functions, no allocation, no I/O: the
   caller passes the file's bytes (all of them or any prefix). For
   examples/ and tests/ only.

   A PNG is the 8-byte signature and then chunks: a 4-byte big-endian data
   length, a 4-byte type, the data and a 4-byte CRC-32 of type and data.
   pHYs must come before the first IDAT and holds 9 bytes: pixels per unit
   on x (4 bytes), on y (4 bytes) and the unit (1 byte: 1 = metre, 0 =
   unknown, only the aspect ratio).

   pc_png_phys walks the chunks from the signature up to the first IDAT (or
   IEND, or the end of the bytes) and returns 1 with the three fields when
   it meets a pHYs chunk that is whole, exactly 9 bytes long and whose CRC
   matches; 0 otherwise (no PNG signature, no pHYs before IDAT, a chunk
   length running past the end of the bytes, a bad CRC or length). Every
   read is bounds-checked against n first; nothing is read at or after
   d + n, whatever the bytes are. Work: one pass over the chunk headers
   before IDAT plus the pHYs data (at most 2^24 chunks are looked at).

   pc_png_phys_px_per_mm turns the fields into px per mm: 1 and *ppm when
   the unit is the metre, x == y (square pixels; a scan with different
   resolutions across and along is not a scale we can use for both axes)
   and the value lies in PC_PNG_PPM_MIN..PC_PNG_PPM_MAX px/mm; 0 otherwise. */
#ifndef PC_PNG_H
#define PC_PNG_H

#include <stddef.h>
#include <stdint.h>
#include <string.h>

/* plausible scan resolutions: 0.5 px/mm (12.7 dpi) to 1000 px/mm (25 400 dpi);
   pc_find_panels refuses more than 1000 px/mm */
#define PC_PNG_PPM_MIN 0.5
#define PC_PNG_PPM_MAX 1000.0

static uint32_t pc_png_be32(const unsigned char *p)
{
    return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | (uint32_t)p[3];
}

/* CRC-32 (ISO 3309, PNG's), bitwise: only the 13 bytes of pHYs go through it */
static uint32_t pc_png_crc(const unsigned char *p, size_t n)
{
    uint32_t c = 0xffffffffu;
    size_t i;
    int k;
    for (i = 0; i < n; i++) {
        c ^= p[i];
        for (k = 0; k < 8; k++) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
    }
    return c ^ 0xffffffffu;
}

static int pc_png_phys(const unsigned char *d, size_t n, uint32_t *ppu_x, uint32_t *ppu_y, int *unit)
{
    static const unsigned char sig[8] = { 137, 80, 78, 71, 13, 10, 26, 10 };
    size_t pos = 8, k;
    long chunks = 0;
    if (!d || n < 8) return 0;
    for (k = 0; k < 8; k++) if (d[k] != sig[k]) return 0;
    while (chunks++ < (1L << 24)) {
        uint32_t len;
        const unsigned char *type;
        if (n - pos < 8) return 0;                 /* pos <= n always holds */
        len = pc_png_be32(d + pos);
        type = d + pos + 4;
        if (len > 0x7fffffffu) return 0;           /* PNG's limit: 2^31 - 1 */
        if (!memcmp(type, "IDAT", 4) || !memcmp(type, "IEND", 4)) return 0;
        if ((size_t)len > n - pos - 8 || n - pos - 8 - (size_t)len < 4) return 0; /* data + CRC */
        if (!memcmp(type, "pHYs", 4)) {
            const unsigned char *data = type + 4;
            if (len != 9 || pc_png_crc(type, 13) != pc_png_be32(data + 9)) return 0;
            *ppu_x = pc_png_be32(data);
            *ppu_y = pc_png_be32(data + 4);
            *unit = data[8];
            return 1;
        }
        pos += 12 + (size_t)len;
    }
    return 0;
}

static int pc_png_phys_px_per_mm(uint32_t ppu_x, uint32_t ppu_y, int unit, double *ppm)
{
    double v = ppu_x / 1000.0;
    if (unit != 1 || ppu_x != ppu_y || !(v >= PC_PNG_PPM_MIN && v <= PC_PNG_PPM_MAX)) return 0;
    *ppm = v;
    return 1;
}

#endif
