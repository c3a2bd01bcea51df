/* pad_png.c - a grey PNG padded to W x H (the original at the top-left, the
   rest filled with the median grey of its border pixels, i.e. its paper), for
   bench/bench_cli.sh: a real 150-dpi sheet at the 3500x5000 size of issue 5.
   usage: pad_png IN.png W H OUT.png */
#define STB_IMAGE_IMPLEMENTATION
#include <stb_image.h>
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb_image_write.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int main(int argc, char **argv)
{
    int w, h, c, W, H, x, y, paper = 255;
    unsigned long hist[256] = {0}, n = 0, acc = 0;
    unsigned char *in, *out;
    if (argc != 5) { fprintf(stderr, "usage: pad_png IN.png W H OUT.png\n"); return 2; }
    in = stbi_load(argv[1], &w, &h, &c, 1);
    if (!in) { fprintf(stderr, "pad_png: %s: %s\n", argv[1], stbi_failure_reason()); return 1; }
    W = atoi(argv[2]); H = atoi(argv[3]);
    if (W < w || H < h || W > 32767 || H > 32767) { fprintf(stderr, "pad_png: W x H must hold %dx%d\n", w, h); return 1; }
    for (x = 0; x < w; x++) { hist[in[x]]++; hist[in[(size_t)(h - 1) * w + x]]++; n += 2; }
    for (y = 0; y < h; y++) { hist[in[(size_t)y * w]]++; hist[in[(size_t)y * w + w - 1]]++; n += 2; }
    for (x = 0; x < 256; x++) { acc += hist[x]; if (2 * acc >= n) { paper = x; break; } }
    out = (unsigned char *)malloc((size_t)W * H);
    if (!out) return 1;
    memset(out, paper, (size_t)W * H);
    for (y = 0; y < h; y++) memcpy(out + (size_t)y * W, in + (size_t)y * w, (size_t)w);
    if (!stbi_write_png(argv[4], W, H, 1, out, W)) { fprintf(stderr, "pad_png: cannot write %s\n", argv[4]); return 1; }
    printf("%s: %dx%d in a %dx%d sheet, paper %d\n", argv[4], w, h, W, H, paper);
    free(out); stbi_image_free(in);
    return 0;
}
