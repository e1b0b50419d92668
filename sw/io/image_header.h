// What an image file's header says, read from the file's bytes without decoding a pixel: the
// format (told by the first bytes, as OpenCV's decoders tell it, never by the file's name), the
// width and height, and for PNG and JPEG whether the file is whole: kpa::io::ReadGreyImage
// checks these before it lets OpenCV decode anything.
//
// Formats: PNG, JPEG, TIFF (and BigTIFF), BMP, WebP, JPEG 2000 (JP2 file or bare codestream),
// OpenEXR, Radiance HDR, PBM/PGM/PPM, PAM, PFM and Sun raster, the formats OpenCV's imdecode
// tells by signature in Debian's build. Others (DICOM, anything GDAL reads) are refused: their
// size cannot be known before they are decoded.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace kpa::io {

struct ImageHeader {
  std::string format;             // "PNG", "JPEG", "TIFF", "BMP", "WebP", "JPEG 2000", ...
  int64_t width = 0, height = 0;  // pixels, as stored (before any EXIF orientation)
};

// Reads the header of the image file whose bytes are data[0, size). For every format the size
// comes from the header (PNG: IHDR; JPEG: the SOFn frame header; TIFF: the first IFD's
// ImageWidth and ImageLength; ...) and must be positive.
//
// PNG and JPEG are checked whole, as their specifications lay them out:
// - PNG (ISO/IEC 15948, W3C PNG 2nd edition, clause 5): the 8-byte signature, then chunks of
//   length (4 bytes, at most 2^31 - 1), type (4 letters), data and a CRC-32 of type and data;
//   IHDR first (13 bytes, a valid bit depth and colour type pair), at least one IDAT, IEND last.
//   Every chunk must lie inside the file and match its CRC. Bytes after IEND are ignored.
// - JPEG (ITU-T T.81, annex B): SOI, then marker segments (FF, optional fill bytes FF, a marker
//   code, a 2-byte length that counts itself) each inside the file, one frame header SOFn
//   before the first scan SOS, each scan's entropy-coded data running to the next marker (FF 00
//   is a stuffed byte, FF D0..D7 restart markers), and EOI (FF D9) after the last scan. A file
//   cut anywhere before EOI is refused; bytes after EOI are ignored. The entropy-coded data
//   itself is not decoded here: a flipped bit inside it that leaves the markers intact is
//   not seen.
//
// Returns the empty string and fills *header when the bytes pass, else one line saying what is
// wrong, without the file's name ("truncated PNG: ...", "corrupt JPEG: ...", "not an image
// OpenCV can decode ...").
std::string ReadImageHeader(const unsigned char* data, size_t size, ImageHeader* header);

// CRC-32 as PNG defines it (the ISO 3309 / ITU-T V.42 polynomial, reflected, 0xEDB88320; initial
// value and final XOR 0xFFFFFFFF; PNG 2nd edition, clause 5.5 and annex D).
uint32_t Crc32(const unsigned char* data, size_t size);

}  // namespace kpa::io
