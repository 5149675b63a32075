// The interactive player: a GLFW window, walk / fly controls, class view toggle, screenshots.
// Frames are drawn into a RenderTarget (so the fragment counter exists) and blitted to the window.
#include "city/error.h"
#include "city/picking.h"
#include "city/player.h"
#include "city/render_target.h"
#include "city/window_title.h"
#include "gl_debug.h"

#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <glm/trigonometric.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace city {
namespace {

std::string gGlfwError;

void onGlfwError(int /*code*/, const char* message) { gGlfwError = message ? message : "unknown GLFW error"; }

struct Controls {
    CameraPose pose, home;
    bool fly = false, classes = false;
    double lastX = 0, lastY = 0;
    bool haveMouse = false;
    bool screenshotRequested = false;
    bool posePrintRequested = false;
    bool pickRequested = false; // left click: the building at the centre of the view, in the title
    int screenshots = 0;
};

constexpr double kEyeHeight = 1.7;
constexpr double kMouseDegreesPerPixel = 0.12;

void onKey(GLFWwindow* window, int key, int /*scancode*/, int action, int /*mods*/)
{
    auto* c = static_cast<Controls*>(glfwGetWindowUserPointer(window));
    if (action != GLFW_PRESS) {
        return;
    }
    switch (key) {
    case GLFW_KEY_ESCAPE: glfwSetWindowShouldClose(window, GLFW_TRUE); break;
    case GLFW_KEY_F: c->fly = !c->fly; break;
    case GLFW_KEY_C: c->classes = !c->classes; break;
    case GLFW_KEY_R: c->pose = c->home; break;
    case GLFW_KEY_P:
    case GLFW_KEY_F12: c->screenshotRequested = true; break;
    case GLFW_KEY_K: c->posePrintRequested = true; break;
    default: break;
    }
}

void onMouseButton(GLFWwindow* window, int button, int action, int /*mods*/)
{
    auto* c = static_cast<Controls*>(glfwGetWindowUserPointer(window));
    if (button == GLFW_MOUSE_BUTTON_LEFT && action == GLFW_PRESS) {
        c->pickRequested = true;
    }
}

void onMouse(GLFWwindow* window, double x, double y)
{
    auto* c = static_cast<Controls*>(glfwGetWindowUserPointer(window));
    if (c->haveMouse) {
        c->pose.yawDegrees += (x - c->lastX) * kMouseDegreesPerPixel;
        c->pose.pitchDegrees = std::clamp(c->pose.pitchDegrees - (y - c->lastY) * kMouseDegreesPerPixel, -89.0, 89.0);
    }
    c->lastX = x;
    c->lastY = y;
    c->haveMouse = true;
}

} // namespace

void runWindow(const PlayerSettings& settings)
{
    const char* display = std::getenv("DISPLAY");
    const char* wayland = std::getenv("WAYLAND_DISPLAY");
    if ((display == nullptr || *display == '\0') && (wayland == nullptr || *wayland == '\0')) {
        throw Error(ExitCode::Runtime, "no display for a window (DISPLAY and WAYLAND_DISPLAY are unset); "
                                       "use --offscreen to render without one");
    }
    const BakedCity city = readBakedCity(settings.baked, settings.format);
    glfwSetErrorCallback(onGlfwError);
    if (glfwInit() != GLFW_TRUE) {
        throw Error(ExitCode::Runtime, "cannot open a window (" + gGlfwError + "); use --offscreen to render without one");
    }
    struct Terminate {
        ~Terminate() { glfwTerminate(); }
    } terminate;
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
#ifndef NDEBUG
    glfwWindowHint(GLFW_OPENGL_DEBUG_CONTEXT, GLFW_TRUE);
#endif
    GLFWwindow* window = glfwCreateWindow(settings.size.width, settings.size.height, "cityplay", nullptr, nullptr);
    if (window == nullptr) {
        throw Error(ExitCode::Runtime, "cannot create an OpenGL 4.5 core window (" + gGlfwError + "); try --offscreen");
    }
    glfwMakeContextCurrent(window);
    glfwSwapInterval(0);
    installGlDebugOutput();

    Controls controls;
    controls.home = defaultPose(city);
    if (settings.camera) {
        controls.home.position = *settings.camera;
    }
    controls.home.yawDegrees = settings.yawDegrees.value_or(controls.home.yawDegrees);
    controls.home.pitchDegrees = settings.pitchDegrees.value_or(controls.home.pitchDegrees);
    controls.pose = controls.home;
    controls.fly = settings.fly;
    controls.classes = settings.shading == Shading::Classes;
    glfwSetWindowUserPointer(window, &controls);
    glfwSetKeyCallback(window, onKey);
    glfwSetCursorPosCallback(window, onMouse);
    glfwSetMouseButtonCallback(window, onMouseButton);
    glfwSetInputMode(window, GLFW_CURSOR, GLFW_CURSOR_DISABLED);

    {
        ColumnRendererOptions options = settings.renderer;
        if (!settings.textures.empty()) {
            options.textures = loadTextureSet(settings.textures);
        }
        ColumnRenderer renderer(city, std::move(options));
        std::unique_ptr<RenderTarget> target;
        // Walk mode: the eye stays kEyeHeight above the terrain under the camera (issue 5).
        const auto walkY = [&city](const glm::dvec3& position) {
            const Manifest& m = city.manifest;
            return m.origin[1] + double(terrainHeightAt(m.terrain, city.terrain, position.x - m.origin[0], position.z - m.origin[2])) + kEyeHeight;
        };
        auto last = std::chrono::steady_clock::now();
        auto frameEnd = last;
        WindowTitle title;
        while (glfwWindowShouldClose(window) == GLFW_FALSE) {
            glfwPollEvents();
            const auto now = std::chrono::steady_clock::now();
            const double dt = std::min(std::chrono::duration<double>(now - last).count(), 0.25);
            last = now;

            // Movement: metres per second; Shift faster, Ctrl slower.
            double speed = controls.fly ? 25.0 : 5.0;
            if (glfwGetKey(window, GLFW_KEY_LEFT_SHIFT) == GLFW_PRESS) speed *= 5.0;
            if (glfwGetKey(window, GLFW_KEY_LEFT_CONTROL) == GLFW_PRESS) speed *= 0.2;
            const glm::dvec3 forward = controls.fly ? forwardFromYawPitch(controls.pose.yawDegrees, controls.pose.pitchDegrees)
                                                    : forwardFromYawPitch(controls.pose.yawDegrees, 0.0);
            const double yaw = glm::radians(controls.pose.yawDegrees);
            const glm::dvec3 right(-std::sin(yaw), 0.0, std::cos(yaw));
            glm::dvec3 move(0.0);
            if (glfwGetKey(window, GLFW_KEY_W) == GLFW_PRESS) move += forward;
            if (glfwGetKey(window, GLFW_KEY_S) == GLFW_PRESS) move -= forward;
            if (glfwGetKey(window, GLFW_KEY_D) == GLFW_PRESS) move += right;
            if (glfwGetKey(window, GLFW_KEY_A) == GLFW_PRESS) move -= right;
            if (controls.fly && glfwGetKey(window, GLFW_KEY_E) == GLFW_PRESS) move.y += 1.0;
            if (controls.fly && glfwGetKey(window, GLFW_KEY_Q) == GLFW_PRESS) move.y -= 1.0;
            controls.pose.position += move * speed * dt;
            if (!controls.fly) {
                controls.pose.position.y = walkY(controls.pose.position);
            }

            int width = 0, height = 0;
            glfwGetFramebufferSize(window, &width, &height);
            if (width <= 0 || height <= 0) {
                continue; // minimized
            }
            if (!target || target->width() != width || target->height() != height) {
                target = std::make_unique<RenderTarget>(width, height);
            }
            target->bind();
            // The mouse looks around (the cursor is hidden): a click picks the centre of the view.
            std::optional<std::array<int, 2>> pickPixel;
            if (controls.pickRequested) {
                controls.pickRequested = false;
                if (settings.renderer.spanOutput == SpanOutput::Resolve) {
                    pickPixel = std::array<int, 2>{width / 2, height / 2};
                } else {
                    title.note = "picking needs --spans resolve";
                }
            }
            const FrameStats stats = renderer.render(controls.pose, {width, height},
                                                     controls.classes ? Shading::Classes : Shading::Textured, false, pickPixel);
            if (stats.picked) {
                title.note = pickNote(city, *stats.picked);
            }
            glBlitNamedFramebuffer(target->framebuffer(), 0, 0, 0, width, height, 0, 0, width, height,
                                   GL_COLOR_BUFFER_BIT, GL_NEAREST);
            if (controls.screenshotRequested) {
                controls.screenshotRequested = false;
                std::filesystem::path file = settings.screenshot;
                if (file.empty()) {
                    file = "cityplay_" + std::to_string(controls.screenshots) + ".png";
                } else if (controls.screenshots > 0) {
                    file.replace_filename(file.stem().string() + "_" + std::to_string(controls.screenshots) + ".png");
                }
                ++controls.screenshots;
                try {
                    writePng(target->readColor(), file);
                    title.note = "saved " + file.string();
                } catch (const Error& error) {
                    title.note = error.what();
                }
            }
            if (controls.posePrintRequested) { // a camera path line, for `cityplay BAKED > walk.path`
                controls.posePrintRequested = false;
                std::printf("%s\n", cameraPathLine(controls.pose).c_str());
                std::fflush(stdout);
                title.note = "pose printed";
            }
            glfwSwapBuffers(window);
            checkGl("window frame");
            // Swap to swap: everything the frame cost, the work the driver defers to the swap included.
            const auto swapped = std::chrono::steady_clock::now();
            title.times.add(std::chrono::duration<double, std::milli>(swapped - frameEnd).count(), stats.gpuMilliseconds);
            frameEnd = swapped;
            title.fly = controls.fly;
            title.classes = controls.classes;
            glfwSetWindowTitle(window, formatWindowTitle(title).c_str());
        }
    }
    glfwDestroyWindow(window);
}

} // namespace city
