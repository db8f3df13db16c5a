// rigcal's version, as `rigcal --version` prints it and results.json records
// it: the project version and, when built from a git checkout, the commit
// (`git describe --always --dirty`), e.g. "0.1.0 (git 3712529-dirty)".
#pragma once

namespace rigcal {

const char* Version();

}  // namespace rigcal
