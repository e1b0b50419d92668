// kpa::io::ReadGreyImage and the checks before it decodes: every sample image reads as
// cv::imread reads it; a named pipe, a device and a folder are refused without blocking; a
// header over the size limit is refused before decoding; PNG and JPEG files cut short or with a
// flipped byte are refused; every other format's header gives its true size.
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "sw/io/image.h"
#include "sw/io/image_header.h"
#include "sw/io/input_file.h"

namespace kpa::io {
namespace {

namespace fs = std::filesystem;
using Bytes = std::vector<unsigned char>;

std::string Sample(const std::string& name) {
  return std::string(KPA_SAMPLE_DATA) + "/" + name;
}

Bytes Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void Put32(Bytes* b, uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) b->push_back(static_cast<unsigned char>(v >> s));
}

// A PNG chunk: length, type, data, CRC-32 of type and data.
void AppendChunk(Bytes* png, const char* type, const Bytes& data) {
  Put32(png, uint32_t(data.size()));
  Bytes body(type, type + 4);
  body.insert(body.end(), data.begin(), data.end());
  png->insert(png->end(), body.begin(), body.end());
  Put32(png, Crc32(body.data(), body.size()));
}

// Offset of the first PNG chunk of `type` (its length field), or 0.
size_t FindChunk(const Bytes& png, const char* type) {
  for (size_t pos = 8; pos + 12 <= png.size();) {
    const uint32_t length = uint32_t(png[pos]) << 24 | uint32_t(png[pos + 1]) << 16 |
                            uint32_t(png[pos + 2]) << 8 | png[pos + 3];
    if (std::memcmp(&png[pos + 4], type, 4) == 0) return pos;
    pos += 12 + length;
  }
  return 0;
}

std::string Message(const std::string& path,
                    const cv::Size& max_size = {kMaxImageWidth, kMaxImageHeight}) {
  try {
    ReadGreyImage(path, max_size);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(accepted)";
}

// Runs ReadGreyImage(path) in a child process that SIGALRM ends after 5 s, so that a read that
// blocks fails the test instead of hanging it. Returns the exception's message, "(accepted)",
// or "(killed by signal N)".
std::string MessageFromChild(const std::string& path) {
  int fds[2];
  if (::pipe(fds) != 0) return "(no pipe)";
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(fds[0]);
    ::alarm(5);
    const std::string m = Message(path);
    if (::write(fds[1], m.data(), m.size()) < 0) ::_exit(2);
    ::_exit(0);
  }
  ::close(fds[1]);
  std::string m;
  char buf[512];
  for (ssize_t n; (n = ::read(fds[0], buf, sizeof buf)) != 0;) {
    if (n < 0) {
      if (errno == EINTR) continue;
      break;
    }
    m.append(buf, size_t(n));
  }
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (WIFSIGNALED(status)) return "(killed by signal " + std::to_string(WTERMSIG(status)) + ")";
  return m;
}

class ReadGreyImageTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("kpa-image-" + std::string(info->name()) + "-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Write(const std::string& name, const Bytes& bytes) const {
    const std::string path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    return path;
  }

  // One line, naming the file and containing `what`.
  static void ExpectRefused(const std::string& message, const std::string& path,
                            const std::string& what) {
    EXPECT_EQ(message.rfind(path + ": ", 0), 0u) << message;
    EXPECT_NE(message.find(what), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }

  fs::path dir_;
};

TEST(ImageHeader, Crc32GivesTheStandardCheckValues) {
  const char* digits = "123456789";
  EXPECT_EQ(Crc32(reinterpret_cast<const unsigned char*>(digits), 9), 0xCBF43926u);
  const unsigned char iend[] = {'I', 'E', 'N', 'D'};
  EXPECT_EQ(Crc32(iend, 4), 0xAE426082u);  // the CRC every PNG ends with
}

// Every sample file cv::imread decodes is read, with the same pixels as imread + cvtColor.
TEST(ReadGreyImage, EverySampleImageReadsAsImreadReadsIt) {
  int images = 0, jpeg = 0, png = 0;
  for (const auto& entry : fs::directory_iterator(KPA_SAMPLE_DATA)) {
    if (!entry.is_regular_file()) continue;
    const std::string path = entry.path().string();
    const cv::Mat colour = cv::imread(path, cv::IMREAD_COLOR);
    if (colour.empty()) continue;
    cv::Mat want;
    cv::cvtColor(colour, want, cv::COLOR_BGR2GRAY);
    cv::Mat got;
    try {
      got = ReadGreyImage(path);
    } catch (const std::invalid_argument& e) {
      ADD_FAILURE() << e.what();
      continue;
    }
    ASSERT_EQ(got.type(), CV_8UC1) << path;
    ASSERT_EQ(got.size(), want.size()) << path;
    EXPECT_EQ(cv::countNonZero(got != want), 0) << path;
    ++images;
    const Bytes b = Slurp(path);
    ImageHeader h;
    EXPECT_EQ(ReadImageHeader(b.data(), b.size(), &h), "") << path;
    EXPECT_EQ(h.width, want.cols) << path;
    EXPECT_EQ(h.height, want.rows) << path;
    jpeg += h.format == "JPEG";
    png += h.format == "PNG";
  }
  std::printf("%d sample images (%d JPEG, %d PNG) read as cv::imread reads them\n", images, jpeg,
              png);
  EXPECT_GE(jpeg, 40);
  EXPECT_GE(png, 20);
}

TEST_F(ReadGreyImageTest, NamedPipeDeviceAndFolderAreRefusedWithoutBlocking) {
  const std::string fifo = (dir_ / "frame.png").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0) << std::strerror(errno);
  ExpectRefused(MessageFromChild(fifo), fifo, "is a named pipe (FIFO), expected an image file");
  // Through a symbolic link too: stat() follows it.
  const std::string link = (dir_ / "link.png").string();
  fs::create_symlink(fifo, link);
  ExpectRefused(MessageFromChild(link), link, "is a named pipe (FIFO)");
  ExpectRefused(MessageFromChild("/dev/zero"), "/dev/zero", "is a character device");
  fs::create_directory(dir_ / "folder.png");
  ExpectRefused(Message((dir_ / "folder.png").string()), (dir_ / "folder.png").string(),
                "is a folder");
  ExpectRefused(Message((dir_ / "missing.png").string()), (dir_ / "missing.png").string(),
                "no such file");
  const std::string empty = Write("empty.png", {});
  ExpectRefused(Message(empty), empty, "is empty (0 bytes)");
  // The same refusal from the file reader the camera files use.
  Bytes bytes;
  EXPECT_EQ(ReadInputFile(fifo, 1 << 20, "a camera file", &bytes),
            "is a named pipe (FIFO), expected a camera file");
  EXPECT_NE(
      ReadInputFile(Sample("box.png"), 1000, "an image file", &bytes).find("more than the 1000"),
      std::string::npos);
  EXPECT_EQ(ReadInputFile(Sample("box.png"), 1 << 20, "an image file", &bytes), "");
  EXPECT_EQ(bytes, Slurp(Sample("box.png")));
}

// A PNG whose IHDR claims 20000 x 20000 (1.2 GB as BGR): refused from the header, before any
// decoding (its IDAT holds no valid image data, so a decode would fail with another message).
TEST_F(ReadGreyImageTest, SizeOverTheLimitIsRefusedBeforeDecoding) {
  Bytes png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  Bytes ihdr;
  Put32(&ihdr, 20000);
  Put32(&ihdr, 20000);
  ihdr.insert(ihdr.end(), {8, 2, 0, 0, 0});  // 8-bit RGB, deflate, no filter, no interlace
  AppendChunk(&png, "IHDR", ihdr);
  AppendChunk(&png, "IDAT", Bytes(64, 0x55));
  AppendChunk(&png, "IEND", {});
  const std::string huge = Write("huge.png", png);
  ExpectRefused(Message(huge), huge,
                "PNG of 20000x20000 pixels, larger than the largest image read here, 8192x8192 "
                "(not decoded)");
  ExpectRefused(Message(huge, {1920, 1080}), huge,
                "20000x20000 pixels, larger than the largest "
                "image read here, 1920x1080 (not decoded)");

  // A real image against an explicit limit: box.png is 324x223.
  const std::string box = Sample("box.png");
  EXPECT_EQ(ReadGreyImage(box, {324, 223}).size(), cv::Size(324, 223));
  ExpectRefused(Message(box, {323, 223}), box, "PNG of 324x223 pixels");
  ExpectRefused(Message(box, {323, 223}), box, "323x223 (not decoded)");
  // Turned, it passes the header check (an EXIF orientation could turn it), not the frame one.
  ExpectRefused(Message(box, {223, 324}), box, "324x223 pixels as oriented");
  EXPECT_THROW(ReadGreyImage(box, {0, 100}), std::invalid_argument);

  // A file larger than any image of the limit could be (16 MiB + 8 bytes a pixel) is refused
  // before it is read: a sparse 20 MiB file behind a PNG signature.
  const std::string big = Write("big.png", Bytes(png.begin(), png.begin() + 8));
  fs::resize_file(big, 20u << 20);
  ExpectRefused(Message(big, {100, 100}), big,
                "is 20971520 bytes, more than the " + std::to_string((16u << 20) + 8 * 100 * 100) +
                    " allowed for an image file");
}

TEST_F(ReadGreyImageTest, TruncatedPngAndJpegAreRefused) {
  const Bytes png = Slurp(Sample("box.png"));
  const std::string half_png = Write("half.png", Bytes(png.begin(), png.begin() + png.size() / 2));
  ExpectRefused(Message(half_png), half_png, "truncated PNG: chunk IDAT at byte");
  // All chunks whole, IEND missing.
  const std::string no_iend = Write("no_iend.png", Bytes(png.begin(), png.end() - 12));
  ExpectRefused(Message(no_iend), no_iend, "truncated PNG: no IEND chunk");

  // A JPEG cut in half: OpenCV's decoder only warns ("Premature end of JPEG file") and returns
  // an image whose lower part is grey; ReadGreyImage refuses it.
  Bytes encoded;
  ASSERT_TRUE(cv::imencode(".jpg", cv::imread(Sample("box.png")), encoded));
  for (const auto& [name, jpeg] :
       {std::make_pair(std::string("left01.jpg"), Slurp(Sample("left01.jpg"))),
        std::make_pair(std::string("box.jpg"), encoded)}) {
    ASSERT_GT(jpeg.size(), 1000u) << name;
    const Bytes half(jpeg.begin(), jpeg.begin() + jpeg.size() / 2);
    const cv::Mat opencv = cv::imdecode(half, cv::IMREAD_COLOR);
    std::printf("%s cut to %zu of %zu bytes: cv::imdecode gives %dx%d\n", name.c_str(), half.size(),
                jpeg.size(), opencv.cols, opencv.rows);
    const std::string path = Write("half-" + name, half);
    ExpectRefused(Message(path), path,
                  "truncated JPEG: the file ends inside the data of scan 1, before the "
                  "end-of-image marker (FF D9)");
    // Only the end-of-image marker missing.
    const std::string no_eoi = Write("no_eoi-" + name, Bytes(jpeg.begin(), jpeg.end() - 2));
    ExpectRefused(Message(no_eoi), no_eoi, "truncated JPEG");
    // Bytes after the end-of-image marker are not part of the image: accepted, same pixels.
    Bytes tail = jpeg;
    tail.insert(tail.end(), {'t', 'r', 'a', 'i', 'l'});
    const cv::Mat whole = ReadGreyImage(Write("whole-" + name, jpeg));
    const cv::Mat tailed = ReadGreyImage(Write("tail-" + name, tail));
    EXPECT_EQ(cv::countNonZero(whole != tailed), 0) << name;
  }
}

TEST_F(ReadGreyImageTest, CorruptPngAndJpegAreRefused) {
  const Bytes png = Slurp(Sample("box.png"));
  const size_t idat = FindChunk(png, "IDAT");
  ASSERT_GT(idat, 0u);
  // One byte of the image data flipped: the chunk's CRC no longer matches.
  Bytes flipped = png;
  flipped[idat + 8 + 100] ^= 0xFF;
  const std::string path = Write("flipped.png", flipped);
  ExpectRefused(Message(path), path,
                "corrupt PNG: chunk IDAT at byte " + std::to_string(idat) + " fails its CRC-32");
  // In IHDR's width.
  Bytes wide = png;
  wide[8 + 8 + 2] ^= 0x01;
  const std::string ihdr = Write("ihdr.png", wide);
  ExpectRefused(Message(ihdr), ihdr, "corrupt PNG: chunk IHDR at byte 8 fails its CRC-32");
  // Corrupt image data under a recomputed CRC: the chunks pass, libpng refuses the data.
  Bytes resealed = flipped;
  const size_t length = size_t(png[idat]) << 24 | size_t(png[idat + 1]) << 16 |
                        size_t(png[idat + 2]) << 8 | png[idat + 3];
  for (size_t i = idat + 8; i < idat + 8 + 64; ++i) resealed[i] = 0xAB;  // the zlib header too
  const uint32_t crc = Crc32(&resealed[idat + 4], length + 4);
  for (int i = 0; i < 4; ++i) resealed[idat + 8 + length + i] = uint8_t(crc >> (24 - 8 * i));
  const std::string sealed = Write("resealed.png", resealed);
  ExpectRefused(Message(sealed), sealed, "not an image OpenCV can decode");
  // A chunk length beyond 2^31 - 1.
  Bytes long_chunk = png;
  long_chunk[idat] = 0x80;
  const std::string huge = Write("length.png", long_chunk);
  ExpectRefused(Message(huge), huge, "corrupt PNG: chunk IDAT");

  const Bytes jpeg = Slurp(Sample("left01.jpg"));
  // A marker segment whose length runs past the end of the file.
  Bytes segment = jpeg;
  ASSERT_EQ(segment[2], 0xFF);
  segment[4] = 0xFF;  // the first segment's length high byte
  const std::string seg = Write("segment.jpg", segment);
  ExpectRefused(Message(seg), seg, "truncated JPEG: marker FF ");
  // Garbage where the marker after the first segment must start.
  Bytes garbage = jpeg;
  const size_t second = 4 + (size_t(jpeg[4]) << 8 | jpeg[5]);
  garbage[second] = 0x12;
  const std::string bad = Write("garbage.jpg", garbage);
  ExpectRefused(
      Message(bad), bad,
      "corrupt JPEG: byte " + std::to_string(second) + " is 12 where a marker (FF xx) must start");
  // Not an image at all.
  const std::string text = Write("text.png", Bytes{'h', 'e', 'l', 'l', 'o', '\n'});
  ExpectRefused(Message(text), text, "not an image OpenCV can decode");
}

// Each other format OpenCV encodes: the header gives the true size, which the limit applies to.
TEST_F(ReadGreyImageTest, EveryOtherFormatsHeaderGivesItsSize) {
  cv::Mat colour(48, 64, CV_8UC3), grey(48, 64, CV_8UC1), alpha(48, 64, CV_8UC4), real;
  cv::randu(colour, 0, 255);
  cv::randu(grey, 0, 255);
  cv::randu(alpha, 0, 255);
  colour.convertTo(real, CV_32FC3, 1 / 255.0);
  struct Case {
    const char* ext;
    const cv::Mat* image;
    std::vector<int> params;
    const char* format;
  };
  const std::vector<Case> cases = {
      {".bmp", &colour, {}, "BMP"},
      {".pgm", &grey, {}, "PGM"},
      {".ppm", &colour, {}, "PPM"},
      {".pbm", &grey, {}, "PBM"},
      {".pam", &colour, {}, "PAM"},
      {".pfm", &real, {}, "PFM"},
      {".tif", &colour, {}, "TIFF"},
      {".webp", &colour, {}, "WebP"},                              // lossless: VP8L
      {".webp", &colour, {cv::IMWRITE_WEBP_QUALITY, 80}, "WebP"},  // lossy: VP8
      {".webp", &alpha, {cv::IMWRITE_WEBP_QUALITY, 80}, "WebP"},   // with alpha: VP8X
      {".ras", &colour, {}, "Sun raster"},
      {".jp2", &colour, {}, "JPEG 2000"},
      {".hdr", &real, {}, "Radiance HDR"},
      {".exr", &real, {}, "OpenEXR"},
  };
  int n = 0;
  for (const Case& c : cases) {
    Bytes b;
    ASSERT_TRUE(cv::imencode(c.ext, *c.image, b, c.params)) << c.ext;
    std::vector<std::pair<std::string, Bytes>> files = {{c.ext, b}};
    if (std::string(c.ext) == ".jp2") {  // the bare codestream, from the jp2c box
      const unsigned char soc[] = {0xFF, 0x4F, 0xFF, 0x51};
      const auto at = std::search(b.begin(), b.end(), soc, soc + 4);
      ASSERT_NE(at, b.end());
      files.push_back({".j2k", Bytes(at, b.end())});
    }
    for (const auto& [ext, bytes] : files) {
      SCOPED_TRACE(ext + " " + c.format);
      ImageHeader h;
      ASSERT_EQ(ReadImageHeader(bytes.data(), bytes.size(), &h), "");
      EXPECT_EQ(h.format, c.format);
      EXPECT_EQ(h.width, 64);
      EXPECT_EQ(h.height, 48);
      const std::string path = Write("f" + std::to_string(n++) + ext, bytes);
      EXPECT_EQ(ReadGreyImage(path, {64, 48}).size(), cv::Size(64, 48));
      ExpectRefused(Message(path, {63, 63}), path,
                    std::string(c.format) +
                        " of 64x48 pixels, larger than the largest image "
                        "read here, 63x63 (not decoded)");
    }
  }
  // Header layouts OpenCV does not write: an OS/2 BMP, a top-down BMP, a BigTIFF.
  Bytes os2 = {'B', 'M', 0, 0, 0, 0,    0,    0,    0, 0, 26, 0,  0,
               0,   12,  0, 0, 0, 0x40, 0x01, 0x30, 0, 1, 0,  24, 0};
  ImageHeader h;
  EXPECT_EQ(ReadImageHeader(os2.data(), os2.size(), &h), "");
  EXPECT_EQ(h.width, 320);
  EXPECT_EQ(h.height, 48);
  Bytes bmp;
  ASSERT_TRUE(cv::imencode(".bmp", colour, bmp));
  const int32_t down = -48;
  std::memcpy(&bmp[22], &down, 4);
  EXPECT_EQ(ReadImageHeader(bmp.data(), bmp.size(), &h), "");
  EXPECT_EQ(h.height, 48);
  Bytes big = {'I', 'I', 43, 0, 8, 0, 0, 0, 16, 0, 0, 0, 0, 0, 0, 0, 2, 0, 0, 0, 0, 0, 0, 0};
  const auto entry = [&](uint16_t tag, uint16_t type, uint64_t value) {
    for (uint64_t v : {uint64_t(tag), uint64_t(type)})
      big.insert(big.end(), {uint8_t(v), uint8_t(v >> 8)});
    for (uint64_t v : {uint64_t(1), value})
      for (int i = 0; i < 8; ++i) big.push_back(uint8_t(v >> (8 * i)));
  };
  entry(256, 16, 70000);  // LONG8
  entry(257, 3, 5);       // SHORT
  EXPECT_EQ(ReadImageHeader(big.data(), big.size(), &h), "");
  EXPECT_EQ(h.format, "TIFF");
  EXPECT_EQ(h.width, 70000);
  EXPECT_EQ(h.height, 5);
  big.resize(big.size() - 10);
  EXPECT_NE(ReadImageHeader(big.data(), big.size(), &h).find("truncated TIFF"), std::string::npos);
}

}  // namespace
}  // namespace kpa::io
