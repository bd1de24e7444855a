#include "test/support/robot_variants.hpp"

#include <unistd.h>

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

}  // namespace

std::string writeA30Variant(const A30Variant& v, const std::string& tag) {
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
    }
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
  std::ofstream(dir / "a30.urdf") << urdf;
  std::ofstream(dir / "robot.yaml") << cfg;
  return (dir / "robot.yaml").string();
}

}  // namespace pronk::test
