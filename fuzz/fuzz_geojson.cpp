// libFuzzer harness: the GeoJSON reader (io/geojson.hpp), both a route's LineString (as a
// scenario's "route": {"type": "geojson", "file": ...} reads it) and a FeatureCollection of
// routes (as `acsroute batch` reads one). Bad input must end in an InputError.
#include <cstddef>
#include <cstdint>

#include "acsroute/io/geojson.hpp"
#include "acsroute/io/input_error.hpp"
#include "acsroute/io/json_reader.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path file = acsroute::fuzz::WriteInput(data, size, "route.geojson");
  try {
    (void)acsroute::ReadGeoJsonLineString(file);
  } catch (const acsroute::InputError&) {
  }
  try {
    const nlohmann::json doc = acsroute::ReadJsonFile(file);
    (void)acsroute::ParseGeoJsonFeatureCollection(doc, file.string());
  } catch (const acsroute::InputError&) {
  }
  return 0;
}
