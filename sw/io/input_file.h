// Reading an input file whole without ever blocking: the way images and camera files are read,
// so that a named pipe, a device or a folder given where a file is expected is refused at once.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace kpa::io {

// Reads the regular file `path` whole into *bytes (an empty file gives no bytes). Anything that
// is not a regular file (a folder, a named pipe, a character or block device, a socket; stat()
// follows symbolic links) is refused from stat() alone, before any open(), so that nothing that
// could block is ever opened. The file is then opened with O_NONBLOCK, fstat() must show the
// same regular file (not one swapped in since), and it is read to its end; a file of more than
// `max_bytes` is refused before it is read. `expected` names what the caller wants ("an image
// file") in the messages. Returns the empty string when the bytes were read, else what is
// wrong in one line without the file's name, e.g. "no such file", "is a named pipe (FIFO),
// expected an image file", "cannot be read: Permission denied".
// The stat() check of ReadInputFile alone, for a file another library opens (a video for
// cv::VideoCapture): the empty string for a regular file, else what it is in one line.
std::string CheckInputFile(const std::string& path, const std::string& expected);

std::string ReadInputFile(const std::string& path, size_t max_bytes, const std::string& expected,
                          std::vector<unsigned char>* bytes);

}  // namespace kpa::io
