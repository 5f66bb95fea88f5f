#include "app/case_settings.hpp"

#include <cmath>

namespace mpspd {

CaseSettings read_case_settings(const ConfigNode& root) {
  CaseSettings s;
  s.name = root.get<std::string>("name");
  if (s.name.empty() || s.name.find('/') != std::string::npos)
    root.fail_key("name", "must be a non-empty word without '/' (it names the output folder)");
  s.description = root.get<std::string>("description", "");

  const ConfigNode domain = root.child("domain");
  s.global.domain = {domain.vec3("min"), domain.vec3("max")};
  const Vec3 ext = s.global.domain.size();
  if (!(ext.x > 0 && ext.y > 0 && ext.z > 0)) domain.fail("max must exceed min in x, y and z");
  s.global.gravity = root.vec3("gravity", {0, 0, -9.81});

  const ConfigNode time = root.child("time");
  s.global.end_time = time.positive("end");
  s.global.dt = time.positive("dt", 0.0);
  s.global.dt_max = time.positive("dt_max", 0.0);
  s.global.cfl = time.positive("cfl", 0.5);
  if (s.global.dt > 0 && time.has("dt_max")) time.fail_key("dt_max", "give either a fixed 'dt' or 'dt_max', not both");

  s.output.dir = "runs/" + s.name;
  if (auto out = root.find("output")) {
    s.output.dir = out->get<std::string>("dir", s.output.dir);
    s.output.interval = out->positive("interval", 0.0);
    s.output.probe_interval = out->positive("probe_interval", 0.0);
    s.output.checkpoint_interval = out->positive("checkpoint_interval", 0.0);
  }
  // Defaults: 50 VTU frames per run, probes 20 times as often as frames.
  if (s.output.interval == 0) s.output.interval = s.global.end_time / 50;
  if (s.output.probe_interval == 0) s.output.probe_interval = s.output.interval / 20;
  if (s.global.dt > 0 && s.output.probe_interval < s.global.dt) s.output.probe_interval = s.global.dt;
  return s;
}

}  // namespace mpspd
