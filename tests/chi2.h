// Pearson's chi-square goodness-of-fit test, as Mitsuba's sampler tests run it: cells whose
// expected count is below 5 are pooled into one, and the null hypothesis (the sampler draws
// from its pdf) is rejected at a significance level alpha.
#pragma once

#include <string>
#include <vector>

namespace iblab::testing {

struct chi2_result {
    double statistic = 0;
    int degrees_of_freedom = 0;
    double p_value = 1;
    std::string summary;  // for the failure message
};

/// observed and expected counts per cell (expected summing to the number of samples).
chi2_result chi2_test(const std::vector<double>& observed, const std::vector<double>& expected);

/// Upper regularized incomplete gamma function Q(a, x).
double gamma_q(double a, double x);

}  // namespace iblab::testing
