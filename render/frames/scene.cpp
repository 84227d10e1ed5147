// Abstract scenes of one frame: the overview (Mars, orbits, craft) and the nanosat close-up.
#include "render/frames/scene.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <glm/gtc/matrix_transform.hpp>

#include "engine/mrp.hpp"
#include "engine/orbit.hpp"
#include "render/gl/palette.hpp"

namespace marsadcs {

namespace {

constexpr double kMarsSpinRate = 7.0882e-5;  // Mars sidereal rotation rate [rad/s]
constexpr int kOrbitPoints = 360;            // polyline vertices per closed orbit curve

glm::vec3 to_glm(const Vec3& v) { return glm::vec3(v.x(), v.y(), v.z()); }
glm::vec3 to_world(const Vec3& r_km) { return to_glm(r_km / kWorldUnitKm); }

glm::vec4 rgba(const Rgb& c, float alpha = 1.0f) {
  const auto f = c.rgbf();
  return {f[0], f[1], f[2], alpha};
}

// Model matrix placing a unit mesh: translation, rotation (columns = local axes), scale.
glm::mat4 placed(const glm::vec3& pos, const glm::mat3& axes, const glm::vec3& scale) {
  glm::mat4 m(1.0f);
  for (int c = 0; c < 3; ++c) m[c] = glm::vec4(axes[c] * scale[c], 0.0f);
  m[3] = glm::vec4(pos, 1.0f);
  return m;
}

// Orthonormal axes whose third column is dir (for cylinders and cones along +z).
glm::mat3 axes_along(const glm::vec3& dir) {
  const glm::vec3 z = glm::normalize(dir);
  const glm::vec3 helper = std::abs(z.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
  const glm::vec3 x = glm::normalize(glm::cross(helper, z));
  return glm::mat3(x, glm::cross(z, x), z);
}

// Closed orbit curve sampled over one period.
std::vector<glm::vec3> orbit_curve(const CircularOrbit& el, double mu) {
  const Orbit orbit(el, mu);
  const double period = 2.0 * kPi / orbit.theta_dot();
  std::vector<glm::vec3> pts(kOrbitPoints);
  for (int k = 0; k < kOrbitPoints; ++k) pts[k] = to_world(orbit.r_N(period * k / kOrbitPoints));
  return pts;
}

// Splits a closed curve into sunlit (p . sun > 0) and eclipse half-space (p . sun <= 0) runs; sun
// is n2 but with environment rows (the row's sun_N). For sun = n2 the paper's test p.y > 0 stays.
std::vector<std::pair<bool, std::vector<glm::vec3>>> split_by_sunlight(const std::vector<glm::vec3>& closed,
                                                                       const glm::vec3& sun) {
  std::vector<std::pair<bool, std::vector<glm::vec3>>> runs;
  const std::size_t n = closed.size();
  const auto day = [&](const glm::vec3& p) { return sun == glm::vec3(0, 1, 0) ? p.y > 0 : glm::dot(p, sun) > 0; };
  // Start at a sunlit/eclipse transition so no run wraps around the first point.
  std::size_t start = 0;
  for (std::size_t k = 0; k < n; ++k)
    if (day(closed[k]) != day(closed[(k + n - 1) % n])) {
      start = k;
      break;
    }
  for (std::size_t j = 0; j <= n; ++j) {
    const glm::vec3& p = closed[(start + j) % n];
    const bool lit = day(p);
    if (runs.empty() || runs.back().first != lit) {
      if (!runs.empty()) runs.back().second.push_back(p);  // close the gap between runs
      runs.push_back({lit, {}});
    }
    runs.back().second.push_back(p);
  }
  return runs;
}

void add_mesh(Scene& sc, MeshKind kind, const glm::vec3& pos, const glm::mat3& axes,
              const glm::vec3& scale, const glm::vec4& color, Material m = Material::lit,
              MeshRole role = MeshRole::other, float sunlight = 1.0f) {
  sc.meshes.push_back({kind, placed(pos, axes, scale), color, m, role, sunlight});
}

// Mars' umbra in the overview: the palette's slate blue, translucent, so it reads over black space
// and dims the orbit arcs inside it.
constexpr float kUmbraAlpha = 0.16f;

// A translucent unlit cone with its apex at apex, opening along the unit vector dir with the
// given half-angle [rad] (0..pi/2), of slant length `slant` (so a 90 deg cone is a disc of that
// radius, never infinite).
void add_view_cone(Scene& sc, const glm::vec3& apex, const glm::vec3& dir, float half_angle, float slant,
                   const glm::vec4& color, MeshRole role) {
  const float height = slant * std::cos(half_angle), radius = slant * std::sin(half_angle);
  // The unit cone's base is at z = 0 and its apex at z = 1: base at apex + height dir, +z along -dir.
  add_mesh(sc, MeshKind::cone, apex + height * dir, axes_along(-dir),
           glm::vec3(radius, radius, std::max(height, 1e-4f * slant)), color, Material::unlit, role);
}

void add_arrow(Scene& sc, ArrowRole role, int axis, const glm::vec3& origin, const glm::vec3& tip,
               const glm::vec4& color, float radius, bool dashed) {
  sc.arrows.push_back({role, axis, origin, tip, color, radius, dashed});
}

// Camera framing: eye at target + distance * dir.
Camera look_from(const glm::vec3& target, const glm::vec3& dir, float distance, const glm::vec3& up,
                 float fovy, float near, float far) {
  return {target + distance * glm::normalize(dir), target, up, fovy, near, far};
}

}  // namespace

glm::mat4 view_matrix(const Camera& c) { return glm::lookAt(c.eye, c.target, c.up); }

glm::mat4 projection_matrix(const Scene& s) {
  const float aspect = float(s.viewport.w) / float(std::max(1, s.viewport.h));
  glm::mat4 p = glm::perspective(s.camera.fovy, aspect, s.camera.near, s.camera.far);
  // Shift the image centre: x_ndc += shift.x * w_clip.
  glm::mat4 shift(1.0f);
  shift[3] = glm::vec4(s.ndc_shift, 0.0f, 1.0f);
  return shift * p;
}

std::optional<glm::vec2> project_to_frame(const Scene& s, const glm::vec3& world) {
  const glm::vec4 clip = projection_matrix(s) * view_matrix(s.camera) * glm::vec4(world, 1.0f);
  if (clip.w <= 1e-6f) return std::nullopt;
  const glm::vec2 ndc(clip.x / clip.w, clip.y / clip.w);
  return glm::vec2(s.viewport.x + (ndc.x * 0.5f + 0.5f) * s.viewport.w,
                   s.viewport.y + (0.5f - ndc.y * 0.5f) * s.viewport.h);
}

bool hidden_by_mars(const Scene& s, const glm::vec3& p) {
  // Ray e + u d, u in (0, 1): smallest root of |e + u d|^2 = R^2.
  const glm::vec3 e = s.camera.eye, d = p - e;
  const float a = glm::dot(d, d), b = 2 * glm::dot(e, d), c = glm::dot(e, e) - s.occluder_radius * s.occluder_radius;
  const float disc = b * b - 4 * a * c;
  if (s.occluder_radius <= 0 || a <= 0 || disc <= 0) return false;
  const float u = (-b - std::sqrt(disc)) / (2 * a);
  return u > 0 && u < 0.999f;
}

bool has_attitude(const Sample& x) { return x.sigma_BN.allFinite(); }

std::array<glm::vec3, 3> SceneBuilder::body_axes_N(const Sample& x) {
  const Mat3 dcm_BN = mrp_to_dcm(x.sigma_BN);
  return {to_glm(dcm_BN.row(0).transpose()), to_glm(dcm_BN.row(1).transpose()),
          to_glm(dcm_BN.row(2).transpose())};
}

glm::vec3 SceneBuilder::body_vector_N(const Sample& x, const Vec3& v_B) {
  return glm::normalize(to_glm(mrp_to_dcm(x.sigma_BN).transpose() * v_B));
}

std::array<glm::vec3, 3> SceneBuilder::reference_axes_N(const Sample& x) {
  // [RN] = [RB][BN] = [BR]^T [BN].
  const Mat3 dcm_RN = mrp_to_dcm(x.sigma_BR).transpose() * mrp_to_dcm(x.sigma_BN);
  return {to_glm(dcm_RN.row(0).transpose()), to_glm(dcm_RN.row(1).transpose()),
          to_glm(dcm_RN.row(2).transpose())};
}

SceneBuilder::SceneBuilder(const Scenario& s, const std::vector<Sample>& samples, FrameRows rows)
    : samples_(samples),
      mars_radius_(float(s.mars_radius / kWorldUnitKm)),
      lmo_orbit_(orbit_curve(s.lmo, s.mu)),
      gmo_orbit_(orbit_curve(s.gmo, s.mu)),
      lmo_normal_(to_glm(Orbit(s.lmo, s.mu).dcm_ON(0.0).row(2).transpose())),
      gmo_radius_(s.gmo.radius / kWorldUnitKm),
      env_model_(s.environment),
      mars_radius_km_(s.mars_radius) {
  const auto one_per_sample = [&](std::size_t n, const char* what) {
    if (n != samples.size())
      throw std::invalid_argument(std::string("frames: ") + std::to_string(n) + " " + what + " rows for " +
                                  std::to_string(samples.size()) + " samples (one per sample expected)");
  };
  if (rows.estimates && !rows.estimates->empty() && s.sensors) {
    one_per_sample(rows.estimates->size(), "estimate");
    estimates_ = rows.estimates;
    tracker_ = s.sensors->star_tracker;
  }
  if (rows.wheels && !rows.wheels->empty() && s.wheels) {
    one_per_sample(rows.wheels->size(), "wheel");
    for (const WheelSample& w : *rows.wheels)
      if (w.Omega.size() != s.wheels->count())
        throw std::invalid_argument("frames: wheel rows of " + std::to_string(w.Omega.size()) +
                                    " wheels for a scenario with " + std::to_string(s.wheels->count()));
    wheels_ = rows.wheels;
    wheel_model_ = s.wheels;
    momentum_ = s.momentum;
  }
  if (rows.environment && !rows.environment->empty()) {
    one_per_sample(rows.environment->size(), "environment");
    environment_ = rows.environment;
  }
}

const EstimateSample* SceneBuilder::estimate(std::size_t i) const {
  return estimates_ ? &(*estimates_)[std::min(i, estimates_->size() - 1)] : nullptr;
}

const WheelSample* SceneBuilder::wheels(std::size_t i) const {
  return wheels_ ? &(*wheels_)[std::min(i, wheels_->size() - 1)] : nullptr;
}

const EnvironmentSample* SceneBuilder::environment(std::size_t i) const {
  return environment_ ? &(*environment_)[std::min(i, environment_->size() - 1)] : nullptr;
}

float SceneBuilder::craft_sunlight(std::size_t i) const {
  const EnvironmentSample* e = environment(i);
  return e ? float(std::clamp(e->lit, 0.0, 1.0)) : 1.0f;
}

Viewport SceneBuilder::closeup_viewport(int width, int height) {
  // Upper right, 38 % of the width, 16:10; a margin of 1.2 % of the height.
  const int m = std::max(4, int(std::lround(0.012 * height)));
  const int w = int(std::lround(0.38 * width));
  const int h = std::min(int(std::lround(w * 0.62)), height - 2 * m);
  return {width - w - m, m, w, h};
}

void SceneBuilder::add_orbit(Scene& sc, const std::vector<glm::vec3>& orbit, const glm::vec4& color,
                             float width_px, float dash) const {
  // Sunlit runs solid, eclipse half-space (r . s <= 0, s = the scene's Sun) runs dashed and dimmer.
  for (auto& [lit, pts] : split_by_sunlight(orbit, sc.sun_dir)) {
    LineItem line;
    line.points = std::move(pts);
    line.colors = {lit ? color : glm::vec4(glm::vec3(color) * 0.75f, color.a)};
    line.width_px = width_px;
    line.dash_period = lit ? 0.0f : dash;
    sc.lines.push_back(std::move(line));
  }
}

void SceneBuilder::add_nanosat(Scene& sc, const Sample& x, float s, float sunlight) const {
  const glm::vec3 c = to_world(x.r_LMO_N);
  const auto b = body_axes_N(x);
  const glm::mat3 NB(b[0], b[1], b[2]);  // columns b1 b2 b3 in N components = [NB]
  const auto at = [&](float u1, float u2, float u3) { return c + s * (u1 * b[0] + u2 * b[1] + u3 * b[2]); };
  const std::size_t first = sc.meshes.size();
  // Bus: 1.0 x 0.8 x 0.6 model units, gold foil.
  add_mesh(sc, MeshKind::box, c, NB, s * glm::vec3(1.0f, 0.8f, 0.6f), {0.80f, 0.62f, 0.25f, 1});
  // Two coplanar solar panels in the plane b3 = +0.3 (normal b3), along +-b2.
  for (float side : {-1.0f, 1.0f}) {
    add_mesh(sc, MeshKind::box, at(0, side * 1.32f, 0.3f), NB, s * glm::vec3(0.9f, 1.7f, 0.05f),
             {0.10f, 0.18f, 0.55f, 1});
    add_mesh(sc, MeshKind::box, at(0, side * 0.45f, 0.3f), NB, s * glm::vec3(0.08f, 0.1f, 0.04f),
             {0.6f, 0.6f, 0.6f, 1});  // hinge
  }
  // Sensor on +b1: barrel and dark lens.
  add_mesh(sc, MeshKind::cylinder, at(0.5f, 0, 0), axes_along(b[0]), s * glm::vec3(0.2f, 0.2f, 0.32f),
           {0.85f, 0.85f, 0.88f, 1});
  add_mesh(sc, MeshKind::cylinder, at(0.8f, 0, 0), axes_along(b[0]), s * glm::vec3(0.14f, 0.14f, 0.04f),
           {0.05f, 0.05f, 0.08f, 1});
  // Antenna on -b1: boom and a dish opening towards -b1.
  add_mesh(sc, MeshKind::cylinder, at(-0.5f, 0, 0), axes_along(-b[0]), s * glm::vec3(0.05f, 0.05f, 0.35f),
           {0.7f, 0.7f, 0.7f, 1});
  add_mesh(sc, MeshKind::cone, at(-1.02f, 0, 0), axes_along(b[0]), s * glm::vec3(0.5f, 0.5f, 0.2f),
           {0.93f, 0.93f, 0.90f, 1});
  for (std::size_t k = first; k < sc.meshes.size(); ++k) {
    sc.meshes[k].role = MeshRole::nanosat;
    sc.meshes[k].sunlight = sunlight;
  }
}

void SceneBuilder::add_umbra(Scene& sc, std::size_t i) const {
  if (!environment(i) || env_model_.shadow == ShadowModel::none) return;
  const glm::vec3 night = -sc.sun_dir;
  if (env_model_.shadow == ShadowModel::conical) {
    // The cone touching Mars and the Sun: apex umbra_cone().length behind Mars' centre, radius
    // length tan(half_angle) at the centre (Mars' radius / cos(half_angle)); the base disc lies
    // inside the opaque globe.
    const UmbraCone u = umbra_cone(mars_radius_km_, environment_sun(env_model_, samples_[i].t).distance);
    const float length = float(u.length / kWorldUnitKm), radius = float(u.length * std::tan(u.half_angle) / kWorldUnitKm);
    add_mesh(sc, MeshKind::cone, glm::vec3(0), axes_along(night), glm::vec3(radius, radius, length),
             rgba(palette::umbra, kUmbraAlpha), Material::unlit, MeshRole::umbra);
  } else {
    // The shadow cylinder of Mars' radius, drawn out past the overview's far plane.
    const float length = float(8.0 * gmo_radius_);
    add_mesh(sc, MeshKind::cylinder, glm::vec3(0), axes_along(night), glm::vec3(mars_radius_, mars_radius_, length),
             rgba(palette::umbra, kUmbraAlpha), Material::unlit, MeshRole::umbra);
  }
}

void SceneBuilder::add_overview(Scene& sc, std::size_t i) const {
  const Sample& x = samples_[i];
  const glm::vec3 r_lmo = to_world(x.r_LMO_N), r_gmo = to_world(x.r_GMO_N);
  // Mars.
  add_mesh(sc, MeshKind::sphere, glm::vec3(0), glm::mat3(1), glm::vec3(mars_radius_), {1, 1, 1, 1},
           Material::mars);
  // Both orbits: dim full curves, dashed in the eclipse half-space.
  add_orbit(sc, gmo_orbit_, rgba(palette::gmo_orbit, 0.8f), 1.6f, float(gmo_radius_ * 2 * kPi / 120));
  add_orbit(sc, lmo_orbit_, rgba(palette::lmo_orbit, 0.85f), 2.0f, 0.25f);
  // LMO travelled arc: t = 0 .. now, coloured by mode, slightly outside the orbit curve.
  LineItem arc;
  const std::size_t step = std::max<std::size_t>(1, i / 500);
  for (std::size_t k = 0; k <= i; k += step) {
    arc.points.push_back(to_world(samples_[k].r_LMO_N) * 1.004f);
    arc.colors.push_back(rgba(mode_color(samples_[k].mode)));
  }
  arc.points.push_back(r_lmo * 1.004f);
  arc.colors.push_back(rgba(mode_color(x.mode)));
  arc.width_px = 4.0f;
  if (arc.points.size() >= 2) sc.lines.push_back(std::move(arc));
  add_umbra(sc, i);
  // Sun direction from Mars' sunlit pole of light (+n2, the row's sun_N with environment rows).
  add_arrow(sc, ArrowRole::sun, -1, sc.sun_dir * (mars_radius_ * 1.25f), sc.sun_dir * (mars_radius_ * 2.6f),
            rgba(palette::sunlight), 0.09f, false);
  sc.labels.push_back({sc.sun_dir * (mars_radius_ * 2.75f), environment(i) ? "to Sun" : "to Sun (n2)",
                       rgba(palette::sunlight), 18, false, true});
  // The active mode's pointing cue (its row in the mode table): the whole LMO -> GMO line of
  // sight, or the nadir line down to the ground.
  switch (mode_info(x.mode).cue) {
    case PointingCue::none: break;
    case PointingCue::line_to_gmo:
      sc.lines.push_back({{r_lmo, r_gmo}, {rgba(mode_color(x.mode))}, 2.5f, 0.0f, true});
      break;
    case PointingCue::line_to_nadir:
      sc.lines.push_back({{r_lmo, glm::normalize(r_lmo) * mars_radius_}, {rgba(mode_color(x.mode))}, 3.0f, 0.0f, true});
      break;
  }
  // The nanosat (enlarged), its marker and body triad (none in a gap of an imported attitude).
  const float s = craft_scale_overview();
  if (has_attitude(x)) {
    add_nanosat(sc, x, s, craft_sunlight(i));
    const auto b = body_axes_N(x);
    for (int k = 0; k < 3; ++k)
      add_arrow(sc, ArrowRole::body, k, r_lmo, r_lmo + 3.2f * s * b[k], rgba(axis_color(k)), 0.07f * s, false);
  }
  sc.labels.push_back({r_lmo, "LMO", rgba(palette::lmo_orbit), 18, false, true});
  sc.markers.push_back({r_lmo, rgba(mode_color(x.mode)), 11.0f, "LMO"});
  // GMO craft: a small bus with panels along its orbit normal, and a glow marker.
  const glm::vec3 g_r = glm::normalize(r_gmo);
  const glm::mat3 g_axes(g_r, glm::cross(glm::vec3(0, 0, 1), g_r), glm::vec3(0, 0, 1));
  add_mesh(sc, MeshKind::box, r_gmo, g_axes, glm::vec3(0.5f), {0.8f, 0.8f, 0.85f, 1});
  add_mesh(sc, MeshKind::box, r_gmo, g_axes, glm::vec3(0.12f, 2.6f, 0.45f), {0.15f, 0.22f, 0.6f, 1});
  add_mesh(sc, MeshKind::sphere, r_gmo, glm::mat3(1), glm::vec3(0.9f), rgba(palette::gmo_orbit, 0.3f),
           Material::glow);
  sc.labels.push_back({r_gmo, "GMO", rgba(palette::gmo_orbit), 18, false, true});
  sc.markers.push_back({r_gmo, rgba(palette::gmo_orbit), 11.0f, "GMO"});
  sc.labels.push_back({glm::vec3(0, 0, -1.45f * mars_radius_), "Mars", {0.95f, 0.75f, 0.6f, 1}, 18, false, true});
}

void SceneBuilder::add_closeup(Scene& sc, std::size_t i) const {
  const Sample& x = samples_[i];
  const glm::vec3 r_lmo = to_world(x.r_LMO_N), r_gmo = to_world(x.r_GMO_N);
  const float s = craft_scale_closeup();
  // Mars fills the lower background.
  add_mesh(sc, MeshKind::sphere, glm::vec3(0), glm::mat3(1), glm::vec3(mars_radius_), {1, 1, 1, 1},
           Material::mars);
  if (has_attitude(x)) add_nanosat(sc, x, s, craft_sunlight(i));
  // Body axes: solid lit arrows; reference axes: dashed, thinner, translucent cones.
  const auto b = body_axes_N(x);
  const auto r = reference_axes_N(x);
  const float len = 2.7f * s;
  for (int k = 0; k < 3 && has_attitude(x); ++k) {
    add_arrow(sc, ArrowRole::body, k, r_lmo, r_lmo + len * b[k], rgba(axis_color(k)), 0.05f * s, false);
    sc.labels.push_back({r_lmo + (len + 0.35f * s) * b[k], std::string{'b', char('1' + k)}, rgba(axis_color(k)), 18});
    if (mode_info(x.mode).reference) {
      const Rgb c = axis_color(k);
      const glm::vec4 light(glm::mix(glm::vec3(rgba(c)), glm::vec3(1), 0.35f), 0.6f);
      add_arrow(sc, ArrowRole::reference, k, r_lmo, r_lmo + len * r[k], light, 3.0f, true);
      sc.labels.push_back({r_lmo + (len + 0.35f * s) * r[k], std::string{'r', char('1' + k)}, light, 14, true});
    }
  }
  // Pointing cues from the craft: Sun, GMO line of sight (comm), nadir (nadir mode).
  const glm::vec3 sun_tip = r_lmo + 3.6f * s * sc.sun_dir;
  sc.lines.push_back({{r_lmo, sun_tip}, {rgba(palette::sunlight, 0.9f)}, 2.0f, 0.25f * s, true});
  sc.labels.push_back({sun_tip, "Sun", rgba(palette::sunlight), 14});
  const ModeInfo& row = mode_info(x.mode);
  const glm::vec4 cue_color = rgba(mode_color(x.mode));
  switch (row.cue) {
    case PointingCue::none: break;
    case PointingCue::line_to_gmo: {
      const glm::vec3 tip = r_lmo + 4.2f * s * glm::normalize(r_gmo - r_lmo);
      sc.lines.push_back({{r_lmo, tip}, {cue_color}, 3.0f, 0.0f, true});
      sc.labels.push_back({tip, row.cue_label, cue_color, 14});
      break;
    }
    case PointingCue::line_to_nadir: {
      const glm::vec3 ground = glm::normalize(r_lmo) * mars_radius_;
      sc.lines.push_back({{r_lmo, ground}, {cue_color}, 3.0f, 0.0f, true});
      sc.labels.push_back({r_lmo - 4.2f * s * glm::normalize(r_lmo), row.cue_label, cue_color, 14});
      break;
    }
  }
  if (has_attitude(x)) {
    add_star_tracker(sc, i);
    add_wheel_axes(sc, i);
  }
  // Camera in the Hill frame: above, behind and beside the craft, radial up.
  const glm::vec3 i_r = glm::normalize(r_lmo);
  const glm::vec3 i_h = lmo_normal_;
  const glm::vec3 i_t = glm::cross(i_h, i_r);
  sc.camera = look_from(r_lmo, 0.32f * i_r - 0.62f * i_t + 0.72f * i_h, 12.5f * s, i_r, 0.62f, 0.1f * s,
                        4.0f * mars_radius_);
}

void SceneBuilder::add_star_tracker(Scene& sc, std::size_t i) const {
  const EstimateSample* e = estimate(i);
  if (!e) return;
  const Sample& x = samples_[i];
  const float s = craft_scale_closeup();
  const glm::vec3 r_lmo = to_world(x.r_LMO_N), bore = body_vector_N(x, tracker_->boresight_B);
  // Blinded (no solution at this sample): both cones red.
  const bool blind = !e->star_tracker;
  const glm::vec4 fov = blind ? rgba(palette::blinded, 0.45f) : rgba(palette::star_tracker, 0.30f);
  const glm::vec4 excl = blind ? rgba(palette::blinded, 0.22f) : rgba(palette::sunlight, 0.13f);
  add_arrow(sc, ArrowRole::star_tracker, -1, r_lmo, r_lmo + 3.3f * s * bore, rgba(palette::star_tracker),
            0.035f * s, false);
  add_view_cone(sc, r_lmo, bore, kTrackerFovHalfDeg * float(kPi / 180), 3.0f * s, fov, MeshRole::tracker_fov);
  if (tracker_->sun_exclusion > 0)
    add_view_cone(sc, r_lmo, bore, float(tracker_->sun_exclusion), 2.0f * s, excl, MeshRole::sun_exclusion);
  sc.labels.push_back({r_lmo + 3.55f * s * bore, "ST", rgba(palette::star_tracker), 14});
}

void SceneBuilder::add_wheel_axes(Scene& sc, std::size_t i) const {
  if (!wheels(i)) return;
  const Sample& x = samples_[i];
  const float s = craft_scale_closeup();
  const glm::vec3 r_lmo = to_world(x.r_LMO_N);
  const Wheels& w = *wheel_model_;
  for (int k = 0; k < w.count(); ++k) {
    const glm::vec3 g = body_vector_N(x, w.G_s.col(k));
    const glm::vec4 c = rgba(palette::wheels[std::size_t(k) % palette::wheels.size()]);
    add_arrow(sc, ArrowRole::wheel, k, r_lmo, r_lmo + 2.0f * s * g, c, 0.03f * s, false);
    sc.labels.push_back({r_lmo + 2.2f * s * g, "w" + std::to_string(k + 1), c, 13});
  }
}

FrameScenes SceneBuilder::build(std::size_t i, int width, int height) const {
  i = std::min(i, samples_.size() - 1);
  FrameScenes f;
  // Overview: whole frame, fixed inertial camera, Mars left of centre so the inset has room.
  Scene& o = f.overview;
  o.viewport = {0, 0, width, height};
  o.background = {0.012f, 0.016f, 0.03f, 1};
  o.mars_spin = float(kMarsSpinRate * samples_[i].t);
  o.occluder_radius = mars_radius_;
  // From the equatorial side, a little towards the night: terminator and eclipse side in view.
  const float el = 21.0f * float(kPi / 180), az = -12.0f * float(kPi / 180);
  o.camera = look_from(glm::vec3(0), glm::vec3(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)),
                       float(gmo_radius_ * 2.6), glm::vec3(0, 0, 1), 0.62f, 1.0f, float(gmo_radius_ * 8));
  o.ndc_shift = {-0.17f, -0.1f};
  if (const EnvironmentSample* e = environment(i); e && e->sun_N.allFinite() && e->sun_N.norm() > 0)
    o.sun_dir = glm::normalize(to_glm(e->sun_N));
  add_overview(o, i);
  // Close-up inset.
  Scene& c = f.closeup;
  c.viewport = closeup_viewport(width, height);
  c.background = {0.02f, 0.025f, 0.045f, 1};
  c.mars_spin = o.mars_spin;
  c.sun_dir = o.sun_dir;
  c.occluder_radius = mars_radius_;
  add_closeup(c, i);
  return f;
}

}  // namespace marsadcs
