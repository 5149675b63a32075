// Checked low-level file access for the baked folder: every write, seek, sync and close is checked and
// turned into city::Error with the path and strerror. Private to city_formats (and its tests).
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

namespace city::detail {

// "<path>: <strerror(errnum)>"
std::string systemMessage(const std::filesystem::path& path, int errnum);

// A file being written. create() makes a new file (it must not exist); open() writes into an existing
// one (tests use it on /dev/full). Failures throw Error(ExitCode::Output, "<path>: <strerror>").
class OutputFile {
public:
    static OutputFile create(const std::filesystem::path& path);
    static OutputFile openExisting(const std::filesystem::path& path);
    OutputFile(OutputFile&& other) noexcept;
    OutputFile& operator=(OutputFile&&) = delete;
    OutputFile(const OutputFile&) = delete;
    ~OutputFile(); // closes without checking: only reached when an error is already on its way

    void write(const void* data, size_t size); // all of it, or throws
    void seek(uint64_t position);
    uint64_t position() const { return position_; }
    // fsync, then close; both checked. The file is complete only after this returns.
    void syncAndClose();
    const std::filesystem::path& path() const { return path_; }

private:
    OutputFile(std::filesystem::path path, int fd) : path_(std::move(path)), fd_(fd) {}
    std::filesystem::path path_;
    int fd_ = -1;
    uint64_t position_ = 0;
};

// A file being read. Failures throw Error(ExitCode::NoInput) for a missing/unreadable file and
// Error(ExitCode::Input, "<path>: truncated ...") when fewer bytes exist than asked for.
class InputFile {
public:
    explicit InputFile(const std::filesystem::path& path);
    InputFile(const InputFile&) = delete;
    InputFile& operator=(const InputFile&) = delete;
    ~InputFile();

    uint64_t size() const { return size_; }
    void readAt(uint64_t offset, void* data, size_t size) const;
    const std::filesystem::path& path() const { return path_; }

private:
    std::filesystem::path path_;
    int fd_ = -1;
    uint64_t size_ = 0;
};

// The whole file, refusing files larger than maxBytes (Error(ExitCode::Input)).
std::string readSmallFile(const std::filesystem::path& path, uint64_t maxBytes);

// fsync a directory so that renames and new entries inside it are durable.
void syncDirectory(const std::filesystem::path& path);

} // namespace city::detail
