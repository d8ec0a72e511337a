#pragma once
// The checks of a whole scene, after it is read and again when its time settings change
// (OverrideTime), and the limits the reader and they share. Private to the scene library.

#include <string>

#include "scene/scene.h"

namespace formation {

// Whole-number ratios (duration/dt, log_every/dt) may be off by rounding in the decimal
// text; this much relative slack still means "a whole number".
constexpr double kWholeRatioTolerance = 1e-9;
// Expressions are checked at no more instants than this (about 0.1 s of work per expression).
constexpr long kMaxScannedInstants = 2000000;
// A run longer than this many control steps is a units mistake (1e9 steps ≈ a day of wall time).
constexpr double kMaxSteps = 1e9;
// Beyond this, a heading or position is not a typo we could act on but a unit error.
constexpr double kMaxAbsoluteCoordinate = 1e7;  // [m] or [rad]

/// The time settings against each other and the physics rate; `where` names them in messages.
/// Throws InputError.
void CheckTime(const TimeConfig& time, const PhysicsConfig& physics, const std::string& where);

/// A link's period must be a whole number of control periods. Throws InputError.
void CheckLinks(const Scene& scene);

/// Paths, slots and disturbances finite (and in range) at every control instant of the run.
/// Throws InputError naming `source`, the key and the first instant out of range.
void CheckExpressionsOverTheRun(const std::string& source, const Scene& scene);

/// The scene's warnings: valid but suspicious settings, each law's own among them.
void AddWarnings(Scene* scene);

}  // namespace formation
