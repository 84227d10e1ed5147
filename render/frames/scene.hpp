#pragma once
/// The abstract scene of one frame (MuJoCo's mjvScene idea): meshes, lines, arrows, labels and a
/// camera made from one Sample, with no GL, so what is drawn can be tested without a context.
/// World units are Mm (1000 km) in N components (n2 = Sun, n3 = Mars pole). The body triad is
/// drawn along the rows of [BN] (= columns of [NB]) at r_LMO_N; the reference triad along the
/// rows of [RN], [RN] = [BR]^T [BN] from sigma_BR and sigma_BN of the same sample. A vector v_B
/// of the craft (star-tracker boresight, wheel spin axis g_i) is drawn along [BN]^T v_B.
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "engine/scenario.hpp"
#include "engine/simulate.hpp"

namespace marsadcs {

constexpr double kWorldUnitKm = 1000.0;  // one world unit [km]

/// Unit meshes the drawer knows: sphere radius 1 at 0; box [-0.5, 0.5]^3; cylinder and cone of
/// radius 1 along +z from z = 0 to z = 1 (cone apex at z = 1).
enum class MeshKind { sphere, box, cylinder, cone };

/// mars: the map texture, Sun-lit with a soft terminator; lit: diffuse + specular; unlit: flat;
/// glow: unlit, additive (markers, halos).
enum class Material { mars, lit, unlit, glow };

/// What a mesh stands for when a test or the HUD must find it (most are `other`).
enum class MeshRole { other, tracker_fov, sun_exclusion, nanosat, umbra };

struct MeshItem {
  MeshKind kind;
  glm::mat4 model;   // unit mesh -> world
  glm::vec4 color;   // linear RGBA in [0, 1]; alpha < 1 is drawn translucent after opaque items
  Material material;
  MeshRole role = MeshRole::other;
  /// The Sun reaching the item (Material::lit only): the lit fraction nu at the craft, 1 in full
  /// Sun; below 1 its direct light and glint scale with nu and its ambient falls (dark in umbra).
  float sunlight = 1.0f;
};

/// A polyline drawn width_px pixels wide; dashed when dash_period > 0 (world units along it).
struct LineItem {
  std::vector<glm::vec3> points;
  std::vector<glm::vec4> colors;  // one per point, or a single colour for all
  float width_px = 2.0f;
  float dash_period = 0.0f;  // [world units], 0 = solid
  bool depth_test = true;
};

/// What an arrow stands for (so tests and the HUD can find it).
enum class ArrowRole { body, reference, sun, star_tracker, wheel, other };

/// An arrow from origin to tip. Solid arrows are drawn as lit 3D shafts with cones; dashed ones
/// (the reference triad) as dashed lines with translucent cones.
struct ArrowItem {
  ArrowRole role;
  int axis;           // 0, 1, 2 for b1/b2/b3 or r1/r2/r3; i for wheel i + 1; -1 otherwise
  glm::vec3 origin, tip;
  glm::vec4 color;
  float radius;       // shaft radius [world units] (solid) or line width [px] (dashed)
  bool dashed;
};

/// Text anchored at a world point, offset in pixels, drawn by the HUD.
struct Label {
  glm::vec3 pos;
  std::string text;
  glm::vec4 color;
  int px = 18;
  bool below = false;  // text below-left of the point instead of above-right
  /// Moved off the labels placed before it when their text boxes would intersect (the overview's
  /// labels: on a huge orbit Mars shrinks and "Mars", "to Sun (n2)" and "LMO" meet).
  bool keep_clear = false;
};

/// A screen-space ring around a craft's position, drawn by the HUD in its colour.
struct Marker {
  glm::vec3 pos;
  glm::vec4 color;
  float radius_px = 10.0f;
  std::string name;  // "LMO", "GMO"
};

struct Camera {
  glm::vec3 eye, target, up;
  float fovy = 0.7f;          // vertical field of view [rad]
  float near = 0.1f, far = 100.0f;  // [world units]
};

/// A rectangle of the frame in pixels, origin at the TOP left.
struct Viewport {
  int x = 0, y = 0, w = 0, h = 0;
};

struct Scene {
  Camera camera;
  Viewport viewport;
  glm::vec2 ndc_shift{0.0f};       // image-plane shift of the projection centre (NDC units)
  glm::vec3 sun_dir{0, 1, 0};      // unit vector to the Sun (n2; the run's sun_N with environment rows)
  glm::vec4 background{0, 0, 0, 1};
  float mars_spin = 0.0f;          // rotation of the map about n3 [rad]
  std::vector<MeshItem> meshes;
  std::vector<LineItem> lines;
  std::vector<ArrowItem> arrows;
  std::vector<Label> labels;
  std::vector<Marker> markers;
  float occluder_radius = 0.0f;    // Mars' radius: labels and markers behind it are hidden
};

/// view and projection of a scene (OpenGL conventions, right-handed, depth -1..1).
glm::mat4 view_matrix(const Camera& c);
glm::mat4 projection_matrix(const Scene& s);

/// Frame pixel (x right, y down from the frame's top left) of a world point, or nothing when it
/// is behind the camera.
std::optional<glm::vec2> project_to_frame(const Scene& s, const glm::vec3& world);

/// True when the sight line from the camera to p passes through Mars (sphere of
/// s.occluder_radius at the origin) before reaching p.
bool hidden_by_mars(const Scene& s, const glm::vec3& p);

/// False for a sample without an attitude (sigma_BN not finite: a gap between the segments of
/// an imported AEM): its frame shows no nanosat and no axes.
bool has_attitude(const Sample& x);

/// The rows a run carries beside its samples (Trajectory::wheels, Trajectory::estimates,
/// Trajectory::environment), read in place, never copied: each null or empty (the run has none)
/// or one row per sample.
struct FrameRows {
  const std::vector<WheelSample>* wheels = nullptr;
  const std::vector<EstimateSample>* estimates = nullptr;
  const std::vector<EnvironmentSample>* environment = nullptr;
};
inline FrameRows frame_rows(const Trajectory& tr) { return {&tr.wheels, &tr.estimates, &tr.environment}; }

/// Display choice: the drawn half-angle of the star tracker's field of view [deg] (a tracker's
/// field is some 8 to 20 deg across; the scenario has no key for it).
inline constexpr float kTrackerFovHalfDeg = 8.0f;

/// The two views of one frame.
struct FrameScenes {
  Scene overview;  // inertial: Mars, both orbits, both craft, fills the frame
  Scene closeup;   // inset that follows the nanosat: body vs reference axes
};

/// Geometry constant over a run (orbit curves, timeline) computed once; build() makes the scenes
/// of one sample. Scales: the nanosat is drawn enlarged (craft_scale world units per model unit).
/// With estimator rows and the scenario's [sensors] the close-up shows the star tracker (boresight,
/// field of view and Sun exclusion cones, red at samples without a solution); with wheel rows and
/// the scenario's [wheels] each wheel's spin axis. With environment rows (the Mars environment's
/// `lit` and `sun_N` columns) both views are lit from the row's Sun direction sun_N (Mars'
/// terminator, the craft's shading, the overview's Sun arrow and night half-space), the nanosat is
/// drawn with sunlight = its lit fraction (dark in umbra) and, with the scenario's [environment]
/// shadow, the overview shows Mars' umbra: the cone of engine umbra_cone (conical) or the shadow
/// cylinder of Mars' radius (cylindrical), translucent, anti-sunward. Rows not of the samples'
/// length (or wheel rows of another wheel count than the scenario's): std::invalid_argument.
class SceneBuilder {
 public:
  SceneBuilder(const Scenario& s, const std::vector<Sample>& samples, FrameRows rows = {});
  FrameScenes build(std::size_t sample_index, int width, int height) const;

  /// The rows drawn at sample i (null when the run has none, or the scenario has no model for them).
  const EstimateSample* estimate(std::size_t i) const;
  const WheelSample* wheels(std::size_t i) const;
  const EnvironmentSample* environment(std::size_t i) const;
  /// The scenario's models of the drawn rows (null when not drawn).
  const Wheels* wheel_model() const { return wheels_ ? &*wheel_model_ : nullptr; }
  const MomentumUnloading* momentum() const { return wheels_ && momentum_ ? &*momentum_ : nullptr; }
  const StarTrackerModel* star_tracker() const { return estimates_ && tracker_ ? &*tracker_ : nullptr; }

  /// Unit vector [BN]^T v_B (a craft vector in N components) at sample x.
  static glm::vec3 body_vector_N(const Sample& x, const Vec3& v_B);

  /// Unit vectors b1, b2, b3 (rows of [BN]) and r1, r2, r3 (rows of [RN]) in N components.
  static std::array<glm::vec3, 3> body_axes_N(const Sample& x);
  static std::array<glm::vec3, 3> reference_axes_N(const Sample& x);

  const std::vector<glm::vec3>& lmo_orbit() const { return lmo_orbit_; }
  const std::vector<glm::vec3>& gmo_orbit() const { return gmo_orbit_; }
  float mars_radius() const { return mars_radius_; }
  float craft_scale_overview() const { return 0.45f; }   // [world units per model unit]
  float craft_scale_closeup() const { return 0.004f; }   // [world units per model unit]
  /// Inset rectangle of a frame of that size.
  static Viewport closeup_viewport(int width, int height);

 private:
  void add_orbit(Scene& sc, const std::vector<glm::vec3>& orbit, const glm::vec4& color,
                 float width_px, float dash) const;
  void add_nanosat(Scene& sc, const Sample& x, float scale, float sunlight) const;
  void add_umbra(Scene& sc, std::size_t i) const;
  float craft_sunlight(std::size_t i) const;  // the row's lit fraction, 1 without environment rows
  void add_overview(Scene& sc, std::size_t i) const;
  void add_closeup(Scene& sc, std::size_t i) const;
  void add_star_tracker(Scene& sc, std::size_t i) const;
  void add_wheel_axes(Scene& sc, std::size_t i) const;

  const std::vector<Sample>& samples_;
  float mars_radius_;                       // [world units]
  std::vector<glm::vec3> lmo_orbit_, gmo_orbit_;  // closed curves, first point not repeated
  glm::vec3 lmo_normal_;                    // LMO orbit normal i_h in N
  double gmo_radius_;                      // [world units]
  const std::vector<EstimateSample>* estimates_ = nullptr;  // drawn rows, else null
  const std::vector<WheelSample>* wheels_ = nullptr;
  const std::vector<EnvironmentSample>* environment_ = nullptr;
  Environment env_model_;                   // the scenario's [environment] (shadow model, Sun)
  double mars_radius_km_;
  std::optional<StarTrackerModel> tracker_;
  std::optional<Wheels> wheel_model_;
  std::optional<MomentumUnloading> momentum_;
};

}  // namespace marsadcs
