#include "acsroute/io/key_spec.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace acsroute {

const KeySpec& SectionSpec::operator[](std::string_view name) const {
  for (const KeySpec& k : keys)
    if (k.name == name) return k;
  throw std::logic_error(fmt::format("the key table of '{}' declares no key '{}'",
                                     path.empty() ? "(top level)" : path, name));
}

const Variant& SectionSpec::VariantFor(std::string_view value) const {
  for (const Variant& v : variants)
    if (v.value == value) return v;
  throw std::logic_error(fmt::format("the key table of '{}' declares no variant \"{}\": \"{}\"",
                                     path, discriminator, value));
}

std::vector<std::string> SectionSpec::Names() const {
  std::vector<std::string> names;
  names.reserve(keys.size());
  for (const KeySpec& k : keys) names.push_back(k.name);
  return names;
}

std::vector<std::string> SectionSpec::VariantValues() const {
  std::vector<std::string> values;
  for (const Variant& v : variants) values.push_back(v.value);
  return values;
}

}  // namespace acsroute
