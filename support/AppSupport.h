// What every command-line driver shares: config loading with overrides, logging set-up, the
// mapping of errors to messages and exit codes, and running a loaded pipeline.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "engine/Pipeline.h"

namespace dysmal {

// kStoppedBySignal: a SIGTERM or SIGINT stopped a sweep after it wrote its checkpoint (75 is
// sysexits.h's EX_TEMPFAIL, "the user is invited to retry"): continue it with --resume.
enum ExitCode { kOk = 0, kFailure = 1, kBadConfig = 2, kBlowUp = 3, kStoppedBySignal = 75 };

// Reads the pipeline file and applies --set style overrides in order.
json load_config(const std::string& path, const std::vector<std::string>& overrides);
std::string directory_of(const std::string& path);
// Sends info to stdout and warnings and errors to stderr (guarded_main calls it).
void install_logger();
// Runs body, turning ConfigError, BlowUp and other exceptions into a message and an exit code.
int guarded_main(const std::function<int()>& body);
// Resolves, hashes, and either prints (check) or prepares the output directory and writes
// pipeline.json into it. Returns the hash.
std::string finish_loading(Params& root, json& resolved, LoadedPipeline& lp, bool check,
                           bool overwrite);
// The same for a run being resumed from its folder dir, whose pipeline.json it was loaded from:
// nothing is written; the folder is locked against a second run (engine/Output.h).
void finish_loading_for_resume(Params& root, const json& resolved, LoadedPipeline& lp,
                               const std::string& dir);

}  // namespace dysmal
