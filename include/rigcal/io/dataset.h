// Discovery of a dataset folder's cameras and frames (README, "Conventions",
// "Dataset folder"). Only names are looked at; images are not opened, so an
// unreadable image is found here and reported later by whoever decodes it.
//
// Images are files with the extensions png, jpg, jpeg, pgm, ppm, bmp, tif,
// tiff (any letter case). Hidden files (name starting with '.') never count.
// The layout is chosen in this order:
//  1. Camera folders: subfolders named cam0, cam1, ... (cam + number without
//     leading zeros). They must be numbered contiguously from cam0. A camera
//     folder without images but with a `data/` subfolder of images (EuRoC's
//     cam0/data/) uses that subfolder. Frame id = file stem; images of
//     different cameras with the same stem form one frame. Other subfolders
//     and images directly in DIR are left out and listed in `skipped`.
//  2. Flat folder: images directly in DIR named PREFIX + number (left7.jpg,
//     right07.jpg, img_0012.png). One camera per prefix, cameras ordered
//     alphabetically by prefix (left = cam0, right = cam1); a camera's name is
//     its prefix ("cam<index>" when the prefix is empty, i.e. pure-number
//     names). Frame id = the number without leading zeros, so left07 and
//     right7 pair. Images with no trailing number (left.jpg) are skipped.
//     Subfolders are left out and listed in `skipped`.
//  3. Other subfolders: when DIR has neither cam<N> folders nor images, every
//     subfolder that directly contains images is one camera, ordered by name
//     (numeric-aware); frames pair by stem as in 1.
// Within one camera, two images with the same frame id (left7.jpg and
// left07.jpg, or a.png and a.jpg) keep the first name in sorted order; the
// other is skipped. Non-image files inside camera folders are skipped with
// the reason; non-image files directly in DIR (target.yaml, README, ...) are
// ignored silently.
#pragma once

#include <string>

#include "rigcal/data/dataset.h"

namespace rigcal {

// Finds the cameras and frames of the dataset folder `dir` (layouts above).
// Throws InputError naming the folder and the fix when `dir` does not exist,
// is not a folder or cannot be listed; when it holds no camera folders and no
// images; when camera folders are not numbered contiguously from cam0; and
// when a camera folder holds no images.
Dataset DiscoverDataset(const std::string& dir);

}  // namespace rigcal
