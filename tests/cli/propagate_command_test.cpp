// End-to-end tests of `acsroute propagate`: JSON keys, CSV rows, exit codes, a scenario without a
// route, bad "propagation" sections (exit 2 naming file and JSON path), and constant memory in
// the span (peak RSS of the process).
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_runner.hpp"
#include "test_util.hpp"

namespace {

using acsroute::testing::RunCli;
using acsroute::testing::RunResult;

const std::string kSrc = ACSROUTE_SOURCE_DIR;

nlohmann::json PaperScenario() {
  std::ifstream in(kSrc + "/scenarios/paper-l1000.json");
  return nlohmann::json::parse(in);
}

std::string WriteScenario(const acsroute::test_util::TempDir& dir, const nlohmann::json& j,
                          const std::string& name = "s.json") {
  const std::filesystem::path p = dir.path / name;
  std::ofstream(p) << j.dump(2);
  return p.string();
}

TEST(PropagateCommand, JsonKeysAndAScenarioWithoutARoute) {
  acsroute::test_util::TempDir dir("propagate_json");
  nlohmann::json j = PaperScenario();
  j.erase("route");
  j.erase("control");
  j["propagation"] = {{"euler_deg", {0, 5, 0}}, {"step_s", 0.5}, {"output_interval_s", 10}};
  const RunResult r = RunCli("propagate " + WriteScenario(dir, j) + " --duration 600 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json out = nlohmann::json::parse(r.out);
  for (const char* key : {"scenario",
                          "frame",
                          "gravity_gradient",
                          "aerodynamic",
                          "start_s",
                          "end_s",
                          "duration_s",
                          "step_s",
                          "output_interval_s",
                          "steps",
                          "rows",
                          "wheel_momenta_Nms",
                          "initial_q_IB_wxyz",
                          "initial_w_IB_B_rad_s",
                          "final_q_IB_wxyz",
                          "final_w_IB_B_rad_s",
                          "final_euler_321_BL_rad",
                          "final_w_LB_B_rad_s",
                          "max_rate_rad_s",
                          "H0_I_Nms",
                          "H_final_I_Nms",
                          "max_momentum_drift_Nms",
                          "kinetic_energy0_J",
                          "kinetic_energy_final_J",
                          "max_energy_drift_J"})
    EXPECT_TRUE(out.contains(key)) << key;
  EXPECT_EQ(out.size(), 25u);
  EXPECT_EQ(out["frame"], "lvlh");
  EXPECT_EQ(out["duration_s"].get<double>(), 600.0);  // --duration
  EXPECT_EQ(out["steps"], 1200);                      // 600 s / 0.5 s
  EXPECT_EQ(out["rows"], 61);                         // 0, 10, ..., 600 s
  EXPECT_EQ(out["initial_q_IB_wxyz"].size(), 4u);
  EXPECT_EQ(out["wheel_momenta_Nms"].size(), 3u);
  // The text summary.
  const RunResult t = RunCli("propagate " + WriteScenario(dir, j) + " --duration 60");
  ASSERT_EQ(t.code, 0) << t.err;
  EXPECT_NE(t.out.find("verdict: ok"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("gravity gradient, aerodynamic"), std::string::npos) << t.out;
}

TEST(PropagateCommand, CsvHasHeaderAndOneRowPerInterval) {
  acsroute::test_util::TempDir dir("propagate_csv");
  const std::string csv = (dir.path / "p.csv").string();
  const RunResult r =
      RunCli("propagate " + kSrc + "/scenarios/paper-l1000.json --duration 100.5 --csv " + csv);
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(csv);
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(
      header,
      "t_s,q_IB_w,q_IB_x,q_IB_y,q_IB_z,w_IB_B_x_rad_s,w_IB_B_y_rad_s,w_IB_B_z_rad_s,"
      "roll_BL_rad,pitch_BL_rad,yaw_BL_rad,w_LB_B_x_rad_s,w_LB_B_y_rad_s,w_LB_B_z_rad_s,H_I_x_Nms,"
      "H_I_y_Nms,H_I_z_Nms,kinetic_energy_J,M_gg_x_Nm,M_gg_y_Nm,M_gg_z_Nm,M_aero_x_Nm,"
      "M_aero_y_Nm,M_aero_z_Nm");
  int rows = 0;
  std::string last;
  while (std::getline(in, line)) {
    ++rows;
    last = line;
  }
  EXPECT_EQ(rows, 102);  // 0, 1, ..., 100 s and the end, 100.5 s
  EXPECT_EQ(last.rfind("100.5,", 0), 0u) << last;
  EXPECT_FALSE(std::filesystem::exists(csv + ".partial"));
}

TEST(PropagateCommand, BadPropagationSectionIsExitCode2NamingFileAndPath) {
  acsroute::test_util::TempDir dir("propagate_bad");
  struct Case {
    nlohmann::json section;
    std::string message;
  };
  const std::string file = (dir.path / "s.json").string();
  const Case cases[] = {
      {{{"step_s", 0}}, file + ": propagation.step_s: expected a number in [1e-06, 100], found 0"},
      {{{"frame", "orbital"}}, file + ": propagation.frame: expected one of"},
      {{{"q_FB_wxyz", {1, 0, 0, 0}}, {"euler_deg", {0, 0, 0}}}, file + ": propagation"},
      {{{"q_FB_wxyz", {2, 0, 0, 0}}},
       file +
           ": propagation.q_FB_wxyz: expected a unit quaternion [w, x, y, z] (norm within 1e-6 of "
           "1), found norm 2"},
      {{{"wheel_momenta_Nms", {0, 0}}},
       file + ": propagation.wheel_momenta_Nms: expected one "
              "momentum per wheel (3 wheels)"},
      {{{"euler_sequence", "321"}}, file + ": propagation.euler_sequence: applies only with"},
      {{{"rate_rad_s", {0, 0}}}, file + ": propagation.rate_rad_s: expected a rate w_FB_B"},
      {{{"duration_s", 1e5}, {"step_s", 1e-6}},
       file + ": propagation.step_s: the propagation would take 1e+11 RK4 steps"},
      {{{"spin_rate", 1}}, file + ": propagation: unknown key 'spin_rate'"},
  };
  for (const Case& c : cases) {
    nlohmann::json j = PaperScenario();
    j["propagation"] = c.section;
    WriteScenario(dir, j);
    const RunResult r = RunCli("propagate " + file);
    EXPECT_EQ(r.code, 2) << c.section.dump();
    EXPECT_NE(r.err.find("error: " + c.message), std::string::npos) << c.section.dump() << "\n"
                                                                    << r.err;
  }
  // A bad --duration is refused by the option check.
  const RunResult d = RunCli("propagate " + kSrc + "/scenarios/paper-l1000.json --duration 0");
  EXPECT_EQ(d.code, 2);
  EXPECT_NE(d.err.find("--duration"), std::string::npos) << d.err;
  // The imaging commands still require the route.
  nlohmann::json j = PaperScenario();
  j.erase("route");
  WriteScenario(dir, j);
  const RunResult s = RunCli("reference " + file);
  EXPECT_EQ(s.code, 2);
  EXPECT_NE(s.err.find("route"), std::string::npos) << s.err;
}

// Peak resident set size [KiB] of `acsroute ARGS` (stdout and stderr discarded), from the
// child's rusage.
long PeakRssKiB(const std::string& args) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    // Under AddressSanitizer freed memory waits in a quarantine (256 MB by default) before it
    // is reused, so the peak RSS would measure the quarantine, not what the program keeps:
    // without it the sanitizer still checks every access and leak, and memory is reused.
    const std::string cmd = std::string("ASAN_OPTIONS=\"${ASAN_OPTIONS:+$ASAN_OPTIONS:}") +
                            "quarantine_size_mb=0\" exec " + ACSROUTE_CLI_PATH + " " + args +
                            " >/dev/null 2>&1";
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int status = 0;
  struct rusage ru {};
  ::wait4(pid, &status, 0, &ru);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << args;
  return ru.ru_maxrss;
}

TEST(PropagateCommand, MemoryDoesNotGrowWithTheSpan) {
  // 600 s and 30 000 s at the default 1 s output interval and 0.1 s step, rows streamed to a
  // CSV: 601 against 30 001 rows. Anything kept per row would add at least
  // 30 000 x sizeof(PropagationRow) (~260 B) = 7.8 MB, and the CSV text held in memory ~10 MB;
  // the constant-memory loop adds nothing but the allocator's and the 64 KiB write buffer's
  // noise. The peak RSS of the long run must be within 4 MiB of the short one's.
  acsroute::test_util::TempDir dir("propagate_rss");
  const std::string base = "propagate " + kSrc + "/scenarios/paper-l1000.json --csv ";
  const long short_run = PeakRssKiB(base + (dir.path / "a.csv").string() + " --duration 600");
  const long long_run = PeakRssKiB(base + (dir.path / "b.csv").string() + " --duration 30000");
  EXPECT_GT(short_run, 0);
  EXPECT_LT(long_run, short_run + 4 * 1024)
      << "600 s: " << short_run << " KiB, 30000 s: " << long_run << " KiB";
  EXPECT_GT(std::filesystem::file_size(dir.path / "b.csv"),
            40 * std::filesystem::file_size(dir.path / "a.csv"));
}

}  // namespace
