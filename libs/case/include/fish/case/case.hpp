// The typed, validated case: what every command reads.
#pragma once

#include <array>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fish/case/document.hpp"
#include "fish/case/expression.hpp"

namespace fish::cases {

using Vec3 = std::array<double, 3>;

struct Fluid {
  double density = 1000.0;     // kg/m^3
  double viscosity = 1.0e-6;   // kinematic, m^2/s
};

struct Gravity {
  bool enabled = false;
  Vec3 acceleration{0, 0, -9.81};  // earth frame, m/s^2
  bool buoyancy = true;
};

struct Time {
  double dt = 0;                 // s
  double end = 0;                // s
  double min_dt = 0;             // s, the smallest step adaptive stepping may take (default dt / 1000)
  std::optional<double> period;  // s, the motion's period when it has one
};

// A(theta) or psi(theta) of a fin-ray law: a polynomial in theta (ascending powers),
// offset + amplitude cos(theta omega), or a formula of theta.
struct RayLawSpec {
  bool cosine = false;
  std::vector<double> coefficients{0.0};
  double offset = 0, amplitude = 0, omega = 0;
  std::optional<Formula> formula;  // of theta (its units: degrees with `degrees`)
};

// Fin rays turning by phi(theta, t) = A(theta) sin(omega t + psi(theta)) (eqs. 4.9, 5.1).
struct FinRayDeformation {
  RayLawSpec amplitude, phase;
  double omega = 0;
  bool degrees = false;
  bool symmetric = false;  // the laws see |theta|
};

struct Body {
  std::string name;
  std::optional<double> mass;                   // kg (2D: kg/m)
  Vec3 center_of_mass{0, 0, 0};                 // body frame, m
  bool center_of_mass_given = false;            // written in the case (else from the shape or 0)
  std::optional<double> density;                // kg/m^3: mass properties from the shape
  std::optional<double> areal_density;          // kg/m^2: for zero-thickness fins (sheets)
  std::optional<std::array<double, 6>> inertia; // Ixx Iyy Izz Ixy Ixz Iyz about the CoM, kg m^2
                                                // (tensor components: Ixy = -int x y dm)
  std::optional<double> volume;                 // displaced volume, m^3 (2D: m^2)
  Vec3 center_of_buoyancy{0, 0, 0};             // body frame, m (default: the centre of mass)
  bool center_of_buoyancy_given = false;
  Json shape;                                   // the shape section, expressions evaluated, a file's path absolute
  std::optional<FinRayDeformation> deformation; // a deforming body (rest-shape mass properties)
  // Mass properties come from the shape (libs/geometry) when mass or inertia is not given.
  bool mass_from_shape() const { return !mass || !inertia; }
};

enum class JointType { revolute, fixed };
enum class JointDrive { actuated, passive, none };

// A hinge angle following a travelling midline wave (thesis eqs. 4.4-4.6, Carling et al. 1998).
// fit: how the links follow the wave, eq. 4.5's chord slopes or by arc length (fishcase(5)).
enum class MidlineFit { slope, arc_length };
struct MidlineDrive {
  double length = 0, period = 0;
  int segments = 0, hinge = 0;
  double amplitude = 0.125, offset = 0.03125, wavelength = 1, ramp = 0;
  MidlineFit fit = MidlineFit::slope;
};

struct Joint {
  std::string name;
  std::string parent, child;
  JointType type = JointType::revolute;
  Vec3 origin{0, 0, 0};        // joint position in the parent frame, m
  Vec3 axis{0, 0, 1};          // rotation axis in the parent frame (unit)
  Vec3 child_origin{0, 0, 0};  // joint position in the child frame, m
  double zero_angle = 0;       // rad: angle between the frames when the joint angle is 0
  JointDrive drive = JointDrive::none;
  TimeFunction angle;          // actuated: theta(t), rad
  std::optional<MidlineDrive> midline;  // actuated: instead of angle
  double stiffness = 0;        // passive: K, N m/rad
  double damping = 0;          // passive: R, N m s/rad
  TimeFunction torque;         // passive: prescribed torque, N m
  double initial_angle = 0;    // passive, rad
  double initial_rate = 0;     // passive, rad/s
};

enum class DofMode { free, locked, prescribed };
inline constexpr std::array<const char*, 6> dof_names = {"x", "y", "z", "roll", "pitch", "yaw"};

struct ReferenceDof {
  DofMode mode = DofMode::free;
  TimeFunction motion;    // prescribed: position (m) or angle (rad) of time
  double held_until = 0;  // free, {held_until: t}: locked at its initial value up to t, s
};

struct Reference {
  std::string body;
  std::array<ReferenceDof, 6> dofs;  // order of dof_names
  Vec3 position{0, 0, 0};            // initial, earth frame, m
  Vec3 orientation{0, 0, 0};         // initial roll, pitch, yaw, rad
  Vec3 velocity{0, 0, 0};            // initial, earth frame, m/s
  Vec3 angular_velocity{0, 0, 0};    // initial, earth frame, rad/s
};

struct Coupling {
  std::string scheme = "explicit";
  int implicit_start = 10;  // explicit: the first steps sub-iterated as implicit ones
  double tolerance = 1e-8;
  int max_iterations = 50;
  std::string method = "iqn-ils";  // or "aitken"
  double relaxation = 0.5;
  std::string added_mass = "auto";  // none | backend | tree | auto (backend when it gives an estimate)
};

struct Output {
  int series_every = 1;
  int fields_every = 0;
  int checkpoint_every = 1000;
  int surfaces_every = 0;
};

// How fishpost reads the run (the `post` section; every key optional).
struct Post {
  std::vector<std::string> propulsors;  // bodies whose force is the propulsive force F_P
  bool propulsors_given = false;        // else: every body but the reference body (the fins), or a lone body
  std::optional<double> length;         // body length L for BL/s and Re, m
  std::optional<double> amplitude;      // peak-to-peak lateral excursion A for St = f A / U, m
  std::optional<double> force_tolerance;  // quasi-steady: |cycle-mean F_T| <= this x cycle RMS of F_P
  std::optional<double> speed_tolerance;  // quasi-steady: cycle-mean speed changes by <= this x itself
  std::optional<int> tow;  // the prescribed translation (0 x, 1 y, 2 z) that is a tow: out of P_c
  Vec3 current{0, 0, 0};   // the far water's velocity, earth frame, m/s: U is relative to it
};

struct Case {
  std::string name;
  std::string description;
  int dimension = 3;
  ParamTable params;
  Fluid fluid;
  Gravity gravity;
  Time time;
  std::vector<Body> bodies;
  std::vector<Joint> joints;
  Reference reference;
  std::string backend;
  Json backend_config;  // the selected backend's section, defaults filled in
  Coupling coupling;
  Output output;
  Post post;

  // Keys written that the case's other choices leave unused or moot (an implicit coupling's
  // tolerance beside scheme explicit, a held_until not before time.end): fishrun and fishopt tell
  // them as warnings; the case still runs.
  std::vector<Diagnostic> notices;

  Document document;    // the resolved document (includes merged, overrides applied, defaults)
  std::filesystem::path source;

  int body_index(const std::string& name) const;  // -1 when absent
};

struct LoadOptions {
  std::vector<Override> overrides;
  // JSON Schemas of the backends found, by name: each validates backends.<name>.
  std::map<std::string, nlohmann::json> backend_schemas;
  // Overrides the case's backend (fishrun --backend).
  std::optional<std::string> backend;
  // Backends whose plugins were found but refused, by name, with why (Registry::refusals): a case
  // naming one, as its backend or by a section of backends, is told that rather than "unknown".
  std::map<std::string, std::string> refused_backends;
};

// Reads, merges, overrides, validates and converts a case. Throws InputError.
Case load_case(const std::filesystem::path& file, const LoadOptions& options = {});

// The same from a Document already read (tests).
Case load_case(Document doc, const LoadOptions& options = {});

// The case schema (schemas/case.schema.json, built into the library), with the backends' sections inserted.
nlohmann::json case_schema(const LoadOptions& options);

// YAML text of the resolved case: loading it gives the same Case.
std::string resolved_yaml(const Case& c);

// The JSON document as YAML (block style, strings quoted, doubles round-tripping).
std::string to_yaml(const Json& value);

}  // namespace fish::cases
