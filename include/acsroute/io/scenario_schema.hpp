#pragma once
/// @file scenario_schema.hpp
/// The JSON Schema (draft-07) of the scenario format, generated from the key tables the loader
/// validates with (scenario_keys.hpp), for editors and other tools (`acsroute schema`,
/// docs/schema.md). Layer: io.

#include <nlohmann/json.hpp>
#include <string>

#include "acsroute/io/key_spec.hpp"

namespace acsroute {

/// The JSON Schema dialect of ScenarioSchema (draft-07: fully supported by Debian 12's
/// python3-jsonschema 4.10 and by the editors' JSON language servers).
inline constexpr const char* kJsonSchemaDialect = "http://json-schema.org/draft-07/schema#";
/// The schema's "$id".
inline constexpr const char* kScenarioSchemaId = "urn:acsroute:scenario";

/// The schema of one section (and its nested sections): "type": "object", its "properties"
/// from the keys' types, ranges ("minimum", "exclusiveMinimum", ...: the range as the user
/// writes it, degrees for keys ending `_deg`), defaults and choices, "required",
/// "additionalProperties": false (the loader rejects unknown keys), and in "allOf" each variant
/// as "if" the discriminator's "const" "then" the other variants' keys refused, and the rules
/// between keys ("oneOf" of required sets, "not", "dependencies"). Keys in a stable order.
nlohmann::ordered_json SectionSchema(const SectionSpec& spec);

/// The schema of a scenario file: SectionSchema of the top level with "$schema", "$id",
/// "title", and the keys that apply only to a dated (or undated) scenario refused on the other
/// side of "if": {"required": ["epoch_utc"]}. The rules only the loader checks are listed in
/// the descriptions.
nlohmann::ordered_json ScenarioSchema();

/// ScenarioSchema() as `acsroute schema` prints it: indented by 2, ending in a newline.
std::string ScenarioSchemaText();

}  // namespace acsroute
