// kpaccel scene render --out DIR: the synthetic sequence of sw/scene/sequence.h written as the
// files a user's own footage would be (frames, a camera file, keyframes), with the exact
// trajectory in TUM format, so that `map build` and `localize` can be tried without a camera.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "sw/cli/args.h"
#include "sw/cli/commands.h"
#include "sw/cli/progress.h"
#include "sw/depth/output.h"
#include "sw/io/output_file.h"
#include "sw/scene/sequence.h"

namespace kpa::cli {
namespace {

CommandSpec RenderSpec() {
  CommandSpec spec;
  spec.name = "scene render";
  spec.description =
      "Renders the synthetic sequence the localization tests use: three textured boxes about\n"
      "3 m in front of a camera that moves on an arc of 40 degrees around them (with a\n"
      "vertical bob of 0.15 m), a textured wall behind, 640x480, fx = fy = 951 px, sensor\n"
      "noise sigma 1 grey level. Writes into DIR:\n"
      "  frames/frame_NNNNNN.png  every frame (N from 0)\n"
      "  camera.yml               the camera, in the layout `kpaccel calibrate` writes\n"
      "  keyframes.txt            the keyframes' frame files, one a line (evenly spaced)\n"
      "  groundtruth.txt          the exact trajectory in TUM format (timestamp tx ty tz qx qy\n"
      "                           qz qw; camera to map, the map frame being the first\n"
      "                           keyframe's camera, metres; timestamp = frame / 30), the\n"
      "                           layout `kpaccel localize --format tum` writes\n"
      "  baseline.txt             metres between the first two keyframes' cameras: the\n"
      "                           --baseline of `kpaccel map build`\n"
      "  commands.txt             the two commands that build a map from the keyframes and\n"
      "                           localize every frame in it (also printed), for sh\n"
      "The files are written as one set: all of this run, or none.";
  spec.flags = {
      {"out", "DIR", "the folder to write, created if missing (required)"},
      {"frames", "N", "frames of the sequence, 2..3000 (default 300)"},
      {"keyframes", "K", "keyframes among them, 2..N (default 12)"},
  };
  spec.footer =
      "Exit status: 0 written, 1 a file failed, 2 a wrong command line.\n"
      "example: kpaccel scene render --out seq   (then the two commands it prints)";
  return spec;
}

std::string Fixed(double v, int decimals) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

int SceneRender(const std::vector<std::string>& raw) {
  const CommandSpec spec = RenderSpec();
  const Args args(spec, raw);
  if (args.help()) {
    std::fputs(HelpText(spec).c_str(), stdout);
    return 0;
  }
  if (!args.Has("out")) throw UsageError("--out DIR is required");
  const std::string out = args.String("out", "");
  scene::SequenceOptions o;
  o.frames = args.Int("frames", o.frames);
  if (o.frames < 2 || o.frames > 3000)
    throw UsageError("--frames must be 2..3000, got " + args.String("frames", ""));
  const int count = args.Int("keyframes", 12);
  if (count < 2 || count > o.frames)
    throw UsageError("--keyframes must be 2.." + std::to_string(o.frames) + ", got " +
                     args.String("keyframes", ""));

  const scene::Sequence seq = scene::MakeSequence(o);
  const std::vector<int> keys = scene::KeyframeIndices(o.frames, count);
  auto frame_name = [](int i) {
    char b[32];
    std::snprintf(b, sizeof b, "frames/frame_%06d.png", i);
    return std::string(b);
  };

  io::OutputSet set;
  set.CreateFolder(out + "/frames");
  std::string truth =
      "# kpaccel scene render: the exact trajectory, camera to map (the first\n"
      "# keyframe's camera), metres; timestamp tx ty tz qx qy qz qw\n";
  Progress progress("frames rendered", o.frames);
  for (int i = 0; i < o.frames; ++i) {
    const std::string name = out + "/" + frame_name(i);
    set.Put(name, depth::EncodePng(name, scene::RenderFrame(seq, i, o)));
    const geometry::Pose p = scene::PoseInMap(seq, i, keys[0]);
    const Eigen::Vector3d c = p.Center();
    const Eigen::Quaterniond q(Eigen::Matrix3d(p.R.transpose()));
    truth += Fixed(i / 30.0, 6) + " " + Fixed(c.x(), 9) + " " + Fixed(c.y(), 9) + " " +
             Fixed(c.z(), 9) + " " + Fixed(q.x(), 9) + " " + Fixed(q.y(), 9) + " " +
             Fixed(q.z(), 9) + " " + Fixed(q.w(), 9) + "\n";
    progress.Update(i + 1);
  }
  progress.Finish();
  set.Put(out + "/groundtruth.txt", truth);
  std::string keyframes;
  for (int k : keys) keyframes += out + "/" + frame_name(k) + "\n";
  set.Put(out + "/keyframes.txt", keyframes);
  const double baseline = scene::PoseInMap(seq, keys[1], keys[0]).Center().norm();
  set.Put(out + "/baseline.txt", Fixed(baseline, 9) + "\n");
  cv::FileStorage fs(
      ".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
  fs << "image_width" << seq.camera.width << "image_height" << seq.camera.height << "camera_matrix"
     << cv::Mat(seq.camera.K) << "distortion_coefficients" << cv::Mat(seq.camera.distortion);
  set.Put(out + "/camera.yml", fs.releaseAndGetString());
  const std::string commands = "kpaccel map build $(cat " + out + "/keyframes.txt) --calib " + out +
                               "/camera.yml --baseline " + Fixed(baseline, 9) + " --out " + out +
                               "/map.yml\n" + "kpaccel localize --map " + out +
                               "/map.yml --calib " + out + "/camera.yml " + out +
                               "/frames/*.png --out " + out + "/trajectory.txt --format tum\n";
  set.Put(out + "/commands.txt", commands);
  set.Commit();
  std::printf("wrote %s: %d frames, %d keyframes, camera.yml, groundtruth.txt (TUM)\n", out.c_str(),
              o.frames, count);
  std::printf("try:\n%s", commands.c_str());
  return 0;
}

}  // namespace

int RunScene(const std::vector<std::string>& args) {
  const std::string usage =
      "usage: kpaccel scene render --out DIR [--frames N] [--keyframes K]\n\n"
      "subcommands:\n"
      "  render  the synthetic sequence as frames, a camera file and its exact trajectory\n\n"
      "`kpaccel scene render --help` tells more.\n";
  return RunSubcommand(args, usage, {{"render", SceneRender}});
}

}  // namespace kpa::cli
