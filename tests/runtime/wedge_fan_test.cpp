// The exact projection's wedge boundaries (city/wedge_fan.h): the resolve pass reads a boundary's middle
// of a row from one polyline segment (two vertex fetches); it must give the very number the two
// whole-row points' mean gives, or pixels beside a fixed vertex change owner.
#include "city/wedge_fan.h"

#include <gtest/gtest.h>

#include <cstring>

namespace city {
namespace {

bool sameBits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(WedgeFan, TheMiddleOfARowFromOneSegmentIsTheMeanOfItsTwoWholeRowPoints)
{
    int checked = 0, atVertices = 0;
    for (const double pitch : {-60.0, -45.0, -25.0, -5.0, -0.5, 0.5, 5.0, 30.0, 60.0}) {
        for (const Viewport view : {Viewport{1280, 720}, Viewport{640, 360}, Viewport{321, 181}}) {
            for (const double width : {0.25, 0.5, 2.0}) {
                const WedgeFan fan = makeWedgeFan(CameraPose{{0, 50, 0}, 30.0, pitch}, view, width);
                ASSERT_GT(fan.wedges, 0) << pitch;
                const int sideSign = fan.side > 0 ? 1 : -1;
                for (int k = 0; k <= fan.wedges; ++k) {
                    for (int row = 0; row < view.height; ++row) {
                        const float mean = 0.5f * (fan.boundaryX(k, row) + fan.boundaryX(k, row + 1));
                        const float centre = fan.boundaryAtCentre(k, row);
                        ASSERT_TRUE(sameBits(centre, mean)) << "pitch " << pitch << ", " << view.width << "x" << view.height
                                                            << ", wedge width " << width << ", boundary " << k << ", row "
                                                            << row << ": " << centre << " against " << mean;
                        ++checked;
                        const int u = sideSign * (fan.fixedAnchor - row);
                        atVertices += u % fan.fixedRows == 0 || (u - sideSign) % fan.fixedRows == 0;
                    }
                }
            }
        }
    }
    EXPECT_GT(checked, 1000000);
    EXPECT_GT(atVertices, 10000); // rows on a fixed vertex, where the two rows' own segments differ
}

} // namespace
} // namespace city
