// Mars' shadow in the frames and the plots: the umbra cone's geometry (closed form), the scene's
// umbra mesh and the craft's sunlight, the craft's pixels darker in umbra than lit, the HUD's
// ECLIPSE / PENUMBRA word, the umbra shaded on the estimation plots, and `marsadcs plot` of a
// Mars-environment CSV writing the environment plots.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "tests/cli_util.hpp"
#include "engine/environment/shadow.hpp"
#include "engine/environment/sun.hpp"
#include "engine/simulate.hpp"
#include "io/scenario_toml.hpp"
#include "io/trajectory_csv.hpp"
#include "render/frames/frames.hpp"
#include "render/frames/hud.hpp"
#include "render/frames/scene.hpp"
#include "render/gl/png_io.hpp"
#include "render/plots/plots.hpp"

using namespace marsadcs;

namespace shadow_frames_test {

// The paper's scenario with Mars' conical shadow on (no torque, no mode rule changes: the paper's
// motion, now with environment rows carrying lit and sun_N).
Scenario shadow_scenario(ShadowModel m = ShadowModel::conical) {
  Scenario s = paper_scenario();
  s.environment.shadow = m;
  return s;
}

// Its mission over the first 4000 s: the LMO (400 km, period 7101 s) passes Mars' umbra in it.
const Trajectory& shadow_run() {
  static const Trajectory tr = simulate(shadow_scenario(), Case::full_mission(), 4000.0);
  return tr;
}

// The first sample in umbra (lit = 0) whose overview craft is clear of the HUD's top-left panel.
std::size_t umbra_sample(const Trajectory& tr, int width, int height) {
  const SceneBuilder b(shadow_scenario(), tr.samples, frame_rows(tr));
  for (std::size_t i = 0; i < tr.samples.size(); ++i) {
    if (tr.environment[i].lit != 0.0) continue;
    const FrameScenes f = b.build(i, width, height);
    const glm::vec3 r(float(tr.samples[i].r_LMO_N.x() / kWorldUnitKm), float(tr.samples[i].r_LMO_N.y() / kWorldUnitKm),
                      float(tr.samples[i].r_LMO_N.z() / kWorldUnitKm));
    const auto q = project_to_frame(f.overview, r);
    const float k = hud_scale(width, height);
    if (q && (q->x > 360 * k || q->y > 260 * k)) return i;
  }
  FAIL("no umbra sample in the run");
  return 0;
}

RenderOptions small_frame() {
  RenderOptions opt;
  opt.size = {960, 540};
  opt.procedural_mars = true;
  opt.progress = false;
  return opt;
}

double luma(const std::uint8_t* q) { return 0.299 * q[0] + 0.587 * q[1] + 0.114 * q[2]; }

}  // namespace shadow_frames_test

using namespace shadow_frames_test;

TEST_CASE("shadow: the umbra cone's apex and half-angle are those of the cone tangent to Mars and the Sun", "[environment]") {
  const double R = paper_scenario().mars_radius, d = kMarsMeanDistance * kAstronomicalUnit;
  const UmbraCone u = umbra_cone(R, d);
  // Closed form (similar triangles): L = R_Mars d / (R_Sun - R_Mars); a few ulps of rounding.
  CHECK(u.length == Approx(R * d / (kSunRadius - R)).epsilon(1e-14));
  CHECK(u.length == Approx(1.118187e6).epsilon(1e-6));  // 1 118 187 km at 1.52368 AU
  // Tangency, checked independently: the cone's surface line lies R from Mars' centre and R_Sun
  // from the Sun's: L sin(alpha) = R_Mars, (d + L) sin(alpha) = R_Sun (to rounding, 1e-12).
  CHECK(u.length * std::sin(u.half_angle) == Approx(R).epsilon(1e-12));
  CHECK((d + u.length) * std::sin(u.half_angle) == Approx(kSunRadius).epsilon(1e-12));
  // And the engine's conical lit fraction agrees on the axis: 0.1 % inside the apex Mars covers
  // the Sun (umbra), 0.1 % beyond it the Sun's ring shows (annular, 0 < nu < 1). The apparent radii
  // there differ by ~1e-3 relative, far above rounding.
  const Vec3 sun = d * Vec3::UnitY(), mars = Vec3::Zero();
  CHECK(lit_fraction_conical(-0.999 * u.length * Vec3::UnitY(), sun, mars, R) == 0.0);
  const double beyond = lit_fraction_conical(-1.001 * u.length * Vec3::UnitY(), sun, mars, R);
  CHECK(beyond > 0.0);
  CHECK(beyond < 0.01);
}

TEST_CASE("frames: the umbra is drawn anti-sunward with the shadow model and the craft carries its lit fraction", "[frames]") {
  const Trajectory& tr = shadow_run();
  REQUIRE(tr.environment.size() == tr.samples.size());
  const std::size_t i = umbra_sample(tr, 640, 360);
  const SceneBuilder with(shadow_scenario(), tr.samples, frame_rows(tr));
  const FrameScenes f = with.build(i, 640, 360);
  std::vector<const MeshItem*> umbra, craft;
  for (const MeshItem& m : f.overview.meshes) {
    if (m.role == MeshRole::umbra) umbra.push_back(&m);
    if (m.role == MeshRole::nanosat) craft.push_back(&m);
  }
  REQUIRE(umbra.size() == 1);
  CHECK(umbra[0]->kind == MeshKind::cone);
  CHECK(umbra[0]->color.a < 1.0f);  // translucent
  // The cone's axis (+z of the model) points away from the Sun (the row's sun_N, n2 here), its
  // length and base radius those of umbra_cone in world units (float matrix entries: 1e-6).
  const UmbraCone u = umbra_cone(paper_scenario().mars_radius, kMarsMeanDistance * kAstronomicalUnit);
  const glm::vec3 z(umbra[0]->model[2]);
  CHECK(glm::dot(glm::normalize(z), glm::vec3(0, -1, 0)) == Approx(1.0).epsilon(1e-6));
  CHECK(glm::length(z) == Approx(u.length / kWorldUnitKm).epsilon(1e-6));
  CHECK(glm::length(glm::vec3(umbra[0]->model[0])) == Approx(u.length * std::tan(u.half_angle) / kWorldUnitKm).epsilon(1e-6));
  REQUIRE(craft.size() == 9);  // bus, two panels, two hinges, barrel, lens, boom, dish
  for (const MeshItem* m : craft) CHECK(m->sunlight == 0.0f);
  // Cylindrical: the shadow cylinder of Mars' radius.
  const SceneBuilder cyl(shadow_scenario(ShadowModel::cylindrical), tr.samples, frame_rows(tr));
  const FrameScenes g = cyl.build(i, 640, 360);
  int cylinders = 0;
  for (const MeshItem& m : g.overview.meshes)
    if (m.role == MeshRole::umbra) {
      ++cylinders;
      CHECK(m.kind == MeshKind::cylinder);
      CHECK(glm::length(glm::vec3(m.model[0])) == Approx(paper_scenario().mars_radius / kWorldUnitKm).epsilon(1e-6));
    }
  CHECK(cylinders == 1);
  // Without environment rows (the paper's frames): no umbra, the craft in full Sun.
  const FrameScenes p = SceneBuilder(paper_scenario(), tr.samples).build(i, 640, 360);
  for (const MeshItem& m : p.overview.meshes) {
    CHECK(m.role != MeshRole::umbra);
    CHECK(m.sunlight == 1.0f);
  }
}

TEST_CASE("frames: the HUD's shadow word is ECLIPSE at lit 0 and PENUMBRA between and none in full Sun", "[frames]") {
  CHECK(std::string(hud_shadow_word(0.0)) == "ECLIPSE");
  CHECK(std::string(hud_shadow_word(1e-9)) == "PENUMBRA");
  CHECK(std::string(hud_shadow_word(0.5)) == "PENUMBRA");
  CHECK(std::string(hud_shadow_word(1.0 - 1e-12)) == "PENUMBRA");
  CHECK(std::string(hud_shadow_word(1.0)).empty());
  CHECK(std::string(hud_shadow_word(std::nan(""))).empty());
}

TEST_CASE("frames: a frame in umbra has the craft darker than the same frame lit and ECLIPSE on the HUD", "[frames][gl]") {
  // One umbra sample rendered twice: as simulated (lit = 0) and with its row set to full Sun. The
  // scene differs only in the nanosat's sunlight (both views) and the HUD's shadow tag.
  const Trajectory& tr = shadow_run();
  const RenderOptions opt = small_frame();
  const int W = opt.size.width, H = opt.size.height;
  const std::size_t i = umbra_sample(tr, W, H);
  std::vector<EnvironmentSample> lit_rows = tr.environment;
  lit_rows[i].lit = 1.0;
  const Scenario s = shadow_scenario();
  const double t = tr.samples[i].t;
  const Image dark = render_image(s, tr.samples, tr.events, t, opt, frame_rows(tr));
  const Image lit = render_image(s, tr.samples, tr.events, t, opt, {&tr.wheels, &tr.estimates, &lit_rows});
  // The close-up inset: every pixel that changed is the craft's (arrows, cues, Mars, the stars and
  // the umbra do not depend on lit). 12 of 255 summed over RGB: above llvmpipe's run-to-run noise
  // (none: same process, same scene) and below the change of any craft face.
  const Viewport v = SceneBuilder::closeup_viewport(W, H);
  int changed = 0;
  double sum_dark = 0, sum_lit = 0;
  for (int y = v.y; y < v.y + v.h; ++y)
    for (int x = v.x; x < v.x + v.w; ++x) {
      const std::uint8_t *a = dark.pixel(x, y), *b = lit.pixel(x, y);
      if (std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]) <= 12) continue;
      ++changed;
      sum_dark += luma(a);
      sum_lit += luma(b);
    }
  CAPTURE(i, t, changed, sum_dark, sum_lit);
  // The craft spans thousands of the 365x226 inset's pixels (bus and panels, ~4.4 x 1 model units
  // at ~28 px per unit: the inset's 226 px over 2 x 12.5 tan(0.31) = 8 units); 2788 measured.
  CHECK(changed > 500);
  // Lit, a face gets 0.28 + 0.82 cos(theta) of its colour (plus glint); in umbra 0.08: at most
  // 0.08 / 0.28 = 0.29 of the lit luminance per face. Half allows the MSAA edge pixels, which
  // blend with the unchanged background (measured: 0.40).
  CHECK(sum_dark < 0.5 * sum_lit);
  // The HUD's top-left panel changed too (the ECLIPSE tag right of the mode label): the only
  // change outside the inset there, as the overview craft lies clear of it (umbra_sample).
  const float k = hud_scale(W, H);
  int hud_changed = 0;
  for (int y = 0; y < int(120 * k); ++y)
    for (int x = 0; x < int(346 * k); ++x) {
      const std::uint8_t *a = dark.pixel(x, y), *b = lit.pixel(x, y);
      hud_changed += std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]) > 12;
    }
  CAPTURE(hud_changed);
  CHECK(hud_changed > 200);  // a filled tag of ~90 x 30 px at this scale
}

TEST_CASE("plots: the umbra and penumbra are shaded on the estimation plots too", "[plot]") {
  // A trajectory with estimator and environment rows, written here: samples of the shadow run,
  // estimates of zeros (tracker on), the run's environment rows (which have umbra and penumbra).
  const Trajectory& tr = shadow_run();
  std::vector<EstimateSample> est(tr.samples.size());
  for (EstimateSample& e : est) {
    e.star_tracker = true;
    e.sigma3 = Vec3::Constant(1e-5);  // [rad]: positive, so the log panel has a range
    e.knowledge_B = Vec3::Constant(1e-6);
  }
  PlotOptions po;
  const auto figs = case_figures(tr.samples, tr.events, po, est, {}, tr.environment);
  int seen = 0;
  for (const NamedFigure& f : figs) {
    if (f.file != "knowledge_error.png" && f.file != "knowledge_log.png" && f.file != "gyro_bias.png") continue;
    ++seen;
    for (const Panel& p : f.figure.panels) {
      const auto has_band = [&](const char* label) {
        return std::any_of(p.bands.begin(), p.bands.end(), [&](const Band& b) { return b.label == label; });
      };
      CHECK(has_band("umbra"));
      CHECK(has_band("penumbra"));
    }
  }
  CHECK(seen == 3);
  // Without environment rows: no shadow bands (as before).
  for (const NamedFigure& f : case_figures(tr.samples, tr.events, po, est))
    for (const Panel& p : f.figure.panels)
      for (const Band& b : p.bands) CHECK(b.label != "umbra");
}

TEST_CASE("plot: a Mars-environment trajectory CSV gives the environment plots as run does", "[plot][gl]") {
  const std::string dir = test::scratch_dir("plot_environment_csv");
  const std::string csv = dir + "/env.csv";
  const Scenario s = load_scenario(std::string(MARSADCS_SOURCE_DIR) + "/assets/scenarios/mars_environment.toml");
  const Trajectory tr = simulate(s, Case::full_mission(), 3000.0);
  REQUIRE(tr.environment.size() == tr.samples.size());
  {
    std::ofstream o(csv, std::ios::binary);
    write_trajectory_csv(o, tr, csv_saturated_column(s), csv_environment_columns(s));
  }
  const test::CmdResult r = test::run_marsadcs("plot --trajectory '" + csv + "' --out '" + dir + "/plots' --size 600x350", dir);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  for (const char* name : {"lit_fraction.png", "disturbance_torques.png", "disturbance_momentum.png"}) {
    const std::string png = dir + "/plots/" + name;
    INFO(name);
    REQUIRE(std::filesystem::exists(png));
    // Not a blank plot: a blank one is its background colour everywhere; a drawn one has axes,
    // ticks, labels and curves (well over 2 % of its 600 x 350 pixels).
    const Image img = read_png(png);
    const std::uint8_t* bg = img.pixel(1, 1);
    int other = 0;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) {
        const std::uint8_t* q = img.pixel(x, y);
        other += q[0] != bg[0] || q[1] != bg[1] || q[2] != bg[2];
      }
    CHECK(other > img.width * img.height / 50);
  }
  // The CSV's estimator columns are plotted too (knowledge_error.png), as run does.
  CHECK(std::filesystem::exists(dir + "/plots/knowledge_error.png"));
}
