// Helpers shared by rigcal's tests.
#pragma once

#include <string>

#include "rigcal/geometry/rigid3.h"
#include "rigcal/util/random.h"

namespace rigcal::testing {

// A random rotation vector with angle uniform in [0, max_angle] and uniform axis.
Eigen::Vector3d RandomRotationVector(Random& rng, double max_angle);
// A random rigid transform: rotation as above, translation uniform in a cube of half-size `extent`.
Rigid3 RandomRigid3(Random& rng, double max_angle = 3.14159, double extent = 1.0);

// A fresh empty folder under the build tree, unique per test (removed first if present).
std::string MakeTempDir(const std::string& name);
// Writes `content` to `path` (creating the parent folder).
void WriteTextFile(const std::string& path, const std::string& content);

// results.json's text without what records how the run was made, not what it found: the
// command line (it names OUTDIR) and the thread count (provenance.options.threads and
// provenance.threads_used). Everything else is kept byte for byte, for comparisons of runs
// that promise the same results for any OUTDIR and --threads.
std::string WithoutRunRecord(const std::string& results_json);

}  // namespace rigcal::testing
