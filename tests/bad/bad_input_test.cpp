// The bad-input catalogue (catalogue.md in this folder), black box: every row runs the real citybake or
// cityplay binary and checks its exit code, its message, and that a failed run left nothing behind.
// A test at the function level covers what no small file can (2^24 + 1 segments).
#include "city/baked_io.h"
#include "city/error.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

const fs::path kSource = CITY_SOURCE_DIR;
const fs::path kHere = kSource / "tests" / "bad";
const fs::path kScratch = fs::path(CITY_BINARY_DIR) / "bad_input_test";

struct Row {
    std::string name, program, input, change, arguments, message;
    int exit = -1;
};

void PrintTo(const Row& row, std::ostream* os) { *os << row.program << ": " << row.name; }

std::string trim(std::string s) {
    const auto notSpace = [](unsigned char c) { return !std::isspace(c); };
    s.erase(s.begin(), std::find_if(s.begin(), s.end(), notSpace));
    s.erase(std::find_if(s.rbegin(), s.rend(), notSpace).base(), s.end());
    return s;
}

std::vector<std::string> words(const std::string& text) {
    std::istringstream in(text);
    std::vector<std::string> out;
    for (std::string w; in >> w;) out.push_back(w);
    return out;
}

// The rows of every table in catalogue.md whose header starts with "| case |".
std::vector<Row> loadCatalogue() {
    std::ifstream in(kHere / "catalogue.md");
    std::vector<Row> rows;
    for (std::string line; std::getline(in, line);) {
        if (line.rfind("| ", 0) != 0 || line.rfind("| case ", 0) == 0) continue;
        std::vector<std::string> cells;
        std::stringstream s(line.substr(1));
        for (std::string cell; std::getline(s, cell, '|');) cells.push_back(trim(cell));
        if (cells.size() != 7) {
            rows.push_back({"malformed row: " + line, "", "", "", "", "", -1});
            continue;
        }
        Row r{cells[0], cells[1], cells[2], cells[3], cells[4], cells[6], std::atoi(cells[5].c_str())};
        rows.push_back(r);
    }
    return rows;
}

std::string readBytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void writeBytes(const fs::path& p, const std::string& bytes) {
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), std::streamsize(bytes.size()));
    ASSERT_TRUE(out.good()) << p;
}

struct Result {
    int exit = -1;
    std::string out, err;
};

// Runs `program args...` with stdout and stderr captured through pipes (a file limit must not cut them
// short); fsizeLimit > 0 sets RLIMIT_FSIZE in the child (SIGXFSZ ignored, so writes fail with EFBIG as
// on a full disk).
Result run(const std::string& program, const std::vector<std::string>& args, rlim_t fsizeLimit) {
    int out[2], err[2];
    if (::pipe(out) != 0 || ::pipe(err) != 0) return {};
    const pid_t pid = ::fork();
    if (pid == 0) {
        ::dup2(out[1], 1);
        ::dup2(err[1], 2);
        ::close(out[0]);
        ::close(err[0]);
        const rlimit cpu{120, 120}; // a hang fails the row (SIGXCPU) instead of the whole ctest run
        ::setrlimit(RLIMIT_CPU, &cpu);
        if (fsizeLimit > 0) {
            ::signal(SIGXFSZ, SIG_IGN);
            const rlimit limit{fsizeLimit, fsizeLimit};
            ::setrlimit(RLIMIT_FSIZE, &limit);
        }
        std::vector<char*> argv{const_cast<char*>(program.c_str())};
        for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
        argv.push_back(nullptr);
        ::execv(program.c_str(), argv.data());
        ::_exit(127);
    }
    ::close(out[1]);
    ::close(err[1]);
    Result r;
    pollfd fds[2] = {{out[0], POLLIN, 0}, {err[0], POLLIN, 0}};
    std::string* sinks[2] = {&r.out, &r.err};
    for (int open = 2; open > 0;) {
        if (::poll(fds, 2, -1) < 0) break;
        for (int k = 0; k < 2; ++k) {
            if (fds[k].fd < 0 || !(fds[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
            char buffer[4096];
            const ssize_t n = ::read(fds[k].fd, buffer, sizeof buffer);
            if (n > 0) {
                sinks[k]->append(buffer, size_t(n));
            } else {
                ::close(fds[k].fd);
                fds[k].fd = -1;
                --open;
            }
        }
    }
    int status = 0;
    if (pid < 0 || ::waitpid(pid, &status, 0) != pid) return r;
    r.exit = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return r;
}

std::set<std::string> listTree(const fs::path& root) {
    std::set<std::string> names;
    for (const auto& e : fs::recursive_directory_iterator(root)) names.insert(fs::relative(e.path(), root).string());
    return names;
}

// A baked folder of data/NAME.bcn made once per process with the real citybake, in a folder of this
// process's own (ctest runs rows in parallel processes), removed at exit.
const fs::path& referenceBake(const std::string& name) {
    static const struct Folder {
        fs::path path = kScratch / ("references-" + std::to_string(::getpid()));
        ~Folder() {
            std::error_code ignored;
            fs::remove_all(path, ignored);
        }
    } references;
    static std::map<std::string, fs::path> made;
    auto it = made.find(name);
    if (it != made.end()) return it->second;
    const fs::path folder = references.path / name;
    fs::create_directories(references.path);
    fs::remove_all(folder);
    const Result r = run(CITYBAKE, {(kSource / "data" / (name + ".bcn")).string(), "-o", folder.string(), "--format",
                                    "both", "--quiet"},
                         0);
    EXPECT_EQ(r.exit, 0) << r.err;
    return made[name] = folder;
}

// Rewrites one attribute or channel name in a single-part EXR header in place (same size).
void editExrHeader(const fs::path& file, const std::string& attribute, const std::string& from, const std::string& to) {
    std::string bytes = readBytes(file);
    size_t p = 8;
    while (p < bytes.size() && bytes[p] != '\0') {
        const size_t nameEnd = bytes.find('\0', p), typeEnd = bytes.find('\0', nameEnd + 1);
        ASSERT_NE(typeEnd, std::string::npos);
        const std::string name = bytes.substr(p, nameEnd - p), type = bytes.substr(nameEnd + 1, typeEnd - nameEnd - 1);
        int32_t size = 0;
        std::memcpy(&size, bytes.data() + typeEnd + 1, 4);
        const size_t value = typeEnd + 5;
        if (name == attribute && type == "int") {
            const int32_t v = std::stoi(to);
            std::memcpy(bytes.data() + value, &v, 4);
            return writeBytes(file, bytes);
        }
        if (attribute == "channels" && name == "channels") { // entries: name\0, 16 bytes; ends with \0
            ASSERT_EQ(from.size(), to.size());
            for (size_t c = value; c < value + size_t(size) && bytes[c] != '\0';) {
                const size_t end = bytes.find('\0', c);
                if (bytes.substr(c, end - c) == from) {
                    bytes.replace(c, from.size(), to);
                    return writeBytes(file, bytes);
                }
                c = end + 1 + 16;
            }
        }
        p = value + size_t(size);
    }
    FAIL() << "no " << attribute << " " << from << " in " << file;
}

// Applies a change other than truncate-all to the baked copy.
void applyChange(const std::vector<std::string>& c, const fs::path& baked) {
    const std::string& op = c[0];
    const fs::path file = baked / c.at(1);
    if (op == "truncate") {
        const std::string bytes = readBytes(file);
        writeBytes(file, bytes.substr(0, bytes.size() / 2));
    } else if (op == "flip") {
        std::string bytes = readBytes(file);
        const long offset = std::stol(c.at(2));
        bytes.at(offset < 0 ? size_t(long(bytes.size()) + offset) : size_t(offset)) ^= 0x04;
        writeBytes(file, bytes);
    } else if (op == "swap") {
        fs::copy_file(referenceBake("boxes") / c[1], file, fs::copy_options::overwrite_existing);
    } else if (op == "remove") {
        ASSERT_TRUE(fs::remove(file));
    } else if (op == "json") {
        nlohmann::json j = nlohmann::json::parse(readBytes(baked / city::kManifestFileName));
        nlohmann::json::json_pointer pointer("/" + [&] {
            std::string k = c.at(1);
            std::replace(k.begin(), k.end(), '.', '/');
            return k;
        }());
        ASSERT_TRUE(j.contains(pointer)) << c[1];
        j[pointer] = nlohmann::json::parse(c.at(2));
        writeBytes(baked / city::kManifestFileName, j.dump(2));
    } else if (op == "u16" || op == "u32") {
        std::string bytes = readBytes(file);
        const uint32_t v = uint32_t(std::stoul(c.at(3)));
        const size_t offset = std::stoul(c.at(2));
        for (size_t k = 0; k < (op == "u16" ? 2u : 4u); ++k) bytes.at(offset + k) = char((v >> (8 * k)) & 0xFF);
        writeBytes(file, bytes);
    } else if (op == "exr-int") {
        editExrHeader(file, c.at(2), "", c.at(3));
    } else if (op == "exr-channel") {
        editExrHeader(file, "channels", c.at(2), c.at(3));
    } else {
        FAIL() << "unknown change '" << op << "'";
    }
}

// Writes 1100 parallel 1 m walls, 2 mm apart; `far`: and one more wall 5 km away.
void writeStack(const fs::path& file, bool far) {
    std::ostringstream s;
    s << (far ? 2 : 1) << "\n1100\n";
    for (int i = 0; i < 1100; ++i) { // more walls in 2.2 m than an automatic cell may list (1024)
        const double x = 0.5 + 0.002 * i;
        s << "4 1 4\n" << x << " 0 1 0 0\n" << x << " 0 2 1 0\n" << x << " 3 2 1 1\n" << x << " 3 1 0 1\n";
    }
    if (far) s << "1\n4 1 4\n5000 0 5000 0 0\n5001 0 5000 1 0\n5001 3 5000 1 1\n5000 3 5000 0 1\n";
    writeBytes(file, s.str());
}

class Catalogue : public ::testing::TestWithParam<Row> {};

TEST_P(Catalogue, ExitCodeMessageAndNothingLeftBehind) {
    const Row& row = GetParam();
    ASSERT_GE(row.exit, 0) << row.name;
    std::string program;
    if (row.program == "citybake") {
        program = CITYBAKE;
    } else if (row.program == "cityplay") {
#ifdef CITYPLAY
        program = CITYPLAY;
#else
        GTEST_SKIP() << "cityplay is not built (CITY_BUILD_PLAYER=OFF)";
#endif
    } else {
        FAIL() << "unknown program '" << row.program << "'";
    }

    std::string id = row.program + "-" + row.name;
    for (char& ch : id)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
    const fs::path work = kScratch / id / "work";
    fs::remove_all(kScratch / id);
    fs::create_directories(work);

    fs::path input;
    const fs::path baked = work / "baked";
    if (row.input == "@baked") {
        fs::copy(referenceBake("cube"), baked);
        input = baked;
    } else if (row.input == "@stack1100" || row.input == "@stack1100-far") {
        input = work / (row.input.substr(1) + ".bcn");
        writeStack(input, row.input == "@stack1100-far");
    } else if (row.input.rfind("data/", 0) == 0) {
        input = kSource / row.input;
    } else if (row.input != "-" && !row.input.empty()) {
        input = kHere / "inputs" / row.input;
    }
    if (row.name == "input is a folder") fs::create_directory(work / "folder.obj");
    writeBytes(work / "unrelated.txt", "a file of the user's: -o {work} must not replace this folder\n");

    const auto expand = [&](std::string text) { // {version}: this build's format version, {next}: the one after
        for (const auto& [key, value] : {std::pair<std::string, std::string>{"{version}", std::to_string(CITY_FORMAT_VERSION)},
                                         {"{next}", std::to_string(CITY_FORMAT_VERSION + 1)}})
            for (size_t at; (at = text.find(key)) != std::string::npos;) text.replace(at, key.size(), value);
        return text;
    };
    const std::string message = expand(row.message);
    const std::vector<std::string> change = words(expand(row.change));
    if (!change.empty() && change[0] != "truncate-all") applyChange(change, baked);
    if (::testing::Test::HasFatalFailure()) return;

    const fs::path unwritable = ::geteuid() == 0 ? fs::path("/sys") : work / "read-only";
    if (::geteuid() != 0) {
        fs::create_directory(unwritable);
        fs::permissions(unwritable, fs::perms::owner_read | fs::perms::owner_exec);
    }
    rlim_t fsize = 0;
    std::vector<std::string> args;
    bool screenshot = false, size = false;
    for (std::string a : words(row.arguments)) {
        if (a.rfind("@fsize=", 0) == 0) {
            fsize = rlim_t(std::stoul(a.substr(7)));
            continue;
        }
        for (const auto& [key, value] : {std::pair<std::string, std::string>{"{in}", input.string()},
                                         {"{baked}", baked.string()},
                                         {"{out}", (work / "out").string()},
                                         {"{work}", work.string()},
                                         {"{unwritable}", unwritable.string()},
                                         {"{inputs}", (kHere / "inputs").string()}})
            for (size_t at; (at = a.find(key)) != std::string::npos;) a.replace(at, key.size(), value);
        screenshot = screenshot || a == "--screenshot";
        size = size || a == "--size";
        args.push_back(a);
    }
    if (row.program == "cityplay") {
        args.push_back("--offscreen");
        if (!size) args.insert(args.end(), {"--size", "64x64"});
        if (!screenshot) args.insert(args.end(), {"--screenshot", (work / "shot.png").string()});
    }

    // Every run: the exit code and message, and a failed run leaves the work folder as it found it.
    const auto check = [&](const std::string& what) {
        const std::set<std::string> before = listTree(work);
        const Result r = run(program, args, fsize);
        const std::string shown = row.exit == 0 ? r.out + r.err : r.err;
        EXPECT_EQ(r.exit, row.exit) << what << "\nstdout: " << r.out << "\nstderr: " << r.err;
        EXPECT_NE(shown.find(message), std::string::npos)
            << what << ": expected the message to contain '" << message << "'\nstderr: " << r.err;
        if (row.exit != 0) {
            EXPECT_EQ(listTree(work), before) << what << ": a failed run changed " << work;
            EXPECT_EQ(r.err.find("Sanitizer"), std::string::npos) << r.err;
        }
        return r.exit == row.exit;
    };

    if (!change.empty() && change[0] == "truncate-all") { // meshoptimizer's loop, through the program
        const fs::path file = baked / change.at(1);
        const std::string bytes = readBytes(file);
        ASSERT_GT(bytes.size(), 0u);
        size_t failures = 0;
        for (size_t length = 0; length < bytes.size() && failures < 3; ++length) {
            writeBytes(file, bytes.substr(0, length));
            failures += check(change[1] + " cut to " + std::to_string(length) + " of " + std::to_string(bytes.size()) +
                              " bytes")
                            ? 0
                            : 1;
        }
        return;
    }
    check(row.name);
}

INSTANTIATE_TEST_SUITE_P(Rows, Catalogue, ::testing::ValuesIn(loadCatalogue()), [](const auto& param) {
    std::string name = param.param.program + "_" + param.param.name;
    for (char& ch : name)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
    return name;
});

TEST(CatalogueTable, HasEveryColumnAndCase) {
    const std::vector<Row> rows = loadCatalogue();
    EXPECT_GE(rows.size(), 70u);
    std::set<std::string> names;
    for (const Row& r : rows) {
        EXPECT_GE(r.exit, 0) << r.name;
        EXPECT_FALSE(r.message.empty()) << r.name;
        EXPECT_TRUE(names.insert(r.program + r.name).second) << "two rows named " << r.name;
    }
}

// Both programs' --help document every exit code of city::ExitCode (the README repeats the table).
TEST(ExitCodes, DocumentedInBothHelps) {
    std::vector<std::string> programs{CITYBAKE};
#ifdef CITYPLAY
    programs.push_back(CITYPLAY);
#endif
    for (const std::string& program : programs) {
        const Result r = run(program, {"--help"}, 0);
        EXPECT_EQ(r.exit, 0) << program;
        const size_t table = r.out.find("Exit codes");
        ASSERT_NE(table, std::string::npos) << program << " --help has no exit code table";
        const std::string text = r.out.substr(table);
        for (city::ExitCode code : {city::ExitCode::Ok, city::ExitCode::Usage, city::ExitCode::Input,
                                    city::ExitCode::NoInput, city::ExitCode::Runtime, city::ExitCode::Output}) {
            std::string number(1, ' '); // built piecewise: GCC 12 warns (-Wrestrict) on " " + to_string(...)
            number += std::to_string(int(code));
            number += ' ';
            EXPECT_NE(text.find(number), std::string::npos)
                << program << " --help does not document exit code " << int(code) << ":\n" << text;
        }
    }
}

// More than 2^24 segments cannot be made from a small file; the count checks are tested on a city whose
// manifest claims 2^24 + 1 (no texture that large is allocated).
TEST(CatalogueSynthetic, MoreThan2To24SegmentsRefused) {
    city::BakedCity city;
    city.manifest.grid = {0, 0, 1, 1, 1};
    city.manifest.segmentCount = (uint64_t(1) << 24) + 1;
    try {
        city::validateBakedCity(city, "synthetic");
        FAIL() << "accepted 2^24 + 1 segments";
    } catch (const city::Error& e) {
        EXPECT_EQ(e.code(), city::ExitCode::Input);
        EXPECT_NE(std::string(e.what()).find("segments"), std::string::npos) << e.what();
    }
    try {
        city::writeBakedCity(city, kScratch / "synthetic-out", city::TextureFileFormat::Binary);
        FAIL() << "wrote 2^24 + 1 segments";
    } catch (const city::Error& e) {
        EXPECT_NE(std::string(e.what()).find("segments"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(kScratch / "synthetic-out"));
}

} // namespace
