// The exact projection's far-field residual (runtime/README.md "Known residual"), traced with the CPU
// mirror of the walk (city/ray_walk.h) to the float camera matrix and fixed (camera.cpp builds it in
// double): the renderer's camera must now be the one rounded once from double, and the frame at the
// sampling floor (0.29 %; it was 0.86 %). About 25 s on llvmpipe (2 cores). It was disabled while it took
// minutes, and so nobody saw it stop: the 10,000-block city's lists outgrew the format once roofs were
// baked (now the automatic grid grows its cells), and the renderer drew roof polygons the mirror does not
// walk (now it draws the lids, as the mirror does).
#include "city/bake.h"
#include "city/camera_paths.h"
#include "city/column_renderer.h"
#include "city/gl_context.h"
#include "city/image_compare.h"
#include "city/ray_walk.h"
#include "city/reference_renderer.h"
#include "city/render_target.h"
#include "city/scene_generator.h"
#include "test_scenes.h"

#include <glm/trigonometric.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>

namespace city {
namespace {

size_t countDiffering(const ImageRGBA8& a, const ImageRGBA8& b) {
    size_t n = 0;
    for (int y = 0; y < a.height; ++y) {
        for (int x = 0; x < a.width; ++x) {
            n += a.rgb(x, y) != b.rgb(x, y) ? 1 : 0;
        }
    }
    return n;
}

int classAtRow(const RayWalkResult& walk, int row) {
    for (const RaySpan& s : walk.spans) {
        if (row >= s.bottom && row < s.top) {
            return int(s.cls);
        }
    }
    return -1;
}

// The 10,000-block city's first fly-over pose at pitch -30 (citybench), 1280x720: the column image
// against the modelled reference, and both against an exact ray cast per pixel (the pixel centre's own
// vertical plane walked in double).
TEST(FarFieldResidualTest, TenThousandBlockFlyOverAtPitchMinus30) {
    SceneSpec spec;
    spec.kind = SceneKind::City;
    spec.blocks = 10000;
    InputScene input = generateScene(spec);
    BakeReport report;
    const BakedCity city = bakeScene(input, BakeOptions{}, report);
    ReferenceScene modelled = referenceSceneFromBaked(city);
    modelled.roofs = test::upFacingPolygons(input, city.manifest.origin);
    input = InputScene{};
    CameraPose pose = flyOver(city, 4).front();
    pose.pitchDegrees = -30;
    const Viewport view{1280, 720};
    OffscreenContext context;
    ImageRGBA8 column, reference;
    {
        ColumnRendererOptions options;
        options.roofs = false; // the walls and lids the CPU mirror walks (ray_walk.h: roofs are not mirrored)
        ColumnRenderer renderer(city, options);
        RenderTarget target(view.width, view.height);
        target.bind();
        renderer.render(pose, view, Shading::Classes, false);
        column = target.readColor();
    }
    {
        ReferenceRenderer renderer(modelled);
        RenderTarget target(view.width, view.height);
        target.bind();
        renderer.render(pose, view);
        reference = target.readColor();
    }
    // The renderer's camera, and the same camera computed in double and rounded to float once.
    const RayWalkView<double> exactView = rayWalkViewDouble(pose, city.manifest.origin, view);
    const RayWalkView<float> roundedOnce{glm::mat4(exactView.viewProjection), glm::vec3(exactView.eye), view};
    const ImageRGBA8 mirror = rayWalkClassImage(city, pose, view, true);
    const ImageRGBA8 fixedCamera = rayWalkClassImage(city, pose, roundedOnce, true);
    EXPECT_EQ(countDiffering(mirror, column), 0u) << "the mirror draws the renderer's pixels";
    const ImageComparison before = compareClassImages(column, reference),
                          after = compareClassImages(fixedCamera, reference);
    std::printf("[ residual ] column vs reference %.3f%% (interior %.3f%%); camera rounded once: %.3f%% "
                "(interior %.3f%%)\n",
                100 * before.differingFraction(), 100 * before.interiorFraction(),
                100 * after.differingFraction(), 100 * after.interiorFraction());
    EXPECT_EQ(countDiffering(mirror, fixedCamera), 0u) << "the renderer's camera is the double one rounded once";
    EXPECT_LT(before.differingFraction(), 0.003) << "at the sampling floor (0.29 %), not the 0.86 % of the float camera";

    // Top 100 rows: who agrees with the exact ray cast where the two images differ.
    const RayWalker<double> exact(city, exactView);
    const RayWalker<float> renderers(city, rayWalkView(pose, city.manifest.origin, view)),
        rounded(city, roundedOnce);
    const WedgeFan fan = makeWedgeFan(pose, view, 0.5);
    const double yaw = glm::radians(pose.yawDegrees), pitch = glm::radians(pose.pitchDegrees);
    const double vanishY =
        0.5 * view.height * (1.0 + std::cos(pitch) / (std::sin(pitch) * std::tan(glm::radians(30.0))));
    const glm::dvec2 ahead = std::abs(std::sin(pitch)) * glm::dvec2(std::cos(yaw), std::sin(yaw)),
                     right(-std::sin(yaw), std::cos(yaw));
    std::map<std::string, size_t> wrong;
    size_t differing = 0;
    for (int top = 0; top < 100; ++top) {
        const int row = view.height - 1 - top;
        int wedge = 0;
        for (int x = 0; x < view.width; ++x) {
            if (column.rgb(x, top) == reference.rgb(x, top)) {
                continue;
            }
            ++differing;
            const double t =
                (x + 0.5 - 0.5 * view.width) / (row + 0.5 - vanishY); // the pixel centre's line through V
            const int truth = classAtRow(exact.walk(ahead + right * t), row);
            while (wedge + 1 < fan.wedges && fan.ownedPixels(wedge, row, view.width).second <= x) {
                ++wedge;
            }
            const glm::vec2 ray = fan.ray(wedge);
            wrong["column image"] += classOfColor(column.rgb(x, top)) != truth;
            wrong["reference"] += classOfColor(reference.rgb(x, top)) != truth;
            wrong["wedge ray, renderer's camera"] += classAtRow(renderers.walk(ray), row) != truth;
            wrong["wedge ray, camera rounded once"] += classAtRow(rounded.walk(ray), row) != truth;
            wrong["wedge ray in double"] +=
                classAtRow(exact.walk(ahead + right * fan.exactMiddleT(wedge)), row) != truth;
        }
    }
    std::printf("[ residual ] %zu differing pixels in the top 100 rows; not the exact ray cast's class:\n",
                differing);
    for (const auto& [what, n] : wrong) {
        std::printf("[ residual ]   %s: %zu\n", what.c_str(), n);
    }
    // What is left is the half-pixel wedge sampling: the wedge's own ray, even walked in double, is as
    // wrong as the image; the reference is right on most of those pixels.
    EXPECT_LT(wrong["reference"], differing / 4);
    EXPECT_EQ(wrong["wedge ray, renderer's camera"], wrong["wedge ray in double"]);
}

} // namespace
} // namespace city
