#include "cybercue/config/criterion_file.h"

#include <cmath>
#include <string>
#include <utility>

#include "cybercue/io/yaml_reader.h"

namespace cybercue::config {

using namespace fidelity;  // the fidelity types this loader fills

SchroederCriterion LoadSchroederCriterion(const std::string& file) {
  io::YamlMap root = io::YamlMap::LoadFile(file);
  SchroederCriterion c;
  c.frequency = root.Number("frequency_rad_s", 1.0, io::Range::Positive());
  for (io::YamlMap r : root.MapList("regions")) {
    Region reg;
    reg.name = r.String("name");
    const YAML::Node poly = r.Raw("polygon");
    if (!poly.IsDefined() || !poly.IsSequence() || poly.size() < 3)
      r.Fail("polygon", "needs at least 3 [gain, phase_deg] vertices");
    for (size_t i = 0; i < poly.size(); ++i) {
      if (!poly[i].IsSequence() || poly[i].size() != 2)
        r.Fail("polygon", "vertex " + std::to_string(i) + " must be [gain, phase_deg]");
      double g, p;
      try {
        g = poly[i][0].as<double>();
        p = poly[i][1].as<double>();
      } catch (const YAML::Exception&) {
        r.Fail("polygon", "vertex " + std::to_string(i) + " is not numeric");
      }
      if (!std::isfinite(g) || !std::isfinite(p)) r.Fail("polygon", "vertex " + std::to_string(i) + " is not finite");
      reg.polygon.emplace_back(g, p);
    }
    r.Finish();
    c.regions.push_back(std::move(reg));
  }
  c.fallback = root.String("fallback", "low");
  root.Finish();
  return c;
}

}  // namespace cybercue::config
