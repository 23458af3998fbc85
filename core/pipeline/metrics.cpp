#include "core/pipeline/metrics.h"

#include <charconv>
#include <cmath>

namespace remesh::pipeline {
namespace {

class JsonLine {
 public:
  JsonLine() { s_ = "{"; }
  void key(const char* k) {
    if (s_.size() > 1) s_ += ',';
    s_ += '"';
    s_ += k;
    s_ += "\":";
  }
  void num(const char* k, double v) {
    key(k);
    if (!std::isfinite(v)) {  // JSON has no inf/nan
      s_ += "null";
      return;
    }
    char buf[32];
    auto r = std::to_chars(buf, buf + sizeof buf, v);
    s_.append(buf, r.ptr);
  }
  void num(const char* k, int64_t v) {
    key(k);
    s_ += std::to_string(v);
  }
  void num(const char* k, int v) { num(k, static_cast<int64_t>(v)); }
  void str(const char* k, const std::string& v) {
    key(k);
    s_ += '"';
    for (char c : v) {
      if (c == '"' || c == '\\') s_ += '\\';
      if (static_cast<unsigned char>(c) < 0x20) continue;
      s_ += c;
    }
    s_ += '"';
  }
  void raw(const char* k, const std::string& v) {
    key(k);
    s_ += v;
  }
  std::string close() { return s_ + "}"; }

 private:
  std::string s_;
};

void fields(JsonLine& j, const IterationMetrics& m) {
  j.str("stage", m.stage);
  j.num("iteration", m.iteration);
  j.num("vertices", m.vertices);
  j.num("faces", m.faces);
  j.num("min_angle_deg", m.min_angle_deg);
  j.num("max_angle_deg", m.max_angle_deg);
  j.num("valence_min", m.valence_min);
  j.num("valence_max", m.valence_max);
  j.num("folded", m.folded);
  if (m.self_intersections) j.num("self_intersections", *m.self_intersections);
  j.num("feature_edges", m.feature_edges);
  if (m.faceted_dist_max) j.num("faceted_dist_max", *m.faceted_dist_max);
  j.num("energy", m.energy);
  j.num("max_displacement", m.max_displacement);
  j.num("dist_to_input_max", m.dist_to_input_max);
  j.num("dist_to_input_rms", m.dist_to_input_rms);
  j.num("elapsed_s", m.elapsed_s);
  if (m.stage == "input") j.num("repaired", m.repaired);
  if (m.ref) {
    j.num("ref_dist_max", m.ref->ref_dist_max);
    j.num("ref_dist_rms", m.ref->ref_dist_rms);
    j.num("ref_normal_err_max", m.ref->ref_normal_err_max);
    j.num("ref_mean_curv_err_max", m.ref->ref_mean_curv_err_max);
    j.num("ref_gauss_curv_err_max", m.ref->ref_gauss_curv_err_max);
    if (m.ref->ref_feature_dist_max) j.num("ref_feature_dist_max", *m.ref->ref_feature_dist_max);
    j.num("ref_faceted_dist_max", m.ref->ref_faceted_dist_max);
  }
  if (m.evolve) {
    j.num("time", m.evolve->time);
    j.num("volume", m.evolve->volume);
    j.num("area", m.evolve->area);
    j.num("min_edge", m.evolve->min_edge);
    if (m.evolve->radius_err) j.num("radius_err", *m.evolve->radius_err);
  }
}

}  // namespace

std::string to_json(const IterationMetrics& m) {
  JsonLine j;
  fields(j, m);
  return j.close();
}

std::string to_json(const IterationMetrics& m, const std::string& status,
                    const std::vector<StageTiming>& timings) {
  JsonLine j;
  fields(j, m);
  j.str("status", status);
  std::string t = "[";
  for (size_t i = 0; i < timings.size(); ++i) {
    JsonLine e;
    e.str("stage", timings[i].stage);
    e.num("seconds", timings[i].seconds);
    e.num("iterations", timings[i].iterations);
    if (i) t += ',';
    t += e.close();
  }
  j.raw("timings", t + "]");
  return j.close();
}

}  // namespace remesh::pipeline
