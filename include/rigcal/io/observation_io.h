// Observation CSV files, one per camera (the output of `rigcal detect` and the
// input of `rigcal calibrate --observations DIR`):
//
//   # rigcal observations v1
//   # camera: cam0
//   # image_size: 752 480
//   frame,board,corner_id,u,v,x,y,z,sigma_px
//   1403709395937837056,0,0,231.8712,318.0410,0,0,0,0.0213
//   ...
//
// One row per corner: frame id (as in the dataset), board id, corner id, the
// pixel position u, v (pixels, OpenCV convention: pixel centres at integer
// coordinates), the corner's board coordinates x, y, z (metres) and its
// standard deviation per axis sigma_px (pixels). Rows are sorted by frame
// (NaturalLess), board and corner id. Numbers are written with enough digits
// to read back exactly. `#` lines are comments; the `camera:` and
// `image_size:` comments are read back when present. Files written elsewhere
// may omit sigma_px (the reader then sets it to kDefaultCornerSigmaPx) and
// the comment lines; columns must come in the order above.
#pragma once

#include <string>
#include <vector>

#include "rigcal/board/board.h"
#include "rigcal/data/observation.h"

namespace rigcal {

// sigma_px assumed for rows without the column.
constexpr double kDefaultCornerSigmaPx = 0.1;
// Rows accepted in one observation CSV (about 1.5 GB of text): a larger file is an
// InputError, not an unbounded allocation. Parsing is linear in the rows.
constexpr long long kMaxObservationRows = 20000000;

// CSV text of `camera` (format above). Frames without boards write no rows.
std::string ObservationsToCsv(const CameraObservations& camera);

// Writes ObservationsToCsv(camera) to `path` atomically. Throws InputError
// naming the path when it cannot be written.
void WriteObservationsCsv(const std::string& path, const CameraObservations& camera);

// Parses CSV text (format above); `source_name` names the file in errors.
// Throws InputError naming the file, the line number and the problem for: a
// missing or different header, a wrong column count, text where a number is
// expected, non-finite values, non-positive sigma_px, or a corner id repeated
// within one frame and board. camera_name defaults to `default_camera_name`
// when the file has no `camera:` comment.
CameraObservations ParseObservationsCsv(const std::string& csv_text,
                                        const std::string& source_name,
                                        const std::string& default_camera_name);

// Reads the file at `path` (the camera name defaults to the file's stem).
CameraObservations ReadObservationsCsv(const std::string& path);

// Reads every camera of an observations folder written by `rigcal detect`:
// DIR/cam0.csv, DIR/cam1.csv, ... numbered contiguously from cam0. Throws
// InputError naming the folder when it has no cam0.csv.
std::vector<CameraObservations> ReadObservationsFolder(const std::string& dir);

// The target an observations folder implies when no target file is given ("bring your own
// detector"): one point-set board (MakePointSetBoard) per board id, holding every corner id
// the files name at the coordinates they give. Throws InputError naming DIR/camN.csv and the
// row's frame, board and corner when a corner's coordinates differ by more than 1e-6 m
// between rows (a board must keep its geometry), or a point lies off the board plane.
TargetSet TargetFromObservations(const std::vector<CameraObservations>& cameras,
                                 const std::string& dir);

}  // namespace rigcal
