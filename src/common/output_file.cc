#include "common/output_file.h"

#include <cerrno>
#include <cstring>

#include "common/error.h"

namespace formation {

OutputFile::OutputFile(const std::string& path) : path_(path) {
  file_ = std::fopen(path.c_str(), "wb");
  if (!file_) throw InputError(path + ": cannot create the file: " + std::strerror(errno));
}

OutputFile::~OutputFile() { Close(); }

void OutputFile::Fail(const char* what) {
  if (error_.empty()) error_ = path_ + ": " + what + " failed: " + std::strerror(errno);
}

bool OutputFile::Write(const std::string& text) {
  if (!file_ || !error_.empty()) return false;
  if (std::fwrite(text.data(), 1, text.size(), file_) != text.size()) Fail("write");
  return error_.empty();
}

bool OutputFile::Close() {
  if (!file_) return error_.empty();
  if (std::fflush(file_) != 0) Fail("write");
  if (std::fclose(file_) != 0) Fail("close");
  file_ = nullptr;
  return error_.empty();
}

}  // namespace formation
