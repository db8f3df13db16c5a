#include "rigcal/io/observation_io.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <unordered_map>
#include <unordered_set>
#include <set>
#include <sstream>

#include "rigcal/util/atomic_file.h"
#include "rigcal/util/error.h"

namespace rigcal {
namespace {

constexpr const char* kHeader = "frame,board,corner_id,u,v,x,y,z,sigma_px";
constexpr const char* kHeaderNoSigma = "frame,board,corner_id,u,v,x,y,z";

// Shortest decimal that reads back to the same double.
std::string Num(double v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, r.ptr);
}

std::string Trim(const std::string& s) {
  size_t a = s.find_first_not_of(" \t\r"), b = s.find_last_not_of(" \t\r");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) out.push_back(Trim(cell));
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

}  // namespace

std::string ObservationsToCsv(const CameraObservations& camera) {
  std::ostringstream out;
  out << "# rigcal observations v1\n";
  out << "# camera: " << camera.camera_name << "\n";
  if (camera.width > 0 && camera.height > 0) {
    out << "# image_size: " << camera.width << " " << camera.height << "\n";
  }
  out << kHeader << "\n";
  for (const auto& f : camera.frames) {
    for (const auto& b : f.result.boards) {
      for (const auto& c : b.corners) {
        out << f.frame_id << ',' << b.board_id << ',' << c.corner_id << ',' << Num(c.pixel.x()) << ','
            << Num(c.pixel.y()) << ',' << Num(c.point_in_board.x()) << ',' << Num(c.point_in_board.y())
            << ',' << Num(c.point_in_board.z()) << ',' << Num(c.sigma_px) << '\n';
      }
    }
  }
  return out.str();
}

void WriteObservationsCsv(const std::string& path, const CameraObservations& camera) {
  WriteFileAtomically(path, ObservationsToCsv(camera));
}

CameraObservations ParseObservationsCsv(const std::string& csv_text, const std::string& source_name,
                                        const std::string& default_camera_name) {
  CameraObservations cam;
  cam.camera_name = default_camera_name;
  std::istringstream in(csv_text);
  std::string line;
  int line_no = 0;
  bool header_seen = false, with_sigma = true;
  // frame -> board -> observation (and the corner ids seen, for the duplicate check in
  // constant time per row); frames kept in order of appearance.
  struct BoardRows {
    BoardObservation observation;
    std::unordered_set<int> corner_ids;
    std::vector<int> lines;  // of each corner, for messages
  };
  std::vector<std::string> frame_order;
  std::unordered_map<std::string, std::map<int, BoardRows>> data;
  long long rows = 0;
  auto fail = [&](const std::string& what) {
    throw InputError(source_name, "line " + std::to_string(line_no), what);
  };
  // A pixel must lie in the image (checked at the end, against the file's last
  // `# image_size:` line, wherever it stands).
  const auto check_pixel = [&](const Eigen::Vector2d& p) {
    if (!(p.x() >= -0.5 && p.x() <= cam.width - 0.5 && p.y() >= -0.5 &&
          p.y() <= cam.height - 0.5)) {
      char buf[96];
      std::snprintf(buf, sizeof(buf), "pixel (%.10g, %.10g)", p.x(), p.y());
      fail(std::string(buf) + " lies outside the " + std::to_string(cam.width) + "x" +
           std::to_string(cam.height) + " image; remove the row or fix the detector's output");
    }
  };
  while (std::getline(in, line)) {
    ++line_no;
    const std::string t = Trim(line);
    if (t.empty()) continue;
    if (t[0] == '#') {
      const std::string body = Trim(t.substr(1));
      if (body.rfind("camera:", 0) == 0) cam.camera_name = Trim(body.substr(7));
      if (body.rfind("image_size:", 0) == 0) {
        std::istringstream s(body.substr(11));
        if (!(s >> cam.width >> cam.height) || cam.width <= 0 || cam.height <= 0) {
          fail("image_size must be two positive integers, got '" + Trim(body.substr(11)) + "'");
        }
      }
      continue;
    }
    if (!header_seen) {
      std::string h;
      for (char ch : t)
        if (ch != ' ') h += ch;
      if (h == kHeader) {
        with_sigma = true;
      } else if (h == kHeaderNoSigma) {
        with_sigma = false;
      } else {
        fail(std::string("expected the header '") + kHeader + "' (sigma_px optional), got '" + t + "'");
      }
      header_seen = true;
      continue;
    }
    if (++rows > kMaxObservationRows) {
      fail("more than " + std::to_string(kMaxObservationRows) +
           " observation rows in one file; split the recording or subsample its frames");
    }
    const auto cells = Split(t);
    const size_t expected = with_sigma ? 9 : 8;
    if (cells.size() != expected) {
      fail("expected " + std::to_string(expected) + " comma-separated values, got " +
           std::to_string(cells.size()));
    }
    auto number = [&](size_t i, const char* name) {
      double v = 0;
      const std::string& s = cells[i];
      auto r = std::from_chars(s.data(), s.data() + s.size(), v);
      if (r.ec != std::errc() || r.ptr != s.data() + s.size() || !std::isfinite(v)) {
        fail(std::string(name) + " must be a finite number, got '" + s + "'");
      }
      return v;
    };
    auto integer = [&](size_t i, const char* name) {
      int v = 0;
      const std::string& s = cells[i];
      auto r = std::from_chars(s.data(), s.data() + s.size(), v);
      if (r.ec != std::errc() || r.ptr != s.data() + s.size() || v < 0) {
        fail(std::string(name) + " must be a non-negative integer, got '" + s + "'");
      }
      return v;
    };
    if (cells[0].empty()) fail("frame is empty");
    CornerObservation c;
    const int board = integer(1, "board");
    c.corner_id = integer(2, "corner_id");
    c.pixel = Eigen::Vector2d(number(3, "u"), number(4, "v"));
    c.point_in_board = Eigen::Vector3d(number(5, "x"), number(6, "y"), number(7, "z"));
    c.sigma_px = with_sigma ? number(8, "sigma_px") : kDefaultCornerSigmaPx;
    if (!(c.sigma_px > 0)) fail("sigma_px must be > 0, got '" + cells[8] + "'");

    auto [frame_it, new_frame] = data.try_emplace(cells[0]);
    if (new_frame) frame_order.push_back(cells[0]);
    BoardRows& b = frame_it->second[board];
    b.observation.board_id = board;
    if (!b.corner_ids.insert(c.corner_id).second) {
      fail("corner " + std::to_string(c.corner_id) + " of board " + std::to_string(board) +
           " repeated in frame " + cells[0]);
    }
    b.observation.corners.push_back(c);
    b.lines.push_back(line_no);
  }
  if (!header_seen) {
    throw InputError(source_name, "", std::string("no header line '") + kHeader + "' found");
  }
  if (cam.width > 0 && cam.height > 0) {
    for (const std::string& id : frame_order) {
      for (const auto& [board_id, rows_of_board] : data[id]) {
        const std::vector<CornerObservation>& corners = rows_of_board.observation.corners;
        for (size_t k = 0; k < corners.size(); ++k) {
          line_no = rows_of_board.lines[k];
          check_pixel(corners[k].pixel);
        }
      }
    }
  }
  for (const auto& id : frame_order) {
    FrameObservations f;
    f.frame_id = id;
    for (auto& [board_id, rows_of_board] : data[id]) {
      BoardObservation& b = rows_of_board.observation;
      std::sort(b.corners.begin(), b.corners.end(),
                [](const CornerObservation& x, const CornerObservation& y) { return x.corner_id < y.corner_id; });
      f.result.boards.push_back(std::move(b));
    }
    f.result.status = DetectionStatus::kOk;
    cam.frames.push_back(std::move(f));
  }
  return cam;
}

CameraObservations ReadObservationsCsv(const std::string& path) {
  return ParseObservationsCsv(ReadFileToString(path), path,
                              std::filesystem::path(path).stem().string());
}

std::vector<CameraObservations> ReadObservationsFolder(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw InputError(dir, "", "is not a folder (expected the output folder of 'rigcal detect')");
  }
  std::vector<CameraObservations> cams;
  for (int i = 0;; ++i) {
    const fs::path p = fs::path(dir) / ("cam" + std::to_string(i) + ".csv");
    if (!fs::exists(p, ec)) break;
    cams.push_back(ReadObservationsCsv(p.string()));
  }
  if (cams.empty()) {
    throw InputError(dir, "", "holds no cam0.csv (expected cam0.csv, cam1.csv, ... as written by 'rigcal detect')");
  }
  return cams;
}

TargetSet TargetFromObservations(const std::vector<CameraObservations>& cameras,
                                 const std::string& dir) {
  namespace fs = std::filesystem;
  // The first row of a corner: its point, and where it was (camera index, frame id), named
  // only in the error, so no text is built per row.
  struct Seen {
    Eigen::Vector3d point;
    size_t camera;
    const std::string* frame_id;
  };
  std::map<int, std::map<int, Seen>> boards;  // board id -> corner id -> first row
  for (size_t c = 0; c < cameras.size(); ++c) {
    const std::string file = "cam" + std::to_string(c) + ".csv";
    for (const FrameObservations& f : cameras[c].frames) {
      for (const BoardObservation& b : f.result.boards) {
        std::map<int, Seen>& corners = boards[b.board_id];
        for (const CornerObservation& corner : b.corners) {
          const auto [it, inserted] =
              corners.try_emplace(corner.corner_id, Seen{corner.point_in_board, c, &f.frame_id});
          if (inserted || (it->second.point - corner.point_in_board).norm() <= 1e-6) continue;
          const auto xyz = [](const Eigen::Vector3d& p) {
            char buf[96];
            std::snprintf(buf, sizeof(buf), "(%.6g, %.6g, %.6g)", p.x(), p.y(), p.z());
            return std::string(buf);
          };
          throw InputError((fs::path(dir) / file).string(), "x,y,z",
                           "frame " + f.frame_id + ", board " + std::to_string(b.board_id) +
                               ", corner " + std::to_string(corner.corner_id) + " is at " +
                               xyz(corner.point_in_board) + " m but at " + xyz(it->second.point) +
                               " m in cam" + std::to_string(it->second.camera) + ".csv, frame " +
                               *it->second.frame_id +
                               "; without a target file every row of a corner must give the "
                               "same board coordinates (or pass --target)");
        }
      }
    }
  }
  std::vector<Board> out;
  for (const auto& [id, corners] : boards) {
    std::map<int, Eigen::Vector3d> points;
    for (const auto& [corner_id, seen] : corners) points.emplace(corner_id, seen.point);
    try {
      out.push_back(MakePointSetBoard(std::move(points), id));
    } catch (const InputError& e) {
      throw InputError(dir, e.field(), e.problem());
    }
  }
  if (out.empty()) {
    throw InputError(dir, "", "holds no corner rows: no board to calibrate with");
  }
  return TargetSet(std::move(out));
}

}  // namespace rigcal
