#pragma once
// A file written by a run (trajectory.csv, tracker.csv) in whole pieces (a header, blocks of
// rows). The first failure (a full disk, a file size limit) is kept with the file name and
// errno text, every later call reports it, and the file is cut back to the end of the last
// piece written whole, so a log that failed still ends on a complete row.

#include <cstdint>
#include <string>

namespace formation {

/// Bytes free for writing under `path`, which need not exist yet (its nearest existing parent
/// is asked); -1 when that cannot be told. For refusing outputs that cannot fit before they
/// start.
double AvailableBytesFor(const std::string& path);

/// Writes `text` to `path` through a temporary file beside it and a rename, so a reader never
/// sees half a file, even with other processes writing the same path. Returns "" or the
/// error ("PATH: cannot write the file: REASON").
std::string WriteFileAtomically(const std::string& path, const std::string& text);

class OutputFile {
 public:
  /// Creates or truncates `path`. Throws InputError when it cannot.
  explicit OutputFile(const std::string& path);
  /// Closes the file if Close() was not called.
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  /// Appends `text` whole; false (and nothing of `text` kept) once anything has failed.
  bool Write(const std::string& text);
  /// Closes; false when anything failed. Calling it again returns the same.
  bool Close();
  /// "" or "PATH: write failed: REASON".
  const std::string& error() const { return error_; }

 private:
  void Fail(const char* what, int error_number);

  std::string path_;
  int descriptor_ = -1;
  std::uintmax_t whole_bytes_ = 0;  // the file's size after the last whole Write
  std::string error_;
};

}  // namespace formation
