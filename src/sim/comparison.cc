#include "sim/comparison.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/error.h"
#include "common/number_format.h"

namespace formation {

bool RecordingSink::Record(double time, const RobotStates& states, const ControlOutput&) {
  t.push_back(time);
  samples.push_back(states);
  return true;
}

namespace {

// A robot drives backwards "most of the run" beyond this share of it.
constexpr double kMostly = 0.5;
// Wheel motors at a limit for more than this share of the run shaped the result.
constexpr double kSustainedSaturation = 0.2;

std::string Percent(double share) { return FormatNumber(std::round(share * 100.0)) + " %"; }

std::string Seconds(double t) { return FormatNumber(std::round(t * 100.0) / 100.0) + " s"; }

std::string Times(long count) { return std::to_string(count) + (count == 1 ? " time" : " times"); }

// Where a follower is relative to the robot it follows, in that robot's direction of travel
// (its heading, turned round while it drives backwards): +1 ahead / to the left, −1 behind / to
// the right, 0 on the line (within 5 % of their distance: a slot straight behind is on neither
// side, and noise must not make it a mirror image).
struct Side {
  int ahead = 0;
  int left = 0;
};
constexpr double kOnTheLine = 0.05;  // of the distance between the two robots

Side SideOf(const RobotStates& states, int follower, int followed) {
  const double travel = states.theta[followed] + (states.v[followed] < 0.0 ? M_PI : 0.0);
  const double dx = states.x[follower] - states.x[followed];
  const double dy = states.y[follower] - states.y[followed];
  const double line = kOnTheLine * std::hypot(dx, dy);
  const auto sign = [line](double offset) { return offset > line ? 1 : offset < -line ? -1 : 0; };
  return {sign(std::cos(travel) * dx + std::sin(travel) * dy),
          sign(std::cos(travel) * dy - std::sin(travel) * dx)};
}

bool Opposite(Side a, Side b) { return a.ahead * b.ahead < 0 || a.left * b.left < 0; }

std::string Describe(Side side) {
  return std::string(side.ahead > 0   ? "ahead of it"
                     : side.ahead < 0 ? "behind it"
                                      : "level with it") +
         " and " +
         (side.left > 0   ? "to its left"
          : side.left < 0 ? "to its right"
                          : "in line with it");
}

// The sentences of a comparison, each with its kind: what run b does that run a does not,
// without backend names ("f2 reverses"), or "" for a sentence about run a alone (the key
// CompareEngines matches). `mode_differences` counts the sentences that say the formation
// ended in another mode (reversing on one backend only, another side of the robot followed,
// settling on one only).
struct Sentences {
  std::vector<std::string> text;
  std::vector<std::string> kinds;
  long mode_differences = 0;

  void Say(std::string sentence, std::string kind = "") {
    text.push_back(std::move(sentence));
    kinds.push_back(std::move(kind));
  }
};

// The two runs compared, and their backends' names.
struct ComparedRuns {
  const Scene& scene;
  const RecordingSink& a;
  const RecordingSink& b;
  const RunSummary& sa;
  const RunSummary& sb;
  size_t robots() const { return std::min(sa.robots.size(), sb.robots.size()); }
};

// A fault first: it explains everything after it.
void SayFaults(const ComparedRuns& runs, Sentences* out) {
  for (const RunSummary* s : {&runs.sa, &runs.sb}) {
    if (s->status == RunStatus::kOk) continue;
    out->Say("The " + s->backend + " run ended " + RunStatusName(s->status) +
                 " at t = " + Seconds(s->simulated_time) + ": " + s->message,
             s == &runs.sb ? std::string("the run ends ") + RunStatusName(s->status) : "");
  }
}

void SayReversing(const ComparedRuns& runs, Sentences* out) {
  const std::string& na = runs.sa.backend;
  const std::string& nb = runs.sb.backend;
  for (size_t i = 0; i < runs.robots(); ++i) {
    const RobotMetrics& ra = runs.sa.robots[i];
    const RobotMetrics& rb = runs.sb.robots[i];
    if ((ra.backwards_fraction > kMostly) == (rb.backwards_fraction > kMostly)) continue;
    ++out->mode_differences;
    out->Say(ra.name + " drives backwards " + Percent(rb.backwards_fraction) +
                 " of the run under " + nb + ", " + Percent(ra.backwards_fraction) + " under " +
                 na + ".",
             ra.name + (rb.backwards_fraction > kMostly ? " reverses" : " does not reverse"));
  }
}

// Mirrored slots: at the last sample both runs reached.
void SayMirroredSlots(const ComparedRuns& runs, Sentences* out) {
  const std::string& na = runs.sa.backend;
  const std::string& nb = runs.sb.backend;
  const size_t last = std::min(runs.a.samples.size(), runs.b.samples.size());
  if (last == 0) return;
  const RobotStates& end_a = runs.a.samples[last - 1];
  const RobotStates& end_b = runs.b.samples[last - 1];
  const size_t robots = runs.robots();
  const std::vector<RobotSpec>& specs = runs.scene.robots;
  for (size_t i = 1; i < specs.size(); ++i) {
    const int l = specs[i].follows_index;
    const Side side_a = SideOf(end_a, static_cast<int>(i), l);
    const Side side_b = SideOf(end_b, static_cast<int>(i), l);
    if (!Opposite(side_a, side_b)) continue;
    // In its slot on both backends, the follower is in the mirrored slot; otherwise it is
    // merely elsewhere, and the sentence says how far from its slot.
    const bool settled = i < robots && runs.sa.robots[i].final_error < kSettledError &&
                         runs.sb.robots[i].final_error < kSettledError;
    std::string unsettled;
    if (!settled && i < robots) {
      char text[160];
      std::snprintf(text, sizeof(text), "; it ends %.3g m from its slot under %s, %.3g m under %s",
                    runs.sb.robots[i].final_error, nb.c_str(), runs.sa.robots[i].final_error,
                    na.c_str());
      unsettled = text;
    }
    ++out->mode_differences;
    out->Say(specs[i].name +
                 (settled ? " ends on the mirrored side of " : " ends on another side of ") +
                 specs[l].name + " (" + Describe(side_b) + " in its direction of travel under " +
                 nb + ", " + Describe(side_a) + " under " + na + unsettled + ").",
             specs[i].name + " ends on another side of " + specs[l].name);
  }
}

// Settling on one backend only, motors at their limits, a direction that chatters.
void SayRobotModes(const ComparedRuns& runs, Sentences* out) {
  const std::string& na = runs.sa.backend;
  const std::string& nb = runs.sb.backend;
  for (size_t i = 0; i < runs.robots(); ++i) {
    const RobotMetrics& ra = runs.sa.robots[i];
    const RobotMetrics& rb = runs.sb.robots[i];
    if ((ra.settling_time < 0) != (rb.settling_time < 0)) {
      const RobotMetrics& settled = ra.settling_time < 0 ? rb : ra;
      const std::string& yes = ra.settling_time < 0 ? nb : na;
      const std::string& no = ra.settling_time < 0 ? na : nb;
      const RobotMetrics& unsettled = ra.settling_time < 0 ? ra : rb;
      char error[32];
      std::snprintf(error, sizeof(error), "%.3g", unsettled.final_error);
      ++out->mode_differences;
      out->Say(ra.name + " settles within 5 cm of its slot under " + yes + " (from " +
                   Seconds(settled.settling_time) + ") but not under " + no + " (" + error +
                   " m from it at the end).",
               ra.name + (ra.settling_time < 0 ? " settles" : " does not settle"));
    }
    for (const RobotMetrics* r : {&ra, &rb}) {
      if (!(r->plant.saturated_fraction > kSustainedSaturation)) continue;  // NaN: no motors
      out->Say(r->name + "'s wheel motors are at their speed or torque limit " +
                   Percent(r->plant.saturated_fraction) + " of the run under " +
                   (r == &ra ? na : nb) + ": the robot, not the law, shapes its motion then.",
               r == &rb ? r->name + "'s wheel motors saturate" : "");
    }
    if (ra.vbar_chatter != rb.vbar_chatter) {
      const RobotMetrics& chattering = ra.vbar_chatter ? ra : rb;
      const RobotMetrics& calm = ra.vbar_chatter ? rb : ra;
      out->Say(ra.name + "'s direction chatters under " + (ra.vbar_chatter ? na : nb) +
                   ": the sign of V̄ flips " + std::to_string(chattering.vbar_sign_flips) +
                   " times, more than " + std::to_string(kChatterFlipsPerSecond) +
                   " within a second (" + std::to_string(calm.vbar_sign_flips) + " flips under " +
                   (ra.vbar_chatter ? nb : na) + ").",
               rb.vbar_chatter ? ra.name + "'s direction chatters" : "");
    }
  }
}

// Obstacles: bodies hit them under physics; the ideal model's footprints pass through.
void SayObstacles(const ComparedRuns& runs, Sentences* out) {
  for (size_t i = 0; i < runs.robots(); ++i) {
    std::vector<std::string> parts;
    for (const RunSummary* s : {&runs.sa, &runs.sb}) {
      const PlantRobotFacts& facts = s->robots[i].plant;
      if (facts.obstacle_collisions > 0) {
        parts.push_back("hits obstacles " + Times(facts.obstacle_collisions) + " under " +
                        s->backend + " (first at t = " + Seconds(facts.first_obstacle_time) + ")");
      }
      if (facts.obstacle_overlap_time > 0.0) {
        parts.push_back("drives through obstacles for " + Seconds(facts.obstacle_overlap_time) +
                        " under " + s->backend + " (first at t = " +
                        Seconds(facts.first_obstacle_time) + "; the model has no body)");
      }
    }
    if (parts.empty()) continue;
    const std::string& name = runs.sa.robots[i].name;
    std::string sentence = name;
    for (size_t p = 0; p < parts.size(); ++p) sentence += (p ? "; " : " ") + parts[p];
    out->Say(sentence + ".",
             runs.sb.robots[i].plant.obstacle_collisions > 0 ? name + " hits obstacles" : "");
  }
}

// Collisions: the ideal model has no contact at all.
void SayCollisions(const ComparedRuns& runs, Sentences* out) {
  for (const RunSummary* s : {&runs.sa, &runs.sb}) {
    std::vector<std::string> involved;
    long count = 0;
    double first = -1.0;
    for (const RobotMetrics& r : s->robots) {
      if (r.plant.collisions == 0) continue;
      involved.push_back(r.name);
      count += r.plant.collisions;
      if (first < 0 || r.plant.first_collision_time < first) first = r.plant.first_collision_time;
    }
    if (involved.empty()) continue;
    // Each collision involves two robots.
    out->Say("Robots collide " + Times(count / 2) + " under " + s->backend + " (first at t = " +
                 Seconds(first) + "; robots involved: " + NameList(involved, 6) + ").",
             s == &runs.sb ? "robots collide" : "");
  }
}

Sentences Differences(const ComparedRuns& runs) {
  Sentences out;
  SayFaults(runs, &out);
  SayReversing(runs, &out);
  SayMirroredSlots(runs, &out);
  SayRobotModes(runs, &out);
  SayObstacles(runs, &out);
  SayCollisions(runs, &out);
  return out;
}

}  // namespace

Comparison CompareRuns(const Scene& scene, const RecordingSink& a, const RecordingSink& b,
                       const RunSummary& summary_a, const RunSummary& summary_b) {
  Comparison comparison;
  comparison.has_obstacles = !scene.obstacles.empty();
  const size_t robots = scene.robots.size();
  const size_t samples = std::min(a.t.size(), b.t.size());
  comparison.samples = static_cast<long>(samples);
  comparison.csv = "t,robot,dx,dy,dpos,dtheta\n";
  std::vector<double> squared(robots, 0.0);
  // std::max(x, NaN) is x: a non-finite sample must make the maximum NaN (null in the JSON),
  // never read as "no difference".
  const auto worst = [](double so_far, double value) {
    return so_far != so_far || value != value ? std::nan("") : std::max(so_far, value);
  };
  comparison.robots.resize(robots);
  for (size_t i = 0; i < robots; ++i) comparison.robots[i].name = scene.robots[i].name;
  for (size_t k = 0; k < samples; ++k) {
    const RobotStates& first = a.samples[k];
    const RobotStates& second = b.samples[k];
    for (size_t i = 0; i < robots; ++i) {
      const double dx = second.x[i] - first.x[i], dy = second.y[i] - first.y[i];
      const double dpos = std::hypot(dx, dy);
      const double dtheta = second.theta[i] - first.theta[i];
      RobotDeviation& deviation = comparison.robots[i];
      deviation.max_position = worst(deviation.max_position, dpos);
      deviation.max_heading = worst(deviation.max_heading, std::abs(dtheta));
      deviation.final_position = dpos;
      squared[i] += dpos * dpos;
      AppendNumber(a.t[k], &comparison.csv);
      comparison.csv += ',' + scene.robots[i].name;
      for (const double value : {dx, dy, dpos, dtheta}) {
        comparison.csv += ',';
        AppendNumber(value, &comparison.csv);
      }
      comparison.csv += '\n';
    }
  }
  for (size_t i = 0; i < robots; ++i) {
    comparison.robots[i].rms_position =
        samples ? std::sqrt(squared[i] / static_cast<double>(samples)) : 0.0;
  }
  Sentences differences = Differences(ComparedRuns{scene, a, b, summary_a, summary_b});
  comparison.differences = std::move(differences.text);
  comparison.kinds = std::move(differences.kinds);
  comparison.mode_differences = differences.mode_differences;
  return comparison;
}

std::string ComparisonJson(const Comparison& comparison, const RunSummary& a, const RunSummary& b) {
  const auto number = [](double value) {
    return std::isfinite(value) ? FormatNumber(value) : std::string("null");
  };
  const auto metrics = [&](const RobotMetrics& m) {
    return "{\"final_error\": " + number(m.final_error) +
           ", \"rms_error_last_quarter\": " + number(m.rms_error_last_quarter) +
           ", \"settling_time\": " + (m.settling_time < 0 ? "null" : number(m.settling_time)) +
           ", \"max_abs_v_cmd\": " + number(m.max_abs_v_cmd) +
           ", \"backwards_fraction\": " + number(m.backwards_fraction) +
           ", \"vbar_sign_flips\": " + std::to_string(m.vbar_sign_flips) +
           ", \"saturated_fraction\": " + number(m.plant.saturated_fraction) +
           ", \"max_tilt_deg\": " + number(m.plant.max_tilt_deg) +
           ", \"collisions\": " + std::to_string(m.plant.collisions) +
           (!comparison.has_obstacles
                ? std::string()
                : ", \"obstacle_collisions\": " + std::to_string(m.plant.obstacle_collisions) +
                      ", \"obstacle_overlap_time\": " + number(m.plant.obstacle_overlap_time)) +
           "}";
  };
  std::string json = "{\n  \"first\": \"" + a.backend + "\", \"second\": \"" + b.backend +
                     "\",\n  \"samples_compared\": " + std::to_string(comparison.samples) +
                     ",\n  \"status\": {\"" + a.backend + "\": \"" + RunStatusName(a.status) +
                     "\", \"" + b.backend + "\": \"" + RunStatusName(b.status) +
                     "\"},\n  \"robots\": [";
  for (size_t i = 0; i < comparison.robots.size(); ++i) {
    const RobotDeviation& d = comparison.robots[i];
    json += std::string(i ? "," : "") + "\n    {\"name\": \"" + d.name +
            "\", \"max_position_deviation\": " + number(d.max_position) +
            ", \"rms_position_deviation\": " + number(d.rms_position) +
            ", \"final_position_deviation\": " + number(d.final_position) +
            ", \"max_heading_deviation\": " + number(d.max_heading);
    if (i < a.robots.size() && i < b.robots.size()) {
      json += ",\n     \"" + a.backend + "\": " + metrics(a.robots[i]) + ",\n     \"" + b.backend +
              "\": " + metrics(b.robots[i]);
    }
    json += "}";
  }
  json += "\n  ],\n  \"mode_differences\": " + std::to_string(comparison.mode_differences);
  json += ",\n  \"differences\": [";
  for (size_t i = 0; i < comparison.differences.size(); ++i) {
    json += std::string(i ? "," : "") + "\n    " + JsonString(comparison.differences[i]);
  }
  return json + (comparison.differences.empty() ? "]\n}\n" : "\n  ]\n}\n");
}

}  // namespace formation

namespace formation {

EngineComparison CompareEngines(const std::vector<std::string>& engines,
                                const std::vector<const Comparison*>& against_reference,
                                std::vector<Comparison> between) {
  FORMATION_DEMAND(engines.size() == against_reference.size() && engines.size() >= 2);
  EngineComparison result;
  result.engines = engines;
  result.between = std::move(between);
  // Each departure in the order it first appears, with the engines that show it.
  std::vector<std::pair<std::string, std::vector<bool>>> departures;
  for (size_t e = 0; e < engines.size(); ++e) {
    for (const std::string& kind : against_reference[e]->kinds) {
      if (kind.empty()) continue;
      auto it = std::find_if(departures.begin(), departures.end(),
                             [&kind](const auto& d) { return d.first == kind; });
      if (it == departures.end()) {
        departures.push_back({kind, std::vector<bool>(engines.size(), false)});
        it = departures.end() - 1;
      }
      it->second[e] = true;
    }
  }
  // "bullet", "bullet and ode", "bullet, mujoco and ode".
  const auto listed = [](const std::vector<std::string>& names) {
    std::string text;
    for (size_t i = 0; i < names.size(); ++i) {
      text += (i == 0 ? "" : i + 1 == names.size() ? " and " : ", ") + names[i];
    }
    return text;
  };
  // A sentence that begins with a robot's name keeps its case: robot f2 is "f2", not "F2".
  std::vector<std::string> names;
  for (const RobotDeviation& robot : against_reference[0]->robots) names.push_back(robot.name);
  const auto capitalised = [&names](std::string text) {
    for (const std::string& name : names) {
      if (text.compare(0, name.size(), name) == 0 &&
          (text.size() == name.size() || text[name.size()] == ' ' || text[name.size()] == '\'')) {
        return text;
      }
    }
    if (!text.empty() && text[0] >= 'a' && text[0] <= 'z')
      text[0] = static_cast<char>(text[0] - 'a' + 'A');
    return text;
  };
  for (const auto& [kind, shown] : departures) {
    std::vector<std::string> with, without;
    for (size_t e = 0; e < engines.size(); ++e) (shown[e] ? with : without).push_back(engines[e]);
    if (without.empty()) {
      result.sentences.push_back(capitalised(kind) + " under " + listed(with) +
                                 ": a departure of the physics, not of one engine.");
    } else {
      ++result.engine_dependent;
      result.sentences.push_back(capitalised(kind) + " under " + listed(with) + " but not under " +
                                 listed(without) + ": this departure depends on the engine.");
    }
  }
  return result;
}

std::string EnginesJson(const EngineComparison& engines) {
  const auto number = [](double value) {
    return std::isfinite(value) ? FormatNumber(value) : std::string("null");
  };
  std::string json = "{\n  \"engines\": [";
  for (size_t e = 0; e < engines.engines.size(); ++e) {
    json += std::string(e ? ", " : "") + JsonString(engines.engines[e]);
  }
  json += "],\n  \"engine_dependent\": " + std::to_string(engines.engine_dependent) +
          ",\n  \"sentences\": [";
  for (size_t i = 0; i < engines.sentences.size(); ++i) {
    json += std::string(i ? "," : "") + "\n    " + JsonString(engines.sentences[i]);
  }
  json += std::string(engines.sentences.empty() ? "" : "\n  ") + "],\n  \"between\": [";
  for (size_t k = 0; k < engines.between.size(); ++k) {
    const Comparison& c = engines.between[k];
    json += std::string(k ? "," : "") + "\n    {\"first\": " + JsonString(engines.engines[0]) +
            ", \"second\": " + JsonString(engines.engines[k + 1]) + ", \"robots\": [";
    for (size_t i = 0; i < c.robots.size(); ++i) {
      const RobotDeviation& d = c.robots[i];
      json += std::string(i ? ", " : "") + "{\"name\": " + JsonString(d.name) +
              ", \"max_position_deviation\": " + number(d.max_position) +
              ", \"rms_position_deviation\": " + number(d.rms_position) +
              ", \"final_position_deviation\": " + number(d.final_position) + "}";
    }
    json += "]}";
  }
  return json + (engines.between.empty() ? "]\n}\n" : "\n  ]\n}\n");
}

}  // namespace formation
