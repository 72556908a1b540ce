#include "preview.hpp"

#include <algorithm>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace fish::apps {

namespace {

struct View {
  const char* title;
  int u, v;  // earth axes shown right and up
  int depth; // the axis looking at the viewer (for drawing order)
};

const cv::Scalar palette[] = {{180, 119, 31}, {14, 127, 255}, {44, 160, 44}, {40, 39, 214}, {189, 103, 148},
                              {75, 86, 140},  {194, 119, 227}, {127, 127, 127}, {34, 189, 188}, {207, 190, 23}};

}  // namespace

void write_preview(const std::vector<PlacedMesh>& bodies, int dimension, const std::filesystem::path& file) {
  const std::vector<View> views = dimension == 2 ? std::vector<View>{{"top (x right, y up)", 0, 1, 2}}
                                                 : std::vector<View>{{"top (x right, y up)", 0, 1, 2},
                                                                     {"side (x right, z up)", 0, 2, 1},
                                                                     {"front (y right, z up)", 1, 2, 0}};
  geometry::Point lo = geometry::Point::Constant(1e300), hi = geometry::Point::Constant(-1e300);
  for (const auto& b : bodies)
    for (const auto& p : b.mesh.vertices) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  if (bodies.empty() || !(hi.x() >= lo.x())) throw std::runtime_error("preview: no geometry to draw");
  const double extent = std::max((hi - lo).maxCoeff(), 1e-12);
  const int panel = 420, margin = 30, title_h = 24;
  cv::Mat image(panel + title_h, static_cast<int>(views.size()) * panel, CV_8UC3, cv::Scalar(255, 255, 255));
  const double scale = (panel - 2.0 * margin) / extent;
  for (std::size_t vi = 0; vi < views.size(); ++vi) {
    const View& view = views[vi];
    const int x0 = static_cast<int>(vi) * panel;
    const geometry::Point mid = 0.5 * (lo + hi);
    auto to_pixel = [&](const geometry::Point& p) {
      return cv::Point(static_cast<int>(x0 + panel / 2 + scale * (p[view.u] - mid[view.u])),
                       static_cast<int>(title_h + panel / 2 - scale * (p[view.v] - mid[view.v])));
    };
    cv::rectangle(image, {x0, title_h}, {x0 + panel - 1, title_h + panel - 1}, cv::Scalar(200, 200, 200));
    cv::putText(image, view.title, {x0 + 8, 17}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    for (std::size_t bi = 0; bi < bodies.size(); ++bi) {
      const geometry::Mesh& m = bodies[bi].mesh;
      const cv::Scalar colour = palette[bi % std::size(palette)];
      if (m.dimension == 2) {
        std::vector<cv::Point> poly;
        for (const auto& p : m.vertices) poly.push_back(to_pixel(p));
        cv::fillPoly(image, std::vector<std::vector<cv::Point>>{poly}, colour * 0.5 + cv::Scalar(127, 127, 127), cv::LINE_AA);
        cv::polylines(image, poly, true, colour, 1, cv::LINE_AA);
      } else {
        // Faces back to front along the view axis, shaded by how much they face the viewer.
        std::vector<std::pair<double, std::size_t>> order;
        for (std::size_t f = 0; f < m.triangles.size(); ++f) {
          const auto& t = m.triangles[f];
          order.push_back({m.vertices[t[0]][view.depth] + m.vertices[t[1]][view.depth] + m.vertices[t[2]][view.depth], f});
        }
        std::sort(order.begin(), order.end());
        for (const auto& [key, f] : order) {
          const auto& t = m.triangles[f];
          const geometry::Point n = (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]);
          const double facing = n.norm() > 0 ? std::abs(n[view.depth]) / n.norm() : 0;
          const double light = 0.45 + 0.55 * facing;
          std::vector<cv::Point> tri{to_pixel(m.vertices[t[0]]), to_pixel(m.vertices[t[1]]), to_pixel(m.vertices[t[2]])};
          cv::fillConvexPoly(image, tri, colour * light + cv::Scalar(255, 255, 255) * (1 - light) * 0.6, cv::LINE_AA);
        }
      }
    }
    // Labels last, at each body's centre, with a white halo; moved down past labels already drawn.
    std::vector<cv::Rect> placed;
    for (const auto& b : bodies) {
      geometry::Point c = geometry::Point::Zero();
      for (const auto& p : b.mesh.vertices) c += p;
      c /= static_cast<double>(std::max<std::size_t>(1, b.mesh.vertices.size()));
      cv::Point at = to_pixel(c) + cv::Point(4, -4);
      int baseline = 0;
      const cv::Size size = cv::getTextSize(b.name, cv::FONT_HERSHEY_SIMPLEX, 0.45, 1, &baseline);
      for (bool clash = true; clash;) {
        const cv::Rect box(at.x, at.y - size.height, size.width, size.height + baseline);
        clash = false;
        for (const cv::Rect& r : placed) clash = clash || (box & r).area() > 0;
        if (clash) at.y += size.height + 4;
        else placed.push_back(box);
      }
      cv::putText(image, b.name, at, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(255, 255, 255), 3, cv::LINE_AA);
      cv::putText(image, b.name, at, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    }
  }
  // Scale bar: a round length near a fifth of the extent.
  const double bar = std::pow(10.0, std::floor(std::log10(extent / 5)));
  const int y = title_h + panel - 12;
  cv::line(image, {10, y}, {10 + static_cast<int>(bar * scale), y}, cv::Scalar(0, 0, 0), 2);
  char text[64];
  std::snprintf(text, sizeof text, "%g m", bar);
  cv::putText(image, text, {14 + static_cast<int>(bar * scale), y + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  const std::filesystem::path tmp = file.string() + ".tmp.png";
  if (!cv::imwrite(tmp.string(), image)) throw std::runtime_error("cannot write " + file.string());
  std::filesystem::rename(tmp, file);
}

}  // namespace fish::apps
