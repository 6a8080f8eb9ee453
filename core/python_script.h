// Running one of iblab's Python scripts (the plots of fit/ and sweep/, the study's report) with
// the Python that has matplotlib, through the process helper: no shell, no quoting of paths.
#pragma once

#include <string>
#include <vector>

namespace iblab {

/// Runs `python args...` (args[0] the script), stdout to /dev/null and stderr into
/// `stderr_file`; throws iblab::error naming the script, "`doing` with PYTHON failed" and the
/// script's last stderr line if it cannot be run or exits non-zero.
void run_python_script(const std::string& python, const std::vector<std::string>& args,
                       const std::string& stderr_file, const std::string& doing);

}  // namespace iblab
