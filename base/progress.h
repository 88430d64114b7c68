// A one-line progress report on stderr for long work (a bake's views, a
// ground truth's rows): done/total, a bar, the ray rate and an ETA. Only on a
// terminal, so logs and tests stay clean.
#pragma once

#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdio>

namespace turf {

class Progress {
public:
    using Clock = std::chrono::steady_clock;
    // `what` names the work and `unit` one step of it ("bake", "view").
    Progress(bool enabled, int total, const char* what, const char* unit)
        : on_(enabled && ::isatty(2)), total_(total), what_(what), unit_(unit), start_(Clock::now()) {}
    void update(int done, std::uint64_t rays) {
        if (!on_) return;
        double s = std::chrono::duration<double>(Clock::now() - start_).count();
        double eta = done > 0 ? s / done * (total_ - done) : 0;
        int bar = total_ > 0 ? 30 * done / total_ : 30;
        std::fprintf(stderr, "\r%s: %s %d/%d [%.*s%*s] %.2f Mrays/s, ETA %.0f s   ", what_, unit_, done,
                     total_, bar, "==============================", 30 - bar, "",
                     s > 0 ? double(rays) / s * 1e-6 : 0.0, eta);
        std::fflush(stderr);
    }
    void finish() {
        if (on_) std::fprintf(stderr, "\n");
    }

private:
    bool on_;
    int total_;
    const char* what_;
    const char* unit_;
    Clock::time_point start_;
};

}  // namespace turf
