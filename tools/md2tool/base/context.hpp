// What every job is given: its streams, verbosity, limits, threads, and the tally a batch keeps.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <utility>
#include <vector>

namespace md2tool {

// What one input's job read and wrote, for the batch summary.
struct JobStats {
  uint64_t bytes_in = 0, bytes_out = 0;
  uint32_t warnings = 0;
  std::vector<std::string> outputs;
  // glTF/OBJ -> MD2: what fitting changed (--json's "fit"); empty when nothing was fitted.
  std::vector<std::pair<std::string, double>> fit;
  // Exit 3 for this input alone (a skin only OpenImageIO reads, its module missing): the batch
  // goes on, where a missing feature every input needs (OpenGL) stops it.
  bool unavailable_here = false;
};

struct Context {
  std::ostream& out;
  std::ostream& err;
  int verbosity = 0;                        // -q: -1, -v: 1
  uint64_t max_output = uint64_t{1} << 30;  // --max-output: the largest file md2tool writes
  JobStats* stats = nullptr;                // set for a batch job
  bool progress = false;                    // stderr is a terminal: a batch may draw a progress bar
  unsigned threads = 1;                     // threads one job may use: a batch of one, the cores
};

}  // namespace md2tool
