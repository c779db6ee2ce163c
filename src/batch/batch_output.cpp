// The outputs of `acsroute batch` (docs/batch.md "Outputs"): a results.jsonl line per candidate
// (and back, for --resume), the crash-safe results.jsonl file itself (docs/outputs-safety.md)
// and the sorted summary.csv.
#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string_view>
#include <utility>

#include "acsroute/batch/batch.hpp"
#include "acsroute/io/csv.hpp"
#include "acsroute/io/input_error.hpp"
#include "acsroute/io/json_number.hpp"
#include "acsroute/io/scenario.hpp"

namespace acsroute {

using nlohmann::json;

namespace {

// The fields of a row that may be absent (null in results.jsonl) and their keys: the one list
// BatchRowJson writes and BatchRowFromJson reads.
constexpr std::pair<const char*, std::optional<double> BatchRow::*> kNumbers[] = {
    {"min_hard_margin", &BatchRow::min_hard_margin},
    {"min_acs_margin", &BatchRow::min_acs_margin},
    {"min_geometry_margin", &BatchRow::min_geometry_margin},
    {"k_a_Nm", &BatchRow::k_a},
    {"k_omega_Nms", &BatchRow::k_omega},
    {"predicted_max_displacement_m", &BatchRow::predicted_max_displacement},
    {"predicted_max_image_velocity_error_along_m_s", &BatchRow::predicted_max_dV_along},
    {"predicted_max_image_velocity_error_cross_m_s", &BatchRow::predicted_max_dV_cross},
    {"max_displacement_m", &BatchRow::max_displacement},
    {"max_image_velocity_error_along_m_s", &BatchRow::max_dV_along},
    {"max_image_velocity_error_cross_m_s", &BatchRow::max_dV_cross},
    {"saturated_fraction", &BatchRow::saturated_fraction}};
// Text fields written as null when empty.
constexpr std::pair<const char*, std::string BatchRow::*> kTexts[] = {
    {"error", &BatchRow::error},
    {"binding_check", &BatchRow::binding_check},
    {"acs_binding_check", &BatchRow::acs_binding_check},
    {"geometry_binding_check", &BatchRow::geometry_binding_check},
    {"gains_source", &BatchRow::gains_source}};
// Keys added after results.jsonl files were first written (issue 16): read as null when absent,
// so that --resume and merge take an older file.
bool AddedLater(std::string_view key) {
  return key == "min_acs_margin" || key == "min_geometry_margin" || key == "acs_binding_check" ||
         key == "geometry_binding_check";
}

}  // namespace

json BatchRowJson(const BatchRow& row) {
  json j;
  j["id"] = row.id;
  j["index"] = row.index;
  j["status"] = row.ok ? "ok" : "error";
  j["verdict"] = row.verdict;
  j["reasons"] = row.reasons;
  for (const auto& [key, member] : kNumbers)
    j[key] = row.*member ? detail::JsonNumber(*(row.*member)) : json();
  for (const auto& [key, member] : kTexts)
    j[key] = (row.*member).empty() ? json() : json(row.*member);
  j["result"] = row.detail;
  return j;
}

BatchRow BatchRowFromJson(const json& j, const std::string& file) {
  if (!j.is_object()) throw InputError(file, "", "a result object", DescribeJsonValue(j));
  const auto need = [&](const char* key) -> const json& {
    if (!j.contains(key))
      throw InputError(file, "", fmt::format("key '{}' (required)", key), "nothing");
    return j.at(key);
  };
  const auto text = [&](const char* key) -> std::string {
    if (AddedLater(key) && !j.contains(key)) return "";
    const json& v = need(key);
    if (v.is_null()) return "";
    if (!v.is_string()) throw InputError(file, key, "a string or null", DescribeJsonValue(v));
    return v.get<std::string>();
  };
  BatchRow row;
  row.id = text("id");
  if (row.id.empty())
    throw InputError(file, "id", "a non-empty string", DescribeJsonValue(j["id"]));
  const json& index = need("index");
  if (!index.is_number_unsigned())
    throw InputError(file, "index", "a non-negative integer", DescribeJsonValue(index));
  row.index = index.get<std::size_t>();
  const std::string status = text("status");
  if (status != "ok" && status != "error")
    throw InputError(file, "status", "\"ok\" or \"error\"", DescribeJsonValue(j["status"]));
  row.ok = status == "ok";
  row.verdict = text("verdict");
  const json& reasons = need("reasons");
  if (!reasons.is_array())
    throw InputError(file, "reasons", "an array of strings", DescribeJsonValue(reasons));
  for (std::size_t i = 0; i < reasons.size(); ++i) {
    if (!reasons[i].is_string())
      throw InputError(file, fmt::format("reasons[{}]", i), "a string",
                       DescribeJsonValue(reasons[i]));
    row.reasons.push_back(reasons[i].get<std::string>());
  }
  for (const auto& [key, member] : kNumbers) {
    if (AddedLater(key) && !j.contains(key)) continue;
    const json& v = need(key);
    if (!v.is_null() && !v.is_number())
      throw InputError(file, key, "a number or null", DescribeJsonValue(v));
    if (!v.is_null()) row.*member = v.get<double>();
  }
  for (const auto& [key, member] : kTexts) row.*member = text(key);
  row.detail = need("result");
  return row;
}

std::string EncodeBatchRow(const BatchRow& row) {
  json j;
  j["row"] = BatchRowJson(row);
  json exact = json::array();  // raw doubles (NaN and infinities kept by CBOR), null if absent
  for (const auto& [key, member] : kNumbers)
    exact.push_back(row.*member ? json(*(row.*member)) : json());
  j["exact"] = std::move(exact);
  j["write_failure"] = row.write_failure;
  const std::vector<std::uint8_t> bytes = json::to_cbor(j);
  return std::string(bytes.begin(), bytes.end());
}

BatchRow DecodeBatchRow(const std::string& bytes) {
  const json j = json::from_cbor(bytes);
  BatchRow row = BatchRowFromJson(j.at("row"), "worker result");
  const json& exact = j.at("exact");
  std::size_t k = 0;
  for (const auto& [key, member] : kNumbers) {
    const json& v = exact.at(k++);
    row.*member = v.is_null() ? std::nullopt : std::optional<double>(v.get<double>());
  }
  row.write_failure = j.at("write_failure").get<std::string>();
  return row;
}

void StripTimings(json& j) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end();) {
      const std::string& k = it.key();
      if (k == "time_s" || k == "wall_time_s" || k.rfind("timing_", 0) == 0)
        it = j.erase(it);
      else {
        StripTimings(*it);
        ++it;
      }
    }
  } else if (j.is_array()) {
    for (json& v : j) StripTimings(v);
  }
}

namespace {

// open() and friends retried on EINTR (a signal during a slow write on NFS, say).
template <class F>
auto Retry(F f) {
  decltype(f()) r;
  do {
    r = f();
  } while (r < 0 && errno == EINTR);
  return r;
}

// The whole file from offset 0, through the descriptor already opened (no second open that a
// rename could redirect).
std::string ReadAll(int fd, const std::string& name) {
  std::string text;
  char buf[64 * 1024];
  for (;;) {
    const ssize_t n =
        Retry([&] { return ::pread(fd, buf, sizeof buf, static_cast<off_t>(text.size())); });
    if (n < 0)
      throw InputError::Detail(name, "", fmt::format("cannot read file: {}", std::strerror(errno)));
    if (n == 0) return text;
    text.append(buf, static_cast<std::size_t>(n));
  }
}

bool Blank(std::string_view line) { return line.find_first_not_of(" \t\r") == line.npos; }

}  // namespace

ResultsText ParseResultsText(const std::string& text, const std::string& name) {
  ResultsText out;
  // Complete lines: [begin, end) without the newline. What follows the last newline is a torn
  // tail.
  struct Line {
    std::size_t begin, end, number;
  };
  std::vector<Line> lines;
  std::size_t pos = 0, number = 1;
  for (std::size_t nl; (nl = text.find('\n', pos)) != std::string::npos; pos = nl + 1, ++number)
    lines.push_back({pos, nl, number});
  out.keep = pos;  // up to the last complete line
  if (pos < text.size())
    out.notes.push_back(fmt::format(
        "{}: dropped an incomplete last line (line {}: {} bytes without a newline, left by an "
        "interrupted run)",
        name, number, text.size() - pos));
  // The last non-blank complete line may be a torn write glued to a later one, or cut by a
  // power cut at a newline inside a string: dropped if it does not read. Any earlier bad line
  // is not a torn tail and stops the run.
  std::size_t last = lines.size();
  while (last > 0 && Blank(std::string_view(text).substr(
                         lines[last - 1].begin, lines[last - 1].end - lines[last - 1].begin)))
    --last;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const Line& l = lines[i];
    std::string line = text.substr(l.begin, l.end - l.begin);
    if (Blank(line)) continue;
    const std::string where = fmt::format("{}:line {}", name, l.number);
    if (i + 1 < last) {
      BatchRow row = BatchRowFromJson(ParseJsonText(line, where), where);
      out.lines.push_back({l.number, std::move(line), std::move(row)});
      continue;
    }
    try {
      BatchRow row = BatchRowFromJson(ParseJsonText(line, where), where);
      out.lines.push_back({l.number, std::move(line), std::move(row)});
    } catch (const std::exception& e) {
      std::string reason = e.what();
      if (reason.rfind(where + ": ", 0) == 0) reason.erase(0, where.size() + 2);
      out.notes.push_back(fmt::format(
          "{}: dropped the last line, which does not read as a result ({})", where, reason));
      out.keep = l.begin;
      break;
    }
  }
  return out;
}

ResultsText ReadResultsFile(const std::filesystem::path& path) {
  const std::string name = path.string();
  // O_NONBLOCK: a FIFO there must not block the open; the read below is refused for it anyway.
  const int fd = Retry([&] { return ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK); });
  if (fd < 0)
    throw InputError::Detail(name, "", fmt::format("cannot open file: {}", std::strerror(errno)));
  std::string text;
  try {
    struct stat st {};
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode))
      throw InputError::Detail(name, "", "cannot open file: not a regular file");
    text = ReadAll(fd, name);
  } catch (...) {
    ::close(fd);
    throw;
  }
  ::close(fd);
  return ParseResultsText(text, name);
}

ResultsFile::ResultsFile(std::filesystem::path path, bool resume,
                         const std::function<void(const std::string&)>& notice)
    : path_(std::move(path)) {
  const std::string name = path_.string();
  // O_NOFOLLOW: a symlink at results.jsonl is refused, never appended through. Without
  // --resume, O_EXCL makes "does it exist?" and "create it" one step.
  const int flags = O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW | (resume ? 0 : O_EXCL);
  fd_ = Retry([&] { return ::open(path_.c_str(), flags, 0666); });
  if (fd_ < 0 && errno == EEXIST)
    throw InputError::Detail(name, "",
                             "already exists: pass --resume to continue it, or choose another "
                             "--out");
  if (fd_ < 0)
    throw InputError::Detail(name, "",
                             fmt::format("cannot open file for writing: {}", std::strerror(errno)));
  try {
    // A FIFO or a device there would block the read or take the lines elsewhere.
    struct stat st {};
    if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode))
      throw InputError::Detail(name, "", "cannot open file for writing: not a regular file");
    const std::string text = ReadAll(fd_, name);
    // The notes are reported once the repair is done: a bad line further up has stopped the
    // run (thrown) with the file as it was.
    ResultsText read = ParseResultsText(text, name);
    for (ResultsLine& l : read.lines) rows_.emplace(l.row.id, std::move(l.row));
    lines_ = read.lines.size();
    const std::size_t keep = read.keep;
    const std::vector<std::string>& notes = read.notes;
    if (keep < text.size()) {
      if (Retry([&] { return ::ftruncate(fd_, static_cast<off_t>(keep)); }) != 0 ||
          (Retry([&] { return ::fdatasync(fd_); }) != 0 && errno != EINVAL))
        throw InputError::Detail(
            name, "", fmt::format("cannot cut off the torn last line: {}", std::strerror(errno)));
    }
    if (notice)
      for (const std::string& note : notes) notice(note + "; its candidate is computed again");
    good_length_ = synced_length_ = static_cast<long long>(keep);
    synced_lines_ = lines_;
    last_sync_ = std::chrono::steady_clock::now();
    if (text.empty()) {
      // A new file: its directory entry is made durable once, so that the lines synced later
      // are not in a file a power cut forgets.
      const std::filesystem::path dir = path_.has_parent_path() ? path_.parent_path() : ".";
      const int dfd =
          Retry([&] { return ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC); });
      if (dfd >= 0) {
        ::fsync(dfd);  // best effort: some file systems refuse fsync on a directory
        ::close(dfd);
      }
    }
  } catch (...) {
    ::close(fd_);
    throw;
  }
}

ResultsFile::~ResultsFile() {
  if (fd_ >= 0) ::close(fd_);
}

void ResultsFile::Append(const std::string& line) {
  if (failed_)
    throw std::logic_error(fmt::format("{}: append after a failed write", path_.string()));
  // One write() loop at the known end: a short write is continued, a failed one cut back.
  std::size_t done = 0;
  while (done < line.size()) {
    const ssize_t n = Retry([&] {
      return ::pwrite(fd_, line.data() + done, line.size() - done,
                      static_cast<off_t>(good_length_ + static_cast<long long>(done)));
    });
    if (n < 0) FailWrite(errno, good_length_, lines_);
    if (n == 0) FailWrite(ENOSPC, good_length_, lines_);  // no progress, no error: a full disk
    done += static_cast<std::size_t>(n);
  }
  good_length_ += static_cast<long long>(line.size());
  ++lines_;
  // The fsync policy (docs/outputs-safety.md): a sync per line would cost more than a cheap
  // candidate (a few ms each on a disk), so a line is synced at once only when the last sync is
  // over kSyncInterval old, else with a later line or by Sync() at the end.
  if (std::chrono::steady_clock::now() - last_sync_ >= kSyncInterval) Sync();
}

void ResultsFile::Sync() {
  if (failed_) throw std::logic_error(fmt::format("{}: sync after a failed write", path_.string()));
  // EINVAL: a file that cannot be synced (not on a disk); nothing to wait for.
  if (Retry([&] { return ::fdatasync(fd_); }) != 0 && errno != EINVAL)
    FailWrite(errno, synced_length_, synced_lines_);  // what followed may not be on disk
  synced_length_ = good_length_;
  synced_lines_ = lines_;
  last_sync_ = std::chrono::steady_clock::now();
}

void ResultsFile::FailWrite(int error, long long length, std::size_t lines) {
  failed_ = true;  // the file is cut back: later lines would land after a gap in the run
  std::string message = fmt::format("{}: write failed: {}", path_.string(), std::strerror(error));
  if (Retry([&] { return ::ftruncate(fd_, static_cast<off_t>(length)); }) == 0)
    message += fmt::format(
        "; the file ends at its last complete line ({} results): run again with --resume to "
        "continue",
        lines);
  else
    message +=
        fmt::format("; cutting the torn line off failed too ({}): --resume drops it and continues",
                    std::strerror(errno));
  throw std::runtime_error(message);
}

namespace {

int VerdictRank(const std::string& v) {
  if (v == "feasible") return 0;
  if (v == "infeasible") return 1;
  if (v == "geometry") return 2;
  return 3;
}

}  // namespace

void SortBatchRows(std::vector<BatchRow>& rows) {
  std::sort(rows.begin(), rows.end(), [](const BatchRow& a, const BatchRow& b) {
    const int ra = VerdictRank(a.verdict), rb = VerdictRank(b.verdict);
    if (ra != rb) return ra < rb;
    if (a.min_hard_margin.has_value() != b.min_hard_margin.has_value())
      return a.min_hard_margin.has_value();
    if (a.min_hard_margin && *a.min_hard_margin != *b.min_hard_margin)
      return *a.min_hard_margin > *b.min_hard_margin;
    if (a.id != b.id) return a.id < b.id;
    return a.index < b.index;
  });
}

std::string BatchSummaryCsv(const std::vector<BatchRow>& rows) {
  std::string out =
      CsvRow({"id", "index", "verdict", "min_hard_margin", "binding_check", "gains_source",
              "k_a_Nm", "k_omega_Nms", "predicted_max_displacement_m", "max_displacement_m",
              "max_image_velocity_error_along_m_s", "max_image_velocity_error_cross_m_s",
              "saturated_fraction", "reasons", "error", "min_acs_margin", "acs_binding_check",
              "min_geometry_margin", "geometry_binding_check"});
  for (const BatchRow& r : rows) {
    std::string reasons;
    for (std::size_t i = 0; i < r.reasons.size(); ++i) reasons += (i ? "; " : "") + r.reasons[i];
    out +=
        CsvRow({r.id, CsvInteger(static_cast<std::int64_t>(r.index)), r.verdict,
                CsvNumber(r.min_hard_margin), r.binding_check, r.gains_source, CsvNumber(r.k_a),
                CsvNumber(r.k_omega), CsvNumber(r.predicted_max_displacement),
                CsvNumber(r.max_displacement), CsvNumber(r.max_dV_along), CsvNumber(r.max_dV_cross),
                CsvNumber(r.saturated_fraction), reasons, r.error, CsvNumber(r.min_acs_margin),
                r.acs_binding_check, CsvNumber(r.min_geometry_margin), r.geometry_binding_check});
  }
  return out;
}

}  // namespace acsroute
