#pragma once
/// @file provenance.hpp
/// Where a result came from (issue 16, "Every report carries the tool version, the date, the
/// scenario file name and a hash of its content"): the tool's version, the date a report was
/// made, and the SHA-256 of the input files' bytes, so that a forwarded report can be traced to
/// the exact scenario it was made from. Layer: io.

#include <string>
#include <string_view>
#include <vector>

namespace acsroute {

/// The tool's version ("0.1.0"): the CMake project version, compiled in.
const char* ToolVersion();

/// SHA-256 of `bytes` as 64 lower-case hexadecimal digits (FIPS 180-4, computed by OpenSSL's
/// libcrypto). Throws std::runtime_error if libcrypto fails (not observed).
std::string Sha256Hex(std::string_view bytes);

/// The date and time a report is made, as ISO 8601 UTC to the second ("2026-12-18T13:40:05Z"):
/// now, or the instant the environment variable SOURCE_DATE_EPOCH gives (seconds since
/// 1970-01-01T00:00:00Z, the reproducible-builds convention) when it is set to a valid integer,
/// so that reports made for comparison (tests, determinism checks) are byte-identical. An
/// invalid SOURCE_DATE_EPOCH is ignored (the date is now).
std::string ReportTimestampUtc();

/// One input file as a report names it.
struct InputProvenance {
  std::string role;    ///< what it is to the run: "scenario", "route set", "base scenario", ...
  std::string path;    ///< as given on the command line
  std::string sha256;  ///< Sha256Hex of the content actually read ("" if not known)
};

/// The provenance line of a report: "Made by acsroute 0.1.0 on 2026-12-18T13:40:05Z from
/// scenario scenarios/paper-l1000.json (sha256 64 hex digits), ..." (ToolVersion,
/// ReportTimestampUtc, each input with a path in order; "(sha256 ...)" left out where unknown).
/// Tests that compare two reports leave out the line that starts "Made by acsroute".
std::string ProvenanceLine(const std::vector<InputProvenance>& inputs);

}  // namespace acsroute
