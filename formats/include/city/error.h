// Errors with context, shared by every library. Libraries throw city::Error; only mains print and exit.
#pragma once

#include <stdexcept>
#include <string>

namespace city {

// Exit codes, documented in --help and the README (sysexits.h values where one fits).
enum class ExitCode : int {
    Ok = 0,
    Usage = 64,   // bad command line
    Input = 65,   // the input file (or baked folder) is malformed or unusable
    NoInput = 66, // an input file or folder is missing or unreadable
    Runtime = 70, // internal or GPU/driver failure (no GL 4.5, shader compile error, ...)
    Output = 73,  // output cannot be created or written (missing folder, disk full)
};

class Error : public std::runtime_error {
public:
    Error(ExitCode code, const std::string& message) : std::runtime_error(message), code_(code) {}
    ExitCode code() const { return code_; }

private:
    ExitCode code_;
};

// "file:line: what" — the one-line message format for errors in input files.
std::string where(const std::string& file, std::size_t line);

[[noreturn]] void throwInputError(const std::string& file, std::size_t line, const std::string& what);

} // namespace city
