// The folder of a recorded path: prepared before the first frame is rendered, so that a folder that cannot
// be written fails at once, and cleaned up when a recording fails before its first frame.
#include "city/frame_recorder.h"

#include "city/error.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <system_error>

namespace city {

namespace fs = std::filesystem;

std::string frameFileName(int index) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06d.png", index);
    return name;
}

FrameRecorder::FrameRecorder(fs::path folder) : folder_(std::move(folder)) {
    if (folder_.filename().empty() && folder_.has_parent_path()) {
        folder_ = folder_.parent_path(); // "frames/" is the folder "frames"
    }
    const std::string where = "cannot record into '" + folder_.string() + "': ";
    std::error_code ec;
    const fs::file_status status = fs::status(folder_, ec);
    if (fs::exists(status)) {
        if (!fs::is_directory(status)) {
            throw Error(ExitCode::Output, where + "it exists and is not a folder");
        }
        if (fs::exists(folder_ / frameFileName(0), ec)) {
            throw Error(ExitCode::Output,
                        where + "it already holds " + frameFileName(0) +
                            " (an earlier recording); remove its frames or choose another folder");
        }
    } else {
        const fs::path parent = folder_.has_parent_path() ? folder_.parent_path() : fs::path(".");
        if (!fs::is_directory(parent, ec)) {
            throw Error(ExitCode::Output, where + "folder '" + parent.string() + "' does not exist");
        }
        if (!fs::create_directory(folder_, ec) || ec) {
            throw Error(ExitCode::Output,
                        where + (ec ? ec.message() : std::string("cannot create the folder")));
        }
        created_ = true;
    }
    // A folder may exist and still refuse files (permissions, a read-only mount): find out now, not after
    // the first frame has been rendered.
    const fs::path probe = folder_ / ".cityplay_write_test";
    std::FILE* file = std::fopen(probe.c_str(), "wb");
    const std::string why = file ? std::string() : std::strerror(errno);
    if (file) {
        std::fclose(file);
        fs::remove(probe, ec);
        return;
    }
    if (created_) {
        fs::remove(folder_, ec);
        created_ = false;
    }
    throw Error(ExitCode::Output, where + why);
}

FrameRecorder::~FrameRecorder() {
    if (created_ && framesWritten_ == 0) {
        std::error_code ec;
        fs::remove(folder_, ec); // only if still empty: never takes anything else with it
    }
}

fs::path FrameRecorder::write(const ImageRGBA8& image) {
    const fs::path file = folder_ / frameFileName(framesWritten_);
    writePng(image, file);
    ++framesWritten_;
    return file;
}

} // namespace city
