#include "tests/chi2.h"

#include <fmt/core.h>

#include <cmath>

namespace iblab::testing {

double gamma_q(double a, double x) {
    if (x <= 0) return 1;
    double log_prefix = a * std::log(x) - x - std::lgamma(a);
    if (x < a + 1) {
        // series for P(a, x)
        double term = 1 / a, sum = term;
        for (int n = 1; n < 10000 && std::abs(term) > 1e-16 * std::abs(sum); ++n) {
            term *= x / (a + n);
            sum += term;
        }
        return 1 - sum * std::exp(log_prefix);
    }
    // Lentz's continued fraction for Q(a, x)
    double b = x + 1 - a, c = 1e300, d = 1 / b, h = d;
    for (int i = 1; i < 10000; ++i) {
        double an = -i * (i - a);
        b += 2;
        d = an * d + b;
        if (std::abs(d) < 1e-300) d = 1e-300;
        c = b + an / c;
        if (std::abs(c) < 1e-300) c = 1e-300;
        d = 1 / d;
        double delta = d * c;
        h *= delta;
        if (std::abs(delta - 1) < 1e-16) break;
    }
    return std::exp(log_prefix) * h;
}

chi2_result chi2_test(const std::vector<double>& observed, const std::vector<double>& expected) {
    chi2_result r;
    double pooled_observed = 0, pooled_expected = 0;
    int cells = 0, pooled_cells = 0;
    for (size_t i = 0; i < observed.size(); ++i) {
        if (expected[i] < 5) {
            pooled_observed += observed[i];
            pooled_expected += expected[i];
            ++pooled_cells;
            continue;
        }
        double d = observed[i] - expected[i];
        r.statistic += d * d / expected[i];
        ++cells;
    }
    if (pooled_expected > 0) {
        double d = pooled_observed - pooled_expected;
        r.statistic += d * d / std::max(pooled_expected, 5.0);
        ++cells;
    } else if (pooled_observed > 0) {
        r.statistic = INFINITY;  // samples where the pdf says none can be
    }
    r.degrees_of_freedom = std::max(cells - 1, 1);
    r.p_value = std::isfinite(r.statistic) ? gamma_q(r.degrees_of_freedom / 2.0, r.statistic / 2) : 0;
    r.summary = fmt::format(
        "chi2 = {:.2f}, dof = {}, p = {:.4g} ({} cells, {} pooled with {} observed / {:.1f} expected)",
        r.statistic, r.degrees_of_freedom, r.p_value, observed.size(), pooled_cells, pooled_observed,
        pooled_expected);
    return r;
}

}  // namespace iblab::testing
