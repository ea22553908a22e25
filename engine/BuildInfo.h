// What build of the engine is running: the git commit it was built from (with "-dirty" when the
// tree had uncommitted changes), written into every run's log so that a study's manifest can name
// the engine that produced it (docs/study.md, "What is kept"); and the digest of the sources and
// toolchain it was built from (cmake/BuildInfo.cmake), which every checkpoint records, so that a
// run is resumed only by a build of the same code (engine/Lifecycle.h).
#pragma once

namespace dysmal {

const char* engine_commit();
const char* engine_sources();

}  // namespace dysmal
