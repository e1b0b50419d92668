#include "sw/io/frame_source.h"

#include <sys/stat.h>

#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "sw/io/input_file.h"

namespace kpa::io {

std::unique_ptr<FrameSource> FrameSource::Video(const std::string& path) {
  const std::string bad = CheckInputFile(path, "a video file");
  if (!bad.empty()) throw std::invalid_argument(path + ": " + bad);
  std::unique_ptr<FrameSource> s(new FrameSource(path, false));
  s->cap_.open(path);
  if (!s->cap_.isOpened())
    throw std::invalid_argument(path + ": OpenCV cannot open it as a video");
  const double n = s->cap_.get(cv::CAP_PROP_FRAME_COUNT);
  s->count_ = n > 0 ? int(n) : -1;
  return s;
}

std::unique_ptr<FrameSource> FrameSource::Camera(int index) {
  if (index < 0 || index > kMaxCamera)
    throw std::invalid_argument("camera " + std::to_string(index) + ": must be 0.." +
                                std::to_string(kMaxCamera));
  const std::string device = "/dev/video" + std::to_string(index);
  const std::string what = "camera " + std::to_string(index) + " (" + device + ")";
  struct stat st;
  if (::stat(device.c_str(), &st) != 0)
    throw std::invalid_argument(what + ": no such device");
  if (!S_ISCHR(st.st_mode)) throw std::invalid_argument(what + ": not a character device");
  std::unique_ptr<FrameSource> s(new FrameSource("camera " + std::to_string(index), true));
  s->cap_.open(index, cv::CAP_V4L2);
  if (!s->cap_.isOpened())
    throw std::invalid_argument(what + ": OpenCV cannot open it (V4L2)");
  return s;
}

bool FrameSource::Read(cv::Mat* grey) {
  cv::Mat f;
  if (!cap_.read(f) || f.empty()) return false;
  msec_ = cap_.get(cv::CAP_PROP_POS_MSEC);
  ++index_;
  cv::Mat g;  // a buffer of its own: the caller may hold the frame before
  if (f.channels() == 3)
    cv::cvtColor(f, g, cv::COLOR_BGR2GRAY);
  else if (f.channels() == 4)
    cv::cvtColor(f, g, cv::COLOR_BGRA2GRAY);
  else
    g = f.clone();
  *grey = g;
  return true;
}

}  // namespace kpa::io
