#pragma once
// trajectory.csv: one row per robot per logged sample, columns
//   t,robot,x,y,v,theta,v_cmd,theta_cmd,x_ref,y_ref,e_x,e_y,distance,angle
// with e = p − p_ref and (distance, angle) measured in the frame of the followed robot ℓ,
// r = R(θ_ℓ)ᵀ (p_ℓ − p): distance = |r|, angle = atan2(r_y, r_x); empty for the leader.
// Numbers are the shortest text that reads back to the same double.
//
// Formatting numbers costs more than simulating them (a 60 s paper run logs 24 000 rows), so
// Record() only copies the sample into a block; a writer thread formats and writes full
// blocks. The text does not depend on the thread's timing.

#include <condition_variable>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "common/output_file.h"
#include "scene/scene.h"
#include "sim/simulator.h"

namespace formation {

/// The exact header line of trajectory.csv (without newline).
extern const char kTrajectoryCsvHeader[];

/// Writes trajectory.csv as the run goes, formatting on a background thread.
class TrajectoryCsvWriter final : public TrajectorySink {
 public:
  /// Opens `path` for writing. Throws InputError when it cannot.
  TrajectoryCsvWriter(const Scene& scene, const std::string& path);
  /// Closes the file if Close() was not called (errors are then lost: call Close()).
  ~TrajectoryCsvWriter() override;
  TrajectoryCsvWriter(const TrajectoryCsvWriter&) = delete;
  TrajectoryCsvWriter& operator=(const TrajectoryCsvWriter&) = delete;

  /// Queues one sample; false once writing has failed (see error()).
  bool Record(double t, const RobotStates& states, const ControlOutput& control) override;
  std::string error() const override;

  /// Writes everything queued and closes the file; false (and error()) on failure.
  bool Close() override;

 private:
  // One block of samples: per sample t, then per robot the 8 values of kSampleFields.
  using Block = std::vector<double>;

  void QueueCurrentBlock();
  void WriterLoop();
  void FormatBlock(const Block& block, std::string* text) const;

  OutputFile file_;  // written by the writer thread only, once it has started
  std::vector<std::string> names_;
  std::vector<int> follows_;  // −1 for the leader
  size_t sample_size_ = 0;    // doubles per sample
  size_t samples_per_block_ = 0;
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
