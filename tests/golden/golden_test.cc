// Determinism goldens: hashes of what the paper scene produces on each backend, and of
// rendered frames. They change only when results change; when that is on purpose, update
// them with tools/update_goldens.sh and say why in the commit.

#include <gtest/gtest.h>
#include <png.h>
#include <sys/wait.h>

#include <algorithm>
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

std::string Cpu() {
  std::ifstream info("/proc/cpuinfo");
  for (std::string line; std::getline(info, line);) {
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  }
  return "unknown";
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

TEST(Golden, IdealPaperSceneTrajectory) {
  const fs::path out = testing::FreshTempDirectory("golden_ideal");
  ASSERT_EQ(Formation("run " + kScenes + "paper_square.yaml -q --out " + out.string()), 0);
  Check("ideal_paper_square_trajectory", Fnv1a64(ReadFile(out / "trajectory.csv")));
}

// Each physics engine's run of the limited paper scene, to the byte.
void CheckPhysicsPaperScene(const std::string& engine) {
  const fs::path out = testing::FreshTempDirectory("golden_" + engine);
  ASSERT_EQ(Formation("run " + kScenes + "paper_square_limited.yaml --backend " + engine +
                      " --duration 10 -q --out " + out.string()),
            0);
  Check(engine + "_paper_square_limited_10s_trajectory", Fnv1a64(ReadFile(out / "trajectory.csv")));
  Check(engine + "_paper_square_limited_10s_tracker", Fnv1a64(ReadFile(out / "tracker.csv")));
}

TEST(Golden, BulletPaperSceneTrajectory) { CheckPhysicsPaperScene("bullet"); }

TEST(Golden, OdePaperSceneTrajectory) { CheckPhysicsPaperScene("ode"); }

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
  // llvmpipe compiles its shaders for the host CPU: the bytes are promised on the CPU the
  // golden was recorded on; on another CPU the pixels must still match the recorded frame to
  // within antialiasing noise.
  const fs::path frame = out / "a" / "frame_00004.png";
  const std::string cpu = Cpu();
  const std::string hash = Fnv1a64(ReadFile(frame));
  if (std::getenv("FORMATION_UPDATE_GOLDENS"))
    fs::copy_file(frame, kGoldenFrame, fs::copy_options::overwrite_existing);
  const auto goldens = ReadGoldens();
  const auto it = goldens.find("frame_paper_square_t2_top_320x180");
  if (!std::getenv("FORMATION_UPDATE_GOLDENS") && it != goldens.end() &&
      it->second.second != "cpu=" + cpu && hash != it->second.first) {
    const PixelDifference difference = ComparePixels(frame, kGoldenFrame);
    EXPECT_LE(difference.differing_fraction, 0.001)
        << frame << " differs from " << kGoldenFrame << " (recorded on " << it->second.second
        << ", this is " << cpu << ") in " << difference.differing_fraction * 100
        << " % of its pixels";
    EXPECT_LE(difference.mean_level_difference, 0.25);
    if (!HasFailure())
      std::printf(
          "frame golden: this CPU (%s) renders other bytes than the recording one; pixels "
          "within tolerance (%.3f %% differ, mean %.3f levels)\n",
          cpu.c_str(), difference.differing_fraction * 100, difference.mean_level_difference);
    return;
  }
  Check("frame_paper_square_t2_top_320x180", hash, "cpu=" + cpu);
  if (!std::getenv("FORMATION_UPDATE_GOLDENS")) {
    // The stored frame is the one whose hash is recorded (so the fallback above is sound).
    EXPECT_EQ(Fnv1a64(ReadFile(kGoldenFrame)), it->second.first) << kGoldenFrame;
  }
}

}  // namespace
}  // namespace formation
