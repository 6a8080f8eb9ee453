#include "fit/fresnel_fit.h"

#include <ceres/ceres.h>
#include <fmt/core.h>
#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <numbers>

#include "approx/fresnel_schlick.h"
#include "core/error.h"
#include "fit/tight_solver.h"
#include "renderer/fresnel.h"

namespace iblab {

namespace {

// sqrt(w) (Schlick(cos_i; eta, p) - target): weighted least squares. Ceres' automatic
// derivatives go through the project's one fresnel_schlick (a template over the scalar), so the
// fit differentiates exactly the formula the approximations shade with, TIR branch included.
struct schlick_residual {
    fresnel_sample s;

    template <typename T>
    bool operator()(const T* eta, const T* power, T* residual) const {
        residual[0] = T(std::sqrt(s.weight)) * (fresnel_schlick(T(s.cos_i), eta[0], power[0]) - T(s.target));
        return true;
    }
};

struct error_summary {
    double rms = 0, max = 0;
};

error_summary schlick_error(const std::vector<fresnel_sample>& samples, double eta, double power) {
    double sum = 0, weights = 0, largest = 0;
    for (const fresnel_sample& s : samples) {
        double r = fresnel_schlick(s.cos_i, eta, power) - s.target;
        sum += s.weight * r * r;
        weights += s.weight;
        largest = std::max(largest, std::abs(r));
    }
    return {std::sqrt(sum / weights), largest};
}

// Ceres logs through glog, which without InitGoogleLogging prints "WARNING: Logging before
// InitGoogleLogging() ..." and then every message to stderr (e.g. the covariance's rank deficiency).
// iblab reports what it needs itself: glog is initialised once with everything but FATAL muted.
void quiet_glog() {
    static std::once_flag once;
    std::call_once(once, [] {
        if (!google::IsGoogleLoggingInitialized()) google::InitGoogleLogging("iblab");
        FLAGS_minloglevel = google::GLOG_FATAL;
        FLAGS_logtostderr = false;
        FLAGS_stderrthreshold = google::GLOG_FATAL;
    });
}

double ior_eta(const fresnel_fit_options& o) {
    return o.inside ? o.ior : 1 / o.ior;
}

void check_options(const fresnel_fit_options& o) {
    if (!(o.ior > 1) || !std::isfinite(o.ior))
        throw error("--ior", fmt::format("must be a finite number above 1, not {}", o.ior));
    if (!(o.eta_min > 0 && o.eta_min < o.eta_max && o.power_min > 0 && o.power_min < o.power_max))
        throw error("fit bounds", "need 0 < eta_min < eta_max and 0 < power_min < power_max");
    if (ior_eta(o) < o.eta_min || ior_eta(o) > o.eta_max)
        throw error("--ior", fmt::format("its eta {} is outside the fit's bounds [{}, {}]", ior_eta(o),
                                         o.eta_min, o.eta_max));
}

}  // namespace

namespace {

// A quadrature over a variable x (the cosine, or the angle for uniform_angle): points x and
// weights dx, the measure's density not yet applied.
struct quadrature {
    std::vector<double> x, dx;
};

// The midpoint rule on [0, length].
quadrature midpoints(int n, double length) {
    quadrature q;
    for (int k = 0; k < n; ++k) {
        q.x.push_back((k + 0.5) / n * length);
        q.dx.push_back(length / n);
    }
    return q;
}

constexpr int gauss_points = 8;

// The nodes and weights of 8-point Gauss-Legendre on [0, 1]: Newton's iteration on the roots of
// P_8, evaluated by the three-term recurrence (Abramowitz & Stegun 25.4.29).
const std::vector<std::pair<double, double>>& gauss_legendre() {
    static const std::vector<std::pair<double, double>> rule = [] {
        const int n = gauss_points;
        std::vector<std::pair<double, double>> r;
        for (int i = 1; i <= n; ++i) {
            double x = std::cos(std::numbers::pi * (i - 0.25) / (n + 0.5)), dp = 1;
            for (int iteration = 0; iteration < 100; ++iteration) {
                double p0 = 1, p1 = x;
                for (int k = 2; k <= n; ++k) {
                    double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
                    p0 = p1;
                    p1 = p2;
                }
                dp = n * (x * p1 - p0) / (x * x - 1);
                double step = p1 / dp;
                x -= step;
                if (std::abs(step) < 1e-16) break;
            }
            r.push_back({(x + 1) / 2, 1 / ((1 - x * x) * dp * dp)});  // weight 2 / (...) halved
        }
        return r;
    }();
    return rule;
}

// Inside the glass the exact Fresnel has a square-root kink at the critical angle: F = 1 on the
// TIR side, and 1 - F grows as sqrt(x - x_c) on the other (cos_t = sqrt(1 - eta^2 sin^2)), and
// Schlick has one at its own eta's critical angle. The midpoint rule across them converges only as
// h^1.5 (eta off by 8e-4 at 1024 points). So [0, length] is split at the kinks, and each piece
// [a, b] is mapped by the smoothstep x = a + (b - a)(3u^2 - 2u^3): its Jacobian vanishes at both
// ends, which turns a square root there into a smooth function of u, integrated by Gauss-Legendre.
quadrature split_at(int n, double length, std::vector<double> kinks) {
    std::vector<double> ends{0.0};
    std::sort(kinks.begin(), kinks.end());
    for (double k : kinks)
        if (k > ends.back() && k < length) ends.push_back(k);
    ends.push_back(length);
    const int pieces = int(ends.size()) - 1, least = 2 * gauss_points;  // even a sliver between kinks
    quadrature q;
    int left = n;
    for (int i = 0; i < pieces; ++i) {
        double a = ends[size_t(i)], b = ends[size_t(i) + 1];
        int m = i + 1 == pieces ? left
                                : std::clamp(int(std::lround(n * (b - a) / length)), least,
                                             std::max(least, left - least * (pieces - 1 - i)));
        m = std::max(1, std::min(m, left - (pieces - 1 - i)));
        left -= m;
        // composite 8-point Gauss-Legendre in u: the integrand is smooth in u, and the fit's flat
        // direction (the power) needs more than the midpoint rule's h^2 from 1024 points
        const int panels = std::max(1, m / gauss_points);
        for (int j = 0; j < panels; ++j)
            for (const auto& [node, weight] : gauss_legendre()) {
                double u = (j + node) / panels;
                q.x.push_back(a + (b - a) * u * u * (3 - 2 * u));
                q.dx.push_back((b - a) * 6 * u * (1 - u) * weight / panels);
            }
    }
    return q;
}

// Where a kink of the inside Fresnel lies for eta > 1, in the measure's variable.
double critical_point(double eta, bool by_angle) {
    double sin_c = 1 / eta;
    return by_angle ? std::asin(sin_c) : std::sqrt(1 - sin_c * sin_c);
}

}  // namespace

std::vector<fresnel_sample> exact_fresnel_samples(const fresnel_fit_options& o) {
    check_options(o);
    if (o.samples < 3 || o.samples > 10'000'000)
        throw error("--samples", fmt::format("must be between 3 and 10000000, not {}", o.samples));
    const int n = o.samples;
    const double eta = ior_eta(o);
    // the variable the measure is uniform in: the angle for uniform_angle, else the cosine
    const bool by_angle = o.measure == angle_measure::uniform_angle;
    const double length = by_angle ? std::numbers::pi / 2 : 1.0;
    quadrature q = midpoints(n, length);
    if (o.inside) {
        std::vector<double> kinks{critical_point(eta, by_angle)};
        if (o.schlick_eta > 1) kinks.push_back(critical_point(o.schlick_eta, by_angle));
        q = split_at(n, length, kinks);
    }
    std::vector<double> cosines(q.x.size()), weights(q.x.size());
    for (size_t k = 0; k < q.x.size(); ++k) {
        cosines[k] = by_angle ? std::cos(q.x[k]) : q.x[k];
        weights[k] = q.dx[k] / length;
    }
    if (o.measure == angle_measure::histogram) {
        // Each bin's mass spread over the points that fall in it, in proportion to their dx.
        const std::vector<double>& h = o.cos_histogram;
        int bins = int(h.size());
        if (bins == 0) throw error("histogram", "the measure's histogram has no bins");
        if (n < bins)
            throw error("--samples",
                        fmt::format("{} samples cannot resolve a histogram of {} bins", n, bins));
        double total = 0;
        for (double w : h) {
            if (!(w >= 0) || !std::isfinite(w)) throw error("histogram", "weights must be finite and >= 0");
            total += w;
        }
        if (!(total > 0)) throw error("histogram", "the measure's histogram is empty");
        auto bin_of = [&](double c) { return std::min(int(c * bins), bins - 1); };
        std::vector<double> dx_in(size_t(bins), 0.0);
        for (size_t k = 0; k < cosines.size(); ++k) dx_in[size_t(bin_of(cosines[k]))] += q.dx[k];
        for (int b = 0; b < bins; ++b)
            if (h[size_t(b)] > 0 && !(dx_in[size_t(b)] > 0))
                throw error("--samples", fmt::format("{} samples leave bin {} of the histogram empty", n, b));
        for (size_t k = 0; k < cosines.size(); ++k) {
            size_t b = size_t(bin_of(cosines[k]));
            weights[k] = h[b] / total * q.dx[k] / dx_in[b];
        }
    }
    std::vector<fresnel_sample> samples;
    for (size_t k = 0; k < cosines.size(); ++k)
        if (weights[k] > 0) samples.push_back({cosines[k], fresnel_dielectric(cosines[k], eta), weights[k]});
    return samples;
}

fresnel_fit_result fit_schlick(const std::vector<fresnel_sample>& samples, const fresnel_fit_options& o) {
    check_options(o);
    if (samples.size() < 3) throw error("fit", "needs at least 3 samples for 2 parameters");
    for (const fresnel_sample& s : samples)
        if (!std::isfinite(s.cos_i) || !std::isfinite(s.target) || !(s.weight > 0) ||
            !std::isfinite(s.weight))
            throw error("fit", "samples must be finite, with positive weights");

    quiet_glog();
    fresnel_fit_result r;
    r.samples = samples;
    r.eta_lower = o.inside ? std::max(o.eta_min, 1.0) : o.eta_min;
    r.eta_upper = o.inside ? o.eta_max : std::min(o.eta_max, 1.0);
    r.eta_start = std::clamp(o.eta0 > 0 ? o.eta0 : ior_eta(o), r.eta_lower, r.eta_upper);
    r.power_start = std::clamp(o.power0, o.power_min, o.power_max);
    double eta = r.eta_start, power = r.power_start;

    ceres::Problem problem;
    for (const fresnel_sample& s : samples)
        problem.AddResidualBlock(
            new ceres::AutoDiffCostFunction<schlick_residual, 1, 1, 1>(new schlick_residual{s}), nullptr,
            &eta, &power);
    problem.SetParameterLowerBound(&eta, 0, r.eta_lower);
    problem.SetParameterUpperBound(&eta, 0, r.eta_upper);
    problem.SetParameterLowerBound(&power, 0, o.power_min);
    problem.SetParameterUpperBound(&power, 0, o.power_max);

    ceres::Solver::Options solver = tight_solver_options();  // synthetic Schlick data come back to ~1e-6
    ceres::Solver::Summary summary;
    ceres::Solve(solver, &problem, &summary);
    r.summary = summary.BriefReport();
    r.converged = summary.termination_type == ceres::CONVERGENCE;
    r.eta = eta;
    r.power = power;

    // Formal covariance: (J^T J)^-1 times the residual variance 2 cost / (N - 2), with J^T J
    // (2 x 2) summed from Ceres' Jacobian at the fit and inverted here. (ceres::Covariance's SVD
    // returns 0 for a zero Jacobian instead of failing, and refuses the inside fits' badly scaled
    // but regular ones: d/d eta grows without bound at Schlick's critical angle.) Rank-deficient:
    // a diagonal of 0, or 1 - correlation^2 at round-off.
    ceres::CRSMatrix jacobian;
    problem.Evaluate(ceres::Problem::EvaluateOptions(), nullptr, nullptr, nullptr, &jacobian);
    double jtj[2][2] = {{0, 0}, {0, 0}};
    for (int row = 0; row < jacobian.num_rows; ++row) {
        double d[2] = {0, 0};
        for (int k = jacobian.rows[size_t(row)]; k < jacobian.rows[size_t(row) + 1]; ++k)
            d[jacobian.cols[size_t(k)]] = jacobian.values[size_t(k)];
        for (int i = 0; i < 2; ++i)
            for (int j = 0; j < 2; ++j) jtj[i][j] += d[i] * d[j];
    }
    double det = jtj[0][0] * jtj[1][1] - jtj[0][1] * jtj[1][0];
    r.covariance_ok = jtj[0][0] > 0 && jtj[1][1] > 0 && std::isfinite(jtj[0][0] + jtj[1][1]) &&
                      det > 1e-12 * jtj[0][0] * jtj[1][1];
    if (r.covariance_ok) {
        double variance = 2 * summary.final_cost / double(samples.size() - 2);
        double c_ee = jtj[1][1] / det, c_pp = jtj[0][0] / det, c_ep = -jtj[0][1] / det;
        r.sigma_eta = std::sqrt(c_ee * variance);
        r.sigma_power = std::sqrt(c_pp * variance);
        r.correlation = c_ep / std::sqrt(c_ee * c_pp);
    }

    error_summary before = schlick_error(samples, ior_eta(o), 5);
    error_summary after = schlick_error(samples, r.eta, r.power);
    r.rms_before = before.rms;
    r.max_before = before.max;
    r.rms_after = after.rms;
    r.max_after = after.max;
    return r;
}

fresnel_fit_result fit_fresnel(const fresnel_fit_options& options) {
    fresnel_fit_result r = fit_schlick(exact_fresnel_samples(options), options);
    // inside: again with the quadrature split at the fitted Schlick's kink too, until it stays put
    for (int again = 0; options.inside && again < 4; ++again) {
        fresnel_fit_options o = options;
        o.schlick_eta = r.eta;
        o.eta0 = r.eta;
        o.power0 = r.power;
        fresnel_fit_result next = fit_schlick(exact_fresnel_samples(o), o);
        bool settled = std::abs(next.eta - r.eta) < 1e-9;
        next.eta_start = r.eta_start;
        next.power_start = r.power_start;
        r = std::move(next);
        if (settled) break;
    }
    return r;
}

}  // namespace iblab
