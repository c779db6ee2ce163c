// Crash safety of the batch outputs (docs/outputs-safety.md): results.jsonl always ends at its
// last complete line after a failed write (a disk full, simulated by RLIMIT_FSIZE), a SIGKILL or
// a power cut (simulated by truncation at any byte), --resume repairs the torn tail and then
// gives the results of an uninterrupted run byte for byte, and a second writer on one --out is
// refused.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "acsroute/batch/batch.hpp"
#include "acsroute/io/input_error.hpp"
#include "acsroute/io/output_lock.hpp"
#include "test_util.hpp"

namespace acsroute {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test_util::ErrorOf;
using test_util::ReadText;
using test_util::TempDir;

const std::string kSrc = ACSROUTE_SOURCE_DIR;

// Five cheap candidates (60 s spans, the screen only: milliseconds each): feasible, infeasible
// and an error row, so every kind of line is in the file.
const char* kSet =
    "{\"id\": \"l1000\", \"imaging\": {\"duration_s\": 60}}\n"
    "{\"id\": \"l500\", \"route\": {\"l\": 500}, \"imaging\": {\"duration_s\": 60}}\n"
    "{\"id\": \"momentum\", \"satellite\": {\"wheels\": {\"max_momentum_Nms\": 0.001}}, "
    "\"imaging\": {\"duration_s\": 60}}\n"
    "{\"id\": \"bad\", \"satellite\": {\"camera\": {\"focal_length_m\": \"six\"}}}\n"
    "{\"id\": \"l2000\", \"route\": {\"l\": 2000}, \"imaging\": {\"duration_s\": 60}}\n";
constexpr std::size_t kCandidates = 5;

RouteSet Set() {
  return ParseRouteSet(kSet, "r.jsonl", ReadJsonFile(kSrc + "/scenarios/paper-l1000.json"));
}

// One thread: lines are written in input order, so an interrupted run resumed appends the
// missing lines in the same order and the whole file must equal the uninterrupted one byte for
// byte (with more threads only the set of lines would).
BatchOptions OneThread(const fs::path& dir, bool resume = false) {
  BatchOptions o;
  o.out_dir = dir;
  o.threads = 1;
  o.resume = resume;
  return o;
}

// Byte offsets just past each '\n' of `text`.
std::vector<std::size_t> LineEnds(const std::string& text) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < text.size(); ++i)
    if (text[i] == '\n') out.push_back(i + 1);
  return out;
}

void WriteText(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << text;
}

// The uninterrupted run, computed once per test process: results.jsonl and summary.csv.
struct Reference {
  std::string results, summary;
};
const Reference& Uninterrupted() {
  static const Reference ref = [] {
    TempDir d("batch_output_reference");
    RunBatch(Set(), kSrc, CheckOnlyEvaluator(), OneThread(d.path));
    return Reference{ReadText(d.path / "results.jsonl"), ReadText(d.path / "summary.csv")};
  }();
  return ref;
}

TEST(ResultsFile, ResumeDropsAnIncompleteLastLineWithANotice) {
  const std::string& ref = Uninterrupted().results;
  const std::vector<std::size_t> ends = LineEnds(ref);
  ASSERT_EQ(ends.size(), kCandidates);
  TempDir d("results_incomplete");
  const fs::path p = d.path / "results.jsonl";
  WriteText(p, ref.substr(0, ends[1] + 10));  // two lines and 10 bytes of the third
  std::vector<std::string> notices;
  ResultsFile f(p, true, [&](const std::string& m) { notices.push_back(m); });
  EXPECT_EQ(f.rows().size(), 2u);
  EXPECT_EQ(f.lines(), 2u);
  ASSERT_EQ(notices.size(), 1u);
  EXPECT_EQ(notices[0], p.string() +
                            ": dropped an incomplete last line (line 3: 10 bytes without a "
                            "newline, left by an interrupted run); its candidate is computed "
                            "again");
  EXPECT_EQ(ReadText(p), ref.substr(0, ends[1]));  // cut off the file, not only skipped
}

TEST(ResultsFile, ResumeDropsALastLineThatDoesNotReadButNotAnEarlierOne) {
  const std::string& ref = Uninterrupted().results;
  const std::vector<std::size_t> ends = LineEnds(ref);
  TempDir d("results_glued");
  const fs::path p = d.path / "results.jsonl";
  // A torn write glued to a later complete line (what stdio's retried buffer used to leave):
  // valid JSON on neither side of the seam.
  const std::string glued = ref.substr(0, ends[0]) + ref.substr(ends[0], 50) +
                            ref.substr(ends[1], ends[2] - ends[1]) + "\n";
  WriteText(p, glued);
  std::vector<std::string> notices;
  {
    ResultsFile f(p, true, [&](const std::string& m) { notices.push_back(m); });
    EXPECT_EQ(f.rows().size(), 1u);
    EXPECT_EQ(f.rows().count("l1000"), 1u);
  }
  ASSERT_EQ(notices.size(), 1u);
  EXPECT_EQ(notices[0].rfind(p.string() +
                                 ":line 2: dropped the last line, which does not read as a result "
                                 "(invalid JSON at line 1, column ",
                             0),
            0u)
      << notices[0];
  EXPECT_EQ(ReadText(p), ref.substr(0, ends[0]));
  // The same bad line before a good one is not a torn tail: the file is left alone and the run
  // refused, naming the line.
  const std::string middle = ref.substr(0, ends[0]) + "{\"id\": \n" + ref.substr(ends[1]);
  WriteText(p, middle);
  EXPECT_THROW(ResultsFile(p, true), InputError);
  EXPECT_EQ(ErrorOf<std::exception>([&] {
              ResultsFile(p, true);
            }).rfind(p.string() + ":line 2: invalid JSON", 0),
            0u);
  EXPECT_EQ(ReadText(p), middle);
  // Valid JSON that is not a result row, as the last line, is dropped too (a power cut that left
  // an object cut at a newline inside it cannot give one, but an edited file can).
  WriteText(p, ref.substr(0, ends[0]) + "{\"id\": \"x\"}\n\n");
  notices.clear();
  ResultsFile(p, true, [&](const std::string& m) { notices.push_back(m); });
  ASSERT_EQ(notices.size(), 1u);
  EXPECT_NE(notices[0].find(":line 2: dropped the last line, which does not read as a result "
                            "(expected key 'index' (required), found nothing)"),
            std::string::npos)
      << notices[0];
  EXPECT_EQ(ReadText(p), ref.substr(0, ends[0]));
}

TEST(ResultsFile, WithoutResumeAnExistingFileOrASymlinkIsRefused) {
  TempDir d("results_exists");
  const fs::path p = d.path / "results.jsonl";
  WriteText(p, "");
  EXPECT_EQ(ErrorOf<std::exception>([&] { ResultsFile(p, false); }),
            p.string() + ": already exists: pass --resume to continue it, or choose another --out");
  // A planted link is never appended through, with or without --resume.
  fs::remove(p);
  const fs::path victim = d.path / "victim";
  WriteText(victim, "precious");
  fs::create_symlink(victim, p);
  EXPECT_NE(ErrorOf<std::exception>([&] { ResultsFile(p, false); }), "");
  EXPECT_EQ(ErrorOf<std::exception>([&] { ResultsFile(p, true); }),
            p.string() + ": cannot open file for writing: Too many levels of symbolic links");
  EXPECT_EQ(ReadText(victim), "precious");
  // Nor is a FIFO read (it would block) or written.
  fs::remove(p);
  ASSERT_EQ(::mkfifo(p.c_str(), 0644), 0);
  EXPECT_EQ(ErrorOf<std::exception>([&] { ResultsFile(p, true); }),
            p.string() + ": cannot open file for writing: not a regular file");
}

// Runs `f` with the process's file-size limit at `bytes` and SIGXFSZ ignored, so that a write
// past it fails with EFBIG after a short write, as a full disk fails with ENOSPC.
void WithFileSizeLimit(rlim_t bytes, const std::function<void()>& f) {
  rlimit old{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old), 0);
  rlimit small = old;
  small.rlim_cur = bytes;
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  f();
  ::setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, old_handler);
}

TEST(BatchRun, ADiskFullStopsAtTheFirstFailedWriteAndResumeCompletesTheRun) {
  const Reference& ref = Uninterrupted();
  const std::vector<std::size_t> ends = LineEnds(ref.results);
  TempDir d("batch_disk_full");
  std::atomic<int> evaluated{0};
  const CandidateEvaluator check = CheckOnlyEvaluator();
  const CandidateEvaluator counting = [&](const Scenario& sc, const BatchCandidate& c) {
    ++evaluated;
    return check(sc, c);
  };
  // The limit falls in the middle of the third line: its write is short, then fails.
  const std::size_t limit = ends[1] + (ends[2] - ends[1]) / 2;
  std::string error;
  WithFileSizeLimit(limit, [&] {
    error = ErrorOf<std::exception>([&] { RunBatch(Set(), kSrc, counting, OneThread(d.path)); });
  });
  const fs::path results = d.path / "results.jsonl";
  EXPECT_EQ(error, results.string() +
                       ": write failed: File too large; the file ends at its last complete line "
                       "(2 results): run again with --resume to continue");
  // Cut back to the two complete lines; nothing computed after the failed write (the third
  // candidate was evaluated, the fourth is the error row that needs no evaluator, and the
  // fifth would be the evaluator's fourth call).
  EXPECT_EQ(ReadText(results), ref.results.substr(0, ends[1]));
  EXPECT_EQ(evaluated.load(), 3);
  EXPECT_FALSE(fs::exists(d.path / "summary.csv"));
  // Space again: --resume completes the run as if it had never stopped.
  std::vector<std::string> notices;
  BatchOptions o = OneThread(d.path, true);
  o.notice = [&](const std::string& m) { notices.push_back(m); };
  const BatchOutcome r = RunBatch(Set(), kSrc, counting, o);
  EXPECT_EQ(r.resumed, 2u);
  EXPECT_EQ(r.computed, 3u);
  EXPECT_TRUE(notices.empty());  // nothing torn to repair
  EXPECT_EQ(ReadText(results), ref.results);
  EXPECT_EQ(ReadText(d.path / "summary.csv"), ref.summary);
}

TEST(BatchRun, ADiskFullWithTwoThreadsLeavesOnlyCompleteLinesOfTheRun) {
  // Lines come in completion order: the file is some of the reference's lines, each whole.
  const Reference& ref = Uninterrupted();
  const std::vector<std::size_t> ends = LineEnds(ref.results);
  std::set<std::string> all;
  for (std::size_t i = 0, begin = 0; i < ends.size(); begin = ends[i++])
    all.insert(ref.results.substr(begin, ends[i] - begin));
  TempDir d("batch_disk_full_2");
  BatchOptions o = OneThread(d.path);
  o.threads = 2;
  std::string error;
  WithFileSizeLimit(ends[1] + 100, [&] {
    error = ErrorOf<std::exception>([&] { RunBatch(Set(), kSrc, CheckOnlyEvaluator(), o); });
  });
  EXPECT_EQ(error.rfind((d.path / "results.jsonl").string() + ": write failed: File too large", 0),
            0u)
      << error;
  const std::string left = ReadText(d.path / "results.jsonl");
  const std::vector<std::size_t> left_ends = LineEnds(left);
  EXPECT_TRUE(left.empty() || left.back() == '\n');
  for (std::size_t i = 0, begin = 0; i < left_ends.size(); begin = left_ends[i++])
    EXPECT_EQ(all.count(left.substr(begin, left_ends[i] - begin)), 1u);
  o.resume = true;
  RunBatch(Set(), kSrc, CheckOnlyEvaluator(), o);
  const std::string resumed = ReadText(d.path / "results.jsonl");
  std::set<std::string> lines;
  const std::vector<std::size_t> resumed_ends = LineEnds(resumed);
  for (std::size_t i = 0, begin = 0; i < resumed_ends.size(); begin = resumed_ends[i++])
    lines.insert(resumed.substr(begin, resumed_ends[i] - begin));
  EXPECT_EQ(resumed_ends.size(), kCandidates);
  EXPECT_EQ(lines, all);
  EXPECT_EQ(ReadText(d.path / "summary.csv"), ref.summary);
}

TEST(BatchRun, ResumeAfterAPowerCutAtAnyByteOffsetGivesTheUninterruptedResults) {
  const Reference& ref = Uninterrupted();
  const std::vector<std::size_t> ends = LineEnds(ref.results);
  // Nothing, one byte, mid-line, just before a newline (the line complete but for it), just
  // after one, the last byte missing, everything.
  const std::vector<std::size_t> offsets = {0,
                                            1,
                                            ends[0] / 2,
                                            ends[0] - 1,
                                            ends[0],
                                            ends[1] + 1,
                                            ends[2] + (ends[3] - ends[2]) / 3,
                                            ends[3],
                                            ref.results.size() - 1,
                                            ref.results.size()};
  for (const std::size_t cut : offsets) {
    SCOPED_TRACE("cut at byte " + std::to_string(cut));
    TempDir d("batch_power_cut");
    WriteText(d.path / "results.jsonl", ref.results.substr(0, cut));
    std::size_t notices = 0;
    BatchOptions o = OneThread(d.path, true);
    o.notice = [&](const std::string&) { ++notices; };
    const BatchOutcome r = RunBatch(Set(), kSrc, CheckOnlyEvaluator(), o);
    std::size_t complete = 0;
    for (const std::size_t e : ends) complete += e <= cut ? 1 : 0;
    const bool torn = cut > 0 && std::find(ends.begin(), ends.end(), cut) == ends.end();
    EXPECT_EQ(r.resumed, complete);
    EXPECT_EQ(r.computed, kCandidates - complete);
    EXPECT_EQ(notices, torn ? 1u : 0u);
    EXPECT_EQ(ReadText(d.path / "results.jsonl"), ref.results);
    EXPECT_EQ(ReadText(d.path / "summary.csv"), ref.summary);
  }
}

TEST(BatchRun, AFailedReportWriteStopsTheBatchWithoutRecordingTheCandidate) {
  // A candidate whose own output could not be written (the evaluator's write_failure) is not an
  // error row of the candidate: recorded as one, --resume would skip it for good.
  const Reference& ref = Uninterrupted();
  const std::vector<std::size_t> ends = LineEnds(ref.results);
  TempDir d("batch_report_fails");
  const CandidateEvaluator check = CheckOnlyEvaluator();
  const CandidateEvaluator failing = [&](const Scenario& sc, const BatchCandidate& c) {
    BatchRow row = check(sc, c);
    if (c.id == "l500") row.write_failure = "out/reports/l500.html: write failed: disk full";
    return row;
  };
  EXPECT_EQ(ErrorOf<std::exception>([&] { RunBatch(Set(), kSrc, failing, OneThread(d.path)); }),
            "out/reports/l500.html: write failed: disk full; the batch stopped before recording "
            "this candidate: run again with --resume to continue");
  EXPECT_EQ(ReadText(d.path / "results.jsonl"), ref.results.substr(0, ends[0]));
  RunBatch(Set(), kSrc, check, OneThread(d.path, true));
  EXPECT_EQ(ReadText(d.path / "results.jsonl"), ref.results);
}

TEST(BatchRun, PipelineEvaluatorReportsAFailedReportWriteAsTheRunsFailure) {
  const RouteSet set = ParseRouteSet(
      "{\"id\": \"l1000\", \"imaging\": {\"duration_s\": 60}}\n"
      "{\"id\": \"l500\", \"route\": {\"l\": 500}, \"imaging\": {\"duration_s\": 60}}\n",
      "r.jsonl", ReadJsonFile(kSrc + "/scenarios/paper-l1000.json"));
  TempDir d("batch_report_dir_missing");
  const fs::path reports = d.path / "reports";  // not created: the first report cannot be opened
  PipelineOptions po;
  po.force_tune = true;
  const CandidateEvaluator evaluate = PipelineEvaluator(po, reports);
  EXPECT_EQ(ErrorOf<std::exception>([&] { RunBatch(set, kSrc, evaluate, OneThread(d.path)); }),
            (reports / "l1000.html").string() +
                ": cannot open file for writing: No such file or directory; the batch stopped "
                "before recording this candidate: run again with --resume to continue");
  EXPECT_EQ(ReadText(d.path / "results.jsonl"), "");
  fs::create_directories(reports);
  const BatchOutcome r = RunBatch(set, kSrc, evaluate, OneThread(d.path, true));
  EXPECT_EQ(r.computed, 2u);
  EXPECT_EQ(r.feasible, 2u);
  for (const char* f : {"l1000.html", "l1000.md", "l500.html", "l500.md"})
    EXPECT_TRUE(fs::is_regular_file(reports / f)) << f;
}

TEST(BatchRun, ALockedOutputDirectoryIsRefusedBeforeAnyWrite) {
  TempDir d("batch_locked");
  std::string error;
  {
    const OutputDirectoryLock held(d.path);
    error = ErrorOf<std::exception>(
        [&] { RunBatch(Set(), kSrc, CheckOnlyEvaluator(), OneThread(d.path)); });
    EXPECT_FALSE(fs::exists(d.path / "results.jsonl"));
  }
  EXPECT_EQ(error, d.path.string() + " is in use by another acsroute process (pid " +
                       std::to_string(::getpid()) + ")");
  // Released with its holder, and RunBatch's own released when it returns.
  RunBatch(Set(), kSrc, CheckOnlyEvaluator(), OneThread(d.path));
  EXPECT_EQ(ErrorOf<std::exception>([&] { OutputDirectoryLock{d.path}; }), "");
  // A caller that holds the lock across its own writes (the CLI) passes it in.
  const OutputDirectoryLock held = LockBatchOutput(d.path / "new");
  BatchOptions o = OneThread(d.path / "new");
  o.lock = &held;
  EXPECT_EQ(RunBatch(Set(), kSrc, CheckOnlyEvaluator(), o).computed, kCandidates);
  o.out_dir = d.path / "other";
  EXPECT_THROW(RunBatch(Set(), kSrc, CheckOnlyEvaluator(), o), std::logic_error);
}

// --- the executable, in child processes ---

// A child `acsroute ARGS` (no shell): stdout to /dev/null, stderr to `err`, and with `fsize` the
// file-size limit set and SIGXFSZ ignored in the child only.
pid_t StartCli(const std::vector<std::string>& args, const fs::path& err,
               rlim_t fsize = RLIM_INFINITY) {
  // Everything the child needs is built before fork(): after it, only async-signal-safe calls.
  std::vector<std::string> all = {ACSROUTE_CLI_PATH};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string err_name = err.string();
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int e = ::open(err_name.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int null = ::open("/dev/null", O_WRONLY);
    if (e < 0 || null < 0 || ::dup2(e, 2) < 0 || ::dup2(null, 1) < 0) ::_exit(126);
    if (fsize != RLIM_INFINITY) {
      ::signal(SIGXFSZ, SIG_IGN);
      const rlimit r{fsize, fsize};
      if (::setrlimit(RLIMIT_FSIZE, &r) != 0) ::_exit(126);
    }
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

// Exit code, or 128 + signal for a killed child (as a shell reports it).
int Wait(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

int RunCliChild(const std::vector<std::string>& args, const fs::path& err,
                rlim_t fsize = RLIM_INFINITY) {
  return Wait(StartCli(args, err, fsize));
}

std::vector<std::string> BatchArgs(const fs::path& routes, const fs::path& out,
                                   const std::vector<std::string>& more = {}) {
  std::vector<std::string> a = {
      "batch",       routes.string(), "--base",    kSrc + "/scenarios/paper-l1000.json",
      "--out",       out.string(),    "--threads", "1",
      "--check-only"};
  a.insert(a.end(), more.begin(), more.end());
  return a;
}

TEST(BatchCli, DiskFullExitsTwoNamingTheFileAndResumeGivesTheUninterruptedResults) {
  TempDir d("batch_cli_disk_full");
  const fs::path routes = d.path / "r.jsonl", out = d.path / "out", err = d.path / "err.txt";
  WriteText(routes, kSet);
  // The reference by the executable too: the error row names the route file by its path.
  ASSERT_EQ(RunCliChild(BatchArgs(routes, d.path / "ref"), err), 2) << ReadText(err);
  const Reference ref{ReadText(d.path / "ref" / "results.jsonl"),
                      ReadText(d.path / "ref" / "summary.csv")};
  const std::vector<std::size_t> ends = LineEnds(ref.results);
  ASSERT_EQ(ends.size(), kCandidates);
  // Mid-line of the fourth line: a short write, then EFBIG.
  const std::size_t limit = ends[2] + (ends[3] - ends[2]) / 2;
  EXPECT_EQ(RunCliChild(BatchArgs(routes, out), err, limit), 2);
  const fs::path results = out / "results.jsonl";
  EXPECT_EQ(ReadText(err), "error: " + results.string() +
                               ": write failed: File too large; the file ends at its last "
                               "complete line (3 results): run again with --resume to continue\n");
  EXPECT_EQ(ReadText(results), ref.results.substr(0, ends[2]));
  EXPECT_EQ(RunCliChild(BatchArgs(routes, out, {"--resume"}), err), 2);  // 2: the error row
  EXPECT_EQ(ReadText(err), "");
  EXPECT_EQ(ReadText(results), ref.results);
  EXPECT_EQ(ReadText(out / "summary.csv"), ref.summary);
}

// The whole pipeline (screen, gain design, confirmation), each candidate tens of milliseconds
// on 60 s spans and hundreds on the paper's, so that a kill or a second writer lands inside the
// run.
std::string PipelineSet(bool short_spans) {
  const std::string span = short_spans ? ", \"imaging\": {\"duration_s\": 60}" : "";
  std::string set;
  for (const char* entry :
       {"\"id\": \"l1000\"", "\"id\": \"l500\", \"route\": {\"l\": 500}",
        "\"id\": \"momentum\", \"satellite\": {\"wheels\": {\"max_momentum_Nms\": 0.001}}",
        "\"id\": \"bad\", \"satellite\": {\"camera\": {\"focal_length_m\": \"six\"}}",
        "\"id\": \"l2000\", \"route\": {\"l\": 2000}", "\"id\": \"l700\", \"route\": {\"l\": 700}"})
    set.append("{").append(entry).append(span).append(
        "}\n");  // (GCC 12 -Wrestrict misfires on "{" + s)
  return set;
}

std::vector<std::string> PipelineArgs(const fs::path& routes, const fs::path& out,
                                      const std::vector<std::string>& more = {}) {
  std::vector<std::string> a = {
      "batch", routes.string(), "--base",    kSrc + "/scenarios/paper-l1000.json",
      "--out", out.string(),    "--threads", "1"};
  a.insert(a.end(), more.begin(), more.end());
  return a;
}

TEST(BatchCli, SigkillAtAnyPointThenResumeGivesTheUninterruptedResults) {
  TempDir d("batch_cli_kill");
  const fs::path routes = d.path / "r.jsonl", err = d.path / "err.txt";
  WriteText(routes, PipelineSet(true));
  const auto start = std::chrono::steady_clock::now();
  ASSERT_EQ(RunCliChild(PipelineArgs(routes, d.path / "ref"), err), 2) << ReadText(err);
  const auto run_time = std::chrono::steady_clock::now() - start;
  const std::string ref = ReadText(d.path / "ref" / "results.jsonl");
  const std::string summary = ReadText(d.path / "ref" / "summary.csv");
  ASSERT_EQ(LineEnds(ref).size(), 6u);
  // Killed at fractions of an uninterrupted run's time: before anything is written, between
  // lines, inside a candidate, after the last line. Wherever it lands, --resume must finish the
  // same run (the assertion holds for any moment, so a loaded machine only moves the moments).
  for (const double fraction : {0.0, 0.15, 0.35, 0.55, 0.8}) {
    SCOPED_TRACE("kill at " + std::to_string(fraction) + " of the run");
    const fs::path out = d.path / ("out" + std::to_string(fraction));
    const pid_t pid = StartCli(PipelineArgs(routes, out), err);
    std::this_thread::sleep_for(
        std::chrono::duration_cast<std::chrono::microseconds>(run_time * fraction));
    ::kill(pid, SIGKILL);
    const int code = Wait(pid);
    EXPECT_TRUE(code == 128 + SIGKILL || code == 2) << code;  // 2: it finished first
    const std::string left = ReadText(out / "results.jsonl");
    EXPECT_EQ(ref.compare(0, left.size(), left), 0);  // a prefix of the uninterrupted file
    EXPECT_EQ(RunCliChild(PipelineArgs(routes, out, {"--resume"}), err), 2) << ReadText(err);
    EXPECT_EQ(ReadText(out / "results.jsonl"), ref);
    EXPECT_EQ(ReadText(out / "summary.csv"), summary);
  }
}

TEST(BatchCli, ASecondWriterOnOneOutIsRefusedWithTheHoldersPid) {
  TempDir d("batch_cli_lock");
  const fs::path routes = d.path / "r.jsonl", out = d.path / "out";
  WriteText(routes, PipelineSet(false));
  // The first writer is stopped (SIGSTOP) as soon as it holds the lock, so that the others
  // certainly run while it is inside its batch: its run (about a second) is far longer than the
  // polling step.
  const pid_t first = StartCli(PipelineArgs(routes, out), d.path / "err1.txt");
  const std::string pid = std::to_string(first) + "\n";
  for (int i = 0; i < 20000 && ReadText(out / ".lock") != pid; ++i)
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  ASSERT_EQ(::kill(first, SIGSTOP), 0);
  ASSERT_EQ(ReadText(out / ".lock"), pid);
  // /proc/PID/stat reads "PID (NAME) STATE ...": T once the stop is delivered, Z had the
  // writer finished before it (the check would then prove nothing).
  std::string state;
  for (int i = 0; i < 2000 && state != "T"; ++i) {
    const std::string stat = ReadText(fs::path("/proc") / std::to_string(first) / "stat");
    const std::size_t paren = stat.rfind(')');
    state = paren == std::string::npos ? "" : stat.substr(paren + 2, 1);
    if (state != "T") std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  ASSERT_EQ(state, "T") << "the first writer must be stopped inside its run";
  // Two more writers, with and without --resume: each refused, naming the holder.
  const std::string busy = "error: " + out.string() +
                           " is in use by another acsroute process (pid " + std::to_string(first) +
                           ")\n";
  for (const char* option : {"--resume", "--shard=0/1"}) {
    const fs::path err = d.path / "err2.txt";
    EXPECT_EQ(RunCliChild(PipelineArgs(routes, out, {option}), err), 2);
    EXPECT_EQ(ReadText(err), busy);
  }
  ASSERT_EQ(::kill(first, SIGCONT), 0);
  EXPECT_EQ(Wait(first), 2) << ReadText(d.path / "err1.txt");  // 2: the error row
  // One writer's lines only: each candidate once.
  const std::string results = ReadText(out / "results.jsonl");
  std::vector<std::string> ids;
  std::istringstream in(results);
  for (std::string line; std::getline(in, line);) ids.push_back(json::parse(line).at("id"));
  std::sort(ids.begin(), ids.end());
  EXPECT_EQ(ids, (std::vector<std::string>{"bad", "l1000", "l2000", "l500", "l700", "momentum"}));
  // Released at exit: a later resume runs (and has nothing to compute).
  const fs::path err3 = d.path / "err3.txt";
  EXPECT_EQ(RunCliChild(PipelineArgs(routes, out, {"--resume"}), err3), 2);
  EXPECT_EQ(ReadText(err3), "");
  EXPECT_EQ(ReadText(out / "results.jsonl"), results);
}

}  // namespace
}  // namespace acsroute
