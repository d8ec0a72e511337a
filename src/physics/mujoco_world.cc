#include "physics/mujoco_world.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <mutex>

#include "backends/mujoco.h"
#include "common/error.h"
#include "common/number_format.h"

namespace formation {
namespace {

constexpr double kGravity = 9.81;         // [m/s²]
constexpr double kChassisFriction = 0.5;  // as Bullet's and ODE's chassis
// Contacts a world holds at most: per slot its wheels and casters on the floor, and this many
// more (the hull on the floor, on its neighbours and on obstacles, the wheels on obstacles).
// MuJoCo 2.2.2 sizes a world's memory by the square of the constraint rows it may hold (a
// dense matrix of rows by rows, and its stack), and its speed follows: sized for 12 contacts a
// diffbot, one world of 100 robots ran at 2.4x real time; for 8, at 4.1x, in 170 MB. A world
// whose robots touch more than that ends the run with a fault that says so.
constexpr int kOtherContactsPerSlot = 4;
// The wheel servos (mujoco_world.h): a time constant of steps and an impedance at which each
// closes about 70 % of its error per step, as Bullet's and ODE's motors do.
constexpr double kServoSteps = 2.86;
constexpr double kServoImpedance = 0.95;
constexpr double kFloorTimeConstant = 0.004;  // [s] (MujocoWorldXml)
constexpr double kFloorImpedance = 0.9975;

std::string N(double value) { return FormatNumber(value); }

std::string Vector(double x, double y, double z) { return N(x) + " " + N(y) + " " + N(z); }

// Coulomb friction μ for a contact pair of condim 3 (no torsional or rolling friction).
std::string Friction(double mu) { return N(mu) + " " + N(mu) + " 0 0 0"; }

// The chassis: its frame at the chassis's centre of mass, the caster balls carried by it as
// point masses (parallel axes about that centre, as Bullet's body carries them).
void AppendChassisInertia(const RobotModel& model, std::string* xml) {
  const std::array<double, 3>& com = model.chassis_com;
  double mass = model.chassis_mass;
  std::array<double, 3> inertia = model.chassis_inertia;
  for (const CasterSpec& caster : model.casters) {
    const double d[3] = {caster.x - com[0], caster.y - com[1],
                         -model.wheel_radius + caster.radius + caster.clearance - com[2]};
    mass += model.caster_mass;
    inertia[0] += model.caster_mass * (d[1] * d[1] + d[2] * d[2]);
    inertia[1] += model.caster_mass * (d[0] * d[0] + d[2] * d[2]);
    inertia[2] += model.caster_mass * (d[0] * d[0] + d[1] * d[1]);
  }
  *xml += "<inertial pos=\"0 0 0\" mass=\"" + N(mass) + "\" diaginertia=\"" +
          Vector(inertia[0], inertia[1], inertia[2]) + "\"/>";
}

// `timestep`: the chassis's contacts are as stiff as MuJoCo allows (a time constant of two
// steps), so that robots pushing each other do not sink into each other.
void AppendRobot(const RobotModel& model, int slot, int mesh, double timestep, std::string* xml) {
  const std::string s = std::to_string(slot);
  const std::array<double, 3>& com = model.chassis_com;
  const double r = model.wheel_radius;
  *xml += "<body name=\"chassis" + s + "\"><freejoint name=\"free" + s + "\"/>";
  AppendChassisInertia(model, xml);
  *xml += "<geom name=\"hull" + s + "\" type=\"mesh\" mesh=\"chassis" + std::to_string(mesh) +
          "\" pos=\"" + Vector(-com[0], -com[1], -com[2]) +
          "\" contype=\"1\" conaffinity=\"1\" friction=\"" + N(kChassisFriction) +
          " 0 0\" solref=\"" + N(2.0 * timestep) + " 1\"/>";
  for (size_t k = 0; k < model.casters.size(); ++k) {
    const CasterSpec& caster = model.casters[k];
    *xml += "<geom name=\"caster" + s + "_" + std::to_string(k) + "\" type=\"sphere\" size=\"" +
            N(caster.radius) + "\" pos=\"" +
            Vector(caster.x - com[0], caster.y - com[1],
                   caster.radius + caster.clearance - r - com[2]) +
            "\"/>";
  }
  // Wheels: the model's disc inertia rolling on exact spheres (as Bullet's and ODE's), on
  // hinges about the chassis y axis: forward rolling is a positive rate.
  for (const char* side : {"left", "right"}) {
    const double y = (std::strcmp(side, "left") == 0 ? 0.5 : -0.5) * model.track;
    *xml +=
        std::string("<body name=\"") + side + s + "\" pos=\"" +
        Vector(-com[0], y - com[1], -com[2]) + "\"><joint name=\"" + side + s +
        "\" type=\"hinge\" axis=\"0 1 0\" frictionloss=\"" + N(model.max_torque) +
        "\" solreffriction=\"" + N(kServoSteps * timestep) + " 1\" solimpfriction=\"" +
        N(kServoImpedance) + " " + N(kServoImpedance) +
        " 0.001\"/><inertial pos=\"0 0 0\" mass=\"" + N(model.wheel_mass) + "\" diaginertia=\"" +
        Vector(model.wheel_radial_inertia, model.wheel_axial_inertia, model.wheel_radial_inertia) +
        "\"/><geom name=\"" + side + "wheel" + s + "\" type=\"sphere\" size=\"" + N(r) +
        "\"/></body>";
  }
  *xml += "</body>";
}

// The explicit contact pairs of a slot: with the floor, and with each obstacle.
void AppendPairs(const Scene& scene, const RobotModel& model, int slot, std::string* xml) {
  const std::string s = std::to_string(slot);
  const double ground = scene.physics.ground_friction;
  std::vector<std::string> others = {"floor"};
  for (size_t k = 0; k < scene.obstacles.size(); ++k) {
    others.push_back("obstacle" + std::to_string(k));
  }
  for (const std::string& other : others) {
    for (const char* side : {"left", "right"}) {
      *xml += "<pair geom1=\"" + std::string(side) + "wheel" + s + "\" geom2=\"" + other +
              "\" friction=\"" + Friction(model.wheel_friction * ground) + "\"/>";
    }
    *xml += "<pair geom1=\"hull" + s + "\" geom2=\"" + other + "\" friction=\"" +
            Friction(kChassisFriction * ground) + "\"/>";
  }
  for (size_t k = 0; k < model.casters.size(); ++k) {
    *xml +=
        "<pair geom1=\"caster" + s + "_" + std::to_string(k) + "\" geom2=\"floor\" condim=\"1\"/>";
  }
}

void AppendMesh(const RobotModel& model, int index, std::string* xml) {
  *xml += "<mesh name=\"chassis" + std::to_string(index) + "\" vertex=\"";
  const Mesh& mesh = model.chassis_mesh;
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    *xml += (i ? " " : "") + N(static_cast<double>(mesh.positions[i]));
  }
  *xml += "\"/>";
}

int MeshIndex(const std::vector<const RobotModel*>& meshes, const RobotModel* model) {
  for (size_t j = 0; j < meshes.size(); ++j) {
    if (meshes[j] == model) return static_cast<int>(j);
  }
  return -1;
}

}  // namespace

std::string MujocoWorldXml(const Scene& scene, const std::vector<const RobotModel*>& slot_models,
                           const std::vector<const RobotModel*>& meshes,
                           const MujocoOptions& options) {
  const int slots = static_cast<int>(slot_models.size());
  const int obstacles = static_cast<int>(scene.obstacles.size());
  // Constraint rows: 4 per contact of condim 3 (a pyramid's 2 (condim - 1), an elliptic cone's
  // 3), 1 per caster, and each wheel servo's.
  int contacts = 0, rows = 0;
  for (const RobotModel* model : slot_models) {
    const int casters = static_cast<int>(model->casters.size());
    contacts += 2 + casters + kOtherContactsPerSlot;
    rows += 4 * (2 + kOtherContactsPerSlot) + casters + 2;
  }
  std::string xml =
      "<mujoco model=\"formation\"><compiler angle=\"radian\" "
      "inertiafromgeom=\"false\"/>";
  // The solver, its iterations and the cone are set on the compiled model (CompileMujocoWorld).
  // Sparse Jacobians: a world's robots are independent bodies, and the dense ones (MuJoCo's
  // choice below 60 degrees of freedom) made the limited paper scene's 4 robots 20 % slower.
  xml += "<option timestep=\"" + N(options.timestep) + "\" gravity=\"0 0 " + N(-kGravity) +
         "\" jacobian=\"sparse\"/>";
  xml += "<size nconmax=\"" + std::to_string(std::max(1, contacts)) + "\" njmax=\"" +
         std::to_string(std::max(1, rows)) + "\"/>";
  // Every geom collides only as a pair below, but the chassis hulls with each other. Floor and
  // obstacle contacts (the pairs): a time constant of 4 ms, or four steps, and an
  // impedance of 0.9975, where MuJoCo's defaults (20 ms, 0.9-0.95) let a wheel sink 0.2 mm
  // into the floor under its load, rolling 0.18 % short of the other engines on the same
  // wheel targets. Two steps (MuJoCo's stiffest) bounced the diffbot to 17-23° of tilt in a
  // hard turn at 3 m/s, at any rate; four keep it at 2-4° (physics_envelope --rate-table).
  const double pair_time = std::max(kFloorTimeConstant, 4.0 * options.timestep);
  xml += "<default><geom contype=\"0\" conaffinity=\"0\" condim=\"3\"/><pair solref=\"" +
         N(pair_time) + " 1\" solimp=\"" + N(kFloorImpedance) + " " + N(kFloorImpedance) +
         " 0.001\"/></default><asset>";
  for (size_t j = 0; j < meshes.size(); ++j) AppendMesh(*meshes[j], static_cast<int>(j), &xml);
  xml += "</asset><worldbody><geom name=\"floor\" type=\"plane\" size=\"0 0 1\"/>";
  for (int k = 0; k < obstacles; ++k) {
    const Obstacle& o = scene.obstacles[static_cast<size_t>(k)];
    const bool box = o.shape == Obstacle::Shape::kBox;
    xml += "<geom name=\"obstacle" + std::to_string(k) + "\" type=\"" +
           (box ? "box\" size=\"" + Vector(0.5 * o.size_x, 0.5 * o.size_y, 0.5 * o.height)
                : "cylinder\" size=\"" + N(o.radius) + " " + N(0.5 * o.height)) +
           "\" pos=\"" + Vector(o.x, o.y, 0.5 * o.height) + "\" euler=\"0 0 " + N(o.yaw) + "\"/>";
  }
  for (int slot = 0; slot < slots; ++slot) {
    const RobotModel* model = slot_models[static_cast<size_t>(slot)];
    AppendRobot(*model, slot, MeshIndex(meshes, model), options.timestep, &xml);
  }
  xml += "</worldbody><contact>";
  for (int slot = 0; slot < slots; ++slot) {
    AppendPairs(scene, *slot_models[static_cast<size_t>(slot)], slot, &xml);
  }
  xml += "</contact></mujoco>";
  return xml;
}

MujocoModel CompileMujocoWorld(const Scene& scene,
                               const std::vector<const RobotModel*>& slot_models,
                               const MujocoOptions& options) {
  std::vector<const RobotModel*> meshes;
  for (const RobotModel* model : slot_models) {
    if (MeshIndex(meshes, model) < 0) meshes.push_back(model);
  }
  const std::string xml = MujocoWorldXml(scene, slot_models, meshes, options);
  // mjVFS holds 2000 names of 1000 bytes: too large for a thread's stack.
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* const name = "world.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0) {
    throw InputError("MuJoCo: the world's model could not be put into its file system");
  }
  std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), name)], xml.data(), xml.size());
  char error[1000] = "";
  mjModel* model = nullptr;
  {
    // MuJoCo 2.2.2's XML reader and compiler are not documented as thread-safe.
    static std::mutex compiling;
    const std::lock_guard<std::mutex> lock(compiling);
    model = mj_loadXML(name, vfs.get(), error, sizeof(error));
  }
  mj_deleteVFS(vfs.get());
  if (model == nullptr) {
    if (std::strstr(error, "mjData") != nullptr) {
      throw InputError("MuJoCo could not make the data of a world of " +
                       std::to_string(slot_models.size()) +
                       " robots (MuJoCo 2.2.2's constraint matrices grow with the square of a "
                       "world's robots, and robots that may touch share a world): " +
                       error);
    }
    throw InputError(std::string("MuJoCo refused the robots' model: ") + error);
  }
  const mjtSolver solvers[] = {mjSOL_NEWTON, mjSOL_CG, mjSOL_PGS};  // MujocoSolver's order
  const mjtCone cones[] = {mjCONE_PYRAMIDAL, mjCONE_ELLIPTIC};      // MujocoCone's
  model->opt.solver = solvers[options.solver];
  model->opt.iterations = options.iterations;
  model->opt.cone = cones[options.cone];
  return MujocoModel(model);
}

MujocoSlot MujocoSlotOf(const mjModel& model, int slot) {
  // Bodies: the world, then each slot's chassis, left wheel, right wheel; joints likewise.
  MujocoSlot where;
  where.chassis_body = 1 + 3 * slot;
  const int free = 3 * slot;
  where.qpos = model.jnt_qposadr[free];
  where.qvel = model.jnt_dofadr[free];
  for (int side = 0; side < 2; ++side) {
    where.wheel_qpos[side] = model.jnt_qposadr[free + 1 + side];
    where.wheel_qvel[side] = model.jnt_dofadr[free + 1 + side];
  }
  return where;
}

std::vector<int> MujocoGeomOwners(const mjModel& model, int obstacles) {
  std::vector<int> owners(static_cast<size_t>(model.ngeom), -1);
  for (int g = 0; g < model.ngeom; ++g) {
    const int body = model.geom_bodyid[g];
    if (body > 0) {
      owners[static_cast<size_t>(g)] = (body - 1) / 3;
    } else if (g >= 1 && g <= obstacles) {
      owners[static_cast<size_t>(g)] = -2 - (g - 1);  // after the floor, in scene order
    }
  }
  return owners;
}

void StepMujocoWorld(const mjModel& model, mjData* data, const std::vector<double>& wheel_targets,
                     std::vector<char>* saturated) {
  // mj_step's stages (no sensors, no energy), the servos' references moved in between.
  mj_checkPos(&model, data);
  mj_checkVel(&model, data);
  mj_fwdPosition(&model, data);
  mj_fwdVelocity(&model, data);
  // The joints' friction rows come first (no equality constraints), one per wheel hinge: the
  // reference −B v becomes −B (v − target).
  int rows = 0;
  while (rows < data->nefc && data->efc_type[rows] == mjCNSTR_FRICTION_DOF) {
    data->efc_aref[rows] +=
        data->efc_KBIP[4 * rows + 1] * wheel_targets[static_cast<size_t>(data->efc_id[rows])];
    ++rows;
  }
  mj_fwdActuation(&model, data);
  mj_fwdAcceleration(&model, data);
  mj_fwdConstraint(&model, data);
  mj_checkAcc(&model, data);
  mj_Euler(&model, data);
  saturated->assign(static_cast<size_t>(model.nv), 0);
  for (int row = 0; row < rows; ++row) {
    const int dof = data->efc_id[row];
    (*saturated)[static_cast<size_t>(dof)] =
        std::abs(data->efc_force[row]) >= (1.0 - 1e-6) * model.dof_frictionloss[dof];
  }
}

}  // namespace formation
