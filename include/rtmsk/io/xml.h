// Generic OpenSim XML document reader (OpenSimDocument, objects, properties, nested sets,
// file= references, comments). The .osim reader and the setup-file readers build on it.
#pragma once

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace rtmsk::io {

/// Any error reading an XML document; what() names the file and the line.
class XmlError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One XML element, with its source location kept for error messages.
/// OpenSim conventions: an *object* is an element whose tag is its class (e.g. <Body
/// name="pelvis">); a *property* is a child element named after the property (e.g.
/// <mass>11.7</mass>), or, in 4.x, an object child whose name attribute is the property name (e.g.
/// <LinearFunction name="function">).
struct XmlElement {
  std::string tag;
  std::map<std::string, std::string> attributes;
  std::string text;  ///< trimmed text content (concatenated text nodes)
  std::vector<XmlElement> children;
  /// File this element was read from (after file= inlining: the referenced file).
  std::string file;
  int line = 0;

  /// attribute "name", or "" when absent.
  std::string name() const;
  std::optional<std::string> attribute(std::string_view key) const;

  /// First child with this tag, or nullptr.
  const XmlElement* child(std::string_view tag) const;
  /// First child with this tag, or throws XmlError naming this element, file and line.
  const XmlElement& requireChild(std::string_view tag) const;
  /// All children with this tag (all children if tag is empty).
  std::vector<const XmlElement*> childrenNamed(std::string_view tag) const;

  /// A property: the child <prop>...</prop>, or (4.x style) the child object with name="prop".
  const XmlElement* property(std::string_view prop) const;

  /// Property values. The required forms throw XmlError (file:line, element, property) when the
  /// property is missing or its text does not parse; the `...Or` forms return the fallback when
  /// the property is missing but still throw on unparsable text.
  std::string getString(std::string_view prop) const;
  std::string getStringOr(std::string_view prop, const std::string& fallback) const;
  double getDouble(std::string_view prop) const;
  double getDoubleOr(std::string_view prop, double fallback) const;
  int getIntOr(std::string_view prop, int fallback) const;
  /// OpenSim bools: true/false (case-insensitive), also 1/0, yes/no.
  bool getBoolOr(std::string_view prop, bool fallback) const;
  /// Whitespace-separated numbers; "Inf", "-Inf", "NaN" accepted.
  std::vector<double> getDoubles(std::string_view prop) const;
  std::vector<double> getDoublesOr(std::string_view prop,
                                   const std::vector<double>& fallback) const;
  /// Whitespace-separated words (e.g. coordinate lists).
  std::vector<std::string> getStrings(std::string_view prop) const;

  /// Parse this element's own text as numbers / a bool.
  std::vector<double> doubles() const;
  double asDouble() const;

  /// "file:line: <tag name="..">: " prefix for error messages.
  std::string where() const;

  /// Whether a Force object applies: <appliesForce> (4.x), else not <isDisabled> (older files).
  bool appliesForce() const;
  [[noreturn]] void fail(const std::string& message) const;
};

/// A parsed OpenSim XML file. `root` is the top element (normally <OpenSimDocument>); `object()`
/// the first element child of it (the Model, the tool, the ExternalLoads...). Files without an
/// OpenSimDocument wrapper are accepted: then object() is the root itself and version is 0.
struct XmlDocument {
  std::string path;  ///< as given
  std::string dir;   ///< directory of the file, for resolving relative paths in it
  int version = 0;   ///< OpenSimDocument Version attribute (e.g. 40000, 30000, 20302), 0 if absent
  XmlElement root;

  const XmlElement& object() const;
  /// A path from this document made absolute relative to its directory (absolute paths unchanged).
  std::string resolve(const std::string& relative) const;
};

/// Reads and parses an OpenSim XML file. Comments are skipped. An element carrying a `file`
/// attribute (e.g. <ForceSet file="reserves.xml"/>) is replaced in place by the object read from
/// that file (relative to the including file), keeping the including element's tag.
/// Throws XmlError naming the file (and line) on missing files or malformed XML.
XmlDocument readXmlDocument(const std::string& path);

/// Parses XML text (used by tests); `origin` names it in errors.
XmlDocument parseXmlString(const std::string& text, const std::string& origin);

}  // namespace rtmsk::io
