// libFuzzer target: the trajectory.csv reader (what `formation render` reads from a run
// directory, which a user may have edited, truncated or mixed up) on arbitrary bytes, for the
// paper scene's four robots.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "common/error.h"
#include "scene/scene_loader.h"
#include "sim/trajectory_reader.h"

namespace {

const char kScene[] = R"yaml(name: fuzz
leader: {name: leader, start: {x: 4, y: 1, v: 0.5, theta: 0.78}, path: {x: "-5*sin(t/5)", y: "t/5"}}
followers:
  - {name: f1, distance: 1.41, angle: 0.78, start: {x: 2, y: 0, v: 0.6, theta: 0.1}}
  - {name: f2, distance: 1.41, angle: -0.78, start: {x: 4, y: -3, v: 0.1, theta: -0.2}}
  - {name: f3, distance: 2, angle: 0, start: {x: 5, y: -2, v: 0.3, theta: -0.3}}
)yaml";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const formation::Scene scene = formation::ParseScene(kScene, "fuzz.yaml");
  const std::string path = "/tmp/formation_fuzz_" + std::to_string(getpid()) + ".csv";
  if (std::FILE* file = std::fopen(path.c_str(), "wb")) {
    std::fwrite(data, 1, size, file);
    std::fclose(file);
  }
  try {
    formation::ReadTrajectoryCsv(path, scene);
  } catch (const formation::InputError&) {
  }
  std::remove(path.c_str());
  return 0;
}
