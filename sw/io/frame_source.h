// Frames of a video file or of a camera, as 8-bit grey images: one reader for both, so that
// what is tested on a video file is the code a camera runs.
//
// A camera is a V4L2 device (/dev/videoN) opened through OpenCV's VideoCapture with the V4L2
// backend; a video file is checked to be a regular file before OpenCV opens it (a named pipe
// would block the open, io::CheckInputFile) and opened with OpenCV's default backend. Colour
// frames are converted with cv::COLOR_BGR2GRAY, as image files are read grey.
#pragma once

#include <memory>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

namespace kpa::io {

class FrameSource {
 public:
  static constexpr int kMaxCamera = 63;  // /dev/video0 .. /dev/video63

  // Throws std::invalid_argument naming the source when it is not there or OpenCV cannot open
  // it (a camera: "camera N (/dev/videoN): ...").
  static std::unique_ptr<FrameSource> Video(const std::string& path);
  static std::unique_ptr<FrameSource> Camera(int index);

  // The next frame into *grey (a new buffer each call); false at the end of a file, or when a
  // camera gives no more frames.
  bool Read(cv::Mat* grey);

  const std::string& name() const { return name_; }  // the path, or "camera N"
  bool live() const { return live_; }                 // a camera: no end, no frame count
  int count() const { return count_; }                // frames of a file, -1 when not known
  int index() const { return index_; }                // frames read so far
  double msec() const { return msec_; }               // position of the last frame read, ms

 private:
  FrameSource(std::string name, bool live) : name_(std::move(name)), live_(live) {}

  cv::VideoCapture cap_;
  std::string name_;
  bool live_ = false;
  int count_ = -1, index_ = 0;
  double msec_ = -1;
};

}  // namespace kpa::io
