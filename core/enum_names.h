// Names of a closed set of choices, in one table beside each enum (yocto-gl's
// `trace_sampler_names`), used for parsing (the CLI, scene cards), printing (JSON, reports) and
// the CLI's list of allowed values:
//
//     enum class irradiance_source { sh9, map, exact };
//     inline constexpr std::array irradiance_source_names = {"sh9", "map", "exact"};
//     template <> inline constexpr auto& enum_names<irradiance_source> = irradiance_source_names;
//
// then `to_string(irradiance_source::map)` is "map" and `parse_enum<irradiance_source>("map",
// "--irradiance")` is irradiance_source::map, or an iblab::error that names the option and lists
// the names. The enum's values must be 0, 1, 2 ... in the order of the table.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "core/error.h"

namespace iblab {

/// Specialized beside each enum: its names, in the order of its values.
template <typename E>
inline constexpr std::array<const char*, 0> enum_names{};

template <typename E>
concept named_enum = std::is_enum_v<E> &&(std::size(enum_names<E>) > 0);

template <named_enum E>
std::string to_string(E value) {
    auto index = static_cast<size_t>(value);
    return index < std::size(enum_names<E>) ? enum_names<E>[index] : "?";
}

/// Every name of the enum, in order (for CLI11's IsMember and help texts).
template <named_enum E>
std::vector<std::string> enum_name_list() {
    return {std::begin(enum_names<E>), std::end(enum_names<E>)};
}

/// "a, b or c": the names for a message.
template <named_enum E>
std::string enum_name_text() {
    std::string text;
    const size_t n = std::size(enum_names<E>);
    for (size_t i = 0; i < n; ++i)
        text += (i == 0 ? "" : i + 1 == n ? " or " : ", ") + std::string(enum_names<E>[i]);
    return text;
}

/// The value named `name`; throws iblab::error naming `what` (an option or a file) otherwise.
template <named_enum E>
E parse_enum(std::string_view name, const std::string& what) {
    for (size_t i = 0; i < std::size(enum_names<E>); ++i)
        if (name == enum_names<E>[i]) return static_cast<E>(i);
    throw error(what, "unknown value '" + std::string(name) + "' (expected " + enum_name_text<E>() + ")");
}

/// The comma-separated items of a list ("a,b,c"); an empty list has none.
inline std::vector<std::string> split_list(std::string_view list) {
    std::vector<std::string> items;
    for (size_t start = 0; !list.empty();) {
        size_t comma = list.find(',', start);
        items.emplace_back(list.substr(start, comma == std::string_view::npos ? comma : comma - start));
        if (comma == std::string_view::npos) break;
        start = comma + 1;
    }
    return items;
}

/// A comma-separated list of names, each given once; throws iblab::error naming `what` otherwise.
template <named_enum E>
std::vector<E> parse_enum_list(std::string_view list, const std::string& what) {
    std::vector<E> values;
    for (const std::string& name : split_list(list)) {
        E value = parse_enum<E>(name, what);
        for (E earlier : values)
            if (earlier == value) throw error(what, "'" + name + "' is given twice");
        values.push_back(value);
    }
    return values;
}

}  // namespace iblab
