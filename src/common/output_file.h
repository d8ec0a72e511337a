#pragma once
// A file written by a run (trajectory.csv, tracker.csv): the first failure (a full disk, a
// closed pipe) is kept with the file name and errno text, and every later call reports it.

#include <cstdio>
#include <string>

namespace formation {

class OutputFile {
 public:
  /// Creates or truncates `path`. Throws InputError when it cannot.
  explicit OutputFile(const std::string& path);
  /// Closes the file if Close() was not called.
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  /// Appends `text`; false once anything has failed.
  bool Write(const std::string& text);
  /// Flushes and closes; false when anything failed. Calling it again returns the same.
  bool Close();
  /// "" or "PATH: write failed: REASON".
  const std::string& error() const { return error_; }

 private:
  void Fail(const char* what);

  std::string path_;
  std::FILE* file_ = nullptr;
  std::string error_;
};

}  // namespace formation
