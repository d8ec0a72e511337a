// libFuzzer target: the readers of a URDF robot on arbitrary bytes. The first byte picks which
// (modulo 3); the rest is the file:
//   0  a URDF (robot.urdf, beside the shipped Burger's meshes/ so that its seeds load whole)
//   1  the sidecar YAML (robot.formation.yaml) beside the shipped Burger's URDF
//   2  an STL mesh, binary or ASCII
// tests/app/fuzz_regression_test.cc replays what it found the same way.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

#include "common/error.h"
#include "model/mesh.h"
#include "model/robot_model.h"

namespace fs = std::filesystem;

namespace {

const fs::path kBurger = fs::path(FORMATION_SOURCE_DIR) / "models" / "turtlebot3_burger";

fs::path Folder() {
  static const fs::path dir = [] {
    const fs::path made = fs::temp_directory_path() / ("formation_urdf_fuzz_" + std::to_string(getpid()));
    std::error_code ignored;
    fs::create_directories(made, ignored);
    fs::create_directory_symlink(kBurger / "meshes", made / "meshes", ignored);
    return made;
  }();
  return dir;
}

void Write(const fs::path& path, const std::uint8_t* data, std::size_t size) {
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const int kind = data[0] % 3;
  const fs::path dir = Folder();
  std::error_code ignored;
  fs::remove(dir / "robot.formation.yaml", ignored);
  try {
    if (kind == 0) {
      Write(dir / "robot.urdf", data + 1, size - 1);
      formation::LoadRobotModel((dir / "robot.urdf").string());
    } else if (kind == 1) {
      fs::copy_file(kBurger / "turtlebot3_burger.urdf", dir / "robot.urdf",
                    fs::copy_options::overwrite_existing, ignored);
      Write(dir / "robot.formation.yaml", data + 1, size - 1);
      formation::LoadRobotModel((dir / "robot.urdf").string());
    } else {
      Write(dir / "mesh.stl", data + 1, size - 1);
      formation::LoadMesh((dir / "mesh.stl").string());
    }
  } catch (const formation::InputError&) {
  }
  return 0;
}
