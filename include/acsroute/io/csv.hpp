#pragma once
/// @file csv.hpp
/// The one CSV dialect of acsroute's outputs (summary.csv, gain tables, simulation and
/// reference time series). Layer: io.
///
/// - Fields (RFC 4180): a field holding a comma, a double quote, a CR or an LF is enclosed in
///   double quotes, with each quote inside doubled; any other field is written as it is.
/// - Records end with LF (not RFC 4180's CRLF: the files are read by scripts and diffed in git).
/// - Numbers: the shortest decimal text that reads back to the same double (fmt's `{}`, e.g.
///   `0.1`, `1e-05`, `0.30000000000000004`), so a program reading the file gets exactly the value
///   acsroute computed; a non-finite number (NaN: not applicable, infinity) is an empty field,
///   as JSON null is in the JSON outputs.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace acsroute {

/// `text` as one CSV field: quoted, with quotes doubled, when it holds ',', '"', CR or LF.
std::string CsvField(std::string_view text);

/// A number as a CSV field: shortest round-trip text; empty when `v` is NaN or infinite.
std::string CsvNumber(double v);
/// As CsvNumber(double); empty when there is no value.
std::string CsvNumber(const std::optional<double>& v);
/// An integer count or index as a CSV field (decimal).
std::string CsvInteger(std::int64_t v);
/// A flag as "true" / "false"; empty when there is no value (not applicable).
std::string CsvBool(const std::optional<bool>& v);

/// One record: each field passed through CsvField, joined by ',', ended by '\n'. Numbers go in
/// already formatted (CsvNumber, CsvInteger), which CsvField leaves as they are.
std::string CsvRow(const std::vector<std::string>& fields);

}  // namespace acsroute
