// Every BSDF sampler against its pdf, as Mitsuba tests them: a chi-square test of about 1e6
// samples binned over the sphere, against expected counts from a numerical integral of the pdf.
// Plus the delta lobes (mirror, smooth dielectric), the GGX normalizations, and the shading-
// normal rule of CONVENTIONS.md section 4.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "renderer/bsdf.h"
#include "renderer/fresnel.h"
#include "renderer/rng.h"
#include "tests/chi2.h"

namespace {

using iblab::vec2;
using iblab::vec3;
using iblab::testing::chi2_result;
using iblab::testing::chi2_test;

constexpr double pi_d = 3.14159265358979323846;
constexpr double alpha_level = 0.01;  // significance level of every chi-square test
constexpr int chi2_samples = 1'000'000;

double radians(double degrees) {
    return degrees * pi_d / 180;
}

// ---- quadrature -------------------------------------------------------------------------------

// Gauss-Legendre nodes and weights on [-1, 1]: the roots of P_n by Newton's method from
// Tricomi's initial guesses, weights 2 / ((1 - x^2) P_n'(x)^2).
struct quadrature_rule {
    std::vector<double> nodes, weights;
};

quadrature_rule gauss_legendre(int n) {
    quadrature_rule rule{std::vector<double>(size_t(n)), std::vector<double>(size_t(n))};
    for (int i = 0; i < n; ++i) {
        double x = std::cos(pi_d * (i + 0.75) / (n + 0.5)), derivative = 0;
        for (int iteration = 0; iteration < 100; ++iteration) {
            // P_n(x) and P_{n-1}(x) by Bonnet's recurrence.
            double p = 1, p_previous = 0;
            for (int k = 1; k <= n; ++k) {
                double p_next = ((2 * k - 1) * x * p - (k - 1) * p_previous) / k;
                p_previous = p;
                p = p_next;
            }
            derivative = n * (x * p - p_previous) / (x * x - 1);
            double step = p / derivative;
            x -= step;
            if (std::abs(step) < 1e-15) break;
        }
        rule.nodes[size_t(i)] = x;
        rule.weights[size_t(i)] = 2 / ((1 - x * x) * derivative * derivative);
    }
    return rule;
}

const quadrature_rule& gauss_legendre_8() {
    static const quadrature_rule rule = gauss_legendre(8);
    return rule;
}

// Tensor Gauss-Legendre rule for f(a, b) over [a0, a1] x [b0, b1].
template <class function>
double integrate_2d(const quadrature_rule& rule, const function& f, double a0, double a1, double b0,
                    double b1) {
    double half_a = (a1 - a0) / 2, mid_a = (a0 + a1) / 2;
    double half_b = (b1 - b0) / 2, mid_b = (b0 + b1) / 2;
    double sum = 0;
    for (size_t i = 0; i < rule.nodes.size(); ++i)
        for (size_t j = 0; j < rule.nodes.size(); ++j)
            sum += rule.weights[i] * rule.weights[j] *
                   f(mid_a + half_a * rule.nodes[i], mid_b + half_b * rule.nodes[j]);
    return sum * half_a * half_b;
}

// Adaptive cubature: a rectangle is split in four until the 8x8 rule and the sum of its four
// quarters agree. The GGX lobes are peaked, and with a tilted shading normal the pdf jumps
// along curves that do not follow the cell edges; a fixed rule would mis-state those cells.
struct adaptive_result {
    double integral = 0;
    double error_estimate = 0;  // sum of |coarse - fine| over the accepted rectangles
};

template <class function>
void integrate_adaptive(const function& f, double a0, double a1, double b0, double b1, double coarse,
                        double tolerance, int depth, adaptive_result& result) {
    const quadrature_rule& rule = gauss_legendre_8();
    double am = (a0 + a1) / 2, bm = (b0 + b1) / 2;
    double q[4] = {integrate_2d(rule, f, a0, am, b0, bm), integrate_2d(rule, f, am, a1, b0, bm),
                   integrate_2d(rule, f, a0, am, bm, b1), integrate_2d(rule, f, am, a1, bm, b1)};
    double fine = q[0] + q[1] + q[2] + q[3];
    if (std::abs(fine - coarse) <= tolerance || depth == 0) {
        result.integral += fine;
        result.error_estimate += std::abs(fine - coarse);
        return;
    }
    // Halving (not quartering) the tolerance lets a jump along a curve converge: the error of
    // the rectangles it crosses shrinks fourfold per level while their number doubles.
    integrate_adaptive(f, a0, am, b0, bm, q[0], tolerance / 2, depth - 1, result);
    integrate_adaptive(f, am, a1, b0, bm, q[1], tolerance / 2, depth - 1, result);
    integrate_adaptive(f, a0, am, bm, b1, q[2], tolerance / 2, depth - 1, result);
    integrate_adaptive(f, am, a1, bm, b1, q[3], tolerance / 2, depth - 1, result);
}

// ---- binning over the sphere --------------------------------------------------------------------

// Cells over (cos theta, phi) about a frame's z axis, whose Jacobian to solid angle is 1. The
// cos theta edges are uniform in theta rather than in cos theta so that a lobe around the pole
// spreads over several rows; theta = 90 degrees is an edge, where the reflection-only pdfs jump
// to zero. The last cell counts the samples that failed.
struct sphere_binning {
    iblab::frame frame;
    int rows = 30, columns = 40;

    int cells() const { return rows * columns + 1; }
    int failed_cell() const { return rows * columns; }
    double cos_edge(int row) const { return std::cos(pi_d * row / rows); }  // descending
    double phi_edge(int column) const { return 2 * pi_d * column / columns; }

    int cell(vec3 w) const {
        vec3 local = frame.to_local(w);
        double x = local.x, y = local.y, z = local.z;
        double r = std::sqrt(x * x + y * y + z * z);
        double theta = std::acos(std::clamp(z / r, -1.0, 1.0));
        double phi = std::atan2(y, x);
        if (phi < 0) phi += 2 * pi_d;
        int row = std::clamp(int(theta / pi_d * rows), 0, rows - 1);
        int column = std::clamp(int(phi / (2 * pi_d) * columns), 0, columns - 1);
        return row * columns + column;
    }

    vec3 direction(double cos_theta, double phi) const {
        double sin_theta = std::sqrt(std::max(0.0, 1 - cos_theta * cos_theta));
        vec3 local{float(sin_theta * std::cos(phi)), float(sin_theta * std::sin(phi)), float(cos_theta)};
        return frame.to_world(local);
    }
};

struct expected_probabilities {
    std::vector<double> cells;  // per cell, including the failed-sample cell
    double integral = 0;        // of the pdf over the sphere
    double error_estimate = 0;  // of that integral, from the adaptive cubature
};

expected_probabilities integrate_pdf(const sphere_binning& binning, const iblab::surface& s, vec3 wo) {
    expected_probabilities result;
    result.cells.assign(size_t(binning.cells()), 0.0);
    auto pdf = [&](double cos_theta, double phi) {
        return double(iblab::bsdf_pdf(s, wo, binning.direction(cos_theta, phi)));
    };
    for (int row = 0; row < binning.rows; ++row) {
        // Integrate from the lower edge up, so that the cos theta interval runs forwards.
        double c0 = binning.cos_edge(row + 1), c1 = binning.cos_edge(row);
        for (int column = 0; column < binning.columns; ++column) {
            double p0 = binning.phi_edge(column), p1 = binning.phi_edge(column + 1);
            double coarse = integrate_2d(gauss_legendre_8(), pdf, c0, c1, p0, p1);
            adaptive_result cell;
            integrate_adaptive(pdf, c0, c1, p0, p1, coarse, 1e-7, 8, cell);
            result.cells[size_t(row * binning.columns + column)] = cell.integral;
            result.integral += cell.integral;
            result.error_estimate += cell.error_estimate;
        }
    }
    result.cells[size_t(binning.failed_cell())] = std::max(0.0, 1 - result.integral);
    return result;
}

// ---- samples ----------------------------------------------------------------------------------

// Plain PCG32 rather than iblab::sampler: the test should see independent uniform numbers, not
// the renderer's stratified sequence.
struct test_random {
    iblab::pcg32 rng;
    explicit test_random(uint64_t seed) : rng(seed, 54) {}
    float next1d() { return iblab::to_unit_float(rng.next()); }
    vec2 next2d() {
        float x = next1d();
        return {x, next1d()};
    }
};

vec3 direction_at(double degrees) {
    return {float(std::sin(radians(degrees))), 0, float(std::cos(radians(degrees)))};
}

// ng = +z; ns tilted by `tilt` degrees towards +x.
iblab::surface make_surface(iblab::material_type type, double tilt = 0, float roughness = 0) {
    iblab::surface s;
    s.p = vec3(0);
    s.ng = {0, 0, 1};
    s.ns = direction_at(tilt);
    s.type = type;
    s.base_color = {0.9f, 0.6f, 0.3f};
    s.alpha = roughness * roughness;
    return s;
}

constexpr double tilt_deg = 10;

struct chi2_case {
    std::string name;
    iblab::surface surface;
    vec3 wo;
};

// Bins chi2_samples samples of the BSDF, checks no sample lands where the pdf is zero, and
// runs the chi-square test against the integrated pdf. Returns the pdf's integral.
double expect_sampler_matches_pdf(const chi2_case& c, uint64_t seed) {
    SCOPED_TRACE(c.name);
    sphere_binning binning{iblab::frame::from_normal(c.surface.ng)};
    expected_probabilities expected = integrate_pdf(binning, c.surface, c.wo);
    // The quadrature must state the pdf's integral accurately, or the test measures it instead
    // of the sampler; and no pdf integrates to more than 1.
    EXPECT_LT(expected.error_estimate, 1e-4);
    EXPECT_LT(expected.integral, 1 + 1e-4);

    std::vector<double> observed(size_t(binning.cells()), 0.0);
    test_random random(seed);
    int impossible = 0;
    for (int i = 0; i < chi2_samples; ++i) {
        vec2 u = random.next2d();
        std::optional<iblab::bsdf_sample> sample =
            iblab::bsdf_sample_direction(c.surface, c.wo, u, random.next1d());
        int cell = sample ? binning.cell(sample->wi) : binning.failed_cell();
        observed[size_t(cell)] += 1;
        if (sample && expected.cells[size_t(cell)] == 0) ++impossible;
    }
    EXPECT_EQ(impossible, 0) << "samples in cells where the pdf is zero";

    std::vector<double> expected_counts(expected.cells.size());
    for (size_t i = 0; i < expected.cells.size(); ++i) expected_counts[i] = expected.cells[i] * chi2_samples;
    chi2_result r = chi2_test(observed, expected_counts);
    std::printf("[ chi2     ] %s: %s; pdf integral %.6f (+- %.1e)\n", c.name.c_str(), r.summary.c_str(),
                expected.integral, expected.error_estimate);
    EXPECT_GT(r.p_value, alpha_level) << r.summary;
    return expected.integral;
}

bool near_relative(double a, double b, double tolerance) {
    return std::abs(a - b) <= tolerance * std::max(std::abs(a), std::abs(b));
}

// For random wo and samples: the sample's pdf is bsdf_pdf, and its weight is eval / pdf.
void expect_sample_agrees_with_eval(const iblab::surface& s, uint64_t seed) {
    test_random random(seed);
    int checked = 0;
    for (int i = 0; i < 20000; ++i) {
        // wo uniform over the hemisphere of ng (the reflection-only BSDFs see normals facing wo).
        float z = random.next1d(), phi = 2 * iblab::pi * random.next1d();
        float r = std::sqrt(std::max(0.0f, 1 - z * z));
        vec3 wo{r * std::cos(phi), r * std::sin(phi), z};
        vec2 u = random.next2d();
        std::optional<iblab::bsdf_sample> sample = iblab::bsdf_sample_direction(s, wo, u, 0.5f);
        if (!sample) continue;
        ++checked;
        ASSERT_FALSE(sample->delta);
        float pdf = iblab::bsdf_pdf(s, wo, sample->wi);
        vec3 f = iblab::bsdf_eval(s, wo, sample->wi);
        ASSERT_TRUE(near_relative(sample->pdf, pdf, 1e-4))
            << "sample pdf " << sample->pdf << ", bsdf_pdf " << pdf << " (sample " << i << ")";
        for (int k = 0; k < 3; ++k)
            ASSERT_TRUE(near_relative(sample->weight[k], f[k] / pdf, 1e-3))
                << "weight " << sample->weight[k] << ", eval / pdf " << f[k] / pdf << " (sample " << i << ")";
    }
    EXPECT_GT(checked, 10000);
}

}  // namespace

TEST(bsdf_chi2, gauss_legendre_rule_is_exact_for_polynomials) {
    // An n-point rule integrates x^k exactly for k < 2n: 2 / (k + 1) for even k, 0 for odd.
    quadrature_rule rule = gauss_legendre(8);
    for (int k = 0; k < 16; ++k) {
        double sum = 0;
        for (size_t i = 0; i < rule.nodes.size(); ++i) sum += rule.weights[i] * std::pow(rule.nodes[i], k);
        EXPECT_NEAR(sum, k % 2 == 0 ? 2.0 / (k + 1) : 0.0, 1e-13) << "x^" << k;
    }
}

TEST(bsdf_chi2, lambertian) {
    iblab::surface s = make_surface(iblab::material_type::lambertian);
    vec3 wo = direction_at(30);
    expect_sampler_matches_pdf({"lambertian, wo 30 deg", s, wo}, 1);
    // A cosine lobe is smooth; the quadrature must find its integral of 1.
    EXPECT_NEAR(integrate_pdf(sphere_binning{iblab::frame::from_normal(s.ng)}, s, wo).integral, 1, 1e-5);
}

TEST(bsdf_chi2, lambertian_tilted_shading_normal) {
    // Samples below ng fail; with wo between the two tangent planes almost all of them do.
    iblab::surface s = make_surface(iblab::material_type::lambertian, tilt_deg);
    expect_sampler_matches_pdf({"lambertian tilted, wo 30 deg", s, direction_at(-30)}, 2);
    vec3 wo = direction_at(-85);
    ASSERT_GT(iblab::dot(wo, s.ng), 0);
    ASSERT_LT(iblab::dot(wo, s.ns), 0);
    expect_sampler_matches_pdf({"lambertian tilted, wo 85 deg between ng and ns", s, wo}, 3);
}

TEST(bsdf_chi2, glossy) {
    uint64_t seed = 10;
    for (float roughness : {0.3f, 0.6f, 0.9f}) {
        for (double wo_deg : {0.0, 45.0, 80.0}) {
            iblab::surface s = make_surface(iblab::material_type::glossy, 0, roughness);
            std::string name = "glossy roughness " + std::to_string(roughness).substr(0, 3) + ", wo " +
                               std::to_string(int(wo_deg)) + " deg";
            double integral = expect_sampler_matches_pdf({name, s, direction_at(wo_deg)}, seed++);
            // At normal incidence wi = reflect(n, h) is above the horizon iff theta_h < 45 deg,
            // and GGX's P(tan^2 theta_h < t) = t / (alpha^2 + t): an independent check of both
            // the quadrature and the failed-sample mass.
            if (wo_deg == 0) {
                EXPECT_NEAR(integral, 1 / (1 + double(s.alpha * s.alpha)), 1e-4);
            }
        }
    }
}

TEST(bsdf_chi2, glossy_tilted_shading_normal) {
    iblab::surface rough = make_surface(iblab::material_type::glossy, tilt_deg, 0.6f);
    expect_sampler_matches_pdf({"glossy tilted roughness 0.6, wo 45 deg", rough, direction_at(45)}, 20);
    iblab::surface smooth = make_surface(iblab::material_type::glossy, tilt_deg, 0.3f);
    expect_sampler_matches_pdf({"glossy tilted roughness 0.3, wo 80 deg from ns", smooth, direction_at(-70)},
                               21);
}

TEST(bsdf_sampling, sample_pdf_and_weight_agree_with_eval) {
    uint64_t seed = 100;
    for (double tilt : {0.0, tilt_deg}) {
        SCOPED_TRACE("tilt " + std::to_string(tilt));
        expect_sample_agrees_with_eval(make_surface(iblab::material_type::lambertian, tilt), seed++);
        for (float roughness : {0.3f, 0.6f, 0.9f}) {
            SCOPED_TRACE("glossy roughness " + std::to_string(roughness));
            expect_sample_agrees_with_eval(make_surface(iblab::material_type::glossy, tilt, roughness),
                                           seed++);
        }
    }
}

// ---- GGX --------------------------------------------------------------------------------------

namespace {

// Composite Gauss-Legendre over theta in [0, pi / 2] on panels graded geometrically towards
// the pole, where the GGX lobe of a small alpha lives, times a uniform split of phi.
template <class function>
double integrate_hemisphere(const function& f) {
    std::vector<double> theta_edges{0};
    constexpr int graded_panels = 48;
    for (int k = 0; k <= graded_panels; ++k)
        theta_edges.push_back(pi_d / 2 * std::pow(1e-4, double(graded_panels - k) / graded_panels));
    constexpr int phi_panels = 16;
    const quadrature_rule& rule = gauss_legendre_8();
    double sum = 0;
    for (size_t k = 0; k + 1 < theta_edges.size(); ++k)
        for (int j = 0; j < phi_panels; ++j)
            sum += integrate_2d(
                rule,
                [&](double theta, double phi) {
                    vec3 h{float(std::sin(theta) * std::cos(phi)), float(std::sin(theta) * std::sin(phi)),
                           float(std::cos(theta))};
                    return f(h) * std::sin(theta);  // solid angle dw = sin theta dtheta dphi
                },
                theta_edges[k], theta_edges[k + 1], 2 * pi_d * j / phi_panels,
                2 * pi_d * (j + 1) / phi_panels);
    return sum;
}

}  // namespace

TEST(bsdf_ggx, distribution_is_normalized) {
    // The projected microfacet area is the macro-surface's: integral of D(h) cos theta_h = 1.
    for (float alpha : {0.02f, 0.09f, 0.36f, 0.81f, 1.0f}) {
        double integral =
            integrate_hemisphere([&](vec3 h) { return double(iblab::ggx_d(h, alpha)) * double(h.z); });
        EXPECT_NEAR(integral, 1, 1e-3) << "alpha " << alpha;
    }
}

TEST(bsdf_ggx, visible_normals_are_normalized) {
    // Heitz 2014, eq. 2: integral of G1(wo) max(0, wo.h) D(h) / wo.z dh = 1, so that
    // visible-normal sampling is a proper distribution.
    for (float alpha : {0.09f, 0.36f, 0.81f}) {
        for (double wo_deg : {0.0, 30.0, 60.0, 80.0, 89.0}) {
            vec3 wo = iblab::normalize(
                vec3{float(std::sin(radians(wo_deg))), 0.3f, float(std::cos(radians(wo_deg)))});
            double g1 = 1 / (1 + double(iblab::ggx_lambda(wo, alpha)));
            double integral = integrate_hemisphere([&](vec3 h) {
                return g1 * std::max(0.0, double(iblab::dot(wo, h))) * double(iblab::ggx_d(h, alpha)) /
                       double(wo.z);
            });
            EXPECT_NEAR(integral, 1, 1e-3) << "alpha " << alpha << ", wo " << wo_deg << " deg";
        }
    }
}

// ---- delta lobes -------------------------------------------------------------------------------

TEST(bsdf_sampling, mirror_reflects_about_the_shading_normal) {
    test_random random(200);
    for (double tilt : {0.0, tilt_deg}) {
        iblab::surface s = make_surface(iblab::material_type::mirror, tilt);
        for (double wo_deg : {0.0, 30.0, 60.0, -20.0, -60.0}) {
            SCOPED_TRACE("tilt " + std::to_string(tilt) + ", wo " + std::to_string(wo_deg));
            vec3 wo = iblab::normalize(direction_at(wo_deg) + vec3{0, 0.2f, 0});
            std::optional<iblab::bsdf_sample> sample =
                iblab::bsdf_sample_direction(s, wo, random.next2d(), random.next1d());
            ASSERT_TRUE(sample.has_value());
            EXPECT_TRUE(sample->delta);
            EXPECT_EQ(sample->pdf, 0);
            vec3 expected = iblab::reflect(wo, s.ns);
            for (int k = 0; k < 3; ++k) {
                EXPECT_NEAR(sample->wi[k], expected[k], 1e-6f);
                EXPECT_EQ(sample->weight[k], s.base_color[k]);
            }
            // Law of reflection: equal angles to ns, wo + wi along ns.
            EXPECT_NEAR(iblab::dot(sample->wi, s.ns), iblab::dot(wo, s.ns), 1e-6f);
            EXPECT_NEAR(iblab::length(iblab::cross(wo + sample->wi, s.ns)), 0, 1e-6f);
            // A delta lobe has nothing to evaluate.
            EXPECT_TRUE(iblab::is_black(iblab::bsdf_eval(s, wo, sample->wi)));
            EXPECT_EQ(iblab::bsdf_pdf(s, wo, sample->wi), 0);
        }
    }
}

namespace {

struct dielectric_case {
    double angle_deg;
    bool entering;  // wo outside (on ng's side) looking in
};

void expect_dielectric_samples(const dielectric_case& c, uint64_t seed) {
    SCOPED_TRACE(std::string(c.entering ? "entering" : "leaving") + ", " + std::to_string(c.angle_deg) +
                 " deg");
    iblab::surface s = make_surface(iblab::material_type::dielectric);
    s.ior = 1.5f;
    // wo in the xz-plane, pointing away from the interface into the medium it is in.
    vec3 wo = direction_at(c.angle_deg);
    if (!c.entering) wo.z = -wo.z;
    vec3 n = c.entering ? s.ns : -s.ns;  // the normal on wo's side
    float eta = c.entering ? 1 / s.ior : s.ior;
    float cos_i = iblab::dot(wo, n), sin_i = iblab::length(iblab::cross(wo, n));
    float reflectance = iblab::fresnel_dielectric(cos_i, eta);
    bool total_internal_reflection = eta * sin_i > 1;
    EXPECT_EQ(total_internal_reflection, reflectance == 1);

    test_random random(seed);
    constexpr int samples = chi2_samples;
    int reflected = 0;
    for (int i = 0; i < samples; ++i) {
        vec2 u = random.next2d();
        std::optional<iblab::bsdf_sample> sample = iblab::bsdf_sample_direction(s, wo, u, random.next1d());
        ASSERT_TRUE(sample.has_value());
        ASSERT_TRUE(sample->delta);
        ASSERT_EQ(sample->pdf, 0);
        vec3 wi = sample->wi;
        if (iblab::dot(wi, n) > 0) {
            // Law of reflection; no tint on the reflected lobe.
            ++reflected;
            ASSERT_NEAR(wi.x, -wo.x, 1e-6f);
            ASSERT_NEAR(wi.y, -wo.y, 1e-6f);
            ASSERT_NEAR(wi.z, wo.z, 1e-6f);
            for (int k = 0; k < 3; ++k) ASSERT_EQ(sample->weight[k], 1.0f);
            ASSERT_EQ(sample->compression, 1.0f);
        } else {
            // Snell: n1 sin i = n2 sin t; across the interface, on the far side of the normal.
            ASSERT_FALSE(total_internal_reflection);
            ASSERT_NEAR(iblab::length(wi), 1, 1e-6f);
            ASSERT_NEAR(eta * sin_i, iblab::length(iblab::cross(wi, n)), 1e-5f);
            ASSERT_LE(wi.x * wo.x, 0);
            ASSERT_NEAR(wi.y, 0, 1e-6f);
            // Radiance is scaled by (n_wo / n_wi)^2 = eta^2 on crossing (pbrt-v4, 9.5.2).
            for (int k = 0; k < 3; ++k) ASSERT_NEAR(sample->weight[k], s.base_color[k] * eta * eta, 1e-6f);
            // ... and that factor alone is the sample's compression, which the roulette leaves out.
            ASSERT_NEAR(sample->compression, eta * eta, 1e-6f);
        }
    }
    if (total_internal_reflection) {
        EXPECT_EQ(reflected, samples);
        return;
    }
    // The reflect-or-refract choice follows Fresnel: a two-cell chi-square test.
    std::vector<double> observed{double(reflected), double(samples - reflected)};
    std::vector<double> expected{double(reflectance) * samples, (1 - double(reflectance)) * samples};
    chi2_result r = chi2_test(observed, expected);
    std::printf("[ chi2     ] dielectric %s %.0f deg: F %.6f, reflected %.6f; %s\n",
                c.entering ? "entering" : "leaving", c.angle_deg, double(reflectance),
                double(reflected) / samples, r.summary.c_str());
    EXPECT_GT(r.p_value, alpha_level) << r.summary;
}

}  // namespace

TEST(bsdf_sampling, dielectric_follows_fresnel_and_snell) {
    uint64_t seed = 300;
    for (double angle : {0.0, 30.0, 60.0, 85.0}) expect_dielectric_samples({angle, true}, seed++);
    // Leaving the glass: below and beyond the critical angle of 41.81 degrees.
    for (double angle : {0.0, 30.0, 41.0, 42.0, 60.0, 85.0})
        expect_dielectric_samples({angle, false}, seed++);
}

// ---- shading normals -------------------------------------------------------------------------

TEST(bsdf_sampling, shading_normal_rule_for_reflection_only_lobes) {
    // ns tilted 10 degrees towards +x: a direction just below ng's tangent plane on the +x
    // side is still above ns's. Such a pair is a transmission by ng, so a reflection-only
    // BSDF gives nothing, though by ns it would be a reflection.
    for (iblab::material_type type : {iblab::material_type::lambertian, iblab::material_type::glossy}) {
        iblab::surface s = make_surface(type, tilt_deg, 0.6f);
        vec3 wo = iblab::normalize(vec3{-0.3f, 0.2f, 1});
        vec3 below_ng = direction_at(93);
        ASSERT_LT(iblab::dot(below_ng, s.ng), 0);
        ASSERT_GT(iblab::dot(below_ng, s.ns), 0);
        ASSERT_GT(iblab::dot(wo, s.ns), 0);
        EXPECT_TRUE(iblab::is_black(iblab::bsdf_eval(s, wo, below_ng)));
        EXPECT_TRUE(iblab::is_black(iblab::bsdf_eval(s, below_ng, wo)));
        EXPECT_EQ(iblab::bsdf_pdf(s, wo, below_ng), 0);
        // And a pair on ng's same side is evaluated (the test above is not vacuous).
        EXPECT_FALSE(iblab::is_black(iblab::bsdf_eval(s, wo, direction_at(60))));
    }
}

TEST(bsdf_sampling, samples_stay_on_the_side_of_the_geometric_normal) {
    test_random random(400);
    for (iblab::material_type type : {iblab::material_type::lambertian, iblab::material_type::glossy,
                                      iblab::material_type::mirror, iblab::material_type::dielectric}) {
        iblab::surface s = make_surface(type, tilt_deg, 0.6f);
        int sampled = 0;
        for (int i = 0; i < 100000; ++i) {
            // Many grazing wo, where the tilted ns hemisphere reaches below ng's tangent plane.
            float z = (type == iblab::material_type::dielectric ? 2 * random.next1d() - 1 : 1) *
                      std::pow(random.next1d(), 3.0f);
            float phi = 2 * iblab::pi * random.next1d(), r = std::sqrt(std::max(0.0f, 1 - z * z));
            vec3 wo{r * std::cos(phi), r * std::sin(phi), z};
            if (z == 0) continue;
            vec2 u = random.next2d();
            std::optional<iblab::bsdf_sample> sample =
                iblab::bsdf_sample_direction(s, wo, u, random.next1d());
            if (!sample) continue;
            ++sampled;
            float side_o = iblab::dot(wo, s.ng), side_i = iblab::dot(sample->wi, s.ng);
            // Only the dielectric's transmission may cross ng; it is told from its reflection
            // by the weight (1 for reflection, base colour * eta^2 for transmission).
            bool transmission = type == iblab::material_type::dielectric && sample->weight.x != 1;
            if (transmission)
                ASSERT_LT(side_o * side_i, 0) << "transmission stayed on wo's side, sample " << i;
            else
                ASSERT_GT(side_o * side_i, 0) << "reflection crossed ng, sample " << i;
        }
        EXPECT_GT(sampled, 50000) << iblab::to_string(type);
    }
}
