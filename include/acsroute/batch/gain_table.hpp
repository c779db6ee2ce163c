#pragma once
/// @file gain_table.hpp
/// Gain tables for the ACS team (`acsroute gains`): the pipeline with gain design over a grid of
/// scenario variants named by a sweep file (docs/gains.md), one row per cell, run by the sweep
/// engine of sweep.hpp (as `acsroute batch` is). Layer: batch.

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "acsroute/report/report.hpp"

namespace acsroute {

/// One axis of the sweep: a name and its values, each a label and the JSON merge patch (RFC 7386)
/// it applies to the base scenario.
struct SweepAxis {
  std::string name;
  std::vector<std::string> labels;
  std::vector<nlohmann::json> patches;
};

struct Sweep {
  std::string file;                ///< the sweep file, for messages
  std::string sha256;              ///< SHA-256 of the sweep file's bytes (io/provenance.hpp)
  std::string base_file;           ///< the base scenario file (path as resolved)
  std::string base_sha256;         ///< SHA-256 of the base scenario's bytes
  nlohmann::json base;             ///< the base scenario document
  std::filesystem::path base_dir;  ///< resolves relative route files of the base
  std::vector<SweepAxis> axes;     ///< in the order of the file's "axes" keys (sorted by name)
  bool confirm = true;             ///< run the closed-loop confirmation per cell
  /// Cap on the number of cells ("limits.max_cells", docs/limits.md): each cell is a whole
  /// pipeline run (~1 s), 1e4 cells ~ 3 h on two cores.
  double max_cells = 1e4;
  /// Product of the axis sizes, exact up to 2^53 and without overflow beyond (LoadSweep refuses
  /// more than max_cells, so cells() below always fits).
  double CellCount() const;
  std::size_t cells() const;  ///< product of the axis sizes (CellCount() <= max_cells)
};

/// Reads a sweep file. Keys: "base" (scenario file, relative to the sweep file), "confirm"
/// (default true), "axes": an object whose members are either shorthand axes with an array of
/// numbers — "max_displacement_m", "max_image_velocity_error_m_s", "safety_factor",
/// "altitude_m", "max_torque_Nm", "control_rate_Hz" — or generic axes: an object mapping a
/// label to a merge patch; "limits": {"max_cells": N} (default 1e4, WorkLimits::kCapRange).
/// Throws InputError (file, JSON path, expected, found), and InputError at "axes" with the count
/// if the grid has more than max_cells cells.
Sweep LoadSweep(const std::filesystem::path& path);

/// One row of the table. Numbers are NaN where not applicable (error rows, no confirmation).
struct GainRow {
  std::size_t index = 0;
  std::vector<std::string> labels;  ///< per axis
  bool ok = false;                  ///< the cell ran (false: `error` says why)
  std::string error;
  std::string verdict;  ///< pipeline verdict
  double k_a = NAN, k_omega = NAN;
  double w_n_min = NAN, w_n_max = NAN, zeta_min = NAN, zeta_max = NAN;
  double pred_displacement = NAN, pred_dV_along = NAN, pred_dV_cross = NAN;
  double margin_displacement = NAN, margin_dV = NAN;  ///< target/predicted - 1
  std::string binding;
  bool solvers_agree = false;
  double sim_displacement = NAN, sim_dV_along = NAN, sim_dV_cross = NAN;
  bool sim_within_bounds = false;  ///< every simulated maximum <= its bound
};

/// Runs every cell through the sweep engine (RunSweep: OpenMP, `threads` workers, 0 = OpenMP's
/// default): the base merge-patched with the cell's axis patches (MergeScenarioPatch), parsed
/// with the location "SWEEP cell C AXIS=LABEL ...", then RunPipeline with gain design forced
/// (confirmation per Sweep::confirm). Rows are in cell order and do not depend on the thread
/// count; a failing cell is an error row (ok false, `error` naming the cell). `on_done` is called
/// after each cell, one call at a time (for progress).
/// `processes`: the workers as forked processes (SweepTask::processes), which run the gain
/// design in parallel; the rows are the same.
std::vector<GainRow> RunGainTable(const Sweep& sweep, int threads = 0,
                                  const std::function<void()>& on_done = {},
                                  bool processes = false);

/// The table as CSV (csv.hpp dialect: numbers in shortest round-trip form, empty where not
/// applicable): header "cell", the axis names, then the columns of docs/gains.md with units in
/// their names; one line per row.
std::string GainTableCsv(const Sweep& sweep, const std::vector<GainRow>& rows);
/// The table as a report document (one section, one table; 4 significant digits, ranges
/// min-max, '-' where not applicable, rows of failed cells or disagreeing solvers marked kFail),
/// for the report renderers (report.hpp).
ReportDocument GainTableDocument(const Sweep& sweep, const std::vector<GainRow>& rows);
/// GainTableDocument rendered as Markdown (RenderMarkdown).
std::string GainTableMarkdown(const Sweep& sweep, const std::vector<GainRow>& rows);
/// The table as a JSON array: per row "cell", "inputs" (axis name -> label) and the CSV columns
/// as keys (numbers at full precision, null where not applicable; flags as booleans).
nlohmann::json GainTableJson(const Sweep& sweep, const std::vector<GainRow>& rows);

}  // namespace acsroute
