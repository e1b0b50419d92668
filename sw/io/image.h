// Reading frames from image files, the one way every command and test turns a file into the
// 8-bit grey frame the accelerator takes.
#pragma once

#include <string>

#include <opencv2/core.hpp>

namespace kpa::io {

// The largest image ReadGreyImage decodes when its caller names no limit: 8192 x 8192 pixels,
// a 192 MiB BGR decode at most. It is above the accelerator's largest frame (kMaxWidth x
// kMaxHeight, golden/constants.h), which the commands check on what they read, and above every
// sample image the tests read and crop (3595 x 3723 at most); what it stops is a file whose
// header claims a size no frame can have (20000 x 20000: a 1.2 GB decode).
constexpr int kMaxImageWidth = 8192;
constexpr int kMaxImageHeight = 8192;

// Reads `path` as an 8-bit single-channel frame: decoded with cv::imdecode(IMREAD_COLOR) and
// converted with cv::cvtColor(COLOR_BGR2GRAY), as cv::ORB converts colour input (grey files
// come back unchanged, and the pixels are those of cv::imread). Before anything is decoded:
// - `path` must be a regular file (checked with stat() before it is opened: a folder, a named
//   pipe or a device is refused at once and never opened), readable, not empty, and of at most
//   16 MiB + 8 bytes a pixel of `max_size` (an uncompressed 16-bit RGBA image of that size);
//   it is read whole once (io/input_file.h) and decoded from memory;
// - its header (io/image_header.h) must give its format and size, and the size must fit
//   within `max_size` (either way round: an EXIF orientation may turn the picture; the decoded
//   frame must fit as it is);
// - a PNG or JPEG must be whole: every PNG chunk in the file with its CRC-32 right and IEND
//   there; every JPEG marker segment in the file and the end-of-image marker after the last
//   scan (a JPEG cut short, which OpenCV's decoder only warns about, is refused).
// Throws std::invalid_argument with one line naming the file and what is wrong (missing, a
// folder, a named pipe, unreadable, empty, truncated or corrupt, larger than `max_size`, not an
// image OpenCV can decode).
cv::Mat ReadGreyImage(const std::string& path,
                      const cv::Size& max_size = cv::Size(kMaxImageWidth, kMaxImageHeight));

}  // namespace kpa::io
