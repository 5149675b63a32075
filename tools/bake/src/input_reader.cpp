// readInput (pick a reader by extension) and the shared text scanner of the readers.
#include "city/input_readers.h"

#include "input_text_scanner.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string_view>

namespace city {

namespace input_detail {

std::string readWholeFile(const std::filesystem::path& file) {
    const std::string name = file.string();
    std::error_code ec;
    if (std::filesystem::is_directory(file, ec)) throw Error(ExitCode::NoInput, name + ": " + std::strerror(EISDIR));
    errno = 0;
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(name.c_str(), "rb"), &std::fclose);
    if (!f) throw Error(ExitCode::NoInput, name + ": " + std::strerror(errno ? errno : ENOENT));
    std::string data;
    char chunk[1 << 16];
    if (std::fseek(f.get(), 0, SEEK_END) == 0) {
        long size = std::ftell(f.get());
        if (size > 0) data.reserve(std::size_t(size));
        std::rewind(f.get());
    }
    for (;;) {
        std::size_t n = std::fread(chunk, 1, sizeof chunk, f.get());
        data.append(chunk, n);
        if (n < sizeof chunk) break;
    }
    if (std::ferror(f.get())) throw Error(ExitCode::NoInput, name + ": " + std::strerror(errno ? errno : EIO));
    return data;
}

std::string_view LineScanner::nextPhysicalLine() {
    const char* base = buffer_.data();
    std::size_t end = next_;
    const std::size_t size = buffer_.size();
    ++physicalLine_;
    // One pass finds the line end and rejects control bytes (binary junk) with their column.
    while (end < size) {
        unsigned char c = static_cast<unsigned char>(base[end]);
        if (c == '\n') break;
        if (c < 0x20 && c != '\t' && c != '\r') {
            char hex[8];
            std::snprintf(hex, sizeof hex, "0x%02X", unsigned(c));
            throwInputError(file_, physicalLine_,
                            std::string("binary data: control byte ") + hex + " (column " + std::to_string(end - next_ + 1) +
                                "); not a text file?");
        }
        ++end;
    }
    std::string_view line = buffer_.substr(next_, end - next_);
    next_ = end + 1;
    return line;
}

namespace {

// A line ending in a backslash (before an optional CR): it continues on the next line.
bool continues(std::string_view line) {
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    return !line.empty() && line.back() == '\\';
}

} // namespace

bool LineScanner::nextLine() {
    if (next_ >= buffer_.size()) return false;
    std::string_view piece = nextPhysicalLine();
    lineNumber_ = physicalLine_;
    if (continuations_ && continues(piece)) {
        joined_.clear();
        while (continues(piece)) {
            if (piece.back() == '\r') piece.remove_suffix(1);
            piece.remove_suffix(1);
            joined_.append(piece);
            joined_.push_back(' ');
            piece = next_ < buffer_.size() ? nextPhysicalLine() : std::string_view();
        }
        joined_.append(piece);
        line_ = joined_;
    } else {
        line_ = piece;
    }
    pos_ = 0;
    return true;
}

std::string_view LineScanner::rest() {
    skipBlanks();
    std::string_view r = line_.substr(pos_);
    std::size_t hash = r.find('#');
    if (hash != std::string_view::npos) r = r.substr(0, hash);
    while (!r.empty() && (r.back() == ' ' || r.back() == '\t' || r.back() == '\r')) r.remove_suffix(1);
    pos_ = line_.size();
    return r;
}

void LineScanner::failToken(std::string_view token, const std::string& what) const {
    // Keep messages one line and short even for junk tokens.
    std::string shown(token.substr(0, 40));
    for (char& c : shown)
        if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7F) c = '?';
    if (token.size() > 40) shown += "...";
    throwInputError(file_, lineNumber_, what + " '" + shown + "' (column " + std::to_string(column(token)) + ")");
}

} // namespace input_detail

InputFormat inputFormatOf(const std::filesystem::path& file) {
    std::string name = file.filename().string();
    std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    auto endsWith = [&](std::string_view tail) {
        return name.size() >= tail.size() && name.compare(name.size() - tail.size(), tail.size(), tail) == 0;
    };
    if (endsWith(".obj")) return InputFormat::Obj;
    if (endsWith(".bcn") || endsWith(".txt")) return InputFormat::Barcelona;
    if (endsWith(".jsonl")) return InputFormat::CityJsonSeq;
    if (endsWith(".json")) return InputFormat::CityJson;
    if (endsWith(".gml") || endsWith(".citygml")) return InputFormat::CityGml;
    return InputFormat::Unknown;
}

InputScene readInput(const std::filesystem::path& file) { return readInput(file, ObjReadOptions{}); }

InputScene readInput(const std::filesystem::path& file, const ObjReadOptions& objOptions, ObjReadReport* objReport) {
    InputReadOptions options;
    options.obj = objOptions;
    InputReadReport report;
    InputScene scene = readInput(file, options, report);
    if (objReport) *objReport = report.obj;
    return scene;
}

InputScene readInput(const std::filesystem::path& file, const InputReadOptions& options, InputReadReport& report) {
    report = InputReadReport{};
    report.format = inputFormatOf(file);
    switch (report.format) {
    case InputFormat::Obj: return readObj(file, report.obj, options.obj);
    case InputFormat::Barcelona: return readBarcelona(file);
    case InputFormat::CityJson: return readCityJson(file, options.cityModel, report.cityModel);
    case InputFormat::CityJsonSeq: return readCityJsonSeq(file, options.cityModel, report.cityModel);
    case InputFormat::CityGml: return readCityGml(file, options.cityModel, report.cityModel);
    case InputFormat::Unknown: break;
    }
    std::error_code ec;
    if (!std::filesystem::exists(file, ec)) throw Error(ExitCode::NoInput, file.string() + ": " + std::strerror(ENOENT));
    throw Error(ExitCode::Input, file.string() + ": unknown input format '" + file.extension().string() +
                                     "' (expected .obj (Wavefront OBJ), .bcn or .txt (Barcelona-style), .json or .city.json "
                                     "(CityJSON), .city.jsonl (CityJSONSeq), .gml or .citygml (CityGML))");
}

} // namespace city
