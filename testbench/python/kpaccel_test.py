"""Tests of the Python module kpaccel (python/kpaccel.cc), one unittest class a CTest test.

Run by testbench/python/CMakeLists.txt as `python3 kpaccel_test.py CLASS` with PYTHONPATH the
module's build folder and these environment variables:
  KPACCEL          the built kpaccel executable: the reference for depth, localize, errors
  KPA_SAMPLE_DATA  Debian's opencv-doc sample images
  KPA_README       README.md, whose Python example ReadmeExample runs
  KPA_BUILD_DIR    the build folder, which Install installs from (component python)
  CMAKE_COMMAND    the cmake that configured it
"""

import csv
import fcntl
import os
import re
import subprocess
import sys
import tempfile
import threading
import unittest

import cv2
import numpy as np

import kpaccel

KPACCEL = os.environ.get("KPACCEL", "")
DATA = os.environ.get("KPA_SAMPLE_DATA", "/usr/share/doc/opencv-doc/examples/data")


def sample(name):
    """A sample image as grey, or the test fails."""
    img = cv2.imread(os.path.join(DATA, name), cv2.IMREAD_GRAYSCALE)
    if img is None:
        raise AssertionError("cannot read sample image %s in %s (opencv-doc)" % (name, DATA))
    return img


def run_cli(args, cwd):
    """Runs the kpaccel executable; returns (exit status, stdout, stderr)."""
    if not os.access(KPACCEL, os.X_OK):
        raise AssertionError("KPACCEL=%r is not the kpaccel executable" % KPACCEL)
    p = subprocess.run([KPACCEL] + args, cwd=cwd, capture_output=True, text=True, timeout=120)
    return p.returncode, p.stdout, p.stderr


def keypoint_fields(kp):
    return (kp.pt[0], kp.pt[1], kp.size, kp.angle, kp.response, kp.octave, kp.class_id)


def orb_for(levels, features, threshold):
    """cv::ORB as the golden contract fixes it: ORB::create(N, 1.2f, n, 31, 0, 2, FAST_SCORE,
    31, t) (docs/golden.md)."""
    return cv2.ORB_create(nfeatures=features, scaleFactor=1.2, nlevels=levels, edgeThreshold=31,
                          firstLevel=0, WTA_K=2, scoreType=cv2.ORB_FAST_SCORE, patchSize=31,
                          fastThreshold=threshold)


class Detect(unittest.TestCase):
    """kpaccel.detect against cv2.ORB and across the backends; its errors."""

    def check_against_orb(self, img, levels, features, threshold, bins):
        kps, desc = kpaccel.detect(img, levels=levels, features=features, threshold=threshold,
                                   bins=bins)
        self.assertTrue(all(isinstance(k, cv2.KeyPoint) for k in kps))
        self.assertEqual(desc.dtype, np.uint8)
        self.assertEqual(desc.shape, (len(kps), 32))
        self.assertGreater(len(kps), 100)
        # Canonical order: level, then y, then x.
        order = [(k.octave, k.pt[1], k.pt[0]) for k in kps]
        self.assertEqual(order, sorted(order))

        orb = orb_for(levels, features, threshold)
        ref_kps, ref_desc = orb.detectAndCompute(img, None)
        ref = sorted(ref_kps, key=lambda k: (k.octave, k.pt[1], k.pt[0]))
        # The keypoint set of cv::ORB, bit for bit: position, size, score and level.
        self.assertEqual([(k.pt[0], k.pt[1], k.size, k.response, k.octave) for k in kps],
                         [(k.pt[0], k.pt[1], k.size, k.response, k.octave) for k in ref])
        # The angle is that of the keypoint's angle bin: within half a bin of ORB's continuous
        # angle, or at most 0.1 degree more next to a bin boundary (docs/golden.md).
        half_bin = 360.0 / bins / 2
        for k, r in zip(kps, ref):
            self.assertEqual(k.angle, round(k.angle / (360.0 / bins)) * (360.0 / bins))
            diff = (k.angle - r.angle + 180.0) % 360.0 - 180.0
            self.assertLessEqual(abs(diff), half_bin + 0.1, (keypoint_fields(k), r.angle))
        # The descriptors are cv::ORB's own at those angles: ORB.compute on the keypoints
        # keeps every one, in order, and gives the same bytes.
        again, computed = orb.compute(img, kps)
        self.assertEqual([keypoint_fields(k) for k in again], [keypoint_fields(k) for k in kps])
        self.assertTrue(np.array_equal(computed, desc))
        # detectAndCompute's own descriptors are computed at the continuous angles: rows equal
        # only where the angle happens to round the same way (reported, not asserted).
        by_pos = {(k.pt[0], k.pt[1], k.octave): i for i, k in enumerate(ref_kps)}
        same = sum(np.array_equal(desc[i], ref_desc[by_pos[(k.pt[0], k.pt[1], k.octave)]])
                   for i, k in enumerate(kps))
        print("levels %d features %d threshold %d bins %d: %d keypoints == cv2.ORB's; %d of "
              "them with detectAndCompute's descriptor row (continuous angle)"
              % (levels, features, threshold, bins, len(kps), same))
        return kps, desc

    def test_golden_is_cv2_orb(self):
        # A 640x480 crop of graf1.png (800x640), passed as a view: rows 800 bytes apart.
        view = sample("graf1.png")[:480, :640]
        self.assertFalse(view.flags["C_CONTIGUOUS"])
        kps, desc = self.check_against_orb(view, levels=8, features=1000, threshold=20, bins=64)
        same_kps, same_desc = kpaccel.detect(np.ascontiguousarray(view))
        self.assertEqual([keypoint_fields(k) for k in same_kps], [keypoint_fields(k) for k in kps])
        self.assertTrue(np.array_equal(same_desc, desc))
        self.check_against_orb(sample("left01.jpg"), levels=3, features=300, threshold=12, bins=32)

    def assert_same_detection(self, a, b, what):
        self.assertEqual([keypoint_fields(k) for k in a[0]], [keypoint_fields(k) for k in b[0]],
                         what)
        self.assertTrue(np.array_equal(a[1], b[1]), what)

    def test_backends_equal_golden(self):
        self.assertEqual(sorted(kpaccel.backends), ["csim", "golden", "mmio", "rtl"])
        img = sample("graf1.png")[:480, :640]
        golden = kpaccel.detect(img)
        self.assert_same_detection(kpaccel.detect(img, backend="csim"), golden, "csim")
        with tempfile.TemporaryDirectory() as d:
            # The mmio backend on the C-sim register model (files in d, 64 MiB of memory).
            mmio = kpaccel.detect(img, backend="mmio", device="model:%s:%d" % (d, 64 << 20))
            self.assert_same_detection(mmio, golden, "mmio on model:DIR")
        # The Verilator model of the RTL, on a small frame (some 5 s for 640x480).
        small = img[100:196, 200:328]
        rtl = kpaccel.detect(small, backend="rtl", levels=3, features=200)
        self.assertGreater(len(rtl[0]), 10)
        self.assert_same_detection(rtl, kpaccel.detect(small, levels=3, features=200), "rtl")

    def test_threads(self):
        # Frames detected from several threads at once, csim among them (its C-sim runs one
        # frame at a time), give each thread the result of a single call.
        img = sample("graf1.png")[100:260, 200:400]
        want = {b: kpaccel.detect(img, backend=b) for b in ("golden", "csim")}
        results = {}

        def work(i, backend):
            results[i] = (backend, kpaccel.detect(img, backend=backend))

        threads = [threading.Thread(target=work, args=(i, b))
                   for i, b in enumerate(["csim", "csim", "golden", "csim", "golden"])]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        self.assertEqual(len(results), len(threads))
        for backend, got in results.values():
            self.assert_same_detection(got, want[backend], backend + " in a thread")
        self.assert_same_detection(want["csim"], want["golden"], "csim")

    def test_frames_other_than_2d_uint8_are_refused(self):
        img = sample("left01.jpg")
        cases = [
            (img.astype(np.float32), "float32 array of shape (480, 640)"),
            (np.dstack([img, img, img]), "uint8 array of shape (480, 640, 3)"),
            (img.astype(np.int8), "int8 array of shape (480, 640)"),
            (img.astype(bool), "bool array of shape (480, 640)"),
            (img[0], "uint8 array of shape (640,)"),
            (img.tolist(), "got list"),
        ]
        for bad, says in cases:
            with self.assertRaises(ValueError) as e:
                kpaccel.detect(bad)
            self.assertIn("image must be a 2-D numpy array of uint8", str(e.exception))
            self.assertIn(says, str(e.exception))

    def test_driver_errors_keep_their_line(self):
        img = sample("left01.jpg")
        for kwargs, line in [({"levels": 9}, "levels must be 1..8, got 9"),
                             ({"features": 0}, "features must be 1..65535, got 0"),
                             ({"threshold": 0}, "threshold must be 1..255, got 0"),
                             ({"bins": 48}, "bins must be 32 or 64, got 48")]:
            with self.assertRaises(ValueError) as e:
                kpaccel.detect(img, **kwargs)
            self.assertEqual(str(e.exception), line)
        with self.assertRaises(ValueError) as e:
            kpaccel.detect(np.zeros((16, 16), np.uint8))
        self.assertEqual(str(e.exception), "frame must be 32x32 to 1920x1080, got 16x16")

        saved = os.environ.pop("KPA_DEVICE", None)
        try:
            with tempfile.TemporaryDirectory() as d:
                png = os.path.join(d, "f.png")
                cv2.imwrite(png, img)
                # What MakeBackend refuses: ValueError with the line the CLI prints.
                for backend, device in [("nope", ""), ("golden", "model:" + d), ("mmio", "")]:
                    with self.assertRaises(ValueError) as e:
                        kpaccel.detect(img, backend=backend, device=device)
                    args = ["detect", png, "--backend", backend, "--out", "o.yml"]
                    rc, _, err = run_cli(args + (["--device", device] if device else []), d)
                    self.assertEqual(err, "kpaccel detect: %s\n" % e.exception, backend)
                # A device that cannot be opened: RuntimeError.
                with self.assertRaises(RuntimeError) as e:
                    kpaccel.detect(img, backend="mmio", device="/dev/uio99")
                self.assertIn("/dev/uio99", str(e.exception))
                # A device another holder has (its lock, DIR/regs.bin, held here): RuntimeError
                # with the line the CLI prints for it.
                device = "model:%s:%d" % (d, 64 << 20)
                kpaccel.detect(img, backend="mmio", device=device)  # creates DIR/regs.bin
                with open(os.path.join(d, "regs.bin"), "rb") as held:
                    fcntl.flock(held, fcntl.LOCK_EX | fcntl.LOCK_NB)
                    with self.assertRaises(RuntimeError) as e:
                        kpaccel.detect(img, backend="mmio", device=device)
                    self.assertIn("is busy", str(e.exception))
                    rc, _, err = run_cli(["detect", png, "--backend", "mmio", "--device", device,
                                          "--out", "o.yml"], d)
                    self.assertEqual((rc, err), (1, "kpaccel detect: %s\n" % e.exception))
                # Free again: the device detects.
                self.assert_same_detection(kpaccel.detect(img, backend="mmio", device=device),
                                           kpaccel.detect(img), "mmio after the holder")
        finally:
            if saved is not None:
                os.environ["KPA_DEVICE"] = saved


def reference_match(d1, d2, cross_check, ratio, max_distance, one_to_one):
    """sw/match's stages written with cv2.BFMatcher: nearest train descriptor of each query
    (knnMatch, k = 2), Lowe's ratio, the distance cut, cross-check against the nearest query of
    each train descriptor, then per train descriptor the closest query (lowest on a tie)."""
    bf = cv2.BFMatcher(cv2.NORM_HAMMING, crossCheck=False)
    knn = bf.knnMatch(d1, d2, k=2)
    train_best = {m.queryIdx: m.trainIdx for m in bf.match(d2, d1)}
    kept = []
    for q, pair in enumerate(knn):
        best = pair[0]
        if ratio > 0 and len(pair) > 1 and not best.distance < ratio * pair[1].distance:
            continue
        if best.distance > max_distance:
            continue
        if cross_check and train_best[best.trainIdx] != q:
            continue
        kept.append((q, best.trainIdx, int(best.distance)))
    if one_to_one:
        owner = {}
        for k, (q, t, dist) in enumerate(kept):
            if t not in owner or dist < kept[owner[t]][2]:
                owner[t] = k
        kept = [m for k, m in enumerate(kept) if owner[m[1]] == k]
    return np.array(kept, dtype=np.int32).reshape(-1, 3)


class Match(unittest.TestCase):
    """kpaccel.match against cv2.BFMatcher on a stereo pair."""

    @classmethod
    def setUpClass(cls):
        cls.d1 = kpaccel.detect(sample("left01.jpg"))[1]
        cls.d2 = kpaccel.detect(sample("right01.jpg"))[1]

    def test_default_is_bfmatcher_cross_check(self):
        m = kpaccel.match(self.d1, self.d2)
        self.assertEqual(m.dtype, np.int32)
        bf = cv2.BFMatcher(cv2.NORM_HAMMING, crossCheck=True).match(self.d1, self.d2)
        want = np.array([(x.queryIdx, x.trainIdx, x.distance) for x in bf], dtype=np.int32)
        self.assertGreater(len(want), 200)
        self.assertTrue(np.array_equal(m, want))
        self.assertTrue(np.array_equal(kpaccel.match(self.d1, self.d2, cross_check=True), want))

    def test_without_cross_check_is_bfmatcher(self):
        m = kpaccel.match(self.d1, self.d2, cross_check=False, one_to_one=False)
        bf = cv2.BFMatcher(cv2.NORM_HAMMING, crossCheck=False).match(self.d1, self.d2)
        want = np.array([(x.queryIdx, x.trainIdx, x.distance) for x in bf], dtype=np.int32)
        self.assertEqual(len(want), len(self.d1))
        self.assertTrue(np.array_equal(m, want))

    def test_filters(self):
        for cc, ratio, dist, oto in [(False, 0.8, 256, False), (False, 0, 40, False),
                                     (False, 0, 256, True), (True, 0.8, 64, True),
                                     (True, 0.7, 50, False)]:
            m = kpaccel.match(self.d1, self.d2, cross_check=cc, ratio=ratio, max_distance=dist,
                              one_to_one=oto)
            want = reference_match(self.d1, self.d2, cc, ratio, dist, oto)
            self.assertGreater(len(want), 50)
            self.assertTrue(np.array_equal(m, want), (cc, ratio, dist, oto))

    def test_empty_and_wrong_input(self):
        empty = np.zeros((0, 32), np.uint8)
        self.assertEqual(kpaccel.match(empty, self.d2).shape, (0, 3))
        self.assertEqual(kpaccel.match(self.d1, empty).shape, (0, 3))
        for bad, says in [(self.d1[:, :16], "uint8 array of shape (%d, 16)" % len(self.d1)),
                          (self.d1.astype(np.float32), "float32 array"),
                          (self.d1.reshape(-1), "uint8 array of shape (%d,)" % self.d1.size)]:
            with self.assertRaises(ValueError) as e:
                kpaccel.match(bad, self.d2)
            self.assertIn("desc1 must be an N x 32 numpy array of uint8", str(e.exception))
            self.assertIn(says, str(e.exception))
        with self.assertRaises(ValueError) as e:
            kpaccel.match(self.d1, self.d2, ratio=1.5)
        self.assertIn("ratio", str(e.exception))
        with self.assertRaises(ValueError) as e:
            kpaccel.match(self.d1, self.d2, max_distance=300)
        self.assertIn("distance", str(e.exception))


def write_camera(path, width, height, K):
    fs = cv2.FileStorage(path, cv2.FILE_STORAGE_WRITE)
    fs.write("image_width", width)
    fs.write("image_height", height)
    fs.write("camera_matrix", np.array(K, dtype=np.float64))
    fs.write("distortion_coefficients", np.zeros((1, 5), np.float64))
    fs.release()


class Depth(unittest.TestCase):
    """kpaccel.depth against `kpaccel depth` on the demo's pair (a box at 2 m before a wall at
    4 m, the camera moved 0.1 m sideways)."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.dir = cls.tmp.name
        rc, out, err = run_cli(["demo", "--out", "demo"], cls.dir)
        assert rc == 0, out + err
        cls.f1 = os.path.join(cls.dir, "demo", "frame1.png")
        cls.f2 = os.path.join(cls.dir, "demo", "frame2.png")
        cls.img1 = cv2.imread(cls.f1, cv2.IMREAD_GRAYSCALE)
        cls.img2 = cv2.imread(cls.f2, cv2.IMREAD_GRAYSCALE)
        # The demo's camera (sw/scene/scene.h), in the layout of OpenCV's calibration sample.
        cls.camera = os.path.join(cls.dir, "camera.yml")
        write_camera(cls.camera, 640, 480, [[951, 0, 319.5], [0, 951, 239.5], [0, 0, 1]])

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def cli_depth(self, f1, f2, camera, flags, out):
        """`kpaccel depth`'s status, message and points (points.csv: X, Y, Z as %.9g)."""
        rc, stdout, err = run_cli(["depth", f1, f2, "--calib", camera, "--out", out] + flags,
                                  self.dir)
        first = stdout.splitlines()[0]
        status, message = re.match(r"status (\w+): (.*)$", first).groups()
        rows = []
        csv_path = os.path.join(self.dir, out, "points.csv")
        if os.path.exists(csv_path):
            with open(csv_path) as f:
                rows = [r[4:7] for r in csv.reader(f)][1:]
        return rc, status, message, rows

    def check(self, img1, img2, f1, f2, camera, flags, out, **kwargs):
        points, status, message = kpaccel.depth(img1, img2, camera, **kwargs)
        rc, cli_status, cli_message, rows = self.cli_depth(f1, f2, camera, flags, out)
        self.assertEqual((status, message), (cli_status, cli_message))
        self.assertEqual(points.dtype, np.float64)
        self.assertEqual(points.shape, (len(rows), 3))
        self.assertEqual([["%.9g" % v for v in p] for p in points], rows)
        return points, status

    def test_demo_pair_as_the_cli(self):
        points, status = self.check(self.img1, self.img2, self.f1, self.f2, self.camera,
                                    ["--baseline", "0.1"], "d1", baseline=0.1)
        self.assertEqual(status, "ok")
        self.assertGreater(len(points), 200)
        # Box at 2 m and wall at 4 m: every depth between, the median on one of them.
        z = points[:, 2]
        self.assertTrue(np.all((z > 1.8) & (z < 4.4)), (z.min(), z.max()))
        self.assertTrue(abs(np.median(z) - 2) < 0.05 or abs(np.median(z) - 4) < 0.1)
        print("demo pair: %d points, status %s, median depth %.3f m"
              % (len(points), status, np.median(z)))

    def test_options_as_the_cli(self):
        options = dict(baseline=0.1, method="fundamental", subpixel=False, levels=6,
                       features=1500)
        points, status = self.check(self.img1, self.img2, self.f1, self.f2, self.camera,
                                    ["--baseline", "0.1", "--method", "fundamental",
                                     "--subpixel", "off", "--levels", "6", "--features", "1500"],
                                    "d2", **options)
        self.assertEqual(status, "ok")
        # The csim backend gives the golden backend's points.
        csim = kpaccel.depth(self.img1, self.img2, self.camera, backend="csim", **options)
        self.assertEqual(csim[1], "ok")
        self.assertTrue(np.array_equal(csim[0], points))

    def test_statuses_as_the_cli(self):
        # The same frame twice: no parallax.
        _, status = self.check(self.img1, self.img1, self.f1, self.f1, self.camera,
                               ["--baseline", "0.1"], "d3", baseline=0.1)
        self.assertEqual(status, "no_parallax")
        # Frames of two sizes; frames of another size than the camera's; a frame smaller than
        # the accelerator takes.
        crop, tiny = os.path.join(self.dir, "crop.png"), os.path.join(self.dir, "tiny.png")
        cv2.imwrite(crop, self.img2[:400, :600])
        cv2.imwrite(tiny, self.img2[:20, :20])
        _, status = self.check(self.img1, self.img2[:400, :600], self.f1, crop, self.camera,
                               ["--baseline", "0.1"], "d4", baseline=0.1)
        self.assertEqual(status, "size_mismatch")
        _, status = self.check(self.img2[:400, :600], self.img2[:400, :600], crop, crop,
                               self.camera, ["--baseline", "0.1"], "d6", baseline=0.1)
        self.assertEqual(status, "bad_calibration")
        _, status = self.check(self.img1, self.img2[:20, :20], self.f1, tiny, self.camera,
                               ["--baseline", "0.1"], "d7", baseline=0.1)
        self.assertEqual(status, "bad_input")
        # A camera file that is not there.
        missing = os.path.join(self.dir, "none.yml")
        _, status = self.check(self.img1, self.img2, self.f1, self.f2, missing,
                               ["--baseline", "0.1"], "d5", baseline=0.1)
        self.assertEqual(status, "bad_calibration")

    def test_wrong_arguments(self):
        with self.assertRaises(ValueError) as e:
            kpaccel.depth(self.img1.astype(np.float32), self.img2, self.camera, baseline=0.1)
        self.assertIn("img1 must be a 2-D numpy array of uint8", str(e.exception))
        with self.assertRaises(ValueError) as e:
            kpaccel.depth(self.img1, np.dstack([self.img2] * 3), self.camera, baseline=0.1)
        self.assertIn("img2 must be a 2-D numpy array of uint8", str(e.exception))
        with self.assertRaises(ValueError) as e:
            kpaccel.depth(self.img1, self.img2, self.camera, baseline=-1)
        self.assertIn("baseline must be >= 0 metres", str(e.exception))
        with self.assertRaises(ValueError) as e:
            kpaccel.depth(self.img1, self.img2, self.camera, baseline=0.1, method="3-point")
        self.assertEqual(str(e.exception), "method must be essential or fundamental, got '3-point'")
        with self.assertRaises(TypeError):
            kpaccel.depth(self.img1, self.img2, self.camera)  # baseline is required


class Localize(unittest.TestCase):
    """kpaccel.localize against `kpaccel localize` in a map of `kpaccel map build`, on the
    synthetic sequence of `kpaccel scene render`."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.dir = cls.tmp.name
        rc, out, err = run_cli(["scene", "render", "--out", "seq", "--frames", "12",
                                "--keyframes", "3"], cls.dir)
        assert rc == 0, out + err
        with open(os.path.join(cls.dir, "seq", "keyframes.txt")) as f:
            keyframes = f.read().split()
        with open(os.path.join(cls.dir, "seq", "baseline.txt")) as f:
            baseline = f.read().strip()
        cls.camera = os.path.join("seq", "camera.yml")
        rc, out, err = run_cli(["map", "build"] + keyframes + ["--calib", cls.camera,
                               "--baseline", baseline, "--out", "seq/map.yml"], cls.dir)
        assert rc == 0, out + err
        cls.map = os.path.join(cls.dir, "seq", "map.yml")
        cls.files = sorted(os.path.join("seq", "frames", f)
                           for f in os.listdir(os.path.join(cls.dir, "seq", "frames")))
        cls.frames = [cv2.imread(os.path.join(cls.dir, f), cv2.IMREAD_GRAYSCALE)
                      for f in cls.files]

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def cli_trajectory(self, flags, out):
        """`kpaccel localize`'s CSV: per frame (valid, t, quaternion w x y z)."""
        rc, stdout, err = run_cli(["localize", "--map", self.map, "--calib", self.camera] +
                                  self.files + ["--out", out] + flags, self.dir)
        self.assertEqual(rc, 0, stdout + err)
        with open(os.path.join(self.dir, out)) as f:
            rows = list(csv.DictReader(f))
        return [(r["valid"] == "1", [r[k] for k in ("tx", "ty", "tz")],
                 [r[k] for k in ("qw", "qx", "qy", "qz")]) for r in rows]

    def check(self, result, cli):
        self.assertEqual(len(result), len(cli))
        for n, ((pose, valid), (cli_valid, t, q)) in enumerate(zip(result, cli)):
            self.assertEqual(pose.shape, (4, 4))
            self.assertEqual(valid, cli_valid, "frame %d" % n)
            if not valid:
                continue
            self.assertEqual(pose[3].tolist(), [0, 0, 0, 1])
            R = pose[:3, :3]
            self.assertTrue(np.allclose(R @ R.T, np.eye(3), atol=1e-9))
            self.assertEqual(["%.6f" % v for v in pose[:3, 3]], t, "frame %d" % n)
            # The CSV's quaternion of R, to its 8 decimals.
            w = np.sqrt(max(0.0, 1 + np.trace(R))) / 2
            qv = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]]) / (4 * w)
            self.assertTrue(np.allclose([w] + qv.tolist(), [float(x) for x in q], atol=2e-8),
                            "frame %d" % n)

    def test_every_frame_as_the_cli(self):
        result = kpaccel.localize(self.map, self.frames)
        cli = self.cli_trajectory([], "traj.csv")
        self.check(result, cli)
        valid = sum(v for _, v in result)
        self.assertGreaterEqual(valid, len(result) - 2)
        print("localize: %d of %d frames valid, as kpaccel localize" % (valid, len(result)))

    def test_options_as_the_cli(self):
        # Global matching on every frame, other detection options, a 3-D array of frames.
        stack = np.stack(self.frames[:6])
        result = kpaccel.localize(self.map, stack, mode="global", min_inliers=40, levels=6,
                                  features=800)
        self.files, files = self.files[:6], self.files
        try:
            cli = self.cli_trajectory(["--mode", "global", "--min-inliers", "40", "--levels",
                                       "6", "--features", "800"], "traj-global.csv")
        finally:
            self.files = files
        self.check(result, cli)
        self.assertEqual(kpaccel.localize(self.map, []), [])

    def test_wrong_arguments(self):
        with self.assertRaises(ValueError) as e:
            kpaccel.localize(self.map, [self.frames[0], self.frames[1][:200]])
        self.assertEqual(str(e.exception), "frame 1: 640x200, the map's camera is 640x480")
        with self.assertRaises(ValueError) as e:
            kpaccel.localize(self.map, [self.frames[0].astype(np.float64)])
        self.assertIn("frame 0 must be a 2-D numpy array of uint8", str(e.exception))
        with self.assertRaises(ValueError) as e:
            kpaccel.localize(self.map, self.frames, mode="tracking")
        self.assertEqual(str(e.exception), "mode must be auto or global, got 'tracking'")
        with self.assertRaises(ValueError) as e:
            kpaccel.localize(self.map, self.frames, min_inliers=2)
        self.assertEqual(str(e.exception), "min inliers must be >= 4")
        with self.assertRaises(RuntimeError) as e:
            kpaccel.localize(os.path.join(self.dir, "none.yml"), self.frames)
        self.assertIn("none.yml", str(e.exception))


class ReadmeExample(unittest.TestCase):
    """The Python example of README.md, between "<!-- python-example" and
    "<!-- end python-example -->" (its indented lines), runs as written."""

    def test_readme_example_runs(self):
        with open(os.environ["KPA_README"]) as f:
            text = f.read()
        block = re.search(r"<!-- python-example.*?-->\n(.*?)<!-- end python-example -->", text,
                          re.S)
        self.assertIsNotNone(block, "no python-example block in README.md")
        lines = [l[4:] for l in block.group(1).splitlines() if l.startswith("    ")]
        self.assertGreaterEqual(len(lines), 3)
        with tempfile.TemporaryDirectory() as d:
            p = subprocess.run([sys.executable, "-c", "\n".join(lines)], cwd=d,
                               capture_output=True, text=True, timeout=60)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        print(p.stdout, end="")


class Install(unittest.TestCase):
    """cmake --install of the component python puts a module into the prefix that imports and
    detects from there."""

    def test_installed_module_imports(self):
        build = os.environ["KPA_BUILD_DIR"]
        with tempfile.TemporaryDirectory() as prefix:
            p = subprocess.run([os.environ["CMAKE_COMMAND"], "--install", build, "--prefix",
                                prefix, "--component", "python"], capture_output=True, text=True)
            self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
            modules = [os.path.join(root, f) for root, _, files in os.walk(prefix)
                       for f in files]
            self.assertEqual(len(modules), 1, modules)
            folder = os.path.dirname(modules[0])
            self.assertTrue(os.path.basename(modules[0]).startswith("kpaccel."), modules)
            code = ("import kpaccel, numpy; print(kpaccel.__file__); "
                    "print(len(kpaccel.detect(numpy.full((64, 64), 7, numpy.uint8))[0]))")
            env = dict(os.environ, PYTHONPATH=folder)
            p = subprocess.run([sys.executable, "-c", code], env=env, cwd=prefix,
                               capture_output=True, text=True)
            self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
            self.assertEqual(p.stdout.splitlines(), [modules[0], "0"])
            print("installed %s" % os.path.relpath(modules[0], prefix))


if __name__ == "__main__":
    unittest.main(verbosity=2)
