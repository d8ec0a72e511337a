#pragma once
// A pause at a named moment of a writer's life, for tests that need a race to be certain
// rather than likely (a second writer refused while the first holds its directory; a kill
// while the summary is being written). Compiled into every build, inert unless asked for:
//
//   FORMATION_TEST_HOLD=POINT:PATH formation run ...
//
// The first time the process reaches POINT it creates the empty file PATH and waits for as long as PATH
// exists; the test removes PATH to let it go on (or kills it there). The points:
//   claimed    a run, comparison, sweep, identification or frames directory has just been
//              claimed for a new result (its lock held, nothing written yet)
//   finishing  the run's last step is done; its logs and frames are about to be closed
//   summary    the logs are closed; summary.json is about to be written
//   validating `validate` has begun, before it reads its scene
// Documented in docs/testing.md.

namespace formation {

/// Pauses here if FORMATION_TEST_HOLD names `point` (see the file comment); else returns at once.
void HoldForTest(const char* point);

}  // namespace formation
