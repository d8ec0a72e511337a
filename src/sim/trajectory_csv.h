#pragma once
// trajectory.csv: one row per robot per logged sample, columns
//   t,robot,x,y,v,theta,v_cmd,theta_cmd,x_ref,y_ref,e_x,e_y,distance,angle
// with e = p − p_ref and (distance, angle) measured in the frame of the followed robot ℓ,
// r = R(θ_ℓ)ᵀ (p_ℓ − p): distance = |r|, angle = atan2(r_y, r_x); empty for the leader.
// Numbers are the shortest text that reads back to the same double.

#include <cstdio>
#include <string>
#include <vector>

#include "scene/scene.h"
#include "sim/simulator.h"

namespace formation {

/// The exact header line of trajectory.csv (without newline).
extern const char kTrajectoryCsvHeader[];

/// Writes trajectory.csv as the run goes, in large buffered chunks.
class TrajectoryCsvWriter final : public TrajectorySink {
 public:
  /// Opens `path` for writing and writes the header. Throws InputError when it cannot.
  TrajectoryCsvWriter(const Scene& scene, const std::string& path);
  ~TrajectoryCsvWriter() override;
  TrajectoryCsvWriter(const TrajectoryCsvWriter&) = delete;
  TrajectoryCsvWriter& operator=(const TrajectoryCsvWriter&) = delete;

  bool Record(double t, const RobotStates& states, const ControlOutput& control) override;
  std::string error() const override { return error_; }

  /// Writes what is buffered and closes the file; false (and error()) on failure.
  bool Close();

 private:
  bool Flush();

  std::string path_;
  std::FILE* file_ = nullptr;
  std::vector<std::string> names_;
  std::vector<int> follows_;  // −1 for the leader
  std::string buffer_;
  std::string error_;
};

}  // namespace formation
