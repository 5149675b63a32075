// Private to the city-model readers: the attributes of buildings.json as the inputs write them in text.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace city::input_detail {

// A year of construction written as text ("1932"): digits only, fewer than 10 of them; else none.
inline std::optional<int64_t> yearFromText(std::string_view text) {
    if (text.empty() || text.size() >= 10 || text.find_first_not_of("0123456789") != std::string_view::npos)
        return std::nullopt;
    return std::stoll(std::string(text));
}

} // namespace city::input_detail
