#include "compare/metrics.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"

namespace iblab {

namespace {

float luminance(const image& img, int x, int y) {
    return 0.2126f * img.at(x, y, 0) + 0.7152f * img.at(x, y, 1) + 0.0722f * img.at(x, y, 2);
}

// A normalised Gaussian of standard deviation sigma, radius floor(3.5 sigma): 11 taps at 1.5, the
// 11 x 11 window of Wang et al.
std::vector<double> gaussian(double sigma) {
    int radius = int(3.5 * sigma);
    std::vector<double> w(size_t(2 * radius + 1));
    double sum = 0;
    for (int i = -radius; i <= radius; ++i)
        sum += w[size_t(i + radius)] = std::exp(-0.5 * i * i / (sigma * sigma));
    for (double& v : w) v /= sum;
    return w;
}

// Separable filter of a w x h plane (in double: SSIM's variances are differences of near-equal
// moments); at the borders the kernel is cut and renormalised.
std::vector<double> blur(const std::vector<double>& in, int w, int h, const std::vector<double>& kernel) {
    int r = int(kernel.size()) / 2;
    auto pass = [&](const std::vector<double>& src, bool horizontal) {
        std::vector<double> out(src.size());
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                double sum = 0, weight = 0;
                for (int k = -r; k <= r; ++k) {
                    int sx = horizontal ? x + k : x, sy = horizontal ? y : y + k;
                    if (sx < 0 || sy < 0 || sx >= w || sy >= h) continue;
                    sum += kernel[size_t(k + r)] * src[size_t(sy) * w + sx];
                    weight += kernel[size_t(k + r)];
                }
                out[size_t(y) * w + x] = sum / weight;
            }
        return out;
    };
    return pass(pass(in, true), false);
}

}  // namespace

image load_beauty(const std::string& path) {
    std::optional<image> img = read_layer(path, "");
    if (!img) throw error(path, "has no R, G, B beauty layer");
    for (int y = 0; y < img->height; ++y)
        for (int x = 0; x < img->width; ++x)
            for (int c = 0; c < 3; ++c)
                if (!std::isfinite(img->at(x, y, c)))
                    throw error(path, fmt::format("pixel ({}, {}) channel {} is {}", x, y, "RGB"[c],
                                                  std::isnan(img->at(x, y, c)) ? "NaN" : "infinite"));
    return *img;
}

double psnr_peak(const image& reference, const pixel_mask& mask) {
    double peak = 0;
    for (size_t p = 0; p < mask.size(); ++p)
        if (mask[p])
            for (int c = 0; c < 3; ++c) peak = std::max(peak, double(reference.data[p * 3 + size_t(c)]));
    return peak;
}

float ssim_tone_map(float y) {
    y = std::max(0.0f, y);
    float v = y / (1 + y);
    return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1 / 2.4f) - 0.055f;
}

float ssim_ldr_tone_map(float y) {
    y = std::clamp(y, 0.0f, 1.0f);
    return y <= 0.0031308f ? 12.92f * y : 1.055f * std::pow(y, 1 / 2.4f) - 0.055f;
}

value_errors errors_over(const image& test, const image& reference, const pixel_mask& mask, int channel) {
    IBLAB_CHECK(test.width == reference.width && test.height == reference.height && test.channels == 3 &&
                reference.channels == 3 && mask.size() == size_t(test.width) * test.height);
    int c0 = channel < 0 ? 0 : channel, c1 = channel < 0 ? 3 : channel + 1;
    double sq = 0, rel = 0, abs_sum = 0, smape = 0, peak = psnr_peak(reference, mask);
    size_t n = 0;
    for (size_t p = 0; p < mask.size(); ++p) {
        if (!mask[p]) continue;
        for (int c = c0; c < c1; ++c) {
            double t = test.data[p * 3 + size_t(c)], r = reference.data[p * 3 + size_t(c)], d = t - r;
            sq += d * d;
            rel += d * d / (r * r + relmse_epsilon);
            abs_sum += std::abs(d);
            double denominator = std::abs(t) + std::abs(r);
            smape += denominator > 0 ? 2 * std::abs(d) / denominator : 0;
            ++n;
        }
    }
    value_errors e;
    if (n == 0) return e;
    e.mse = sq / double(n);
    e.rmse = std::sqrt(e.mse);
    e.relmse = rel / double(n);
    e.mae = abs_sum / double(n);
    e.smape = smape / double(n);
    e.psnr = e.mse > 0 && peak > 0 ? 10 * std::log10(peak * peak / e.mse)
                                   : std::numeric_limits<double>::infinity();
    return e;
}

image ssim_map(const image& test, const image& reference, dynamic_range range) {
    float (*tone)(float) = range == dynamic_range::hdr ? ssim_tone_map : ssim_ldr_tone_map;
    constexpr double c1 = 0.01 * 0.01, c2 = 0.03 * 0.03;
    int w = test.width, h = test.height;
    size_t n = size_t(w) * h;
    std::vector<double> x(n), y(n), xx(n), yy(n), xy(n);
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
            size_t p = size_t(j) * w + i;
            x[p] = tone(luminance(test, i, j)), y[p] = tone(luminance(reference, i, j));
            xx[p] = x[p] * x[p], yy[p] = y[p] * y[p], xy[p] = x[p] * y[p];
        }
    std::vector<double> kernel = gaussian(1.5);
    std::vector<double> mx = blur(x, w, h, kernel), my = blur(y, w, h, kernel), mxx = blur(xx, w, h, kernel),
                        myy = blur(yy, w, h, kernel), mxy = blur(xy, w, h, kernel);
    image out(w, h, 1);
    for (size_t p = 0; p < n; ++p) {
        double ux = mx[p], uy = my[p], vx = std::max(0.0, mxx[p] - ux * ux),
               vy = std::max(0.0, myy[p] - uy * uy);
        double cov = mxy[p] - ux * uy;
        out.data[p] =
            float((2 * ux * uy + c1) * (2 * cov + c2) / ((ux * ux + uy * uy + c1) * (vx + vy + c2)));
    }
    return out;
}

double mean_over(const image& map, const pixel_mask& mask) {
    double sum = 0;
    size_t n = 0;
    for (size_t p = 0; p < mask.size(); ++p)
        if (mask[p]) sum += double(map.data[p]), ++n;
    return n ? sum / double(n) : 1;
}

metric_maps compute_metric_maps(const image& test, const image& reference) {
    return {ssim_map(test, reference), hdr_flip(reference, test)};
}

metric_maps compute_ldr_metric_maps(const image& test_linear, const image& reference_linear,
                                    const image& test_encoded, const image& reference_encoded) {
    metric_maps maps{ssim_map(test_linear, reference_linear, dynamic_range::ldr), {}};
    maps.flip.kind = dynamic_range::ldr;
    maps.flip.error = ldr_flip(reference_encoded, test_encoded, flip_options{}.pixels_per_degree);
    return maps;
}

image_metrics metrics_over(const image& test, const image& reference, const metric_maps& maps,
                           const pixel_mask& mask) {
    image_metrics m;
    m.pixels = size_t(std::count(mask.begin(), mask.end(), uint8_t(1)));
    for (int c = 0; c < 3; ++c) m.channel[size_t(c)] = errors_over(test, reference, mask, c);
    m.overall = errors_over(test, reference, mask, -1);
    m.psnr_peak = psnr_peak(reference, mask);
    m.ssim = mean_over(maps.ssim, mask);
    m.flip_kind = maps.flip.kind;
    m.flip_mean = m.pixels ? mean_over(maps.flip.error, mask) : 0;
    m.flip_start_exposure = maps.flip.start_exposure;
    m.flip_stop_exposure = maps.flip.stop_exposure;
    m.flip_histogram.assign(flip_bins, 0);
    for (size_t p = 0; p < mask.size(); ++p)
        if (mask[p])
            m.flip_histogram[size_t(std::clamp(int(maps.flip.error.data[p] * flip_bins), 0,
                                               flip_bins - 1))] += 1 / double(m.pixels);
    return m;
}

}  // namespace iblab
