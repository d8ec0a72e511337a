// Determinism goldens: hashes of what the paper scene produces on each backend, and of
// rendered frames. They change only when results change; when that is on purpose, update
// them with tools/update_goldens.sh and say why in the commit.

#include <gtest/gtest.h>
#include <png.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "common/hash.h"
#include "test_util.h"

namespace formation {
namespace {

namespace fs = std::filesystem;

const fs::path kGoldens = fs::path(FORMATION_SOURCE_DIR) / "tests" / "golden" / "hashes.txt";
const std::string kScenes = std::string(FORMATION_SOURCE_DIR) + "/scenes/";

const fs::path kGoldenFrame =
    fs::path(FORMATION_SOURCE_DIR) / "tests" / "golden" / "frame_paper_square_t2_top_320x180.png";

using testing::ReadFile;

struct PixelDifference {
  double differing_fraction = 1.0;     // pixels with a channel more than 24 levels off
  double mean_level_difference = 255;  // over every channel of every pixel
};

std::vector<unsigned char> DecodeRgba(const fs::path& path, png_uint_32* width,
                                      png_uint_32* height) {
  png_image image;
  std::memset(&image, 0, sizeof(image));
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&image, path.c_str())) return {};
  image.format = PNG_FORMAT_RGBA;
  std::vector<unsigned char> pixels(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, pixels.data(), 0, nullptr)) return {};
  *width = image.width;
  *height = image.height;
  return pixels;
}

PixelDifference ComparePixels(const fs::path& a, const fs::path& b) {
  png_uint_32 width_a = 0, height_a = 0, width_b = 0, height_b = 0;
  const std::vector<unsigned char> first = DecodeRgba(a, &width_a, &height_a);
  const std::vector<unsigned char> second = DecodeRgba(b, &width_b, &height_b);
  PixelDifference difference;
  if (first.empty() || width_a != width_b || height_a != height_b) return difference;
  long differing = 0;
  double total = 0.0;
  for (size_t pixel = 0; pixel < first.size(); pixel += 4) {
    int worst = 0;
    for (size_t c = pixel; c < pixel + 4; ++c) {
      const int delta = std::abs(int{first[c]} - int{second[c]});
      worst = std::max(worst, delta);
      total += delta;
    }
    if (worst > 24) ++differing;
  }
  difference.differing_fraction =
      static_cast<double>(differing) / (static_cast<double>(first.size()) / 4.0);
  difference.mean_level_difference = total / static_cast<double>(first.size());
  return difference;
}

int Formation(const std::string& arguments, const std::string& environment = "") {
  return testing::RunFormation(arguments, environment).exit_code;
}

// What libm_fingerprint prints under `environment`: which variants of libm this host runs.
std::string LibmFingerprint(const std::string& environment = "") {
  const std::string command = environment + " " + FORMATION_LIBM_FINGERPRINT;
  std::FILE* pipe = popen(command.c_str(), "r");
  char buffer[64] = {};
  const size_t n = std::fread(buffer, 1, sizeof(buffer) - 1, pipe);
  pclose(pipe);
  std::string text(buffer, n);
  while (!text.empty() && text.back() == '\n') text.pop_back();
  return "libm=" + text;
}

// name -> (hash, rest of the line)
std::map<std::string, std::pair<std::string, std::string>> ReadGoldens() {
  std::map<std::string, std::pair<std::string, std::string>> goldens;
  std::ifstream file(kGoldens);
  for (std::string line; std::getline(file, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string name, hash, rest;
    fields >> name >> hash;
    std::getline(fields, rest);
    goldens[name] = {hash, rest.empty() ? "" : rest.substr(1)};
  }
  return goldens;
}

void Check(const std::string& name, const std::string& hash, const std::string& note = "") {
  if (std::getenv("FORMATION_UPDATE_GOLDENS")) {
    auto goldens = ReadGoldens();
    goldens[name] = {hash, note};
    std::ofstream file(kGoldens);
    file << "# Determinism goldens (tests/golden/golden_test.cc). Update on purpose with\n"
            "# tools/update_goldens.sh; the commit says why the numbers changed.\n";
    for (const auto& [key, value] : goldens) {
      file << key << " " << value.first << (value.second.empty() ? "" : " " + value.second) << "\n";
    }
    return;
  }
  const auto goldens = ReadGoldens();
  const auto it = goldens.find(name);
  ASSERT_NE(it, goldens.end()) << name << " has no golden; run tools/update_goldens.sh";
  EXPECT_EQ(hash, it->second.first)
      << name << " changed. If that is intended, run tools/update_goldens.sh and commit "
      << "tests/golden/hashes.txt with the reason.";
}

// Positions of every robot at every whole half second: what a host whose libm differs from
// the recording one is held to.
struct Sample {
  double x = 0, y = 0;
};
std::map<std::string, Sample> Samples(const fs::path& trajectory) {
  const testing::CsvTable table = testing::ReadCsv(trajectory);
  const size_t t = table.Column("t"), robot = table.Column("robot"), x = table.Column("x"),
               y = table.Column("y");
  std::map<std::string, Sample> samples;
  for (const auto& row : table.rows) {
    const double time = std::stod(row[t]);
    if (std::abs(time * 2 - std::round(time * 2)) > 1e-9) continue;
    samples[row[t] + "," + row[robot]] = {std::stod(row[x]), std::stod(row[y])};
  }
  return samples;
}

void WriteSamples(const std::map<std::string, Sample>& samples, const fs::path& path) {
  std::ofstream file(path);
  file << "t,robot,x,y\n";
  file.precision(17);
  for (const auto& [key, sample] : samples) file << key << "," << sample.x << "," << sample.y << "\n";
}

// Within these of the recorded positions on a host whose libm is not the recording one's.
// glibc picks its sin, atan2, exp ... by the CPU (with FMA or without), and the variants
// differ in the last bit. On the ideal robot that stays near the last bit (the expressions'
// sin in the path and disturbances). The limited scene's speed saturation and contacts grow
// it inside an engine into centimetres over 10 s. With glibc's variants without FMA
// (GLIBC_TUNABLES below), measured on an AMD EPYC with AVX-512: ideal 2.7e-11 m over 60 s;
// Bullet and ODE at most 1e-11 m in the first second, then 2.9 cm and 3.1 cm.
constexpr double kIdealOtherLibmTolerance = 1e-9;  // m
struct PhysicsTolerance {
  double first_second = 1e-6, after = 0.15;  // m
};

// A run's trajectory (and tracker.csv, if any): to the byte where libm is the recording
// host's, within `tolerance` elsewhere. `name` ends in "_", `files` are the logs it hashes.
void CheckRunGolden(const std::string& engine, const std::string& name, const std::string& run,
                    const std::vector<std::string>& files, PhysicsTolerance tolerance,
                    const std::string& environment) {
  // Its own directory: the same run under another libm runs beside it under ctest -j.
  const fs::path out =
      testing::FreshTempDirectory("golden_" + engine + (environment.empty() ? "" : "_other_libm"));
  ASSERT_EQ(Formation(run + " -q --out " + out.string(), environment), 0);
  const fs::path positions = fs::path(FORMATION_SOURCE_DIR) / "tests" / "golden" /
                             (name + "positions.csv");
  const std::string libm = LibmFingerprint(environment);
  if (std::getenv("FORMATION_UPDATE_GOLDENS")) {
    for (const std::string& file : files) {
      Check(name + file, Fnv1a64(ReadFile(out / (file + ".csv"))), libm);
    }
    WriteSamples(Samples(out / "trajectory.csv"), positions);
    return;
  }
  const auto goldens = ReadGoldens();
  const auto recorded = goldens.find(name + "trajectory");
  ASSERT_NE(recorded, goldens.end());
  const std::map<std::string, Sample> expected = [&] {
    std::map<std::string, Sample> samples;
    const testing::CsvTable table = testing::ReadCsv(positions);
    for (const auto& row : table.rows) {
      samples[row[0] + "," + row[1]] = {std::stod(row[2]), std::stod(row[3])};
    }
    return samples;
  }();
  const std::map<std::string, Sample> actual = Samples(out / "trajectory.csv");
  ASSERT_EQ(actual.size(), expected.size()) << positions;
  ASSERT_GE(expected.size(), 21u * 4u) << positions;
  if (recorded->second.second == libm) {
    for (const std::string& file : files) {
      Check(name + file, Fnv1a64(ReadFile(out / (file + ".csv"))));
    }
  } else {
    std::printf("%s golden: this host's libm (%s) is not the recording one's (%s); positions "
                "compared within %.2f m\n",
                engine.c_str(), libm.c_str(), recorded->second.second.c_str(), tolerance.after);
  }
  double worst = 0;
  for (const auto& [key, sample] : expected) {
    const auto it = actual.find(key);
    ASSERT_NE(it, actual.end()) << key;
    const double distance = std::hypot(it->second.x - sample.x, it->second.y - sample.y);
    worst = std::max(worst, distance);
    // The recorded positions are the recorded run's, so on its libm they agree exactly.
    if (recorded->second.second == libm) {
      EXPECT_EQ(distance, 0.0) << key;
    }
    const bool first_second = std::stod(key.substr(0, key.find(','))) <= 1.0;
    EXPECT_LE(distance, first_second ? tolerance.first_second : tolerance.after)
        << key << " (" << libm << ")";
  }
  std::printf("%s: worst position against the recorded run %.3g m\n", engine.c_str(), worst);
}

void CheckIdealPaperScene(const std::string& environment = "") {
  CheckRunGolden("ideal", "ideal_paper_square_", "run " + kScenes + "paper_square.yaml",
                 {"trajectory"}, {kIdealOtherLibmTolerance, kIdealOtherLibmTolerance},
                 environment);
}

// Each physics engine's run of the limited paper scene.
void CheckPhysicsPaperScene(const std::string& engine, const std::string& environment = "") {
  CheckRunGolden(engine, engine + "_paper_square_limited_10s_",
                 "run " + kScenes + "paper_square_limited.yaml --backend " + engine +
                     " --duration 10",
                 {"trajectory", "tracker"}, PhysicsTolerance{}, environment);
}

TEST(Golden, IdealPaperSceneTrajectory) { CheckIdealPaperScene(); }

TEST(Golden, BulletPaperSceneTrajectory) { CheckPhysicsPaperScene("bullet"); }

TEST(Golden, OdePaperSceneTrajectory) { CheckPhysicsPaperScene("ode"); }

TEST(Golden, MujocoPaperSceneTrajectory) { CheckPhysicsPaperScene("mujoco"); }

// Another host's libm, made here: glibc told to ignore AVX and FMA picks the variants an
// older CPU runs. Where it changes nothing (a CPU without FMA) the bytes are checked again.
const char* const kLibmWithoutFma = "GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2,-FMA,-AVX512F,-AVX";

TEST(Golden, IdealPaperSceneOnAnotherLibmStaysWithinTolerance) {
  if (std::getenv("FORMATION_UPDATE_GOLDENS")) GTEST_SKIP() << "records the host's own libm only";
  CheckIdealPaperScene(kLibmWithoutFma);
}

TEST(Golden, BulletPaperSceneOnAnotherLibmStaysWithinTolerance) {
  if (std::getenv("FORMATION_UPDATE_GOLDENS")) GTEST_SKIP() << "records the host's own libm only";
  CheckPhysicsPaperScene("bullet", kLibmWithoutFma);
}

TEST(Golden, OdePaperSceneOnAnotherLibmStaysWithinTolerance) {
  if (std::getenv("FORMATION_UPDATE_GOLDENS")) GTEST_SKIP() << "records the host's own libm only";
  CheckPhysicsPaperScene("ode", kLibmWithoutFma);
}

TEST(Golden, MujocoPaperSceneOnAnotherLibmStaysWithinTolerance) {
  if (std::getenv("FORMATION_UPDATE_GOLDENS")) GTEST_SKIP() << "records the host's own libm only";
  CheckPhysicsPaperScene("mujoco", kLibmWithoutFma);
}

TEST(Golden, RepeatedRunsWriteTheSameFilesExceptTheirTiming) {
  // A comparison runs both backends, so this covers every file a run writes.
  const fs::path first = testing::FreshTempDirectory("golden_repeat_1");
  const fs::path second = testing::FreshTempDirectory("golden_repeat_2");
  for (const fs::path& out : {first, second}) {
    ASSERT_EQ(Formation("compare " + kScenes + "paper_square_limited.yaml --duration 3 -q --out " +
                        out.string()),
              0);
  }
  int compared = 0;
  for (const fs::directory_entry& entry : fs::recursive_directory_iterator(first)) {
    // timing.json, and .formation, the empty file every writer of a directory locks.
    if (!entry.is_regular_file() || entry.path().filename() == "timing.json" ||
        entry.path().filename() == ".formation") {
      continue;
    }
    const fs::path other = second / fs::relative(entry.path(), first);
    EXPECT_EQ(ReadFile(entry.path()), ReadFile(other)) << other;
    ++compared;
  }
  // comparison.csv and .json; scene.yaml, trajectory.csv and summary.json of each backend;
  // bullet's tracker.csv.
  EXPECT_EQ(compared, 9);
}

TEST(Golden, RenderedFrameAndThreadCountsAndGlContextsDoNotMatter) {
  const fs::path out = testing::FreshTempDirectory("golden_frame");
  ASSERT_EQ(Formation("run " + kScenes + "paper_square.yaml --duration 2 -q --out " + out.string() +
                      " --frames " + (out / "a").string() +
                      " --fps 2 --size 320x180 --encoder-threads 1"),
            0);
  // Other encoder and rasteriser thread counts give the same bytes.
  ASSERT_EQ(Formation("render " + out.string() + " -q --out " + (out / "b").string() +
                      " --fps 2 --size 320x180 --encoder-threads 3"),
            0);
  ASSERT_EQ(Formation("render " + out.string() + " -q --out " + (out / "c").string() +
                          " --fps 2 --size 320x180 --encoder-threads 2",
                      "LP_NUM_THREADS=1"),
            0);
  // Both GL contexts draw the golden frame, byte for byte (the same Mesa rasterises both).
  for (const char* gl : {"osmesa", "egl"}) {
    ASSERT_EQ(Formation("render " + out.string() + " -q --out " + (out / gl).string() +
                        " --fps 2 --size 320x180 --gl " + gl),
              0);
  }
  for (const char* other : {"b", "c", "osmesa", "egl"}) {
    for (int frame = 0; frame <= 4; ++frame) {
      const std::string name = "frame_0000" + std::to_string(frame) + ".png";
      EXPECT_EQ(ReadFile(out / "a" / name), ReadFile(out / other / name)) << other << name;
    }
  }
  // llvmpipe compiles its shaders for the host CPU (with or without AVX-512, and whatever
  // else LLVM finds), and no CPU string says what it compiled for: where the bytes differ
  // from the recorded ones, the pixels must match the recorded frame within antialiasing
  // noise. On one machine the bytes are checked above, across threads and GL contexts.
  const fs::path frame = out / "a" / "frame_00004.png";
  const std::string hash = Fnv1a64(ReadFile(frame));
  const std::string name = "frame_paper_square_t2_top_320x180";
  if (std::getenv("FORMATION_UPDATE_GOLDENS")) {
    fs::copy_file(frame, kGoldenFrame, fs::copy_options::overwrite_existing);
    Check(name, hash);
    return;
  }
  const auto goldens = ReadGoldens();
  const auto it = goldens.find(name);
  ASSERT_NE(it, goldens.end()) << name << " has no golden; run tools/update_goldens.sh";
  // The stored frame is the one whose hash is recorded, so the comparison below is sound.
  EXPECT_EQ(Fnv1a64(ReadFile(kGoldenFrame)), it->second.first) << kGoldenFrame;
  if (hash == it->second.first) return;
  const PixelDifference difference = ComparePixels(frame, kGoldenFrame);
  EXPECT_LE(difference.differing_fraction, 0.001)
      << frame << " differs from " << kGoldenFrame << " in "
      << difference.differing_fraction * 100 << " % of its pixels";
  EXPECT_LE(difference.mean_level_difference, 0.25);
  std::printf(
      "frame golden: this host renders other bytes than the recording one (%s, not %s); "
      "%.4f %% of pixels differ, mean %.4f levels\n",
      hash.c_str(), it->second.first.c_str(), difference.differing_fraction * 100,
      difference.mean_level_difference);
}

}  // namespace
}  // namespace formation
