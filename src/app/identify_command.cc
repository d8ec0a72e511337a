// `formation identify MODEL`: the lag model a robot realises, as a table, a scene block, and
// identify.{json,csv} with a figure of body against fitted lag in the output directory.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "app/commands.h"
#include "app/processes.h"
#include "common/error.h"
#include "common/number_format.h"
#include "common/output_file.h"
#include "formation_version.h"
#include "run/identify.h"
#include "run/run_directory.h"

namespace formation {
namespace {

namespace fs = std::filesystem;

struct Interrupted {};

std::string Percent(double share) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.1f %%", 100.0 * share);
  return text;
}

std::string Json(const Identification& id) {
  std::ostringstream out;
  const auto number = [](double value) { return std::isfinite(value) ? FormatNumber(value) : "null"; };
  out << "{\n  \"formation_version\": \"" << kFormationVersion << "\",\n  \"model\": "
      << JsonString(id.model) << ",\n  \"model_name\": " << JsonString(id.model_name)
      << ",\n  \"backend\": \"" << id.backend << "\",\n  \"followed_share\": "
      << number(kFollowedShare) << ",\n  \"lambda_v\": " << number(id.lambda_v)
      << ",\n  \"lambda_theta\": " << number(id.lambda_theta)
      << ",\n  \"request_v\": " << number(id.request_v)
      << ",\n  \"request_theta\": " << number(id.request_theta)
      << ",\n  \"reference_speed_step\": " << number(id.reference_speed)
      << ",\n  \"reference_heading_step\": " << number(id.reference_heading)
      << ",\n  \"v_max\": " << number(id.v_max) << ",\n  \"omega_max\": " << number(id.omega_max)
      << ",\n  \"model_top_speed\": " << number(id.top_speed)
      << ",\n  \"model_top_yaw_rate\": " << number(id.top_yaw_rate)
      << ",\n  \"largest_speed_step\": " << number(id.largest_speed_step)
      << ",\n  \"largest_heading_step\": " << number(id.largest_heading_step)
      << ",\n  \"ladder\": [";
  for (size_t i = 0; i < id.ladder.size(); ++i) {
    const LadderRung& rung = id.ladder[i];
    out << (i ? "," : "") << "\n    {\"lambda_request\": " << number(rung.lambda_request)
        << ", \"speed_departure\": " << number(rung.speed_share)
        << ", \"heading_departure\": " << number(rung.heading_share) << "}";
  }
  out << (id.ladder.empty() ? "" : "\n  ") << "],\n  \"steps\": [";
  for (size_t i = 0; i < id.steps.size(); ++i) {
    const StepResponse& step = id.steps[i];
    out << (i ? "," : "") << "\n    {\"kind\": \"" << (step.heading ? "heading" : "speed")
        << "\", \"size\": " << number(step.size)
        << ", \"lambda_request\": " << number(step.lambda_request)
        << ", \"lambda_fit\": " << number(step.lambda_fit)
        << ", \"departure_from_fit\": " << number(step.rms_fit)
        << ", \"departure_from_request\": " << number(step.rms_request)
        << ", \"followed\": " << (step.rms_request <= kFollowedShare ? "true" : "false") << "}";
  }
  out << "\n  ]\n}\n";
  return out.str();
}

// Every response every 10 ms: the body, the fitted lag and the lag it was driven with.
std::string Csv(const Identification& id) {
  std::string text = "step,kind,size,lambda_request,lambda_fit,t,body,fitted,requested\n";
  for (size_t i = 0; i < id.steps.size(); ++i) {
    const StepResponse& step = id.steps[i];
    const size_t every = std::max<size_t>(1, step.t.size() / 300);
    for (size_t k = 0; k < step.t.size(); k += every) {
      const double t = step.t[k];
      text += std::to_string(i) + "," + (step.heading ? "heading" : "speed") + "," +
              FormatNumber(step.size) + "," + FormatNumber(step.lambda_request) + "," +
              FormatNumber(step.lambda_fit) + "," + FormatNumber(t) + "," +
              FormatNumber(step.body[k]) + "," +
              FormatNumber(step.size * (1.0 - std::exp(-step.lambda_fit * t))) + "," +
              FormatNumber(step.size * (1.0 - std::exp(-step.lambda_request * t))) + "\n";
    }
  }
  return text;
}

void PrintIdentification(const Identification& id) {
  std::printf("%s under %s: first-order lags fitted to the body (5 %% RMS departure allowed)\n",
              id.model_name.c_str(), id.backend.c_str());
  if (!id.ladder.empty()) {
    std::printf("  driven with lags of 1/s upwards; RMS departure of the reference steps "
                "(speed 0 -> %.3g m/s, heading %.3g rad at rest):\n",
                id.reference_speed, id.reference_heading);
    std::printf("    %-10s %-12s %-12s\n", "lag [1/s]", "speed", "heading");
    for (const LadderRung& rung : id.ladder) {
      std::printf("    %-10g %-12s %-12s\n", rung.lambda_request,
                  std::isnan(rung.speed_share) ? "-" : Percent(rung.speed_share).c_str(),
                  std::isnan(rung.heading_share) ? "-" : Percent(rung.heading_share).c_str());
    }
  }
  std::printf("  step responses (speed at lag %g/s, heading at lag %g/s):\n", id.request_v,
              id.request_theta);
  std::printf("    %-8s %-10s %-12s %-20s %-20s\n", "kind", "size", "fitted lag",
              "departs from fit", "from the asked lag");
  for (const StepResponse& step : id.steps) {
    char size[32];
    std::snprintf(size, sizeof(size), "%.3g %s", step.size, step.heading ? "rad" : "m/s");
    std::printf("    %-8s %-10s %-12s %-20s %-20s\n", step.heading ? "heading" : "speed", size,
                (FormatNumber(std::round(step.lambda_fit * 100) / 100) + "/s").c_str(),
                Percent(step.rms_fit).c_str(),
                (Percent(step.rms_request) + (step.rms_request <= kFollowedShare ? "" : "  (not followed)")).c_str());
  }
  std::printf("  lambda_v %.3g/s, lambda_theta %.3g/s (fitted on the reference steps); it follows "
              "speed steps up to %.3g m/s and heading steps up to %.3g rad within 5 %%\n",
              id.lambda_v, id.lambda_theta, id.largest_speed_step, id.largest_heading_step);
  if (!id.ladder.empty() && id.ladder.back().lambda_request == id.request_v &&
      id.ladder.back().speed_share <= kFollowedShare) {
    std::printf("  (the speed steps follow the ladder's fastest lag, %g/s: the robot may follow "
                "faster ones)\n", id.request_v);
  }
  if (std::isfinite(id.v_max)) {
    std::printf("  top speed %.3g m/s (the model's wheels: %.3g), yaw rate in place %.3g rad/s "
                "(the wheels: %.3g)\n",
                id.v_max, id.top_speed, id.omega_max, id.top_yaw_rate);
  } else {
    std::printf("  no top speed or yaw rate: the %s backend follows any command\n",
                id.backend.c_str());
  }
  std::printf("\nFor a scene:\n%s", IdentifiedSceneBlock(id).c_str());
}

}  // namespace

int IdentifyCommand(const IdentifyCommandOptions& options) {
  IdentifyRequest request;
  request.model = fs::absolute(options.model).lexically_normal().string();
  request.backend = options.backend;
  request.model_path = options.model_path;
  if (options.lambda_v_given) CheckIdentifyLag("--lambda-v", options.lambda_v, request.dt);
  if (options.lambda_theta_given) {
    CheckIdentifyLag("--lambda-theta", options.lambda_theta, request.dt);
  }
  if (options.lambda_v_given != options.lambda_theta_given) {
    throw InputError("--lambda-v and --lambda-theta go together (or neither: a ladder of lags)");
  }
  request.lambda_v = options.lambda_v_given ? options.lambda_v : 0.0;
  request.lambda_theta = options.lambda_theta_given ? options.lambda_theta : 0.0;
  const std::string out =
      options.out_dir.empty() ? "runs/identify_" + fs::path(options.model).stem().string()
                              : options.out_dir;
  const Existing existing = options.force ? Existing::kReplace : Existing::kRefuse;
  const DirectoryLock claim = ClaimForNewResult(out, DirectoryKind::kIdentification, existing);
  Identification id;
  try {
    id = IdentifyRobot(request, [&options](const std::string& what) {
      if (options.stop_requested && options.stop_requested->load()) throw Interrupted{};
      if (!options.quiet) std::fprintf(stderr, "identify: %s\n", what.c_str());
    });
  } catch (const Interrupted&) {
    std::fprintf(stderr, "formation: interrupted; nothing was written\n");
    return kExitInterrupted;
  }
  PrintIdentification(id);
  std::string error = BeginResult(out, DirectoryKind::kIdentification, existing);
  const fs::path dir(out);
  for (const auto& [name, text] :
       {std::pair<std::string, std::string>{"identify.csv", Csv(id)},
        {"identified.yaml", IdentifiedSceneBlock(id)},
        {"identify.json", Json(id)}}) {
    if (error.empty()) error = WriteFileAtomically((dir / name).string(), text);
  }
  if (error.empty()) error = MarkFinished(out);
  if (!error.empty()) {
    std::fprintf(stderr, "formation: error: %s\n", error.c_str());
    return kExitWriteFailed;
  }
  const int plotted = RunPythonScript("plot_identify.py", kFormationIdentifyPlotScript,
                                      {out}, options.quiet);
  std::printf("wrote %s/{identify.json,identify.csv,identified.yaml%s}\n", out.c_str(),
              plotted == 0 ? ",identify.png" : "");
  return plotted == 0 ? kExitOk : kExitWriteFailed;
}

}  // namespace formation
