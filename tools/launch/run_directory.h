// The run directory a launch writes when it is given none: PARENT/<scenario name>-<date>-<time>
// (local time, YYYYmmdd-HHMMSS), with -2, -3, ... appended when that exists already. The
// directory is created here, atomically, so two launches started in the same second (or at the
// same time from two shells) never share one.
#pragma once

#include <ctime>
#include <string>

namespace dnmpc {

// The scenario name as a file-name part: letters, digits, '-', '_' and '.' kept, every other
// character '_'; "run" for an empty name.
std::string runDirectoryStem(const std::string& scenario_name);

// Creates PARENT (and its parents) and a new directory in it named as above for the time `now`;
// returns its path. Throws std::runtime_error naming the path when it cannot.
std::string createRunDirectory(const std::string& parent, const std::string& scenario_name,
                               std::time_t now);

}  // namespace dnmpc
