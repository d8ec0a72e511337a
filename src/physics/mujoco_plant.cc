#include "physics/mujoco_plant.h"

#include <sys/mman.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <map>
#include <mutex>

#include "backends/mujoco.h"
#include "common/error.h"
#include "physics/mujoco_world.h"

namespace formation {
namespace {

// One robot's state while it moves between worlds (and before its first).
struct MujocoRobotState {
  std::array<double, 7> free_qpos{};  // centre of mass, then the quaternion w x y z
  std::array<double, 6> free_qvel{};  // linear (world frame), angular (body frame)
  std::array<double, 2> wheel_qpos{}, wheel_qvel{};
  std::array<double, 2> targets{};  // the wheel servos' rates [rad/s]
  std::array<double, 6> push{};     // force and torque on the chassis, world frame
  bool saturated = false;           // a servo was at the torque limit at the last step
};

// A compiled world of some robots, kept for every world that holds the same models in order.
struct CompiledWorld {
  MujocoModel model;
  std::vector<MujocoSlot> slots;
  std::vector<int> geom_owners;  // slot, −1 the floor, −2 − k obstacle k
  // mjData of worlds that held these robots and changed since, kept for the next world that
  // holds them: making one zeroes megabytes of fresh memory (its stack), which cost the
  // 1000-robot lattice, its robots regrouping, more than stepping.
  std::mutex spare_mutex;
  std::vector<mjData*> spare;

  CompiledWorld() = default;
  CompiledWorld(const CompiledWorld&) = delete;
  CompiledWorld& operator=(const CompiledWorld&) = delete;
  ~CompiledWorld() {
    for (mjData* data : spare) mj_deleteData(data);
  }

  // A data of this model as mj_makeData makes it: a spare one reset, or a new one.
  mjData* TakeData() {
    {
      const std::lock_guard<std::mutex> lock(spare_mutex);
      if (!spare.empty()) {
        mjData* data = spare.back();
        spare.pop_back();
        mj_resetData(model.get(), data);
        return data;
      }
    }
    return mj_makeData(model.get());
  }
  void GiveBack(mjData* data) {
    const std::lock_guard<std::mutex> lock(spare_mutex);
    spare.push_back(data);
  }
};

struct MujocoWorld {
  std::vector<int> members;           // robots, ascending: slot k holds members[k]
  CompiledWorld* compiled = nullptr;  // null until built for its members
  mjData* data = nullptr;
  std::string error;                  // why it cannot be stepped on
  long warnings = 0;                  // MuJoCo's warnings in its steps
  std::vector<double> wheel_targets;  // by dof, for StepMujocoWorld
  std::vector<char> saturated;        // by dof

  MujocoWorld() = default;
  MujocoWorld(const MujocoWorld&) = delete;
  MujocoWorld& operator=(const MujocoWorld&) = delete;
  ~MujocoWorld() {
    if (data) mj_deleteData(data);
  }
};

MujocoRobotState StateAtStart(const RobotModel& model, const StartState& start) {
  const double c = std::cos(start.theta), s = std::sin(start.theta);
  const std::array<double, 3>& com = model.chassis_com;
  MujocoRobotState state;
  state.free_qpos = {start.x + c * com[0] - s * com[1],
                     start.y + s * com[0] + c * com[1],
                     model.wheel_radius + com[2],
                     std::cos(0.5 * start.theta),
                     0.0,
                     0.0,
                     std::sin(0.5 * start.theta)};
  state.free_qvel = {start.v * c, start.v * s, 0.0, 0.0, 0.0, 0.0};
  const double spin = start.v / model.wheel_radius;
  state.wheel_qvel = {spin, spin};
  return state;
}

// The rotation matrix (row-major) of a unit quaternion w x y z.
std::array<double, 9> Rotation(const double* q) {
  std::array<double, 9> m;
  mju_quat2Mat(m.data(), q);
  return m;
}

// MuJoCo's memory, in huge pages: a world's data is a megabyte or more, every world's is
// touched at every physics step, and on 4 KB pages scattered over a heap the other engines
// had used, the 1000-robot lattice in 125 worlds ran at 1.4x real time against 2.7x from
// here (2 threads). Blocks come from 64 MB chunks advised as huge pages, and a freed block
// waits for the next of its size (worlds of the same robots free and make data of the same
// sizes); chunks live until the process ends. Blocks of over 16 MB (a world of some 60
// robots or more) are the C library's, advised alike.
class MujocoArena {
 public:
  void* Allocate(size_t size) {
    const size_t rounded = (size + kAlign - 1) / kAlign * kAlign + kAlign;  // + its size
    char* block = nullptr;
    if (rounded > kLarge) {
      block = static_cast<char*>(std::aligned_alloc(kAlign, rounded));
      if (block == nullptr) return nullptr;
      Advise(block, rounded);
    } else {
      const std::lock_guard<std::mutex> lock(mutex_);
      std::vector<char*>& spare = free_[rounded];
      if (!spare.empty()) {
        block = spare.back();
        spare.pop_back();
      } else {
        if (chunks_.empty() || used_ + rounded > kChunk) {
          char* chunk = static_cast<char*>(std::aligned_alloc(kHugePage, kChunk));
          if (chunk == nullptr) return nullptr;
          Advise(chunk, kChunk);
          chunks_.push_back(chunk);
          used_ = 0;
        }
        block = chunks_.back() + used_;
        used_ += rounded;
      }
    }
    *reinterpret_cast<size_t*>(block) = rounded;
    return block + kAlign;
  }

  void Free(void* memory) {
    if (memory == nullptr) return;
    char* block = static_cast<char*>(memory) - kAlign;
    const size_t rounded = *reinterpret_cast<size_t*>(block);
    if (rounded > kLarge) {
      std::free(block);
      return;
    }
    const std::lock_guard<std::mutex> lock(mutex_);
    free_[rounded].push_back(block);
  }

 private:
  static constexpr size_t kAlign = 64, kHugePage = size_t{2} << 20, kChunk = size_t{64} << 20,
                          kLarge = kChunk / 4;
  // A hint, ignored where transparent huge pages are off: the aligned interior of [at, +size).
  static void Advise(char* at, size_t size) {
    const uintptr_t begin = (reinterpret_cast<uintptr_t>(at) + kHugePage - 1) & ~(kHugePage - 1);
    const uintptr_t end = (reinterpret_cast<uintptr_t>(at) + size) & ~(kHugePage - 1);
    if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
  }

  std::mutex mutex_;
  std::map<size_t, std::vector<char*>> free_;
  std::vector<char*> chunks_;
  size_t used_ = 0;  // of the last chunk
};

MujocoArena& Arena() {
  static MujocoArena* arena = new MujocoArena;  // never destroyed: MuJoCo may free at exit
  return *arena;
}

void ConfigureMujoco() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_warning = [](const char*) {};
    mju_user_malloc = [](size_t size) { return Arena().Allocate(size); };
    mju_user_free = [](void* memory) { Arena().Free(memory); };
  });
}

}  // namespace

struct MujocoPlant::Impl {
  const Scene& scene;
  MujocoOptions options;
  std::vector<MujocoRobotState> robots;
  std::vector<int> slot_of;  // each robot's slot in its world; −1 in none
  std::vector<std::unique_ptr<MujocoWorld>> worlds;
  std::vector<int> model_id;              // each robot's model, numbered in robot order
  std::vector<const RobotModel*> models;  // each robot's model
  std::mutex cache_mutex;
  std::map<std::string, std::unique_ptr<CompiledWorld>> cache;  // by its models, in slot order

  explicit Impl(const Scene& s) : scene(s) {
    options.solver = static_cast<int>(s.physics.param("mujoco", "mujoco_solver"));
    options.iterations = static_cast<int>(s.physics.param("mujoco", "mujoco_iterations"));
    options.cone = static_cast<int>(s.physics.param("mujoco", "mujoco_cone"));
  }

  // The compiled world for `members`, compiled on first use. Called from the worlds' threads.
  CompiledWorld& Compiled(const std::vector<int>& members,
                          const std::vector<const RobotModel*>& slot_models) {
    std::string key;
    for (const int robot : members)
      key += std::to_string(model_id[static_cast<size_t>(robot)]) + ",";
    const std::lock_guard<std::mutex> lock(cache_mutex);
    std::unique_ptr<CompiledWorld>& entry = cache[key];
    if (!entry) {
      auto compiled = std::make_unique<CompiledWorld>();
      compiled->model = CompileMujocoWorld(scene, slot_models, options);
      for (size_t k = 0; k < members.size(); ++k) {
        compiled->slots.push_back(MujocoSlotOf(*compiled->model, static_cast<int>(k)));
      }
      compiled->geom_owners =
          MujocoGeomOwners(*compiled->model, static_cast<int>(scene.obstacles.size()));
      entry = std::move(compiled);
    }
    return *entry;
  }

  // Builds world `world` for its robots, from the states they brought: compiled (or taken from
  // the compiled worlds), its mjData made and filled. Runs on the world's thread.
  std::vector<const RobotModel*> ModelsOf(const MujocoWorld& world) const {
    std::vector<const RobotModel*> of;
    for (const int robot : world.members) of.push_back(models[static_cast<size_t>(robot)]);
    return of;
  }

  void MakeData(MujocoWorld* world, const std::vector<const RobotModel*>& slot_models) {
    try {
      world->compiled = &Compiled(world->members, slot_models);
    } catch (const InputError& error) {
      world->error = error.what();
      return;
    }
    world->data = world->compiled->TakeData();
    for (size_t k = 0; k < world->members.size(); ++k) {
      const int robot = world->members[k];
      slot_of[static_cast<size_t>(robot)] = static_cast<int>(k);
      const MujocoSlot& slot = world->compiled->slots[k];
      const MujocoRobotState& state = robots[static_cast<size_t>(robot)];
      std::copy(state.free_qpos.begin(), state.free_qpos.end(), world->data->qpos + slot.qpos);
      std::copy(state.free_qvel.begin(), state.free_qvel.end(), world->data->qvel + slot.qvel);
      for (int side = 0; side < 2; ++side) {
        world->data->qpos[slot.wheel_qpos[side]] = state.wheel_qpos[static_cast<size_t>(side)];
        world->data->qvel[slot.wheel_qvel[side]] = state.wheel_qvel[static_cast<size_t>(side)];
      }
      std::copy(state.push.begin(), state.push.end(),
                world->data->xfrc_applied + 6 * slot.chassis_body);
    }
  }

  // Keeps the state of every robot of world `world` and drops its mjData: its robots change.
  void Detach(MujocoWorld* world) {
    if (!world->data) return;
    const mjData& d = *world->data;
    for (size_t k = 0; k < world->members.size(); ++k) {
      const MujocoSlot& slot = world->compiled->slots[k];
      MujocoRobotState& state = robots[static_cast<size_t>(world->members[k])];
      std::copy_n(d.qpos + slot.qpos, 7, state.free_qpos.begin());
      std::copy_n(d.qvel + slot.qvel, 6, state.free_qvel.begin());
      for (int side = 0; side < 2; ++side) {
        state.wheel_qpos[static_cast<size_t>(side)] = d.qpos[slot.wheel_qpos[side]];
        state.wheel_qvel[static_cast<size_t>(side)] = d.qvel[slot.wheel_qvel[side]];
      }
      std::copy_n(d.xfrc_applied + 6 * slot.chassis_body, 6, state.push.begin());
    }
    world->compiled->GiveBack(world->data);
    world->data = nullptr;
    world->compiled = nullptr;
  }
};

MujocoPlant::MujocoPlant(const Scene& scene, int worlds)
    : RigidBodyPlant(scene, "mujoco", worlds), impl_(std::make_unique<Impl>(this->scene())) {
  ConfigureMujoco();
  Build();
  // Every world compiled now, so that a model MuJoCo refuses is bad input, not a fault.
  for (const std::unique_ptr<MujocoWorld>& world : impl_->worlds) {
    if (!world->members.empty()) impl_->MakeData(world.get(), impl_->ModelsOf(*world));
    if (!world->error.empty()) throw InputError(world->error);
  }
}

MujocoPlant::~MujocoPlant() = default;

void MujocoPlant::CheckScene(const Scene& scene) {
  const std::vector<SharedRobotModel> models = LoadAndCheckModels(scene, "mujoco");
  ConfigureMujoco();
  MujocoOptions options;
  std::vector<const RobotModel*> checked;
  for (const SharedRobotModel& model : models) {
    if (std::find(checked.begin(), checked.end(), model.get()) != checked.end()) continue;
    checked.push_back(model.get());
    try {
      CompileMujocoWorld(scene, {model.get()}, options);
    } catch (const InputError& error) {
      throw InputError(model->source_path + ": " + error.what());
    }
  }
}

void MujocoPlant::ClearWorlds() {
  impl_->worlds.clear();
  impl_->robots.clear();
  impl_->slot_of.clear();
}

void MujocoPlant::BuildWorlds() {
  Impl& impl = *impl_;
  impl.options.timestep = physics_step();
  const size_t n = impl.scene.robots.size();
  impl.robots.resize(n);
  impl.slot_of.assign(n, -1);
  impl.model_id.assign(n, 0);
  impl.models.assign(n, nullptr);
  std::vector<const RobotModel*> distinct;
  for (size_t i = 0; i < n; ++i) {
    const RobotModel& model = model_of(static_cast<int>(i));
    impl.robots[i] = StateAtStart(model, impl.scene.robots[i].start);
    impl.models[i] = &model;
    const auto found = std::find(distinct.begin(), distinct.end(), &model);
    impl.model_id[i] = static_cast<int>(found - distinct.begin());
    if (found == distinct.end()) distinct.push_back(&model);
  }
  for (int c = 0; c < world_count(); ++c) impl.worlds.push_back(std::make_unique<MujocoWorld>());
}

void MujocoPlant::AddToWorld(int robot, int world) {
  MujocoWorld& w = *impl_->worlds[static_cast<size_t>(world)];
  impl_->Detach(&w);
  w.members.insert(std::upper_bound(w.members.begin(), w.members.end(), robot), robot);
}

void MujocoPlant::RemoveFromWorld(int robot, int world) {
  MujocoWorld& w = *impl_->worlds[static_cast<size_t>(world)];
  impl_->Detach(&w);
  w.members.erase(std::find(w.members.begin(), w.members.end(), robot));
  impl_->slot_of[static_cast<size_t>(robot)] = -1;
}

void MujocoPlant::DriveWheels(int robot, const WheelTargets& targets, const ChassisPush* push) {
  Impl& impl = *impl_;
  MujocoWorld& world =
      *impl.worlds[static_cast<size_t>(robot_worlds()[static_cast<size_t>(robot)])];
  MujocoRobotState& state = impl.robots[static_cast<size_t>(robot)];
  if (!std::isfinite(targets.left + targets.right +
                     (push ? push->forward_force + push->yaw_torque : 0.0))) {
    world.error = "a non-finite force or wheel target";
    return;
  }
  const MujocoSlot* slot =
      world.data
          ? &world.compiled->slots[static_cast<size_t>(impl.slot_of[static_cast<size_t>(robot)])]
          : nullptr;
  state.targets = {targets.left, targets.right};
  state.push = {};
  if (push) {
    // Along the chassis x axis, from the quaternion the world holds (or the kept state).
    const double* q = slot ? world.data->qpos + slot->qpos + 3 : state.free_qpos.data() + 3;
    const std::array<double, 9> m = Rotation(q);
    state.push = {push->forward_force * m[0],
                  push->forward_force * m[3],
                  push->forward_force * m[6],
                  0.0,
                  0.0,
                  push->yaw_torque};
  }
  if (!slot) return;  // taken across when the world is built, at its step
  std::copy(state.push.begin(), state.push.end(),
            world.data->xfrc_applied + 6 * slot->chassis_body);
}

void MujocoPlant::StepWorld(int c, double h, std::vector<std::pair<int, int>>* touching) {
  Impl& impl = *impl_;
  MujocoWorld& world = *impl.worlds[static_cast<size_t>(c)];
  touching->clear();
  if (world.members.empty() || !world.error.empty()) return;
  if (!world.data) impl.MakeData(&world, impl.ModelsOf(world));
  if (!world.error.empty()) return;
  const mjModel& m = *world.compiled->model;
  FORMATION_DEMAND(std::abs(h - m.opt.timestep) <= 1e-12 * h);
  mjData& d = *world.data;
  world.wheel_targets.assign(static_cast<size_t>(m.nv), 0.0);
  for (size_t k = 0; k < world.members.size(); ++k) {
    const MujocoSlot& slot = world.compiled->slots[k];
    const MujocoRobotState& state = impl.robots[static_cast<size_t>(world.members[k])];
    for (int side = 0; side < 2; ++side) {
      world.wheel_targets[static_cast<size_t>(slot.wheel_qvel[side])] =
          state.targets[static_cast<size_t>(side)];
    }
  }
  StepMujocoWorld(m, &d, world.wheel_targets, &world.saturated);
  for (int w = 0; w < mjNWARNING; ++w) {
    if (d.warning[w].number == 0) continue;
    world.warnings += d.warning[w].number;
    d.warning[w].number = 0;
    if (w == mjWARN_BADQPOS || w == mjWARN_BADQVEL || w == mjWARN_BADQACC || w == mjWARN_BADCTRL) {
      world.error = "MuJoCo found the bodies' state non-finite";
    } else if (w == mjWARN_CONTACTFULL || w == mjWARN_CNSTRFULL) {
      world.error = "MuJoCo's contact list overflowed (more contacts than it was sized for)";
    }
  }
  for (size_t k = 0; k < world.members.size(); ++k) {
    const MujocoSlot& slot = world.compiled->slots[k];
    impl.robots[static_cast<size_t>(world.members[k])].saturated =
        world.saturated[static_cast<size_t>(slot.wheel_qvel[0])] ||
        world.saturated[static_cast<size_t>(slot.wheel_qvel[1])];
  }
  const std::vector<int>& owners = world.compiled->geom_owners;
  for (int k = 0; k < d.ncon; ++k) {
    int a = owners[static_cast<size_t>(d.contact[k].geom1)];
    int b = owners[static_cast<size_t>(d.contact[k].geom2)];
    if (a == -1 || b == -1 || a == b) continue;  // the floor, or a robot's own parts
    if (a >= 0) a = world.members[static_cast<size_t>(a)];
    if (b >= 0) b = world.members[static_cast<size_t>(b)];
    touching->push_back({std::min(a, b), std::max(a, b)});
  }
  std::sort(touching->begin(), touching->end());
  touching->erase(std::unique(touching->begin(), touching->end()), touching->end());
}

BodyReading MujocoPlant::ReadBody(int robot, double h) const {
  const Impl& impl = *impl_;
  const int in = robot_worlds()[static_cast<size_t>(robot)];  // −1 before its first world
  const MujocoWorld* world = in >= 0 ? impl.worlds[static_cast<size_t>(in)].get() : nullptr;
  if (world && !world->error.empty()) {
    BodyReading reading;  // MuJoCo gave up on (or reset) the step: no state to trust
    reading.com_height = std::numeric_limits<double>::quiet_NaN();
    return reading;
  }
  const RobotModel& model = model_of(robot);
  const MujocoRobotState& kept = impl.robots[static_cast<size_t>(robot)];
  const double* qpos = kept.free_qpos.data();
  const double* qvel = kept.free_qvel.data();
  double wheel[2] = {kept.wheel_qvel[0], kept.wheel_qvel[1]};
  if (world && world->data) {
    const MujocoSlot& slot =
        world->compiled->slots[static_cast<size_t>(impl.slot_of[static_cast<size_t>(robot)])];
    qpos = world->data->qpos + slot.qpos;
    qvel = world->data->qvel + slot.qvel;
    for (int side = 0; side < 2; ++side) {
      wheel[side] = world->data->qvel[slot.wheel_qvel[side]];
    }
  }
  const std::array<double, 9> m = Rotation(qpos + 3);
  // MuJoCo's angular velocity of a free joint is in the body's frame.
  const double w[3] = {m[0] * qvel[3] + m[1] * qvel[4] + m[2] * qvel[5],
                       m[3] * qvel[3] + m[4] * qvel[4] + m[5] * qvel[5],
                       m[6] * qvel[3] + m[7] * qvel[4] + m[8] * qvel[5]};
  BodyReading reading = ReadingAtCentreOfMass(model.chassis_com, qpos, m, qvel, w);
  reading.wheel_left = wheel[0];
  reading.wheel_right = wheel[1];
  reading.torque_saturated = h > 0.0 && kept.saturated;
  return reading;
}

std::string MujocoPlant::EngineJson() const {
  const Impl& impl = *impl_;
  long warnings = 0;
  for (const std::unique_ptr<MujocoWorld>& world : impl.worlds) warnings += world->warnings;
  return std::string("\"mujoco_solver\": \"") + MujocoWord("mujoco_solver", impl.options.solver) +
         "\", \"mujoco_iterations\": " + std::to_string(impl.options.iterations) +
         ", \"mujoco_cone\": \"" + MujocoWord("mujoco_cone", impl.options.cone) +
         "\", \"mujoco_worlds_compiled\": " + std::to_string(impl.cache.size()) +
         ", \"mujoco_warnings\": " + std::to_string(warnings);
}

}  // namespace formation
