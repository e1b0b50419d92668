// ReadImageHeader: one reader a format, each bounds-checked against the file's size
// (image_header.h); PNG and JPEG walk the whole file.
#include "sw/io/image_header.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdio>
#include <cstring>

namespace kpa::io {
namespace {

using Bytes = const unsigned char*;

uint32_t Be16(Bytes p) {
  return uint32_t(p[0]) << 8 | p[1];
}
uint32_t Be32(Bytes p) {
  return Be16(p) << 16 | Be16(p + 2);
}
uint32_t Le16(Bytes p) {
  return uint32_t(p[1]) << 8 | p[0];
}
uint32_t Le32(Bytes p) {
  return Le16(p + 2) << 16 | Le16(p);
}
uint64_t Le64(Bytes p) {
  return uint64_t(Le32(p + 4)) << 32 | Le32(p);
}
uint64_t Be64(Bytes p) {
  return uint64_t(Be32(p)) << 32 | Be32(p + 4);
}

bool Starts(Bytes d, size_t n, const char* signature, size_t length) {
  return n >= length && std::memcmp(d, signature, length) == 0;
}

std::string Hex(unsigned v, int digits) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%0*X", digits, v);
  return buf;
}

std::string At(size_t pos) {
  return "at byte " + std::to_string(pos);
}

// Fills *h; refuses a size that is not positive.
std::string Sized(const char* format, int64_t width, int64_t height, ImageHeader* h) {
  if (width < 1 || height < 1)
    return "corrupt " + std::string(format) + ": its header gives a size of " +
           std::to_string(width) + "x" + std::to_string(height);
  h->format = format;
  h->width = width;
  h->height = height;
  return {};
}

// ---- PNG (ISO/IEC 15948; W3C PNG 2nd edition, clauses 5 and 11) -------------------------------

bool PngBitDepthAllowed(unsigned colour_type, unsigned depth) {
  switch (colour_type) {
    case 0:
      return depth == 1 || depth == 2 || depth == 4 || depth == 8 || depth == 16;
    case 3:
      return depth == 1 || depth == 2 || depth == 4 || depth == 8;
    case 2:
    case 4:
    case 6:
      return depth == 8 || depth == 16;
    default:
      return false;
  }
}

std::string ReadPng(Bytes d, size_t n, ImageHeader* h) {
  size_t pos = 8;  // after the signature
  bool have_ihdr = false, have_idat = false;
  int64_t width = 0, height = 0;
  for (int index = 0;; ++index) {
    if (pos == n)
      return "truncated PNG: no IEND chunk, the file ends after " + std::to_string(n) + " bytes";
    if (n - pos < 12)
      return "truncated PNG: the chunk " + At(pos) + " needs at least 12 bytes, the file has " +
             std::to_string(n - pos) + " left";
    const uint32_t length = Be32(d + pos);
    Bytes type = d + pos + 4;
    std::string name;
    for (int i = 0; i < 4; ++i) {
      if (!((type[i] >= 'A' && type[i] <= 'Z') || (type[i] >= 'a' && type[i] <= 'z')))
        return "corrupt PNG: the chunk " + At(pos) + " has no valid type (4 letters)";
      name += char(type[i]);
    }
    if (length > 0x7FFFFFFFu)
      return "corrupt PNG: chunk " + name + " " + At(pos) + " claims " + std::to_string(length) +
             " bytes (at most 2^31 - 1)";
    if (length > n - pos - 12)
      return "truncated PNG: chunk " + name + " " + At(pos) + " holds " + std::to_string(length) +
             " bytes, the file has " + std::to_string(n - pos - 12) + " left";
    const uint32_t stored = Be32(d + pos + 8 + length);
    const uint32_t computed = Crc32(type, size_t(length) + 4);
    if (stored != computed)
      return "corrupt PNG: chunk " + name + " " + At(pos) + " fails its CRC-32 (stored " +
             Hex(stored, 8) + ", computed " + Hex(computed, 8) + ")";
    Bytes data = d + pos + 8;
    if (index == 0 && name != "IHDR")
      return "corrupt PNG: the first chunk is " + name + ", not IHDR";
    if (name == "IHDR") {
      if (index != 0) return "corrupt PNG: a second IHDR chunk " + At(pos);
      if (length != 13)
        return "corrupt PNG: IHDR holds " + std::to_string(length) + " bytes, not 13";
      width = Be32(data);
      height = Be32(data + 4);
      if (width > 0x7FFFFFFF || height > 0x7FFFFFFF)
        return "corrupt PNG: IHDR gives a size over 2^31 - 1";
      if (!PngBitDepthAllowed(data[9], data[8]))
        return "corrupt PNG: IHDR gives colour type " + std::to_string(data[9]) +
               " with bit depth " + std::to_string(data[8]) + ", not a valid pair";
      if (data[10] != 0 || data[11] != 0 || data[12] > 1)
        return "corrupt PNG: IHDR gives an unknown compression, filter or interlace method";
      have_ihdr = true;
    } else if (name == "IDAT") {
      have_idat = true;
    } else if (name == "IEND") {
      if (!have_idat) return "corrupt PNG: IEND before any IDAT chunk (no image data)";
      break;  // what follows IEND is not part of the image
    }
    pos += 12 + size_t(length);
  }
  if (!have_ihdr) return "corrupt PNG: no IHDR chunk";
  return Sized("PNG", width, height, h);
}

// ---- JPEG (ITU-T T.81, annex B)
// ------------------------------------------------------------------

bool IsSof(unsigned m) {  // SOF0..SOF15 less DHT (C4), JPG (C8) and DAC (CC)
  return m >= 0xC0 && m <= 0xCF && m != 0xC4 && m != 0xC8 && m != 0xCC;
}

std::string ReadJpeg(Bytes d, size_t n, ImageHeader* h) {
  const std::string eoi = ", before the end-of-image marker (FF D9)";
  size_t pos = 2;  // after SOI
  bool have_frame = false;
  int scans = 0;
  int64_t width = 0, height = 0;
  for (;;) {
    if (pos >= n)
      return "truncated JPEG: the file ends after " + std::to_string(n) + " bytes" + eoi;
    if (d[pos] != 0xFF)
      return "corrupt JPEG: byte " + std::to_string(pos) + " is " + Hex(d[pos], 2) +
             " where a marker (FF xx) must start";
    const size_t marker_pos = pos;
    while (pos < n && d[pos] == 0xFF) ++pos;  // fill bytes before a marker (B.1.1.2)
    if (pos >= n) return "truncated JPEG: the file ends inside a marker" + eoi;
    const unsigned m = d[pos++];
    const std::string marker = "marker FF " + Hex(m, 2) + " " + At(marker_pos);
    if (m == 0xD9) {
      if (!have_frame) return "corrupt JPEG: end of image before any frame header (SOFn)";
      if (scans == 0) return "corrupt JPEG: end of image before any scan (SOS)";
      break;  // what follows EOI is not part of the image
    }
    if (m == 0x00 || m == 0xD8) return "corrupt JPEG: unexpected " + marker;
    if (m == 0x01 || (m >= 0xD0 && m <= 0xD7)) continue;  // TEM, RSTn: no length
    if (n - pos < 2) return "truncated JPEG: the file ends inside the length of " + marker + eoi;
    const size_t length = Be16(d + pos);  // counts its own two bytes
    if (length < 2) return "corrupt JPEG: " + marker + " has a length of " + std::to_string(length);
    if (length > n - pos)
      return "truncated JPEG: " + marker + " holds " + std::to_string(length) +
             " bytes, the file has " + std::to_string(n - pos) + " left" + eoi;
    Bytes seg = d + pos + 2;
    const size_t seg_length = length - 2;
    pos += length;
    if (IsSof(m)) {
      if (have_frame) return "corrupt JPEG: a second frame header (SOFn) " + marker;
      if (seg_length < 6 || seg_length != 6 + 3 * size_t(seg[5]) || seg[5] == 0)
        return "corrupt JPEG: frame header " + marker + " has a wrong length";
      height = Be16(seg + 1);
      width = Be16(seg + 3);
      if (height == 0)
        return "corrupt JPEG: the frame header gives height 0 (a DNL marker, not supported)";
      have_frame = true;
    } else if (m == 0xDA) {
      if (!have_frame) return "corrupt JPEG: a scan (SOS) before the frame header";
      if (seg_length < 1 || seg[0] == 0 || seg[0] > 4 || seg_length != 4 + 2 * size_t(seg[0]))
        return "corrupt JPEG: scan header " + marker + " has a wrong length";
      ++scans;
      // The entropy-coded data run to the next marker (B.1.1.5).
      for (;;) {
        const void* ff = pos < n ? std::memchr(d + pos, 0xFF, n - pos) : nullptr;
        if (ff == nullptr)
          return "truncated JPEG: the file ends inside the data of scan " + std::to_string(scans) +
                 eoi;
        pos = size_t(static_cast<Bytes>(ff) - d);
        if (pos + 1 >= n)
          return "truncated JPEG: the file ends inside the data of scan " + std::to_string(scans) +
                 eoi;
        const unsigned next = d[pos + 1];
        if (next == 0x00 || (next >= 0xD0 && next <= 0xD7)) {
          pos += 2;  // a stuffed FF, or a restart marker inside the scan
        } else if (next == 0xFF) {
          ++pos;  // a fill byte before the marker that ends the scan
        } else {
          break;  // the marker that ends the scan
        }
      }
    }
  }
  return Sized("JPEG", width, height, h);
}

// ---- TIFF (TIFF 6.0, section 2; BigTIFF)
// ---------------------------------------------------------

std::string ReadTiff(Bytes d, size_t n, ImageHeader* h) {
  const bool le = d[0] == 'I';
  auto u16 = [&](size_t p) { return le ? Le16(d + p) : Be16(d + p); };
  auto u32 = [&](size_t p) { return le ? Le32(d + p) : Be32(d + p); };
  auto u64 = [&](size_t p) { return le ? Le64(d + p) : Be64(d + p); };
  const bool big = u16(2) == 43;
  if (big && (n < 16 || u16(4) != 8)) return "corrupt TIFF: a BigTIFF header that is not whole";
  const uint64_t ifd = big ? u64(8) : u32(4);
  const size_t count_size = big ? 8 : 2, entry_size = big ? 20 : 12;
  if (ifd > n || n - ifd < count_size)
    return "truncated TIFF: its first IFD (at byte " + std::to_string(ifd) + ") is not in the file";
  const uint64_t entries = big ? u64(size_t(ifd)) : u16(size_t(ifd));
  if (entries > (n - ifd - count_size) / entry_size)
    return "truncated TIFF: its first IFD holds " + std::to_string(entries) +
           " entries, the file ends before them";
  int64_t width = 0, height = 0;
  for (uint64_t i = 0; i < entries; ++i) {
    const size_t e = size_t(ifd) + count_size + size_t(i) * entry_size;
    const unsigned tag = u16(e), type = u16(e + 2);
    if (tag != 256 && tag != 257) continue;  // ImageWidth, ImageLength
    const uint64_t count = big ? u64(e + 4) : u32(e + 4);
    const size_t value = e + (big ? 12 : 8);
    int64_t v = -1;
    if (count == 1 && type == 3) v = u16(value);                                        // SHORT
    if (count == 1 && type == 4) v = u32(value);                                        // LONG
    if (count == 1 && type == 16 && big) v = int64_t(u64(value) & 0x7FFFFFFFFFFFFFFF);  // LONG8
    if (v < 0) return "corrupt TIFF: tag " + std::to_string(tag) + " is not one SHORT or LONG";
    (tag == 256 ? width : height) = v;
  }
  if (width == 0 || height == 0)
    return "corrupt TIFF: no ImageWidth or ImageLength in its first IFD";
  return Sized("TIFF", width, height, h);
}

// ---- BMP
// ------------------------------------------------------------------------------------------

std::string ReadBmp(Bytes d, size_t n, ImageHeader* h) {
  if (n < 26) return "truncated BMP: " + std::to_string(n) + " bytes, less than its header";
  const uint32_t info = Le32(d + 14);
  if (info == 12)  // OS/2 BITMAPCOREHEADER: 16-bit sizes
    return Sized("BMP", Le16(d + 18), Le16(d + 20), h);
  if (info < 16) return "corrupt BMP: an info header of " + std::to_string(info) + " bytes";
  const int64_t width = int32_t(Le32(d + 18)), height = int32_t(Le32(d + 22));
  return Sized("BMP", width, height < 0 ? -height : height, h);  // negative: stored top-down
}

// ---- WebP (RIFF container; VP8, VP8L and VP8X headers) ------------------------------------------

std::string ReadWebp(Bytes d, size_t n, ImageHeader* h) {
  if (n < 30) return "truncated WebP: " + std::to_string(n) + " bytes, less than its header";
  Bytes chunk = d + 12, payload = d + 20;
  if (std::memcmp(chunk, "VP8 ", 4) == 0) {
    if (payload[3] != 0x9D || payload[4] != 0x01 || payload[5] != 0x2A)
      return "corrupt WebP: a VP8 frame without its start code";
    return Sized("WebP", Le16(payload + 6) & 0x3FFF, Le16(payload + 8) & 0x3FFF, h);
  }
  if (std::memcmp(chunk, "VP8L", 4) == 0) {
    if (payload[0] != 0x2F) return "corrupt WebP: a VP8L stream without its signature";
    const uint32_t bits = Le32(payload + 1);
    return Sized("WebP", (bits & 0x3FFF) + 1, ((bits >> 14) & 0x3FFF) + 1, h);
  }
  if (std::memcmp(chunk, "VP8X", 4) == 0) {
    const auto u24 = [](Bytes p) {
      return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16;
    };
    return Sized("WebP", int64_t(u24(payload + 4)) + 1, int64_t(u24(payload + 7)) + 1, h);
  }
  return "corrupt WebP: its first chunk is not VP8, VP8L or VP8X";
}

// ---- JPEG 2000 (ITU-T T.800: the JP2 file's boxes, annex I; the codestream's SIZ, annex A) ----

std::string ReadJ2kCodestream(Bytes d, size_t n, ImageHeader* h) {
  if (n < 24) return "truncated JPEG 2000: its SIZ marker segment is not whole";
  const int64_t width = int64_t(Be32(d + 8)) - Be32(d + 16);
  const int64_t height = int64_t(Be32(d + 12)) - Be32(d + 20);
  return Sized("JPEG 2000", width, height, h);
}

// Finds the box `type` among the boxes in d[begin, end); false when it is not there.
bool FindBox(Bytes d, size_t begin, size_t end, const char* type, size_t* content,
             size_t* content_end) {
  size_t pos = begin;
  while (end - pos >= 8) {
    uint64_t length = Be32(d + pos);
    size_t header = 8;
    if (length == 1) {
      if (end - pos < 16) return false;
      length = Be64(d + pos + 8);
      header = 16;
    } else if (length == 0) {
      length = end - pos;  // the last box runs to the end
    }
    if (length < header || length > end - pos) return false;
    if (std::memcmp(d + pos + 4, type, 4) == 0) {
      *content = pos + header;
      *content_end = pos + size_t(length);
      return true;
    }
    pos += size_t(length);
  }
  return false;
}

std::string ReadJp2(Bytes d, size_t n, ImageHeader* h) {
  size_t jp2h = 0, jp2h_end = 0, ihdr = 0, ihdr_end = 0;
  if (!FindBox(d, 0, n, "jp2h", &jp2h, &jp2h_end) ||
      !FindBox(d, jp2h, jp2h_end, "ihdr", &ihdr, &ihdr_end) || ihdr_end - ihdr < 14)
    return "corrupt JPEG 2000: no image header box (jp2h/ihdr)";
  return Sized("JPEG 2000", Be32(d + ihdr + 4), Be32(d + ihdr), h);  // HEIGHT, then WIDTH
}

// ---- OpenEXR (the header's dataWindow attribute) -----------------------------------------------

std::string ReadExr(Bytes d, size_t n, ImageHeader* h) {
  size_t pos = 8;  // after the magic number and the version field
  const auto c_string = [&](std::string* s) {
    const void* nul = pos < n ? std::memchr(d + pos, 0, n - pos) : nullptr;
    if (nul == nullptr) return false;
    const size_t end = size_t(static_cast<Bytes>(nul) - d);
    s->assign(reinterpret_cast<const char*>(d + pos), end - pos);
    pos = end + 1;
    return true;
  };
  for (;;) {
    std::string name, type;
    if (!c_string(&name)) return "truncated OpenEXR: its header is not whole";
    if (name.empty()) return "corrupt OpenEXR: no dataWindow attribute in its header";
    if (!c_string(&type) || n - pos < 4) return "truncated OpenEXR: its header is not whole";
    const uint32_t size = Le32(d + pos);
    pos += 4;
    if (size > n - pos) return "truncated OpenEXR: attribute " + name + " is not whole";
    if (name == "dataWindow") {
      if (type != "box2i" || size != 16) return "corrupt OpenEXR: dataWindow is not a box2i";
      const int64_t x0 = int32_t(Le32(d + pos)), y0 = int32_t(Le32(d + pos + 4));
      const int64_t x1 = int32_t(Le32(d + pos + 8)), y1 = int32_t(Le32(d + pos + 12));
      return Sized("OpenEXR", x1 - x0 + 1, y1 - y0 + 1, h);
    }
    pos += size;
  }
}

// ---- Radiance HDR (the resolution line after the header's blank line) -------------------------

std::string ReadHdr(Bytes d, size_t n, ImageHeader* h) {
  size_t pos = 0;
  bool blank = false;
  while (!blank) {
    const void* nl = pos < n ? std::memchr(d + pos, '\n', n - pos) : nullptr;
    if (nl == nullptr) return "truncated Radiance HDR: its header is not whole";
    const size_t end = size_t(static_cast<Bytes>(nl) - d);
    blank = end == pos;
    pos = end + 1;
  }
  char line[64] = {};
  std::memcpy(line, d + pos, std::min(n - pos, sizeof line - 1));
  long long height = 0, width = 0;  // the one layout OpenCV reads: "-Y height +X width"
  if (std::sscanf(line, "-Y %lld +X %lld", &height, &width) != 2)
    return "corrupt Radiance HDR: no \"-Y height +X width\" line after its header";
  return Sized("Radiance HDR", width, height, h);
}

// ---- Netpbm: PBM/PGM/PPM (P1..P6), PAM (P7), PFM
// --------------------------------------------------

// The next decimal number of a Netpbm header, after white space and # comments; -1 when none.
int64_t NetpbmNumber(Bytes d, size_t n, size_t* pos) {
  for (;;) {
    while (*pos < n && std::isspace(d[*pos])) ++*pos;
    if (*pos < n && d[*pos] == '#') {
      while (*pos < n && d[*pos] != '\n') ++*pos;
      continue;
    }
    break;
  }
  int64_t v = 0;
  int digits = 0;
  while (*pos < n && std::isdigit(d[*pos]) && digits < 12) {
    v = v * 10 + (d[*pos] - '0');
    ++*pos;
    ++digits;
  }
  return digits == 0 || (*pos < n && std::isdigit(d[*pos])) ? -1 : v;
}

std::string ReadPnm(const char* format, Bytes d, size_t n, ImageHeader* h) {
  size_t pos = 2;
  const int64_t width = NetpbmNumber(d, n, &pos);
  const int64_t height = NetpbmNumber(d, n, &pos);
  if (width < 0 || height < 0)
    return "corrupt " + std::string(format) + ": no width and height in its header";
  return Sized(format, width, height, h);
}

std::string ReadPam(Bytes d, size_t n, ImageHeader* h) {
  size_t pos = 2;
  int64_t width = -1, height = -1;
  for (;;) {
    while (pos < n && std::isspace(d[pos])) ++pos;
    if (pos >= n) return "truncated PAM: no ENDHDR line";
    const size_t start = pos;
    while (pos < n && !std::isspace(d[pos])) ++pos;
    const std::string token(reinterpret_cast<const char*>(d + start), pos - start);
    if (token == "ENDHDR") break;
    if (token[0] == '#' || (token != "WIDTH" && token != "HEIGHT")) {
      while (pos < n && d[pos] != '\n') ++pos;  // a comment, or a field not needed here
      continue;
    }
    (token == "WIDTH" ? width : height) = NetpbmNumber(d, n, &pos);
  }
  if (width < 0 || height < 0) return "corrupt PAM: no WIDTH and HEIGHT in its header";
  return Sized("PAM", width, height, h);
}

}  // namespace

uint32_t Crc32(const unsigned char* data, size_t size) {
  static const std::array<uint32_t, 256> table = [] {
    std::array<uint32_t, 256> t{};
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  uint32_t c = 0xFFFFFFFFu;
  for (size_t i = 0; i < size; ++i) c = table[(c ^ data[i]) & 0xFF] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

std::string ReadImageHeader(const unsigned char* d, size_t n, ImageHeader* h) {
  *h = ImageHeader{};
  const auto space = [&](size_t i) { return n > i && std::isspace(d[i]); };
  if (Starts(d, n, "\x89PNG\r\n\x1a\n", 8)) return ReadPng(d, n, h);
  if (Starts(d, n, "\xFF\xD8\xFF", 3)) return ReadJpeg(d, n, h);
  if (Starts(d, n, "II*\0", 4) || Starts(d, n, "MM\0*", 4) || Starts(d, n, "II+\0", 4) ||
      Starts(d, n, "MM\0+", 4)) {
    if (n < 8) return "truncated TIFF: " + std::to_string(n) + " bytes, less than its header";
    return ReadTiff(d, n, h);
  }
  if (Starts(d, n, "BM", 2)) return ReadBmp(d, n, h);
  if (Starts(d, n, "RIFF", 4) && n >= 12 && std::memcmp(d + 8, "WEBP", 4) == 0)
    return ReadWebp(d, n, h);
  if (Starts(d, n, "\0\0\0\x0cjP  \r\n\x87\n", 12)) return ReadJp2(d, n, h);
  if (Starts(d, n, "\xFF\x4F\xFF\x51", 4)) return ReadJ2kCodestream(d, n, h);
  if (Starts(d, n, "\x76\x2F\x31\x01", 4)) return ReadExr(d, n, h);
  if (Starts(d, n, "#?RGBE", 6) || Starts(d, n, "#?RADIANCE", 10)) return ReadHdr(d, n, h);
  if (n >= 3 && d[0] == 'P' && d[1] >= '1' && d[1] <= '6' && space(2))
    return ReadPnm(d[1] == '1' || d[1] == '4'   ? "PBM"
                   : d[1] == '2' || d[1] == '5' ? "PGM"
                                                : "PPM",
                   d, n, h);
  if (n >= 3 && d[0] == 'P' && d[1] == '7' && space(2)) return ReadPam(d, n, h);
  if (n >= 3 && d[0] == 'P' && (d[1] == 'F' || d[1] == 'f') && space(2))
    return ReadPnm("PFM", d, n, h);
  if (Starts(d, n, "\x59\xA6\x6A\x95", 4)) {
    if (n < 32)
      return "truncated Sun raster: " + std::to_string(n) + " bytes, less than its header";
    return Sized("Sun raster", Be32(d + 4), Be32(d + 8), h);
  }
  return "not an image OpenCV can decode: its first bytes are no PNG, JPEG, TIFF, BMP, WebP, "
         "JPEG 2000, OpenEXR, Radiance HDR, PBM/PGM/PPM/PAM, PFM or Sun raster signature";
}

}  // namespace kpa::io
