// kpaccel localize --map map.yml --calib camera.yml INPUT... --out trajectory.csv: the pose of
// every frame in the map, with an optional AR overlay. The trajectory is the CSV of every frame
// (--format csv), or the camera-to-map poses of the valid frames in the TUM RGB-D or KITTI
// odometry layout (--format tum, --format kitti) for trajectory evaluation tools.
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "golden/constants.h"
#include "sw/calib/calib.h"
#include "sw/cli/args.h"
#include "sw/cli/commands.h"
#include "sw/cli/detect_options.h"
#include "sw/cli/progress.h"
#include "sw/depth/output.h"
#include "sw/driver/backend.h"
#include "sw/io/image.h"
#include "sw/io/input_file.h"
#include "sw/io/output_file.h"
#include "sw/map/localize.h"
#include "sw/map/map.h"
#include "sw/map/overlay.h"

namespace kpa::cli {
namespace {

using Clock = std::chrono::steady_clock;

std::string Lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool IsVideo(const std::string& path) {
  const std::string e = Lower(std::filesystem::path(path).extension().string());
  return e == ".avi" || e == ".mp4" || e == ".mkv" || e == ".mov" || e == ".webm" || e == ".mpg" ||
         e == ".mpeg";
}

CommandSpec LocalizeSpec() {
  const map::LocalizeOptions d;
  CommandSpec spec;
  spec.name = "localize";
  spec.positional = "INPUT...";
  spec.min_positional = 1;
  spec.max_positional = 1000000;
  spec.description =
      "Finds the camera pose of every frame in a map (kpaccel map build). INPUT is image files\n"
      "(in order) or one video (.avi, .mp4, .mkv, .mov, .webm, .mpg). A frame's keypoints are\n"
      "matched against the whole map (global: ratio 0.8, cross-check, <= 64 bits), or, after\n"
      "a valid frame, only against the map points visible from the predicted pose, each\n"
      "searched within 12 px of its projection (tracking); the pose comes from P3P or EPnP in\n"
      "RANSAC with refinement and is valid with at least --min-inliers inliers. After\n"
      "--max-invalid invalid frames in a row it returns to global matching. A tracked pose\n"
      "with fewer than half the inliers of the last valid frame is not trusted (the camera may\n"
      "have jumped): that frame is matched globally instead (mode global). With --flow N only\n"
      "every N-th frame is detected; the frames between follow the last inliers by pyramidal\n"
      "Lucas-Kanade optical flow.\n"
      "The CSV has one row a frame: frame, input, valid, mode, keypoints, candidates (map\n"
      "points matched against), matches, inliers, rms_px, the pose map->camera as tx, ty, tz\n"
      "and quaternion qw, qx, qy, qz, the camera centre cx, cy, cz (metres, map frame), the\n"
      "milliseconds of detect, match (or flow), pnp and total, and the reason when invalid.\n"
      "--format tum or kitti writes, in place of the CSV, one line a VALID frame with the\n"
      "camera-to-map pose: the camera centre C = -R^T t (metres, map frame) and the rotation\n"
      "R^T, the inverse of the map->camera pose X_cam = R X_map + t. Invalid frames are left\n"
      "out, never written as poses.\n"
      "  tum: a first line starting with '#', then 'timestamp tx ty tz qx qy qz qw' (TUM RGB-D:\n"
      "  t = C, q = R^T as a unit quaternion). Timestamps are seconds: a video's own\n"
      "  (CAP_PROP_POS_MSEC) as long as it gives them (non-negative and increasing); image\n"
      "  files, and a video from the first frame without one on, frame index / --fps\n"
      "  (default 30), the index counted from 0 over all frames, valid or not: the line of\n"
      "  frame i is the one with timestamp i / F.\n"
      "  kitti: 12 numbers a line separated by single spaces, the 3x4 matrix [R^T | C]\n"
      "  row-major (KITTI odometry poses), no header. KITTI's own files have a line for every\n"
      "  frame; here invalid frames are left out, so OUT.frames (OUT with .frames appended,\n"
      "  traj.txt.frames) is written with it: the frame index (from 0) of each line of OUT,\n"
      "  one a line in the same order.\n"
      "--overlay writes DIR/frame_NNNNNN.png (the folder is created), or an MJPG video when\n"
      "it names a video file.";
  spec.flags = {
      {"map", "map.yml", "the map (required)"},
      {"calib", "camera.yml", "the camera (required; must be the map's camera)"},
      {"out", "trajectory.csv", "the trajectory to write (required)"},
      {"format", "csv|tum|kitti",
       "csv: a row a frame; tum, kitti: the valid frames' poses (default csv)"},
      {"fps", "F", "tum: frames a second of frame-index timestamps, > 0 (default 30)"},
      {"overlay", "DIR|FILE.avi", "draw a cube and axes at the map's centre on every frame"},
      {"anchor", "x,y,z", "the overlay's corner in map metres (default the points' median)"},
      {"size", "m", "the overlay cube's edge, metres (default a tenth of the scene depth)"},
      {"mode", "auto|global", "auto tracks after a valid frame; global always (default auto)"},
      {"solver", "p3p|epnp", "minimal solver in RANSAC (default p3p)"},
      {"reprojection", "px", "inlier bound, pixels of the keypoint's level (default 1.5)"},
      {"min-inliers", "n",
       "inliers a valid pose needs (default " + std::to_string(d.min_inliers) + ")"},
      {"max-invalid", "n",
       "invalid frames in a row before global matching (default " + std::to_string(d.max_invalid) +
           ")"},
      {"flow", "N", "detect every N-th frame, optical flow between (default 1: every frame)"},
  };
  const std::vector<Flag> detection = DetectionOptions{}.Flags();
  spec.flags.insert(spec.flags.end(), detection.begin(), detection.end());
  spec.footer =
      "Exit status: 0 written (invalid frames are CSV rows with valid 0, and left out of tum\n"
      "and kitti), 1 an input or output failed (unreadable frame, corrupt map, calibration\n"
      "not the map's), 2 a wrong command line.\n"
      "example: kpaccel localize --map map.yml --calib camera.yml f*.png --out traj.csv\n"
      "         kpaccel localize --map map.yml --calib camera.yml f*.png --out traj.txt \\\n"
      "             --format tum --fps 25";
  return spec;
}

// Frames from image files or one video.
class Frames {
 public:
  explicit Frames(const std::vector<std::string>& inputs) : inputs_(inputs) {
    if (inputs.size() == 1 && IsVideo(inputs[0])) {
      const std::string bad = io::CheckInputFile(inputs[0], "a video file");
      if (!bad.empty()) throw std::invalid_argument(inputs[0] + ": " + bad);
      video_.open(inputs[0]);
      if (!video_.isOpened())
        throw std::invalid_argument(inputs[0] + ": OpenCV cannot open it as a video");
      const double n = video_.get(cv::CAP_PROP_FRAME_COUNT);
      total_ = n > 0 ? int(n) : -1;
    } else {
      for (const std::string& p : inputs)
        if (IsVideo(p)) throw std::invalid_argument(p + ": a video must be the only INPUT");
      total_ = int(inputs.size());
    }
  }
  int total() const { return total_; }  // -1 when a video does not say
  bool video() const { return video_.isOpened(); }
  // The video's position of the frame just read (CAP_PROP_POS_MSEC), milliseconds; -1 for
  // image files.
  double msec() const { return msec_; }
  // False at the end; throws std::invalid_argument for an unreadable frame.
  bool Next(cv::Mat* grey, std::string* name) {
    if (video_.isOpened()) {
      cv::Mat f;
      if (!video_.read(f) || f.empty()) return false;
      msec_ = video_.get(cv::CAP_PROP_POS_MSEC);
      if (f.channels() == 3)
        cv::cvtColor(f, *grey, cv::COLOR_BGR2GRAY);
      else
        *grey = f;
      *name = inputs_[0] + "#" + std::to_string(index_++);
      return true;
    }
    if (index_ >= int(inputs_.size())) return false;
    *name = inputs_[index_++];
    *grey = io::ReadGreyImage(*name, cv::Size(kMaxWidth, kMaxHeight));
    return true;
  }

 private:
  std::vector<std::string> inputs_;
  cv::VideoCapture video_;
  int total_ = 0, index_ = 0;
  double msec_ = -1;
};

enum class Format { kCsv, kTum, kKitti };

// The signals the output writer acts on (SIGINT, SIGTERM, SIGHUP), held back while in scope:
// the KITTI poses and their frame indices are marked complete together, never one without the
// other.
class HoldSignals {
 public:
  HoldSignals() {
    sigset_t s;
    sigemptyset(&s);
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&s, sig);
    pthread_sigmask(SIG_BLOCK, &s, &old_);
  }
  ~HoldSignals() { pthread_sigmask(SIG_SETMASK, &old_, nullptr); }
  HoldSignals(const HoldSignals&) = delete;
  HoldSignals& operator=(const HoldSignals&) = delete;

 private:
  sigset_t old_;
};

// One TUM RGB-D line of a map->camera pose: "timestamp tx ty tz qx qy qz qw" of the inverse,
// camera->map, pose (t the camera centre, q the rotation R^T).
std::string TumLine(double timestamp, const map::Pose& pose) {
  const Eigen::Quaterniond q(Eigen::Matrix3d(pose.R.transpose()));
  const Eigen::Vector3d c = pose.Center();
  char line[256];
  std::snprintf(line, sizeof line, "%.6f %.6f %.6f %.6f %.9f %.9f %.9f %.9f\n", timestamp, c.x(),
                c.y(), c.z(), q.x(), q.y(), q.z(), q.w());
  return line;
}

// One KITTI odometry line: the camera->map matrix [R^T | C] row-major, 12 numbers.
std::string KittiLine(const map::Pose& pose) {
  const Eigen::Matrix3d Rt = pose.R.transpose();
  const Eigen::Vector3d c = pose.Center();
  std::string line;
  char num[32];
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 4; ++k) {
      std::snprintf(num, sizeof num, "%.9e", k < 3 ? Rt(r, k) : c(r));
      line += (line.empty() ? "" : " ") + std::string(num);
    }
  }
  return line + '\n';
}

// A CSV field in double quotes, its quotes doubled (RFC 4180).
std::string Quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + '"';
}

// The milliseconds of every stage `name` of a frame (a frame re-localized after tracking
// matches and solves twice).
double Stage(const map::FrameResult& r, const std::string& name) {
  double sum = 0;
  for (const auto& [n, ms] : r.ms)
    if (n == name) sum += ms;
  return sum;
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

}  // namespace

int RunLocalize(const std::vector<std::string>& raw) {
  const CommandSpec spec = LocalizeSpec();
  const Args args(spec, raw);
  if (args.help()) {
    std::fputs(HelpText(spec).c_str(), stdout);
    return 0;
  }
  for (const char* f : {"map", "calib", "out"})
    if (!args.Has(f)) throw UsageError(std::string("--") + f + " is required");
  const std::string format_name = args.String("format", "csv");
  Format format;
  if (format_name == "csv")
    format = Format::kCsv;
  else if (format_name == "tum")
    format = Format::kTum;
  else if (format_name == "kitti")
    format = Format::kKitti;
  else
    throw UsageError("--format must be csv, tum or kitti, got '" + format_name + "'");
  if (args.Has("fps") && format != Format::kTum)
    throw UsageError("--fps sets the timestamps of --format tum only");
  const double fps = args.Double("fps", 30);
  if (!(fps > 0)) throw UsageError("--fps must be > 0, got " + args.String("fps", ""));
  map::LocalizeOptions o;
  const std::string mode = args.String("mode", "auto");
  if (mode != "auto" && mode != "global")
    throw UsageError("--mode must be auto or global, got '" + mode + "'");
  o.tracking = mode == "auto";
  if (!map::ParsePnpSolver(args.String("solver", "p3p"), &o.pnp.solver))
    throw UsageError("--solver must be p3p or epnp, got '" + args.String("solver", "") + "'");
  o.pnp.ransac.threshold = args.Double("reprojection", 1.5);
  o.min_inliers = args.Int("min-inliers", o.min_inliers);
  o.max_invalid = args.Int("max-invalid", o.max_invalid);
  const std::string bad = o.Check();
  if (!bad.empty()) throw UsageError(bad);
  const int flow = args.Int("flow", 1);
  if (flow < 1) throw UsageError("--flow must be >= 1, got " + std::to_string(flow));
  const Params params = DetectionOptions{}.ReadParams(args);
  const std::unique_ptr<driver::Backend> backend = OpenBackend(args);
  const std::string out = args.String("out", "");
  const std::filesystem::path folder = std::filesystem::path(out).parent_path();
  if (!folder.empty() && !std::filesystem::is_directory(folder))
    throw std::runtime_error(out + ": folder '" + folder.string() + "' does not exist");

  const std::string map_path = args.String("map", "");
  const map::Map m = map::ReadMap(map_path);
  const calib::Camera camera = calib::ReadCamera(args.String("calib", ""));
  const std::string differs = map::CompareCameras(m.camera, camera);
  if (!differs.empty())
    throw std::invalid_argument(args.String("calib", "") + " does not fit " + map_path + ": " +
                                differs);
  map::Localizer loc(m, o);
  Frames frames(args.positional());

  // The trajectory (with kitti its .frames file) and the overlay are one set
  // (sw/io/output_file.h): written at temporary names and renamed together at the end, so a
  // failed run leaves the earlier ones as they were. On SIGINT or SIGTERM the trajectory keeps
  // its complete rows and the overlay its complete frames.
  io::OutputSet set;
  const std::string overlay = args.String("overlay", "");
  const bool overlay_video = !overlay.empty() && IsVideo(overlay);
  cv::VideoWriter writer;
  if (!overlay.empty() && !overlay_video) set.CreateFolder(overlay);
  map::OverlayObject object = map::DefaultObject(m);
  if (args.Has("anchor")) {
    const std::string a = args.String("anchor", "");
    double x, y, z;
    char tail;
    if (std::sscanf(a.c_str(), "%lf,%lf,%lf%c", &x, &y, &z, &tail) != 3)
      throw UsageError("--anchor must be x,y,z in metres, got '" + a + "'");
    object.anchor = Eigen::Vector3d(x, y, z);
  }
  object.size = args.Double("size", object.size);
  if (!(object.size > 0)) throw UsageError("--size must be > 0 metres");

  io::OutputFile& trajectory = set.Add(out);
  io::OutputFile* frame_list = nullptr;  // kitti: OUT.frames, the frame of each line of OUT
  if (format == Format::kCsv)
    trajectory.Write(
        "frame,input,valid,mode,keypoints,candidates,matches,inliers,rms_px,tx,ty,tz,qw,qx,"
        "qy,qz,cx,cy,cz,ms_detect,ms_match,ms_pnp,ms_total,reason\n");
  else if (format == Format::kTum)
    trajectory.Write(
        "# kpaccel localize: camera-to-map poses of the valid frames (TUM RGB-D), timestamp "
        "tx ty tz qx qy qz qw; seconds, metres, map frame\n");
  else
    frame_list = &set.Add(out + ".frames");
  // TUM timestamps: the video's own while it gives them, else frame index / fps.
  bool video_time = frames.video();
  double last_stamp = -1;
  io::OutputFile* video = nullptr;
  if (overlay_video) video = &set.Add(overlay, std::filesystem::path(overlay).extension());
  int n = 0, valid = 0, global = 0, tracking = 0, flowed = 0;
  std::vector<double> ms_total;
  cv::Mat grey;
  std::string name;
  Progress progress("frames", frames.total());
  while (frames.Next(&grey, &name)) {
    if (grey.cols != m.camera.width || grey.rows != m.camera.height)
      throw std::invalid_argument(name + ": " + std::to_string(grey.cols) + "x" +
                                  std::to_string(grey.rows) + ", the map's camera is " +
                                  std::to_string(m.camera.width) + "x" +
                                  std::to_string(m.camera.height));
    const auto t0 = Clock::now();
    map::FrameResult r;
    double ms_detect = 0;
    if (n % flow != 0) {
      r = loc.ProcessFlow(grey);
    } else {
      const driver::Detection d = backend->Detect(grey, params);
      ms_detect = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
      r = loc.Process(match::FeaturesFromKeypoints(d.keypoints, d.descriptors),
                      flow > 1 ? grey : cv::Mat());
    }
    const double total = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    ms_total.push_back(total);
    valid += r.valid;
    global += r.mode == map::Mode::kGlobal;
    tracking += r.mode == map::Mode::kTracking;
    flowed += r.mode == map::Mode::kFlow;
    double stamp = n / fps;
    if (video_time) {
      const double s = frames.msec() / 1000;
      if (std::isfinite(s) && s >= 0 && s > last_stamp)
        stamp = s;
      else
        video_time = false;
    }
    last_stamp = stamp;
    if (format == Format::kCsv) {
      const Eigen::Quaterniond q(r.pose.R);
      const Eigen::Vector3d c = r.pose.Center();
      char row[512];
      std::snprintf(row, sizeof row,
                    "%d,%s,%d,%d,%d,%d,%.4f,%.6f,%.6f,%.6f,%.8f,%.8f,%.8f,%.8f,%.6f,%.6f,"
                    "%.6f,%.3f,%.3f,%.3f,%.3f,",
                    int(r.valid), map::ModeName(r.mode), r.keypoints, r.candidates, r.matches,
                    r.inliers, r.rms, r.pose.t.x(), r.pose.t.y(), r.pose.t.z(), q.w(), q.x(), q.y(),
                    q.z(), c.x(), c.y(), c.z(), ms_detect, Stage(r, "match") + Stage(r, "flow"),
                    Stage(r, "pnp"), total);
      trajectory.Write(std::to_string(n) + ',' + Quote(name) + ',' + row + Quote(r.reason) + '\n');
      trajectory.KeepOnSignal();
    } else if (format == Format::kTum) {
      if (r.valid) trajectory.Write(TumLine(stamp, r.pose));
      trajectory.KeepOnSignal();
    } else {
      if (r.valid) {
        trajectory.Write(KittiLine(r.pose));
        frame_list->Write(std::to_string(n) + '\n');
      }
      const HoldSignals hold;
      trajectory.KeepOnSignal();
      frame_list->KeepOnSignal();
    }
    if (!overlay.empty()) {
      char text[160];
      std::snprintf(text, sizeof text, "frame %d %s %s %d inliers", n, map::ModeName(r.mode),
                    r.valid ? "valid" : "INVALID", r.inliers);
      const cv::Mat img = map::DrawOverlay(grey, camera, r.pose, r.valid, object, text);
      if (overlay_video) {
        if (!writer.isOpened()) {
          writer.open(video->temporary(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10,
                      img.size());
          if (!writer.isOpened())
            throw std::runtime_error(overlay + ": cannot write (OpenCV cannot open a video)");
        }
        writer.write(img);
      } else {
        char file[32];
        std::snprintf(file, sizeof file, "frame_%06d.png", n);
        const std::string path = (std::filesystem::path(overlay) / file).string();
        io::OutputFile& png = set.Add(path);
        png.Write(depth::EncodePng(path, img));
        png.Close();
        png.KeepOnSignal();
      }
    }
    ++n;
    progress.Update(n, std::to_string(valid) + " valid");
  }
  progress.Finish();
  if (n == 0) throw std::invalid_argument(args.positional()[0] + ": no frame could be read");
  if (video) {
    // cv::VideoWriter writes the file itself: it is checked by reading it back.
    writer.release();
    cv::VideoCapture check(video->temporary());
    if (!check.isOpened() || int(check.get(cv::CAP_PROP_FRAME_COUNT)) != n)
      throw std::runtime_error(overlay + ": cannot write (the video does not read back with " +
                               std::to_string(n) + " frames)");
  }
  set.Commit();
  std::printf(
      "%d frames, %d valid (%.1f%%): %d global, %d tracking, %d flow; map %d points; median "
      "%.1f ms a frame (backend %s)\nwrote %s\n",
      n, valid, 100.0 * valid / n, global, tracking, flowed, m.size(), Median(ms_total),
      backend->Name().c_str(), out.c_str());
  if (frame_list) std::printf("wrote %s\n", frame_list->path().c_str());
  if (!overlay.empty()) std::printf("wrote the overlay to %s\n", overlay.c_str());
  return 0;
}

}  // namespace kpa::cli
