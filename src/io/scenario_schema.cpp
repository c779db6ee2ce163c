// The JSON Schema of the scenario format, generated from the key tables (scenario_keys.cpp).
#include "acsroute/io/scenario_schema.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

#include "acsroute/io/scenario_keys.hpp"

namespace acsroute {

using ojson = nlohmann::ordered_json;

namespace {

// "minimum", "exclusiveMinimum", "maximum", "exclusiveMaximum" of a range (draft-07: the
// exclusive bounds are numbers).
void AddRange(ojson& schema, const Range& range) {
  if (std::isfinite(range.lo)) schema[range.lo_closed ? "minimum" : "exclusiveMinimum"] = range.lo;
  if (std::isfinite(range.hi)) schema[range.hi_closed ? "maximum" : "exclusiveMaximum"] = range.hi;
}

ojson NumberSchema(const Range& range, const char* type = "number") {
  ojson s = {{"type", type}};
  AddRange(s, range);
  return s;
}

ojson FixedArray(ojson items, std::size_t n) {
  return {{"type", "array"}, {"items", std::move(items)}, {"minItems", n}, {"maxItems", n}};
}

ojson LatLonSchema() {
  ojson lat = NumberSchema(kLatitudeDegRange);
  lat["description"] = "latitude [deg]";
  ojson lon = NumberSchema(kLongitudeDegRange);
  lon["description"] = "longitude [deg]";
  return {{"type", "array"},
          {"items", ojson::array({lat, lon})},
          {"additionalItems", false},
          {"minItems", 2},
          {"maxItems", 2}};
}

// The text strtod reads as a finite number (an OMM value written as a string).
constexpr const char* kNumericStringPattern =
    "^\\s*[+-]?([0-9]+\\.?[0-9]*|\\.[0-9]+)([eE][+-]?[0-9]+)?$";

std::string KeyDescription(const KeySpec& k) {
  std::string d = k.description;
  if (k.dating == Dating::kDatedOnly) d += "; dated scenarios only (with epoch_utc)";
  if (k.dating == Dating::kUndatedOnly) d += "; undated scenarios only (without epoch_utc)";
  if (!k.loader_only.empty()) d += fmt::format(" (checked by the loader only: {})", k.loader_only);
  return d;
}

ojson KeySchema(const KeySpec& k) {
  ojson s;
  s["description"] = KeyDescription(k);
  switch (k.type) {
    case KeyType::kNumber:
      s.update(NumberSchema(k.range));
      break;
    case KeyType::kWholeNumber:
      s.update(NumberSchema(k.range, "integer"));
      break;
    case KeyType::kBoolean:
      s["type"] = "boolean";
      break;
    case KeyType::kString:
      s["type"] = "string";
      if (k.size == 1) s["minLength"] = 1;
      if (!k.pattern.empty() && k.choices.empty()) s["pattern"] = k.pattern;
      if (!k.pattern.empty() && !k.choices.empty())
        s["anyOf"] = ojson::array({{{"pattern", k.pattern}}, {{"enum", k.choices}}});
      break;
    case KeyType::kChoice:
      s["type"] = "string";
      s["enum"] = k.choices;
      break;
    case KeyType::kObject:
      s.update(SectionSchema(*k.section));  // the section's own description, with its rules
      break;
    case KeyType::kNumbers:
      if (k.size > 0)
        s.update(FixedArray(NumberSchema(k.range), k.size));
      else
        s.update(ojson{{"type", "array"}, {"items", NumberSchema(k.range)}});
      break;
    case KeyType::kMatrix3:
      s.update(FixedArray(FixedArray(NumberSchema(k.range), 3), 3));
      break;
    case KeyType::kLatLon:
      s.update(LatLonSchema());
      break;
    case KeyType::kLatLonList:
      s.update(ojson{{"type", "array"}, {"items", LatLonSchema()}, {"minItems", k.size}});
      break;
    case KeyType::kDirections:
      s.update(ojson{{"type", "array"},
                     {"items", FixedArray(NumberSchema(Range::Any()), 3)},
                     {"minItems", 1},
                     {"maxItems", k.size}});
      break;
    case KeyType::kNumberOrString: {
      ojson as_string = {{"type", "string"}, {"pattern", kNumericStringPattern}};
      s["anyOf"] = ojson::array({NumberSchema(k.range), as_string});
      s["description"] = s["description"].get<std::string>() +
                         " (a numeric string's range is checked by the loader only)";
      break;
    }
    case KeyType::kAnything:
      break;
  }
  if (!k.default_value.is_null()) s["default"] = ojson::parse(k.default_value.dump());
  return s;
}

// The condition "b is given and not false" of kRequiredUnless and kForbiddenWith.
ojson GivenAndNotFalse(const std::string& b) {
  return {{"required", ojson::array({b})}, {"properties", {{b, {{"not", {{"const", false}}}}}}}};
}

ojson RuleSchema(const KeyRule& r) {
  switch (r.kind) {
    case KeyRule::kExactlyOne:
      return {{"oneOf", ojson::array({{{"required", ojson::array({r.a})}},
                                      {{"required", ojson::array({r.b})}}})}};
    case KeyRule::kAtMostOne:
      return {{"not", {{"required", ojson::array({r.a, r.b})}}}};
    case KeyRule::kOnlyWith:
      return {{"dependencies", {{r.a, ojson::array({r.b})}}}};
    case KeyRule::kRequiredUnless:
      return {
          {"anyOf", ojson::array({{{"required", ojson::array({r.a})}}, GivenAndNotFalse(r.b)})}};
    case KeyRule::kForbiddenWith: {
      ojson both = GivenAndNotFalse(r.b);
      both["required"] = ojson::array({r.a, r.b});
      return {{"not", both}};
    }
  }
  throw std::logic_error("unknown KeyRule kind");
}

std::string RuleText(const KeyRule& r) {
  switch (r.kind) {
    case KeyRule::kExactlyOne:
      return fmt::format("exactly one of {} and {}", r.a, r.b);
    case KeyRule::kAtMostOne:
      return fmt::format("at most one of {} and {}", r.a, r.b);
    case KeyRule::kOnlyWith:
      return fmt::format("{} only with {}", r.a, r.b);
    case KeyRule::kRequiredUnless:
      return fmt::format("{} is required unless {} is given", r.a, r.b);
    case KeyRule::kForbiddenWith:
      return fmt::format("{} is refused with {}", r.a, r.b);
  }
  return "";
}

// The variant's "then": the keys of the other variants refused, its required keys and rules.
ojson VariantThen(const SectionSpec& spec, const Variant& v) {
  ojson then = ojson::object();
  ojson refused = ojson::object();
  for (const KeySpec& k : spec.keys)
    if (std::find(v.keys.begin(), v.keys.end(), k.name) == v.keys.end()) refused[k.name] = false;
  if (!refused.empty()) then["properties"] = refused;
  if (!v.required.empty()) then["required"] = v.required;
  ojson rules = ojson::array();
  for (const KeyRule& r : spec.rules)
    if (r.variant == v.value) rules.push_back(RuleSchema(r));
  if (!rules.empty()) then["allOf"] = rules;
  return then;
}

// The keys (and variants) of `spec` and its nested sections that a scenario of the other kind
// refuses: `dated` true gives what a dated scenario refuses (kUndatedOnly), false what an
// undated one refuses. An object schema of "properties", or null if nothing is refused.
ojson RefusedByDating(const SectionSpec& spec, bool dated) {
  const Dating refused = dated ? Dating::kUndatedOnly : Dating::kDatedOnly;
  ojson props = ojson::object();
  for (const KeySpec& k : spec.keys) {
    if (k.dating == refused) {
      props[k.name] = false;
    } else if (k.type == KeyType::kObject) {
      ojson inner = RefusedByDating(*k.section, dated);
      if (!inner.is_null()) props[k.name] = std::move(inner);
    }
  }
  std::vector<std::string> variants;
  for (const Variant& v : spec.variants)
    if (v.dating == refused) variants.push_back(v.value);
  if (!variants.empty()) props[spec.discriminator] = {{"not", {{"enum", variants}}}};
  if (props.empty()) return nullptr;
  return {{"properties", props}};
}

}  // namespace

ojson SectionSchema(const SectionSpec& spec) {
  ojson s;
  std::string description = spec.description;
  for (const KeyRule& r : spec.rules)
    if (r.kind == KeyRule::kAtMostOne && r.variant.empty())
      description += fmt::format("; {}", RuleText(r));
  if (!spec.loader_only.empty()) {
    description += ". Checked by the loader only: ";
    for (std::size_t i = 0; i < spec.loader_only.size(); ++i)
      description += (i ? "; " : "") + spec.loader_only[i];
  }
  s["description"] = description;
  s["type"] = "object";
  ojson props = ojson::object();
  for (const KeySpec& k : spec.keys) props[k.name] = KeySchema(k);
  s["properties"] = props;
  std::vector<std::string> required;
  for (const KeySpec& k : spec.keys)
    if (k.required) required.push_back(k.name);
  if (!required.empty()) s["required"] = required;
  s["additionalProperties"] = false;

  ojson all = ojson::array();
  for (const Variant& v : spec.variants) {
    ojson when = {{"properties", {{spec.discriminator, {{"const", v.value}}}}}};
    // The default variant also holds when the discriminator is absent.
    if (v.value != spec.default_variant) when["required"] = ojson::array({spec.discriminator});
    all.push_back({{"if", when}, {"then", VariantThen(spec, v)}});
  }
  for (const KeyRule& r : spec.rules)
    if (r.variant.empty()) all.push_back(RuleSchema(r));
  if (!all.empty()) s["allOf"] = all;
  return s;
}

ojson ScenarioSchema() {
  const SectionSpec& top = ScenarioTopKeys();
  ojson s;
  s["$schema"] = kJsonSchemaDialect;
  s["$id"] = kScenarioSchemaId;
  s["title"] = "acsroute scenario";
  std::string description =
      "A scenario file of acsroute (docs/scenario-format.md), generated by `acsroute schema` "
      "from the key tables the loader validates with. Keys carry their unit in the name; "
      "angles are in degrees (keys ending _deg). Checked by the loader only:";
  for (const std::string& rule : ScenarioLoaderOnlyRules()) description += " " + rule + ";";
  description +=
      " and the rules named 'checked by the loader only' in the keys' descriptions. "
      "`acsroute check FILE` applies them all.";
  ojson body = SectionSchema(top);
  body["description"] = description;
  s.update(body);
  // Keys of dated scenarios refused without "epoch_utc", and those of undated ones with it.
  ojson dating = {{"if", {{"required", ojson::array({"epoch_utc"})}}}};
  if (ojson then = RefusedByDating(top, true); !then.is_null()) dating["then"] = then;
  if (ojson otherwise = RefusedByDating(top, false); !otherwise.is_null())
    dating["else"] = otherwise;
  if (!s.contains("allOf")) s["allOf"] = ojson::array();
  s["allOf"].push_back(dating);
  return s;
}

std::string ScenarioSchemaText() { return ScenarioSchema().dump(2) + "\n"; }

}  // namespace acsroute
