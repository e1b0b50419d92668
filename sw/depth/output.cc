#include "sw/depth/output.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "sw/io/output_file.h"

namespace kpa::depth {
namespace {

std::string Num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

// Depth range of the colour map: 2nd to 98th percentile of the depths.
void DepthRange(const Result& r, double* lo, double* hi) {
  std::vector<double> z;
  for (const Point& p : r.points) z.push_back(p.X.z());
  if (z.empty()) {
    *lo = 0;
    *hi = 1;
    return;
  }
  std::sort(z.begin(), z.end());
  *lo = z[size_t(0.02 * (z.size() - 1))];
  *hi = z[size_t(0.98 * (z.size() - 1))];
  if (!(*hi > *lo)) *hi = *lo + 1e-3;
}

cv::Vec3b Colour(double z, double lo, double hi) {
  const double a = std::min(1.0, std::max(0.0, (z - lo) / (hi - lo)));
  cv::Mat one(1, 1, CV_8UC1, cv::Scalar(int(a * 255 + 0.5))), c;
  cv::applyColorMap(one, c, cv::COLORMAP_TURBO);
  return c.at<cv::Vec3b>(0, 0);
}

}  // namespace

std::string CsvText(const Result& r) {
  std::ostringstream f;
  f << "u1,v1,u2,v2,X,Y,Z,reprojection_px\n";
  for (const Point& p : r.points)
    f << Num(p.x1.x) << ',' << Num(p.x1.y) << ',' << Num(p.x2.x) << ',' << Num(p.x2.y) << ','
      << Num(p.X.x()) << ',' << Num(p.X.y()) << ',' << Num(p.X.z()) << ',' << Num(p.reprojection)
      << '\n';
  return f.str();
}

std::string PlyText(const Result& r) {
  std::ostringstream f;
  double lo, hi;
  DepthRange(r, &lo, &hi);
  f << "ply\nformat ascii 1.0\ncomment kpaccel depth: metres, camera-1 frame (x right, y down, "
       "z forward)\nelement vertex "
    << r.points.size()
    << "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\n"
       "property uchar green\nproperty uchar blue\nend_header\n";
  for (const Point& p : r.points) {
    const cv::Vec3b c = Colour(p.X.z(), lo, hi);  // BGR
    f << Num(p.X.x()) << ' ' << Num(p.X.y()) << ' ' << Num(p.X.z()) << ' ' << int(c[2]) << ' '
      << int(c[1]) << ' ' << int(c[0]) << '\n';
  }
  return f.str();
}

void WriteCsv(const std::string& path, const Result& r) {
  io::WriteOutputFile(path, CsvText(r));
}

void WritePly(const std::string& path, const Result& r) {
  io::WriteOutputFile(path, PlyText(r));
}

std::string EncodePng(const std::string& path, const cv::Mat& image) {
  std::vector<uchar> png;
  bool ok = false;
  try {
    ok = cv::imencode(".png", image, png);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path + ": cannot write (PNG encoding failed: " + e.what() + ")");
  }
  if (!ok) throw std::runtime_error(path + ": cannot write (PNG encoding failed)");
  return std::string(png.begin(), png.end());
}

cv::Mat RenderDepthOverlay(const cv::Mat& frame2, const Result& r) {
  cv::Mat base;
  if (frame2.channels() == 1)
    cv::cvtColor(frame2, base, cv::COLOR_GRAY2BGR);
  else
    base = frame2.clone();
  const int bar_w = 70;
  cv::Mat out(base.rows, base.cols + bar_w, CV_8UC3, cv::Scalar(255, 255, 255));
  base.copyTo(out(cv::Rect(0, 0, base.cols, base.rows)));
  double lo, hi;
  DepthRange(r, &lo, &hi);
  const int rad = std::max(2, base.cols / 300);
  for (const Point& p : r.points) {
    const cv::Vec3b c = Colour(p.X.z(), lo, hi);
    const cv::Point at(int(std::lround(p.x2.x)), int(std::lround(p.x2.y)));
    cv::circle(out, at, rad + 1, cv::Scalar(0, 0, 0), cv::FILLED, cv::LINE_AA);
    cv::circle(out, at, rad, cv::Scalar(c[0], c[1], c[2]), cv::FILLED, cv::LINE_AA);
  }
  if (r.points.empty()) {
    cv::putText(out, std::string("no points: ") + StatusName(r.status), {10, 24},
                cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 255), 2, cv::LINE_AA);
    return out;
  }
  // Colour bar: near (top) to far (bottom), labelled in metres.
  const int top = 20, bottom = base.rows - 20, x0 = base.cols + 8;
  for (int y = top; y <= bottom; ++y) {
    const double z = lo + (hi - lo) * (y - top) / std::max(1, bottom - top);
    const cv::Vec3b c = Colour(z, lo, hi);
    cv::line(out, {x0, y}, {x0 + 16, y}, cv::Scalar(c[0], c[1], c[2]));
  }
  for (int k = 0; k <= 4; ++k) {
    const int y = top + (bottom - top) * k / 4;
    const double z = lo + (hi - lo) * k / 4;
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", z);
    cv::putText(out, buf, {x0 + 19, y + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.35, cv::Scalar(0, 0, 0), 1,
                cv::LINE_AA);
  }
  cv::putText(out, "m", {x0 + 2, top - 6}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  return out;
}

std::string SummaryJson(const Result& r, const std::string& backend) {
  auto esc = [](const std::string& s) {
    std::string o;
    for (char c : s) {
      if (c == '"' || c == '\\') o += '\\';
      o += c;
    }
    return o;
  };
  std::ostringstream j;
  const Counts& c = r.counts;
  j << "{\n  \"status\": \"" << StatusName(r.status)
    << "\",\n  \"exit_code\": " << ExitCode(r.status) << ",\n  \"message\": \"" << esc(r.message)
    << "\",\n";
  j << "  \"backend\": \"" << esc(backend) << "\",\n  \"method\": \"" << ToString(r.method)
    << "\",\n  \"triangulation\": \"" << geometry::ToString(r.triangulation) << "\",\n";
  j << "  \"counts\": {\"keypoints1\": " << c.keypoints1 << ", \"keypoints2\": " << c.keypoints2
    << ", \"matches\": " << c.matches << ", \"refined\": " << c.refined
    << ", \"pose_inliers\": " << c.pose_inliers << ", \"in_front\": " << c.in_front
    << ", \"dropped_behind\": " << c.dropped_behind
    << ", \"dropped_reprojection\": " << c.dropped_reprojection
    << ", \"dropped_parallax\": " << c.dropped_parallax << ", \"points\": " << c.points << "},\n";
  j << "  \"match\": {\"queries\": " << r.match_report.queries
    << ", \"after_ratio\": " << r.match_report.after_ratio
    << ", \"after_distance\": " << r.match_report.after_distance
    << ", \"after_cross_check\": " << r.match_report.after_cross_check
    << ", \"after_one_to_one\": " << r.match_report.after_one_to_one << "},\n";
  j << "  \"subpixel\": {\"pairs\": " << r.subpixel_report.pairs
    << ", \"failed\": " << r.subpixel_report.failed
    << ", \"moved_far\": " << r.subpixel_report.moved_far
    << ", \"forward_backward_failed\": " << r.subpixel_report.fb_failed
    << ", \"kept\": " << r.subpixel_report.kept
    << ", \"fell_back\": " << r.subpixel_report.fell_back
    << ", \"dropped\": " << r.subpixel_report.dropped << "},\n";
  j << "  \"R\": [";
  for (int i = 0; i < 3; ++i) {
    j << (i ? ", " : "") << "[";
    for (int k = 0; k < 3; ++k) j << (k ? ", " : "") << Num(r.pose.R(i, k));
    j << "]";
  }
  j << "],\n  \"t_m\": [" << Num(r.pose.t.x()) << ", " << Num(r.pose.t.y()) << ", "
    << Num(r.pose.t.z()) << "],\n";
  j << "  \"scale_m\": " << Num(r.scale) << ",\n  \"rotation_deg\": " << Num(r.rotation_deg)
    << ",\n  \"median_depth_m\": " << Num(r.median_depth)
    << ",\n  \"median_disparity_px\": " << Num(r.median_disparity)
    << ",\n  \"median_parallax_deg\": " << Num(r.median_parallax_deg) << ",\n  \"ms\": {";
  for (size_t i = 0; i < r.ms.size(); ++i)
    j << (i ? ", " : "") << "\"" << r.ms[i].first << "\": " << Num(r.ms[i].second);
  j << "}\n}\n";
  return j.str();
}

void AddOutputs(io::OutputSet* set, const std::string& dir, const cv::Mat& frame2, const Result& r,
                const std::string& backend) {
  set->CreateFolder(dir);
  set->Put(dir + "/points.csv", CsvText(r));
  set->Put(dir + "/points.ply", PlyText(r));
  const std::string png = dir + "/depth.png";
  set->Put(png, EncodePng(png, RenderDepthOverlay(frame2, r)));
  set->Put(dir + "/summary.json", SummaryJson(r, backend));
}

void WriteOutputs(const std::string& dir, const cv::Mat& frame2, const Result& r,
                  const std::string& backend) {
  io::OutputSet set;
  AddOutputs(&set, dir, frame2, r, backend);
  set.Commit();
}

}  // namespace kpa::depth
