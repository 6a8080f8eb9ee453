// The bounds of every glTF field iblab reads, as one table (the glTF 2.0 JSON schema's minimum,
// exclusiveMinimum, maximum, enums, array lengths and index ranges, and the extensions' schemas),
// and the spec's "must" rules that tie fields together (the node hierarchy, accessor formats and
// alignment), checked on the glTF's JSON before tinygltf reads it.
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace iblab {

/// The JSON type a field must have; an integer is a number without a fractional part (glTF
/// allows 4.0 for 4).
enum class json_type { integer, number, boolean, string, array, object };

/// A glTF "must" refuses the file; a "should" warns and goes on.
enum class rule_level { must, should };

/// A value an enum allows, with its name for the message (`5126 (FLOAT)`).
struct enum_value {
    nlohmann::json value;
    const char* name = nullptr;
};

/// One accessor layout a mesh attribute or the indices may use.
struct accessor_format {
    const char* type;    // "VEC3"
    int component_type;  // 5126
    bool normalized;
};

/// One row: a field (a path pattern: `[*]` any array element, `.*` any object member), its type
/// and its bounds. A field that is absent is not checked, unless it is required. Every bound that
/// is set must hold; `one_of` with a range means either (KHR_materials_ior: 0, or at least 1).
struct gltf_rule {
    const char* path;  // "cameras[*].perspective.yfov"
    json_type type;
    rule_level level = rule_level::must;
    bool required = false;  // must be present wherever its parent is
    std::optional<double> minimum = {}, exclusive_minimum = {}, maximum = {}, exclusive_maximum = {},
                          multiple_of = {};
    std::vector<enum_value> one_of = {};
    std::optional<size_t> min_items = {}, max_items = {};  // elements of an array, members of an object
    bool unique_items = false;
    const char* index_into = nullptr;  // "meshes": an index into that array (a path from the top)
    std::vector<accessor_format> accessor_formats = {};  // with index_into "accessors": the allowed ones
    const char* needs = nullptr;                         // a sibling that must be present with it
    const char* not_with = nullptr;                      // a sibling that must not be present with it
    bool unit_length = false;   // an array of numbers whose length (as a vector) is 1
    const char* why = nullptr;  // added to the message in parentheses: what the bound is for
};

/// The table, in the order it is checked (a field's container before the field, the objects an
/// index points at before the index).
const std::vector<gltf_rule>& gltf_rules();

/// The concrete JSON paths in `doc` that a rule's path pattern matches ("nodes[0].children[1]").
std::vector<std::string> gltf_fields(const nlohmann::json& doc, const std::string& pattern);

/// Checks a glTF's JSON (`file` names it in the messages) against the table, then against the
/// spec's rules that tie fields together: throws error(file, "<json path> = <value>: <bound>")
/// for the first violation, and warns for each broken "should".
void check_gltf_bounds(const std::string& file, const nlohmann::json& doc);

}  // namespace iblab
