#include "staging_folder.h"

#include "city/error.h"
#include "file_io.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <csignal>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace city::detail {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void throwOutput(const fs::path& path, int errnum) {
    throw Error(ExitCode::Output, systemMessage(path, errnum));
}

fs::path normalDestination(const fs::path& folder) {
    std::error_code ec;
    fs::path p = fs::absolute(folder, ec);
    if (ec)
        throwOutput(folder, ec.value());
    p = p.lexically_normal();
    if (!p.has_filename())
        p = p.parent_path(); // "baked/" names the folder "baked"
    const std::string name = p.filename().string();
    if (name.empty() || name == "." || name == ".." || p == p.root_path())
        throw Error(ExitCode::Output, folder.string() + ": cannot write a baked city over this folder; name one");
    return p;
}

// "<parent>/.<name><suffix>-<pid>". Built with append: GCC 12's -Wrestrict misfires on "." + string.
fs::path hiddenSibling(const fs::path& destination, const char* suffix) {
    std::string name(".");
    name += destination.filename().string();
    name += suffix;
    name += std::to_string(::getpid());
    return destination.parent_path() / name;
}

void removeQuietly(const fs::path& path) {
    std::error_code ignored;
    fs::remove_all(path, ignored);
}

} // namespace

std::vector<fs::path> removeStaleStagingFolders(const fs::path& parent) {
    std::vector<fs::path> removed;
    std::error_code ec;
    for (const fs::directory_entry& entry : fs::directory_iterator(parent.empty() ? fs::path(".") : parent, ec)) {
        const std::string name = entry.path().filename().string();
        if (name.size() < 2 || name[0] != '.') continue;
        std::size_t dash = name.rfind('-');
        if (dash == std::string::npos || dash + 1 >= name.size()) continue;
        const std::string_view pidText = std::string_view(name).substr(dash + 1);
        if (!std::all_of(pidText.begin(), pidText.end(), [](char c) { return c >= '0' && c <= '9'; }) || pidText.size() > 9)
            continue;
        const std::string_view stem = std::string_view(name).substr(0, dash + 1);
        if (!(stem.size() > 6 && (stem.substr(stem.size() - 5) == ".tmp-" || stem.substr(stem.size() - 5) == ".old-"))) continue;
        const pid_t pid = pid_t(std::stol(std::string(pidText)));
        std::error_code typeError;
        if (pid <= 0 || pid == ::getpid() || !entry.is_directory(typeError) || entry.is_symlink(typeError)) continue;
        if (::kill(pid, 0) == 0 || errno != ESRCH) continue; // alive, or not ours to ask: keep it
        std::error_code removeError;
        fs::remove_all(entry.path(), removeError);
        if (!removeError) removed.push_back(entry.path());
    }
    std::sort(removed.begin(), removed.end());
    return removed;
}

StagingFolder::StagingFolder(const fs::path& destination, std::vector<std::string> replaceable)
    : destination_(normalDestination(destination)), replaceable_(std::move(replaceable)) {
    const fs::path parent = destination_.parent_path();
    struct stat st {};
    if (::stat(parent.c_str(), &st) != 0)
        throwOutput(parent, errno);
    if (!S_ISDIR(st.st_mode))
        throwOutput(parent, ENOTDIR);
    checkDestination();

    staging_ = hiddenSibling(destination_, ".tmp-");
    removeQuietly(staging_); // left over by a crashed run that had our pid
    if (::mkdir(staging_.c_str(), 0755) != 0)
        throwOutput(staging_, errno);
}

StagingFolder::~StagingFolder() {
    if (!committed_)
        removeQuietly(staging_);
}

void StagingFolder::checkDestination() const {
    struct stat st {};
    if (::lstat(destination_.c_str(), &st) != 0) {
        if (errno == ENOENT)
            return;
        throwOutput(destination_, errno);
    }
    if (!S_ISDIR(st.st_mode))
        throw Error(ExitCode::Output, destination_.string() + ": exists and is not a folder; refusing to replace it");
    std::error_code ec;
    for (const fs::directory_entry& entry : fs::directory_iterator(destination_, ec)) {
        const std::string name = entry.path().filename().string();
        if (std::find(replaceable_.begin(), replaceable_.end(), name) == replaceable_.end() ||
            !entry.is_regular_file())
            throw Error(ExitCode::Output, destination_.string() + ": exists and holds '" + name +
                                              "', which is not part of a baked city; refusing to replace it");
    }
    if (ec)
        throwOutput(destination_, ec.value());
}

void StagingFolder::commit() {
    syncDirectory(staging_);
    checkDestination(); // again: it may have changed while we wrote
    const fs::path parent = destination_.parent_path();

    bool exists = ::access(destination_.c_str(), F_OK) == 0;
    if (exists && ::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, destination_.c_str(), RENAME_EXCHANGE) == 0) {
        // The staging name now holds the previous bake.
        committed_ = true;
        removeQuietly(staging_);
        syncDirectory(parent);
        return;
    }
    if (exists && errno != EINVAL && errno != ENOSYS && errno != ENOTSUP)
        throwOutput(destination_, errno);

    // No atomic exchange here: move the old folder aside, rename, then delete the old one.
    fs::path aside;
    if (exists) {
        aside = hiddenSibling(destination_, ".old-");
        removeQuietly(aside);
        if (::rename(destination_.c_str(), aside.c_str()) != 0)
            throwOutput(destination_, errno);
    }
    if (::rename(staging_.c_str(), destination_.c_str()) != 0) {
        const int e = errno;
        if (exists)
            ::rename(aside.c_str(), destination_.c_str()); // put the old bake back
        throwOutput(destination_, e);
    }
    committed_ = true;
    if (exists)
        removeQuietly(aside);
    syncDirectory(parent);
}

} // namespace city::detail
