// Shared helpers of the fuzz targets: a per-process scratch folder on tmpfs and file writing. The
// targets feed the fuzz input to the same library entry points as citybake and cityplay, through a
// file (the readers take paths, as the programs do).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <cerrno>
#include <signal.h>
#include <unistd.h>

namespace city::fuzz {

// A folder of this process's own, removed at exit: /dev/shm when present (no disk writes), else the temp folder.
inline const std::filesystem::path& scratch() {
    static const std::filesystem::path folder = [] {
        std::error_code ec;
        std::filesystem::path base = std::filesystem::is_directory("/dev/shm", ec) ? std::filesystem::path("/dev/shm")
                                                                                   : std::filesystem::temp_directory_path();
        // Folders of earlier runs whose process is gone (libFuzzer may leave without running atexit).
        for (const auto& entry : std::filesystem::directory_iterator(base, ec)) {
            const std::string name = entry.path().filename().string();
            if (name.rfind("city-fuzz-", 0) == 0 && ::kill(::atoi(name.c_str() + 10), 0) != 0 && errno == ESRCH)
                std::filesystem::remove_all(entry.path(), ec);
        }
        std::filesystem::path f = base / ("city-fuzz-" + std::to_string(::getpid()));
        std::filesystem::remove_all(f, ec);
        std::filesystem::create_directories(f);
        std::atexit([] {
            std::error_code ignored;
            std::filesystem::remove_all(scratch(), ignored);
        });
        return f;
    }();
    return folder;
}

inline void writeFile(const std::filesystem::path& path, const uint8_t* data, size_t size) {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) std::abort();
    if (size && std::fwrite(data, 1, size, f) != size) std::abort();
    if (std::fclose(f) != 0) std::abort();
}

} // namespace city::fuzz
