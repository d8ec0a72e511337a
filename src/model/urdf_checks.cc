#include "model/urdf_checks.h"

#include <tinyxml.h>

#include <cmath>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "common/error.h"
#include "common/number_format.h"

namespace formation {
namespace {

// Beyond these a number is a unit error or a typo, not a robot part.
constexpr double kMaxMass = 1e4;         // [kg]
constexpr double kMaxInertia = 1e3;      // [kg m²]
constexpr double kMaxPlacement = 100.0;  // [m], an origin's offset
constexpr double kMaxShape = 100.0;      // [m], a primitive's size
constexpr double kMaxScale = 100.0;      // a mesh's scale factor
constexpr double kMaxEffort = 1e4;       // [N m]
constexpr double kMaxVelocity = 1e4;     // [rad/s]

// The length of the UTF-8 sequence at `at`, or 0 where it is not well formed (overlong forms,
// surrogates and code points past U+10FFFF included).
size_t SequenceLength(const std::string& text, size_t at) {
  const auto byte = [&](size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char lead = byte(at);
  if (lead < 0x80) return 1;
  size_t length = 0;
  unsigned char low = 0x80, high = 0xbf;  // the second byte's range
  if (lead >= 0xc2 && lead <= 0xdf) {
    length = 2;
  } else if (lead >= 0xe0 && lead <= 0xef) {
    length = 3;
    if (lead == 0xe0) low = 0xa0;
    if (lead == 0xed) high = 0x9f;
  } else if (lead >= 0xf0 && lead <= 0xf4) {
    length = 4;
    if (lead == 0xf0) low = 0x90;
    if (lead == 0xf4) high = 0x8f;
  } else {
    return 0;
  }
  if (at + length > text.size()) return 0;
  if (byte(at + 1) < low || byte(at + 1) > high) return 0;
  for (size_t k = 2; k < length; ++k) {
    if (byte(at + k) < 0x80 || byte(at + k) > 0xbf) return 0;
  }
  return length;
}

struct Checker {
  const std::string& path;

  [[noreturn]] void Fail(const std::string& what) const { throw InputError(path + ": " + what); }

  // `count` numbers from `element`'s `attribute`, each checked with `valid` ("" when it holds,
  // else the constraint); none when the attribute is missing.
  std::vector<double> Numbers(const TiXmlElement& element, const char* attribute, size_t count,
                              const std::string& owner,
                              const std::function<std::string(double)>& valid) const {
    const char* text = element.Attribute(attribute);
    if (text == nullptr) return {};
    const std::string where = owner + ": <" + element.ValueStr() + " " + attribute + "=\"" +
                              std::string(text) + "\">";
    std::vector<double> values;
    const char* at = text;
    for (size_t k = 0; k < count; ++k) {
      char* end = nullptr;
      const double value = std::strtod(at, &end);
      if (end == at) {
        Fail(where + ": expected " + (count == 1 ? std::string("a number") :
                                                   std::to_string(count) + " numbers"));
      }
      if (!std::isfinite(value)) Fail(where + ": " + FormatNumber(value) + " is not a finite number");
      const std::string broken = valid(value);
      if (!broken.empty()) Fail(where + ": " + FormatNumber(value) + ": " + broken);
      values.push_back(value);
      at = end;
    }
    while (*at == ' ' || *at == '\t' || *at == '\n' || *at == '\r') ++at;
    if (*at != '\0') {
      Fail(where + ": expected " +
           (count == 1 ? std::string("a number") : std::to_string(count) + " numbers") +
           ", and nothing after");
    }
    return values;
  }

  static std::function<std::string(double)> Within(double low, double high, bool open_low,
                                                   const std::string& unit) {
    return [=](double value) -> std::string {
      const bool low_ok = open_low ? value > low : value >= low;
      if (low_ok && value <= high) return "";
      return std::string("must be in ") + (open_low ? "(" : "[") + FormatNumber(low) + ", " +
             FormatNumber(high) + "]" + unit;
    };
  }

  void Origin(const TiXmlElement& parent, const std::string& owner) const {
    for (const TiXmlElement* origin = parent.FirstChildElement("origin"); origin;
         origin = origin->NextSiblingElement("origin")) {
      Numbers(*origin, "xyz", 3, owner, Within(-kMaxPlacement, kMaxPlacement, false, " m"));
      Numbers(*origin, "rpy", 3, owner, Within(-1e3, 1e3, false, " rad"));
    }
  }

  void Geometry(const TiXmlElement& shape, const std::string& owner) const {
    const TiXmlElement* geometry = shape.FirstChildElement("geometry");
    if (!geometry) return;
    const auto size = Within(0.0, kMaxShape, true, " m");
    if (const TiXmlElement* cylinder = geometry->FirstChildElement("cylinder")) {
      Numbers(*cylinder, "radius", 1, owner, size);
      Numbers(*cylinder, "length", 1, owner, size);
    }
    if (const TiXmlElement* sphere = geometry->FirstChildElement("sphere")) {
      Numbers(*sphere, "radius", 1, owner, size);
    }
    if (const TiXmlElement* box = geometry->FirstChildElement("box")) {
      Numbers(*box, "size", 3, owner, size);
    }
    if (const TiXmlElement* mesh = geometry->FirstChildElement("mesh")) {
      Numbers(*mesh, "scale", 3, owner, Within(0.0, kMaxScale, true, ""));
    }
  }

  void Link(const TiXmlElement& link) const {
    const char* name = link.Attribute("name");
    const std::string owner = "link '" + std::string(name ? name : "") + "'";
    if (const TiXmlElement* inertial = link.FirstChildElement("inertial")) {
      Origin(*inertial, owner + " <inertial>");
      const TiXmlElement* mass = inertial->FirstChildElement("mass");
      if (mass) Numbers(*mass, "value", 1, owner, Within(0.0, kMaxMass, false, " kg"));
      if (const TiXmlElement* inertia = inertial->FirstChildElement("inertia")) {
        for (const char* moment : {"ixx", "iyy", "izz"}) {
          Numbers(*inertia, moment, 1, owner, Within(0.0, kMaxInertia, false, " kg m²"));
        }
        for (const char* product : {"ixy", "ixz", "iyz"}) {
          Numbers(*inertia, product, 1, owner, Within(-kMaxInertia, kMaxInertia, false, " kg m²"));
        }
      }
    }
    for (const char* kind : {"visual", "collision"}) {
      for (const TiXmlElement* shape = link.FirstChildElement(kind); shape;
           shape = shape->NextSiblingElement(kind)) {
        Origin(*shape, owner + " <" + kind + ">");
        Geometry(*shape, owner + " <" + kind + ">");
      }
    }
  }

  void Joint(const TiXmlElement& joint) const {
    const char* name = joint.Attribute("name");
    const std::string owner = "joint '" + std::string(name ? name : "") + "'";
    Origin(joint, owner);
    if (const TiXmlElement* axis = joint.FirstChildElement("axis")) {
      const std::vector<double> xyz = Numbers(*axis, "xyz", 3, owner, Within(-1e3, 1e3, false, ""));
      if (xyz.size() == 3 && xyz[0] == 0.0 && xyz[1] == 0.0 && xyz[2] == 0.0) {
        Fail(owner + ": <axis xyz=\"" + std::string(axis->Attribute("xyz")) +
             "\">: a zero axis has no direction");
      }
    }
    if (const TiXmlElement* limit = joint.FirstChildElement("limit")) {
      Numbers(*limit, "effort", 1, owner, Within(0.0, kMaxEffort, false, " N m"));
      Numbers(*limit, "velocity", 1, owner, Within(0.0, kMaxVelocity, false, " rad/s"));
      Numbers(*limit, "lower", 1, owner, Within(-1e6, 1e6, false, ""));
      Numbers(*limit, "upper", 1, owner, Within(-1e6, 1e6, false, ""));
    }
  }
};

}  // namespace

void CheckUrdfText(const std::string& path, const std::string& text) {
  for (size_t at = 0; at < text.size();) {
    if (text[at] == '\0') {
      throw InputError(path + ": byte " + std::to_string(at) + " is a NUL; a URDF is text");
    }
    const size_t length = SequenceLength(text, at);
    if (length == 0) {
      throw InputError(path + ": byte " + std::to_string(at) +
                       " is not well-formed UTF-8 (a URDF is UTF-8 text)");
    }
    at += length;
  }
}

void CheckUrdfNumbers(const std::string& path, const TiXmlDocument& document) {
  const TiXmlElement* robot = document.RootElement();
  if (!robot) return;  // liburdfdom says what is wrong with it
  const Checker checker{path};
  if (const char* name = robot->Attribute("name")) {
    for (const char* c = name; *c; ++c) {
      const auto byte = static_cast<unsigned char>(*c);
      if (byte < 0x20 || byte == 0x7f) {
        checker.Fail("<robot name=...>: the name holds a control character (byte " +
                     std::to_string(byte) + "); names are printed and written into files");
      }
    }
  }
  for (const TiXmlElement* link = robot->FirstChildElement("link"); link;
       link = link->NextSiblingElement("link")) {
    checker.Link(*link);
  }
  for (const TiXmlElement* joint = robot->FirstChildElement("joint"); joint;
       joint = joint->NextSiblingElement("joint")) {
    checker.Joint(*joint);
  }
}

}  // namespace formation
