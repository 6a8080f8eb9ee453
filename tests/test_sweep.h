// Finding a sweep's charts and curves by name, for the sweeps' tests.
#pragma once

#include <gtest/gtest.h>

#include "sweep/sweep.h"

namespace iblab {

/// A sweep at --quick size.
inline sweep_result run_quick(sweep_kind kind) {
    sweep_options o;
    o.kind = kind;
    o.quick = true;
    return run_sweep(o);
}

inline const sweep_chart& chart_named(const sweep_result& r, const std::string& name) {
    for (const sweep_chart& c : r.charts)
        if (c.name == name) return c;
    ADD_FAILURE() << "no chart " << name;
    return r.charts.at(0);
}

inline const sweep_series& series_named(const sweep_chart& c, const std::string& label) {
    for (const sweep_series& s : c.series)
        if (s.label == label) return s;
    ADD_FAILURE() << "no series " << label << " in " << c.name;
    return c.series.at(0);
}

}  // namespace iblab
