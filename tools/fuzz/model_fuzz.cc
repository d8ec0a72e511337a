// libFuzzer target: the OBJ mesh loader and the robot model loader on arbitrary bytes. The
// first byte picks which; the rest is the file.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "common/error.h"
#include "model/mesh.h"
#include "model/robot_model.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const bool model = data[0] & 1;
  const std::string path = "/tmp/formation_fuzz_" + std::to_string(getpid()) +
                           (model ? ".yaml" : ".obj");
  if (std::FILE* file = std::fopen(path.c_str(), "wb")) {
    std::fwrite(data + 1, 1, size - 1, file);
    std::fclose(file);
  }
  try {
    if (model) {
      formation::LoadRobotModel(path);
    } else {
      formation::LoadObjMesh(path);
    }
  } catch (const formation::InputError&) {
  }
  std::remove(path.c_str());
  return 0;
}
