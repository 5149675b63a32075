// The window's title: what a frame costs, as a user sees it. GL timer queries measure only the work the
// driver has done when the query ends; llvmpipe defers much of it to the swap ("4.0 ms GPU" at 6 fps), so
// the title leads with the wall-clock time from one frame to the next and keeps GPU time beside it.
#pragma once

#include <string>

namespace city {

// Frame times smoothed over recent frames (an exponential moving average, 10% weight to the newest),
// so the title is readable at any frame rate. The first frame is taken as is.
class FrameTimes {
  public:
    // wallMs: wall-clock time since the previous frame; gpuMs: the frame's timer query (0 if none).
    void add(double wallMs, double gpuMs);
    double wallMs() const { return wallMs_; }
    double gpuMs() const { return gpuMs_; }
    double fps() const { return wallMs_ > 0 ? 1000.0 / wallMs_ : 0.0; }

  private:
    double wallMs_ = 0, gpuMs_ = 0;
    bool empty_ = true;
};

struct WindowTitle {
    FrameTimes times;
    bool fly = false;     // fly mode (else walk)
    bool classes = false; // class view
    std::string note;     // last message, e.g. "saved cityplay_0.png"; empty for none
};

// "cityplay | 12.3 ms frame (4.0 ms GPU), 81 fps | walk | classes | saved shot.png": the GPU part only
// when a timer query gave a time, "classes" and the note only when set.
std::string formatWindowTitle(const WindowTitle& title);

} // namespace city
