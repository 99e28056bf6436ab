capstep_add_library(capstep_control DEPS capstep_drivers Eigen3::Eigen yaml-cpp PkgConfig::URDFDOM
                    PkgConfig::ASSIMP PkgConfig::TINYXML2)
