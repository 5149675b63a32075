#include "file_io.h"

#include "city/error.h"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace city::detail {

std::string systemMessage(const std::filesystem::path& path, int errnum) {
    return path.string() + ": " + std::strerror(errnum);
}

namespace {
[[noreturn]] void throwOutput(const std::filesystem::path& path, int errnum) {
    throw Error(ExitCode::Output, systemMessage(path, errnum));
}

int openChecked(const std::filesystem::path& path, int flags) {
    int fd;
    do {
        fd = ::open(path.c_str(), flags | O_CLOEXEC, 0644);
    } while (fd < 0 && errno == EINTR);
    if (fd < 0)
        throwOutput(path, errno);
    return fd;
}
} // namespace

OutputFile OutputFile::create(const std::filesystem::path& path) {
    return OutputFile(path, openChecked(path, O_WRONLY | O_CREAT | O_EXCL));
}

OutputFile OutputFile::openExisting(const std::filesystem::path& path) {
    return OutputFile(path, openChecked(path, O_WRONLY));
}

OutputFile::OutputFile(OutputFile&& other) noexcept
    : path_(std::move(other.path_)), fd_(other.fd_), position_(other.position_) {
    other.fd_ = -1;
}

OutputFile::~OutputFile() {
    if (fd_ >= 0)
        ::close(fd_);
}

void OutputFile::write(const void* data, size_t size) {
    const char* p = static_cast<const char*>(data);
    while (size > 0) {
        const ssize_t n = ::write(fd_, p, size);
        if (n < 0) {
            if (errno == EINTR)
                continue;
            throwOutput(path_, errno);
        }
        if (n == 0) // should not happen for regular files; do not loop forever
            throwOutput(path_, EIO);
        p += n;
        size -= size_t(n);
        position_ += uint64_t(n);
    }
}

void OutputFile::seek(uint64_t position) {
    if (::lseek(fd_, off_t(position), SEEK_SET) < 0)
        throwOutput(path_, errno);
    position_ = position;
}

void OutputFile::syncAndClose() {
    if (::fsync(fd_) != 0) {
        const int e = errno;
        ::close(fd_);
        fd_ = -1;
        throwOutput(path_, e);
    }
    const int rc = ::close(fd_);
    fd_ = -1;
    if (rc != 0)
        throwOutput(path_, errno); // close may report a deferred write error (NFS, quotas)
}

InputFile::InputFile(const std::filesystem::path& path) : path_(path) {
    do {
        fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    } while (fd_ < 0 && errno == EINTR);
    if (fd_ < 0)
        throw Error(ExitCode::NoInput, systemMessage(path, errno));
    struct stat st {};
    if (::fstat(fd_, &st) != 0) {
        const int e = errno;
        ::close(fd_);
        throw Error(ExitCode::NoInput, systemMessage(path, e));
    }
    if (!S_ISREG(st.st_mode)) {
        ::close(fd_);
        throw Error(ExitCode::NoInput, path.string() + ": not a regular file");
    }
    size_ = uint64_t(st.st_size);
}

InputFile::~InputFile() {
    if (fd_ >= 0)
        ::close(fd_);
}

void InputFile::readAt(uint64_t offset, void* data, size_t size) const {
    char* p = static_cast<char*>(data);
    while (size > 0) {
        const ssize_t n = ::pread(fd_, p, size, off_t(offset));
        if (n < 0) {
            if (errno == EINTR)
                continue;
            throw Error(ExitCode::NoInput, systemMessage(path_, errno));
        }
        if (n == 0)
            throw Error(ExitCode::Input, path_.string() + ": truncated (file ends at byte " +
                                             std::to_string(offset) + ")");
        p += n;
        size -= size_t(n);
        offset += uint64_t(n);
    }
}

std::string readSmallFile(const std::filesystem::path& path, uint64_t maxBytes) {
    const InputFile file(path);
    if (file.size() > maxBytes)
        throw Error(ExitCode::Input, path.string() + ": too large (" + std::to_string(file.size()) +
                                         " bytes, at most " + std::to_string(maxBytes) + " expected)");
    std::string bytes(size_t(file.size()), '\0');
    file.readAt(0, bytes.data(), bytes.size());
    return bytes;
}

void syncDirectory(const std::filesystem::path& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0)
        throwOutput(path, errno);
    if (::fsync(fd) != 0) {
        const int e = errno;
        ::close(fd);
        throwOutput(path, e);
    }
    if (::close(fd) != 0)
        throwOutput(path, errno);
}

} // namespace city::detail
