// The window title shows wall-clock frame time first (issue 10: timer queries miss llvmpipe's deferred
// work), GPU time beside it, and fps from the wall-clock time.
#include "city/window_title.h"

#include <gtest/gtest.h>

namespace city {
namespace {

TEST(WindowTitle, ShowsWallClockFrameTimeGpuTimeAndFps) {
    WindowTitle title;
    title.times.add(12.5, 4.0); // 1000 / 12.5 = 80 fps
    EXPECT_EQ(formatWindowTitle(title), "cityplay | 12.5 ms frame (4.0 ms GPU), 80 fps | walk");
}

TEST(WindowTitle, LowFrameRateIsNotHiddenByAShortGpuTime) {
    WindowTitle title; // the case of issue 10: 6 fps while the timer query reads 4 ms
    title.times.add(1000.0 / 6.0, 4.0);
    EXPECT_EQ(formatWindowTitle(title), "cityplay | 166.7 ms frame (4.0 ms GPU), 6 fps | walk");
}

TEST(WindowTitle, OmitsGpuTimeWithoutATimerResultAndAddsModeAndNote) {
    WindowTitle title;
    title.times.add(20.0, 0.0);
    title.fly = true;
    title.classes = true;
    title.note = "saved shot.png";
    EXPECT_EQ(formatWindowTitle(title), "cityplay | 20.0 ms frame, 50 fps | fly | classes | saved shot.png");
}

TEST(FrameTimes, FirstFrameAsIsThenTenPercentTowardsEachNewFrame) {
    FrameTimes times;
    EXPECT_EQ(times.fps(), 0.0);
    times.add(100.0, 10.0);
    EXPECT_DOUBLE_EQ(times.wallMs(), 100.0);
    EXPECT_DOUBLE_EQ(times.gpuMs(), 10.0);
    times.add(200.0, 20.0);
    EXPECT_DOUBLE_EQ(times.wallMs(), 110.0);
    EXPECT_DOUBLE_EQ(times.gpuMs(), 11.0);
    EXPECT_DOUBLE_EQ(times.fps(), 1000.0 / 110.0);
}

} // namespace
} // namespace city
