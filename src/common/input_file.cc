#include "common/input_file.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/error.h"

namespace formation {

void CheckInputFile(const std::string& path, const char* what) {
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  if (error && error != std::errc::no_such_file_or_directory) {
    throw InputError(path + ": cannot open the " + what + ": " + error.message());
  }
  if (error || !std::filesystem::exists(status)) {
    throw InputError(path + ": cannot open the " + what + ": no such file");
  }
  if (!std::filesystem::is_regular_file(status)) {
    throw InputError(path + ": the " + what +
                     " is not a regular file (a directory, device or "
                     "pipe)");
  }
}

std::string ReadInputFile(const std::string& path, const char* what, std::uintmax_t max_bytes) {
  CheckInputFile(path, what);
  std::error_code error;
  const std::uintmax_t size = std::filesystem::file_size(path, error);
  if (!error && size > max_bytes) {
    throw InputError(path + ": the " + what + " is " + std::to_string(size) + " bytes; at most " +
                     std::to_string(max_bytes) + " are accepted");
  }
  std::ifstream file(path, std::ios::binary);
  if (!file) throw InputError(path + ": cannot open the " + what + ": " + std::strerror(errno));
  std::stringstream text;
  text << file.rdbuf();
  if (file.bad()) throw InputError(path + ": cannot read the " + what);
  return text.str();
}

}  // namespace formation
