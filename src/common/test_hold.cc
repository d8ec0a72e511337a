#include "common/test_hold.h"

#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <set>
#include <string>
#include <thread>

namespace formation {

void HoldForTest(const char* point) {
  const char* setting = std::getenv("FORMATION_TEST_HOLD");
  if (setting == nullptr) return;
  const std::string text = setting;
  const size_t colon = text.find(':');
  if (colon == std::string::npos || text.compare(0, colon, point) != 0) return;
  // Once per point and process: a run that claims its frames/ after its directory pauses once.
  static std::mutex mutex;
  static std::set<std::string> passed;
  {
    const std::lock_guard<std::mutex> guard(mutex);
    if (!passed.insert(point).second) return;
  }
  const std::string path = text.substr(colon + 1);
  const int descriptor = ::open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
  if (descriptor < 0) return;  // nowhere to say so: no pause rather than a pause forever
  ::close(descriptor);
  std::error_code error;
  while (std::filesystem::exists(path, error)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

}  // namespace formation
