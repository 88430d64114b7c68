// A progress report on stderr for long work (a bake's views, a merge's
// blocks, a ground truth's rows): done/total, a bar, the ray rate and an ETA.
// On a terminal, one line redrawn in place; elsewhere nothing, so logs and
// tests stay clean, unless TURF_PROGRESS=lines asks for a plain line at every
// tenth of the work (a batch job's log: cluster/).
#pragma once

#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace turf {

class Progress {
public:
    using Clock = std::chrono::steady_clock;
    // `what` names the work and `unit` one step of it ("bake", "view").
    Progress(bool enabled, int total, std::string what, const char* unit)
        : total_(total), what_(std::move(what)), unit_(unit), start_(Clock::now()) {
        const char* mode = std::getenv("TURF_PROGRESS");
        if (enabled && mode && std::strcmp(mode, "lines") == 0)
            mode_ = Lines;
        else if (enabled && ::isatty(2))
            mode_ = Bar;
    }
    void setTotal(int total) { total_ = total; }
    // `rays` 0: no rate is shown.
    void update(int done, std::uint64_t rays) {
        if (mode_ == Off) return;
        if (mode_ == Lines) {
            const int tenth = total_ > 0 ? 10 * done / total_ : 10;
            if (tenth == lastTenth_) return;
            lastTenth_ = tenth;
        }
        const double s = std::chrono::duration<double>(Clock::now() - start_).count();
        const double eta = done > 0 ? s / done * (total_ - done) : 0;
        const int bar = total_ > 0 ? 30 * done / total_ : 30;
        char rate[64] = "";
        if (rays > 0)
            std::snprintf(rate, sizeof rate, " %.2f Mrays/s,", s > 0 ? double(rays) / s * 1e-6 : 0.0);
        std::fprintf(stderr, "%s%s: %s %d/%d [%.*s%*s]%s %.0f s, ETA %.0f s%s", mode_ == Bar ? "\r" : "",
                     what_.c_str(), unit_, done, total_, bar, "==============================", 30 - bar, "",
                     rate, s, eta, mode_ == Bar ? "   " : "\n");
        std::fflush(stderr);
    }
    void finish() {
        if (mode_ == Bar) std::fprintf(stderr, "\n");
    }

private:
    enum Mode { Off, Bar, Lines };
    Mode mode_ = Off;
    int total_;
    std::string what_;
    const char* unit_;
    Clock::time_point start_;
    int lastTenth_ = -1;
};

}  // namespace turf
