#pragma once
/// @file key_spec.hpp
/// Declarations of the keys of a JSON input section: for each key its name (with the unit in
/// it), JSON type, range, default, choices and a one-line description; for each section its
/// keys, variants (keys allowed per value of a discriminator such as "type") and the rules
/// between keys. One declaration serves twice: the loader's Section accessors take their key
/// names, ranges, defaults and choices from it (json_reader.hpp), and the schema generator
/// (scenario_schema.hpp) walks the same tables, so that the JSON Schema cannot drift from what
/// the loader checks. Layer: io.

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "acsroute/math/range.hpp"

namespace acsroute {

struct SectionSpec;

/// The JSON type of a key's value, as the loader reads it.
enum class KeyType {
  kNumber,       ///< a finite number in `range` (keys ending `_deg`: the range in degrees)
  kWholeNumber,  ///< a finite number in `range` with no fractional part
  kBoolean,      ///< true or false
  kString,       ///< a string: non-empty if `size` is 1, matching `pattern` or one of `choices`
  kChoice,       ///< one of `choices`
  kObject,       ///< a nested section, `section`
  kNumbers,      ///< an array of `size` finite numbers (any count when `size` is 0)
  kMatrix3,      ///< three rows of three finite numbers
  kLatLon,       ///< [latitude, longitude] in degrees, latitude in [-90, 90], longitude [-180, 180]
  kLatLonList,   ///< an array of at least `size` kLatLon points
  kDirections,   ///< an array of 1 to `size` directions [x, y, z]
  kNumberOrString,  ///< a number in `range`, or a string holding one (CCSDS OMM values)
  kAnything         ///< any JSON value, accepted and not read (an OMM's informative keys)
};

/// The ranges of the two coordinates of a KeyType::kLatLon point [deg].
inline constexpr Range kLatitudeDegRange = Range::Closed(-90, 90);
inline constexpr Range kLongitudeDegRange = Range::Closed(-180, 180);

/// Whether a key (or a variant) applies in any scenario, only in a dated one (with
/// "epoch_utc") or only in an undated one.
enum class Dating { kAny, kDatedOnly, kUndatedOnly };

/// One key of a section.
struct KeySpec {
  /// Not an aggregate: a braced list such as {"a", "b"} must not convert to a KeySpec.
  KeySpec() = default;
  std::string name;  ///< the JSON key, unit in the name ("focal_length_m")
  KeyType type = KeyType::kNumber;
  std::string description;     ///< one line, with the unit in words
  Range range = Range::Any();  ///< numbers (and the elements of kNumbers), as the user writes them
  nlohmann::json default_value;  ///< the value used when the key is absent; null: none or computed
  bool required = false;         ///< required in every variant that allows the key
  std::vector<std::string> choices;  ///< kChoice; kString with a pattern: literals also accepted
  std::string pattern;               ///< kString: an ECMA-262 regular expression the text matches
  /// kNumbers: the count (0: any); kLatLonList: the least count; kDirections: the largest
  /// count; kString: 1 for a non-empty string.
  std::size_t size = 0;
  const SectionSpec* section = nullptr;  ///< kObject: the nested section
  Dating dating = Dating::kAny;
  /// What the loader checks beyond the declared type and range (a bound given by another key,
  /// a property of the whole value); shown in the schema's description as loader-only.
  std::string loader_only;
};

/// The keys allowed when the section's discriminator has the value `value`.
struct Variant {
  std::string value;
  std::vector<std::string> keys;  ///< in the order the loader lists them in messages
  Dating dating = Dating::kAny;
  std::vector<std::string> required;  ///< keys required in this variant (besides KeySpec::required)
};

/// A rule between two keys of one section (of one variant when `variant` is not empty).
struct KeyRule {
  enum Kind {
    kExactlyOne,      ///< exactly one of a and b
    kAtMostOne,       ///< not both a and b
    kOnlyWith,        ///< a only together with b
    kRequiredUnless,  ///< a is required unless b is given (and not false)
    kForbiddenWith    ///< a is refused when b is given (and not false)
  };
  Kind kind;
  std::string a, b;
  std::string variant;  ///< the discriminator value it applies to; empty: every variant
};

/// One JSON object of an input format: its keys (the union over its variants, in the order the
/// loader's "valid keys" lists give them), its variants and its rules.
struct SectionSpec {
  /// Not an aggregate: a braced key list passed to Section::AllowOnly must not convert to one.
  SectionSpec() = default;
  std::string path;         ///< JSON path for messages and the schema ("satellite.camera")
  std::string description;  ///< one line
  std::vector<KeySpec> keys;
  std::string discriminator;    ///< key whose value selects the variant; empty: no variants
  std::string default_variant;  ///< the variant when the discriminator is absent; empty: required
  std::vector<Variant> variants;
  std::vector<KeyRule> rules;
  /// Rules of this section the loader checks and a JSON Schema cannot express (one sentence
  /// each), documented in the schema's description and in docs/schema.md.
  std::vector<std::string> loader_only;

  /// The key `name`. Throws std::logic_error if the section declares no such key (a loader
  /// reading a key it does not declare is a programming error, caught by the first test).
  const KeySpec& operator[](std::string_view name) const;
  /// The variant for discriminator value `value`; std::logic_error if not declared.
  const Variant& VariantFor(std::string_view value) const;
  /// The names of all keys, in declaration order (the loader's AllowOnly list).
  std::vector<std::string> Names() const;
  /// The discriminator's choices: the variants' values in declaration order.
  std::vector<std::string> VariantValues() const;
};

}  // namespace acsroute
