// Bad numbers in a URDF: each edit of the bundled a30.urdf used to load (a mass of "heavy",
// "nan", "3.9kg" or a missing <mass> as 0 kg, silently; 1e308 and inf as they came). Each is now
// refused naming the file, the link or joint, the attribute and the value; every fault of a file
// is listed, not only the first.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "core/common/error.hpp"
#include "core/model/urdf_loader.hpp"
#include "test/support/random_robot.hpp"

namespace pronk::model {
namespace {

std::string a30() {
  std::ifstream in(test::sourceDir() + "/config/robots/a30.urdf");
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void expectRefused(const std::string& from, const std::string& to, std::initializer_list<std::string> fragments) {
  SCOPED_TRACE(from + " -> " + to);
  std::string xml = a30();
  const auto pos = xml.find(from);
  ASSERT_NE(pos, std::string::npos) << from;
  xml.replace(pos, from.size(), to);
  try {
    loadUrdfString(xml, "edited.urdf");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("edited.urdf"), std::string::npos) << msg;
    for (const std::string& f : fragments) EXPECT_NE(msg.find(f), std::string::npos) << msg;
  }
}

TEST(BadUrdf, TheUneditedFileLoads) {
  EXPECT_NO_THROW(loadUrdfString(a30(), "a30.urdf"));
}

TEST(BadUrdf, EveryNumberIsStrictFiniteAndBounded) {
  const std::string base_mass = "<mass value=\"16\"/>";
  expectRefused(base_mass, "<mass value=\"heavy\"/>", {"link 'base'", "<mass> value=\"heavy\""});
  expectRefused(base_mass, "<mass value=\"nan\"/>", {"link 'base'", "value=\"nan\""});
  expectRefused(base_mass, "<mass value=\"3.9kg\"/>", {"link 'base'", "value=\"3.9kg\""});
  expectRefused(base_mass, "<mass value=\"1e308\"/>", {"link 'base'", "value=\"1e308\""});
  expectRefused(base_mass, "", {"link 'base'", "no <mass>"});
  expectRefused("ixx=\"0.126533\"", "ixx=\"inf\"", {"link 'base'", "<inertia> ixx=\"inf\""});
  expectRefused("<origin xyz=\"0.277 0.116 0\"", "<origin xyz=\"0.277 0.116\"",
                {"joint 'LF_HAA'", "xyz=\"0.277 0.116\"", "3 finite numbers"});
  expectRefused("effort=\"40\" velocity=\"12\"/>\n  </joint>\n  <link name=\"LF_THIGH\">",
                "effort=\"lots\" velocity=\"12\"/>\n  </joint>\n  <link name=\"LF_THIGH\">",
                {"joint 'LF_HAA'", "effort=\"lots\""});
  expectRefused("<box size=\"0.55 0.25 0.18\"/>", "<box size=\"0.55 0 0.18\"/>", {"link 'base'", "<box> size"});
}

TEST(BadUrdf, EveryFaultIsListed) {
  std::string xml = a30();
  for (const char* mass : {"<mass value=\"16\"/>", "<mass value=\"1.4\"/>"}) {
    const auto pos = xml.find(mass);
    ASSERT_NE(pos, std::string::npos);
    xml.replace(pos, std::string(mass).size(), "<mass value=\"?\"/>");
  }
  try {
    loadUrdfString(xml, "two.urdf");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("2 bad numbers"), std::string::npos) << msg;
    EXPECT_NE(msg.find("link 'base'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("link 'LF_HIP'"), std::string::npos) << msg;
  }
}

}  // namespace
}  // namespace pronk::model
