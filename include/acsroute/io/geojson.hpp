#pragma once
/// @file geojson.hpp
/// GeoJSON (RFC 7946) as a waypoint source for routes. Layer: io.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "acsroute/models/route.hpp"

namespace acsroute {

/// Waypoints of a LineString, given as a bare LineString geometry, a Feature whose geometry is a
/// LineString, or a FeatureCollection holding exactly one such Feature. Positions are
/// [longitude, latitude(, altitude)] in degrees (RFC 7946 sec. 3.1.1: longitude first); the
/// altitude, if any, is ignored (routes lie on the ellipsoid). Returns radians.
/// Throws InputError naming `file` and the JSON path (e.g. "geometry.coordinates[3][1]") for a
/// wrong type, a missing member, a latitude outside [-90, 90] or longitude outside [-180, 180],
/// a non-finite number, or fewer than 2 positions.
std::vector<LatLon> ParseGeoJsonLineString(const nlohmann::json& doc, const std::string& file);

/// Reads and parses a GeoJSON file (see ParseGeoJsonLineString). Throws InputError if the file
/// is missing, unreadable or not valid JSON (with line and column).
std::vector<LatLon> ReadGeoJsonLineString(const std::filesystem::path& path);

/// All LineString features of a FeatureCollection (for route sets in batch mode): each with its
/// "id" (the Feature's id member, or properties.id / properties.name, else "feature-N").
struct NamedLineString {
  std::string id;
  std::vector<LatLon> waypoints;
};
std::vector<NamedLineString> ParseGeoJsonFeatureCollection(const nlohmann::json& doc,
                                                           const std::string& file);

}  // namespace acsroute
