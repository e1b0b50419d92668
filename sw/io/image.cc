// ReadGreyImage: read the file once, check its header and structure, then decode from memory.
#include "sw/io/image.h"

#include <cstdint>
#include <stdexcept>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "sw/io/image_header.h"
#include "sw/io/input_file.h"

namespace kpa::io {
namespace {

std::string SizeText(int64_t width, int64_t height) {
  return std::to_string(width) + "x" + std::to_string(height);
}

}  // namespace

cv::Mat ReadGreyImage(const std::string& path, const cv::Size& max_size) {
  if (max_size.width < 1 || max_size.height < 1)
    throw std::invalid_argument(path + ": the largest image size asked for, " +
                                SizeText(max_size.width, max_size.height) + ", is not positive");
  const size_t max_bytes =
      (size_t{16} << 20) + size_t{8} * size_t(max_size.width) * size_t(max_size.height);
  std::vector<unsigned char> bytes;
  const std::string read_error = ReadInputFile(path, max_bytes, "an image file", &bytes);
  if (!read_error.empty()) throw std::invalid_argument(path + ": " + read_error);
  if (bytes.empty())
    throw std::invalid_argument(path + ": is empty (0 bytes), expected an image file");

  ImageHeader header;
  const std::string header_error = ReadImageHeader(bytes.data(), bytes.size(), &header);
  if (!header_error.empty()) throw std::invalid_argument(path + ": " + header_error);
  const auto fits = [&](int64_t w, int64_t h) {
    return w <= max_size.width && h <= max_size.height;
  };
  if (!fits(header.width, header.height) && !fits(header.height, header.width))
    throw std::invalid_argument(path + ": " + header.format + " of " +
                                SizeText(header.width, header.height) +
                                " pixels, larger than the largest image read here, " +
                                SizeText(max_size.width, max_size.height) + " (not decoded)");

  cv::Mat decoded;
  try {
    decoded = cv::imdecode(cv::Mat(1, int(bytes.size()), CV_8UC1, bytes.data()), cv::IMREAD_COLOR);
  } catch (const cv::Exception&) {
    decoded.release();
  }
  if (decoded.empty())
    throw std::invalid_argument(path + ": not an image OpenCV can decode (a " + header.format +
                                " header whose image data its decoder refuses)");
  if (!fits(decoded.cols, decoded.rows))
    throw std::invalid_argument(path + ": " + header.format + " of " +
                                SizeText(decoded.cols, decoded.rows) +
                                " pixels as oriented, larger than the largest image read here, " +
                                SizeText(max_size.width, max_size.height));
  cv::Mat grey;
  cv::cvtColor(decoded, grey, cv::COLOR_BGR2GRAY);
  return grey;
}

}  // namespace kpa::io
