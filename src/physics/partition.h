#pragma once
// Which robots the physics may step in separate engine worlds, one control period
// at a time.
//
// Two robots can only touch within a period if the discs that bound their bodies, grown by
// the distance each can travel in that period, overlap. Robots linked by such overlaps,
// transitively, form a contact group and must share a world; robots of different groups
// cannot touch, so their worlds can be stepped on different threads. A group's world depends
// only on the robots' states and the previous worlds, never on the thread count, so results
// are the same bytes on any number of threads.
//
// Plain functions over plain data, so that the rules can be tested without an engine.

#include <vector>

namespace formation {

/// Per robot, the smallest index in its contact group: robots i and j are linked when the
/// distance between (x[i], y[i]) and (x[j], y[j]) is below reach[i] + reach[j]. A robot whose
/// position or reach is not finite is alone in its group. Linear in the robots (a grid of
/// the largest reach) for any spread of positions.
std::vector<int> ContactGroups(const std::vector<double>& x, const std::vector<double>& y,
                               const std::vector<double>& reach);

/// A world in [0, worlds) per robot such that every contact group (`group_of`, as
/// ContactGroups gives it) is in one world. Moves as few robots as it can from `previous` (a
/// world per robot, or −1 where it has none yet): a group keeps the world most of its robots
/// were in (the lowest such world on a tie), groups without one go to the least loaded world,
/// then groups move from the fullest world to the emptiest while that narrows a gap of more
/// than max(1, robots / (8 · worlds)).
std::vector<int> AssignWorlds(const std::vector<int>& group_of, int worlds,
                             const std::vector<int>& previous);

}  // namespace formation
