#pragma once
// Helper programs (the plot scripts) started without a shell: the program and
// its arguments go to posix_spawn as a vector, so no character of a path (a
// quote, ';', '$(...)', a newline) can become part of a command.
#include <string>
#include <vector>

namespace reemvs {

// Runs argv[0] (an absolute path: no PATH search) with argv, its stdout and
// stderr sent to /dev/null unless `show_output`, and waits for it.  Returns
// its exit status, 128 + the signal that ended it, or -1 if it could not be
// started.
int runProgram(const std::vector<std::string>& argv, bool show_output = false);

}  // namespace reemvs
