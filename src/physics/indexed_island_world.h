#pragma once
// btMultiBodyDynamicsWorld with a linear-time hand-out of joint motors to simulation islands,
// and a hook on each contact manifold between collision detection and the solve.
//
// Bullet 3.24 gives each island its constraints by scanning every constraint of the world,
// for every island. Each robot is its own island (robots only touch through contacts), so a
// step costs islands × motors: at 1000 robots that was 30 % of the step. The constraints
// arrive sorted by island id, so a binary search finds the same range: the same constraints
// are solved in the same order and results are unchanged to the bit.

#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyInplaceSolverIslandCallback.h>

#include <algorithm>
#include <functional>
#include <utility>

namespace formation {

class IndexedIslandCallback final : public MultiBodyInplaceSolverIslandCallback {
 public:
  using MultiBodyInplaceSolverIslandCallback::MultiBodyInplaceSolverIslandCallback;

  void processIsland(btCollisionObject** bodies, int body_count, btPersistentManifold** manifolds,
                     int manifold_count, int island) override {
    if (island < 0) {  // islands not split: everything at once, as Bullet does it
      MultiBodyInplaceSolverIslandCallback::processIsland(bodies, body_count, manifolds,
                                                          manifold_count, island);
      return;
    }
    const auto [typed_begin, typed_end] =
        IslandRange(m_sortedConstraints, m_numConstraints, island, btGetConstraintIslandId2);
    const auto [motor_begin, motor_end] =
        IslandRange(m_multiBodySortedConstraints, m_numMultiBodyConstraints, island,
                    btGetMultiBodyConstraintIslandId);
    for (int i = 0; i < body_count; ++i) {
      if (bodies[i]->getInternalType() & btCollisionObject::CO_SOFT_BODY) {
        m_softBodies.push_back(bodies[i]);
      } else {
        m_bodies.push_back(bodies[i]);
      }
    }
    for (int i = 0; i < manifold_count; ++i) m_manifolds.push_back(manifolds[i]);
    for (auto* c = typed_begin; c != typed_end; ++c) m_constraints.push_back(*c);
    for (auto* c = motor_begin; c != motor_end; ++c) m_multiBodyConstraints.push_back(*c);
    // Small islands are batched into one solver call, as in Bullet.
    if (m_multiBodyConstraints.size() + m_constraints.size() + m_manifolds.size() >
        m_solverInfo->m_minimumSolverBatchSize) {
      processConstraints(island);
    }
  }

 private:
  template <typename Constraint, typename IslandOf>
  static std::pair<Constraint**, Constraint**> IslandRange(Constraint** sorted, int count,
                                                           int island, IslandOf island_of) {
    if (count == 0) return {sorted, sorted};
    return std::equal_range(sorted, sorted + count, island,
                            [island_of](const auto& a, const auto& b) {
                              return Key(a, island_of) < Key(b, island_of);
                            });
  }
  template <typename Constraint, typename IslandOf>
  static int Key(Constraint* constraint, IslandOf island_of) {
    return island_of(constraint);
  }
  template <typename IslandOf>
  static int Key(int island, IslandOf) {
    return island;
  }
};

class IndexedIslandWorld final : public btMultiBodyDynamicsWorld {
 public:
  IndexedIslandWorld(btDispatcher* dispatcher, btBroadphaseInterface* broadphase,
                     btMultiBodyConstraintSolver* solver, btCollisionConfiguration* configuration)
      : btMultiBodyDynamicsWorld(dispatcher, broadphase, solver, configuration) {
    // The base class owns the callback (and deletes it).
    delete m_solverMultiBodyIslandCallback;
    m_solverMultiBodyIslandCallback = new IndexedIslandCallback(solver, dispatcher);
  }

  /// Called on every contact manifold after each step's collision detection, before the
  /// solver turns contact points into constraint rows.
  void SetManifoldHook(std::function<void(btPersistentManifold&)> hook) {
    manifold_hook_ = std::move(hook);
  }

  void performDiscreteCollisionDetection() override {
    btMultiBodyDynamicsWorld::performDiscreteCollisionDetection();
    if (!manifold_hook_) return;
    btDispatcher& dispatcher = *getDispatcher();
    for (int m = 0; m < dispatcher.getNumManifolds(); ++m) {
      manifold_hook_(*dispatcher.getManifoldByIndexInternal(m));
    }
  }

 private:
  std::function<void(btPersistentManifold&)> manifold_hook_;
};

}  // namespace formation
