// The Ceres solver settings of the fits whose tests recover known parameters to 1e-4 and better
// (Schlick's eta and power, GTAO's cubic): dense QR, tight tolerances, no log on the terminal.
#pragma once

#include <ceres/ceres.h>

namespace iblab {

inline ceres::Solver::Options tight_solver_options() {
    ceres::Solver::Options solver;
    solver.linear_solver_type = ceres::DENSE_QR;
    solver.max_num_iterations = 200;
    solver.function_tolerance = 1e-15;
    solver.gradient_tolerance = 1e-16;
    solver.parameter_tolerance = 1e-14;
    solver.logging_type = ceres::SILENT;
    solver.minimizer_progress_to_stdout = false;
    return solver;
}

}  // namespace iblab
