#include "sw/io/image.h"

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <system_error>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace kpa::io {

cv::Mat ReadGreyImage(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status)) throw std::invalid_argument(path + ": no such file");
  if (fs::is_directory(status))
    throw std::invalid_argument(path + ": is a folder, expected an image file");
  if (!std::ifstream(path, std::ios::binary).good())
    throw std::invalid_argument(path + ": cannot be read (permission denied?)");
  if (fs::is_regular_file(status) && fs::file_size(path, ec) == 0)
    throw std::invalid_argument(path + ": is empty (0 bytes), expected an image file");
  cv::Mat decoded;
  try {
    decoded = cv::imread(path, cv::IMREAD_COLOR);
  } catch (const cv::Exception&) {
    decoded.release();
  }
  if (decoded.empty())
    throw std::invalid_argument(path +
                                ": not an image OpenCV can decode (PNG, JPEG, TIFF, BMP, PGM...)");
  cv::Mat grey;
  cv::cvtColor(decoded, grey, cv::COLOR_BGR2GRAY);
  return grey;
}

}  // namespace kpa::io
