#include "rigcal/board/aruco_dictionary.h"

#include <opencv2/aruco/dictionary.hpp>

#include "rigcal/util/error.h"

namespace rigcal {
namespace {

cv::Ptr<cv::aruco::Dictionary> Dictionary(const std::string& name) {
  const ArucoDictionaryInfo* info = FindArucoDictionary(name);
  RIGCAL_CHECK(info != nullptr) << "unknown ArUco dictionary '" << name << "'";
  return cv::aruco::getPredefinedDictionary(info->opencv_id);
}

}  // namespace

const std::vector<ArucoDictionaryInfo>& ArucoDictionaries() {
  static const std::vector<ArucoDictionaryInfo> dictionaries = {
      {"DICT_4X4_50", cv::aruco::DICT_4X4_50},     {"DICT_4X4_100", cv::aruco::DICT_4X4_100},
      {"DICT_4X4_250", cv::aruco::DICT_4X4_250},   {"DICT_4X4_1000", cv::aruco::DICT_4X4_1000},
      {"DICT_5X5_50", cv::aruco::DICT_5X5_50},     {"DICT_5X5_100", cv::aruco::DICT_5X5_100},
      {"DICT_5X5_250", cv::aruco::DICT_5X5_250},   {"DICT_5X5_1000", cv::aruco::DICT_5X5_1000},
      {"DICT_6X6_50", cv::aruco::DICT_6X6_50},     {"DICT_6X6_100", cv::aruco::DICT_6X6_100},
      {"DICT_6X6_250", cv::aruco::DICT_6X6_250},   {"DICT_6X6_1000", cv::aruco::DICT_6X6_1000},
      {"DICT_7X7_50", cv::aruco::DICT_7X7_50},     {"DICT_7X7_100", cv::aruco::DICT_7X7_100},
      {"DICT_7X7_250", cv::aruco::DICT_7X7_250},   {"DICT_7X7_1000", cv::aruco::DICT_7X7_1000},
      {"DICT_ARUCO_ORIGINAL", cv::aruco::DICT_ARUCO_ORIGINAL}};
  return dictionaries;
}

const ArucoDictionaryInfo* FindArucoDictionary(const std::string& name) {
  for (const ArucoDictionaryInfo& info : ArucoDictionaries()) {
    if (name == info.name) return &info;
  }
  return nullptr;
}

std::string ArucoDictionaryNames() {
  std::string names;
  for (const ArucoDictionaryInfo& info : ArucoDictionaries()) {
    names += (names.empty() ? "" : ", ") + std::string(info.name);
  }
  return names;
}

std::string ArucoDictionaryFamily(const std::string& name) {
  RIGCAL_CHECK(FindArucoDictionary(name) != nullptr) << "unknown ArUco dictionary '" << name << "'";
  if (name == "DICT_ARUCO_ORIGINAL") return name;
  return name.substr(5, 3);  // "DICT_6X6_250" -> "6X6"
}

int ArucoDictionarySize(const std::string& name) { return Dictionary(name)->bytesList.rows; }

int ArucoMarkerBitsPerSide(const std::string& name) { return Dictionary(name)->markerSize; }

std::vector<bool> ArucoMarkerBits(const std::string& name, int marker_id) {
  const cv::Ptr<cv::aruco::Dictionary> dictionary = Dictionary(name);
  RIGCAL_CHECK(marker_id >= 0 && marker_id < dictionary->bytesList.rows)
      << "marker " << marker_id << " is not in " << name;
  const int n = dictionary->markerSize;
  const cv::Mat bits =
      cv::aruco::Dictionary::getBitsFromByteList(dictionary->bytesList.row(marker_id), n);
  std::vector<bool> out(static_cast<size_t>(n) * n);
  for (int row = 0; row < n; ++row) {
    for (int col = 0; col < n; ++col) out[static_cast<size_t>(row) * n + col] = bits.at<uint8_t>(row, col) != 0;
  }
  return out;
}

}  // namespace rigcal
