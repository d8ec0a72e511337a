// A plug-in built against law API 1 (before laws were told their formation): its entry gives
// api_version 1, and the rest of its LawDefinition is never read.
#include <formation/law_api.h>

extern "C" __attribute__((visibility("default"))) formation::LawDefinition*
formation_law_plugin_v1() {
  static formation::LawDefinition definition;
  definition.api_version = 1;
  definition.name = "old_law";
  return &definition;
}
