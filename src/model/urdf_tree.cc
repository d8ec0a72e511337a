#include "model/urdf_tree.h"

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <mutex>

#include "common/error.h"
#include "common/input_file.h"
#include "model/urdf_checks.h"

namespace formation {
namespace {

constexpr std::uintmax_t kMaxUrdfBytes = 16u << 20;

// Collects liburdfdom's messages (it logs why a file does not parse, then returns null).
class CollectingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN)
      messages += (messages.empty() ? "" : "; ") + text;
  }
  std::string messages;
};

urdf::ModelInterfaceSharedPtr Parse(const std::string& path, const std::string& text) {
  // Before TinyXML sees the text (it reads past the end of one that ends inside a UTF-8
  // sequence) and before liburdfdom drops what it cannot read.
  CheckUrdfText(path, text);
  {
    TiXmlDocument document;
    document.Parse(text.c_str());
    CheckUrdfNumbers(path, document);
  }
  static std::mutex mutex;  // console_bridge's handler is one per process
  const std::lock_guard<std::mutex> lock(mutex);
  CollectingHandler handler;
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(text);
  console_bridge::restorePreviousOutputHandler();
  if (!model || !model->getRoot()) {
    FailInUrdf(path, "not a URDF liburdfdom can read" +
                         (handler.messages.empty() ? std::string() : ": " + handler.messages));
  }
  return model;
}

// What liburdfdom does not keep: the order of the <link> elements, and the only friction URDF
// files carry, <gazebo reference="LINK"><mu1>μ</mu1></gazebo>.
void ReadWhatUrdfdomSkips(const std::string& text, UrdfTree* tree,
                          std::map<std::string, int>* link_order) {
  TiXmlDocument document;
  document.Parse(text.c_str());
  const TiXmlElement* robot = document.RootElement();
  if (!robot) return;
  for (const TiXmlElement* link = robot->FirstChildElement("link"); link;
       link = link->NextSiblingElement("link")) {
    if (const char* name = link->Attribute("name")) {
      link_order->emplace(name, static_cast<int>(link_order->size()));
    }
  }
  // liburdfdom reads a missing <limit effort> as 0, as it reads effort="0".
  for (const TiXmlElement* joint = robot->FirstChildElement("joint"); joint;
       joint = joint->NextSiblingElement("joint")) {
    const char* name = joint->Attribute("name");
    const TiXmlElement* limit = joint->FirstChildElement("limit");
    if (!name || !limit) continue;
    for (const char* attribute : {"effort", "velocity"}) {
      if (limit->Attribute(attribute)) tree->limit_attributes.insert({name, attribute});
    }
  }
  for (const TiXmlElement* gazebo = robot->FirstChildElement("gazebo"); gazebo;
       gazebo = gazebo->NextSiblingElement("gazebo")) {
    const char* reference = gazebo->Attribute("reference");
    const TiXmlElement* mu = gazebo->FirstChildElement("mu1");
    if (!reference || !mu || !mu->GetText()) continue;
    char* end = nullptr;
    const double value = std::strtod(mu->GetText(), &end);
    if (end == mu->GetText() || !std::isfinite(value) || value <= 0.0) {
      FailInUrdf(tree->path, "<gazebo reference=\"" + std::string(reference) +
                                 "\"><mu1> = " + mu->GetText() + ": must be a number > 0");
    }
    tree->gazebo_mu[reference] = value;
  }
}

urdf::LinkConstSharedPtr FindChild(const urdf::LinkConstSharedPtr& link, const std::string& name) {
  for (const urdf::LinkSharedPtr& child : link->child_links) {
    if (child->name == name) return child;
  }
  return nullptr;
}

void Place(const urdf::LinkConstSharedPtr& link, const Eigen::Isometry3d& pose, bool moving,
           const std::string& joint, UrdfTree* tree) {
  tree->links.push_back({link, pose, moving, joint});
  for (const urdf::JointSharedPtr& child : link->child_joints) {
    const urdf::LinkConstSharedPtr child_link = FindChild(link, child->child_link_name);
    const bool fixed = child->type == urdf::Joint::FIXED;
    Place(child_link, pose * ToEigen(child->parent_to_joint_origin_transform), moving || !fixed,
          child->name, tree);
    tree->joints[child->name] = child;
  }
}

}  // namespace

const PlacedLink* UrdfTree::Find(const std::string& name) const {
  for (const PlacedLink& placed : links) {
    if (placed.link->name == name) return &placed;
  }
  return nullptr;
}

UrdfTree ReadUrdfTree(const std::string& path) {
  UrdfTree tree;
  tree.path = path;
  const std::string text = ReadInputFile(path, "URDF file", kMaxUrdfBytes);
  tree.urdf = Parse(path, text);
  std::map<std::string, int> link_order;
  ReadWhatUrdfdomSkips(text, &tree, &link_order);
  Place(tree.urdf->getRoot(), Eigen::Isometry3d::Identity(), false, "", &tree);
  // liburdfdom keeps links by name; the model keeps them (and so its casters) in file order.
  std::stable_sort(tree.links.begin() + 1, tree.links.end(),
                   [&link_order](const PlacedLink& a, const PlacedLink& b) {
                     return link_order[a.link->name] < link_order[b.link->name];
                   });
  return tree;
}

void FailInUrdf(const std::string& path, const std::string& what) {
  throw InputError(path + ": " + what);
}

Eigen::Vector3d ToEigen(const urdf::Vector3& v) { return {v.x, v.y, v.z}; }

Eigen::Isometry3d ToEigen(const urdf::Pose& pose) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() =
      Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
          .normalized()
          .toRotationMatrix();
  t.translation() = ToEigen(pose.position);
  return t;
}

std::string Quote(const std::string& name) { return "'" + name + "'"; }

}  // namespace formation
