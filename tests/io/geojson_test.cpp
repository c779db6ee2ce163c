// GeoJSON (RFC 7946) waypoint reader: longitude first, degrees in, radians out; errors name the
// file and the JSON path.

#include "acsroute/io/geojson.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "acsroute/io/input_error.hpp"
#include "acsroute/io/scenario.hpp"
#include "acsroute/math/angles.hpp"

namespace acsroute {
namespace {

using nlohmann::json;

const std::filesystem::path kGeoJsonDir =
    std::filesystem::path(ACSROUTE_SOURCE_DIR) / "tests/data/geojson";

json LineString(json coordinates) {
  return {{"type", "LineString"}, {"coordinates", std::move(coordinates)}};
}
json Feature(json geometry) {
  return {{"type", "Feature"}, {"properties", json::object()}, {"geometry", std::move(geometry)}};
}
// The features as a vector: a one-element braced list converted to json is the element itself
// with clang (CWG 2137: copy-initialisation from a single element of the same type) and an array
// with GCC, so `json features = {f}` would make the test depend on the compiler.
json Collection(std::vector<json> features) {
  return {{"type", "FeatureCollection"}, {"features", json(std::move(features))}};
}

std::string ErrorOf(const json& doc) {
  try {
    ParseGeoJsonLineString(doc, "r.geojson");
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an InputError for " << doc.dump();
  return "";
}

TEST(GeoJsonTest, BareLineStringIsLongitudeFirstInDegrees) {
  const auto w = ParseGeoJsonLineString(LineString({{30, 60}, {-45.5, -10}}), "r.geojson");
  ASSERT_EQ(w.size(), 2u);
  EXPECT_DOUBLE_EQ(w[0].lat, 60 * kRadPerDeg);
  EXPECT_DOUBLE_EQ(w[0].lon, 30 * kRadPerDeg);
  EXPECT_DOUBLE_EQ(w[1].lat, -10 * kRadPerDeg);
  EXPECT_DOUBLE_EQ(w[1].lon, -45.5 * kRadPerDeg);
}

TEST(GeoJsonTest, AltitudeIsIgnored) {
  const auto w = ParseGeoJsonLineString(LineString({{30, 60, 1500}, {31, 61, -20}}), "r.geojson");
  EXPECT_DOUBLE_EQ(w[0].lat, 60 * kRadPerDeg);
  EXPECT_DOUBLE_EQ(w[1].lon, 31 * kRadPerDeg);
}

TEST(GeoJsonTest, FeatureWithLineString) {
  const auto w = ParseGeoJsonLineString(Feature(LineString({{1, 2}, {3, 4}})), "r.geojson");
  EXPECT_DOUBLE_EQ(w[1].lat, 4 * kRadPerDeg);
}

TEST(GeoJsonTest, CollectionWithOneLineStringIgnoresOtherGeometries) {
  const json point = Feature({{"type", "Point"}, {"coordinates", {5, 6}}});
  const auto w = ParseGeoJsonLineString(
      Collection({point, Feature(LineString({{1, 2}, {3, 4}, {5, 6}})), Feature(nullptr)}),
      "r.geojson");
  EXPECT_EQ(w.size(), 3u);
}

TEST(GeoJsonTest, PathInsideCollection) {
  json c = Collection({Feature(LineString({{1, 2}, {3, 4}, {5, 6}, {7, 91}}))});
  EXPECT_EQ(ErrorOf(c),
            "r.geojson: features[0].geometry.coordinates[3][1]: expected a latitude in [-90, 90], "
            "found 91 (GeoJSON positions are [longitude, latitude])");
  try {
    ParseGeoJsonLineString(c, "r.geojson");
  } catch (const InputError& e) {
    EXPECT_EQ(e.json_path(), "features[0].geometry.coordinates[3][1]");
    EXPECT_EQ(e.file(), "r.geojson");
  }
}

TEST(GeoJsonTest, LatitudeOutOfRangeWithoutOrderHint) {
  EXPECT_EQ(ErrorOf(LineString({{1, 2}, {120, 95}})),
            "r.geojson: coordinates[1][1]: expected a latitude in [-90, 90], found 95");
}

TEST(GeoJsonTest, LongitudeOutOfRange) {
  EXPECT_EQ(ErrorOf(Feature(LineString({{1, 2}, {180.5, 4}}))),
            "r.geojson: geometry.coordinates[1][0]: expected a longitude in [-180, 180], found "
            "180.5");
}

TEST(GeoJsonTest, NonFiniteCoordinate) {
  EXPECT_EQ(ErrorOf(LineString({{1, 2}, {std::numeric_limits<double>::quiet_NaN(), 4}})),
            "r.geojson: coordinates[1][0]: expected a finite number, found nan");
}

TEST(GeoJsonTest, WrongCoordinateType) {
  EXPECT_EQ(ErrorOf(LineString({{1, 2}, {"3", 4}})),
            "r.geojson: coordinates[1][0]: expected a number, found a string \"3\"");
}

TEST(GeoJsonTest, PositionArity) {
  EXPECT_EQ(ErrorOf(LineString({{1, 2}, {3}})),
            "r.geojson: coordinates[1]: expected a position [longitude, latitude] or "
            "[longitude, latitude, altitude], found an array [3]");
  EXPECT_EQ(ErrorOf(LineString({{1, 2}, {3, 4, 5, 6}})),
            "r.geojson: coordinates[1]: expected a position [longitude, latitude] or "
            "[longitude, latitude, altitude], found an array [3,4,5,6]");
}

TEST(GeoJsonTest, FewerThanTwoPositions) {
  EXPECT_EQ(ErrorOf(LineString({{1, 2}})),
            "r.geojson: coordinates: expected at least 2 positions, found 1");
}

TEST(GeoJsonTest, MissingMembers) {
  EXPECT_EQ(ErrorOf(json{{"type", "LineString"}}),
            "r.geojson: expected member 'coordinates' (required), found nothing");
  EXPECT_EQ(ErrorOf(json{{"coordinates", json::array()}}),
            "r.geojson: expected member 'type' (required), found nothing");
  EXPECT_EQ(ErrorOf(json{{"type", "Feature"}}),
            "r.geojson: expected member 'geometry' (required), found nothing");
}

TEST(GeoJsonTest, WrongGeometryType) {
  EXPECT_EQ(ErrorOf(json{{"type", "Point"}, {"coordinates", {1, 2}}}),
            "r.geojson: type: expected \"LineString\", \"Feature\" or \"FeatureCollection\", "
            "found \"Point\"");
  EXPECT_EQ(ErrorOf(Feature({{"type", "MultiLineString"}, {"coordinates", json::array()}})),
            "r.geojson: geometry.type: expected \"LineString\", found \"MultiLineString\"");
  EXPECT_EQ(ErrorOf(Feature(nullptr)),
            "r.geojson: geometry: expected a LineString geometry, found null");
  EXPECT_EQ(ErrorOf(json::array()), "r.geojson: expected a GeoJSON object, found an empty array");
}

TEST(GeoJsonTest, CollectionNeedsExactlyOneLineString) {
  const json ls = Feature(LineString({{1, 2}, {3, 4}}));
  EXPECT_EQ(ErrorOf(Collection({ls, Feature(nullptr), ls})),
            "r.geojson: features: expected exactly one Feature with a LineString geometry, found 2 "
            "(features[0], features[2])");
  EXPECT_EQ(ErrorOf(Collection(json::array())),
            "r.geojson: features: expected exactly one Feature with a LineString geometry, found "
            "none");
  EXPECT_EQ(ErrorOf(Collection({ls, LineString({{1, 2}, {3, 4}})})),
            "r.geojson: features[1].type: expected \"Feature\", found \"LineString\"");
}

TEST(GeoJsonTest, ReadsFileAndReportsSyntaxWithLineAndColumn) {
  const auto path = kGeoJsonDir / "routes.geojson";
  try {
    ReadGeoJsonLineString(path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.what(), path.string() +
                            ": features: expected exactly one Feature with a LineString geometry, "
                            "found 4 (features[0], features[1], features[3], features[4])");
  }
  const auto missing = kGeoJsonDir / "absent.geojson";
  try {
    ReadGeoJsonLineString(missing);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.what(), missing.string() + ": cannot open file");
  }
  const auto dup = kGeoJsonDir / "duplicate_member.geojson";
  try {
    ReadGeoJsonLineString(dup);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.what(), dup.string() + ": duplicate key 'coordinates'");
  }
}

TEST(GeoJsonTest, FeatureCollectionIdsAndOrder) {
  const auto doc = ReadJsonFile(kGeoJsonDir / "routes.geojson");
  const auto set = ParseGeoJsonFeatureCollection(doc, "routes.geojson");
  ASSERT_EQ(set.size(), 4u);
  EXPECT_EQ(set[0].id, "a");            // the Feature's id member
  EXPECT_EQ(set[1].id, "7");            // properties.id, a number
  EXPECT_EQ(set[2].id, "north strip");  // properties.name
  EXPECT_EQ(set[3].id, "feature-4");    // index in "features" (the Point at 2 is skipped)
  EXPECT_EQ(set[2].waypoints.size(), 3u);
  EXPECT_DOUBLE_EQ(set[3].waypoints[0].lon, -179.5 * kRadPerDeg);
}

TEST(GeoJsonTest, FeatureCollectionRejectsDuplicateIds) {
  json a = Feature(LineString({{1, 2}, {3, 4}}));
  a["id"] = "x";
  json b = a;
  b.erase("id");
  b["properties"]["name"] = "x";
  try {
    ParseGeoJsonFeatureCollection(Collection({a, b}), "r.geojson");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "r.geojson: features[1]: expected a unique id, found \"x\" (also features[0])");
  }
}

TEST(GeoJsonTest, FeatureCollectionRequired) {
  try {
    ParseGeoJsonFeatureCollection(LineString({{1, 2}, {3, 4}}), "r.geojson");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "r.geojson: type: expected \"FeatureCollection\", found \"LineString\"");
  }
  try {
    ParseGeoJsonFeatureCollection(Collection({Feature(nullptr)}), "r.geojson");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "r.geojson: features: expected at least one Feature with a LineString geometry, "
              "found none");
  }
}

}  // namespace
}  // namespace acsroute
