// Atomic replacement of an output folder: everything is written into a hidden sibling
// (<parent>/.<name>.tmp-<pid>), synced, and renamed into place only when complete. Private to
// city_formats.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace city::detail {

// Removes the hidden staging folders (".<name>.tmp-<pid>", and ".<name>.old-<pid>" set aside by a commit)
// in `parent` whose process no longer runs: what a bake killed mid-write leaves behind. A folder whose pid
// is alive (or not ours to signal) is kept. Returns the folders removed. Never throws.
std::vector<std::filesystem::path> removeStaleStagingFolders(const std::filesystem::path& parent);

class StagingFolder {
public:
    // Creates the staging folder beside `destination`, whose parent must exist. If `destination`
    // exists it must be a folder holding nothing but names from `replaceable` (a previous bake):
    // anything else is refused rather than deleted. Throws Error(ExitCode::Output).
    StagingFolder(const std::filesystem::path& destination, std::vector<std::string> replaceable);
    StagingFolder(const StagingFolder&) = delete;
    StagingFolder& operator=(const StagingFolder&) = delete;
    ~StagingFolder(); // removes the staging folder (and whatever is in it) unless committed

    const std::filesystem::path& path() const { return staging_; }

    // Syncs the staging folder, puts it in place of the destination (atomically exchanging the two
    // where the file system allows it), deletes the old folder and syncs the parent.
    void commit();

private:
    void checkDestination() const;

    std::filesystem::path destination_;
    std::filesystem::path staging_;
    std::vector<std::string> replaceable_;
    bool committed_ = false;
};

} // namespace city::detail
