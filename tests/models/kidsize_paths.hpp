#pragma once
// The second robot's files (tests/models/generate_kidsize.py writes the URDF and the mesh).
#include <string>

namespace capstep::test {

inline const std::string kKidsizeDir =
    std::string(CAPSTEP_SOURCE_DIR) + "/tests/models/kidsize_description";
inline const std::string kKidsizeUrdf = kKidsizeDir + "/urdf/kidsize.urdf";
inline const std::string kKidsizeRobotYaml = kKidsizeDir + "/config/robot.yaml";

}  // namespace capstep::test
