#include "control/model/urdf_scan.hpp"

#include <algorithm>
#include <map>
#include <stdexcept>

namespace capstep::control::detail {
namespace {

int line_at(const std::string& s, std::size_t pos) {
  return 1 + static_cast<int>(std::count(s.begin(), s.begin() + static_cast<long>(pos), '\n'));
}

// Value of attribute `attr` inside the start tag text `tag`, or "".
std::string attribute(const std::string& tag, const std::string& attr) {
  std::size_t pos = 0;
  while ((pos = tag.find(attr, pos)) != std::string::npos) {
    const bool word_start = pos > 0 && (tag[pos - 1] == ' ' || tag[pos - 1] == '\t' ||
                                        tag[pos - 1] == '\n' || tag[pos - 1] == '\r');
    std::size_t p = pos + attr.size();
    while (p < tag.size() && (tag[p] == ' ' || tag[p] == '\t')) ++p;
    if (word_start && p < tag.size() && tag[p] == '=') {
      ++p;
      while (p < tag.size() && (tag[p] == ' ' || tag[p] == '\t')) ++p;
      if (p < tag.size() && (tag[p] == '"' || tag[p] == '\'')) {
        const char q = tag[p];
        const std::size_t end = tag.find(q, p + 1);
        if (end != std::string::npos) return tag.substr(p + 1, end - p - 1);
      }
      return {};
    }
    pos += attr.size();
  }
  return {};
}

bool is_tag_at(const std::string& s, std::size_t pos, const std::string& tag) {
  if (s.compare(pos, tag.size() + 1, "<" + tag) != 0) return false;
  const std::size_t after = pos + tag.size() + 1;
  return after < s.size() && (s[after] == ' ' || s[after] == '>' || s[after] == '/' ||
                              s[after] == '\n' || s[after] == '\t' || s[after] == '\r');
}

// Finds `<tag ...>`/`<tag .../>` elements; returns (start tag text, body text, start offset).
struct Element {
  std::string start_tag, body;
  std::size_t pos;
};
std::vector<Element> elements(const std::string& s, const std::string& tag) {
  std::vector<Element> out;
  for (std::size_t pos = s.find('<'); pos != std::string::npos; pos = s.find('<', pos + 1)) {
    if (!is_tag_at(s, pos, tag)) continue;
    const std::size_t gt = s.find('>', pos);
    if (gt == std::string::npos) break;
    Element e{s.substr(pos, gt - pos + 1), {}, pos};
    if (s[gt - 1] != '/') {
      const std::size_t close = s.find("</" + tag, gt);
      e.body = s.substr(gt + 1, (close == std::string::npos ? s.size() : close) - gt - 1);
    }
    out.push_back(std::move(e));
  }
  return out;
}

std::string child_attribute(const std::string& body, const std::string& tag, const std::string& attr) {
  for (std::size_t pos = body.find('<'); pos != std::string::npos; pos = body.find('<', pos + 1)) {
    if (!is_tag_at(body, pos, tag)) continue;
    const std::size_t gt = body.find('>', pos);
    return attribute(body.substr(pos, gt == std::string::npos ? std::string::npos : gt - pos), attr);
  }
  return {};
}

// Blanks s[from, to) except newlines (line numbers stay right).
void blank(std::string& s, std::size_t from, std::size_t to) {
  for (std::size_t i = from; i < to && i < s.size(); ++i) {
    if (s[i] != '\n') s[i] = ' ';
  }
}

// The robot's direct children other than <link> and <joint> (transmission, gazebo, ros2_control,
// material, ...) are blanked: a <joint> inside a <transmission> names a joint, it is not one.
// Depth is tracked over start, end and empty-element tags; comments are already blank.
void blank_extension_elements(std::string& s) {
  int depth = 0;
  std::size_t blank_from = std::string::npos;
  for (std::size_t pos = s.find('<'); pos != std::string::npos; pos = s.find('<', pos + 1)) {
    const std::size_t gt = s.find('>', pos);
    if (gt == std::string::npos) break;
    const char c = pos + 1 < s.size() ? s[pos + 1] : '\0';
    if (c == '?' || c == '!') {  // <?xml ...?>, <!DOCTYPE ...>
      pos = gt;
      continue;
    }
    const bool closing = c == '/';
    const bool empty = s[gt - 1] == '/';
    if (closing) {
      --depth;
      if (depth == 1 && blank_from != std::string::npos) {
        blank(s, blank_from, gt + 1);
        blank_from = std::string::npos;
      }
    } else {
      if (depth == 1 && !is_tag_at(s, pos, "link") && !is_tag_at(s, pos, "joint")) {
        if (empty) {
          blank(s, pos, gt + 1);
        } else {
          blank_from = pos;
        }
      }
      if (!empty) ++depth;
    }
    pos = gt;
  }
}

[[noreturn]] void fail(const std::string& file, int line, const std::string& what,
                       const std::string& fix) {
  throw std::runtime_error(file + ":" + std::to_string(line) + ": " + what + "; " + fix);
}

}  // namespace

int UrdfScan::line_of_link(const std::string& name) const {
  for (const auto& l : links) {
    if (l.name == name) return l.line;
  }
  return 0;
}

int UrdfScan::line_of_joint(const std::string& name) const {
  for (const auto& j : joints) {
    if (j.name == name) return j.line;
  }
  return 0;
}

UrdfScan scan_urdf(const std::string& xml) {
  // Blank out comments, keeping newlines so line numbers stay right.
  std::string s = xml;
  for (std::size_t pos = s.find("<!--"); pos != std::string::npos; pos = s.find("<!--", pos)) {
    const std::size_t end = s.find("-->", pos);
    const std::size_t stop = end == std::string::npos ? s.size() : end + 3;
    for (std::size_t i = pos; i < stop; ++i) {
      if (s[i] != '\n') s[i] = ' ';
    }
    pos = stop;
  }
  blank_extension_elements(s);
  UrdfScan scan;
  for (const auto& e : elements(s, "link")) {
    UrdfElement l;
    l.name = attribute(e.start_tag, "name");
    l.line = line_at(s, e.pos);
    l.has_inertial = e.body.find("<inertial") != std::string::npos;
    scan.links.push_back(std::move(l));
  }
  for (const auto& e : elements(s, "joint")) {
    UrdfElement j;
    j.name = attribute(e.start_tag, "name");
    j.type = attribute(e.start_tag, "type");
    j.parent = child_attribute(e.body, "parent", "link");
    j.child = child_attribute(e.body, "child", "link");
    j.line = line_at(s, e.pos);
    scan.joints.push_back(std::move(j));
  }
  return scan;
}

void check_urdf_tree(const UrdfScan& scan, const std::string& file) {
  std::map<std::string, const UrdfElement*> links;
  for (const auto& l : scan.links) {
    if (l.name.empty()) fail(file, l.line, "<link> without a name", "add name=\"...\"");
    if (!links.emplace(l.name, &l).second) {
      fail(file, l.line, "link '" + l.name + "' defined twice", "give every link a unique name");
    }
  }
  std::map<std::string, const UrdfElement*> parent_joint_of;
  for (const auto& j : scan.joints) {
    if (j.name.empty()) fail(file, j.line, "<joint> without a name", "add name=\"...\"");
    for (const auto* end : {&j.parent, &j.child}) {
      if (end->empty()) {
        fail(file, j.line, "joint '" + j.name + "' has no <" +
                               std::string(end == &j.parent ? "parent" : "child") + " link=...>",
             "name the link it connects");
      }
      if (!links.count(*end)) {
        fail(file, j.line, "joint '" + j.name + "' refers to unknown link '" + *end + "'",
             "define <link name=\"" + *end + "\"> or fix the name");
      }
    }
    const auto [it, fresh] = parent_joint_of.emplace(j.child, &j);
    if (!fresh) {
      fail(file, j.line,
           "not a tree: link '" + j.child + "' is the child of both joint '" + it->second->name +
               "' (line " + std::to_string(it->second->line) + ") and joint '" + j.name + "'",
           "give every link exactly one parent joint (a closed chain cannot be modelled)");
    }
  }
  std::vector<const UrdfElement*> roots;
  for (const auto& l : scan.links) {
    if (!parent_joint_of.count(l.name)) roots.push_back(&l);
  }
  if (roots.size() != 1) {
    std::string names;
    for (const auto* r : roots) names += (names.empty() ? "'" : ", '") + r->name + "'";
    fail(file, roots.empty() ? 1 : roots[1]->line,
         "not a tree: " + std::to_string(roots.size()) + " root links (" + names + ")",
         "connect every link but the trunk to a parent with a joint");
  }
  // A cycle would leave some link unreachable from the root (every link has one parent).
  for (const auto& l : scan.links) {
    std::string cur = l.name;
    for (std::size_t steps = 0; parent_joint_of.count(cur); ++steps) {
      if (steps > scan.links.size()) {
        fail(file, l.line, "not a tree: link '" + l.name + "' lies on a cycle of joints",
             "break the loop so every link leads back to the root");
      }
      cur = parent_joint_of.at(cur)->parent;
    }
  }
}

}  // namespace capstep::control::detail
