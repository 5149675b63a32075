// Recorded paths (issue 12): every offscreen frame as a numbered PNG in one folder, FOLDER/frame_000000.png,
// frame_000001.png, ..., which `ffmpeg -framerate 30 -i FOLDER/frame_%06d.png ...` turns into a video.
#pragma once

#include "city/image.h"

#include <filesystem>
#include <string>

namespace city {

// "frame_000042.png" for index 42 (six digits, more from a million on).
std::string frameFileName(int index);

class FrameRecorder {
  public:
    // Prepares `folder` before anything is rendered: creates it if it is missing (its parent must exist),
    // checks that a file can be written into it, and refuses a folder that already holds frame_000000.png
    // (the frames of an earlier recording would mix with the new ones). Throws city::Error(ExitCode::Output).
    explicit FrameRecorder(std::filesystem::path folder);
    // A recording that fails leaves only its complete frames: if this recorder created the folder and no
    // frame was completed, the folder is removed again.
    ~FrameRecorder();
    FrameRecorder(const FrameRecorder&) = delete;
    FrameRecorder& operator=(const FrameRecorder&) = delete;

    // Writes the next frame, atomically (temporary name, then rename), and returns its file.
    // Throws city::Error(ExitCode::Output) naming the file (disk full, folder removed meanwhile).
    std::filesystem::path write(const ImageRGBA8& image);

    int framesWritten() const { return framesWritten_; }
    const std::filesystem::path& folder() const { return folder_; }

  private:
    std::filesystem::path folder_;
    bool created_ = false;
    int framesWritten_ = 0;
};

} // namespace city
