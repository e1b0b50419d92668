// The Python module kpaccel (pybind11): the host library on numpy arrays.
//   detect    keypoints (cv2.KeyPoint) and descriptors of a grey frame, on any driver backend
//   match     Hamming matching of two descriptor sets (sw/match)
//   depth     metric depth of two frames of one moving camera (sw/depth), as `kpaccel depth`
//   localize  the pose of frames in a map of `kpaccel map build` (sw/map), as `kpaccel localize`
// Frames are 2-D uint8 arrays (anything else: ValueError). Errors of the library keep their
// one-line message: std::invalid_argument (bad parameters, a frame or options outside the
// contract) becomes ValueError, std::runtime_error (a device that cannot be opened or fails,
// an unreadable map) RuntimeError. The computations run without the GIL; those of every backend
// but golden one at a time (see Exclusive).
#include <cstdint>
#include <cstring>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <opencv2/core.hpp>

#include "golden/constants.h"
#include "golden/golden.h"
#include "sw/calib/calib.h"
#include "sw/depth/depth.h"
#include "sw/driver/backend.h"
#include "sw/map/localize.h"
#include "sw/map/map.h"
#include "sw/match/features.h"
#include "sw/match/match.h"

namespace py = pybind11;

namespace kpa::python {
namespace {

// "float32 array of shape (480, 640, 3)", or the type's name for what is not an array.
std::string Describe(const py::handle& obj) {
  if (!py::isinstance<py::array>(obj))
    return std::string(py::str(py::type::handle_of(obj).attr("__name__")));
  const py::array a = py::reinterpret_borrow<py::array>(obj);
  std::string shape = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i)
    shape += (i ? ", " : "") + std::to_string(a.shape(i));
  if (a.ndim() == 1) shape += ",";
  return std::string(py::str(a.dtype())) + " array of shape " + shape + ")";
}

bool IsUint8Matrix(const py::handle& obj) {
  if (!py::isinstance<py::array>(obj)) return false;
  const py::array a = py::reinterpret_borrow<py::array>(obj);
  return a.ndim() == 2 && a.dtype().kind() == 'u' && a.dtype().itemsize() == 1;
}

// A copy of a 2-D uint8 array (any strides) as a CV_8UC1 matrix.
cv::Mat ToMat(const py::array& a) {
  cv::Mat m(int(a.shape(0)), int(a.shape(1)), CV_8UC1);
  const auto* base = static_cast<const uint8_t*>(a.data());
  const py::ssize_t rs = a.strides(0), cs = a.strides(1);
  for (int r = 0; r < m.rows; ++r) {
    uint8_t* dst = m.ptr<uint8_t>(r);
    const uint8_t* src = base + r * rs;
    if (cs == 1) {
      std::memcpy(dst, src, size_t(m.cols));
    } else {
      for (int c = 0; c < m.cols; ++c) dst[c] = src[c * cs];
    }
  }
  return m;
}

// A grey frame: a 2-D uint8 array (H x W), else ValueError naming `what` and what was given.
cv::Mat GreyFrame(const py::handle& obj, const std::string& what) {
  if (!IsUint8Matrix(obj))
    throw py::value_error(what + " must be a 2-D numpy array of uint8 (a grey frame, height x " +
                          "width), got " + Describe(obj));
  return ToMat(py::reinterpret_borrow<py::array>(obj));
}

// Descriptors: an N x 32 uint8 array (N may be 0), else ValueError.
cv::Mat Descriptors(const py::handle& obj, const std::string& what) {
  if (!IsUint8Matrix(obj) || py::reinterpret_borrow<py::array>(obj).shape(1) != kDescriptorBytes)
    throw py::value_error(what + " must be an N x " + std::to_string(kDescriptorBytes) +
                          " numpy array of uint8 (one descriptor a row), got " + Describe(obj));
  return ToMat(py::reinterpret_borrow<py::array>(obj));
}

// The rows x 32 descriptors as a numpy array ((0, 32) when there are none).
py::array_t<uint8_t> DescriptorArray(const cv::Mat& d, int rows) {
  py::array_t<uint8_t> out({py::ssize_t(rows), py::ssize_t(kDescriptorBytes)});
  uint8_t* dst = out.mutable_data();
  for (int r = 0; r < rows; ++r)
    std::memcpy(dst + size_t(r) * kDescriptorBytes, d.ptr<uint8_t>(r), kDescriptorBytes);
  return out;
}

// The HLS C-sim (the csim backend, and mmio on the register model) and the Verilator model
// (rtl) keep process-wide state, so two frames must not run on them at once: every backend but
// golden is opened, run and closed under one lock, taken with the GIL released (a thread that
// waits for it holds no GIL; the holder may take the GIL).
std::unique_lock<std::mutex> Exclusive(const std::string& backend) {
  static std::mutex device;
  if (backend == "golden") return {};
  return std::unique_lock<std::mutex>(device);
}

std::unique_ptr<driver::Backend> OpenBackend(const std::string& backend,
                                             const std::string& device) {
  driver::BackendOptions options;
  options.device = device;
  return driver::MakeBackend(backend, options);
}

// Params::Check's line as a ValueError, before a backend is opened.
Params CheckedParams(int levels, int features, int threshold = Params{}.threshold,
                     int bins = Params{}.bins) {
  Params p;
  p.levels = levels;
  p.features = features;
  p.threshold = threshold;
  p.bins = bins;
  const std::string bad = p.Check();
  if (!bad.empty()) throw py::value_error(bad);
  return p;
}

py::tuple Detect(const py::handle& image, const std::string& backend, const std::string& device,
                 int levels, int features, int threshold, int bins) {
  const cv::Mat grey = GreyFrame(image, "image");
  const Params params = CheckedParams(levels, features, threshold, bins);
  const py::object keypoint = py::module_::import("cv2").attr("KeyPoint");
  driver::Detection d;
  {
    py::gil_scoped_release free;
    const std::unique_lock<std::mutex> lock = Exclusive(backend);
    d = OpenBackend(backend, device)->Detect(grey, params);
  }
  py::list keypoints;
  for (const golden::Keypoint& k : d.keypoints) {
    const cv::KeyPoint c = golden::ToCvKeyPoint(k, params.bins);
    keypoints.append(keypoint(c.pt.x, c.pt.y, c.size, c.angle, c.response, c.octave));
  }
  return py::make_tuple(keypoints, DescriptorArray(d.descriptors, int(d.keypoints.size())));
}

py::array_t<int32_t> Match(const py::handle& desc1, const py::handle& desc2, bool cross_check,
                           double ratio, int max_distance, bool one_to_one) {
  const cv::Mat query = Descriptors(desc1, "desc1"), train = Descriptors(desc2, "desc2");
  match::MatchOptions o;
  o.cross_check = cross_check;
  o.ratio = ratio;
  o.max_distance = max_distance;
  o.one_to_one = one_to_one;
  std::vector<match::Match> matches;
  {
    py::gil_scoped_release free;
    matches = match::MatchDescriptors(query, train, o);
  }
  py::array_t<int32_t> out({py::ssize_t(matches.size()), py::ssize_t(3)});
  auto m = out.mutable_unchecked<2>();
  for (size_t i = 0; i < matches.size(); ++i) {
    m(i, 0) = matches[i].query;
    m(i, 1) = matches[i].train;
    m(i, 2) = matches[i].distance;
  }
  return out;
}

// The stages of `kpaccel depth FRAME1 FRAME2 --calib FILE --baseline B` after the frames are
// read (sw/cli/cmd_depth.cc): the camera file (unreadable or invalid: status bad_calibration),
// the frame sizes (outside the accelerator's: bad_input; not the camera's or not equal: the
// pipeline's status), detection of both frames, depth::EstimateDepth.
depth::Result RunDepth(const cv::Mat& a, const cv::Mat& b, const std::string& camera_file,
                       const depth::Options& options, driver::Backend& backend,
                       const Params& params) {
  depth::Result r;
  calib::Camera camera;
  try {
    camera = calib::ReadCamera(camera_file);
  } catch (const std::runtime_error& e) {
    r.status = depth::Status::kBadCalibration;
    r.message = e.what();
    return r;
  }
  for (const cv::Mat* m : {&a, &b}) {
    const std::string bad = CheckFrameSize(m->cols, m->rows);
    if (!bad.empty()) {
      r.status = depth::Status::kBadInput;
      r.message = "frame: " + bad;
      return r;
    }
  }
  if (a.size() != b.size() || a.cols != camera.width || a.rows != camera.height)
    return depth::EstimateDepth(a, b, {}, {}, camera, options);
  const driver::Detection d1 = backend.Detect(a, params), d2 = backend.Detect(b, params);
  return depth::EstimateDepth(a, b, match::FeaturesFromKeypoints(d1.keypoints, d1.descriptors),
                              match::FeaturesFromKeypoints(d2.keypoints, d2.descriptors), camera,
                              options);
}

py::tuple Depth(const py::handle& img1, const py::handle& img2, const std::string& camera_file,
                double baseline, const std::string& method, bool subpixel,
                const std::string& backend, const std::string& device, int levels,
                int features) {
  const cv::Mat a = GreyFrame(img1, "img1"), b = GreyFrame(img2, "img2");
  depth::Options o;
  o.baseline = baseline;
  if (method == "essential")
    o.method = depth::Method::kEssential;
  else if (method == "fundamental")
    o.method = depth::Method::kFundamental;
  else
    throw py::value_error("method must be essential or fundamental, got '" + method + "'");
  o.subpixel.enabled = subpixel;
  const std::string bad = o.Check();
  if (!bad.empty()) throw py::value_error(bad);
  const Params params = CheckedParams(levels, features);
  depth::Result r;
  {
    py::gil_scoped_release free;
    const std::unique_lock<std::mutex> lock = Exclusive(backend);
    const std::unique_ptr<driver::Backend> be = OpenBackend(backend, device);
    r = RunDepth(a, b, camera_file, o, *be, params);
  }
  py::array_t<double> points({py::ssize_t(r.points.size()), py::ssize_t(3)});
  auto p = points.mutable_unchecked<2>();
  for (size_t i = 0; i < r.points.size(); ++i)
    for (int k = 0; k < 3; ++k) p(i, k) = r.points[i].X(k);
  return py::make_tuple(points, std::string(depth::StatusName(r.status)), r.message);
}

// The 4 x 4 matrix [R t; 0 0 0 1] of a pose.
py::array_t<double> PoseMatrix(const geometry::Pose& pose) {
  py::array_t<double> out({py::ssize_t(4), py::ssize_t(4)});
  auto m = out.mutable_unchecked<2>();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      m(r, c) = r == 3 ? (c == 3 ? 1.0 : 0.0) : (c == 3 ? pose.t(r) : pose.R(r, c));
  return out;
}

// `kpaccel localize --map MAP INPUT...` with detection on every frame (sw/cli/cmd_localize.cc):
// each frame detected with the backend and given to one map::Localizer, in order.
py::list Localize(const std::string& map_file, const py::iterable& frames,
                  const std::string& mode, int min_inliers, const std::string& backend,
                  const std::string& device, int levels, int features) {
  map::LocalizeOptions o;
  if (mode != "auto" && mode != "global")
    throw py::value_error("mode must be auto or global, got '" + mode + "'");
  o.tracking = mode == "auto";
  o.min_inliers = min_inliers;
  const Params params = CheckedParams(levels, features);
  // Held for the whole call, and released after the backend is closed (declared first).
  std::unique_lock<std::mutex> lock;
  std::unique_ptr<driver::Backend> be;
  std::unique_ptr<map::Localizer> loc;
  {
    py::gil_scoped_release free;
    lock = Exclusive(backend);
    be = OpenBackend(backend, device);
    const map::Map m = map::ReadMap(map_file);
    loc = std::make_unique<map::Localizer>(m, o);
  }
  const int width = loc->map().camera.width, height = loc->map().camera.height;
  py::list out;
  int n = 0;
  for (const py::handle frame : frames) {
    const std::string name = "frame " + std::to_string(n++);
    const cv::Mat grey = GreyFrame(frame, name);
    if (grey.cols != width || grey.rows != height)
      throw py::value_error(name + ": " + std::to_string(grey.cols) + "x" +
                            std::to_string(grey.rows) + ", the map's camera is " +
                            std::to_string(width) + "x" + std::to_string(height));
    map::FrameResult r;
    {
      py::gil_scoped_release free;
      const driver::Detection d = be->Detect(grey, params);
      r = loc->Process(match::FeaturesFromKeypoints(d.keypoints, d.descriptors));
    }
    out.append(py::make_tuple(PoseMatrix(r.pose), r.valid));
  }
  return out;
}

}  // namespace
}  // namespace kpa::python

PYBIND11_MODULE(kpaccel, m) {
  using namespace kpa::python;
  namespace kd = kpa::driver;
  m.doc() =
      "The kpaccel host library: ORB-class keypoints on the accelerator's backends, Hamming "
      "matching, two-view metric depth and localization in a map. Frames are 2-D uint8 numpy "
      "arrays (grey).";
  m.attr("backends") = kd::BackendNames(/*with_device=*/true);

  m.def("detect", &Detect, py::arg("image"), py::arg("backend") = "golden",
        py::arg("device") = "", py::arg("levels") = 8, py::arg("features") = 1000,
        py::arg("threshold") = kpa::Params{}.threshold, py::arg("bins") = kpa::kDefaultBins,
        "detect(image, backend='golden', device='', levels=8, features=1000, threshold=20, "
        "bins=64) -> (keypoints, descriptors)\n\n"
        "Keypoints of a grey frame (2-D uint8 array, 32x32 to 1920x1080) as a list of "
        "cv2.KeyPoint in canonical order (level, y, x), as cv::ORB writes them (pt in level-0 "
        "pixels, size 31 * scale, angle of the angle bin, response the FAST score, octave the "
        "level), and their descriptors, an N x 32 uint8 array. backend: golden, csim, rtl, or "
        "mmio with device (/dev/uioN, /dev/mem:REGS:MEM:BYTES, model:DIR; empty: $KPA_DEVICE). "
        "ValueError for a wrong frame or parameter; RuntimeError when the device fails.");

  m.def("match", &Match, py::arg("desc1"), py::arg("desc2"), py::arg("cross_check") = true,
        py::arg("ratio") = 0.0, py::arg("max_distance") = 256, py::arg("one_to_one") = true,
        "match(desc1, desc2, cross_check=True, ratio=0.0, max_distance=256, one_to_one=True) "
        "-> N x 3 int32 array\n\n"
        "Brute-force Hamming matching of two N x 32 uint8 descriptor sets: rows (queryIdx in "
        "desc1, trainIdx in desc2, distance in bits) in increasing queryIdx. ratio: Lowe's test "
        "(0 = off); max_distance: keep distance <= it (256 = off); one_to_one: one query a "
        "train descriptor, the closest. With the defaults the rows are those of "
        "cv2.BFMatcher(cv2.NORM_HAMMING, crossCheck=True).match(desc1, desc2).");

  m.def("depth", &Depth, py::arg("img1"), py::arg("img2"), py::arg("camera_file"),
        py::kw_only(), py::arg("baseline"), py::arg("method") = "essential",
        py::arg("subpixel") = true, py::arg("backend") = "golden", py::arg("device") = "",
        py::arg("levels") = 8, py::arg("features") = 1000,
        "depth(img1, img2, camera_file, *, baseline, method='essential', subpixel=True, "
        "backend='golden', device='', levels=8, features=1000) -> (points, status, message)\n\n"
        "Metric depth of the keypoints matched between two grey frames of one moving camera, "
        "as `kpaccel depth FRAME1 FRAME2 --calib camera_file --baseline B` computes it: points "
        "an N x 3 float64 array (X, Y, Z in metres in camera 1: x right, y down, z forward), "
        "status its name (ok, low_parallax, no_parallax, too_few_matches, bad_calibration, ...: "
        "docs/depth.md) and message its one line. baseline: metres the camera moved; method: "
        "essential (5-point) or fundamental (8-point).");

  m.def("localize", &Localize, py::arg("map_file"), py::arg("frames"), py::kw_only(),
        py::arg("mode") = "auto", py::arg("min_inliers") = kpa::map::LocalizeOptions{}.min_inliers,
        py::arg("backend") = "golden", py::arg("device") = "", py::arg("levels") = 8,
        py::arg("features") = 1000,
        "localize(map_file, frames, *, mode='auto', min_inliers=30, backend='golden', "
        "device='', levels=8, features=1000) -> [(pose, valid), ...]\n\n"
        "The pose of every frame (an iterable of grey frames of the map's camera size, in "
        "order) in a map written by `kpaccel map build`, as `kpaccel localize` finds it: per "
        "frame a 4 x 4 float64 map-to-camera matrix [R t; 0 0 0 1] (X_cam = R X_map + t) and "
        "whether it is valid (at least min_inliers PnP inliers). mode: auto tracks after a "
        "valid frame, global matches every frame against the whole map.");
}
