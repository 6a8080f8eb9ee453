#include "fit/ao_bounce_fit.h"

#include <ceres/ceres.h>
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/error.h"
#include "fit/tight_solver.h"

namespace iblab {

namespace {

// AO'(ao, albedo; k) - target, Ceres' automatic derivatives through the one gtao_multibounce the
// approximation shades with (its max(AO, cubic) included).
struct bounce_residual {
    ao_bounce_sample s;

    template <typename T>
    bool operator()(const T* k, T* residual) const {
        const T coefficients[6] = {k[0], k[1], k[2], k[3], k[4], k[5]};
        residual[0] = gtao_multibounce(T(s.ao), T(s.albedo), coefficients) - T(s.target);
        return true;
    }
};

// One albedo: a, b, c themselves, as the constants of lines with zero slope.
struct bounce_residual_at_albedo {
    ao_bounce_sample s;

    template <typename T>
    bool operator()(const T* abc, T* residual) const {
        const T coefficients[6] = {T(0), abc[0], T(0), abc[1], T(0), abc[2]};
        residual[0] = gtao_multibounce(T(s.ao), T(s.albedo), coefficients) - T(s.target);
        return true;
    }
};

struct error_summary {
    double rms = 0, max = 0;
};

error_summary bounce_error(const std::vector<ao_bounce_sample>& samples, const gtao_coefficients& k) {
    double sum = 0, largest = 0;
    for (const ao_bounce_sample& s : samples) {
        double r = double(gtao_multibounce(s.ao, s.albedo, k)) - double(s.target);
        sum += r * r;
        largest = std::max(largest, std::abs(r));
    }
    return {std::sqrt(sum / double(samples.size())), largest};
}

std::array<double, 3> abc_at(const gtao_coefficients& k, double rho) {
    return {k.a_rho * rho + k.a_0, k.b_rho * rho + k.b_0, k.c_rho * rho + k.c_0};
}

// The fit, and its parameters' covariance scaled by the residuals' variance RSS / (n - N) (all NaN
// where Ceres finds it singular).
template <int N>
struct fit_outcome {
    ceres::Solver::Summary summary;
    std::array<double, N * N> covariance;
};

template <typename Residual, int N>
fit_outcome<N> solve(const std::vector<ao_bounce_sample>& samples, double* parameters) {
    ceres::Problem problem;
    for (const ao_bounce_sample& s : samples)
        problem.AddResidualBlock(new ceres::AutoDiffCostFunction<Residual, 1, N>(new Residual{s}), nullptr,
                                 parameters);
    ceres::Solver::Options solver = tight_solver_options();
    fit_outcome<N> out;
    ceres::Solve(solver, &problem, &out.summary);
    ceres::Covariance::Options options;
    options.algorithm_type = ceres::DENSE_SVD;  // N is 3 or 6: a rank-deficient fit is refused
    ceres::Covariance covariance(options);
    const std::vector<std::pair<const double*, const double*>> blocks{{parameters, parameters}};
    if (samples.size() > size_t(N) && covariance.Compute(blocks, &problem) &&
        covariance.GetCovarianceBlock(parameters, parameters, out.covariance.data())) {
        double variance = 2 * out.summary.final_cost / double(samples.size() - size_t(N));  // cost: RSS / 2
        for (double& c : out.covariance) c *= variance;
    } else {
        out.covariance.fill(std::numeric_limits<double>::quiet_NaN());
    }
    return out;
}

std::string abc_text(const std::array<double, 3>& abc) {
    return fmt::format("a {:.4f}, b {:.4f}, c {:.4f}", abc[0], abc[1], abc[2]);
}

// "a 1.2345 +- 0.0012, ..." (a sigma that is not determined: "not determined")
std::string abc_text(const std::array<double, 3>& abc, const std::array<double, 3>& sigma) {
    auto one = [](const char* name, double v, double s) {
        return std::isfinite(s) ? fmt::format("{} {:.4f} +- {:.2g}", name, v, s)
                                : fmt::format("{} {:.4f} (not determined)", name, v);
    };
    return one("a", abc[0], sigma[0]) + ", " + one("b", abc[1], sigma[1]) + ", " + one("c", abc[2], sigma[2]);
}

}  // namespace

namespace {

// L_path / (albedo / pi * E), times AO when `times_ao`, per channel of the masked pixels, where E
// is not tiny and the albedo at least 0.01.
std::vector<ao_bounce_sample> ratio_samples(const image& path_beauty, const image& ao,
                                            const image& irradiance, const image& albedo,
                                            const pixel_mask& lambertian_pixels, bool times_ao) {
    const int w = path_beauty.width, h = path_beauty.height;
    const size_t pixels = size_t(w) * size_t(h);
    for (const image* i : {&ao, &irradiance, &albedo})
        if (i->width != w || i->height != h)
            throw error("ao-bounce samples",
                        fmt::format("layers of {} x {} and {} x {} pixels", w, h, i->width, i->height));
    if (path_beauty.channels < 3 || irradiance.channels < 3 || albedo.channels < 3 || ao.channels < 1 ||
        lambertian_pixels.size() != pixels)
        throw error("ao-bounce samples",
                    "expected RGB beauty, irradiance and albedo, a one-channel AO "
                    "and a mask of the film's size");
    // "tiny" E is relative to the mask's mean
    double sum = 0;
    size_t count = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            if (lambertian_pixels[size_t(y) * size_t(w) + size_t(x)])
                for (int c = 0; c < 3; ++c, ++count) sum += double(irradiance.at(x, y, c));
    const double tiny = count ? 1e-3 * sum / double(count) : 0;
    std::vector<ao_bounce_sample> samples;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            if (!lambertian_pixels[size_t(y) * size_t(w) + size_t(x)]) continue;
            for (int c = 0; c < 3; ++c) {
                double e = irradiance.at(x, y, c), rho = albedo.at(x, y, c), a = ao.at(x, y, 0);
                if (!(e > tiny) || !(rho >= 0.01)) continue;
                double target =
                    double(path_beauty.at(x, y, c)) / (rho / std::numbers::pi * e) * (times_ao ? a : 1);
                if (!std::isfinite(target)) continue;
                samples.push_back({float(a), float(rho), float(target)});
            }
        }
    return samples;
}

}  // namespace

std::vector<ao_bounce_sample> ao_bounce_samples(const image& path_beauty, const image& ao,
                                                const image& irradiance, const image& albedo,
                                                const pixel_mask& lambertian_pixels) {
    return ratio_samples(path_beauty, ao, irradiance, albedo, lambertian_pixels, false);
}

std::vector<ao_bounce_sample> ao_bounce_samples_interreflection(const image& path_beauty, const image& ao,
                                                                const image& visible_irradiance,
                                                                const image& albedo,
                                                                const pixel_mask& lambertian_pixels) {
    return ratio_samples(path_beauty, ao, visible_irradiance, albedo, lambertian_pixels, true);
}

ao_bounce_fit_result fit_ao_bounce(const std::vector<ao_bounce_sample>& samples) {
    if (samples.size() < 6)
        throw error(
            "fit ao-bounce",
            fmt::format("{} samples: too few to fit (no Lambertian pixels with light?)", samples.size()));
    ao_bounce_fit_result r;
    r.samples = samples.size();
    double lo = samples[0].albedo, hi = lo, mean = 0;
    for (const ao_bounce_sample& s : samples) {
        lo = std::min(lo, double(s.albedo));
        hi = std::max(hi, double(s.albedo));
        mean += double(s.albedo);
        double rounded = std::round(double(s.albedo) * 1000) / 1000;
        if (std::find(r.albedos.begin(), r.albedos.end(), rounded) == r.albedos.end())
            r.albedos.push_back(rounded);
    }
    std::sort(r.albedos.begin(), r.albedos.end());
    r.albedo = mean / double(samples.size());
    r.rank_deficient = hi - lo < 0.02;

    ceres::Solver::Summary summary;
    const double not_determined = std::numeric_limits<double>::quiet_NaN();
    r.sigma.fill(not_determined);
    if (r.rank_deficient) {
        // a, b, c at the one albedo; the paper's slopes kept, its constants moved to match
        std::array<double, 3> abc = abc_at(gtao_published, r.albedo);
        std::vector<ao_bounce_sample> at_albedo = samples;
        for (ao_bounce_sample& s : at_albedo) s.albedo = float(r.albedo);
        fit_outcome<3> fit = solve<bounce_residual_at_albedo, 3>(at_albedo, abc.data());
        summary = fit.summary;
        for (size_t i = 0; i < 3; ++i) r.abc_sigma[i] = std::sqrt(fit.covariance[i * 3 + i]);
        const gtao_coefficients& p = gtao_published;
        r.fitted = {p.a_rho, abc[0] - p.a_rho * r.albedo, p.b_rho, abc[1] - p.b_rho * r.albedo,
                    p.c_rho, abc[2] - p.c_rho * r.albedo};
    } else {
        const gtao_coefficients& p = gtao_published;
        double k[6] = {p.a_rho, p.a_0, p.b_rho, p.b_0, p.c_rho, p.c_0};
        fit_outcome<6> fit = solve<bounce_residual, 6>(samples, k);
        summary = fit.summary;
        r.fitted = {k[0], k[1], k[2], k[3], k[4], k[5]};
        auto cov = [&](size_t i, size_t j) { return fit.covariance[i * 6 + j]; };
        for (size_t i = 0; i < 6; ++i) r.sigma[i] = std::sqrt(cov(i, i));
        // a(rho) = a_rho rho + a_0: its variance at the mean albedo, the pair's covariance included
        for (size_t i = 0; i < 3; ++i) {
            size_t slope = 2 * i, constant = 2 * i + 1;
            r.abc_sigma[i] = std::sqrt(r.albedo * r.albedo * cov(slope, slope) + cov(constant, constant) +
                                       2 * r.albedo * cov(slope, constant));
        }
    }
    r.summary = summary.BriefReport();
    r.converged = summary.termination_type == ceres::CONVERGENCE;
    r.abc_published = abc_at(gtao_published, r.albedo);
    r.abc_fitted = abc_at(r.fitted, r.albedo);

    error_summary before = bounce_error(samples, gtao_published), after = bounce_error(samples, r.fitted);
    r.rms_published = before.rms;
    r.max_published = before.max;
    r.rms_fitted = after.rms;
    r.max_fitted = after.max;

    // Reproduced when refitting buys little: the published RMS within 10% (plus 0.002, below
    // which the ground truth's noise decides) of the best this cubic can do on the scene.
    bool reproduced = r.rms_published <= 1.1 * r.rms_fitted + 0.002;
    r.verdict = fmt::format(
        "{}: RMS of AO' {:.4f} with the published coefficients, {:.4f} refitted ({} samples); at albedo "
        "{:.3f}: published {}, fitted {}{}",
        reproduced ? "reproduced" : "contradicted", r.rms_published, r.rms_fitted, r.samples, r.albedo,
        abc_text(r.abc_published), abc_text(r.abc_fitted, r.abc_sigma),
        r.rank_deficient
            ? " (one albedo in the scene: only a, b, c at it are determined; the six coefficients "
              "are not, and their slopes in rho are the paper's)"
            : "");
    return r;
}

pixel_mask lambertian_pixels(const scene& s, const image& material_id) {
    pixel_mask mask(size_t(material_id.width) * size_t(material_id.height), 0);
    for (size_t p = 0; p < mask.size(); ++p) {
        float id = material_id.data[p * size_t(material_id.channels)];
        // id_background and id_mixed are negative: neither an object's nor one material's pixel
        mask[p] = id >= 0 && size_t(id) < s.materials.size() &&
                  s.materials[size_t(id)].type == material_type::lambertian;
    }
    return mask;
}

}  // namespace iblab
