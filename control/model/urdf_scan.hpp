#pragma once
/// A small structural pre-scan of URDF text: link and joint elements with their line numbers and
/// the parent/child links of each joint. urdfdom reports structural problems (two parents, two
/// roots, unknown links) only on its console and returns null; this scan lets the loader name the
/// element, its line and the fix. Load-time only.
#include <string>
#include <vector>

namespace capstep::control::detail {

struct UrdfElement {
  std::string name;
  std::string type;    ///< joints: the type attribute
  std::string parent;  ///< joints: <parent link=...>
  std::string child;   ///< joints: <child link=...>
  int line = 0;
  bool has_inertial = false;  ///< links: an <inertial> child element is present
};

struct UrdfScan {
  std::vector<UrdfElement> links;
  std::vector<UrdfElement> joints;
  int line_of_link(const std::string& name) const;
  int line_of_joint(const std::string& name) const;
};

/// Scans `xml` (comments skipped). Does not validate; never throws on malformed text.
UrdfScan scan_urdf(const std::string& xml);

/// Checks that the joints form a tree over the links: every joint's parent and child exist, no
/// link has two parent joints, exactly one root, no cycle. Throws std::runtime_error naming
/// `file`, the line, the element and the fix.
void check_urdf_tree(const UrdfScan& scan, const std::string& file);

}  // namespace capstep::control::detail
