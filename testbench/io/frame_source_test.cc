// Frames of a video file or a camera (sw/io/frame_source.h): a video file reads as OpenCV reads
// it, converted to grey, each frame in a buffer of its own; a camera that is not there, a
// device number out of range and a file that is not regular are refused with the reason.
// (A real camera is not part of the tests: the machine has none. A camera is read by the same
// Read() a video file is.)
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "sw/io/frame_source.h"

namespace kpa::io {
namespace {

namespace fs = std::filesystem;

fs::path TempDir() {
  const fs::path d = fs::temp_directory_path() /
                     ("kpa_frame_source_" + std::to_string(::getpid()) + "_" +
                      testing::UnitTest::GetInstance()->current_test_info()->name());
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string ThrowMessage(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no exception)";
}

TEST(FrameSource, VideoReadsAsOpenCvReadsItInGrey) {
  const fs::path dir = TempDir();
  const std::string path = (dir / "v.avi").string();
  {
    cv::VideoWriter w(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10, cv::Size(96, 64));
    ASSERT_TRUE(w.isOpened());
    for (int i = 0; i < 5; ++i) {
      cv::Mat f(64, 96, CV_8UC3, cv::Scalar(20 * i, 40, 200 - 30 * i));
      cv::circle(f, cv::Point(10 + 15 * i, 32), 8, cv::Scalar(255, 255, 255), -1);
      w.write(f);
    }
  }
  const std::unique_ptr<FrameSource> s = FrameSource::Video(path);
  EXPECT_EQ(s->name(), path);
  EXPECT_FALSE(s->live());
  EXPECT_EQ(s->count(), 5);
  cv::VideoCapture ref(path);
  ASSERT_TRUE(ref.isOpened());
  std::vector<cv::Mat> frames;
  cv::Mat grey, colour;
  while (s->Read(&grey)) {
    ASSERT_TRUE(ref.read(colour));
    cv::Mat want;
    cv::cvtColor(colour, want, cv::COLOR_BGR2GRAY);
    ASSERT_EQ(grey.type(), CV_8UC1);
    EXPECT_EQ(cv::norm(grey, want, cv::NORM_INF), 0) << "frame " << frames.size();
    frames.push_back(grey);
  }
  EXPECT_FALSE(ref.read(colour));
  EXPECT_EQ(s->index(), 5);
  ASSERT_EQ(frames.size(), 5u);
  // Each frame its own buffer: frames held by the caller are not overwritten by later reads.
  for (size_t i = 1; i < frames.size(); ++i) EXPECT_NE(frames[i].data, frames[i - 1].data);
  EXPECT_GT(cv::norm(frames[0], frames[4], cv::NORM_L1), 0);
  fs::remove_all(dir);
}

TEST(FrameSource, RefusesWhatCannotBeRead) {
  const fs::path dir = TempDir();
  EXPECT_NE(ThrowMessage([] { FrameSource::Camera(63); }).find(
                "camera 63 (/dev/video63): no such device"),
            std::string::npos);
  EXPECT_NE(ThrowMessage([] { FrameSource::Camera(64); }).find("must be 0..63"),
            std::string::npos);
  EXPECT_NE(ThrowMessage([] { FrameSource::Camera(-1); }).find("must be 0..63"),
            std::string::npos);
  const std::string fifo = (dir / "pipe.avi").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_NE(ThrowMessage([&] { FrameSource::Video(fifo); }).find("named pipe"), std::string::npos);
  EXPECT_NE(ThrowMessage([&] { FrameSource::Video((dir / "none.avi").string()); })
                .find("no such file"),
            std::string::npos);
  const std::string text = (dir / "text.avi").string();
  {
    std::FILE* f = std::fopen(text.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs("not a video\n", f);
    std::fclose(f);
  }
  EXPECT_NE(ThrowMessage([&] { FrameSource::Video(text); }).find("cannot open it as a video"),
            std::string::npos);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace kpa::io
