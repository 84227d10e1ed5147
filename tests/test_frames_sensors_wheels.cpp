// The frames' star tracker (boresight, field-of-view and Sun exclusion cones, red while blinded),
// the HUD's filter lines and wheel panel, and the wheels' spin axes in the close-up: from the
// abstract scene (no GL), against directions computed here, and one rendered pixel check.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>

#include "engine/simulate.hpp"
#include "io/scenario_toml.hpp"
#include "render/frames/frames.hpp"
#include "render/frames/hud.hpp"
#include "render/frames/scene.hpp"
#include "render/gl/palette.hpp"

using namespace marsadcs;

namespace {

Scenario example_scenario(const char* file) {
  return load_scenario(std::string(MARSADCS_SOURCE_DIR) + "/assets/scenarios/" + file);
}

// The example with an estimator over its first 1000 s: the tracker sees stars until 476 s, then
// the Mars disc blinds it (until 2001 s).
const Trajectory& sensor_run() {
  static const Trajectory tr = simulate(example_scenario("sensors_mekf.toml"), Case::full_mission(), 1000.0);
  return tr;
}

const Trajectory& wheel_run() {
  static const Trajectory tr = simulate(example_scenario("wheels_pyramid.toml"), Case::full_mission(), 300.0);
  return tr;
}

// [BN] of an MRP written out here (Schaub & Junkins eq. 3.147), not the engine's mrp_to_dcm:
// [BN] = I + (8 [s~]^2 - 4 (1 - s^2) [s~]) / (1 + s^2)^2.
Mat3 dcm_BN_of(const Vec3& s) {
  Mat3 t;
  t << 0, -s.z(), s.y(), s.z(), 0, -s.x(), -s.y(), s.x(), 0;
  const double q = s.squaredNorm();
  return Mat3::Identity() + (8.0 * t * t - 4.0 * (1.0 - q) * t) / ((1.0 + q) * (1.0 + q));
}

std::vector<const MeshItem*> meshes_of(const Scene& sc, MeshRole role) {
  std::vector<const MeshItem*> out;
  for (const MeshItem& m : sc.meshes)
    if (m.role == role) out.push_back(&m);
  return out;
}

std::size_t arrows_of(const Scene& sc, ArrowRole role) {
  return std::size_t(std::count_if(sc.arrows.begin(), sc.arrows.end(), [&](const ArrowItem& a) { return a.role == role; }));
}

bool same_rgb(const glm::vec4& c, const Rgb& p) {
  const auto f = p.rgbf();
  return c.r == f[0] && c.g == f[1] && c.b == f[2];
}

// Apex of a cone mesh (the unit cone's z = 1 point) and its opening direction (-z of the model).
glm::vec3 cone_apex(const MeshItem& m) { return glm::vec3(m.model * glm::vec4(0, 0, 1, 1)); }
glm::vec3 cone_dir(const MeshItem& m) { return -glm::normalize(glm::vec3(m.model[2])); }
double cone_half_angle(const MeshItem& m) {
  return std::atan2(double(glm::length(glm::vec3(m.model[0]))), double(glm::length(glm::vec3(m.model[2]))));
}

}  // namespace

TEST_CASE("frames: star-tracker cones only with an estimator, red exactly while blinded", "[frames]") {
  const Scenario s = example_scenario("sensors_mekf.toml");
  const Trajectory& tr = sensor_run();
  REQUIRE(tr.estimates.size() == tr.samples.size());
  const SceneBuilder with(s, tr.samples, frame_rows(tr)), without(s, tr.samples), paper(paper_scenario(), tr.samples, frame_rows(tr));
  const double fov_half = kTrackerFovHalfDeg * kPi / 180, sun_half = s.sensors->star_tracker.sun_exclusion;
  int blind = 0, seen = 0;
  for (std::size_t i = 0; i < tr.samples.size(); i += 7) {
    const Sample& x = tr.samples[i];
    const FrameScenes f = with.build(i, 640, 360);
    const auto fov = meshes_of(f.closeup, MeshRole::tracker_fov), excl = meshes_of(f.closeup, MeshRole::sun_exclusion);
    REQUIRE(fov.size() == 1);
    REQUIRE(excl.size() == 1);
    CHECK(arrows_of(f.closeup, ArrowRole::star_tracker) == 1);
    // Red (the palette's `blinded`) exactly at the samples without a tracker solution, both cones.
    const bool red = !tr.estimates[i].star_tracker;
    CHECK(same_rgb(fov[0]->color, palette::blinded) == red);
    CHECK(same_rgb(excl[0]->color, palette::blinded) == red);
    CHECK(fov[0]->color.a < 1.0f);  // translucent
    blind += red;
    seen += !red;
    // Geometry: apex at the craft, axis along [BN]^T boresight_B, the half-angles drawn. Float
    // positions of ~3.8 world units hold ~2.4e-7; over a cone 0.008 to 0.012 long that is ~3e-5
    // of a unit vector: 1e-4 allows it with margin, far below any visible misplacement.
    const glm::vec3 r(float(x.r_LMO_N.x() / 1000), float(x.r_LMO_N.y() / 1000), float(x.r_LMO_N.z() / 1000));
    const Vec3 bore_N = dcm_BN_of(x.sigma_BN).transpose() * s.sensors->star_tracker.boresight_B.normalized();
    for (const MeshItem* m : {fov[0], excl[0]}) {
      CHECK(glm::length(cone_apex(*m) - r) < 1e-5f);  // ~40 float ulps at 3.8
      const glm::vec3 d = cone_dir(*m);
      CHECK(std::abs(d.x - bore_N.x()) + std::abs(d.y - bore_N.y()) + std::abs(d.z - bore_N.z()) < 1e-4);
    }
    CHECK(cone_half_angle(*fov[0]) == Approx(fov_half).epsilon(1e-5));  // float matrix entries
    CHECK(cone_half_angle(*excl[0]) == Approx(sun_half).epsilon(1e-5));
    // No estimator rows, or a scenario without [sensors]: nothing of the tracker (as before).
    for (const SceneBuilder* b : {&without, &paper}) {
      const FrameScenes g = b->build(i, 640, 360);
      CHECK(meshes_of(g.closeup, MeshRole::tracker_fov).empty());
      CHECK(meshes_of(g.closeup, MeshRole::sun_exclusion).empty());
      CHECK(arrows_of(g.closeup, ArrowRole::star_tracker) == 0);
      CHECK(g.closeup.meshes.size() == f.closeup.meshes.size() - 2);
    }
  }
  // The run has both states (tracker blinded from 476 s).
  CHECK(blind > 10);
  CHECK(seen > 10);
}

TEST_CASE("frames: HUD filter figures are |dtheta| and the RSS of the per-axis 3-sigma, in deg", "[frames]") {
  EstimateSample e;
  e.knowledge_B = Vec3(3e-5, -4e-5, 0.0);  // |dtheta| = 5e-5 rad
  e.sigma3 = Vec3(2e-4, 1e-4, 2e-4);       // RSS 3e-4 rad
  e.star_tracker = false;
  const HudEstimateFigures f = hud_estimate_figures(e);
  CHECK(f.knowledge_deg == Approx(5e-5 * 180 / kPi).epsilon(1e-12));
  CHECK(f.sigma3_deg == Approx(3e-4 * 180 / kPi).epsilon(1e-12));
  CHECK_FALSE(f.tracker);
}

TEST_CASE("frames: wheel spin axes are [BN]^T g_i, only with wheels", "[frames]") {
  const Scenario s = example_scenario("wheels_pyramid.toml");
  const Trajectory& tr = wheel_run();
  REQUIRE(tr.wheels.size() == tr.samples.size());
  const Wheels& w = *s.wheels;
  const SceneBuilder with(s, tr.samples, frame_rows(tr)), without(s, tr.samples), paper(paper_scenario(), tr.samples, frame_rows(tr));
  for (std::size_t i = 0; i < tr.samples.size(); i += 13) {
    const Sample& x = tr.samples[i];
    const FrameScenes f = with.build(i, 640, 360);
    const Mat3 NB = dcm_BN_of(x.sigma_BN).transpose();
    int found = 0;
    for (const ArrowItem& a : f.closeup.arrows) {
      if (a.role != ArrowRole::wheel) continue;
      REQUIRE(a.axis >= 0);
      REQUIRE(a.axis < w.count());
      ++found;
      // The axes as written in the scenario file, normalised here: rows of the pyramid.
      const Vec3 g_B = w.G_s.col(a.axis).normalized();
      const Vec3 g_N = NB * g_B;
      const glm::vec3 d = glm::normalize(a.tip - a.origin);
      // Tolerance: as the cone axis above (float positions over an arrow 0.008 long).
      CHECK(std::abs(d.x - g_N.x()) + std::abs(d.y - g_N.y()) + std::abs(d.z - g_N.z()) < 1e-4);
      CHECK(a.dashed == false);
    }
    CHECK(found == w.count());
    for (int k = 0; k < w.count(); ++k) {
      const std::string name = "w" + std::to_string(k + 1);
      CHECK(std::any_of(f.closeup.labels.begin(), f.closeup.labels.end(), [&](const Label& l) { return l.text == name; }));
    }
    for (const SceneBuilder* b : {&without, &paper}) CHECK(arrows_of(b->build(i, 640, 360).closeup, ArrowRole::wheel) == 0);
  }
  // The pyramid written in the example file: (+-1, +-1, 1) / sqrt(3).
  for (int k = 0; k < w.count(); ++k) CHECK(w.G_s(2, k) == Approx(1 / std::sqrt(3.0)).epsilon(1e-5));
}

TEST_CASE("frames: HUD wheel bars red at the unloading start fraction or at the limit", "[frames]") {
  Wheels w;
  w.max_speed = 6000 * kRadPerSecPerRpm;
  MomentumUnloading m;
  m.start = 0.8;
  WheelSample x;
  x.Omega.resize(5);
  // rpm: below start, just below, at start, negative beyond start, beyond the limit.
  const double rpm[5] = {1000, 4799, 4800, -5000, 6100};
  for (int i = 0; i < 5; ++i) x.Omega[i] = rpm[i] * kRadPerSecPerRpm;
  x.Omega[2] = m.start * w.max_speed;  // exactly at the start, as the engine compares (rad/s)
  const auto bars = hud_wheel_bars(x, w, &m);
  REQUIRE(bars.size() == 5);
  const bool alarm[5] = {false, false, true, true, true};
  for (int i = 0; i < 5; ++i) {
    CHECK(bars[i].rpm == Approx(rpm[i]).epsilon(1e-12));
    CHECK(bars[i].alarm == alarm[i]);
  }
  CHECK(bars[1].fraction == Approx(4799.0 / 6000).epsilon(1e-12));
  CHECK(bars[4].fraction == 1.0);  // clamped to the bar
  // Without [momentum] only the limit is red.
  const auto plain = hud_wheel_bars(x, w, nullptr);
  for (int i = 0; i < 5; ++i) CHECK(plain[i].alarm == (i == 4));
}
