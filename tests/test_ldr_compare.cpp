// `iblab compare` on display-referred (LDR) images: decoding to linear with the file's colour
// space, LDR-FLIP on the sRGB-encoded values as NVIDIA's flip does for LDR files, and an EXR
// against a PNG through the PNG preview's tone map. Expected values are worked out here from the
// formulas (IEC 61966-2-1's sRGB transfer, FLIP's colour error of flat greys).
#include <fmt/core.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "compare/compare_command.h"
#include "compare/image_ops.h"
#include "core/image.h"
#include "core/process.h"
#include "renderer/render_command.h"
#include "tests/flip_oracle.h"
#include "tests/temp_files.h"

namespace iblab {
namespace {

using testing::run_iblab;
using testing::run_result;
using testing::temp_dir;

// IEC 61966-2-1 and FLIP of flat greys, in double
double srgb_decode(double c) {
    return testing::linear_from_srgb(c);
}
using testing::flat_grey_flip;

// An 8-bit PNG whose every pixel has the encoded grey `left` where x < split and `right` elsewhere.
void write_grey_png(const std::string& path, int w, int h, int split, int left, int right) {
    image im(w, h, 3);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < 3; ++c) im.at(x, y, c) = float(x < split ? left : right) / 255;
    write_png(path, im, "test grey");
}

nlohmann::json read_json(const std::string& path) {
    std::ifstream in(path);
    return nlohmann::json::parse(in);
}

TEST(ldr_images, srgb_transfer_round_trips_every_8_and_16_bit_code) {
    for (int k = 0; k <= 65535; ++k) {
        float e = float(k) / 65535;
        ASSERT_NEAR(double(linear_from_srgb(e)), srgb_decode(double(e)), 1e-6 * srgb_decode(double(e)) + 1e-9)
            << k;
        ASSERT_NEAR(srgb_from_linear(linear_from_srgb(e)), e, 2e-6f) << k;
    }
}

TEST(ldr_images, an_8_bit_png_decodes_to_the_srgb_formula_and_keeps_its_codes) {
    temp_dir dir;
    image im(256, 1, 3);
    for (int x = 0; x < 256; ++x)
        for (int c = 0; c < 3; ++c) im.at(x, 0, c) = float((x + 85 * c) % 256) / 255;
    write_png(dir.file("ramp.png"), im, "every code");
    ASSERT_TRUE(is_ldr_file(dir.file("ramp.png")));
    ldr_image ldr = read_ldr_image(dir.file("ramp.png"));
    EXPECT_EQ(ldr.transfer, transfer_function::srgb);
    EXPECT_EQ(ldr.bits, 8);
    for (int x = 0; x < 256; ++x)
        for (int c = 0; c < 3; ++c) {
            int code = (x + 85 * c) % 256;
            ASSERT_FLOAT_EQ(ldr.encoded.at(x, 0, c), float(code) / 255);
            ASSERT_NEAR(double(ldr.linear.at(x, 0, c)), srgb_decode(code / 255.0), 1e-6);
        }
}

TEST(ldr_images, sixteen_bit_tiff_and_linear_png_decode_with_their_colour_space) {
    temp_dir dir;
    // oiiotool (openimageio-tools, one of the Makefile's packages) writes the files
    auto oiiotool = [&](std::vector<std::string> args) {
        args.insert(args.begin(), {"oiiotool", "--pattern", "constant:color=0.5,0.25,0.75", "4x4", "3"});
        ASSERT_EQ(run_process({.argv = args, .out = to_null(), .err = to_null()}).status, 0)
            << shell_command_line(args);
    };
    oiiotool({"-d", "uint16", "-o", dir.file("a16.tif")});
    oiiotool({"-d", "uint16", "-o", dir.file("a16.png")});
    oiiotool({"-d", "uint8", "--attrib", "oiio:ColorSpace", "linear", "-o", dir.file("lin.png")});
    oiiotool({"-d", "uint8", "-o", dir.file("a.jpg")});
    ldr_image jpeg = read_ldr_image(dir.file("a.jpg"));
    EXPECT_EQ(jpeg.transfer, transfer_function::srgb);
    EXPECT_EQ(jpeg.bits, 8);
    EXPECT_NEAR(jpeg.encoded.at(2, 2, 1), 0.25f, 0.02f);  // lossy, but close
    const double colour[3] = {0.5, 0.25, 0.75};
    for (const char* name : {"a16.tif", "a16.png"}) {
        ldr_image ldr = read_ldr_image(dir.file(name));
        EXPECT_EQ(ldr.bits, 16) << name;
        EXPECT_EQ(ldr.transfer, transfer_function::srgb) << name;  // a TIFF says nothing: sRGB
        for (int c = 0; c < 3; ++c) {
            double code = std::round(colour[c] * 65535) / 65535;
            EXPECT_NEAR(double(ldr.encoded.at(1, 2, c)), code, 1e-7) << name;
            EXPECT_NEAR(double(ldr.linear.at(1, 2, c)), srgb_decode(code), 1e-6) << name;
        }
    }
    ldr_image lin = read_ldr_image(dir.file("lin.png"));
    EXPECT_EQ(lin.transfer, transfer_function::linear);
    for (int c = 0; c < 3; ++c) {
        double code = std::round(colour[c] * 255) / 255;
        EXPECT_NEAR(double(lin.linear.at(0, 0, c)), code, 1e-7);
        // LDR-FLIP sees it sRGB-encoded
        EXPECT_NEAR(double(lin.encoded.at(0, 0, c)), std::pow(code, 1 / 2.4) * 1.055 - 0.055, 1e-6);
    }
}

TEST(ldr_compare, flat_pngs_give_the_hand_computed_ldr_flip_and_linear_errors) {
    temp_dir dir;
    const int test_code = 150, reference_code = 90;
    write_grey_png(dir.file("t.png"), 48, 32, 0, test_code, test_code);
    write_grey_png(dir.file("r.png"), 48, 32, 0, reference_code, reference_code);
    compare_options o;
    o.test = dir.file("t.png");
    o.reference = dir.file("r.png");
    o.output = dir.file("report.json");
    o.mask = "all";
    compare_result r = run_compare(o);
    double lt = srgb_decode(test_code / 255.0), lr = srgb_decode(reference_code / 255.0);
    EXPECT_EQ(r.metrics.flip_kind, dynamic_range::ldr);
    EXPECT_NEAR(r.metrics.flip_mean, flat_grey_flip(lr, lt), 1e-4);
    EXPECT_NEAR(r.metrics.overall.rmse, std::abs(lt - lr), 1e-6);
    EXPECT_NEAR(r.metrics.overall.relmse, (lt - lr) * (lt - lr) / (lr * lr + 0.01), 1e-6);
    EXPECT_NEAR(r.metrics.overall.mae, std::abs(lt - lr), 1e-6);
    nlohmann::json j = to_json(r);
    EXPECT_EQ(j["metrics"]["flip"]["kind"], "ldr");
    EXPECT_TRUE(j["metrics"]["flip"]["start_exposure"].is_null());
    EXPECT_NE(j["decoding"]["test"].get<std::string>().find("8-bit sRGB"), std::string::npos);
}

TEST(ldr_compare, two_tone_pngs_match_the_flat_values_away_from_the_edge) {
    // Left half and right half each a flat grey pair; beyond the filters' reach (CSF radius 10,
    // features 9 pixels at 67 pixels per degree) every pixel is that side's flat value.
    temp_dir dir;
    const int w = 64, h = 24, split = 32;
    write_grey_png(dir.file("t.png"), w, h, split, 200, 40);
    write_grey_png(dir.file("r.png"), w, h, split, 180, 70);
    compare_options o;
    o.test = dir.file("t.png");
    o.reference = dir.file("r.png");
    o.output = dir.file("report.json");
    o.mask = "all";
    o.map = dir.file("flip.png");
    o.map_kind = error_map_kind::flip;
    compare_result r = run_compare(o);
    double left = flat_grey_flip(srgb_decode(180 / 255.0), srgb_decode(200 / 255.0));
    double right = flat_grey_flip(srgb_decode(70 / 255.0), srgb_decode(40 / 255.0));
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x <= split - 12; ++x) ASSERT_NEAR(r.map.at(x, y, 0), left, 1e-4) << x;
        for (int x = split + 11; x < w; ++x) ASSERT_NEAR(r.map.at(x, y, 0), right, 1e-4) << x;
    }
    // the value metrics over every pixel, by hand
    double d_left = srgb_decode(200 / 255.0) - srgb_decode(180 / 255.0),
           d_right = srgb_decode(40 / 255.0) - srgb_decode(70 / 255.0);
    EXPECT_NEAR(r.metrics.overall.mse, (d_left * d_left + d_right * d_right) / 2, 1e-7);
}

TEST(ldr_compare, an_exr_against_its_png_preview_differs_by_nothing) {
    // An EXR reference (some values above 1, some below 0) against the PNG preview of itself: the
    // EXR is tone-mapped as the preview is (clamp, sRGB, 8 bits), so every metric is exact.
    temp_dir dir;
    image hdr(40, 30, 3);
    for (int y = 0; y < 30; ++y)
        for (int x = 0; x < 40; ++x)
            for (int c = 0; c < 3; ++c) hdr.at(x, y, c) = 1.5f * float(x + 3 * c) / 40 - 0.1f * float(y % 3);
    write_exr(dir.file("truth.exr"), {{"", &hdr}});
    write_png(dir.file("shot.png"), preview_image(hdr), "preview");
    for (bool png_is_test : {true, false}) {
        compare_options o;
        o.test = dir.file(png_is_test ? "shot.png" : "truth.exr");
        o.reference = dir.file(png_is_test ? "truth.exr" : "shot.png");
        o.output = dir.file("report.json");
        compare_result r = run_compare(o);
        EXPECT_EQ(r.metrics.flip_kind, dynamic_range::ldr);
        EXPECT_EQ(r.metrics.flip_mean, 0);
        EXPECT_EQ(r.metrics.overall.mse, 0);
        EXPECT_NEAR(r.metrics.ssim, 1, 1e-9);
        const std::string& exr_decoding = png_is_test ? r.reference_decoding : r.test_decoding;
        EXPECT_NE(exr_decoding.find("PNG preview"), std::string::npos) << exr_decoding;
    }
    // a different screenshot: some error, and the same as comparing the preview PNG itself
    image other = hdr;
    for (float& v : other.data) v *= 0.8f;
    write_png(dir.file("other.png"), preview_image(other), "darker");
    write_png(dir.file("truth.png"), preview_image(hdr), "preview");
    compare_options a, b;
    a.test = b.test = dir.file("other.png");
    a.reference = dir.file("truth.exr");
    b.reference = dir.file("truth.png");
    a.output = b.output = dir.file("report.json");
    compare_result ra = run_compare(a), rb = run_compare(b);
    EXPECT_GT(ra.metrics.flip_mean, 0.01);
    EXPECT_DOUBLE_EQ(ra.metrics.flip_mean, rb.metrics.flip_mean);
    EXPECT_DOUBLE_EQ(ra.metrics.overall.rmse, rb.metrics.overall.rmse);
}

TEST(ldr_compare, the_cli_reports_ldr_flip) {
    temp_dir dir;
    write_grey_png(dir.file("t.png"), 32, 32, 16, 120, 60);
    write_grey_png(dir.file("r.png"), 32, 32, 16, 100, 60);
    run_result r =
        run_iblab({"compare", dir.file("t.png"), dir.file("r.png"), "-o", dir.file("out/report.json")}, dir);
    ASSERT_EQ(r.status, 0) << r.err;
    nlohmann::json j = read_json(dir.file("out/report.json"));
    EXPECT_EQ(j["metrics"]["flip"]["kind"], "ldr");
    EXPECT_GT(j["metrics"]["flip"]["mean"].get<double>(), 0);
    EXPECT_NE(j["definitions"]["flip"].get<std::string>().find("LDR-FLIP"), std::string::npos);
}

}  // namespace
}  // namespace iblab
