#pragma once
// A ball caster resting on the floor (the plane z = 0) as one unilateral constraint row on the
// chassis, instead of a sphere link colliding with the floor.
//
// A frictionless ball only ever pushes the chassis up, so one row says all of it. As a
// collider it cost a link of the articulated body, a collision pair, a normal row and two
// friction rows that Bullet builds and iterates even at friction 0. The row mimics Bullet's
// own contacts: it lets the ball approach the floor by at most the gap in one step, and
// pushes a ball that sank out at the error-reduction rate of contacts (erp2).

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

namespace formation {

class CasterContact final : public btMultiBodyConstraint {
 public:
  /// A ball of `radius` centred at `centre` in the chassis base frame (the multibody's base,
  /// whose origin is the centre of mass).
  CasterContact(btMultiBody* body, const btVector3& centre, double radius)
      : btMultiBodyConstraint(body, nullptr, -1, -1, 1, true, MAX_MULTIBODY_CONSTRAINT_TYPE),
        centre_(centre),
        radius_(radius) {
    finalizeMultiDof();
  }

  void finalizeMultiDof() override {
    allocateJacobiansMultiDof();
    m_numDofsFinalized = m_jacSizeBoth;
  }

  int getIslandIdA() const override {
    const btMultiBodyLinkCollider* collider = m_bodyA->getBaseCollider();
    return collider ? collider->getIslandTag() : -1;
  }
  int getIslandIdB() const override { return -1; }

  void createConstraintRows(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data,
                            const btContactSolverInfo& info) override {
    const btVector3 ball = m_bodyA->localPosToWorld(-1, centre_);
    const btVector3 lowest = ball - btVector3(0, 0, radius_);
    const double gap = lowest.z();
    // Bullet makes contact points within its breaking threshold; a ball higher up is free.
    if (gap > kReach) return;
    btMultiBodySolverConstraint& row = rows.expandNonInitializing();
    row.m_orgConstraint = this;
    row.m_orgDofIndex = 0;
    row.m_relpos1CrossNormal.setValue(0, 0, 0);
    row.m_contactNormal1.setValue(0, 0, 0);
    row.m_relpos2CrossNormal.setValue(0, 0, 0);
    row.m_contactNormal2.setValue(0, 0, 0);
    row.m_angularComponentA.setValue(0, 0, 0);
    row.m_angularComponentB.setValue(0, 0, 0);
    row.m_solverBodyIdA = data.m_fixedBodyId;
    row.m_solverBodyIdB = data.m_fixedBodyId;
    const double approach =
        gap > 0.0 ? -gap / info.m_timeStep : -gap * info.m_erp2 / info.m_timeStep;
    const btVector3 floor_point(lowest.x(), lowest.y(), 0.0);
    fillMultiBodyConstraint(row, data, nullptr, nullptr, btVector3(0, 0, 0), btVector3(0, 0, 1),
                            lowest, floor_point, 0.0, info, 0.0, kMaxImpulse, false, 1.0, false,
                            approach);
  }

  void debugDraw(class btIDebugDraw*) override {}

 private:
  static constexpr double kReach = 0.02;  // [m], Bullet's default contact breaking threshold
  static constexpr double kMaxImpulse = 1e10;

  btVector3 centre_;
  double radius_;
};

}  // namespace formation
