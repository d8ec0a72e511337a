#pragma once
// A CSV log formatted on a background thread. Formatting numbers costs more than simulating
// them (a 60 s paper run logs 24 000 rows), so the simulating thread only copies each sample's
// numbers into a block; a writer thread formats full blocks with the owner's formatter and
// writes them. The text does not depend on the thread's timing.

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "common/output_file.h"

namespace formation {

class BackgroundCsvFile {
 public:
  /// Appends the rows of one sample (`sample_size` doubles) to *text. Called on the writer
  /// thread, so it must only read what does not change during the run.
  using FormatSample = std::function<void(const double* sample, std::string* text)>;

  /// Opens `path` and writes `header` and a newline. Throws InputError when it cannot be opened.
  BackgroundCsvFile(const std::string& path, const std::string& header, size_t sample_size,
                    FormatSample format);
  /// Closes the file if Close() was not called (errors are then lost: call Close()).
  ~BackgroundCsvFile();
  BackgroundCsvFile(const BackgroundCsvFile&) = delete;
  BackgroundCsvFile& operator=(const BackgroundCsvFile&) = delete;

  /// Room for the next sample's `sample_size` doubles, to be filled before Commit().
  double* NextSample();
  /// Queues the block when full; false once writing has failed (see error()).
  bool Commit();
  std::string error() const;
  /// Writes everything queued and closes the file; false (and error()) on failure.
  bool Close();

 private:
  using Block = std::vector<double>;

  void QueueCurrentBlock();
  void WriterLoop();

  OutputFile file_;  // written by the writer thread only, once it has started
  size_t sample_size_;
  size_t samples_per_block_;
  FormatSample format_;
  Block current_;

  mutable std::mutex mutex_;  // guards everything below
  std::condition_variable changed_;
  std::deque<Block> queue_;
  std::vector<Block> free_blocks_;
  bool closing_ = false;
  std::string error_;  // the writer's first failure, as error() reports it
  std::thread writer_;
  bool closed_ = false;
};

}  // namespace formation
