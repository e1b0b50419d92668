// kpaccel depth: two frames of one moving camera (or every consecutive pair of a video) ->
// metric depth of the matched keypoints (sw/depth).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <opencv2/imgproc.hpp>

#include "golden/constants.h"
#include "sw/calib/calib.h"
#include "sw/cli/args.h"
#include "sw/cli/commands.h"
#include "sw/cli/detect_options.h"
#include "sw/cli/progress.h"
#include "sw/depth/depth.h"
#include "sw/depth/output.h"
#include "sw/driver/backend.h"
#include "sw/io/frame_source.h"
#include "sw/io/image.h"
#include "sw/io/output_file.h"

namespace kpa::cli {
namespace {

CommandSpec DepthSpec() {
  const depth::Options d;
  CommandSpec spec;
  spec.name = "depth";
  spec.positional = "FRAME1 FRAME2";
  spec.min_positional = 0;
  spec.max_positional = 2;
  spec.description =
      "Metric depth of the keypoints matched between two frames of one moving camera.\n"
      "Keypoints and descriptors come from the backend; matching is brute-force Hamming with\n"
      "cross-check and one-to-one pairs; each pair is refined to sub-pixel by patch alignment\n"
      "(pyramidal Lucas-Kanade, forward-backward checked); points are undistorted with the\n"
      "calibration; the relative pose is estimated in RANSAC (5-point essential matrix, or the\n"
      "normalized 8-point fundamental matrix then E = K^T F K), chosen by cheirality and\n"
      "refined on the inliers, or given (--pose); points are triangulated (optimal:\n"
      "Hartley-Sturm, or linear), those behind a camera, with reprojection error above " +
      std::to_string(d.max_reprojection).substr(0, 3) +
      " px or\n"
      "parallax below " +
      std::to_string(d.min_parallax_deg).substr(0, 4) +
      " deg are dropped and counted; the translation is scaled to the baseline.\n"
      "Writes DIR/points.csv (u1,v1,u2,v2,X,Y,Z,reprojection_px: pixels as measured, metres in\n"
      "camera 1, x right, y down, z forward), DIR/points.ply, DIR/depth.png (frame 2, points\n"
      "coloured by depth, colour bar in metres) and DIR/summary.json (status, counts at each\n"
      "stage, R, t, scale, medians, milliseconds per stage).\n"
      "With --video FILE instead of two frames: the pairs of frames --stride N apart (frames\n"
      "0 and N, N and 2N, ...; consecutive frames by default, which rarely have parallax),\n"
      "one row a pair in DIR/pairs.csv, progress on stderr; with --points, each pair's points\n"
      "in DIR/points_F1_F2.csv (F1, F2 the frame numbers, six digits; the columns of\n"
      "points.csv) for the pairs that gave depth, written with pairs.csv. The camera file has the "
      "layout of OpenCV's\n"
      "calibration sample (image_width, image_height, camera_matrix, distortion_coefficients).\n"
      "With --pose and --baseline, t is rescaled to the baseline.\n"
      "With --fit on, frames larger than the accelerator's " +
      std::to_string(kMaxWidth) + "x" + std::to_string(kMaxHeight) +
      " (and a camera file for them)\n"
      "are scaled down to the largest size of their aspect ratio that fits (cv::resize,\n"
      "INTER_AREA), and the camera with them (fx, cx by the width's factor, fy, cy by the\n"
      "height's, about pixel centres); pixels in the outputs are those of the scaled frames.";
  spec.flags = {
      {"calib", "FILE.yml", "camera file as `kpaccel calibrate` writes it (required)"},
      {"baseline", "METERS", "how far the camera moved between the frames (or --pose/--poses)"},
      {"pose", "FILE.yml", "known relative pose: YAML R (3x3), t (3x1, m), X2 = R X1 + t"},
      {"video", "FILE", "a video instead of two frames: every consecutive pair"},
      {"camera", "N", "a camera (/dev/videoN, V4L2) instead of a video; until --frames or SIGINT"},
      {"frames", "N", "with --video or --camera: read at most N frames, 2..1000000"},
      {"stride", "N", "with --video: pair frames N apart, 1..10000 (default 1)"},
      {"points", "on|off", "with --video: each pair's points, DIR/points_F1_F2.csv (default off)"},
      {"poses", "FILE", "with --video: camera-to-world pose a frame, KITTI's 12 numbers a line"},
      {"method", "NAME", "relative pose: essential (5-point, default) or fundamental (8-point)"},
      {"triangulation", "NAME", "optimal (Hartley-Sturm, default) or linear (DLT)"},
      {"cross-check", "on|off", "keep a match only when it is mutual (default on)"},
      {"ratio", "R", "Lowe's ratio test: best < R * second best, 0 = off (default 0)"},
      {"max-distance", "BITS", "drop matches further than BITS, 0..256 (default 256 = off)"},
      {"one-to-one", "on|off", "one query a train keypoint, the closest (default on)"},
      {"subpixel", "on|strict|off",
       "sub-pixel refinement of the matches (default on: a pair whose alignment fails is\n"
       "dropped, unless too few align for the pose: then such pairs keep their keypoint\n"
       "positions; strict: always dropped)"},
      {"undistort", "WHAT", "keypoints (default: the matched points) or images (before detection)"},
      {"fit", "on|off",
       "scale frames over " + std::to_string(kMaxWidth) + "x" + std::to_string(kMaxHeight) +
           " down to fit, the camera with them (default off)"},
      {"out", "DIR", "output folder, created if missing (required)"},
  };
  const std::vector<Flag> detection = DetectionOptions{}.Flags();
  spec.flags.insert(spec.flags.end(), detection.begin(), detection.end());
  spec.footer =
      "Exit status: 0 depth written (status ok); 1 an input or output failed (unreadable frame\n"
      "or calibration: status bad_input / bad_calibration, frames of different sizes:\n"
      "size_mismatch); 2 a wrong command line; 3 the geometry gives no depth (zero_baseline,\n"
      "no_parallax, pure_rotation, too_few_matches, planar_degenerate); 4 depth written but\n"
      "flagged low_parallax. summary.json names the status and says what to do.\n"
      "Outputs: the four files are replaced together or not at all; a run that fails (1, 3)\n"
      "writes them only into a folder that holds none of them, never over earlier results.\n"
      "--video, --camera: 3 when no pair gave depth (pairs.csv then only into a folder without\n"
      "one);\n"
      "interrupted (SIGINT, SIGTERM), pairs.csv keeps the complete rows done so far.\n"
      "example: kpaccel depth a.png b.png --calib camera.yml --baseline 0.1 --out depth-ab";
  return spec;
}

geometry::Pose ReadPose(const std::string& path) {
  cv::FileStorage fs;
  try {
    fs.open(path, cv::FileStorage::READ);
  } catch (const cv::Exception&) {
    throw std::runtime_error("pose " + path + ": not a readable OpenCV YAML file");
  }
  if (!fs.isOpened()) throw std::runtime_error("pose " + path + ": cannot open");
  cv::Mat R, t;
  fs["R"] >> R;
  fs["t"] >> t;
  if (R.rows != 3 || R.cols != 3 || t.total() != 3)
    throw std::runtime_error("pose " + path + ": needs R (3x3) and t (3x1), X2 = R X1 + t");
  R.convertTo(R, CV_64F);
  t.convertTo(t, CV_64F);
  geometry::Pose p;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) p.R(r, c) = R.at<double>(r, c);
    p.t(r) = t.at<double>(r);
  }
  if (std::abs(p.R.determinant() - 1) > 1e-6 ||
      (p.R.transpose() * p.R - Eigen::Matrix3d::Identity()).norm() > 1e-6)
    throw std::runtime_error("pose " + path + ": R is not a rotation matrix");
  return p;
}

// KITTI pose lines: camera-to-world [R | t], 12 numbers, row-major.
std::vector<geometry::Pose> ReadPoseLines(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("poses " + path + ": cannot open");
  std::vector<geometry::Pose> out;
  std::string line;
  int n = 0;
  while (std::getline(f, line)) {
    ++n;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    double v[12];
    for (double& x : v)
      if (!(s >> x))
        throw std::runtime_error("poses " + path + ":" + std::to_string(n) +
                                 ": need 12 numbers (3x4 camera-to-world, row-major)");
    geometry::Pose p;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) p.R(r, c) = v[4 * r + c];
      p.t(r) = v[4 * r + 3];
    }
    out.push_back(p);
  }
  return out;
}

// Relative pose X2 = R X1 + t from the camera-to-world poses of two frames.
geometry::Pose Relative(const geometry::Pose& w1, const geometry::Pose& w2) {
  geometry::Pose p;
  p.R = w2.R.transpose() * w1.R;
  p.t = w2.R.transpose() * (w1.t - w2.t);
  return p;
}

struct Setup {
  depth::Options options;
  calib::Camera camera;       // of the frames as the pipeline sees them (after --fit)
  cv::Size fit_from, fit_to;  // --fit: frames of fit_from are scaled to fit_to (else empty)
  std::unique_ptr<driver::Backend> backend;
  Params params;
  bool undistort_images = false;
};

// --fit: the largest size of the aspect ratio of w x h within kMaxWidth x kMaxHeight (w x h
// itself when it fits).
cv::Size FittedSize(int w, int h) {
  if (w <= kMaxWidth && h <= kMaxHeight) return {w, h};
  const double f = std::min(double(kMaxWidth) / w, double(kMaxHeight) / h);
  return {std::min(kMaxWidth, int(std::lround(w * f))),
          std::min(kMaxHeight, int(std::lround(h * f)))};
}

cv::Mat Prepare(const cv::Mat& grey, const Setup& s) {
  cv::Mat g = grey;
  if (!s.fit_to.empty() && grey.size() == s.fit_from)
    cv::resize(grey, g, s.fit_to, 0, 0, cv::INTER_AREA);
  const bool camera_size = g.cols == s.camera.width && g.rows == s.camera.height;
  return s.undistort_images && camera_size ? calib::UndistortImage(g, s.camera) : g;
}

depth::Result RunPair(const cv::Mat& a, const cv::Mat& b, const Setup& s) {
  depth::Options o = s.options;
  calib::Camera cam = s.camera;
  if (s.undistort_images) cam.distortion = cv::Mat();
  if (a.size() != b.size() || a.cols != cam.width || a.rows != cam.height) {
    // Let the pipeline name the status without running the detector on a wrong frame.
    return depth::EstimateDepth(a, b, {}, {}, cam, o);
  }
  const driver::Detection d1 = s.backend->Detect(a, s.params);
  const driver::Detection d2 = s.backend->Detect(b, s.params);
  depth::Result r =
      depth::EstimateDepth(a, b, match::FeaturesFromKeypoints(d1.keypoints, d1.descriptors),
                           match::FeaturesFromKeypoints(d2.keypoints, d2.descriptors), cam, o);
  return r;
}

depth::Result StatusOnly(depth::Status st, const std::string& msg) {
  depth::Result r;
  r.status = st;
  r.message = msg;
  return r;
}

// A run that gives depth (exit status 0 or 4) replaces the four files in `out` as one set. A run
// that fails never replaces earlier results: its files (the summary says why it failed) are
// written only into a folder that holds none of them. Returns whether they were written.
bool WriteResult(const std::string& out, const cv::Mat& frame2, const depth::Result& r,
                 const std::string& backend) {
  io::OutputSet set;
  depth::AddOutputs(&set, out, frame2, r, backend);
  const int code = depth::ExitCode(r.status);
  if (code == 0 || code == 4) {
    set.Commit();
    return true;
  }
  return set.CommitIfNoneExists();
}

int Report(const depth::Result& r, const std::string& out, bool written) {
  std::printf("status %s: %s\n", depth::StatusName(r.status), r.message.c_str());
  if (!r.points.empty() || r.status == depth::Status::kOk)
    std::printf(
        "R rotation %.3f deg, t = (%.4f, %.4f, %.4f) m, median depth %.3f m, "
        "median parallax %.3f deg\n",
        r.rotation_deg, r.pose.t.x(), r.pose.t.y(), r.pose.t.z(), r.median_depth,
        r.median_parallax_deg);
  std::printf(
      "counts: %d/%d keypoints, %d matches, %d refined, %d pose inliers, %d points "
      "(dropped: %d behind, %d reprojection, %d parallax)\n",
      r.counts.keypoints1, r.counts.keypoints2, r.counts.matches, r.subpixel_report.kept,
      r.counts.pose_inliers, r.counts.points, r.counts.dropped_behind,
      r.counts.dropped_reprojection, r.counts.dropped_parallax);
  const match::SubpixelReport& sp = r.subpixel_report;
  if (sp.fell_back > 0 || sp.dropped > 0)
    std::printf(
        "sub-pixel: %d of %d pairs not aligned (%d lost by the tracker, %d moved over the "
        "limit, %d failed forward-backward): %s\n",
        sp.fell_back + sp.dropped, sp.pairs, sp.failed, sp.moved_far, sp.fb_failed,
        sp.dropped > 0 ? "dropped"
                       : "too few aligned, so kept at their keypoint positions (--subpixel "
                         "strict drops them)");
  if (written)
    std::printf("wrote %s/{points.csv, points.ply, depth.png, summary.json}\n", out.c_str());
  else
    std::printf("nothing written: %s holds the results of an earlier run, left as they were\n",
                out.c_str());
  if (r.status != depth::Status::kOk && r.status != depth::Status::kLowParallax)
    std::fprintf(stderr, "kpaccel depth: %s: %s%s\n", depth::StatusName(r.status),
                 r.message.c_str(), written ? "" : ("; " + out + " left as it was").c_str());
  return depth::ExitCode(r.status);
}

int RunVideo(const Args& args, Setup& s, const std::string& out) {
  // A video file (refused before OpenCV opens it when it is not a regular file: a named pipe
  // would block the open) or a camera, read by the same code.
  const std::unique_ptr<io::FrameSource> src =
      args.Has("camera") ? io::FrameSource::Camera(CameraFlag(args))
                         : io::FrameSource::Video(args.String("video", ""));
  const std::string path = src->name();
  std::vector<geometry::Pose> poses;
  if (args.Has("poses")) poses = ReadPoseLines(args.String("poses", ""));
  const int limit = args.Int("frames", 0);  // 0: no limit
  const int total = limit > 0 && (src->count() < 0 || src->count() > limit) ? limit
                                                                            : src->count();
  // pairs.csv grows a complete row a pair at a temporary name; it replaces the earlier file at
  // the end, or, on SIGINT or SIGTERM, with the rows done so far.
  io::OutputSet set;
  set.CreateFolder(out);
  io::OutputFile& csv = set.Add(out + "/pairs.csv");
  csv.Write(
      "frame1,frame2,status,points,median_depth_m,median_disparity_px,rotation_deg,tx_m,ty_m,"
      "tz_m,ms\n");
  const int stride = args.Int("stride", 1);
  const bool points = args.String("points", "off") == "on";
  cv::Mat prev, frame;
  int index = 0, pairs = 0, ok = 0, usable = 0;
  std::map<std::string, int> failed;  // status -> pairs
  auto more = [&]() { return (limit <= 0 || src->index() < limit) && src->Read(&frame); };
  Progress progress("pairs", total > stride ? (total - 1) / stride : 0, 0);
  if (more()) prev = Prepare(frame, s);
  while (more()) {
    ++index;
    if (index % stride != 0) continue;  // frames between the pairs are only read
    const cv::Mat cur = Prepare(frame, s);
    const int first = index - stride;
    if (!poses.empty()) {
      if (index >= int(poses.size()))
        throw std::runtime_error("poses: " + std::to_string(poses.size()) +
                                 " lines, the video has more frames");
      s.options.method = depth::Method::kKnownPose;
      s.options.known_pose = Relative(poses[first], poses[index]);
    }
    const depth::Result r = RunPair(prev, cur, s);
    double ms = 0;
    for (const auto& m : r.ms) ms += m.second;
    char buf[256];
    std::snprintf(buf, sizeof buf, "%d,%d,%s,%d,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.3f\n", first, index,
                  depth::StatusName(r.status), r.counts.points, r.median_depth, r.median_disparity,
                  r.rotation_deg, r.pose.t.x(), r.pose.t.y(), r.pose.t.z(), ms);
    ++pairs;
    ok += r.status == depth::Status::kOk;
    const int code = depth::ExitCode(r.status);
    if (code == 0 || code == 4) {
      ++usable;
      if (points) {
        char name[64];
        std::snprintf(name, sizeof name, "/points_%06d_%06d.csv", first, index);
        io::OutputFile& pf = set.Add(out + name);
        pf.Write(depth::CsvText(r));
        pf.Close();
        pf.KeepOnSignal();
      }
    } else {
      ++failed[depth::StatusName(r.status)];
    }
    csv.Write(buf);
    csv.KeepOnSignal();
    progress.Update(pairs, std::to_string(ok) + " ok");
    prev = cur;
  }
  progress.Finish();
  if (pairs == 0)
    throw std::runtime_error("video " + path + ": fewer than " + std::to_string(stride + 1) +
                             " frames (one pair at --stride " + std::to_string(stride) + ")");
  if (usable == 0) {
    // A run without depth never replaces earlier results (see WriteResult).
    std::string why;
    for (const auto& [status, n] : failed)
      why += (why.empty() ? "" : ", ") + std::to_string(n) + " " + status;
    const bool written = set.CommitIfNoneExists();
    std::fprintf(
        stderr, "kpaccel depth: video %s: 0 of %d pairs gave depth (%s); %s/pairs.csv %s\n",
        path.c_str(), pairs, why.c_str(), out.c_str(), written ? "written" : "left as it was");
    return 3;
  }
  set.Commit();
  std::printf("%d pairs, %d with status ok; wrote %s/pairs.csv\n", pairs, ok, out.c_str());
  return 0;
}

}  // namespace

int RunDepth(const std::vector<std::string>& raw) {
  const CommandSpec spec = DepthSpec();
  const Args args(spec, raw);
  if (args.help()) {
    std::fputs(HelpText(spec).c_str(), stdout);
    return 0;
  }
  if (args.Has("video") && args.Has("camera"))
    throw UsageError("give either --video FILE or --camera N, not both");
  const bool video = args.Has("video") || args.Has("camera");
  if (video && !args.positional().empty())
    throw UsageError("give either FRAME1 FRAME2 or --video FILE (--camera N), not both");
  if (args.Has("frames") && !video) throw UsageError("--frames goes with --video or --camera");
  if (args.Has("frames") && (args.Int("frames", 0) < 2 || args.Int("frames", 0) > 1000000))
    throw UsageError("--frames must be 2..1000000, got " + args.String("frames", ""));
  CameraFlag(args);  // checked before anything is read
  if (!video && args.positional().size() != 2)
    throw UsageError("give two frames FRAME1 FRAME2 (or --video FILE)");
  if (args.Has("poses") && !video) throw UsageError("--poses goes with --video; use --pose");
  if ((args.Has("stride") || args.Has("points")) && !video)
    throw UsageError("--stride and --points go with --video");
  if (video) {
    const int stride = args.Int("stride", 1);
    if (stride < 1 || stride > 10000)
      throw UsageError("--stride must be 1..10000 frames, got " + args.String("stride", ""));
    const std::string p = args.String("points", "off");
    if (p != "on" && p != "off") throw UsageError("--points must be on or off, got '" + p + "'");
  }
  if (!args.Has("calib")) throw UsageError("--calib FILE.yml is required");
  if (!args.Has("out")) throw UsageError("--out DIR is required");
  if (!args.Has("baseline") && !args.Has("pose") && !args.Has("poses"))
    throw UsageError("--baseline METERS is required (or --pose FILE / --poses FILE)");

  Setup s;
  s.options.baseline = args.Double("baseline", 0);
  if (s.options.baseline < 0) throw UsageError("--baseline must be >= 0 metres");
  const std::string method = args.String("method", "essential");
  if (method == "essential")
    s.options.method = depth::Method::kEssential;
  else if (method == "fundamental")
    s.options.method = depth::Method::kFundamental;
  else
    throw UsageError("--method must be essential or fundamental, got '" + method + "'");
  if (!geometry::ParseTriangulation(args.String("triangulation", "optimal"),
                                    &s.options.triangulation))
    throw UsageError("--triangulation must be optimal or linear");
  auto on_off = [&](const std::string& flag) {
    const std::string v = args.String(flag, "on");
    if (v != "on" && v != "off")
      throw UsageError("--" + flag + " must be on or off, got '" + v + "'");
    return v == "on";
  };
  const std::string subpixel = args.String("subpixel", "on");
  if (subpixel != "on" && subpixel != "strict" && subpixel != "off")
    throw UsageError("--subpixel must be on, strict or off, got '" + subpixel + "'");
  s.options.subpixel.enabled = subpixel != "off";
  s.options.subpixel.fallback = subpixel == "on";  // strict: never
  s.options.match.cross_check = on_off("cross-check");
  s.options.match.one_to_one = on_off("one-to-one");
  s.options.match.ratio = args.Double("ratio", 0);
  s.options.match.max_distance = args.Int("max-distance", 256);
  const std::string mbad = s.options.match.Check();
  if (!mbad.empty()) throw UsageError(mbad);
  const std::string und = args.String("undistort", "keypoints");
  if (und != "keypoints" && und != "images")
    throw UsageError("--undistort must be keypoints or images");
  s.undistort_images = und == "images";
  s.params = DetectionOptions{}.ReadParams(args);
  if (args.Has("pose")) {
    s.options.method = depth::Method::kKnownPose;
    s.options.known_pose = ReadPose(args.String("pose", ""));
  }
  const std::string out = args.String("out", "");

  // The calibration: a failure is a status of its own (written to summary.json).
  const std::string fit = args.String("fit", "off");
  if (fit != "on" && fit != "off") throw UsageError("--fit must be on or off, got '" + fit + "'");
  s.backend = OpenBackend(args);
  const cv::Size frame_limit = fit == "on" ? cv::Size(io::kMaxImageWidth, io::kMaxImageHeight)
                                           : cv::Size(kMaxWidth, kMaxHeight);
  try {
    s.camera = calib::ReadCamera(args.String("calib", ""),
                                 cv::Size(io::kMaxImageWidth, io::kMaxImageHeight));
    const cv::Size fitted = FittedSize(s.camera.width, s.camera.height);
    if (fitted != cv::Size(s.camera.width, s.camera.height) && fit == "off")
      throw std::runtime_error("calibration " + args.String("calib", "") + ": for " +
                               std::to_string(s.camera.width) + "x" +
                               std::to_string(s.camera.height) + " frames, larger than " +
                               std::to_string(kMaxWidth) + "x" + std::to_string(kMaxHeight) +
                               " (--fit on scales larger frames down, the camera with them)");
    if (fitted != cv::Size(s.camera.width, s.camera.height)) {
      s.fit_from = cv::Size(s.camera.width, s.camera.height);
      s.fit_to = fitted;
      s.camera = calib::ScaleCamera(s.camera, fitted);
      std::printf("fit: frames of %dx%d scaled to %dx%d, the camera with them\n", s.fit_from.width,
                  s.fit_from.height, fitted.width, fitted.height);
    }
  } catch (const std::runtime_error& e) {
    if (video) throw;
    cv::Mat blank;
    try {
      blank = io::ReadGreyImage(args.positional()[1], cv::Size(kMaxWidth, kMaxHeight));
    } catch (const std::exception&) {
    }
    const depth::Result r = StatusOnly(depth::Status::kBadCalibration, e.what());
    const bool written = WriteResult(
        out, blank.empty() ? cv::Mat(32, 32, CV_8UC1, cv::Scalar(0)) : blank, r, s.backend->Name());
    return Report(r, out, written);
  }
  if (video) return RunVideo(args, s, out);

  cv::Mat a, b;
  try {
    a = Prepare(io::ReadGreyImage(args.positional()[0], frame_limit), s);
    b = Prepare(io::ReadGreyImage(args.positional()[1], frame_limit), s);
  } catch (const std::invalid_argument& e) {
    std::string why = e.what();
    if (fit == "off" && why.find("larger than") != std::string::npos)
      why += " (--fit on scales larger frames down)";
    const depth::Result r = StatusOnly(depth::Status::kBadInput, why);
    const bool written = WriteResult(out, b.empty() ? cv::Mat(32, 32, CV_8UC1, cv::Scalar(0)) : b,
                                     r, s.backend->Name());
    return Report(r, out, written);
  }
  for (const cv::Mat* m : {&a, &b}) {
    const std::string e = CheckFrameSize(m->cols, m->rows);
    if (!e.empty()) {
      const depth::Result r = StatusOnly(depth::Status::kBadInput, "frame: " + e);
      return Report(r, out, WriteResult(out, b, r, s.backend->Name()));
    }
  }
  const cv::Mat& pa = a;
  const cv::Mat& pb = b;
  const depth::Result r = RunPair(pa, pb, s);
  return Report(r, out, WriteResult(out, pb, r, s.backend->Name()));
}

}  // namespace kpa::cli
