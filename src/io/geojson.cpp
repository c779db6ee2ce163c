#include "acsroute/io/geojson.hpp"

#include <fmt/format.h>

#include <cmath>
#include <map>
#include <optional>
#include <string_view>

#include "acsroute/io/input_error.hpp"
#include "acsroute/io/scenario.hpp"
#include "acsroute/math/angles.hpp"

namespace acsroute {

using nlohmann::json;

namespace {

std::string Join(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}
std::string Index(const std::string& path, std::size_t i) { return fmt::format("{}[{}]", path, i); }

// A required member of an object already known to be an object.
const json& Member(const json& obj, std::string_view key, const std::string& file,
                   const std::string& path) {
  if (!obj.contains(key))
    throw InputError(file, path, fmt::format("member '{}' (required)", key), "nothing");
  return obj.at(key);
}

// The "type" member of a GeoJSON object at `path`.
std::string TypeOf(const json& obj, const std::string& file, const std::string& path) {
  if (!obj.is_object()) throw InputError(file, path, "a GeoJSON object", DescribeJsonValue(obj));
  const json& t = Member(obj, "type", file, path);
  if (!t.is_string()) throw InputError(file, Join(path, "type"), "a string", DescribeJsonValue(t));
  return t.get<std::string>();
}

// One position [longitude, latitude(, altitude)] in degrees (RFC 7946 sec. 3.1.1).
LatLon ReadPosition(const json& p, const std::string& file, const std::string& path) {
  const char* expected = "a position [longitude, latitude] or [longitude, latitude, altitude]";
  if (!p.is_array() || p.size() < 2 || p.size() > 3)
    throw InputError(file, path, expected, DescribeJsonValue(p));
  double v[3] = {0, 0, 0};
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p[i].is_number())
      throw InputError(file, Index(path, i), "a number", DescribeJsonValue(p[i]));
    v[i] = p[i].get<double>();
    if (!std::isfinite(v[i]))
      throw InputError(file, Index(path, i), "a finite number", fmt::format("{}", v[i]));
  }
  const double lon = v[0],
               lat = v[1];  // v[2], the altitude, is ignored: routes lie on the ellipsoid
  if (!(lon >= -180 && lon <= 180))
    throw InputError(file, Index(path, 0), "a longitude in [-180, 180]", fmt::format("{}", lon));
  if (!(lat >= -90 && lat <= 90)) {
    std::string found = fmt::format("{}", lat);
    if (std::abs(lon) <= 90) found += " (GeoJSON positions are [longitude, latitude])";
    throw InputError(file, Index(path, 1), "a latitude in [-90, 90]", found);
  }
  return {lat * kRadPerDeg, lon * kRadPerDeg};
}

// A LineString geometry object at `path`.
std::vector<LatLon> ReadLineString(const json& g, const std::string& file,
                                   const std::string& path) {
  if (g.is_null()) throw InputError(file, path, "a LineString geometry", "null");
  const std::string type = TypeOf(g, file, path);
  if (type != "LineString")
    throw InputError(file, Join(path, "type"), "\"LineString\"", fmt::format("\"{}\"", type));
  const std::string cpath = Join(path, "coordinates");
  const json& c = Member(g, "coordinates", file, path);
  if (!c.is_array()) throw InputError(file, cpath, "an array of positions", DescribeJsonValue(c));
  if (c.size() < 2)
    throw InputError(file, cpath, "at least 2 positions", fmt::format("{}", c.size()));
  std::vector<LatLon> out;
  out.reserve(c.size());
  for (std::size_t i = 0; i < c.size(); ++i)
    out.push_back(ReadPosition(c[i], file, Index(cpath, i)));
  return out;
}

// The features array of a FeatureCollection; checks that every element is a Feature.
const json& Features(const json& doc, const std::string& file) {
  const json& f = Member(doc, "features", file, "");
  if (!f.is_array())
    throw InputError(file, "features", "an array of Features", DescribeJsonValue(f));
  for (std::size_t i = 0; i < f.size(); ++i) {
    const std::string path = Index("features", i);
    const std::string type = TypeOf(f[i], file, path);
    if (type != "Feature")
      throw InputError(file, Join(path, "type"), "\"Feature\"", fmt::format("\"{}\"", type));
    Member(f[i], "geometry", file, path);
  }
  return f;
}

// True if a Feature's geometry is a LineString (other geometries are skipped in collections).
bool HasLineString(const json& feature) {
  const json& g = feature.at("geometry");
  return g.is_object() && g.contains("type") && g.at("type") == "LineString";
}

// An id member (string or number) as text, or nothing if absent.
std::optional<std::string> IdText(const json& obj, std::string_view key, const std::string& file,
                                  const std::string& path) {
  if (!obj.is_object() || !obj.contains(key)) return std::nullopt;
  const json& v = obj.at(key);
  const std::string p = Join(path, key);
  if (v.is_string()) {
    if (v.get<std::string>().empty())
      throw InputError(file, p, "a non-empty id", "an empty string");
    return v.get<std::string>();
  }
  if (v.is_number_integer()) return v.dump();
  if (v.is_number()) return fmt::format("{}", v.get<double>());
  throw InputError(file, p, "a string or a number", DescribeJsonValue(v));
}

}  // namespace

std::vector<LatLon> ParseGeoJsonLineString(const json& doc, const std::string& file) {
  const std::string type = TypeOf(doc, file, "");
  if (type == "LineString") return ReadLineString(doc, file, "");
  if (type == "Feature") return ReadLineString(Member(doc, "geometry", file, ""), file, "geometry");
  if (type == "FeatureCollection") {
    const json& f = Features(doc, file);
    std::vector<std::size_t> hits;
    for (std::size_t i = 0; i < f.size(); ++i)
      if (HasLineString(f[i])) hits.push_back(i);
    if (hits.size() == 1)
      return ReadLineString(f[hits[0]].at("geometry"), file,
                            Join(Index("features", hits[0]), "geometry"));
    std::string found = "none";
    if (!hits.empty()) {
      found = fmt::format("{} (", hits.size());
      for (std::size_t k = 0; k < hits.size(); ++k)
        found += fmt::format("{}features[{}]", k ? ", " : "", hits[k]);
      found += ")";
    }
    throw InputError(file, "features", "exactly one Feature with a LineString geometry", found);
  }
  throw InputError(file, "type", "\"LineString\", \"Feature\" or \"FeatureCollection\"",
                   fmt::format("\"{}\"", type));
}

std::vector<LatLon> ReadGeoJsonLineString(const std::filesystem::path& path) {
  return ParseGeoJsonLineString(ReadJsonFile(path), path.string());
}

std::vector<NamedLineString> ParseGeoJsonFeatureCollection(const json& doc,
                                                           const std::string& file) {
  const std::string type = TypeOf(doc, file, "");
  if (type != "FeatureCollection")
    throw InputError(file, "type", "\"FeatureCollection\"", fmt::format("\"{}\"", type));
  const json& f = Features(doc, file);
  std::vector<NamedLineString> out;
  std::map<std::string, std::size_t> seen;  // id -> feature index, to reject duplicates
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (!HasLineString(f[i])) continue;
    const std::string path = Index("features", i);
    std::optional<std::string> id = IdText(f[i], "id", file, path);
    const std::string ppath = Join(path, "properties");
    if (!id && f[i].contains("properties")) {
      const json& props = f[i].at("properties");
      if (!props.is_null() && !props.is_object())
        throw InputError(file, ppath, "an object or null", DescribeJsonValue(props));
      id = IdText(props, "id", file, ppath);
      if (!id) id = IdText(props, "name", file, ppath);
    }
    if (!id) id = fmt::format("feature-{}", i);
    if (const auto it = seen.find(*id); it != seen.end())
      throw InputError(file, path, "a unique id",
                       fmt::format("\"{}\" (also features[{}])", *id, it->second));
    seen.emplace(*id, i);
    out.push_back({*id, ReadLineString(f[i].at("geometry"), file, Join(path, "geometry"))});
  }
  if (out.empty())
    throw InputError(file, "features", "at least one Feature with a LineString geometry", "none");
  return out;
}

}  // namespace acsroute
