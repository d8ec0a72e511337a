// `formation report` and `--report`: each kind of page opened in headless Chromium
// (tests/report/browser_check.py), which checks that every image decoded, that nothing was
// fetched, and that nothing was logged as an error; the pages' content checked from the HTML.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "test_util.h"

namespace formation {
namespace {

namespace fs = std::filesystem;
using testing::CommandResult;
using testing::ReadFile;

const std::string kScenes = std::string(FORMATION_SOURCE_DIR) + "/scenes/";

struct BrowserVerdict {
  bool ok = false;
  int images = 0;
  std::string json;  // the checker's whole verdict, for failure messages
};

// Runs one of tests/report's browser checkers on `page` with `arguments`; its JSON verdict in
// `json`, and whether it exited 0 with "ok": true.
struct CheckerRun {
  bool ok = false;
  std::string json;
};

CheckerRun RunChecker(const char* script, const fs::path& page, const std::string& arguments) {
  const std::string command = "/usr/bin/python3 " + std::string(FORMATION_SOURCE_DIR) +
                              "/tests/report/" + script + " '" + page.string() + "' " +
                              arguments + " 2>&1";
  CheckerRun run;
  std::FILE* pipe = popen(command.c_str(), "r");
  char buffer[4096];
  while (size_t n = std::fread(buffer, 1, sizeof(buffer), pipe)) run.json.append(buffer, n);
  const int status = pclose(pipe);
  run.ok = WIFEXITED(status) && WEXITSTATUS(status) == 0 &&
           run.json.find("\"ok\": true") != std::string::npos;
  return run;
}

// Opens `page` in Chromium; the screenshot goes next to it (look at them: the path is printed).
BrowserVerdict OpenInBrowser(const fs::path& page) {
  const fs::path screenshot = page.parent_path() / (page.stem().string() + "_screenshot.png");
  const CheckerRun run = RunChecker("browser_check.py", page, "'" + screenshot.string() + "'");
  BrowserVerdict verdict;
  verdict.ok = run.ok;
  verdict.json = run.json;
  const size_t images = verdict.json.find("\"images\": ");
  if (images != std::string::npos) verdict.images = std::atoi(verdict.json.c_str() + images + 10);
  std::printf("screenshot: %s\n", screenshot.c_str());
  EXPECT_TRUE(fs::exists(screenshot)) << verdict.json;
  return verdict;
}

// What tests/report/replay_check.py saw using a page's 3-D replay: `checks` each "name": true
// or false, and the facts beside them, in `json`. Its pictures go next to the page.
struct ReplayVerdict {
  bool ok = false;
  std::string json;
  bool Check(const std::string& name) const {
    return json.find("\"" + name + "\": true") != std::string::npos;
  }
};

ReplayVerdict UseReplay(const fs::path& page, const std::string& flags = "") {
  const fs::path prefix = page.parent_path() / (page.stem().string() + "_replay");
  const CheckerRun run = RunChecker("replay_check.py", page, "'" + prefix.string() + "' " + flags);
  std::printf("replay pictures: %s_*.png\n", prefix.c_str());
  return {run.ok, run.json};
}

// The string literals of a piece of JSON, unescaped (sentences hold no \u escapes).
std::vector<std::string> JsonStrings(const std::string& json) {
  std::vector<std::string> strings;
  for (size_t at = json.find('"'); at != std::string::npos; at = json.find('"', at + 1)) {
    std::string text;
    for (++at; at < json.size() && json[at] != '"'; ++at) {
      if (json[at] == '\\' && at + 1 < json.size()) ++at;
      text += json[at];
    }
    strings.push_back(text);
  }
  return strings;
}

// Everything the page points at is inside it: no URL but data: URIs and relative links. (The
// inlined three.js names XML namespaces by URL; the browser checks see that nothing is fetched.)
void ExpectSelfContained(const std::string& html) {
  for (const char* remote : {"src=\"http", "href=\"http", "url(http", "src=\"/", "src=\"file:",
                             "<link", "<script src"}) {
    EXPECT_EQ(html.find(remote), std::string::npos) << remote;
  }
  EXPECT_NE(html.find("src=\"data:image/png;base64,"), std::string::npos);
}

TEST(Report, ARunPageShowsItsResultTablesFiguresFramesAndPreview) {
  const fs::path out = testing::FreshTempDirectory("report_run");
  const CommandResult run = testing::RunFormation(
      "run " + kScenes + "paper_square.yaml --duration 8 --out " + out.string() + " --frames " +
      (out / "frames").string() + " --fps 5 --size 320x180 --report");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("wrote " + (out / "report.html").string()), std::string::npos)
      << run.output;
  const std::string html = ReadFile(out / "report.html");
  ExpectSelfContained(html);
  EXPECT_NE(html.find("<title>paper-square [ideal]</title>"), std::string::npos);
  EXPECT_NE(html.find("on the ideal backend: ok at t = 8 s"), std::string::npos);
  for (const char* robot : {"leader", "f1", "f2", "f3"}) {
    EXPECT_NE(html.find("<td>" + std::string(robot) + "</td>"), std::string::npos) << robot;
  }
  // Four figures, the strip of six frames, and the preview: 41 frames at 5 fps over 8 s.
  EXPECT_NE(html.find("paths and the formation"), std::string::npos);
  EXPECT_NE(html.find("t = 8 s</figcaption>"), std::string::npos);
  EXPECT_NE(html.find("(41 of the 41 frames in frames/)"), std::string::npos);
  const BrowserVerdict verdict = OpenInBrowser(out / "report.html");
  EXPECT_TRUE(verdict.ok) << verdict.json;
  EXPECT_EQ(verdict.images, 4 + 6 + 41) << verdict.json;
  EXPECT_NE(verdict.json.find("\"sorted\": true"), std::string::npos) << verdict.json;
  EXPECT_NE(verdict.json.find("\"slider\": true"), std::string::npos) << verdict.json;
}

// The paper scene's whole minute: the page opens with its replay, which shows the moment a link
// names (#t=2, then #t=40: other pictures), chases a robot a link names, steps and plays from
// the keyboard, is sought by a click on a figure, and fetches nothing; without WebGL it says
// so in its place while its clock, slider and the figures' cursors still work.
TEST(Report, ThePaperScenesPageOpensWithAReplayOfAnyMoment) {
  const fs::path out = testing::FreshTempDirectory("report_replay");
  const CommandResult run = testing::RunFormation("run " + kScenes + "paper_square.yaml -q --out " +
                                                  out.string() + " --report");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const std::string html = ReadFile(out / "report.html");
  ExpectSelfContained(html);
  EXPECT_LT(fs::file_size(out / "report.html"), 8u << 20);  // the bound: 8 MB
  EXPECT_LT(html.find("id=\"replay\""), html.find("<h2>Robots</h2>"));
  EXPECT_NE(html.find("data-time-axis="), std::string::npos);
  EXPECT_NE(html.find("The replay holds every logged sample"), std::string::npos);
  const ReplayVerdict verdict = UseReplay(out / "report.html");
  EXPECT_TRUE(verdict.ok) << verdict.json;
  for (const char* check :
       {"time_from_fragment", "time_from_new_fragment", "slider_follows", "moments_differ",
        "pictures_show_things", "legend_toggles_each_backend", "camera_from_fragment",
        "arrow_steps_one_sample", "space_plays_and_pauses", "figure_click_seeks",
        "nothing_fetched", "no_errors"}) {
    EXPECT_TRUE(verdict.Check(check)) << check << ": " << verdict.json;
  }
  EXPECT_NE(verdict.json.find("\"replay_time_later\": \"40.00\""), std::string::npos)
      << verdict.json;
  EXPECT_TRUE(fs::exists(out / "report_replay_t2.png"));
  EXPECT_TRUE(fs::exists(out / "report_replay_t40.png"));

  const ReplayVerdict blind = UseReplay(out / "report.html", "--no-webgl");
  EXPECT_TRUE(blind.ok) << blind.json;
  for (const char* check : {"says_why_no_replay", "time_from_fragment", "time_from_new_fragment",
                            "slider_follows", "space_plays_and_pauses", "figure_click_seeks",
                            "no_errors"}) {
    EXPECT_TRUE(blind.Check(check)) << check << ": " << blind.json;
  }
}

// Written where three.js is not installed, the page says so in the replay's place, and its
// clock, slider and cursors work as without WebGL.
TEST(Report, APageWrittenWithoutThreeJsSaysSoAndKeepsItsClock) {
  const fs::path out = testing::FreshTempDirectory("report_replay_no_three");
  ASSERT_EQ(testing::RunFormation("run " + kScenes + "paper_square.yaml --duration 12 -q --out " +
                                  out.string())
                .exit_code,
            0);
  const CommandResult report =
      testing::RunFormation("report -q " + out.string(), "FORMATION_THREE_DIR=/nonexistent");
  ASSERT_EQ(report.exit_code, 0) << report.output;
  const ReplayVerdict verdict = UseReplay(out / "report.html");
  EXPECT_TRUE(verdict.ok) << verdict.json;
  EXPECT_TRUE(verdict.Check("says_why_no_replay")) << verdict.json;
  EXPECT_NE(verdict.json.find("three.js was not installed"), std::string::npos) << verdict.json;
  EXPECT_NE(verdict.json.find("\"webgl\": false"), std::string::npos) << verdict.json;
}

// A mixed formation: each robot drawn with its own model's meshes.
TEST(Report, AMixedFormationsReplayDrawsEachRobotAsItself) {
  const fs::path out = testing::FreshTempDirectory("report_replay_mixed");
  const CommandResult run = testing::RunFormation(
      "run " + kScenes + "mixed_pioneer_turtlebots.yaml --duration 6 -q --out " + out.string() +
      " --report");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const ReplayVerdict verdict = UseReplay(out / "report.html");
  EXPECT_TRUE(verdict.ok) << verdict.json;
  // describe(): each robot's model and the vertices its chassis is drawn with.
  const auto drawn = [&](const std::string& robot) {
    const size_t at = verdict.json.find("{\"name\": \"" + robot + "\", \"model\": \"");
    if (at == std::string::npos) return std::string("not drawn");
    return verdict.json.substr(at, verdict.json.find('}', at) - at);
  };
  const std::string pioneer = drawn("pioneer"), waffle = drawn("waffle"),
                    left = drawn("burger_left"), right = drawn("burger_right");
  EXPECT_NE(pioneer.find("pioneer"), std::string::npos) << pioneer;
  EXPECT_NE(waffle.find("waffle"), std::string::npos) << waffle;
  EXPECT_NE(left.find("burger"), std::string::npos) << left;
  // The same model, the same mesh; other models, other meshes.
  const auto vertices = [](const std::string& entry) {
    const size_t at = entry.find("\"vertices\": ");
    return at == std::string::npos ? -1 : std::atoi(entry.c_str() + at + 12);
  };
  EXPECT_EQ(vertices(left), vertices(right)) << left << right;
  EXPECT_NE(vertices(pioneer), vertices(waffle));
  EXPECT_NE(vertices(pioneer), vertices(left));
  EXPECT_NE(vertices(waffle), vertices(left));
  EXPECT_GT(vertices(left), 0);
}

// A thousand robots: the page still opens and its replay works, drawn as a crowd (instanced,
// trails thinned). How fast it plays is a benchmark's number (tools/bench_replay.sh).
TEST(Report, AThousandRobotReplayStillOpens) {
  const fs::path out = testing::FreshTempDirectory("report_replay_crowd");
  fs::create_directories(out);
  {
    // The benchmarks' lattice: a leader on a straight line, 999 followers behind it.
    std::FILE* file = std::fopen((out / "crowd.yaml").c_str(), "w");
    ASSERT_NE(file, nullptr);
    std::fprintf(file,
                 "name: crowd\ntime: {duration: 4, dt: 0.01, log_every: 0.01}\n"
                 "leader: {name: leader, start: {x: 0, y: 0, v: 0.5, theta: 0}, "
                 "path: {x: \"0.5*t\", y: \"0\"}}\nfollowers:\n");
    for (int i = 0; i < 999; ++i) {
      const double back = 1.2 * (1 + i / 32), side = 1.2 * (i % 32 - 16);
      std::fprintf(file,
                   "  - {name: f%d, distance: %.9g, angle: %.9g, start: {x: %.9g, y: %.9g, v: 0.5, "
                   "theta: 0}}\n",
                   i, std::hypot(back, side), std::atan2(-side, back), -back, side);
    }
    std::fclose(file);
  }
  const CommandResult run = testing::RunFormation("run " + (out / "crowd.yaml").string() +
                                                  " -q --out " + (out / "run").string() +
                                                  " --report");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const ReplayVerdict verdict = UseReplay(out / "run" / "report.html");
  EXPECT_TRUE(verdict.ok) << verdict.json.substr(0, 4000);
  // 1000 chassis, 2000 wheels and 999 slot rings: instances, not meshes of their own.
  EXPECT_NE(verdict.json.find("\"instances\": 3999,"), std::string::npos)
      << verdict.json.substr(0, 2000);
  EXPECT_EQ(verdict.json.find("\"trailEvery\": 1,"), std::string::npos) << "trails not thinned";
}

TEST(Report, AComparisonPageLeadsWithTheDifferencesInWords) {
  const fs::path out = testing::FreshTempDirectory("report_compare");
  const CommandResult compare = testing::RunFormation(
      "compare " + kScenes + "paper_square_limited.yaml --duration 12 -q --out " + out.string());
  ASSERT_EQ(compare.exit_code, 0) << compare.output;
  const CommandResult report = testing::RunFormation("report " + out.string() + " --gl egl");
  ASSERT_EQ(report.exit_code, 0) << report.output;
  const std::string html = ReadFile(out / "report.html");
  ExpectSelfContained(html);
  // Every sentence of comparison.json's differences, in order, before the tables.
  const std::string json = ReadFile(out / "comparison.json");
  const size_t list = json.find("\"differences\": [");
  ASSERT_NE(list, std::string::npos);
  const std::string differences = json.substr(list, json.find(']', list) - list);
  int sentences = 0;
  size_t last = 0;
  for (const std::string& sentence : JsonStrings(differences)) {
    if (sentence == "differences") continue;
    // As the page escapes it (Python's html.escape).
    std::string escaped;
    for (const char c : sentence) escaped += c == '\'' ? std::string("&#x27;") : std::string(1, c);
    const size_t at = html.find(escaped);
    ASSERT_NE(at, std::string::npos) << sentence;
    EXPECT_GT(at, last) << sentence;
    last = at;
    ++sentences;
  }
  EXPECT_GT(sentences, 0) << "the limited scene departs from the ideal model: " << differences;
  EXPECT_LT(last, html.find("Deviation between the backends"));
  EXPECT_NE(html.find("Both runs, side by side"), std::string::npos);
  const BrowserVerdict verdict = OpenInBrowser(out / "report.html");
  EXPECT_TRUE(verdict.ok) << verdict.json;
  // deviation; each side's paths and distances; the overlaid four; six frames.
  EXPECT_EQ(verdict.images, 1 + 2 * 2 + 4 + 6) << verdict.json;
  EXPECT_NE(verdict.json.find("\"sorted\": true"), std::string::npos) << verdict.json;
}

// Four backends: each further backend's differences and the three engines' verdict on the page,
// in words, before the tables; every backend side by side; the page opens in a browser.
TEST(Report, AFourBackendComparisonPageSaysWhichDeparturesAreTheEngines) {
  const fs::path out = testing::FreshTempDirectory("report_compare_four");
  const CommandResult compare =
      testing::RunFormation("compare " + kScenes +
                            "paper_square_limited.yaml --duration 3 --backends ideal,bullet,ode,mujoco "
                            "-q --out " +
                            out.string());
  ASSERT_EQ(compare.exit_code, 0) << compare.output;
  const CommandResult report = testing::RunFormation("report " + out.string() + " --gl egl");
  ASSERT_EQ(report.exit_code, 0) << report.output;
  const std::string html = ReadFile(out / "report.html");
  ExpectSelfContained(html);
  const size_t tables = html.find("Deviation between the backends");
  const size_t further = html.find("<h2>Where ode departs from ideal</h2>");
  const size_t third = html.find("<h2>Where mujoco departs from ideal</h2>");
  const size_t verdict = html.find("<h2>Physics or the engine? (bullet, ode, mujoco)</h2>");
  ASSERT_NE(further, std::string::npos);
  ASSERT_NE(third, std::string::npos);
  EXPECT_LT(third, tables);
  ASSERT_NE(verdict, std::string::npos);
  EXPECT_LT(further, tables);
  EXPECT_LT(verdict, tables);
  for (const std::string& sentence : JsonStrings(ReadFile(out / "engines.json"))) {
    if (sentence.find("under ") == std::string::npos) continue;  // keys and engine names
    std::string escaped;
    for (const char c : sentence) escaped += c == '\'' ? std::string("&#x27;") : std::string(1, c);
    EXPECT_NE(html.find(escaped), std::string::npos) << sentence;
  }
  for (const char* side : {"<h3>ideal ", "<h3>bullet ", "<h3>ode ", "<h3>mujoco "}) {
    EXPECT_NE(html.find(side), std::string::npos) << side;
  }
  EXPECT_TRUE(OpenInBrowser(out / "report.html").ok);
  // One replay of all four, bullet solid, the others as ghosts in the order and shades of
  // `formation render`: each drawn, and each hidden by its legend switch.
  const ReplayVerdict replay = UseReplay(out / "report.html");
  EXPECT_TRUE(replay.ok) << replay.json;
  EXPECT_TRUE(replay.Check("legend_toggles_each_backend")) << replay.json;
  size_t last = 0;
  for (const char* run : {"\"name\": \"bullet\", \"label\": \"bullet\"",
                          "\"name\": \"ideal\", \"label\": \"ideal model faint\"",
                          "\"name\": \"ode\", \"label\": \"ode half\"",
                          "\"name\": \"mujoco\", \"label\": \"mujoco dark\""}) {
    const size_t at = replay.json.find(run);
    EXPECT_NE(at, std::string::npos) << run << ": " << replay.json;
    EXPECT_GT(at, last) << run;
    last = at;
    const std::string name = std::string(run).substr(9, std::string(run).find('"', 9) - 9);
    EXPECT_NE(replay.json.find("\"" + name + "\": {\"changed\": "), std::string::npos) << name;
  }
}

TEST(Report, ASweepPageHasItsFiguresPointsAndWorstCasesLinked) {
  const fs::path out = testing::FreshTempDirectory("report_sweep");
  const fs::path sweep = out / "small.yaml";
  fs::create_directories(out);
  {
    std::FILE* file = std::fopen(sweep.c_str(), "w");
    ASSERT_NE(file, nullptr) << sweep;
    std::fprintf(file,
                 "name: small-study\nscene: %spaper_square.yaml\nbackends: [ideal]\n"
                 "set:\n  time.duration: 3\ngrid:\n  controller.k: [1, 2]\n  amp: [0.0, 3.0]\n"
                 "template:\n  disturbance.v: \"{amp}*sin(t)\"\noutputs: summary\n",
                 kScenes.c_str());
    std::fclose(file);
  }
  const CommandResult run = testing::RunFormation("sweep " + sweep.string() + " -q --out " +
                                                  (out / "sweep").string() + " --report");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const std::string html = ReadFile(out / "sweep" / "report.html");
  ExpectSelfContained(html);
  EXPECT_NE(html.find("<title>sweep small-study</title>"), std::string::npos);
  EXPECT_NE(html.find("4 cases, 4 runs"), std::string::npos);
  EXPECT_NE(html.find("<th>controller.k</th>"), std::string::npos);
  EXPECT_NE(html.find("<th>amp</th>"), std::string::npos);
  // Every worst case links to its directory, which exists (cases/0 ... cases/3 here).
  int links = 0;
  const std::string link = "href=\"cases/";
  for (size_t at = html.find(link); at != std::string::npos; at = html.find(link, at + 1)) {
    const size_t begin = at + 6, end = html.find('"', begin);
    const std::string target = html.substr(begin, end - begin);  // cases/N/ideal/
    ASSERT_GT(target.size(), 7u) << target;
    EXPECT_EQ(target.substr(target.size() - 7), "/ideal/") << target;
    EXPECT_TRUE(fs::is_directory(out / "sweep" / target)) << target;
    ++links;
  }
  EXPECT_EQ(links, 4);
  // A case of a sweep that kept summaries only has no trajectory to replay: its page says so.
  const CommandResult case_page = testing::RunFormation("report -q " + (out / "sweep" / "cases" / "0" / "ideal").string());
  ASSERT_EQ(case_page.exit_code, 0) << case_page.output;
  const std::string case_html = ReadFile(out / "sweep" / "cases" / "0" / "ideal" / "report.html");
  EXPECT_NE(case_html.find("No replay: the run logged no trajectory"), std::string::npos);
  EXPECT_EQ(case_html.find("id=\"replay-data\""), std::string::npos);
  // The sweep's page links a case's own page once it exists.
  ASSERT_EQ(testing::RunFormation("report -q " + (out / "sweep").string()).exit_code, 0);
  EXPECT_NE(ReadFile(out / "sweep" / "report.html").find("href=\"cases/0/ideal/report.html\""),
            std::string::npos);
  const BrowserVerdict verdict = OpenInBrowser(out / "sweep" / "report.html");
  EXPECT_TRUE(verdict.ok) << verdict.json;
  EXPECT_GE(verdict.images, 2) << verdict.json;  // the success map and one curve at least
  EXPECT_NE(verdict.json.find("\"sorted\": true"), std::string::npos) << verdict.json;
}

// --open prints the page's URL (with #t= from --at) and hands it to xdg-open where there is a
// desktop; here a stand-in xdg-open on PATH writes down what it was given.
TEST(Report, OpenPrintsThePagesUrlAndOpensItOnADesktop) {
  const fs::path out = testing::FreshTempDirectory("report_open");
  const fs::path run = out / "a run";  // a space, percent-encoded in the URL
  ASSERT_EQ(testing::RunFormation("run " + kScenes + "paper_square.yaml --duration 2 -q --out '" +
                                  run.string() + "'")
                .exit_code,
            0);
  const std::string url =
      "file://" + (out / "a%20run" / "report.html").lexically_normal().string() + "#t=1.5";
  const CommandResult headless =
      testing::RunFormation("report -q '" + run.string() + "' --open --at 1.5",
                            "env -u DISPLAY -u WAYLAND_DISPLAY");
  ASSERT_EQ(headless.exit_code, 0) << headless.output;
  EXPECT_NE(headless.output.find(url + "\n"), std::string::npos) << headless.output;
  EXPECT_NE(headless.output.find("no desktop here"), std::string::npos) << headless.output;
  const fs::path bin = out / "bin";
  fs::create_directories(bin);
  {
    std::FILE* opener = std::fopen((bin / "xdg-open").c_str(), "w");
    ASSERT_NE(opener, nullptr);
    std::fprintf(opener, "#!/bin/sh\necho \"$@\" > '%s'\n", (out / "opened").c_str());
    std::fclose(opener);
    fs::permissions(bin / "xdg-open", fs::perms::owner_all);
  }
  const CommandResult desktop = testing::RunFormation(
      "report -q '" + run.string() + "' --open --at 1.5",
      "DISPLAY=:7 PATH='" + bin.string() + "':\"$PATH\"");
  ASSERT_EQ(desktop.exit_code, 0) << desktop.output;
  EXPECT_EQ(ReadFile(out / "opened"), url + "\n");
  EXPECT_EQ(desktop.output.find("no desktop"), std::string::npos) << desktop.output;
  // --at alone would be ignored: it is refused instead.
  const CommandResult alone = testing::RunFormation("report -q '" + run.string() + "' --at 1.5");
  EXPECT_EQ(alone.exit_code, 1);
  EXPECT_NE(alone.output.find("--at requires --open"), std::string::npos) << alone.output;
}

TEST(Report, FiguresAreRedrawnWhenTheRunIsNewer) {
  const fs::path out = testing::FreshTempDirectory("report_stale");
  const std::string run = "run " + kScenes + "paper_square.yaml -q --force --out " + out.string();
  ASSERT_EQ(testing::RunFormation(run + " --duration 2 --report").exit_code, 0);
  const std::string first = ReadFile(out / "trajectories.png");
  ASSERT_FALSE(first.empty());
  ASSERT_EQ(testing::RunFormation(run + " --duration 3").exit_code, 0);
  ASSERT_EQ(testing::RunFormation("report -q " + out.string()).exit_code, 0);
  EXPECT_NE(ReadFile(out / "trajectories.png"), first);
  EXPECT_NE(ReadFile(out / "report.html").find("ok at t = 3 s"), std::string::npos);
}

TEST(Report, AnUnstableRunStillGetsItsPageAndKeepsItsExitCode) {
  const fs::path out = testing::FreshTempDirectory("report_unstable");
  // A gain of 10^6 at dt = 0.05 s diverges (as in the CLI's test of unstable runs).
  const CommandResult run = testing::RunFormation(
      "run " + kScenes + "paper_square.yaml --dt 0.05 --log-every 0.05 -q --out " + out.string() +
      " --set controller.k=1e6 --report");
  ASSERT_EQ(run.exit_code, 3) << run.output;
  const std::string html = ReadFile(out / "report.html");
  EXPECT_NE(html.find("badge bad\">unstable"), std::string::npos) << html.substr(0, 2000);
  // Its robots flew kilometres: the replay still opens, draws them and works (the grid stays
  // 400 m around the start, the camera's far plane reaches them).
  const ReplayVerdict verdict = UseReplay(out / "report.html");
  EXPECT_TRUE(verdict.ok) << verdict.json;
}

TEST(Report, SomethingThatIsNoRunIsRefusedClearly) {
  const fs::path out = testing::FreshTempDirectory("report_bad");
  fs::create_directories(out);
  const CommandResult empty = testing::RunFormation("report " + out.string());
  EXPECT_EQ(empty.exit_code, 1);
  EXPECT_NE(empty.output.find("not a run, comparison or sweep directory"), std::string::npos)
      << empty.output;
  EXPECT_FALSE(fs::exists(out / "report.html"));
  EXPECT_TRUE(fs::is_empty(out));  // not even the lock file
  const CommandResult missing = testing::RunFormation("report /nonexistent_dir");
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.output.find("/nonexistent_dir"), std::string::npos) << missing.output;
}

}  // namespace
}  // namespace formation
