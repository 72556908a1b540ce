// Images of vorticity (2D omega_z; 3D a component on an axis-aligned plane, or a maximum-
// intensity projection) or the Q-criterion from a run's field files (.vti listed in fields.pvd):
// a diverging colour map over a fixed range symmetric about zero, a colour bar with its label,
// the body outline (the fields' mask at 1/2) and the time stamp. PNG per frame, optionally an
// animated GIF.
#pragma once

#include <array>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "fish/post/image_data.hpp"

namespace fish::post {

struct Plane {
  int axis = 2;  // 0 x, 1 y, 2 z
  double value = 0;
};

struct VorticityOptions {
  std::string quantity = "vorticity";   // or "q"
  std::optional<std::string> component; // 3D vorticity: x, y or z (default: normal to the image)
  std::optional<Plane> plane;           // 3D slice (default: the middle of the z range)
  std::optional<std::string> project;   // 3D: projection along x, y or z instead of a slice
  std::optional<std::array<double, 2>> range;
  int every = 1;
  int width = 800;                      // pixels of the field's image
  bool gif = false;
};

std::array<double, 2> parse_range(const std::string& text);  // "LO,HI"; throws cases::InputError
Plane parse_plane(const std::string& text);                  // "z=0.1"; throws cases::InputError

// The colour map: s in [0, 1] from blue (0) through white (1/2) to red (1), as R, G, B.
std::array<unsigned char, 3> diverging_colour(double s);

// The 2D picture of a field: values[i + nx j], i along the image's horizontal axis, j upwards.
struct Slice {
  int nx = 0, ny = 0;
  double x0 = 0, y0 = 0, dx = 1, dy = 1;
  std::vector<double> values;
  std::string xlabel = "x", ylabel = "y";
};

// The quantity's slice or projection from one field file's arrays (vorticity from the file's
// "vorticity" array when it has one, else from "velocity"; Q from "q_criterion" or velocity).
Slice quantity_slice(const ImageData& data, const VorticityOptions& options, const std::filesystem::path& file);
// The body mask's slice ("mask" array), empty when the file has none.
Slice mask_slice(const ImageData& data, const VorticityOptions& options);

// Where draw_frame puts things, in pixels: the field's image at (left, top), the colour bar
// bar_gap to its right, bar_width wide and as tall as the field (at least 100 px).
struct FrameLayout {
  static constexpr int left = 20, top = 50, bar_gap = 30, bar_width = 24, right = 150, bottom = 20;
};

struct Picture {
  double time = 0;
  std::optional<double> period;
  std::string label;  // e.g. "omega_z (1/s)"
};

// Draws one frame as a PNG (RGB) of the colour-mapped slice with the outline, bar and stamp.
void draw_frame(const Slice& value, const Slice& mask, const std::array<double, 2>& range, const Picture& picture,
                int width, const std::filesystem::path& png);

struct VorticityResult {
  std::vector<std::filesystem::path> images;
  std::array<double, 2> range{0, 0};
  bool all_zero = false;  // the frames drawn are zero everywhere (the range then -1 to 1)
};

// Every options.every-th .vti frame of run/fields.pvd to run/post/vorticity/<quantity>_NNNNNN.png
// (NNNNNN: the frame's place in fields.pvd). Throws cases::InputError when the run has no .vti
// fields or an option does not fit them.
VorticityResult render_vorticity(const std::filesystem::path& run, std::optional<double> period,
                                 const VorticityOptions& options,
                                 const std::function<void(const std::string&)>& progress = {});

}  // namespace fish::post
