// LDR-FLIP and HDR-FLIP (Andersson et al., HPG 2020; Andersson et al., Eurographics 2021), written
// from the papers: a colour pipeline (contrast sensitivity filters in YCxCz, Hunt-adjusted HyAB in
// CIELab) and a feature pipeline (edges and points of the achromatic channel) combined per pixel;
// HDR-FLIP is the per-pixel maximum of LDR-FLIP over tone-mapped exposures.
#include "compare/flip.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "core/error.h"

namespace iblab {

namespace {

constexpr double pi_d = 3.14159265358979323846;

// ---- colour spaces -------------------------------------------------------------------------

using mat3 = std::array<std::array<float, 3>, 3>;

struct colour_space {
    mat3 xyz_from_rgb, rgb_from_xyz;
    std::array<float, 3> white;  // XYZ of linear RGB (1, 1, 1): D65, with Y = 1
};

// Linear sRGB -> XYZ, derived from the sRGB primaries (0.64, 0.33), (0.30, 0.60), (0.15, 0.06) and
// the D65 white (0.3127, 0.3290) of IEC 61966-2-1 (the rows round to the standard's 0.4124 ...).
colour_space make_colour_space() {
    const double m[3][3] = {{0.4123907992659593, 0.3575843393838780, 0.1804807884018343},
                            {0.2126390058715102, 0.7151686787677560, 0.0721923153607337},
                            {0.0193308187155918, 0.1191947797946260, 0.9505321522496607}};
    double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                 m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                 m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    colour_space c{};
    for (int i = 0; i < 3; ++i) {
        double row = 0;
        for (int j = 0; j < 3; ++j) {
            c.xyz_from_rgb[i][j] = float(m[i][j]);
            row += m[i][j];
            // inverse = adjugate / determinant (cofactor of m[j][i])
            int r0 = (j + 1) % 3, r1 = (j + 2) % 3, c0 = (i + 1) % 3, c1 = (i + 2) % 3;
            c.rgb_from_xyz[i][j] = float((m[r0][c0] * m[r1][c1] - m[r0][c1] * m[r1][c0]) / det);
        }
        c.white[i] = float(row);
    }
    return c;
}

const colour_space& space() {
    static const colour_space c = make_colour_space();
    return c;
}

std::array<float, 3> apply(const mat3& m, std::array<float, 3> v) {
    return {m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2],
            m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
            m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2]};
}

// sRGB transfer function, inverse (IEC 61966-2-1)
float linear_from_srgb(float c) {
    return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

// CIELab, then the Hunt adjustment a_h = 0.01 L a, b_h = 0.01 L b (Andersson et al. 2020)
std::array<float, 3> hunt_lab_from_rgb(std::array<float, 3> rgb) {
    const colour_space& cs = space();
    std::array<float, 3> xyz = apply(cs.xyz_from_rgb, rgb), f;
    constexpr float delta = 6.0f / 29.0f;
    for (int i = 0; i < 3; ++i) {
        float t = xyz[i] / cs.white[i];
        f[i] = t > delta * delta * delta ? std::cbrt(t) : t / (3 * delta * delta) + 4.0f / 29.0f;
    }
    float l = 116 * f[1] - 16, a = 500 * (f[0] - f[1]), b = 200 * (f[1] - f[2]);
    return {l, 0.01f * l * a, 0.01f * l * b};
}

// HyAB: |dL| + ||(da, db)|| (Abasi et al., as FLIP uses it)
float hyab(std::array<float, 3> p, std::array<float, 3> q) {
    return std::abs(p[0] - q[0]) + std::hypot(p[1] - q[1], p[2] - q[2]);
}

// ---- the paper's constants -----------------------------------------------------------------

// Andersson et al. 2020: the colour and feature exponents, the error redistribution.
constexpr float q_c = 0.7f, q_f = 0.5f, p_c = 0.4f, p_t = 0.95f;
// Peak-to-trough width of the edge detector, in degrees; sigma = w / 2.
constexpr double feature_w = 0.082;

// cmax = HyAB(Hunt(green), Hunt(blue))^q_c, the largest such distance in the RGB cube.
float c_max() {
    static const float c = std::pow(hyab(hunt_lab_from_rgb({0, 1, 0}), hunt_lab_from_rgb({0, 0, 1})), q_c);
    return c;
}

// A contrast sensitivity function as a sum of Gaussians in the spatial domain,
// S(x) = sum a_i sqrt(pi / b_i) exp(-pi^2 x^2 / b_i), x in degrees (Andersson et al. 2020).
struct csf_term {
    double a, b;
};
const std::vector<csf_term> csf_achromatic = {{1.0, 0.0047}};
const std::vector<csf_term> csf_red_green = {{1.0, 0.0053}};
const std::vector<csf_term> csf_blue_yellow = {{34.1, 0.04}, {13.5, 0.025}};
constexpr double csf_b_max = 0.04;  // the largest b_i of the three: it sets the common radius

// ACES filmic fit (Narkowicz 2016) with its 0.6 pre-exposure folded into the coefficients:
// t(x) = (k0 x^2 + k1 x + k2) / (k3 x^2 + k4 x + k5) (Andersson et al. 2021).
constexpr double aces_k[6] = {0.6 * 0.6 * 2.51, 0.6 * 0.03, 0.0, 0.6 * 0.6 * 2.43, 0.6 * 0.59, 0.14};
// The tone-mapped level at which the start and stop exposures put L_max and L_median.
constexpr double exposure_level = 0.85;

// ---- planes and separable filters ----------------------------------------------------------

struct plane {
    int width = 0, height = 0;
    std::vector<float> v;
    // Keeps the allocation when the size stays: HDR-FLIP reuses its planes over the exposures.
    void resize(int w, int h) {
        width = w;
        height = h;
        v.resize(size_t(w) * h);
    }
    float* row(int y) { return v.data() + size_t(y) * width; }
    const float* row(int y) const { return v.data() + size_t(y) * width; }
};

template <class F>
void for_rows(int height, F&& f) {
    tbb::parallel_for(tbb::blocked_range<int>(0, height), [&](const tbb::blocked_range<int>& rows) {
        for (int y = rows.begin(); y != rows.end(); ++y) f(y);
    });
}

enum class axis { x, y };

// out(p) = sum_k w[k] in(p + (k - r) along the axis), edges clamped. A zero-sum kernel (the
// derivative filters) is applied to differences from the centre pixel, so that a flat region
// gives exactly 0 rather than rounding noise that the feature exponent q_f would magnify.
void filter(const plane& in, const std::vector<float>& w, axis along, bool zero_sum, plane& out) {
    IBLAB_CHECK(&in != &out);
    int width = in.width, height = in.height, r = int(w.size() / 2);
    out.resize(width, height);
    tbb::parallel_for(tbb::blocked_range<int>(0, height), [&](const tbb::blocked_range<int>& rows) {
        std::vector<float> padded(size_t(width + 2 * r));
        for (int y = rows.begin(); y != rows.end(); ++y) {
            const float* centre = in.row(y);
            float* o = out.row(y);
            std::fill(o, o + width, 0.0f);
            if (along == axis::x)
                for (int i = 0; i < width + 2 * r; ++i)
                    padded[size_t(i)] = centre[std::clamp(i - r, 0, width - 1)];
            for (int k = 0; k <= 2 * r; ++k) {
                const float* p =
                    along == axis::x ? padded.data() + k : in.row(std::clamp(y + k - r, 0, height - 1));
                float wk = w[size_t(k)];
                if (zero_sum)
                    for (int x = 0; x < width; ++x) o[x] += wk * (p[x] - centre[x]);
                else
                    for (int x = 0; x < width; ++x) o[x] += wk * p[x];
            }
        }
    });
}

// Scales the positive weights to sum to 1 and the negative ones to -1 (Andersson et al. 2020).
void normalise_signed(std::vector<double>& w) {
    double positive = 0, negative = 0;
    for (double x : w) (x > 0 ? positive : negative) += x;
    IBLAB_CHECK(positive > 0 && negative < 0);
    for (double& x : w) x /= x > 0 ? positive : -negative;
}

std::vector<float> to_float(const std::vector<double>& w) {
    return std::vector<float>(w.begin(), w.end());
}

struct csf_filter {
    std::vector<std::vector<float>> gaussians;  // each normalised to sum 1
    std::vector<float> weights;                 // share of each term in the 2D kernel's sum
};

// The 2D kernel is sum_i c_i g_i(x) g_i(y), normalised to sum 1 over the (2r+1)^2 window.
csf_filter make_csf(const std::vector<csf_term>& terms, int radius, double pixels_per_degree) {
    csf_filter f;
    std::vector<double> mass;
    for (const csf_term& t : terms) {
        std::vector<double> g;
        double sum = 0;
        for (int k = -radius; k <= radius; ++k) {
            double x = k / pixels_per_degree;
            g.push_back(std::exp(-pi_d * pi_d * x * x / t.b));
            sum += g.back();
        }
        for (double& x : g) x /= sum;
        f.gaussians.push_back(to_float(g));
        mass.push_back(t.a * std::sqrt(pi_d / t.b) * sum * sum);
    }
    double total = 0;
    for (double m : mass) total += m;
    for (double m : mass) f.weights.push_back(float(m / total));
    return f;
}

// `across` and `term` are scratch planes.
void apply_csf(const plane& in, const csf_filter& f, plane& across, plane& term, plane& out) {
    out.resize(in.width, in.height);
    for (size_t i = 0; i < f.gaussians.size(); ++i) {
        filter(in, f.gaussians[i], axis::x, false, across);
        filter(across, f.gaussians[i], axis::y, false, term);
        for (size_t p = 0; p < out.v.size(); ++p) out.v[p] = (i ? out.v[p] : 0.0f) + f.weights[i] * term.v[p];
    }
}

struct flip_filters {
    csf_filter achromatic, red_green, blue_yellow;
    // 1D factors of the feature kernels: G, dG/dx and d2G/dx2, sigma = w / 2 in pixels
    std::vector<float> gauss, edge, point;
};

flip_filters make_filters(double pixels_per_degree) {
    flip_filters f;
    // radius 3 sigma of the widest CSF Gaussian, sigma = sqrt(b / (2 pi^2)) degrees
    int csf_radius = int(std::ceil(3 * std::sqrt(csf_b_max / (2 * pi_d * pi_d)) * pixels_per_degree));
    f.achromatic = make_csf(csf_achromatic, csf_radius, pixels_per_degree);
    f.red_green = make_csf(csf_red_green, csf_radius, pixels_per_degree);
    f.blue_yellow = make_csf(csf_blue_yellow, csf_radius, pixels_per_degree);

    double sigma = 0.5 * feature_w * pixels_per_degree;
    int radius = int(std::ceil(3 * sigma));
    std::vector<double> g, edge, point;
    double g_sum = 0;
    for (int k = -radius; k <= radius; ++k) {
        double x = k, e = std::exp(-x * x / (2 * sigma * sigma));
        g.push_back(e);
        g_sum += e;
        edge.push_back(-x * e);
        point.push_back((x * x / (sigma * sigma) - 1) * e);
    }
    for (double& x : g) x /= g_sum;
    // The 2D kernels are edge(x) g(y) and point(x) g(y); with g summing to 1 their positive and
    // negative parts keep the 1D sums, so normalising the 1D factor normalises the 2D kernel.
    normalise_signed(edge);
    normalise_signed(point);
    f.gauss = to_float(g);
    f.edge = to_float(edge);
    f.point = to_float(point);
    return f;
}

// ---- LDR-FLIP on linear RGB in [0, 1] -------------------------------------------------------

using rgb_planes = std::array<plane, 3>;

// What LDR-FLIP compares of one image: its filtered Hunt-adjusted Lab and its feature strengths.
struct prepared {
    plane l, a, b, edge, point;
};

// Planes reused from one image and one exposure to the next (allocating them anew each time
// cost more than the filtering).
struct workspace {
    rgb_planes rgb;
    plane y, cx, cz, achromatic, fy, fcx, fcz, across, term, gx, along_x, along_y;
};

void magnitude(const plane& x, const plane& y, plane& out) {
    out.resize(x.width, x.height);
    for (size_t i = 0; i < x.v.size(); ++i) out.v[i] = std::sqrt(x.v[i] * x.v[i] + y.v[i] * y.v[i]);
}

// Prepares the linear RGB in `w.rgb` into `p`.
void prepare(workspace& w, const flip_filters& f, prepared& p) {
    int width = w.rgb[0].width, height = w.rgb[0].height;
    const colour_space& cs = space();
    // opponent space YCxCz (Andersson et al. 2020), and the achromatic channel Y / Yn
    for (plane* q : {&w.y, &w.cx, &w.cz, &w.achromatic, &p.l, &p.a, &p.b}) q->resize(width, height);
    for_rows(height, [&](int row) {
        for (int x = 0; x < width; ++x) {
            std::array<float, 3> xyz =
                apply(cs.xyz_from_rgb, {w.rgb[0].row(row)[x], w.rgb[1].row(row)[x], w.rgb[2].row(row)[x]});
            float xn = xyz[0] / cs.white[0], yn = xyz[1] / cs.white[1], zn = xyz[2] / cs.white[2];
            w.y.row(row)[x] = 116 * yn - 16;
            w.cx.row(row)[x] = 500 * (xn - yn);
            w.cz.row(row)[x] = 200 * (yn - zn);
            w.achromatic.row(row)[x] = yn;
        }
    });

    // colour pipeline: CSF filters, back to linear RGB, clamp to the RGB cube, Hunt-adjusted Lab
    apply_csf(w.y, f.achromatic, w.across, w.term, w.fy);
    apply_csf(w.cx, f.red_green, w.across, w.term, w.fcx);
    apply_csf(w.cz, f.blue_yellow, w.across, w.term, w.fcz);
    for_rows(height, [&](int row) {
        for (int x = 0; x < width; ++x) {
            float yn = (w.fy.row(row)[x] + 16) / 116;
            std::array<float, 3> xyz = {(yn + w.fcx.row(row)[x] / 500) * cs.white[0], yn * cs.white[1],
                                        (yn - w.fcz.row(row)[x] / 200) * cs.white[2]};
            std::array<float, 3> lin = apply(cs.rgb_from_xyz, xyz);
            for (float& c : lin) c = std::clamp(c, 0.0f, 1.0f);
            std::array<float, 3> lab = hunt_lab_from_rgb(lin);
            p.l.row(row)[x] = lab[0];
            p.a.row(row)[x] = lab[1];
            p.b.row(row)[x] = lab[2];
        }
    });

    // feature pipeline: the first (edges) and second (points) Gaussian derivatives along x and y
    filter(w.achromatic, f.gauss, axis::x, false, w.gx);
    filter(w.achromatic, f.edge, axis::x, true, w.across);
    filter(w.across, f.gauss, axis::y, false, w.along_x);
    filter(w.gx, f.edge, axis::y, true, w.along_y);
    magnitude(w.along_x, w.along_y, p.edge);
    filter(w.achromatic, f.point, axis::x, true, w.across);
    filter(w.across, f.gauss, axis::y, false, w.along_x);
    filter(w.gx, f.point, axis::y, true, w.along_y);
    magnitude(w.along_x, w.along_y, p.point);
}

// Andersson et al. 2020: dE_c = redistributed HyAB^q_c, dE_f = (max(edge, point difference) /
// sqrt 2)^q_f, and the error dE_c^(1 - dE_f).
void combine(const prepared& r, const prepared& t, float* out) {
    const float cmax = c_max(), pc_cmax = p_c * cmax;
    tbb::parallel_for(
        tbb::blocked_range<size_t>(0, r.l.v.size()), [&](const tbb::blocked_range<size_t>& range) {
            for (size_t i = range.begin(); i != range.end(); ++i) {
                float e = std::pow(hyab({r.l.v[i], r.a.v[i], r.b.v[i]}, {t.l.v[i], t.a.v[i], t.b.v[i]}), q_c);
                float colour =
                    e < pc_cmax ? p_t / pc_cmax * e : p_t + (e - pc_cmax) / (cmax - pc_cmax) * (1 - p_t);
                float feature =
                    std::max(std::abs(r.edge.v[i] - t.edge.v[i]), std::abs(r.point.v[i] - t.point.v[i]));
                feature = std::min(1.0f, std::pow(feature / std::sqrt(2.0f), q_f));
                // 0^(1 - 1) would be 1: no colour difference stays no error
                out[i] = colour > 0 ? std::min(1.0f, std::pow(colour, 1 - feature)) : 0.0f;
            }
        });
}

void check_pair(const image& reference, const image& test, const char* what) {
    std::string name = what;
    if (reference.width != test.width || reference.height != test.height)
        throw error("", name + ": the reference is " + std::to_string(reference.width) + "x" +
                            std::to_string(reference.height) + " but the test image is " +
                            std::to_string(test.width) + "x" + std::to_string(test.height));
    if (reference.channels < 3 || test.channels < 3) throw error("", name + ": needs RGB images");
    if (reference.width <= 0 || reference.height <= 0) throw error("", name + ": the images are empty");
    for (const image* im : {&reference, &test})
        for (float v : im->data)
            if (!std::isfinite(v))
                throw error("", name + ": the " + (im == &reference ? "reference" : "test image") +
                                    " has a non-finite value");
}

// The first three channels of `im`, each value mapped by `f`.
template <class F>
void planes_of(const image& im, F&& f, rgb_planes& p) {
    for (plane& c : p) c.resize(im.width, im.height);
    for_rows(im.height, [&](int y) {
        for (int x = 0; x < im.width; ++x)
            for (int c = 0; c < 3; ++c) p[size_t(c)].row(y)[x] = f(im.at(x, y, c));
    });
}

// ---- HDR-FLIP ------------------------------------------------------------------------------

float tone_map(double x) {
    const double* k = aces_k;
    double t = (k[0] * x * x + k[1] * x + k[2]) / (k[3] * x * x + k[4] * x + k[5]);  // denominator >= k5 > 0
    return float(std::clamp(t, 0.0, 1.0));
}

// The x at which t(x) = level: the positive root of (k0 - t k3) x^2 + (k1 - t k4) x + (k2 - t k5).
double tone_map_inverse(double level) {
    const double* k = aces_k;
    double a = k[0] - level * k[3], b = k[1] - level * k[4], c = k[2] - level * k[5];
    double discriminant = b * b - 4 * a * c;
    IBLAB_CHECK(a > 0 && c < 0 && discriminant > 0);
    return (-b + std::sqrt(discriminant)) / (2 * a);
}

// Andersson et al. 2021: c_start = log2(x_0.85 / L_max), c_stop = log2(x_0.85 / L_median), with
// t(x_0.85) = 0.85 and L the luminance of the reference.
void exposure_range(const image& reference, float& start, float& stop) {
    const std::array<float, 3>& y_row = space().xyz_from_rgb[1];
    std::vector<float> luminance(size_t(reference.width) * reference.height);
    for (int y = 0; y < reference.height; ++y)
        for (int x = 0; x < reference.width; ++x) {
            float l = 0;
            for (int c = 0; c < 3; ++c) l += y_row[size_t(c)] * std::max(0.0f, reference.at(x, y, c));
            luminance[size_t(y) * reference.width + x] = l;
        }
    float l_max = *std::max_element(luminance.begin(), luminance.end());
    if (!(l_max > 0)) {  // a black reference: every exposure shows the same
        start = stop = 0;
        return;
    }
    // The median; where more than half the reference is black, the median of its lit pixels
    // (the paper's stop exposure would be infinite).
    std::vector<float> lit = luminance;
    if (size_t zeros = size_t(std::count(lit.begin(), lit.end(), 0.0f)); zeros * 2 > lit.size())
        lit.erase(std::remove(lit.begin(), lit.end(), 0.0f), lit.end());
    size_t half = lit.size() / 2;
    std::nth_element(lit.begin(), lit.begin() + long(half), lit.end());
    double l_median = lit[half];
    if (lit.size() % 2 == 0)
        l_median = 0.5 * (l_median + double(*std::max_element(lit.begin(), lit.begin() + long(half))));
    double x = tone_map_inverse(exposure_level);
    start = float(std::log2(x / double(l_max)));
    stop = float(std::log2(x / l_median));
}

}  // namespace

image ldr_flip(const image& reference, const image& test, double pixels_per_degree) {
    check_pair(reference, test, "LDR-FLIP");
    if (!(pixels_per_degree > 0)) throw error("", "LDR-FLIP: pixels per degree must be positive");
    flip_filters filters = make_filters(pixels_per_degree);
    auto decode = [](float v) { return linear_from_srgb(std::clamp(v, 0.0f, 1.0f)); };
    workspace w;
    prepared r, t;
    planes_of(reference, decode, w.rgb);
    prepare(w, filters, r);
    planes_of(test, decode, w.rgb);
    prepare(w, filters, t);
    image out(reference.width, reference.height, 1);
    combine(r, t, out.data.data());
    return out;
}

flip_result hdr_flip(const image& reference, const image& test, const flip_options& options) {
    check_pair(reference, test, "HDR-FLIP");
    if (!(options.pixels_per_degree > 0)) throw error("", "HDR-FLIP: pixels per degree must be positive");
    flip_result result;
    if (!options.start_exposure || !options.stop_exposure)
        exposure_range(reference, result.start_exposure, result.stop_exposure);
    if (options.start_exposure) result.start_exposure = *options.start_exposure;
    if (options.stop_exposure) result.stop_exposure = *options.stop_exposure;
    if (!std::isfinite(result.start_exposure) || !std::isfinite(result.stop_exposure) ||
        result.start_exposure > result.stop_exposure)
        throw error("", "HDR-FLIP: the start exposure " + std::to_string(result.start_exposure) +
                            " must not exceed the stop exposure " + std::to_string(result.stop_exposure));

    // Andersson et al. 2021: N = max(2, ceil(c_stop - c_start)) exposures, evenly spaced, ends included
    double start = result.start_exposure, stop = result.stop_exposure;
    result.exposures = std::max(2, int(std::ceil(stop - start)));
    flip_filters filters = make_filters(options.pixels_per_degree);
    result.error = image(reference.width, reference.height, 1);
    std::vector<float> at_exposure(result.error.data.size());
    workspace w;
    prepared r, t;
    for (int i = 0; i < result.exposures; ++i) {
        double scale = std::exp2(start + (stop - start) * i / (result.exposures - 1));
        auto expose = [scale](float v) { return tone_map(scale * double(std::max(0.0f, v))); };
        planes_of(reference, expose, w.rgb);
        prepare(w, filters, r);
        planes_of(test, expose, w.rgb);
        prepare(w, filters, t);
        combine(r, t, at_exposure.data());
        for (size_t p = 0; p < at_exposure.size(); ++p)
            result.error.data[p] = std::max(result.error.data[p], at_exposure[p]);
    }
    return result;
}

}  // namespace iblab
