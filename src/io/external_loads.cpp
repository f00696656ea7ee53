// ExternalLoads reader. Handles the 4.x layout and the 2.x/3.x files (isDisabled instead of
// appliesForce, padded text, the model-kinematics properties kept on the ExternalLoads object).
#include "rtmsk/io/external_loads.h"

#include "rtmsk/io/xml.h"

namespace rtmsk::io {

namespace {

// An empty or "Unassigned" path means "none" in OpenSim setup files.
std::string resolvedOrEmpty(const XmlDocument& doc, const std::string& value) {
  if (value.empty() || value == "Unassigned") return {};
  return doc.resolve(value);
}

ExternalForceSpec readForce(const XmlElement& e) {
  ExternalForceSpec f;
  f.name = e.name();
  f.applied_to_body = e.getString("applied_to_body");
  if (f.applied_to_body.empty()) e.fail("empty applied_to_body");
  f.force_expressed_in_body = e.getStringOr("force_expressed_in_body", "ground");
  f.point_expressed_in_body = e.getStringOr("point_expressed_in_body", "ground");
  f.force_identifier = e.getStringOr("force_identifier", "");
  f.point_identifier = e.getStringOr("point_identifier", "");
  f.torque_identifier = e.getStringOr("torque_identifier", "");
  f.data_source_name = e.getStringOr("data_source_name", "");
  f.applies_force = e.appliesForce();
  if (f.force_identifier.empty() && f.torque_identifier.empty()) {
    e.fail("ExternalForce needs a force_identifier or a torque_identifier");
  }
  return f;
}

}  // namespace

ExternalLoadsSpec readExternalLoads(const std::string& path) {
  const XmlDocument doc = readXmlDocument(path);
  const XmlElement& loads = doc.object();
  if (loads.tag != "ExternalLoads") {
    loads.fail("expected an <ExternalLoads> object, found <" + loads.tag + ">");
  }
  ExternalLoadsSpec spec;
  spec.path = path;
  spec.datafile = resolvedOrEmpty(doc, loads.getStringOr("datafile", ""));
  spec.external_loads_model_kinematics_file =
      resolvedOrEmpty(doc, loads.getStringOr("external_loads_model_kinematics_file", ""));
  spec.lowpass_cutoff_frequency_for_load_kinematics =
      loads.getDoubleOr("lowpass_cutoff_frequency_for_load_kinematics", -1);
  if (const XmlElement* objects = loads.child("objects")) {
    for (const XmlElement& o : objects->children) {
      if (o.tag == "ExternalForce") {
        spec.forces.push_back(readForce(o));
      } else {
        spec.other_forces.push_back(o.tag + " " + o.name());
      }
    }
  }
  return spec;
}

}  // namespace rtmsk::io
