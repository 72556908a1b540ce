/* fishkit backend plugin contract (C ABI).
 *
 * A backend is a shared library that exports one function, fish_backend_entry(), returning a
 * pointer to a static fish_backend_api table. The loader reads abi_version first and refuses a
 * table whose version differs from FISH_BACKEND_ABI_VERSION, so any change to the layout of the
 * structs below must bump that number.
 *
 * Frames and units (SI): the earth frame has X forward, Y lateral, Z up; 2D cases live in the XY
 * plane. Poses are the body frame's origin in the earth frame and the unit quaternion (w, x, y, z)
 * rotating body-frame vectors into the earth frame. Twists are the linear velocity of the
 * body-frame origin and the angular velocity, both in earth-frame components.
 * Loads are the hydrodynamic force and the moment about the body-frame origin, earth frame.
 *
 * Rules for backends: never see YAML (the config is the backend's own case section as JSON,
 * validated against config_schema and with defaults filled in), never write outside the folder
 * given, never exit the process, and report errors as text through last_error().
 */
#ifndef FISH_BACKEND_H
#define FISH_BACKEND_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define FISH_BACKEND_ABI_VERSION 5u  /* 2: warnings; 3: warnings during the run; 4: settings; 5: power */

/* Return codes of the table's functions. */
#define FISH_OK 0
#define FISH_ERROR 1       /* see last_error() */
#define FISH_UNSTABLE 2    /* the backend detected a blow-up; see last_error() */

/* A body's rest-shape surface in its body frame. 3D: triangles (3 indices each, counter-clockwise
 * seen from outside). 2D: closed polylines (2 indices per segment, z of every vertex is 0). */
typedef struct fish_mesh {
  int32_t dimension;          /* 2 or 3 */
  int64_t vertex_count;
  const double* vertices;     /* vertex_count * 3 */
  int64_t element_count;      /* triangles (3D) or segments (2D) */
  const int64_t* elements;    /* element_count * dimension */
} fish_mesh;

typedef struct fish_body_desc {
  const char* name;
  int32_t parent;             /* index of the parent body, -1 for the reference body */
  int32_t deforming;          /* 1 if vertex positions and velocities are supplied per step */
  double mass;                /* kg (2D: kg per metre of depth) */
  double center_of_mass[3];   /* body frame, m */
  double inertia[9];          /* about the centre of mass, body frame, row-major, kg m^2 */
  fish_mesh mesh;             /* may be empty (vertex_count == 0) before the geometry issue */
} fish_body_desc;

typedef struct fish_model_desc {
  int32_t dimension;          /* 2 or 3 */
  int32_t body_count;
  const fish_body_desc* bodies;
  double fluid_density;       /* kg/m^3 */
  double fluid_viscosity;     /* kinematic, m^2/s */
} fish_model_desc;

/* One body's motion at the end of a trial step (time t + dt). */
typedef struct fish_body_motion {
  double position[3];
  double orientation[4];      /* unit quaternion w, x, y, z */
  double linear_velocity[3];
  double angular_velocity[3];
  const double* vertex_positions;   /* deforming bodies: vertex_count * 3, earth frame; else NULL */
  const double* vertex_velocities;  /* deforming bodies: vertex_count * 3, earth frame; else NULL */
} fish_body_motion;

/* A body's load over the step solve was given (its mean, e.g. the momentum exchanged over dt):
 * the loop holds the force fixed in the earth frame over the multibody step, and the moment
 * about the earth point it is taken about, the body-frame origin of the motion solve was given
 * (at t + dt). Explicit coupling holds it over the next step, times the ratio of this step to
 * that one (the impulse; the load of solve at dt = 0, as it is). */
typedef struct fish_wrench {
  double force[3];            /* N (2D: N per metre of depth), earth frame */
  double moment[3];           /* N m about the body-frame origin, earth frame */
} fish_wrench;

typedef struct fish_backend fish_backend;   /* opaque backend instance */

typedef struct fish_backend_api {
  uint32_t abi_version;       /* FISH_BACKEND_ABI_VERSION of the headers the plugin was built with */
  uint32_t struct_size;       /* sizeof(fish_backend_api) for that build */
  const char* name;           /* the name a case selects it by, [a-z][a-z0-9_]* */
  const char* version;        /* the backend's own version */
  const char* description;    /* one line */
  const char* config_schema;  /* JSON Schema (draft-07) of the backend's case section */

  /* Create an instance. config_json: the validated section with defaults filled in. On failure
   * return NULL and write a message (NUL-terminated, at most error_size bytes) to error. */
  fish_backend* (*create)(const char* config_json, const fish_model_desc* model, char* error,
                          size_t error_size);
  /* Trial step from the accepted state at t to t + dt. motion: one entry per body.
   * loads_out: one entry per body. May be called again for the same step (implicit coupling).
   * Before the first step the time loop calls solve(t0, 0, motion at t0, loads) and accept():
   * dt == 0 gives the backend the initial motion (nothing advances) and asks for the loads at t0. */
  int (*solve)(fish_backend* self, double t, double dt, const fish_body_motion* motion,
               fish_wrench* loads_out);
  int (*accept)(fish_backend* self);                    /* commit the last trial step */
  /* Write the fields of the accepted state into the folder dir as new files whose names carry the
   * frame number (e.g. flow_000012.vti); the time loop lists the files that appeared in fields.pvd.
   * Writing nothing is allowed. The same state and frame must give the same bytes. */
  int (*write_fields)(fish_backend* self, const char* dir, int64_t frame);
  /* Checkpoint the accepted state to the file path (one file; the loop renames it into place), and
   * restore it: after load, solve/accept/write_fields must give bit for bit what the instance that
   * saved would have given. A backend that cannot resume returns an error from load. */
  int (*save)(fish_backend* self, const char* path);
  int (*load)(fish_backend* self, const char* path);
  /* Optional (may be NULL): 6x6 added-mass estimate of a body, body frame, row-major
   * (force, moment) x (linear, angular acceleration). */
  int (*added_mass)(fish_backend* self, int32_t body, double out[36]);
  /* Optional (may be NULL): the largest stable dt at the accepted state (e.g. from CFL), called
   * after every accept; the loop takes min(time.dt, this) and stops below time.min_dt. HUGE_VAL:
   * no limit. */
  int (*max_dt)(fish_backend* self, double* dt_out);
  const char* (*last_error)(const fish_backend* self);
  void (*destroy)(fish_backend* self);
  /* Optional (may be NULL): what the instance warns of since the previous call (the first call:
   * since create), one warning a line (NULL or "" when none), e.g. a body its grid immerses
   * poorly, or a step whose pressure solve missed its tolerance. The loop calls it after create
   * and after every accept, prints each line as a warning (which -q silences) and keeps it in the
   * run folder's meta.json; the run goes on. The text stays valid until the next call. A backend
   * that meets the same condition step after step should say so once, not every step. */
  const char* (*warnings)(fish_backend* self);
  /* Optional (may be NULL): what the instance chose where its config left the choice to it (e.g.
   * a solver picked by "auto") and what it runs with (e.g. its thread count), as the text of one
   * JSON object (NULL or "" when none). The loop calls it after create and keeps it in the run
   * folder's meta.json as backend.settings. The text stays valid until the next call. */
  const char* (*settings)(fish_backend* self);
  /* Optional (may be NULL): each body's power into the fluid at the accepted step and the part of
   * it through the body's deformation (the surface's velocity relative to the body frame's rigid
   * motion; 0 for a rigid body), two numbers per body in the model's order (W; 2D: W per metre of
   * depth). The loop calls it after every accept and writes B.power and B.deformation_power into
   * series.csv, from which fishpost takes a deforming body's consumed power. */
  int (*power)(fish_backend* self, double* out);
} fish_backend_api;

/* The one symbol a plugin exports. */
typedef const fish_backend_api* (*fish_backend_entry_fn)(void);
#define FISH_BACKEND_ENTRY_SYMBOL "fish_backend_entry"

#ifdef __cplusplus
}
#endif

#endif /* FISH_BACKEND_H */
