// libFuzzer target: the scene loader with all its validation, on arbitrary bytes. Bad input
// must end in InputError; anything else (a crash, a hang, another exception) is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "common/error.h"
#include "scene/scene_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const formation::Scene scene = formation::ParseScene(text, "fuzz.yaml");
    formation::ParseScene(formation::ResolvedSceneYaml(scene), "resolved.yaml");
  } catch (const formation::InputError&) {
  }
  return 0;
}
