#include "fish/post/vorticity.hpp"

#include <gif_lib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "fish/case/diagnostic.hpp"
#include "fish/case/run_files.hpp"
#include "fish/post/field_ops.hpp"
#include "fish/post/plot.hpp"
#include "fish/post/run_folder.hpp"

namespace fish::post {

namespace fs = std::filesystem;

namespace {

std::string short_number(double v, const char* format = "%.3g") {
  char buf[32];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

[[noreturn]] void bad_option(const std::string& option, const std::string& message) {
  throw cases::InputError({option, 0, 0}, "", message);
}

int axis_of(const std::string& name) { return name == "x" ? 0 : name == "y" ? 1 : 2; }
const char* axis_name(int a) { return a == 0 ? "x" : a == 1 ? "y" : "z"; }

std::string names_of(const ImageData& data) {
  std::string all;
  for (const auto& [n, f] : data) all += (all.empty() ? "" : ", ") + n;
  return all.empty() ? "none" : all;
}

// One component of a field as a slice: 2D as it is; 3D on the options' plane or projection.
// signed_max: the projection keeps the value of largest magnitude (else the largest value).
Slice slice_of(const Field& f, int component, const VorticityOptions& o, bool signed_max) {
  Slice s;
  int normal = 2;
  if (f.dimension() == 3) {
    if (o.project) normal = axis_of(*o.project);
    else if (o.plane) normal = o.plane->axis;
  }
  const int u = normal == 0 ? 1 : 0, w = normal == 2 ? 1 : 2;
  s.nx = f.size[u], s.ny = f.size[w];
  s.x0 = f.origin[u], s.y0 = f.origin[w], s.dx = f.spacing[u], s.dy = f.spacing[w];
  s.xlabel = axis_name(u), s.ylabel = axis_name(w);
  s.values.assign(static_cast<std::size_t>(s.nx) * s.ny, 0.0);
  const int n = f.size[normal];
  double position = 0;  // fractional index along the normal for a slice
  if (f.dimension() == 3 && !o.project) {
    const double value = o.plane ? o.plane->value : f.origin[2] + 0.5 * (n - 1) * f.spacing[2];
    position = (value - f.origin[normal]) / f.spacing[normal];
    if (position < -1e-9 || position > n - 1 + 1e-9)
      bad_option("--plane", std::string("the plane ") + axis_name(normal) + "=" + short_number(value, "%.6g") +
                                " is outside the field (" + axis_name(normal) + " from " + short_number(f.origin[normal], "%.6g") +
                                " to " + short_number(f.origin[normal] + (n - 1) * f.spacing[normal], "%.6g") + ")");
    position = std::clamp(position, 0.0, static_cast<double>(n - 1));
  }
  for (int j = 0; j < s.ny; ++j)
    for (int i = 0; i < s.nx; ++i) {
      const auto sample = [&](int m) {
        int p[3];
        p[u] = i, p[w] = j, p[normal] = m;
        return f(p[0], p[1], p[2], component);
      };
      double v = 0;
      if (f.dimension() == 2) {
        v = sample(0);
      } else if (o.project) {
        v = sample(0);
        for (int m = 1; m < n; ++m) {
          const double x = sample(m);
          if (signed_max ? std::abs(x) > std::abs(v) : x > v) v = x;
        }
      } else {
        const int m0 = std::min(static_cast<int>(std::floor(position)), n - 1), m1 = std::min(m0 + 1, n - 1);
        const double t = position - m0;
        v = (1 - t) * sample(m0) + t * sample(m1);
      }
      s.values[i + static_cast<std::size_t>(s.nx) * j] = v;
    }
  return s;
}

// The vorticity component drawn in 3D: the one asked for, else the image's normal.
int component_of(const VorticityOptions& o) {
  return o.component ? axis_of(*o.component) : o.project ? axis_of(*o.project) : o.plane ? o.plane->axis : 2;
}

std::string label_of(const VorticityOptions& o, int dimension) {
  if (o.quantity == "q") return std::string(o.project ? "max Q" : "Q") + " (1/s^2)";
  const int c = dimension == 3 ? component_of(o) : 2;
  return std::string(o.project ? "max |omega_" : "omega_") + axis_name(c) + (o.project ? "|" : "") + " (1/s)";
}

cv::Mat lookup_table() {
  cv::Mat lut(256, 1, CV_8UC3);
  for (int k = 0; k < 256; ++k) {
    const auto rgb = diverging_colour(k / 255.0);
    lut.at<cv::Vec3b>(k) = {rgb[2], rgb[1], rgb[0]};  // OpenCV's order: B, G, R
  }
  return lut;
}

// The slice as an image of width x height, upwards, linear between samples.
cv::Mat resized(const Slice& s, int width, int height) {
  cv::Mat m(s.ny, s.nx, CV_64F);
  for (int j = 0; j < s.ny; ++j)
    for (int i = 0; i < s.nx; ++i) m.at<double>(s.ny - 1 - j, i) = s.values[i + static_cast<std::size_t>(s.nx) * j];
  cv::Mat out;
  cv::resize(m, out, cv::Size(width, height), 0, 0, cv::INTER_LINEAR);
  return out;
}

void text(cv::Mat& image, const std::string& s, int x, int y, double scale = 0.5) {
  cv::putText(image, s, {x, y}, cv::FONT_HERSHEY_SIMPLEX, scale, {0, 0, 0}, 1, cv::LINE_AA);
}

// GIF frames: a 256-colour palette of the colour map (240 entries) and greys (16, for the text,
// outline and background), each pixel its nearest entry.
class GifWriter {
 public:
  explicit GifWriter(const fs::path& file) : file_(file) {
    for (int k = 0; k < 240; ++k) palette_.push_back(diverging_colour(k / 239.0));
    for (int k = 0; k < 16; ++k) palette_.push_back({static_cast<unsigned char>(17 * k), static_cast<unsigned char>(17 * k),
                                                     static_cast<unsigned char>(17 * k)});
  }
  void add(cv::Mat bgr) { frames_.push_back(std::move(bgr)); }  // each frame a fresh image
  void write() {
    if (frames_.empty()) return;
    int error = 0;
    const fs::path tmp = file_.string() + ".tmp";  // renamed when whole: a stopped fishpost leaves no torn GIF
    GifFileType* gif = EGifOpenFileName(tmp.c_str(), false, &error);
    if (!gif) throw Failure("cannot write " + file_.string() + ": " + GifErrorString(error));
    EGifSetGifVersion(gif, true);  // GIF89a: the animation's extensions
    GifColorType colours[256];
    for (int k = 0; k < 256; ++k) colours[k] = {palette_[k][0], palette_[k][1], palette_[k][2]};
    ColorMapObject* map = GifMakeMapObject(256, colours);
    const int w = frames_.front().cols, h = frames_.front().rows;
    bool ok = EGifPutScreenDesc(gif, w, h, 8, 0, map) == GIF_OK;
    // Loop forever (the NETSCAPE2.0 application extension).
    const unsigned char loop[] = {1, 0, 0};
    ok = ok && EGifPutExtensionLeader(gif, APPLICATION_EXT_FUNC_CODE) == GIF_OK &&
         EGifPutExtensionBlock(gif, 11, "NETSCAPE2.0") == GIF_OK && EGifPutExtensionBlock(gif, 3, loop) == GIF_OK &&
         EGifPutExtensionTrailer(gif) == GIF_OK;
    std::vector<GifPixelType> row(w);
    for (const cv::Mat& frame : frames_) {
      GraphicsControlBlock gcb{DISPOSAL_UNSPECIFIED, false, 10, NO_TRANSPARENT_COLOR};  // 0.1 s a frame
      GifByteType ext[4];
      EGifGCBToExtension(&gcb, ext);
      ok = ok && EGifPutExtension(gif, GRAPHICS_EXT_FUNC_CODE, 4, ext) == GIF_OK &&
           EGifPutImageDesc(gif, 0, 0, w, h, false, nullptr) == GIF_OK;
      for (int y = 0; y < h && ok; ++y) {
        for (int x = 0; x < w; ++x) {
          const cv::Vec3b p = frame.cols == w && frame.rows == h ? frame.at<cv::Vec3b>(y, x) : cv::Vec3b(255, 255, 255);
          row[x] = nearest(p[2], p[1], p[0]);
        }
        ok = EGifPutLine(gif, row.data(), w) == GIF_OK;
      }
    }
    GifFreeMapObject(map);
    const int closed = EGifCloseFile(gif, &error);
    if (!ok || closed != GIF_OK) {
      std::error_code ignored;
      fs::remove(tmp, ignored);
      throw Failure("cannot write " + file_.string());
    }
    fs::rename(tmp, file_);
  }

 private:
  GifPixelType nearest(int r, int g, int b) {
    const int key = (r >> 3) << 10 | (g >> 3) << 5 | (b >> 3);
    if (cache_.empty()) cache_.assign(1 << 15, -1);
    if (cache_[key] < 0) {
      int best = 0;
      long best_d = 1L << 40;
      for (int k = 0; k < 256; ++k) {
        const long dr = r - palette_[k][0], dg = g - palette_[k][1], db = b - palette_[k][2];
        const long d = dr * dr + dg * dg + db * db;
        if (d < best_d) best_d = d, best = k;
      }
      cache_[key] = best;
    }
    return static_cast<GifPixelType>(cache_[key]);
  }
  fs::path file_;
  std::vector<std::array<unsigned char, 3>> palette_;
  std::vector<int> cache_;
  std::vector<cv::Mat> frames_;
};

}  // namespace

std::array<double, 2> parse_range(const std::string& t) {
  double lo = 0, hi = 0;
  char comma = 0, extra = 0;
  if (std::sscanf(t.c_str(), "%lf %c %lf %c", &lo, &comma, &hi, &extra) != 3 || comma != ',' || !(lo < hi))
    bad_option("--range", "expected LO,HI with LO < HI (e.g. -5,5), got '" + t + "'");
  return {lo, hi};
}

Plane parse_plane(const std::string& t) {
  Plane p;
  char axis = 0, equals = 0, extra = 0;
  if (std::sscanf(t.c_str(), " %c %c %lf %c", &axis, &equals, &p.value, &extra) != 3 || equals != '=' ||
      (axis != 'x' && axis != 'y' && axis != 'z'))
    bad_option("--plane", "expected AXIS=VALUE with AXIS x, y or z (e.g. z=0), got '" + t + "'");
  p.axis = axis - 'x';
  return p;
}

std::array<unsigned char, 3> diverging_colour(double s) {
  // Blue (0.13, 0.40, 0.67), white, red (0.70, 0.09, 0.17): ColorBrewer RdBu's ends.
  static const double blue[3] = {33, 102, 172}, red[3] = {178, 24, 43};
  s = std::clamp(s, 0.0, 1.0);
  const double* end = s < 0.5 ? blue : red;
  const double w = s < 0.5 ? (0.5 - s) * 2 : (s - 0.5) * 2;  // 0 at white, 1 at the end
  std::array<unsigned char, 3> out;
  for (int c = 0; c < 3; ++c) out[c] = static_cast<unsigned char>(std::lround(255 + w * (end[c] - 255)));
  return out;
}

Slice quantity_slice(const ImageData& data, const VorticityOptions& o, const fs::path& file) {
  const auto velocity = data.find("velocity");
  const auto need_velocity = [&](const std::string& what) -> const Field& {
    if (velocity == data.end())
      throw cases::InputError({file.string(), 0, 0}, "",
                              "no '" + what + "' or 'velocity' array to draw (arrays: " + names_of(data) + ")");
    return velocity->second;
  };
  if (o.quantity == "q") {
    const auto it = data.count("q_criterion") ? data.find("q_criterion") : data.find("Q");
    const Field q = it != data.end() ? it->second : q_criterion(need_velocity("q_criterion"));
    return slice_of(q, 0, o, false);
  }
  const auto it = data.find("vorticity");
  const Field w = it != data.end() ? it->second : vorticity(need_velocity("vorticity"));
  int c = 0;
  if (w.components == 3) {
    c = 2;
    if (w.dimension() == 3) c = component_of(o);
  }
  return slice_of(w, c, o, true);
}

Slice mask_slice(const ImageData& data, const VorticityOptions& o) {
  const auto it = data.find("mask");
  if (it == data.end()) return {};
  return slice_of(it->second, 0, o, false);
}

namespace {

// The frame as an image (B, G, R): what draw_frame writes, and what the GIF is made of.
cv::Mat compose(const Slice& value, const Slice& mask, const std::array<double, 2>& range, const Picture& picture,
                int width) {
  using L = FrameLayout;
  const double aspect = (value.ny * value.dy) / (value.nx * value.dx);
  // 16 to 16384 pixels tall (20 times the default width of 800): the
  // rounding in double first, so that no aspect overflows the int.
  const int height = static_cast<int>(std::lround(std::clamp(width * aspect, 16.0, 16384.0)));
  const int bar_height = std::max(100, height);
  cv::Mat canvas(L::top + std::max(height, bar_height) + L::bottom, L::left + width + L::right, CV_8UC3,
                 cv::Scalar(255, 255, 255));

  // The field, colour-mapped.
  const cv::Mat v = resized(value, width, height);
  cv::Mat index(height, width, CV_8U);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const double s = std::clamp((v.at<double>(y, x) - range[0]) / (range[1] - range[0]), 0.0, 1.0);
      index.at<unsigned char>(y, x) = static_cast<unsigned char>(std::lround(255 * s));
    }
  cv::Mat coloured;
  cv::applyColorMap(index, coloured, lookup_table());
  coloured.copyTo(canvas(cv::Rect(L::left, L::top, width, height)));

  // The body outline: the mask's 1/2 contour.
  if (mask.nx == value.nx && mask.ny == value.ny && !mask.values.empty()) {
    const cv::Mat m = resized(mask, width, height);
    cv::Mat inside;
    cv::threshold(m, inside, 0.5, 255, cv::THRESH_BINARY);
    inside.convertTo(inside, CV_8U);
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(inside, contours, cv::RETR_LIST, cv::CHAIN_APPROX_NONE, {L::left, L::top});
    cv::drawContours(canvas, contours, -1, {0, 0, 0}, 2, cv::LINE_AA);
  }
  cv::rectangle(canvas, {L::left - 1, L::top - 1}, {L::left + width, L::top + height}, {0, 0, 0}, 1);

  // The colour bar: the range's top at the top.
  const int bx = L::left + width + L::bar_gap;
  for (int y = 0; y < bar_height; ++y) {
    const auto rgb = diverging_colour(1 - static_cast<double>(y) / (bar_height - 1));
    cv::line(canvas, {bx, L::top + y}, {bx + L::bar_width - 1, L::top + y}, {double(rgb[2]), double(rgb[1]), double(rgb[0])});
  }
  cv::rectangle(canvas, {bx - 1, L::top - 1}, {bx + L::bar_width, L::top + bar_height}, {0, 0, 0}, 1);
  const auto tick = [&](double value_at, int y) {
    cv::line(canvas, {bx + L::bar_width, y}, {bx + L::bar_width + 4, y}, {0, 0, 0});
    text(canvas, short_number(value_at), bx + L::bar_width + 7, y + 5, 0.45);
  };
  tick(range[1], L::top);
  tick(range[0], L::top + bar_height - 1);
  if (range[0] < 0 && range[1] > 0)
    tick(0, L::top + static_cast<int>(std::lround((bar_height - 1) * range[1] / (range[1] - range[0]))));
  text(canvas, picture.label, std::max(bx - 40, L::left + width - 60), L::top - 12, 0.45);

  // The time stamp.
  std::string stamp = "t = " + short_number(picture.time) + " s";
  if (picture.period) stamp += " (" + short_number(picture.time / *picture.period) + " T)";
  text(canvas, stamp, L::left, 30, 0.6);
  return canvas;
}

// Through a temporary renamed when whole (imwrite takes the format from the name's end), so that
// a stopped fishpost leaves no torn frame.
void write_png(const cv::Mat& image, const fs::path& png) {
  const fs::path tmp = png.string() + ".tmp.png";
  if (!cv::imwrite(tmp.string(), image)) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw Failure("cannot write " + png.string());
  }
  fs::rename(tmp, png);
}

}  // namespace

void draw_frame(const Slice& value, const Slice& mask, const std::array<double, 2>& range, const Picture& picture,
                int width, const fs::path& png) {
  write_png(compose(value, mask, range, picture, width), png);
}

VorticityResult render_vorticity(const fs::path& run, std::optional<double> period, const VorticityOptions& o,
                                 const std::function<void(const std::string&)>& progress) {
  if (o.plane && o.project) bad_option("--project", "a projection has no plane: --plane or --project, not both");
  const fs::path pvd = run / run_files::fields_pvd;
  std::vector<Frame> frames;  // the images; a drawn one is numbered by its place among them
  const std::vector<Frame> all = read_collection(pvd);
  for (const Frame& f : all)
    if (f.file.extension() == ".vti") frames.push_back(f);
  if (frames.empty())
    throw cases::InputError({run.string(), 0, 0}, "",
                            all.empty() ? "the run has no fields (fields.pvd is absent or empty: run with "
                                          "output.fields_every > 0 on a backend that writes fields)"
                                        : "the run's fields.pvd lists no .vti images (" + std::to_string(all.size()) +
                                              " other files: its backend writes no grid fields; the ib backend does)");
  // Frames to draw, their slices, the range over all of them.
  std::vector<std::pair<std::size_t, Frame>> chosen;
  for (std::size_t k = 0; k < frames.size(); k += o.every) chosen.push_back({k, frames[k]});
  std::vector<Slice> values, masks;
  double largest = 0;
  int dimension = 2;
  for (const auto& [index, frame] : chosen) {
    const ImageData data = read_vti(frame.file);
    if (!data.empty()) dimension = data.begin()->second.dimension();
    if (dimension == 2 && (o.plane || o.project)) bad_option(o.plane ? "--plane" : "--project", "the fields are 2D");
    if (dimension == 2 && o.component && *o.component != "z") bad_option("--component", "2D fields have omega_z only");
    values.push_back(quantity_slice(data, o, frame.file));
    masks.push_back(mask_slice(data, o));
    for (double v : values.back().values) largest = std::max(largest, std::abs(v));
  }
  VorticityResult result;
  result.range = o.range ? *o.range : std::array<double, 2>{-largest, largest};
  result.all_zero = largest == 0;
  if (!(result.range[1] > result.range[0])) result.range = {-1, 1};  // a field of zeros
  const fs::path dir = run / run_files::post / "vorticity";
  fs::create_directories(dir);
  const std::string stem = o.quantity == "q" ? "q" : "vorticity";
  std::optional<GifWriter> gif;
  if (o.gif) gif.emplace(dir / (stem + ".gif"));
  for (std::size_t k = 0; k < chosen.size(); ++k) {
    char name[64];
    std::snprintf(name, sizeof name, "%s_%06zu.png", stem.c_str(), chosen[k].first);
    const fs::path png = dir / name;
    const cv::Mat image = compose(values[k], masks[k], result.range, {chosen[k].second.time, period, label_of(o, dimension)}, o.width);
    write_png(image, png);
    result.images.push_back(png);
    if (gif) gif->add(image);
    if (progress && (k + 1) % 50 == 0) progress("drew " + std::to_string(k + 1) + " of " + std::to_string(chosen.size()));
  }
  if (gif) gif->write();
  return result;
}

}  // namespace fish::post
