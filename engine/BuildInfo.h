// What build of the engine is running: the git commit it was built from (with "-dirty" when the
// tree had uncommitted changes), written into every run's log so that a study's manifest can name
// the engine that produced it (docs/study.md, "What is kept").
#pragma once

namespace dysmal {

const char* engine_commit();

}  // namespace dysmal
