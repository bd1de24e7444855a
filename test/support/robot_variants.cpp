#include "test/support/robot_variants.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <stdexcept>

#include "test/support/random_robot.hpp"

namespace pronk::test {
namespace {

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Replaces `from` in text, which must hold it.
void replaceAll(std::string& text, const std::string& from, const std::string& to) {
  std::size_t pos = text.find(from);
  if (pos == std::string::npos) throw std::runtime_error("variant: no '" + from + "' to replace");
  for (; pos != std::string::npos; pos = text.find(from, pos + to.size())) text.replace(pos, from.size(), to);
}

// An ASCII STL of the box [c − h, c + h], twelve triangles.
std::string boxStl(const double c[3], const double h[3]) {
  std::string out = "solid box\n";
  auto corner = [&](int i) {
    char b[96];
    std::snprintf(b, sizeof b, "vertex %.9g %.9g %.9g\n", c[0] + ((i & 1) ? h[0] : -h[0]),
                  c[1] + ((i & 2) ? h[1] : -h[1]), c[2] + ((i & 4) ? h[2] : -h[2]));
    return std::string(b);
  };
  const int faces[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
  for (const auto& f : faces) {
    const int tris[2][3] = {{f[0], f[1], f[2]}, {f[0], f[2], f[3]}};
    for (const auto& t : tris) {
      out += "facet normal 0 0 0\nouter loop\n" + corner(t[0]) + corner(t[1]) + corner(t[2]) + "endloop\nendfacet\n";
    }
  }
  return out + "endsolid box\n";
}

}  // namespace

std::string writeA30Variant(const A30Variant& v, const std::string& tag, const std::string& gains) {
  std::string urdf = readFile(sourceDir() + "/config/robots/a30.urdf");
  std::string cfg = readFile(robotConfigPath("a30"));
  const char* legs[] = {"LF", "RF", "LH", "RH"};
  const char* maker[] = {"FL", "FR", "HL", "HR"};
  const std::string centre = v.raised_foot_frames ? "-" + std::to_string(kFootFrameRaise) : "0";
  for (const char* leg : legs) {
    const std::string foot = std::string(leg) + "_FOOT";
    const std::size_t begin = urdf.find("<link name=\"" + foot + "\">");
    const std::size_t end = urdf.find("</link>", begin);
    std::string link = urdf.substr(begin, end - begin);
    if (v.raised_foot_frames) replaceAll(link, "<origin xyz=\"0 0 0\"", "<origin xyz=\"0 0 " + centre + "\"");
    if (v.mesh_feet) replaceAll(link, "<sphere radius=\"0.03\"/>", "<mesh filename=\"package://a30/foot.stl\"/>");
    urdf.replace(begin, end - begin, link);
    if (v.raised_foot_frames) {
      const std::size_t joint = urdf.find("<joint name=\"" + foot + "_FIXED\"");
      const std::size_t origin = urdf.find("<origin xyz=\"0 0 -0.3\"", joint);
      urdf.replace(origin, std::string("<origin xyz=\"0 0 -0.3\"").size(),
                   "<origin xyz=\"0 0 " + std::to_string(-0.3 + kFootFrameRaise) + "\"");
    }
    if (v.mesh_feet) {
      replaceAll(cfg, "foot: " + foot + "}",
                 "foot: " + foot + ", contact: {radius: 0.03, centre: [0, 0, " + centre + "]}}");
    }
  }
  if (v.knees_in) {
    for (const char* leg : {"LH", "RH"}) {
      const std::size_t joint = urdf.find(std::string("<joint name=\"") + leg + "_KFE\"");
      const std::string from = "<limit lower=\"-2.8\" upper=\"0\"";
      urdf.replace(urdf.find(from, joint), from.size(), "<limit lower=\"0\" upper=\"2.8\"");
      replaceAll(cfg, std::string(leg) + "_KFE: {position: [-2.7, -0.05]",
                 std::string(leg) + "_KFE: {position: [0.05, 2.7]");
      replaceAll(cfg, std::string("    ") + leg + ": [0.0, 0.6, -1.2]",
                 std::string("    ") + leg + ": [0.0, -0.6, 1.2]");
      replaceAll(cfg, std::string("    ") + leg + ": [0.0, 0.8, -1.6]",  // the calibration jig's, mirrored
                 std::string("    ") + leg + ": [0.0, -0.8, 1.6]");
    }
  }
  if (!gains.empty()) {
    const std::string key = "\ngains:\n";
    const std::size_t begin = cfg.find(key);
    if (begin == std::string::npos) throw std::runtime_error("the a30's config has no gains: block");
    std::size_t end = cfg.find("\n", begin + key.size());  // its keys, indented, end at the next unindented line
    while (end != std::string::npos && end + 1 < cfg.size() && cfg[end + 1] == ' ') end = cfg.find("\n", end + 1);
    cfg.replace(begin + 1, (end == std::string::npos ? cfg.size() : end) - begin - 1, "gains: " + gains);
  }
  if (v.maker_leg_names) {
    for (int k = 0; k < 4; ++k) {
      replaceAll(cfg, std::string("{name: ") + legs[k] + ",", std::string("{name: ") + maker[k] + ",");
      replaceAll(cfg, std::string("    ") + legs[k] + ": [", std::string("    ") + maker[k] + ": [");
    }
    // The list in another order: hind right first, front left last.
    const std::size_t begin = cfg.find("  - {name: FL,");
    const std::size_t end = cfg.find("\n\n", begin);
    std::string lines = cfg.substr(begin, end - begin);
    std::vector<std::string> entries;
    for (std::size_t p = 0; p < lines.size();) {
      const std::size_t q = lines.find('\n', p);
      entries.push_back(lines.substr(p, q == std::string::npos ? std::string::npos : q - p));
      p = q == std::string::npos ? lines.size() : q + 1;
    }
    cfg.replace(begin, end - begin, entries[3] + "\n" + entries[2] + "\n" + entries[1] + "\n" + entries[0]);
  }
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("pronk_variant_" + tag + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  if (v.mesh_base != A30Variant::MeshBase::kNo) {
    // The file's box: centre c, half-sizes of 0.25 × 0.55 × 0.18 / 2 / 2 (x and y swapped for the
    // URDF's turn); the origin puts the scaled, turned centre back at the base's origin.
    const double c[3] = {0.005, -0.01, 0.015};
    const double h[3] = {0.0625, 0.1375, 0.045};
    if (v.mesh_base == A30Variant::MeshBase::kYes) std::ofstream(dir / "base.stl") << boxStl(c, h);
    replaceAll(
        urdf,
        "<collision>\n      <origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>\n      <geometry><box size=\"0.55 0.25 0.18\"/>",
        "<collision>\n      <origin xyz=\"-0.02 -0.01 -0.03\" rpy=\"0 0 1.5707963267948966\"/>\n      "
        "<geometry><mesh filename=\"base.stl\" scale=\"2 2 2\"/>");
  }
  std::ofstream(dir / "a30.urdf") << urdf;
  std::ofstream(dir / "robot.yaml") << cfg;
  return (dir / "robot.yaml").string();
}

}  // namespace pronk::test
