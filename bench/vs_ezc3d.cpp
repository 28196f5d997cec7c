// vs_ezc3d: the read time of ezc3d (the C++ reader most used for C3D) on
// one file, the way its users read one: construct ezc3d::c3d(path), then
// walk data().frame(f).points().point(p) and analogs().subframe(s).channel(c)
// so that every value is touched.  Built and run by bench/vs_ezc3d.sh
// against an ezc3d the caller built; never part of the project's build.
//
//   vs_ezc3d FILE [RUNS]   (RUNS default 3; prints `key value` lines)
#include <ezc3d/ezc3d_all.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include <sys/resource.h>

namespace {

// What one read saw: the counts, and sums in file order so that another
// reader summing the same values in the same order gets the same figures.
struct read_summary {
    size_t frames = 0, points = 0, channels = 0, subframes = 0;
    double point_sum = 0.0;  // x, y, z of every valid point
    size_t point_nan = 0;    // coordinates ezc3d set to NaN (invalid points)
    double analog_sum = 0.0; // every analog value (ezc3d's scaled value)
};

void add_points(const ezc3d::DataNS::Points3dNS::Points &points, read_summary &s)
{
    const size_t n = points.nbPoints();
    s.points = n;
    for (size_t p = 0; p < n; ++p) {
        const ezc3d::DataNS::Points3dNS::Point &pt = points.point(p);
        const double xyz[3] = {pt.x(), pt.y(), pt.z()};
        for (double v : xyz) {
            if (std::isnan(v))
                ++s.point_nan;
            else
                s.point_sum += v;
        }
    }
}

void add_analogs(const ezc3d::DataNS::AnalogsNS::Analogs &analogs, read_summary &s)
{
    const size_t nsub = analogs.nbSubframes();
    s.subframes = nsub;
    for (size_t k = 0; k < nsub; ++k) {
        const ezc3d::DataNS::AnalogsNS::SubFrame &sub = analogs.subframe(k);
        const size_t nch = sub.nbChannels();
        s.channels = nch;
        for (size_t c = 0; c < nch; ++c)
            s.analog_sum += sub.channel(c).data();
    }
}

read_summary read_all(const std::string &path)
{
    ezc3d::c3d file(path);
    read_summary s;
    const ezc3d::DataNS::Data &data = file.data();
    s.frames = data.nbFrames();
    for (size_t f = 0; f < s.frames; ++f) {
        const ezc3d::DataNS::Frame &frame = data.frame(f);
        add_points(frame.points(), s);
        add_analogs(frame.analogs(), s);
    }
    return s;
}

double median(std::vector<double> t)
{
    std::sort(t.begin(), t.end());
    const size_t n = t.size();
    return n % 2 ? t[n / 2] : 0.5 * (t[n / 2 - 1] + t[n / 2]);
}

// Peak resident memory of the process so far (Linux: ru_maxrss in KiB).
double peak_rss_mb()
{
    struct rusage ru;
    return getrusage(RUSAGE_SELF, &ru) == 0 ? static_cast<double>(ru.ru_maxrss) * 1024.0 / 1e6
                                            : -1.0;
}

int parse_runs(const char *arg)
{
    char *end = nullptr;
    const long n = std::strtol(arg, &end, 10);
    return (*end != '\0' || n < 1 || n > 1000) ? -1 : static_cast<int>(n);
}

} // namespace

int main(int argc, char **argv)
{
    if (argc < 2 || argc > 3) {
        std::fprintf(stderr, "usage: vs_ezc3d FILE [RUNS]\n");
        return 2;
    }
    const int runs = argc == 3 ? parse_runs(argv[2]) : 3;
    if (runs < 0) {
        std::fprintf(stderr, "vs_ezc3d: RUNS must be 1..1000, not '%s'\n", argv[2]);
        return 2;
    }
    std::vector<double> ms;
    read_summary s;
    try {
        for (int i = 0; i < runs; ++i) {
            const auto t0 = std::chrono::steady_clock::now();
            s = read_all(argv[1]);
            const auto t1 = std::chrono::steady_clock::now();
            ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
        }
    } catch (const std::exception &e) {
        std::fprintf(stderr, "vs_ezc3d: ezc3d could not read %s: %s\n", argv[1], e.what());
        return 1;
    }
    std::printf("ezc3d_runs %d\n", runs);
    std::printf("ezc3d_read_ms %.1f\n", median(ms));
    std::printf("ezc3d_read_min_ms %.1f\n", *std::min_element(ms.begin(), ms.end()));
    std::printf("ezc3d_peak_rss_MB %.1f\n", peak_rss_mb());
    std::printf("ezc3d_frames %zu\n", s.frames);
    std::printf("ezc3d_points %zu\n", s.points);
    std::printf("ezc3d_channels %zu\n", s.channels);
    std::printf("ezc3d_subframes %zu\n", s.subframes);
    std::printf("ezc3d_point_sum %.17g\n", s.point_sum);
    std::printf("ezc3d_point_nan %zu\n", s.point_nan);
    std::printf("ezc3d_analog_sum %.17g\n", s.analog_sum);
    return 0;
}
