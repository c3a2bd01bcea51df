/* bench_timing.hpp - the clock and the median of the C++ benches
   (bench_opencv.cpp, bench_wholejob.cpp). */
#ifndef BENCH_TIMING_HPP
#define BENCH_TIMING_HPP
#include <algorithm>
#include <ctime>
#include <vector>

/* CLOCK_MONOTONIC in ms */
static double now_ms(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec * 1e3 + t.tv_nsec / 1e6;
}

/* the upper median (runs are odd in every bench) */
static double median(std::vector<double> v)
{
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}
#endif
