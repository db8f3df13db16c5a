#include "rigcal/io/camchain_yaml.h"

#include <cctype>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "rigcal/camera/camera.h"
#include "rigcal/util/atomic_file.h"
#include "rigcal/util/error.h"
#include "rigcal/io/yaml_reader.h"

namespace rigcal {
namespace {

using yaml::FormatDouble;
using yaml::JoinKeys;
using yaml::LineOf;
using yaml::MapEntry;

constexpr double kRotationTolerance = 1e-6;

const std::vector<std::string>& RequiredCameraKeys() {
  static const std::vector<std::string> keys = {"camera_model", "intrinsics", "distortion_model",
                                                "distortion_coeffs", "resolution"};
  return keys;
}

// Kalibr keys that rigcal reads past without using (rostopic is kept: CamchainCamera).
const std::vector<std::string>& IgnoredCameraKeys() {
  static const std::vector<std::string> keys = {"cam_overlaps", "T_cam_imu", "timeshift_cam_imu"};
  return keys;
}

bool Contains(const std::vector<std::string>& keys, const std::string& key) {
  return std::find(keys.begin(), keys.end(), key) != keys.end();
}

// "cam12" -> 12; -1 for anything else (including leading zeros such as "cam01").
int CameraNumber(const std::string& key) {
  if (key.size() < 4 || key.compare(0, 3, "cam") != 0 || key.size() > 3 + 6) return -1;
  const std::string digits = key.substr(3);
  if (!std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    return -1;
  }
  if (digits.size() > 1 && digits[0] == '0') return -1;
  return std::stoi(digits);
}

Rigid3 ReadTransform(const YAML::Node& node, const std::string& source, const std::string& field) {
  const std::string expected =
      "a 4x4 rigid transform written as 4 rows of 4 numbers, last row [0, 0, 0, 1]";
  if (!node.IsSequence() || node.size() != 4) {
    throw InputError(source, field,
                     (node.IsSequence() ? "has " + std::to_string(node.size()) + " rows"
                                        : std::string("is not a list")) +
                         LineOf(node) + "; expected " + expected);
  }
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r) {
    const std::vector<double> row =
        yaml::ReadDoubleList(node[r], source, field + "[" + std::to_string(r) + "]", 4,
                                    "4 numbers (one row of " + expected + ")");
    for (int c = 0; c < 4; ++c) m(r, c) = row[static_cast<size_t>(c)];
  }
  if (m(3, 0) != 0.0 || m(3, 1) != 0.0 || m(3, 2) != 0.0 || m(3, 3) != 1.0) {
    std::ostringstream row;
    row << m(3, 0) << ", " << m(3, 1) << ", " << m(3, 2) << ", " << m(3, 3);
    throw InputError(source, field + "[3]",
                     "is [" + row.str() + "]" + LineOf(node[3]) + "; expected [0, 0, 0, 1]");
  }
  const Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
  const double orthonormality_error =
      (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  const double det = r.determinant();
  if (!(orthonormality_error <= kRotationTolerance) ||
      !(std::abs(det - 1.0) <= kRotationTolerance)) {
    std::ostringstream problem;
    problem.precision(3);
    problem << "has a rotation block that is not a rotation (max |R^T R - I| = "
            << orthonormality_error << ", det R = " << det << ")" << LineOf(node)
            << "; expected an orthonormal 3x3 block with determinant +1 within "
            << kRotationTolerance << " (write the rotation with at least 7 significant digits)";
    throw InputError(source, field, problem.str());
  }
  return Rigid3::FromMatrix(m);
}

// Lengths of `intrinsics` and `distortion_coeffs` for a camera_model /
// distortion_model pair. Throws InputError (empty file, field camera_model or
// distortion_model) for a pair rigcal does not support.
struct KalibrLayout {
  size_t intrinsics = 4;
  size_t distortion = 4;
  std::string intrinsics_names;
};

KalibrLayout LayoutOf(const std::string& camera_model, const std::string& distortion_model) {
  const CameraModelId id = ParseKalibrCameraModel(camera_model, distortion_model, "");
  KalibrLayout layout;
  const int lead = KalibrLeadingParams(id);
  layout.intrinsics = 4 + static_cast<size_t>(lead);
  layout.distortion = distortion_model == "none" ? 0 : 4;
  const std::vector<std::string> names = CameraModelParamNames(id);
  layout.intrinsics_names = "[";
  for (int i = 0; i < lead; ++i) layout.intrinsics_names += names[4 + i] + ", ";
  layout.intrinsics_names += "fu, fv, pu, pv]";
  return layout;
}

// An InputError from CameraIntrinsics::Check or LayoutOf, re-raised with the
// file, the camera's key path and the line of the offending key.
[[noreturn]] void RethrowWithContext(const InputError& e, const std::string& source,
                                     const std::string& name,
                                     const std::map<std::string, YAML::Node>& values) {
  const std::string key = e.field().substr(0, e.field().find('['));
  std::string problem = e.problem();
  const size_t semicolon = problem.find(';');
  problem.insert(semicolon == std::string::npos ? problem.size() : semicolon,
                 values.count(key) ? LineOf(values.at(key)) : "");
  throw InputError(source, name + "." + e.field(), problem);
}

// resolution: [width, height], two integers (their sign is checked by CameraIntrinsics::Check).
void ReadResolution(const YAML::Node& node, const std::string& source, const std::string& field,
                    CameraIntrinsics* intrinsics) {
  const std::string expected = "2 positive integers [width, height] in pixels";
  if (!node.IsSequence() || node.size() != 2) {
    throw InputError(source, field,
                     "is not a list of 2 values" + LineOf(node) + "; expected " + expected);
  }
  intrinsics->width = yaml::ReadInt(node[0], source, field + "[0]", expected);
  intrinsics->height = yaml::ReadInt(node[1], source, field + "[1]", expected);
}

CamchainCamera ParseCamera(const YAML::Node& node, const std::string& source,
                           const std::string& name, int number) {
  const std::vector<MapEntry> entries = yaml::ReadMapping(
      node, source, name, "a mapping with " + JoinKeys(RequiredCameraKeys()));
  std::map<std::string, YAML::Node> values;
  for (const MapEntry& entry : entries) {
    const bool known = Contains(RequiredCameraKeys(), entry.key) ||
                       Contains(IgnoredCameraKeys(), entry.key) || entry.key == "T_cn_cnm1" ||
                       entry.key == "rostopic" || entry.key == "opencv_distortion_coeffs";
    if (!known) {
      throw InputError(source, name + "." + entry.key,
                       "is not a camchain key" + LineOf(entry.key_node) + "; accepted keys: " +
                           JoinKeys(RequiredCameraKeys()) +
                           ", T_cn_cnm1 (cam1, cam2, ...), rostopic, opencv_distortion_coeffs" +
                           " and Kalibr's " + JoinKeys(IgnoredCameraKeys()) + " (ignored)");
    }
    if (entry.key == "T_cn_cnm1" && number == 0) {
      throw InputError(source, name + "." + entry.key,
                       "is given for cam0" + LineOf(entry.key_node) +
                           "; cam0 is the reference camera, T_cn_cnm1 belongs to cam1, cam2, ...");
    }
    values[entry.key] = entry.value;
  }
  for (const std::string& key : RequiredCameraKeys()) {
    if (values.count(key) == 0) {
      throw InputError(
          source, name + "." + key,
          "is missing" + LineOf(node) + "; every camera needs " + JoinKeys(RequiredCameraKeys()));
    }
  }
  const auto field = [&](const std::string& key) { return name + "." + key; };
  CamchainCamera camera;
  CameraIntrinsics& in = camera.intrinsics;
  in.camera_model =
      yaml::ReadString(values["camera_model"], source, field("camera_model"), "pinhole");
  in.distortion_model = yaml::ReadString(values["distortion_model"], source,
                                         field("distortion_model"), "radtan, equidistant or none");
  KalibrLayout layout;
  try {
    layout = LayoutOf(in.camera_model, in.distortion_model);
  } catch (const InputError& e) {
    RethrowWithContext(e, source, name, values);
  }
  in.intrinsics = yaml::ReadDoubleList(
      values["intrinsics"], source, field("intrinsics"), layout.intrinsics,
      std::to_string(layout.intrinsics) + " numbers " + layout.intrinsics_names + " for camera_model " +
          in.camera_model + " (fu, fv, pu, pv in pixels)");
  in.distortion_coeffs = yaml::ReadDoubleList(
      values["distortion_coeffs"], source, field("distortion_coeffs"), layout.distortion,
      layout.distortion == 0 ? std::string("[] for distortion_model none")
                             : std::string("4 numbers ([k1, k2, r1, r2] for radtan, [k1, k2, k3, k4] "
                                           "for equidistant)"));
  if (values.count("opencv_distortion_coeffs")) {
    const YAML::Node& node = values["opencv_distortion_coeffs"];
    const std::string expected =
        "5 numbers [k1, k2, p1, p2, k3] or 8 [k1, k2, p1, p2, k3, k4, k5, k6] (OpenCV's order)";
    if (!node.IsSequence() || (node.size() != 5 && node.size() != 8)) {
      throw InputError(source, field("opencv_distortion_coeffs"),
                       (node.IsSequence() ? "has " + std::to_string(node.size()) + " values"
                                          : std::string("is not a list")) +
                           LineOf(node) + "; expected " + expected);
    }
    in.opencv_distortion_coeffs = yaml::ReadDoubleList(
        node, source, field("opencv_distortion_coeffs"), node.size(), expected);
  }
  ReadResolution(values["resolution"], source, field("resolution"), &in);
  try {
    in.Check();
  } catch (const InputError& e) {
    RethrowWithContext(e, source, name, values);
  }
  if (values.count("T_cn_cnm1")) {
    camera.T_cn_cnm1 = ReadTransform(values["T_cn_cnm1"], source, field("T_cn_cnm1"));
  }
  if (values.count("rostopic")) {
    camera.rostopic = yaml::ReadString(values["rostopic"], source, field("rostopic"),
                                       "a ROS topic name such as /cam0/image_raw");
  }
  return camera;
}

// A topic as YAML: plain when it holds only ROS name characters, else double-quoted.
std::string RosTopicText(const std::string& topic) {
  const bool plain = !topic.empty() && std::all_of(topic.begin(), topic.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '/' || c == '~';
  });
  if (plain) return topic;
  std::string quoted = "\"";
  for (char c : topic) {
    if (c == '"' || c == '\\') quoted += '\\';
    quoted += c;
  }
  return quoted + "\"";
}

std::string FormatList(const double* values, size_t size) {
  std::string out = "[";
  for (size_t i = 0; i < size; ++i) out += (i ? ", " : "") + FormatDouble(values[i]);
  return out + "]";
}

}  // namespace

void CameraIntrinsics::Check() const {
  const KalibrLayout layout = LayoutOf(camera_model, distortion_model);
  if (intrinsics.size() != layout.intrinsics) {
    throw InputError("", "intrinsics",
                     "has " + std::to_string(intrinsics.size()) + " values; expected " +
                         std::to_string(layout.intrinsics) + " " + layout.intrinsics_names +
                         " for camera_model " + camera_model);
  }
  if (distortion_coeffs.size() != layout.distortion) {
    throw InputError("", "distortion_coeffs",
                     "has " + std::to_string(distortion_coeffs.size()) + " values; expected " +
                         std::to_string(layout.distortion) + " for " + distortion_model);
  }
  if (!opencv_distortion_coeffs.empty()) {
    if (camera_model != "pinhole" || distortion_model != "radtan") {
      throw InputError("", "opencv_distortion_coeffs",
                       "is given with camera_model " + camera_model + " and distortion_model " +
                           distortion_model +
                           "; it extends pinhole + radtan only (remove it, or use those)");
    }
    if (opencv_distortion_coeffs.size() != 5 && opencv_distortion_coeffs.size() != 8) {
      throw InputError("", "opencv_distortion_coeffs",
                       "has " + std::to_string(opencv_distortion_coeffs.size()) +
                           " values; expected 5 (k1, k2, p1, p2, k3) or 8 (k1, k2, p1, p2, k3, "
                           "k4, k5, k6)");
    }
  }
  const auto check_finite = [](const std::vector<double>& values, const std::string& key) {
    for (size_t i = 0; i < values.size(); ++i) {
      if (!std::isfinite(values[i])) {
        throw InputError("", key + "[" + std::to_string(i) + "]", "is not a finite number");
      }
    }
  };
  check_finite(intrinsics, "intrinsics");
  check_finite(distortion_coeffs, "distortion_coeffs");
  check_finite(opencv_distortion_coeffs, "opencv_distortion_coeffs");
  const size_t lead = layout.intrinsics - 4;
  for (size_t i = lead; i < lead + 2; ++i) {
    if (!(intrinsics[i] > 0.0)) {
      std::ostringstream value;
      value.precision(17);
      value << intrinsics[i];
      throw InputError("", "intrinsics[" + std::to_string(i) + "]",
                       "is " + value.str() + "; expected a positive focal length in pixels");
    }
  }
  if (width <= 0 || height <= 0) {
    throw InputError("", "resolution",
                     "is [" + std::to_string(width) + ", " + std::to_string(height) +
                         "]; expected 2 positive integers [width, height] in pixels");
  }
}

bool Camchain::HasAllExtrinsics() const {
  for (size_t n = 1; n < cameras.size(); ++n) {
    if (!cameras[n].T_cn_cnm1) return false;
  }
  return true;
}

void Camchain::Check() const {
  if (cameras.empty()) throw InputError("", "cam0", "is missing; a camchain needs a camera");
  for (size_t n = 0; n < cameras.size(); ++n) {
    const std::string name = "cam" + std::to_string(n);
    try {
      cameras[n].intrinsics.Check();
    } catch (const InputError& e) {
      throw InputError("", name + "." + e.field(), e.problem());
    }
    if (n == 0 && cameras[n].T_cn_cnm1) {
      throw InputError("", "cam0.T_cn_cnm1",
                       "is set; cam0 is the reference camera and has no T_cn_cnm1");
    }
    if (cameras[n].T_cn_cnm1 && !cameras[n].T_cn_cnm1->translation.allFinite()) {
      throw InputError("", name + ".T_cn_cnm1", "has a non-finite translation");
    }
  }
}

Camchain ParseCamchainYaml(const std::string& yaml_text, const std::string& source_name) {
  const YAML::Node root = yaml::LoadYaml(yaml_text, source_name);
  const std::vector<MapEntry> entries =
      yaml::ReadMapping(root, source_name, "", "a mapping with cam0, cam1, ...");
  std::map<int, const MapEntry*> by_number;
  for (const MapEntry& entry : entries) {
    const int number = CameraNumber(entry.key);
    if (number < 0) {
      throw InputError(source_name, entry.key,
                       "is not a camera key" + LineOf(entry.key_node) +
                           "; a camchain holds only cam0, cam1, ... (numbered from 0)");
    }
    by_number[number] = &entry;
  }
  Camchain chain;
  int expected = 0;
  for (const auto& [number, entry] : by_number) {
    if (number != expected) {
      throw InputError(source_name, entry->key,
                       "is given but cam" + std::to_string(expected) + " is missing" +
                           LineOf(entry->key_node) +
                           "; cameras must be numbered contiguously from cam0");
    }
    chain.cameras.push_back(ParseCamera(entry->value, source_name, entry->key, number));
    ++expected;
  }
  return chain;
}

Camchain ReadCamchainYaml(const std::string& path) {
  return ParseCamchainYaml(ReadFileToString(path), path);
}

std::string CamchainYamlToString(const Camchain& chain) {
  chain.Check();
  std::ostringstream out;
  out << "# Camera chain, Kalibr camchain.yaml format (written by rigcal).\n"
      << (std::all_of(chain.cameras.begin(), chain.cameras.end(),
                      [](const CamchainCamera& c) { return c.intrinsics.camera_model == "pinhole"; })
              ? "# intrinsics [fu, fv, pu, pv] and resolution [width, height] in pixels;\n"
              : "# intrinsics [fu, fv, pu, pv] (after omni's xi, ds's xi, alpha, eucm's alpha, "
                "beta)\n# and resolution [width, height] in pixels;\n")
      << "# T_cn_cnm1 maps points in cam(n-1)'s frame into cam(n)'s, translation in metres.\n";
  for (size_t n = 0; n < chain.cameras.size(); ++n) {
    const CamchainCamera& camera = chain.cameras[n];
    const CameraIntrinsics& in = camera.intrinsics;
    out << "cam" << n << ":\n"
        << "  camera_model: " << in.camera_model << "\n"
        << "  intrinsics: " << FormatList(in.intrinsics.data(), in.intrinsics.size()) << "\n"
        << "  distortion_model: " << in.distortion_model << "\n"
        << "  distortion_coeffs: "
        << FormatList(in.distortion_coeffs.data(), in.distortion_coeffs.size()) << "\n";
    if (!in.opencv_distortion_coeffs.empty()) {
      out << "  # rigcal extension: the full OpenCV distortion (k1, k2, p1, p2, k3"
          << (in.opencv_distortion_coeffs.size() == 8 ? ", k4, k5, k6" : "")
          << "), which rigcal reads;\n"
          << "  # Kalibr reads distortion_coeffs, its radtan approximation";
      if (in.radtan_approximation_px >= 0.0) {
        char figure[64];
        std::snprintf(figure, sizeof(figure), " (up to %.3g px off in the image)",
                      in.radtan_approximation_px);
        out << figure;
      }
      out << ".\n  opencv_distortion_coeffs: "
          << FormatList(in.opencv_distortion_coeffs.data(), in.opencv_distortion_coeffs.size())
          << "\n";
    }
    out << "  resolution: [" << in.width << ", " << in.height << "]\n";
    if (camera.rostopic) out << "  rostopic: " << RosTopicText(*camera.rostopic) << "\n";
    if (camera.cam_overlaps) {
      out << "  cam_overlaps: [";
      for (size_t i = 0; i < camera.cam_overlaps->size(); ++i) {
        out << (i ? ", " : "") << (*camera.cam_overlaps)[i];
      }
      out << "]\n";
    }
    if (camera.T_cn_cnm1) {
      const Eigen::Matrix4d m = camera.T_cn_cnm1->ToMatrix();
      out << "  T_cn_cnm1:\n";
      for (int r = 0; r < 4; ++r) {
        const double row[4] = {m(r, 0), m(r, 1), m(r, 2), m(r, 3)};
        out << "  - " << FormatList(row, 4) << "\n";
      }
    }
  }
  return out.str();
}

void WriteCamchainYaml(const std::string& path, const Camchain& chain) {
  std::string text;
  try {
    text = CamchainYamlToString(chain);
  } catch (const InputError& e) {
    throw InputError(path, e.field(), "cannot write an invalid camchain: " + e.problem());
  }
  WriteFileAtomically(path, text);
}

}  // namespace rigcal
