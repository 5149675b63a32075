#include "city/error.h"

namespace city {

std::string where(const std::string& file, std::size_t line) {
    return line > 0 ? file + ":" + std::to_string(line) : file;
}

void throwInputError(const std::string& file, std::size_t line, const std::string& what) {
    throw Error(ExitCode::Input, where(file, line) + ": " + what);
}

} // namespace city
