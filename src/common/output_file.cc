#include "common/output_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include "common/error.h"

namespace formation {

double AvailableBytesFor(const std::string& path) {
  std::error_code error;
  std::filesystem::path existing = std::filesystem::absolute(path, error);
  while (!existing.empty() && !std::filesystem::exists(existing)) {
    existing = existing.parent_path();
  }
  const std::filesystem::space_info space =
      std::filesystem::space(existing.empty() ? std::filesystem::path(".") : existing, error);
  return error ? -1.0 : static_cast<double>(space.available);
}

std::string WriteFileAtomically(const std::string& path, const std::string& text) {
  // The process id and a counter keep concurrent writers (threads, shards of a sweep on other
  // nodes of a shared file system) off each other's temporary files.
  static std::atomic<unsigned long> counter{0};
  const std::string temporary =
      path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter.fetch_add(1));
  const int descriptor = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (descriptor < 0) return path + ": cannot write the file: " + std::strerror(errno);
  size_t done = 0;
  int failure = 0;
  while (done < text.size()) {
    const ssize_t written = ::write(descriptor, text.data() + done, text.size() - done);
    if (written < 0 && errno == EINTR) continue;
    if (written <= 0) {
      failure = written < 0 ? errno : ENOSPC;
      break;
    }
    done += static_cast<size_t>(written);
  }
  if (::close(descriptor) != 0 && failure == 0) failure = errno;
  if (failure == 0 && ::rename(temporary.c_str(), path.c_str()) != 0) failure = errno;
  if (failure != 0) {
    ::unlink(temporary.c_str());
    return path + ": cannot write the file: " + std::strerror(failure);
  }
  return "";
}

OutputFile::OutputFile(const std::string& path) : path_(path) {
  descriptor_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (descriptor_ < 0) {
    throw InputError(path + ": cannot create the file: " + std::strerror(errno));
  }
}

OutputFile::~OutputFile() { Close(); }

void OutputFile::Fail(const char* what, int error_number) {
  if (error_.empty()) error_ = path_ + ": " + what + " failed: " + std::strerror(error_number);
}

bool OutputFile::Write(const std::string& text) {
  if (descriptor_ < 0 || !error_.empty()) return false;
  size_t done = 0;
  while (done < text.size()) {
    const ssize_t written = ::write(descriptor_, text.data() + done, text.size() - done);
    if (written < 0 && errno == EINTR) continue;
    if (written <= 0) {
      Fail("write", written < 0 ? errno : ENOSPC);
      // Cutting the partial piece off frees what it took, so this works on a full disk too.
      if (::ftruncate(descriptor_, static_cast<off_t>(whole_bytes_)) != 0) Fail("truncate", errno);
      return false;
    }
    done += static_cast<size_t>(written);
  }
  whole_bytes_ += text.size();
  return true;
}

bool OutputFile::Close() {
  if (descriptor_ < 0) return error_.empty();
  if (::close(descriptor_) != 0) Fail("close", errno);
  descriptor_ = -1;
  return error_.empty();
}

}  // namespace formation
