// Private to the input readers: whole-file loading and a strict line/token scanner over a memory buffer.
// Tokens are parsed with std::from_chars (no locale, no iostream); every failure names file:line:column.
#pragma once

#include "city/error.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace city::input_detail {

// Largest coordinate magnitude accepted (metres). Anything beyond is certainly a broken file, and it keeps
// later double arithmetic (cell indices, origins) far from overflow.
inline constexpr double kMaxCoordinate = 1e9;

// Reads the whole file. Missing or unreadable: Error(NoInput, "<file>: <strerror>").
std::string readWholeFile(const std::filesystem::path& file);

// One line of the buffer, split into whitespace-separated tokens on demand. `#` starts a comment that
// runs to the end of the line. Control bytes other than tab and CR are rejected (binary junk).
class LineScanner {
public:
    LineScanner(const std::string& fileName, std::string_view buffer) : file_(fileName), buffer_(buffer) {}

    // Lines ending in `\` continue on the next line (OBJ); the joined line reports its first line's number.
    void allowLineContinuations() { continuations_ = true; }

    // Advances to the next line; false at the end of the buffer.
    bool nextLine();
    std::size_t lineNumber() const { return lineNumber_; }

    // Next token of the current line; empty at the end of the line (or at a comment).
    std::string_view nextToken();
    bool atEndOfLine();          // no more tokens on this line
    std::size_t column(std::string_view token) const { return std::size_t(token.data() - line_.data()) + 1; }
    std::string_view rest();     // the remainder of the line after the current position, trimmed, comment removed

    // Error at the current line: "file:line: what".
    [[noreturn]] void fail(const std::string& what) const { throwInputError(file_, lineNumber_, what); }
    // Error about one token: "file:line: what 'token' (column c)".
    [[noreturn]] void failToken(std::string_view token, const std::string& what) const;

    // Parses a finite double with |x| <= kMaxCoordinate; `what` names the field in messages.
    double parseCoordinate(std::string_view token, const char* what) const;
    // Parses a decimal integer in [lo, hi].
    int64_t parseInteger(std::string_view token, int64_t lo, int64_t hi, const char* what) const;

    const std::string& fileName() const { return file_; }

private:
    void skipBlanks();
    std::string_view nextPhysicalLine(); // the next line of the buffer, control bytes rejected

    const std::string& file_;
    std::string_view buffer_;
    std::size_t next_ = 0;       // start of the next line in buffer_
    std::string_view line_;      // current line without its terminator
    std::size_t pos_ = 0;        // scan position in line_
    std::size_t lineNumber_ = 0;     // line the current (possibly joined) line starts on
    std::size_t physicalLine_ = 0;   // lines of the buffer consumed
    bool continuations_ = false;
    std::string joined_;             // a line joined from continuation lines
};

inline void LineScanner::skipBlanks() {
    while (pos_ < line_.size() && (line_[pos_] == ' ' || line_[pos_] == '\t' || line_[pos_] == '\r')) ++pos_;
}

inline std::string_view LineScanner::nextToken() {
    skipBlanks();
    if (pos_ >= line_.size() || line_[pos_] == '#') {
        pos_ = line_.size();
        return {};
    }
    std::size_t start = pos_;
    while (pos_ < line_.size()) {
        char c = line_[pos_];
        if (c == ' ' || c == '\t' || c == '\r' || c == '#') break;
        ++pos_;
    }
    return line_.substr(start, pos_ - start);
}

inline bool LineScanner::atEndOfLine() {
    skipBlanks();
    return pos_ >= line_.size() || line_[pos_] == '#';
}

inline double LineScanner::parseCoordinate(std::string_view token, const char* what) const {
    const char* first = token.data();
    const char* last = first + token.size();
    if (first != last && *first == '+') ++first; // from_chars rejects a leading '+', OBJ exporters write it
    double value = 0;
    auto [ptr, ec] = std::from_chars(first, last, value, std::chars_format::general);
    if (ec == std::errc::result_out_of_range) failToken(token, std::string(what) + " out of range");
    if (ec != std::errc() || ptr != last) failToken(token, std::string("unparsable ") + what);
    if (!std::isfinite(value)) failToken(token, std::string(what) + " is not a finite number");
    if (std::fabs(value) > kMaxCoordinate) failToken(token, std::string(what) + " out of range (|value| > 1e9)");
    return value;
}

inline int64_t LineScanner::parseInteger(std::string_view token, int64_t lo, int64_t hi, const char* what) const {
    const char* first = token.data();
    const char* last = first + token.size();
    if (first != last && *first == '+') ++first;
    int64_t value = 0;
    auto [ptr, ec] = std::from_chars(first, last, value, 10);
    if (ec == std::errc::result_out_of_range) failToken(token, std::string(what) + " out of range");
    if (ec != std::errc() || ptr != last) failToken(token, std::string("unparsable ") + what);
    if (value < lo || value > hi)
        failToken(token, std::string(what) + " out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return value;
}

} // namespace city::input_detail
