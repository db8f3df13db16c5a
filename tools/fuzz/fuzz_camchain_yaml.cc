// ParseCamchainYaml on arbitrary text: it either returns a camchain or throws
// InputError (anything else escapes and is a finding). What it returns,
// written back by CamchainYamlToString, must read back: intrinsics exactly,
// transforms to rounding.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "rigcal/io/camchain_yaml.h"
#include "rigcal/util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  rigcal::Camchain chain;
  try {
    chain = rigcal::ParseCamchainYaml(text, "fuzz/camchain.yaml");
  } catch (const rigcal::InputError&) {
    return 0;
  }
  if (chain.cameras.empty()) return 0;  // e.g. "{}": no camera, nothing to write
  const rigcal::Camchain back =
      rigcal::ParseCamchainYaml(rigcal::CamchainYamlToString(chain), "written");
  if (back.cameras.size() != chain.cameras.size()) std::abort();
  for (size_t n = 0; n < chain.cameras.size(); ++n) {
    const rigcal::CameraIntrinsics& a = chain.cameras[n].intrinsics;
    const rigcal::CameraIntrinsics& b = back.cameras[n].intrinsics;
    if (a.intrinsics != b.intrinsics || a.distortion_coeffs != b.distortion_coeffs ||
        a.width != b.width || a.height != b.height || a.distortion_model != b.distortion_model) {
      std::abort();
    }
    const auto& ta = chain.cameras[n].T_cn_cnm1;
    const auto& tb = back.cameras[n].T_cn_cnm1;
    if (ta.has_value() != tb.has_value()) std::abort();
    if (ta && !((ta->ToMatrix() - tb->ToMatrix()).cwiseAbs().maxCoeff() <=
                1e-12 * (1.0 + ta->translation.norm()))) {
      std::abort();
    }
  }
  return 0;
}
