// The marsadcs command line: parses argv, runs one subcommand, returns the process exit code
// (the README's exit codes: 0 success, 1 run-time failure, 2 bad usage or input, 128+N signal N).
#pragma once

namespace marsadcs::app {

int run_cli(int argc, char** argv);

}  // namespace marsadcs::app
