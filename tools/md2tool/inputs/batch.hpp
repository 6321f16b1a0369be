// Running a command over many inputs: worker threads, output in input order whatever the
// thread count, a progress bar on a terminal, and a closing summary (text or JSON).
#pragma once

#include <functional>
#include <string>

#include "base/context.hpp"
#include "inputs.hpp"
#include "options/shared.hpp"

namespace CLI {
class App;
}

namespace md2tool {

struct Context;

// -r, -j, --fail-fast, --keep-going, --files-from, -0 (and --json when the command has no JSON
// of its own; --relative-to when it has --out-dir). The positional files become optional:
// collect_inputs refuses a command with neither files nor a list.
void add_batch_flags(CLI::App* command, BatchOptions& o, bool generic_json);

struct BatchSpec {
  bool writes = false;        // two inputs may not share an output (error[OUTPUT_COLLISION])
  bool generic_json = false;  // the runner writes each input's JSON object (convert, render)
};

// Runs `job` on every input (each gets its own Context whose streams are buffered and printed
// in input order), then prints the summary. Returns the first failure's exit code in input
// order (the collection's failures first); kExitUnavailable stops the batch, as does any
// failure with --fail-fast.
int run_batch(const InputList& inputs, const BatchOptions& o, const BatchSpec& spec, Context& ctx,
              const std::function<int(const Input&, Context&)>& job);

}  // namespace md2tool
