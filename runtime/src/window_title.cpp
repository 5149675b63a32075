// The window title's text and the smoothing of the frame times it shows.
#include "city/window_title.h"

#include <cstdio>

namespace city {

void FrameTimes::add(double wallMs, double gpuMs) {
    constexpr double kNewest = 0.1;
    if (empty_) {
        wallMs_ = wallMs;
        gpuMs_ = gpuMs;
        empty_ = false;
        return;
    }
    wallMs_ += kNewest * (wallMs - wallMs_);
    gpuMs_ += kNewest * (gpuMs - gpuMs_);
}

std::string formatWindowTitle(const WindowTitle& title) {
    char gpu[64] = "";
    if (title.times.gpuMs() > 0) {
        std::snprintf(gpu, sizeof gpu, " (%.1f ms GPU)", title.times.gpuMs());
    }
    char times[160];
    std::snprintf(times, sizeof times, "%.1f ms frame%s, %.0f fps", title.times.wallMs(), gpu,
                  title.times.fps());
    std::string text = std::string("cityplay | ") + times + " | " + (title.fly ? "fly" : "walk");
    if (title.classes) {
        text += " | classes";
    }
    if (!title.note.empty()) {
        text += " | " + title.note;
    }
    return text;
}

} // namespace city
