/* bench_opencv.cpp - panelcut's image kernels side by side with OpenCV's
   (issue 8). One process, the same generated pattern sheets (bench_kernels.c's
   generator: light noisy paper, dark anti-aliased polylines, curves and
   text-like strokes) at 1000x1400, 3500x5000 and 7000x10000 8-bit grey.
   For every kernel it first checks that the two outputs agree (and prints
   how), then times both in turn: one warm-up each, then N alternating runs
   (panelcut, OpenCV, panelcut, ...; N = 15 at 1000x1400, 9 at 3500x5000,
   5 at 7000x10000, 3 when one run takes over 3 s), CLOCK_MONOTONIC, medians. OpenCV single-threaded
   (cv::setNumThreads(1)).

   Workspaces: panelcut's temporaries come from one pc_block_allocator over a
   block touched once before timing (the API takes an allocator); output
   buffers of both sides are allocated and touched once and reused; OpenCV's
   internal temporaries are its own (malloc per call). `make bench-opencv`
   runs it with GLIBC_TUNABLES=glibc.malloc.hugetlb=1 (both sides: malloc
   uses transparent huge pages, first touch of fresh pages is cheap).

   Build and run: make bench-opencv (panelcut.c compiled as C, this file as
   C++, -O3 -march=x86-64-v3, opencv4 via pkg-config).
   Usage: bench_opencv [max_size_index 0..2] [runs] */
#include "panelcut.h"
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <functional>
#include <string>
#include <vector>
#include "bench_timing.hpp"

/* ---- the sheet: bench_sheet_gen.h (bench_kernels.c's generator) --------- */
#include "bench_sheet_gen.h"

/* One panel-shaped blob (a jittered 48-gon, filled, 255) for the trace. */
static void make_blob(cv::Mat &mask)
{
    int w = mask.cols, h = mask.rows;
    std::vector<cv::Point> poly;
    uint32_t save = rs;
    rs = 77u;
    for (int i = 0; i < 48; i++) {
        double a = 2 * M_PI * i / 48, f = 0.85 + 0.3 * frand();
        poly.push_back(cv::Point((int)(w / 2 + 0.38 * w * f * cos(a)), (int)(h / 2 + 0.38 * h * f * sin(a))));
    }
    rs = save;
    mask.setTo(0);
    std::vector<std::vector<cv::Point>> polys(1, poly);
    cv::fillPoly(mask, polys, cv::Scalar(255), cv::LINE_8);
}

/* ---- results (timing: bench_timing.hpp) -------------------------------- */
struct Result {
    std::string kernel, target_key;
    int size;
    double pc_ms, cv_ms;
    int runs;
};
static std::vector<Result> results;
static const int SIZES[3][2] = { { 1000, 1400 }, { 3500, 5000 }, { 7000, 10000 } };
static int RUNS_OVERRIDE = 0;

/* warm-up each, then alternating runs; records the medians */
static void timeit(const char *kernel, const char *key, int si, const std::function<void()> &pc,
                   const std::function<void()> &cvf)
{
    double npx = (double)SIZES[si][0] * SIZES[si][1];
    int runs = RUNS_OVERRIDE ? RUNS_OVERRIDE : npx > 20e6 ? 5 : npx > 5e6 ? 9 : 15;
    double t0 = now_ms();
    pc();
    double t1 = now_ms();
    cvf();
    double t2 = now_ms();
    if (!RUNS_OVERRIDE && (t1 - t0 > 3000 || t2 - t1 > 3000)) runs = 3;
    std::vector<double> a, b;
    for (int r = 0; r < runs; r++) {
        double s0 = now_ms();
        pc();
        double s1 = now_ms();
        cvf();
        double s2 = now_ms();
        a.push_back(s1 - s0);
        b.push_back(s2 - s1);
    }
    Result res = { kernel, key, si, median(a), median(b), runs };
    results.push_back(res);
    printf("  %-34s pc %9.2f ms %7.2f ns/px | cv %9.2f ms %7.2f ns/px | ratio %6.3f  (%d runs)\n", kernel, res.pc_ms,
           res.pc_ms * 1e6 / npx, res.cv_ms, res.cv_ms * 1e6 / npx, res.pc_ms / res.cv_ms, runs);
    fflush(stdout);
}

static void check(pc_status s, const char *what)
{
    if (s != PC_OK) {
        fprintf(stderr, "bench_opencv: %s: %s\n", what, pc_status_str(s));
        exit(1);
    }
}

/* fraction of a's non-zero pixels with a non-zero pixel of b within 1 px (8-neighbourhood) */
static double within1(const cv::Mat &a, const cv::Mat &b)
{
    cv::Mat bd, hit;
    cv::dilate(b, bd, cv::Mat::ones(3, 3, CV_8U));
    cv::bitwise_and(a, bd, hit);
    int na = cv::countNonZero(a);
    return na ? (double)cv::countNonZero(hit) / na : 1.0;
}

/* lines (theta radians, rho px) equal within dt rad / dr px, theta wrapping at pi */
static bool line_near(double t1, double r1, double t2, double r2, double dt, double dr)
{
    if (fabs(t1 - t2) <= dt && fabs(r1 - r2) <= dr) return true;
    if (fabs(t1 - t2 + M_PI) <= dt && fabs(r1 + r2) <= dr) return true;
    if (fabs(t1 - t2 - M_PI) <= dt && fabs(r1 + r2) <= dr) return true;
    return false;
}

int main(int argc, char **argv)
{
    int max_si = argc > 1 ? atoi(argv[1]) : 2;
    if (argc > 2) RUNS_OVERRIDE = atoi(argv[2]);
    if (max_si < 0 || max_si > 2) max_si = 2;
    cv::setNumThreads(1);
    const char *tun = getenv("GLIBC_TUNABLES");
    printf("panelcut %s vs OpenCV %s, cv::getNumThreads() = %d, GLIBC_TUNABLES=%s\n", PANELCUT_VERSION, CV_VERSION,
           cv::getNumThreads(), tun ? tun : "(unset)");
    printf("OpenCV CPU features: %s\n", cv::getCPUFeaturesLine().c_str());
    printf("medians after one warm-up each; ratio = panelcut / OpenCV (< 1: panelcut faster)\n"
           "compared: pc_gaussian_u8 vs GaussianBlur u8 (ksize from sigma); pc_gaussian_u16 vs GaussianBlur CV_32F on |grad|;\n"
           "  pc_gradient (gx, gy, mag) vs Sobel 32F x2 + magnitude, and vs spatialGradient + convertTo + magnitude;\n"
           "  pc_canny_u8 vs Canny (aperture 3, L2); pc_harris_response vs cornerHarris; pc_harris vs cornerHarris + NMS;\n"
           "  pc_hough_lines vs HoughLines on pc's Canny map; scan + pc_trace_boundary vs findContours (one blob)\n");

    for (int si = 0; si <= max_si; si++) {
        const int w = SIZES[si][0], h = SIZES[si][1];
        const size_t n = (size_t)w * h;
        const double npx = (double)n;
        printf("\n== %dx%d (%.1f MP)\n", w, h, npx / 1e6);
        cv::Mat grey(h, w, CV_8U);
        double tg = now_ms();
        rs = 2024u; /* every size from the same seed */
        make_sheet(grey.data, w, h);
        printf("  sheet generated in %.0f ms\n", now_ms() - tg);

        /* panelcut workspace: one block, touched once, reused by every call */
        size_t block_size = 4 * n + ((size_t)64 << 20);
        unsigned char *block = (unsigned char *)malloc(block_size);
        if (!block) { fprintf(stderr, "out of memory\n"); return 1; }
        memset(block, 0, block_size);
        pc_block_allocator blk;
        pc_allocator A;
        auto ws = [&]() -> const pc_allocator * { A = pc_block_allocator_init(&blk, block, block_size); return &A; };

        /* outputs, touched once (Mat::zeros) and reused */
        cv::Mat pc_u8 = cv::Mat::zeros(h, w, CV_8U), cv_u8 = cv::Mat::zeros(h, w, CV_8U);
        cv::Mat pc_gx = cv::Mat::zeros(h, w, CV_16S), pc_gy = cv::Mat::zeros(h, w, CV_16S);
        cv::Mat pc_mag = cv::Mat::zeros(h, w, CV_16U), pc_u16 = cv::Mat::zeros(h, w, CV_16U);
        cv::Mat cv_gx = cv::Mat::zeros(h, w, CV_32F), cv_gy = cv::Mat::zeros(h, w, CV_32F);
        cv::Mat cv_mag = cv::Mat::zeros(h, w, CV_32F), cv_f32 = cv::Mat::zeros(h, w, CV_32F);
        cv::Mat cv_f32b = cv::Mat::zeros(h, w, CV_32F);
        cv::Mat cv_s16x = cv::Mat::zeros(h, w, CV_16S), cv_s16y = cv::Mat::zeros(h, w, CV_16S);
        cv::Mat pc_edges = cv::Mat::zeros(h, w, CV_8U), cv_edges = cv::Mat::zeros(h, w, CV_8U);
        cv::Mat pc_resp = cv::Mat::zeros(h, w, CV_64F); /* int64 storage */
        cv::Mat cv_resp = cv::Mat::zeros(h, w, CV_32F);

        /* ---- Gaussian u8 -------------------------------------------------- */
        for (int sg : { 2, 8 }) {
            check(pc_gaussian_u8(grey.data, w, h, w, pc_u8.data, w, PC_RI(sg), ws()), "pc_gaussian_u8");
            cv::GaussianBlur(grey, cv_u8, cv::Size(0, 0), sg, sg, cv::BORDER_REPLICATE);
            cv::Mat d;
            cv::absdiff(pc_u8, cv_u8, d);
            double mx;
            cv::minMaxLoc(d, NULL, &mx);
            int ksize = cvRound(sg * 3 * 2 + 1) | 1, mg = 4 * sg;
            double mi;
            cv::minMaxLoc(d(cv::Rect(mg, mg, w - 2 * mg, h - 2 * mg)), NULL, &mi);
            printf("  check gaussian u8 sigma %d (cv ksize %d, BORDER_REPLICATE): max |diff| %.0f (%.0f farther than %d px from "
                   "the border), mean %.4f, %.4f %% of px differ\n",
                   sg, ksize, mx, mi, mg, cv::mean(d)[0], 100.0 * cv::countNonZero(d) / npx);
            char name[64];
            snprintf(name, sizeof name, "gaussian u8 s=%d", sg);
            timeit(name, sg == 2 ? "g2" : "g8", si,
                   [&] { pc_gaussian_u8(grey.data, w, h, w, pc_u8.data, w, PC_RI(sg), ws()); },
                   [&] { cv::GaussianBlur(grey, cv_u8, cv::Size(0, 0), sg, sg, cv::BORDER_REPLICATE); });
        }

        /* ---- gradient: Sobel 3x3 gx, gy and magnitude ------------------- */
        check(pc_gradient(grey.data, w, h, w, (int16_t *)pc_gx.data, (int16_t *)pc_gy.data, (uint16_t *)pc_mag.data, w),
              "pc_gradient");
        cv::Sobel(grey, cv_gx, CV_32F, 1, 0, 3, 1, 0, cv::BORDER_REPLICATE);
        cv::Sobel(grey, cv_gy, CV_32F, 0, 1, 3, 1, 0, cv::BORDER_REPLICATE);
        cv::magnitude(cv_gx, cv_gy, cv_mag);
        {
            cv::Mat fx, fy, fm, d;
            pc_gx.convertTo(fx, CV_32F);
            pc_gy.convertTo(fy, CV_32F);
            pc_mag.convertTo(fm, CV_32F);
            int bx = cv::countNonZero(fx != cv_gx), by = cv::countNonZero(fy != cv_gy);
            cv::absdiff(fm, cv_mag, d);
            double mx;
            cv::minMaxLoc(d, NULL, &mx);
            printf("  check gradient: gx differ at %d px, gy at %d px; |mag_pc - mag_cv| max %.3f (pc rounds to integer)\n",
                   bx, by, mx);
        }
        timeit("gradient vs Sobel 32F x2+magnitude", "grad", si,
               [&] { pc_gradient(grey.data, w, h, w, (int16_t *)pc_gx.data, (int16_t *)pc_gy.data, (uint16_t *)pc_mag.data, w); },
               [&] {
                   cv::Sobel(grey, cv_gx, CV_32F, 1, 0, 3, 1, 0, cv::BORDER_REPLICATE);
                   cv::Sobel(grey, cv_gy, CV_32F, 0, 1, 3, 1, 0, cv::BORDER_REPLICATE);
                   cv::magnitude(cv_gx, cv_gy, cv_mag);
               });
        timeit("gradient vs spatialGradient+magn.", "grad16", si,
               [&] { pc_gradient(grey.data, w, h, w, (int16_t *)pc_gx.data, (int16_t *)pc_gy.data, (uint16_t *)pc_mag.data, w); },
               [&] {
                   cv::spatialGradient(grey, cv_s16x, cv_s16y, 3, cv::BORDER_REPLICATE);
                   cv_s16x.convertTo(cv_gx, CV_32F);
                   cv_s16y.convertTo(cv_gy, CV_32F);
                   cv::magnitude(cv_gx, cv_gy, cv_mag);
               });

        /* ---- Gaussian of the magnitude: panelcut u16, OpenCV f32 -------- */
        for (int sg : { 2, 8 }) {
            pc_mag.convertTo(cv_f32, CV_32F);
            check(pc_gaussian_u16((const uint16_t *)pc_mag.data, w, h, w, (uint16_t *)pc_u16.data, w, PC_RI(sg), ws()),
                  "pc_gaussian_u16");
            cv::GaussianBlur(cv_f32, cv_f32b, cv::Size(0, 0), sg, sg, cv::BORDER_REPLICATE);
            cv::Mat fm, d;
            pc_u16.convertTo(fm, CV_32F);
            cv::absdiff(fm, cv_f32b, d);
            double mx, top;
            cv::minMaxLoc(d, NULL, &mx);
            cv::minMaxLoc(cv_f32b, NULL, &top);
            int ksize = cvRound(sg * 4 * 2 + 1) | 1, mg = 4 * sg;
            double mi;
            cv::minMaxLoc(d(cv::Rect(mg, mg, w - 2 * mg, h - 2 * mg)), NULL, &mi);
            printf("  check gaussian u16 vs f32 sigma %d on |grad| (cv ksize %d): max |diff| %.2f (%.2f farther than %d px from "
                   "the border; values up to %.0f), mean %.3f\n", sg, ksize, mx, mi, mg, top, cv::mean(d)[0]);
            char name[64];
            snprintf(name, sizeof name, "gaussian u16 s=%d vs cv f32", sg);
            timeit(name, sg == 2 ? "g2f" : "g8f", si,
                   [&] { pc_gaussian_u16((const uint16_t *)pc_mag.data, w, h, w, (uint16_t *)pc_u16.data, w, PC_RI(sg), ws()); },
                   [&] { cv::GaussianBlur(cv_f32, cv_f32b, cv::Size(0, 0), sg, sg, cv::BORDER_REPLICATE); });
        }

        /* ---- Canny: absolute thresholds, Sobel 3x3, L2 magnitude -------- */
        /* panelcut: weak when round(|g|) >= 100, strong when >= 250; OpenCV
           (L2gradient) keeps |g|^2 > floor(t^2): t = sqrt(L^2 - L + 0.5) gives
           exactly the same pixels (round(sqrt(m)) >= L <=> m > L^2 - L). */
        const int LO = 100, HI = 250;
        const double cvlo = sqrt(LO * LO - LO + 0.5), cvhi = sqrt(HI * HI - HI + 0.5);
        pc_canny_params cp;
        memset(&cp, 0, sizeof cp);
        cp.sigma = 0;
        cp.relative = 0;
        cp.low = PC_RI(LO);
        cp.high = PC_RI(HI);
        check(pc_canny_u8(grey.data, w, h, w, &cp, pc_edges.data, w, ws()), "pc_canny_u8");
        cv::Canny(grey, cv_edges, cvlo, cvhi, 3, true);
        {
            int np = cv::countNonZero(pc_edges), nc = cv::countNonZero(cv_edges);
            int both = cv::countNonZero(pc_edges & cv_edges);
            printf("  check canny (low %d, high %d, aperture 3, L2, no smoothing): edge px pc %d, cv %d (%.2f %% of px), "
                   "identical %.3f %%, pc within 1 px of cv %.4f %%, cv within 1 px of pc %.4f %%\n",
                   LO, HI, np, nc, 100.0 * np / npx, 100.0 * both / std::max(np, nc), 100 * within1(pc_edges, cv_edges),
                   100 * within1(cv_edges, pc_edges));
        }
        timeit("canny", "canny", si, [&] { pc_canny_u8(grey.data, w, h, w, &cp, pc_edges.data, w, ws()); },
               [&] { cv::Canny(grey, cv_edges, cvlo, cvhi, 3, true); });

        /* ---- Harris: blockSize 3, Sobel 3, k = 41/1024 ------------------ */
        const double k = 41.0 / 1024;
        check(pc_harris_response(grey.data, w, h, w, (int64_t *)pc_resp.data, w, 41), "pc_harris_response");
        cv::cornerHarris(grey, cv_resp, 3, 3, k, cv::BORDER_REPLICATE);
        {
            /* OpenCV scales the Sobel by 1 / (4 * blockSize * 255) for u8 */
            const double s = 1.0 / (4 * 3 * 255.0), s4 = s * s * s * s;
            const int64_t *R = (const int64_t *)pc_resp.data;
            const float *C = (const float *)cv_resp.data;
            double cmax = 0, emax = 0, sxy = 0, sxx = 0, syy = 0, sx = 0, sy = 0;
            for (size_t i = 0; i < n; i++) cmax = std::max(cmax, fabs((double)C[i]));
            for (size_t i = 0; i < n; i++) {
                double a = (double)R[i] * s4, b = C[i];
                emax = std::max(emax, fabs(a - b));
                sx += a; sy += b; sxx += a * a; syy += b * b; sxy += a * b;
            }
            double corr = (sxy - sx * sy / npx) / sqrt((sxx - sx * sx / npx) * (syy - sy * sy / npx));
            /* strongest corners: panelcut's pc_harris (NMS 5x5, 0.01 x max) vs
               the same NMS on OpenCV's response */
            const int NC = 200;
            std::vector<pc_corner> pcc(NC);
            int npc = 0;
            pc_harris_params hp;
            memset(&hp, 0, sizeof hp);
            hp.k_num = 41;
            hp.nms_radius = 2;
            check(pc_harris(grey.data, w, h, w, NULL, 0, &hp, pcc.data(), NC, &npc, ws()), "pc_harris");
            cv::Mat dil;
            cv::dilate(cv_resp, dil, cv::Mat::ones(5, 5, CV_8U), cv::Point(-1, -1), 1, cv::BORDER_REPLICATE);
            double rmax;
            cv::minMaxLoc(cv_resp, NULL, &rmax);
            std::vector<std::pair<float, cv::Point>> cvc;
            for (int y = 0; y < h; y++) {
                const float *r = cv_resp.ptr<float>(y), *dd = dil.ptr<float>(y);
                for (int x = 0; x < w; x++)
                    if (r[x] > 0.01 * rmax && r[x] >= dd[x]) cvc.push_back(std::make_pair(r[x], cv::Point(x, y)));
            }
            std::sort(cvc.begin(), cvc.end(), [](const std::pair<float, cv::Point> &a, const std::pair<float, cv::Point> &b) {
                return a.first > b.first;
            });
            int top[2] = { 50, NC }, hits[2] = { 0, 0 };
            for (int t = 0; t < 2; t++) {
                int m = std::min(top[t], std::min(npc, (int)cvc.size()));
                for (int i = 0; i < m; i++) {
                    for (int j = 0; j < m; j++) {
                        double dx = (double)pcc[i].x - cvc[j].second.x, dy = (double)pcc[i].y - cvc[j].second.y;
                        if (dx * dx + dy * dy <= 1.5 * 1.5) { hits[t]++; break; }
                    }
                }
                top[t] = m;
            }
            printf("  check harris (blockSize 3, ksize 3, k 41/1024, BORDER_REPLICATE): R_pc * (1/3060)^4 vs R_cv: max |diff| "
                   "%.2e of max |R_cv| %.2e (rel %.1e), correlation %.7f; strongest corners (NMS 5x5, > 0.01 max): "
                   "top %d: %d of pc's within 1.5 px of cv's, top %d: %d\n",
                   emax, cmax, emax / cmax, corr, top[0], hits[0], top[1], hits[1]);
        }
        timeit("harris response", "harris", si,
               [&] { pc_harris_response(grey.data, w, h, w, (int64_t *)pc_resp.data, w, 41); },
               [&] { cv::cornerHarris(grey, cv_resp, 3, 3, k, cv::BORDER_REPLICATE); });
        {
            static std::vector<pc_corner> pcc(500);
            cv::Mat dil, loc;
            timeit("harris corners (NMS, top 500)", "harrisc", si,
                   [&] {
                       int npc;
                       pc_harris_params hp;
                       memset(&hp, 0, sizeof hp);
                       pc_harris(grey.data, w, h, w, NULL, 0, &hp, pcc.data(), 500, &npc, ws());
                   },
                   [&] {
                       cv::cornerHarris(grey, cv_resp, 3, 3, k, cv::BORDER_REPLICATE);
                       double rmax;
                       cv::minMaxLoc(cv_resp, NULL, &rmax);
                       cv::dilate(cv_resp, dil, cv::Mat::ones(5, 5, CV_8U), cv::Point(-1, -1), 1, cv::BORDER_REPLICATE);
                       cv::Mat keep = (cv_resp >= dil) & (cv_resp > 0.01 * rmax);
                       cv::findNonZero(keep, loc);
                       std::vector<std::pair<float, int>> v(loc.total());
                       for (size_t i = 0; i < loc.total(); i++) {
                           cv::Point p = loc.at<cv::Point>((int)i);
                           v[i] = std::make_pair(cv_resp.at<float>(p), (int)i);
                       }
                       std::partial_sort(v.begin(), v.begin() + std::min<size_t>(500, v.size()), v.end(),
                                         [](const std::pair<float, int> &a, const std::pair<float, int> &b) { return a.first > b.first; });
                   });
        }

        /* ---- Hough lines on panelcut's Canny map ------------------------ */
        {
            /* threshold grows with the sheet's side (the drawn lines' length does): 100 votes at 1000 px wide */
            const int TH = 100 * w / 1000, NL = 20, MAXL = 1 << 17;
            std::vector<pc_line> pl(MAXL);
            int npl = 0;
            pc_hough_params hp;
            memset(&hp, 0, sizeof hp);
            hp.theta_steps = 180;
            hp.rho_res = PC_RI(1);
            hp.min_votes = TH;
            check(pc_hough_lines(pc_edges.data, w, h, w, NULL, 0, &hp, pl.data(), MAXL, &npl, ws()), "pc_hough_lines");
            std::vector<cv::Vec3f> cl;
            cv::HoughLines(pc_edges, cl, 1, CV_PI / 180, TH);
            /* OpenCV keeps 4-neighbour maxima: suppress within 2 bins of a stronger one as panelcut does */
            std::vector<cv::Vec3f> cd;
            for (const cv::Vec3f &l : cl) {
                bool near = false;
                for (const cv::Vec3f &k2 : cd)
                    if (line_near(l[1], l[0], k2[1], k2[0], 2.01 * CV_PI / 180, 2.01)) { near = true; break; }
                if (!near) cd.push_back(l);
            }
            int m = std::min(NL, std::min(npl, (int)cd.size())), a2b = 0, b2a = 0, vd = 0;
            const double dt = CV_PI / 180 + 1e-6, dr = 2.0;
            for (int i = 0; i < m; i++) {
                for (int j = 0; j < (int)cd.size(); j++)
                    if (line_near((double)pl[i].theta, (double)pl[i].rho, cd[j][1], cd[j][0], dt, dr)) {
                        a2b++;
                        vd = std::max(vd, std::abs(pl[i].votes - (int)cd[j][2]));
                        break;
                    }
                for (int j = 0; j < npl; j++)
                    if (line_near(cd[i][1], cd[i][0], (double)pl[j].theta, (double)pl[j].rho, dt, dr)) { b2a++; break; }
            }
            int edge_px = cv::countNonZero(pc_edges);
            printf("  check hough (rho 1, theta 1 deg, threshold %d, on pc's Canny map: %d edge px): lines pc %d (NMS 2 bins), "
                   "cv %d (%d after the same NMS); top %d: %d of pc's within 1 deg/2 px of a cv line, %d of cv's of a pc line; "
                   "largest vote difference %d\n",
                   TH, edge_px, npl, (int)cl.size(), (int)cd.size(), m, a2b, b2a, vd);
            timeit("hough lines", "hough", si,
                   [&] { pc_hough_lines(pc_edges.data, w, h, w, NULL, 0, &hp, pl.data(), MAXL, &npl, ws()); },
                   [&] { cv::HoughLines(pc_edges, cl, 1, CV_PI / 180, TH); });
        }

        /* ---- contour: one blob; findContours vs scan + pc_trace_boundary */
        {
            cv::Mat mask(h, w, CV_8U);
            make_blob(mask);
            int maxp = 16 * (w + h), np = 0;
            std::vector<int> xs(maxp), ys(maxp);
            auto pc_trace = [&]() -> pc_status {
                int sx = -1, sy = -1;
                for (int y = 0; y < h && sx < 0; y++) {
                    const unsigned char *r = mask.ptr<unsigned char>(y);
                    const unsigned char *q = r;
                    for (int x = 0; x < w; x++) if (q[x]) { sx = x; sy = y; break; }
                }
                if (sx < 0) return PC_ERR_ARG;
                return pc_trace_boundary(mask.data, w, h, w, sx, sy, xs.data(), ys.data(), maxp, &np);
            };
            std::vector<std::vector<cv::Point>> cs;
            check(pc_trace(), "pc_trace_boundary");
            cv::findContours(mask, cs, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
            std::vector<std::pair<int, int>> a, b;
            for (int i = 0; i < np; i++) a.push_back(std::make_pair(ys[i], xs[i]));
            if (!cs.empty())
                for (const cv::Point &p : cs[0]) b.push_back(std::make_pair(p.y, p.x));
            std::vector<std::pair<int, int>> a0 = a, b0 = b;
            std::sort(a.begin(), a.end());
            a.erase(std::unique(a.begin(), a.end()), a.end());
            std::sort(b.begin(), b.end());
            b.erase(std::unique(b.begin(), b.end()), b.end());
            /* max distance from each point of one to the nearest of the other (Chebyshev, via a mask) */
            cv::Mat ma = cv::Mat::zeros(h, w, CV_8U), mb = cv::Mat::zeros(h, w, CV_8U);
            for (auto &p : a) ma.at<unsigned char>(p.first, p.second) = 255;
            for (auto &p : b) mb.at<unsigned char>(p.first, p.second) = 255;
            bool same_set = a == b;
            printf("  check contour (one blob, %d px inside; RETR_EXTERNAL, CHAIN_APPROX_NONE): %d contour(s); points pc %d "
                   "(%d distinct), cv %d (%d distinct); same pixel set: %s; pc within 1 px of cv %.2f %%, cv of pc %.2f %%\n",
                   cv::countNonZero(mask), (int)cs.size(), np, (int)a.size(), (int)b0.size(), (int)b.size(),
                   same_set ? "yes" : "no", 100 * within1(ma, mb), 100 * within1(mb, ma));
            timeit("contour (find start + trace)", "trace", si, [&] { pc_trace(); },
                   [&] { cv::findContours(mask, cs, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE); });
        }
        free(block);
    }

    /* ---- summary ---------------------------------------------------------- */
    struct Target { const char *key; double max; const char *what; };
    static const Target targets[] = {
        { "g8", 0.2, "Gaussian sigma 8 (u8)" }, { "g2", 1.0, "Gaussian sigma 2 (u8)" },
        { "grad", 1.0, "gradient magnitude" }, { "canny", 1.0, "Canny" },
        { "harris", 0.7, "Harris (response)" }, { "hough", 1.0, "Hough lines" },
    };
    printf("\n| kernel | size | panelcut ms | ns/px | OpenCV ms | ns/px | ratio |\n|---|---|--:|--:|--:|--:|--:|\n");
    for (const Result &r : results) {
        double npx = (double)SIZES[r.size][0] * SIZES[r.size][1];
        printf("| %s | %dx%d | %.2f | %.2f | %.2f | %.2f | %.3f |\n", r.kernel.c_str(), SIZES[r.size][0], SIZES[r.size][1],
               r.pc_ms, r.pc_ms * 1e6 / npx, r.cv_ms, r.cv_ms * 1e6 / npx, r.pc_ms / r.cv_ms);
    }
    if (max_si >= 1) {
        printf("\ntargets (ratio panelcut/OpenCV on 3500x5000):\n");
        for (const Target &t : targets) {
            double best = -1;
            for (const Result &r : results) {
                bool grad = !strcmp(t.key, "grad") && (r.target_key == "grad" || r.target_key == "grad16");
                if (r.size == 1 && (r.target_key == t.key || grad)) {
                    /* gradient: against the faster of the two OpenCV ways */
                    double q = r.pc_ms / r.cv_ms;
                    if (best < 0 || (grad && q > best)) best = q;
                }
            }
            printf("  %-24s %6.3f <= %.1f  %s\n", t.what, best, t.max, best <= t.max ? "holds" : "MISSED");
        }
    }
    return 0;
}
