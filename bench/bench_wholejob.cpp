/* bench_wholejob.cpp - issue 8's whole-job bound: panelcut's whole job on a
   sheet (decode plus every panel) against OpenCV's decode + gradient +
   sigma-8 Gaussian + Canny of that sheet alone.

   panelcut side: stbi_load of the PNG file's bytes (already in memory) to
   grey, then pc_find_panels (seeding and every panel's extraction; the
   library's allocator is the C library's, as an app would call it).
   OpenCV side: cv::imdecode of the same bytes to grey, Sobel dx and dy
   (CV_32F, 3x3) + magnitude, GaussianBlur sigma 8 (ksize from sigma, u8),
   Canny (aperture 3, L2, thresholds 100/250 on the grey). Both single
   thread (cv::setNumThreads(1)); one warm-up each, then RUNS alternating
   runs, CLOCK_MONOTONIC, medians. Each side's stages are also timed.

   Build and run: `make bench-opencv` builds and runs it after
   bench_opencv (files: fixtures/patterns-dev/brian-m36-hires1.png, the
   300-dpi sheet, and charlie-m36-multi1.png, 150 dpi, 8 panels).
   Usage: bench_wholejob [runs] FILE.png ... */
#include "panelcut.h"
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#include <stb_image.h>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <vector>
#include "bench_timing.hpp"


struct pc_times { double decode, sheet, total; int panels; };
struct cv_times { double decode, gradient, gauss8, canny, total; };

static pc_times run_panelcut(const std::vector<unsigned char> &bytes)
{
    pc_times r;
    int w, h, c, n = 0;
    double t0 = now_ms();
    unsigned char *g = stbi_load_from_memory(bytes.data(), (int)bytes.size(), &w, &h, &c, 1);
    double t1 = now_ms();
    pc_image img;
    pc_sheet_params sp;
    pc_panel *pans = NULL;
    pc_sheet_result info;
    if (!g) { fprintf(stderr, "decode failed\n"); exit(1); }
    img.width = w; img.height = h; img.stride = w; img.channels = 1; img.data = g;
    memset(&sp, 0, sizeof sp);
    if (pc_find_panels(&img, &sp, NULL, &pans, &n, &info) != PC_OK) { fprintf(stderr, "pc_find_panels failed\n"); exit(1); }
    double t2 = now_ms();
    pc_sheet_free(pans, n, &info);
    stbi_image_free(g);
    r.decode = t1 - t0; r.sheet = t2 - t1; r.total = t2 - t0; r.panels = n;
    return r;
}

static cv_times run_opencv(const std::vector<unsigned char> &bytes)
{
    cv_times r;
    cv::Mat dx, dy, mag, blur, edges;
    double t0 = now_ms();
    cv::Mat g = cv::imdecode(bytes, cv::IMREAD_GRAYSCALE);
    double t1 = now_ms();
    cv::Sobel(g, dx, CV_32F, 1, 0, 3);
    cv::Sobel(g, dy, CV_32F, 0, 1, 3);
    cv::magnitude(dx, dy, mag);
    double t2 = now_ms();
    cv::GaussianBlur(g, blur, cv::Size(0, 0), 8.0, 8.0, cv::BORDER_REPLICATE);
    double t3 = now_ms();
    cv::Canny(g, edges, 100, 250, 3, true);
    double t4 = now_ms();
    r.decode = t1 - t0; r.gradient = t2 - t1; r.gauss8 = t3 - t2; r.canny = t4 - t3; r.total = t4 - t0;
    return r;
}

int main(int argc, char **argv)
{
    int runs = 5, a = 1;
    if (argc > 1 && atoi(argv[1]) > 0) { runs = atoi(argv[1]); a = 2; }
    cv::setNumThreads(1);
    printf("whole job: panelcut (stb_image decode + pc_find_panels) vs OpenCV %s (imdecode + Sobel/magnitude + GaussianBlur s8 + Canny), 1 thread, medians of %d alternating runs\n",
           CV_VERSION, runs);
    for (; a < argc; a++) {
        FILE *f = fopen(argv[a], "rb");
        std::vector<unsigned char> bytes;
        if (!f) { fprintf(stderr, "cannot open %s\n", argv[a]); return 1; }
        fseek(f, 0, SEEK_END);
        bytes.resize((size_t)ftell(f));
        fseek(f, 0, SEEK_SET);
        if (fread(bytes.data(), 1, bytes.size(), f) != bytes.size()) { fclose(f); return 1; }
        fclose(f);
        std::vector<double> pd, ps, pt, cd, cg, cb, cc, ct;
        int panels = 0;
        run_panelcut(bytes); run_opencv(bytes); /* warm-up */
        for (int r = 0; r < runs; r++) {
            pc_times p = run_panelcut(bytes);
            cv_times c = run_opencv(bytes);
            pd.push_back(p.decode); ps.push_back(p.sheet); pt.push_back(p.total); panels = p.panels;
            cd.push_back(c.decode); cg.push_back(c.gradient); cb.push_back(c.gauss8); cc.push_back(c.canny); ct.push_back(c.total);
        }
        const char *base = strrchr(argv[a], '/');
        base = base ? base + 1 : argv[a];
        printf("%s (%d panels)\n", base, panels);
        printf("  panelcut: decode %7.1f  find_panels %7.1f              total %7.1f ms\n", median(pd), median(ps), median(pt));
        printf("  OpenCV:   decode %7.1f  gradient %5.1f  gauss8 %5.1f  canny %5.1f  total %7.1f ms\n",
               median(cd), median(cg), median(cb), median(cc), median(ct));
        printf("  ratio panelcut / OpenCV (target <= 1.0): %.2f\n", median(pt) / median(ct));
    }
    return 0;
}
