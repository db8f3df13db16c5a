// `rigcal calibrate DATASET [--target FILE] [--intrinsics camchain.yaml]
//                  [--observations DIR] [--models M0 M1 ...] [--model auto|A|B|C]
//                  [--motion-pairs consecutive|large-rotation] [--threads N] --out OUTDIR`
// The main job: detect (or read observations), intrinsics, board poses,
// Models A/B/C for every camera pair, recommendation, and the outputs of
// README, "Conventions" (camchain.yaml, results.json, report.html, plus one
// OpenCV-style stereo file per pair), each written atomically.
// Exit: 0 calibrated; 2 bad usage / unusable input (nothing written);
// 3 extrinsics not determinable (only results.json, with the diagnosis).
#pragma once

namespace rigcal::cli {

int RunCalibrate(int argc, char** argv);

}  // namespace rigcal::cli
