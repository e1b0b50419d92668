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
#include "sw/io/frame_source.h"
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
  spec.min_positional = 0;  // INPUT... or --camera N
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
      {"camera", "N", "frames from a camera (/dev/videoN, V4L2) instead of INPUT, until --frames"},
      {"frames", "N", "localize at most N frames, 1..1000000 (a camera: until SIGINT without it)"},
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

// Frames from image files, one video or a camera (the video and the camera through one
// reader, io::FrameSource), at most `limit` of them (0: all).
class Frames {
 public:
  Frames(const std::vector<std::string>& inputs, int camera, int limit)
      : inputs_(inputs), limit_(limit) {
    if (camera >= 0) {
      source_ = io::FrameSource::Camera(camera);
    } else if (inputs.size() == 1 && IsVideo(inputs[0])) {
      source_ = io::FrameSource::Video(inputs[0]);
    } else {
      for (const std::string& p : inputs)
        if (IsVideo(p)) throw std::invalid_argument(p + ": a video must be the only INPUT");
    }
    const int n = source_ ? source_->count() : int(inputs.size());
    total_ = limit_ > 0 && (n < 0 || n > limit_) ? limit_ : n;
  }
  int total() const { return total_; }  // -1 when a video does not say (a camera)
  bool video() const { return source_ != nullptr; }
  // What the frames are, for messages: the video's path, "camera N", or the first image.
  std::string what() const { return source_ ? source_->name() : inputs_.at(0); }
  // The video's position of the frame just read (CAP_PROP_POS_MSEC), milliseconds; -1 for
  // image files.
  double msec() const { return source_ ? source_->msec() : -1; }
  // False at the end; throws std::invalid_argument for an unreadable frame.
  bool Next(cv::Mat* grey, std::string* name) {
    if (limit_ > 0 && index_ >= limit_) return false;
    if (source_) {
      if (!source_->Read(grey)) return false;
      *name = source_->name() + "#" + std::to_string(index_++);
      return true;
    }
    if (index_ >= int(inputs_.size())) return false;
    *name = inputs_[index_++];
    *grey = io::ReadGreyImage(*name, cv::Size(kMaxWidth, kMaxHeight));
    return true;
  }

 private:
  std::vector<std::string> inputs_;
  std::unique_ptr<io::FrameSource> source_;
  int limit_ = 0;
  int total_ = 0, index_ = 0;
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

// The options of kpaccel localize that shape the run, read from the command line.
struct Settings {
  Format format = Format::kCsv;
  double fps = 30;  // tum: frames a second of frame-index timestamps
  map::LocalizeOptions localize;
  int flow = 1;  // detect every flow-th frame
};

// Reads --map, --calib and --out (required), --format, --fps, --mode, --solver,
// --reprojection, --min-inliers, --max-invalid and --flow; throws UsageError for a wrong one.
Settings ReadSettings(const Args& args) {
  for (const char* f : {"map", "calib", "out"})
    if (!args.Has(f)) throw UsageError(std::string("--") + f + " is required");
  Settings s;
  const std::string format_name = args.String("format", "csv");
  if (format_name == "csv")
    s.format = Format::kCsv;
  else if (format_name == "tum")
    s.format = Format::kTum;
  else if (format_name == "kitti")
    s.format = Format::kKitti;
  else
    throw UsageError("--format must be csv, tum or kitti, got '" + format_name + "'");
  if (args.Has("fps") && s.format != Format::kTum)
    throw UsageError("--fps sets the timestamps of --format tum only");
  s.fps = args.Double("fps", 30);
  if (!(s.fps > 0)) throw UsageError("--fps must be > 0, got " + args.String("fps", ""));
  map::LocalizeOptions& o = s.localize;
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
  s.flow = args.Int("flow", 1);
  if (s.flow < 1) throw UsageError("--flow must be >= 1, got " + std::to_string(s.flow));
  return s;
}

// The trajectory (with kitti its .frames file) and the overlay are one set
// (sw/io/output_file.h): written at temporary names and renamed together at the end, so a
// failed run leaves the earlier ones as they were. On SIGINT or SIGTERM the trajectory keeps
// its complete rows and the overlay its complete frames.
class Outputs {
 public:
  // Creates the overlay's folder, reads --anchor and --size (UsageError when wrong) and starts
  // the trajectory `out` in `format`.
  Outputs(const Args& args, const std::string& out, Format format, const map::Map& m)
      : format_(format),
        overlay_(args.String("overlay", "")),
        overlay_video_(!overlay_.empty() && IsVideo(overlay_)) {
    if (!overlay_.empty() && !overlay_video_) set_.CreateFolder(overlay_);
    object_ = map::DefaultObject(m);
    if (args.Has("anchor")) {
      const std::string a = args.String("anchor", "");
      double x, y, z;
      char tail;
      if (std::sscanf(a.c_str(), "%lf,%lf,%lf%c", &x, &y, &z, &tail) != 3)
        throw UsageError("--anchor must be x,y,z in metres, got '" + a + "'");
      object_.anchor = Eigen::Vector3d(x, y, z);
    }
    object_.size = args.Double("size", object_.size);
    if (!(object_.size > 0)) throw UsageError("--size must be > 0 metres");
    trajectory_ = &set_.Add(out);
    if (format == Format::kCsv)
      trajectory_->Write(
          "frame,input,valid,mode,keypoints,candidates,matches,inliers,rms_px,tx,ty,tz,qw,qx,"
          "qy,qz,cx,cy,cz,ms_detect,ms_match,ms_pnp,ms_total,reason\n");
    else if (format == Format::kTum)
      trajectory_->Write(
          "# kpaccel localize: camera-to-map poses of the valid frames (TUM RGB-D), timestamp "
          "tx ty tz qx qy qz qw; seconds, metres, map frame\n");
    else
      frame_list_ = &set_.Add(out + ".frames");
    if (overlay_video_) video_ = &set_.Add(overlay_, std::filesystem::path(overlay_).extension());
  }

  // Writes frame n's line of the trajectory (none for an invalid frame in tum and kitti) and
  // keeps it on a signal; `stamp` is its TUM timestamp, the milliseconds its CSV columns.
  void WriteTrajectory(int n, const std::string& name, const map::FrameResult& r, double stamp,
                       double ms_detect, double total) {
    if (format_ == Format::kCsv) {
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
      trajectory_->Write(std::to_string(n) + ',' + Quote(name) + ',' + row + Quote(r.reason) +
                         '\n');
      trajectory_->KeepOnSignal();
    } else if (format_ == Format::kTum) {
      if (r.valid) trajectory_->Write(TumLine(stamp, r.pose));
      trajectory_->KeepOnSignal();
    } else {
      if (r.valid) {
        trajectory_->Write(KittiLine(r.pose));
        frame_list_->Write(std::to_string(n) + '\n');
      }
      const HoldSignals hold;
      trajectory_->KeepOnSignal();
      frame_list_->KeepOnSignal();
    }
  }

  // With --overlay, draws the object on frame n and adds it to the video or the folder.
  void WriteOverlay(int n, const cv::Mat& grey, const calib::Camera& camera,
                    const map::FrameResult& r) {
    if (overlay_.empty()) return;
    char text[160];
    std::snprintf(text, sizeof text, "frame %d %s %s %d inliers", n, map::ModeName(r.mode),
                  r.valid ? "valid" : "INVALID", r.inliers);
    const cv::Mat img = map::DrawOverlay(grey, camera, r.pose, r.valid, object_, text);
    if (overlay_video_) {
      if (!writer_.isOpened()) {
        writer_.open(video_->temporary(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10,
                     img.size());
        if (!writer_.isOpened())
          throw std::runtime_error(overlay_ + ": cannot write (OpenCV cannot open a video)");
      }
      writer_.write(img);
    } else {
      char file[32];
      std::snprintf(file, sizeof file, "frame_%06d.png", n);
      const std::string path = (std::filesystem::path(overlay_) / file).string();
      io::OutputFile& png = set_.Add(path);
      png.Write(depth::EncodePng(path, img));
      png.Close();
      png.KeepOnSignal();
    }
  }

  // Checks that the overlay video reads back with its n frames, then commits the set.
  void Commit(int n) {
    if (video_) {
      // cv::VideoWriter writes the file itself: it is checked by reading it back.
      writer_.release();
      cv::VideoCapture check(video_->temporary());
      if (!check.isOpened() || int(check.get(cv::CAP_PROP_FRAME_COUNT)) != n)
        throw std::runtime_error(overlay_ + ": cannot write (the video does not read back with " +
                                 std::to_string(n) + " frames)");
    }
    set_.Commit();
  }

  // Prints the files written besides the trajectory: kitti's frame list and the overlay.
  void PrintWritten() const {
    if (frame_list_) std::printf("wrote %s\n", frame_list_->path().c_str());
    if (!overlay_.empty()) std::printf("wrote the overlay to %s\n", overlay_.c_str());
  }

 private:
  Format format_;
  std::string overlay_;  // --overlay: a folder, or a video file
  bool overlay_video_;
  io::OutputSet set_;
  cv::VideoWriter writer_;
  map::OverlayObject object_;
  io::OutputFile* trajectory_ = nullptr;
  io::OutputFile* frame_list_ = nullptr;  // kitti: OUT.frames, the frame of each line of OUT
  io::OutputFile* video_ = nullptr;       // the overlay video
};

// TUM timestamps: the video's own while it gives them (non-negative and increasing), else, from
// the first frame without one on, frame index / fps.
class Timestamps {
 public:
  Timestamps(bool video, double fps) : video_time_(video), fps_(fps) {}
  // The timestamp of frame n, the one `frames` has just read.
  double Next(int n, const Frames& frames) {
    double stamp = n / fps_;
    if (video_time_) {
      const double s = frames.msec() / 1000;
      if (std::isfinite(s) && s >= 0 && s > last_)
        stamp = s;
      else
        video_time_ = false;
    }
    last_ = stamp;
    return stamp;
  }

 private:
  bool video_time_;
  double fps_;
  double last_ = -1;
};

// One frame's result with the milliseconds of its detection and of the whole.
struct Localized {
  map::FrameResult r;
  double ms_detect = 0, total = 0;
};

// Frame n localized: detected and matched, or, but for every flow-th frame, followed by optical
// flow from the frame before; returns its result and milliseconds.
Localized LocalizeFrame(map::Localizer& loc, driver::Backend& backend, const Params& params,
                        int flow, int n, const cv::Mat& grey) {
  const auto t0 = Clock::now();
  Localized l;
  if (n % flow != 0) {
    l.r = loc.ProcessFlow(grey);
  } else {
    const driver::Detection d = backend.Detect(grey, params);
    l.ms_detect = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    l.r = loc.Process(match::FeaturesFromKeypoints(d.keypoints, d.descriptors),
                      flow > 1 ? grey : cv::Mat());
  }
  l.total = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  return l;
}

// What the frames gave: how many, how many valid, how many of each mode, and the milliseconds
// of each.
struct Tally {
  int n = 0, valid = 0, global = 0, tracking = 0, flowed = 0;
  std::vector<double> ms_total;
};

// Localizes every frame of `frames` (of the map's camera, std::invalid_argument otherwise) and
// writes its trajectory line and overlay frame to `outputs`; returns the tally.
Tally LocalizeFrames(Frames& frames, map::Localizer& loc, driver::Backend& backend,
                     const Params& params, const Settings& s, const map::Map& m,
                     const calib::Camera& camera, Outputs& outputs) {
  Timestamps stamps(frames.video(), s.fps);
  Tally t;
  cv::Mat grey;
  std::string name;
  Progress progress("frames", frames.total());
  while (frames.Next(&grey, &name)) {
    if (grey.cols != m.camera.width || grey.rows != m.camera.height)
      throw std::invalid_argument(name + ": " + std::to_string(grey.cols) + "x" +
                                  std::to_string(grey.rows) + ", the map's camera is " +
                                  std::to_string(m.camera.width) + "x" +
                                  std::to_string(m.camera.height));
    const Localized l = LocalizeFrame(loc, backend, params, s.flow, t.n, grey);
    t.ms_total.push_back(l.total);
    t.valid += l.r.valid;
    t.global += l.r.mode == map::Mode::kGlobal;
    t.tracking += l.r.mode == map::Mode::kTracking;
    t.flowed += l.r.mode == map::Mode::kFlow;
    const double stamp = stamps.Next(t.n, frames);
    outputs.WriteTrajectory(t.n, name, l.r, stamp, l.ms_detect, l.total);
    outputs.WriteOverlay(t.n, grey, camera, l.r);
    ++t.n;
    progress.Update(t.n, std::to_string(t.valid) + " valid");
  }
  progress.Finish();
  return t;
}

}  // namespace

int RunLocalize(const std::vector<std::string>& raw) {
  const CommandSpec spec = LocalizeSpec();
  const Args args(spec, raw);
  if (args.help()) {
    std::fputs(HelpText(spec).c_str(), stdout);
    return 0;
  }
  const Settings s = ReadSettings(args);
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
  map::Localizer loc(m, s.localize);
  if (args.Has("camera") && !args.positional().empty())
    throw UsageError("give either INPUT... or --camera N, not both");
  if (!args.Has("camera") && args.positional().empty())
    throw UsageError("give the frames: INPUT... (image files or one video) or --camera N");
  const int device = CameraFlag(args);
  const int limit = args.Int("frames", 0);
  if (args.Has("frames") && (limit < 1 || limit > 1000000))
    throw UsageError("--frames must be 1..1000000, got " + args.String("frames", ""));
  Frames frames(args.positional(), device, limit);
  Outputs outputs(args, out, s.format, m);
  const Tally t = LocalizeFrames(frames, loc, *backend, params, s, m, camera, outputs);
  if (t.n == 0) throw std::invalid_argument(frames.what() + ": no frame could be read");
  outputs.Commit(t.n);
  std::printf(
      "%d frames, %d valid (%.1f%%): %d global, %d tracking, %d flow; map %d points; median "
      "%.1f ms a frame (backend %s)\nwrote %s\n",
      t.n, t.valid, 100.0 * t.valid / t.n, t.global, t.tracking, t.flowed, m.size(),
      Median(t.ms_total), backend->Name().c_str(), out.c_str());
  outputs.PrintWritten();
  return 0;
}

}  // namespace kpa::cli
