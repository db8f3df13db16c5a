// OpenCV's predefined ArUco dictionaries (contrib aruco, OpenCV 4.6), by the names of
// cv::aruco::PREDEFINED_DICTIONARY_NAME: the code books of ChArUco boards. The bits are
// read from OpenCV's tables, so the renderer prints exactly what cv::aruco draws and
// the detector decodes.
#pragma once

#include <string>
#include <vector>

namespace rigcal {

struct ArucoDictionaryInfo {
  const char* name;  // "DICT_6X6_250"
  int opencv_id;     // cv::aruco::PREDEFINED_DICTIONARY_NAME value
};

// The dictionaries rigcal accepts: DICT_{4,5,6,7}X{4,5,6,7}_{50,100,250,1000} and
// DICT_ARUCO_ORIGINAL.
const std::vector<ArucoDictionaryInfo>& ArucoDictionaries();
// The entry named `name`, or nullptr.
const ArucoDictionaryInfo* FindArucoDictionary(const std::string& name);
// "DICT_4X4_50, DICT_4X4_100, ..." for error messages.
std::string ArucoDictionaryNames();

// The id space a dictionary's markers belong to: OpenCV's DICT_NxN_50/100/250/1000 are the
// first rows of one table per N (so DICT_6X6_250's marker 7 is DICT_6X6_1000's marker 7):
// "4X4", "5X5", "6X6", "7X7"; DICT_ARUCO_ORIGINAL is its own. CheckError for an unknown name.
std::string ArucoDictionaryFamily(const std::string& name);

// Number of markers and data bits per side of a dictionary (CheckError for an unknown name).
int ArucoDictionarySize(const std::string& name);
int ArucoMarkerBitsPerSide(const std::string& name);

// The data bits of marker `marker_id` as cv::aruco::drawMarker prints it (upright):
// bits[row * n + col], n = ArucoMarkerBitsPerSide, row 0 at the top, true = white. The
// printed marker adds a one-bit black border. CheckError for an id outside the dictionary.
std::vector<bool> ArucoMarkerBits(const std::string& name, int marker_id);

}  // namespace rigcal
