#include "core/model/urdf_numbers.hpp"

#include <tinyxml.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace pronk::model {
namespace {

// Physical bounds: generous for any legged robot, and far below values that are typos.
constexpr double kMaxMass = 1e4;      // kg
constexpr double kMaxInertia = 1e4;   // kg·m²
constexpr double kMaxLength = 100.0;  // m, origins and sizes
constexpr double kMaxAngle = 100.0;   // rad, rpy and joint limits
constexpr double kMaxEffort = 1e5;    // N·m or N
constexpr double kMaxSpeed = 1e4;     // rad/s or m/s

class Checker {
 public:
  std::vector<std::string> faults;

  // `count` finite numbers in `attr` of `e`, each |x| ≤ bound (and > 0 or ≥ 0 when asked).
  enum class Sign { kAny, kPositive, kNonNegative };
  void numbers(const TiXmlElement* e, const char* attr, int count, double bound, Sign sign, const std::string& owner,
               bool required = true) {
    const char* v = e->Attribute(attr);
    const std::string where = owner + " <" + e->Value() + "> " + attr;
    if (v == nullptr) {
      if (required) faults.push_back(where + ": missing");
      return;
    }
    std::istringstream in(v);
    std::string token;
    int n = 0;
    bool ok = true;
    while (in >> token) {
      ++n;
      char* end = nullptr;
      errno = 0;
      const double x = std::strtod(token.c_str(), &end);
      if (end == token.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(x) || std::abs(x) > bound ||
          (sign == Sign::kPositive && !(x > 0)) || (sign == Sign::kNonNegative && x < 0))
        ok = false;
    }
    if (!ok || n != count) {
      std::string want = count == 1 ? "a finite number" : std::to_string(count) + " finite numbers";
      if (sign == Sign::kPositive) want += " > 0";
      if (sign == Sign::kNonNegative) want += " >= 0";
      std::ostringstream b;
      b << bound;
      faults.push_back(where + "=\"" + v + "\": must be " + want + " of magnitude at most " + b.str());
    }
  }

  void origin(const TiXmlElement* parent, const std::string& owner) {
    if (const TiXmlElement* o = parent->FirstChildElement("origin")) {
      numbers(o, "xyz", 3, kMaxLength, Sign::kAny, owner, false);
      numbers(o, "rpy", 3, kMaxAngle, Sign::kAny, owner, false);
    }
  }

  void geometry(const TiXmlElement* shape_parent, const std::string& owner) {
    origin(shape_parent, owner);
    const TiXmlElement* g = shape_parent->FirstChildElement("geometry");
    if (g == nullptr) return;
    if (const TiXmlElement* s = g->FirstChildElement("sphere"))
      numbers(s, "radius", 1, kMaxLength, Sign::kPositive, owner);
    if (const TiXmlElement* b = g->FirstChildElement("box")) numbers(b, "size", 3, kMaxLength, Sign::kPositive, owner);
    if (const TiXmlElement* c = g->FirstChildElement("cylinder")) {
      numbers(c, "radius", 1, kMaxLength, Sign::kPositive, owner);
      numbers(c, "length", 1, kMaxLength, Sign::kPositive, owner);
    }
  }

  void link(const TiXmlElement* l) {
    const std::string owner = std::string("link '") + (l->Attribute("name") ? l->Attribute("name") : "?") + "'";
    if (const TiXmlElement* in = l->FirstChildElement("inertial")) {
      origin(in, owner);
      if (const TiXmlElement* m = in->FirstChildElement("mass"))
        numbers(m, "value", 1, kMaxMass, Sign::kNonNegative, owner);
      else
        faults.push_back(owner + " <inertial>: no <mass> (urdfdom would take 0 kg)");
      if (const TiXmlElement* i = in->FirstChildElement("inertia")) {
        for (const char* a : {"ixx", "iyy", "izz"}) numbers(i, a, 1, kMaxInertia, Sign::kNonNegative, owner);
        for (const char* a : {"ixy", "ixz", "iyz"}) numbers(i, a, 1, kMaxInertia, Sign::kAny, owner);
      } else {
        faults.push_back(owner + " <inertial>: no <inertia>");
      }
    }
    for (const TiXmlElement* c = l->FirstChildElement("collision"); c != nullptr;
         c = c->NextSiblingElement("collision"))
      geometry(c, owner);
  }

  void joint(const TiXmlElement* j) {
    const std::string owner = std::string("joint '") + (j->Attribute("name") ? j->Attribute("name") : "?") + "'";
    origin(j, owner);
    if (const TiXmlElement* a = j->FirstChildElement("axis")) numbers(a, "xyz", 3, kMaxLength, Sign::kAny, owner);
    if (const TiXmlElement* l = j->FirstChildElement("limit")) {
      numbers(l, "lower", 1, kMaxAngle, Sign::kAny, owner, false);
      numbers(l, "upper", 1, kMaxAngle, Sign::kAny, owner, false);
      numbers(l, "effort", 1, kMaxEffort, Sign::kPositive, owner, false);
      numbers(l, "velocity", 1, kMaxSpeed, Sign::kPositive, owner, false);
    }
  }
};

}  // namespace

std::vector<std::string> urdfNumberFaults(const std::string& xml) {
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  const TiXmlElement* robot = doc.Error() ? nullptr : doc.FirstChildElement("robot");
  if (robot == nullptr) return {};  // not a URDF at all: urdfdom's own error says so
  Checker c;
  for (const TiXmlElement* l = robot->FirstChildElement("link"); l != nullptr; l = l->NextSiblingElement("link"))
    c.link(l);
  for (const TiXmlElement* j = robot->FirstChildElement("joint"); j != nullptr; j = j->NextSiblingElement("joint"))
    c.joint(j);
  return c.faults;
}

}  // namespace pronk::model
