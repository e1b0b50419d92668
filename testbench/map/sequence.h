// The synthetic sequence (sw/scene/sequence.h) as the localization tests, the benchmark and
// the trajectory plot use it, with their helpers: the calibration of its camera and the error
// of an estimated pose. Library kpa_map_sequence.
#pragma once

#include "sw/calib/calib.h"
#include "sw/map/map.h"
#include "sw/scene/sequence.h"

namespace kpa::testbench {

using scene::KeyframeIndices;
using scene::MakeSequence;
using scene::PoseInMap;
using scene::RenderFrame;
using scene::RenderUnrelatedFrame;
using scene::Sequence;
using scene::SequenceOptions;

calib::Camera CalibCamera(const scene::Camera& c);

// Errors of an estimated pose against the true one: camera centre distance (metres) and the
// angle of R_est * R_true^T (degrees).
void PoseError(const map::Pose& estimate, const map::Pose& truth, double* translation,
               double* rotation_deg);

}  // namespace kpa::testbench
