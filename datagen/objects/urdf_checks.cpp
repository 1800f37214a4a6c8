#include "datagen/objects/urdf_checks.h"

#include <tinyxml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <map>
#include <stdexcept>
#include <string_view>

#include "datagen/objects/strict_number.h"

namespace sfa::datagen {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void fail(const fs::path& file, const std::string& what) {
  throw std::runtime_error(file.string() + ": " + what);
}

// The numeric attributes urdfdom reads: element, attribute, number count, bound on |value|.
struct NumericAttribute {
  const char* element;
  const char* attribute;
  int count;
  double max_abs;
};
constexpr double kAny = 1e300;  // effort / velocity: unused by sfa, only required finite
const NumericAttribute kNumericAttributes[] = {
    {"origin", "xyz", 3, kMaxUrdfMagnitude},  {"origin", "rpy", 3, kMaxUrdfMagnitude},
    {"mesh", "scale", 3, kMaxUrdfMagnitude},  {"axis", "xyz", 3, kMaxUrdfMagnitude},
    {"limit", "lower", 1, kMaxUrdfMagnitude}, {"limit", "upper", 1, kMaxUrdfMagnitude},
    {"limit", "effort", 1, kAny},             {"limit", "velocity", 1, kAny},
    {"box", "size", 3, kMaxUrdfMagnitude},    {"cylinder", "radius", 1, kMaxUrdfMagnitude},
    {"cylinder", "length", 1, kMaxUrdfMagnitude}, {"sphere", "radius", 1, kMaxUrdfMagnitude},
    {"color", "rgba", 4, 1.0},
};

// "line 6: joint 'hinge' " for an element inside <joint name="hinge">: the line and the link / joint it belongs to.
std::string location(const TiXmlElement& e) {
  std::string where = "line " + std::to_string(e.Row()) + ": ";
  for (const TiXmlNode* n = &e; n; n = n->Parent()) {
    const TiXmlElement* p = n->ToElement();
    if (!p) break;
    const std::string kind = p->Value();
    if ((kind == "joint" || kind == "link") && p->Attribute("name"))
      return where + kind + " '" + p->Attribute("name") + "' ";
  }
  return where;
}

std::vector<double> parse_numbers(const TiXmlElement& e, const NumericAttribute& a, const fs::path& file) {
  const std::string text = e.Attribute(a.attribute);
  const std::string where = location(e) + "<" + a.element + " " + a.attribute + "=\"" + text.substr(0, 80) + "\">";
  std::vector<double> values;
  size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    if (i >= text.size()) break;
    const size_t start = i;
    while (i < text.size() && !std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    const std::string_view token(text.data() + start, i - start);
    const auto v = parse_finite_double(token);
    if (!v) fail(file, where + ": '" + std::string(token) + "' is not a finite number");
    if (std::abs(*v) > a.max_abs)
      fail(file, where + ": " + std::string(token) + " is out of range (|x| > " + std::to_string(a.max_abs) + ")");
    values.push_back(*v);
  }
  if ((int)values.size() != a.count)
    fail(file, where + ": " + std::to_string(values.size()) + " numbers, expected " + std::to_string(a.count));
  return values;
}

void check_numeric_attributes(const TiXmlElement& e, const fs::path& file) {
  const std::string name = e.Value();
  for (const NumericAttribute& a : kNumericAttributes) {
    if (name != a.element || !e.Attribute(a.attribute)) continue;
    const std::vector<double> v = parse_numbers(e, a, file);
    const std::string where = location(e) + "<" + a.element + " " + a.attribute + ">";
    if (name == "mesh")
      for (double s : v)
        if (s == 0) fail(file, where + ": a scale of 0 collapses the mesh");
    if (name == "box" || name == "cylinder" || name == "sphere")
      for (double s : v)
        if (!(s > 0)) fail(file, where + ": sizes must be positive");
    if (name == "color")
      for (double c : v)
        if (c < 0) fail(file, where + ": colour components must be in [0, 1]");
  }
}

}  // namespace

void check_xml_nesting(const std::string& xml, const fs::path& file, int max_depth) {
  int depth = 0;
  size_t line = 1, i = 0;
  const size_t n = xml.size();
  const auto advance_to = [&](size_t end) {
    line += std::count(xml.begin() + i, xml.begin() + end, '\n');
    i = end;
  };
  const auto skip_past = [&](const char* terminator) {
    const size_t e = xml.find(terminator, i);
    advance_to(e == std::string::npos ? n : e + std::strlen(terminator));
  };
  while (i < n) {
    const size_t lt = xml.find('<', i);
    if (lt == std::string::npos) break;
    advance_to(lt + 1);
    if (xml.compare(i, 3, "!--") == 0) { skip_past("-->"); continue; }
    if (xml.compare(i, 8, "![CDATA[") == 0) { skip_past("]]>"); continue; }
    if (i < n && (xml[i] == '?' || xml[i] == '!')) { skip_past(">"); continue; }
    const bool closing = i < n && xml[i] == '/';
    char quote = 0;
    size_t j = i;
    for (; j < n; ++j) {
      const char c = xml[j];
      if (quote) { if (c == quote) quote = 0; }
      else if (c == '"' || c == '\'') quote = c;
      else if (c == '>') break;
    }
    const bool self_closing = j < n && j > i && xml[j - 1] == '/';
    const size_t tag_line = line;
    advance_to(std::min(j + 1, n));
    if (closing) depth = std::max(0, depth - 1);  // stray end tags cannot buy depth
    else if (!self_closing && ++depth > max_depth)
      fail(file, "XML nesting deeper than " + std::to_string(max_depth) + " elements (line " +
                     std::to_string(tag_line) + ")");
  }
}

RawUrdf check_raw_urdf(const std::string& xml, const fs::path& file) {
  check_xml_nesting(xml, file);
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  if (doc.Error())
    fail(file, std::string("malformed XML: ") + doc.ErrorDesc() + " (line " + std::to_string(doc.ErrorRow()) +
                   ", column " + std::to_string(doc.ErrorCol()) + ")");
  TiXmlElement* robot = doc.RootElement();
  if (!robot || std::string(robot->Value()) != "robot") fail(file, "root element is not <robot>");

  // Every element below <robot>, iteratively (depth is bounded, but no recursion is needed either).
  std::vector<const TiXmlElement*> stack{robot};
  while (!stack.empty()) {
    const TiXmlElement* e = stack.back();
    stack.pop_back();
    check_numeric_attributes(*e, file);
    for (const TiXmlElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) stack.push_back(c);
  }

  RawUrdf raw;
  std::map<std::string, std::string> parent_joint_of;  // child link -> joint
  for (TiXmlElement* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    const char* name = j->Attribute("name");
    const char* type = j->Attribute("type");
    const std::string n = name ? name : "?", t = type ? type : "";
    if (t == "floating" || t == "planar") fail(file, "joint '" + n + "' has unsupported type '" + t + "'");
    if (t == "revolute" || t == "continuous" || t == "prismatic") {
      const TiXmlElement* axis = j->FirstChildElement("axis");
      if (!axis || !axis->Attribute("xyz")) fail(file, "movable joint '" + n + "' (" + t + ") has no <axis xyz>");
    }
    if (const TiXmlElement* child = j->FirstChildElement("child"); child && child->Attribute("link")) {
      const auto [it, inserted] = parent_joint_of.emplace(child->Attribute("link"), n);
      if (!inserted)
        fail(file, "link '" + it->first + "' is the child of two joints ('" + it->second + "' and '" + n +
                       "', line " + std::to_string(j->Row()) + "): a URDF is a tree");
    }
    for (TiXmlElement* limit = j->FirstChildElement("limit"); limit; limit = limit->NextSiblingElement("limit")) {
      if (!limit->Attribute("effort")) limit->SetAttribute("effort", "0");
      if (!limit->Attribute("velocity")) limit->SetAttribute("velocity", "0");
    }
    raw.joint_order.push_back(n);
  }
  TiXmlPrinter printer;
  doc.Accept(&printer);
  raw.xml_for_urdfdom = printer.CStr();
  return raw;
}

}  // namespace sfa::datagen
