#!/usr/bin/python3
"""Deliberate bugs, one at a time: do the tests catch them?

Each mutant is an exact text substitution in one file. The script copies the tree (the files git
tracks, and the untracked ones it does not ignore) to build/mutants/tree, builds it once there
(with ccache where the machine has it: the copy sits at the same depth as build/, so its objects
are the main build's), then for each mutant applies the substitution, rebuilds, runs the tests and
restores the file. It refuses, before building anything, if a substitution's text is not found
exactly once: a mutant whose code moved must be rewritten, not silently skipped.

Caught means the real test suite fails: first the mutant's own `tests` filter runs (fast); if that
passes, the whole iblab_tests program runs, so a mutant is called missed only by the full suite.

    /usr/bin/python3 tools/mutants.py [--only NAME,NAME] [--list]

Not in CI (`make mutants` runs it by hand). Prints one line per mutant and writes
build/mutants/report.json.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
WORK = os.path.join(ROOT, "build", "mutants")
TREE = os.path.join(WORK, "tree")
BUILD = os.path.join(TREE, "build")

# name, file, the exact text, its replacement, what the bug is, the tests to try first
MUTANTS = [
    ("sh_constant", "approx/sh9.cpp",
     "0.315392f * (3 * y * y - 1)", "0.325392f * (3 * y * y - 1)",
     "an SH constant: Y_20's 0.315392 as 0.325392", "*sh9*:*irradiance*:approx.*"),
    ("fresnel_rs_only", "renderer/fresnel.h",
     "return (rs * rs + rp * rp) / T(2);", "return rs * rs;",
     "Fresnel of the s polarization only", "*resnel*"),
    ("cosine_pdf_10_percent", "renderer/sampling.h",
     "return cos_theta > 0 ? cos_theta * inv_pi : 0;", "return cos_theta > 0 ? 1.1f * cos_theta * inv_pi : 0;",
     "the cosine hemisphere's pdf 10% too high", "*ampling*:*urnace*"),
    ("relmse_epsilon", "compare/metrics.h",
     "constexpr double relmse_epsilon = 0.01;", "constexpr double relmse_epsilon = 0.001;",
     "relMSE's epsilon 0.001 instead of 0.01", "metrics.*:noise_floor.*"),
    ("ao_bias", "approx/ao_bake.cpp",
     "ao[v] = float(open) / float(options.rays);", "ao[v] = 0.97f * float(open) / float(options.rays);",
     "baked AO 3% low", "ao_*"),
    ("russian_roulette_unweighted", "renderer/integrator.cpp",
     "p.throughput = p.throughput / survive;", "(void)survive;",
     "Russian roulette without dividing by the survival probability", "*urnace*"),
    ("roulette_on_compressed_throughput", "renderer/integrator.cpp",
     "return std::min(std::sqrt(max_component(throughput) / compression), 1.0f);",
     "return std::min(std::sqrt(max_component(throughput)), 1.0f);",
     "Russian roulette deciding on the throughput with refraction's compression in it", "integrators.*"),
    ("packet_lane_offset", "renderer/bvh.cpp",
     "            size_t lane = first + k;\n            if (!active[lane]) continue;",
     "            size_t lane = first + k % 4;\n            if (!active[lane]) continue;",
     "a packet's hits written to the wrong lanes past the fourth", "bvh.*:determinism.*"),
    ("schlick_power", "approx/fresnel_schlick.h",
     "return f + (T(1) - f) * pow(T(1) - c, power);", "return f + (T(1) - f) * pow(T(1) - c, power + T(1));",
     "Schlick's power one too high", "*chlick*:approx*:fresnel_fit.*"),
    ("refraction_f_swapped", "approx/approx_render.cpp",
     "result[c] = transmitted * (1 - v.fresnel[c]) + reflected[c] * v.fresnel[c];",
     "result[c] = transmitted * v.fresnel[c] + reflected[c] * (1 - v.fresnel[c]);",
     "env-map refraction with F and 1 - F swapped", "approx*"),
    ("toon_ramps_swapped", "approx/approx_render.cpp",
     "float diffuse = ramp(o.toon.diffuse, std::max(0.0f, dot(n, l)));\n"
     "    float specular = ramp(o.toon.specular,",
     "float diffuse = ramp(o.toon.specular, std::max(0.0f, dot(n, l)));\n"
     "    float specular = ramp(o.toon.diffuse,",
     "the toon shader's diffuse and specular ramps swapped", "approx*"),
    ("glossy_alpha_doubled", "approx/glossy_prefilter.cpp",
     "ggx_d(h, alpha)", "ggx_d(h, 2 * alpha)",
     "the glossy prefilter's GGX lobe twice as wide (alpha doubled)", "approx*"),
    ("ssim_13_taps", "compare/metrics.cpp",
     "int radius = int(3.5 * sigma);", "int radius = int(4.5 * sigma);",
     "SSIM's window cut at 4.5 sigma (13 taps) instead of 11 x 11", "metrics.*"),
    ("ldr_read_as_linear", "compare/image_ops.cpp",
     "case transfer_function::srgb: linear = linear_from_srgb(v); break;",
     "case transfer_function::srgb: break;",
     "an sRGB PNG's encoded values taken as linear", "ldr_*"),
    ("glb_keeps_data_uri", "approx/ao_bake.cpp",
     "    model.buffers[0].uri.clear();\n", "",
     "bake-ao's GLB keeps the input's buffer URI (data: URI or .bin) instead of its binary chunk",
     "ao_bake.*"),
    ("inside_fit_midpoints", "fit/fresnel_fit.cpp",
     "if (o.inside) {\n        std::vector<double> kinks", "if ((false)) {\n        std::vector<double> kinks",
     "the inside Fresnel fit by the midpoint rule across the critical angle", "fresnel_fit.*"),
    ("budget_ssim_zero_allowed", "study/study_recommendation.h",
     'metric_range{0, 1, false, true, "above 0 and at most 1"}', 'metric_range{0, 1, true, true, "above 0 and at most 1"}',
     "a budget of SSIM 0 (which admits anything) accepted", "bad_inputs.*"),
    ("option_range_as_double", "cli/commands.cpp",
     "double value = double(float(parsed));", "double value = parsed;",
     "an option's range checked in double: --eta 1e39 reaches the method as Inf", "bad_inputs.*"),
    ("output_over_input", "core/output_files.cpp",
     "if (!output.empty() && !input.empty() && fs::equivalent(output, input, ec))",
     "if (!output.empty() && !input.empty() && output == input && fs::equivalent(output, input, ec))",
     "an output over an input refused only when spelled the same", "bad_inputs.no_output*"),
    ("gltf_exclusive_minimum_inclusive", "scene/gltf_bounds.cpp",
     "if (rule.exclusive_minimum && !(x > *rule.exclusive_minimum))",
     "if (rule.exclusive_minimum && !(x >= *rule.exclusive_minimum))",
     "a glTF schema's exclusiveMinimum checked as inclusive (yfov 0, attenuationDistance 0 let through)",
     "gltf_bounds.*"),
    ("heap_not_advised", "core/huge_pages.cpp",
     "        madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);", "        (void)begin;",
     "the heap left without its huge-page advice", "startup.*"),
    ("exr_channels_by_name", "core/image.cpp",
     "return std::tie(a.layer, a.rank, a.suffix) < std::tie(b.layer, b.rank, b.suffix);",
     "return a.name < b.name;",
     "an EXR's channels in the file's order (by name: B, G, R) instead of OpenImageIO's", "image.*"),
    ("stale_cache_reused", "study/study_cache.cpp",
     "meta.value(\"renderer_build\", \"\") != renderer_build_identity()", "false",
     "a cached reference of another renderer build reused", "study.a_small_study_end_to_end"),
    ("cache_key_without_build", "study/study_cache.cpp",
     "IBLAB_VERSION, build_identity));", "IBLAB_VERSION, \"\"));",
     "the reference cache's key without the renderer's build identity",
     "study.the_reference_cache_key_names_the_renderer_build"),
    ("path_tracer_first_rung", "study/study_recommendation.cpp",
     "if (rung.within_budget) return rung;", "return rung;",
     "the path tracer's first rung named whatever its error", "study.the_path_tracer_answers*"),
    ("budget_below_noise_judged", "study/study_recommendation.cpp",
     "budget.value < halves_flip", "budget.value < 0",
     "a budget below the reference's noise judged all the same", "study.the_path_tracer_answers*"),
    ("sigma_unscaled", "fit/ao_bounce_fit.cpp",
     "c *= variance;", "c *= 1;",
     "the fit's covariance not scaled by the residuals' variance", "ao_bounce_fit.formal_sigmas*"),
    ("abc_sigma_without_covariance", "fit/ao_bounce_fit.cpp",
     " +\n                                       2 * r.albedo * cov(slope, constant));", ");",
     "a, b, c's sigma without the slope's and constant's covariance", "ao_bounce_fit.formal_sigmas*"),
    ("decomposition_chain_not_advanced", "study/study_decomposition.cpp",
     "            at = to;\n", "",
     "each step of the decomposition taken from the variant, not from the step before",
     "study.a_small_study_end_to_end"),
    ("png_truncated", "core/image.cpp",
     "s += s < 0 ? -0.5f : 0.5f;", "s += 0;",
     "PNG bytes truncated instead of rounded", "image.*"),
    ("reflect_differential_without_normal_turn", "approx/ray_differentials.cpp",
     "return d_i - (n * (dot(d_n, i) + dot(n, d_i)) + d_n * ni) * 2;", "return d_i - n * (dot(n, d_i) * 2);",
     "the reflected vector's differential without the normal's turn across the pixel", "lookup_footprint.*"),
    ("refract_differential_without_root_term", "approx/ray_differentials.cpp",
     "float dmu = (eta + eta * eta * d / root) * dd;", "float dmu = eta * dd;",
     "the refracted vector's differential without the square root's change", "lookup_footprint.*"),
    ("hit_point_differential_without_dt", "approx/ray_differentials.cpp",
     "float dt = -dot(moved, ng) / dn;", "float dt = 0;",
     "the hit point's differential off the triangle's plane (t held fixed)", "lookup_footprint.*"),
    ("camera_differential_by_width", "approx/ray_differentials.cpp",
     "float per_pixel = 2 * tan_half / float(f.height) * step;", "float per_pixel = 2 * tan_half / float(f.width) * step;",
     "the camera ray's differential per pixel from the film's width", "lookup_footprint.*"),
    ("latlong_footprint_without_two_pi", "approx/env_filter.cpp",
     "return {(d.x * dd.z - d.z * dd.x) / rho2 / (2 * pi), -dd.y / (pi * std::sqrt(rho2))};",
     "return {(d.x * dd.z - d.z * dd.x) / rho2 / pi, -dd.y / (pi * std::sqrt(rho2))};",
     "the lat-long footprint's u twice too long", "lookup_footprint.*"),
    ("mip_level_sum_not_mean", "approx/env_filter.cpp",
     "next.texels[size_t((f * next.height + y) * next.width + x)] = sum / float(n);",
     "next.texels[size_t((f * next.height + y) * next.width + x)] = sum / 4.0f;",
     "a mip texel over the wrong count where a side is odd", "lookup_footprint.*"),
    ("anisotropic_level_of_the_major_axis", "approx/env_filter.cpp",
     "std::log2(major / float(probes))", "std::log2(major)",
     "anisotropic probes at the level of the whole major axis (trilinear's)", "lookup_footprint.*"),
    ("anisotropic_probes_bunched", "approx/env_filter.cpp",
     "axis * ((float(i) + 0.5f) / float(probes) - 0.5f)", "axis * ((float(i) + 0.5f) / float(probes) - 0.5f) * 0.5f",
     "anisotropic probes over half the major axis", "lookup_footprint.*"),
    ("grid_sample_off_centre", "approx/approx_render.cpp",
     "float fx = (float(i % frame.grid) + 0.5f) / k,", "float fx = float(i % frame.grid) / k,",
     "the supersampling grid's samples at their cells' corners", "lookup_footprint.*"),
    ("glass_exit_without_fresnel", "approx/approx_render.cpp",
     "        weight *= 1 - fresnel_ratio(o, cos_i, eta_here);\n", "",
     "light leaving glass without the exit's Fresnel loss", "secondary_rays.*"),
    ("glass_exit_eta_not_inverted", "approx/approx_render.cpp",
     "float eta_here = leaving ? 1 / eta : eta;", "float eta_here = eta;",
     "leaving the glass with the entry's eta", "secondary_rays.*"),
    ("traced_hit_not_shaded", "approx/approx_render.cpp",
     "return shade_hit(c, r, rd, *h, depth + 1);", "return miss(dir, rd.d);",
     "a traced reflection's hit read from the map as if it escaped", "secondary_rays.*"),
    ("internal_reflection_not_counted", "approx/approx_render.cpp",
     "if (c.tally) c.tally->internal_reflections += 1;", "(void)0;",
     "total internal reflections followed but not counted", "secondary_rays.*"),
    ("probe_face_upside_down", "approx/reflection_probe.cpp",
     "around.camera.up = -ta;", "around.camera.up = ta;",
     "a probe's faces rendered upside down", "reflection_probes.*"),
    ("box_projection_from_the_surface", "approx/reflection_probe.cpp",
     "vec3 to = p + dir * t - probe.centre;", "vec3 to = dir * t;",
     "the box-projected lookup taken from the surface point, not the probe's centre", "reflection_probes.*"),
    ("diffuse_probe_sh_unused", "approx/approx_render.cpp",
     "const sh9& light = diffuse_probe ? probe->second.light : pre.light;", "const sh9& light = pre.light;",
     "a Lambertian mesh's probe rendered but its SH not read", "reflection_probes.*"),
    ("flat_meshes_probed", "approx/reflection_probe.cpp",
     "return smallest <= 1e-3f * largest;", "return false;",
     "a floor given a probe at its own centre", "reflection_probes.*"),
    ("dominant_light_left_in_the_rest", "approx/dominant_light.cpp",
     "        texel = texel - cut;\n", "",
     "the dominant light cut out but left in the rest of the map too (counted twice)", "traced_lights.*"),
    ("traced_light_unshadowed", "approx/approx_render.cpp",
     "if (!frame.accel.occluded(shadow)) e += irradiance * cos_theta;", "e += irradiance * cos_theta;",
     "the traced lights' shadow rays cast but not heeded", "traced_lights.*"),
]


def run(args, cwd, log, timeout=None):
    with open(log, "a") as out:
        out.write("$ " + " ".join(args) + "\n")
        out.flush()
        return subprocess.run(args, cwd=cwd, stdout=out, stderr=subprocess.STDOUT, timeout=timeout).returncode


def copy_tree():
    files = subprocess.run(["git", "ls-files", "-co", "--exclude-standard", "-z"], cwd=ROOT, check=True,
                           capture_output=True).stdout.decode().split("\0")
    os.makedirs(TREE, exist_ok=True)
    for f in files:
        if not f or not os.path.isfile(os.path.join(ROOT, f)):
            continue
        target = os.path.join(TREE, f)
        os.makedirs(os.path.dirname(target), exist_ok=True)
        src = os.path.join(ROOT, f)
        # only what changed, so that an unchanged tree rebuilds nothing
        if not os.path.exists(target) or open(src, "rb").read() != open(target, "rb").read():
            shutil.copy2(src, target)
    # the validator's node_modules, which git ignores
    modules = os.path.join(ROOT, "tools", "gltf_validator", "node_modules")
    link = os.path.join(TREE, "tools", "gltf_validator", "node_modules")
    if os.path.isdir(modules) and not os.path.exists(link):
        os.symlink(modules, link)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--only", help="comma-separated mutant names")
    parser.add_argument("--list", action="store_true", help="list the mutants and exit")
    parser.add_argument("--jobs", default=str(os.cpu_count() or 2))
    parser.add_argument("--cheap-first", action="store_true",
                        help="mutants of .cpp files before those of headers (which rebuild more)")
    a = parser.parse_args()
    mutants = MUTANTS
    if a.only:
        names = a.only.split(",")
        unknown = [n for n in names if n not in [m[0] for m in MUTANTS]]
        if unknown:
            sys.exit("mutants.py: no mutant named " + ", ".join(unknown))
        mutants = [m for m in MUTANTS if m[0] in names]
    if a.cheap_first:
        mutants = sorted(mutants, key=lambda m: m[1].endswith(".h"))
    if a.list:
        for name, path, _, _, what, _ in mutants:
            print(f"{name:30} {path:30} {what}")
        return 0
    # every substitution must still apply, exactly once, before anything is built
    stale = []
    for name, path, old, new, what, _ in mutants:
        text = open(os.path.join(ROOT, path)).read()
        if text.count(old) != 1:
            stale.append(f"{name}: {path} holds its text {text.count(old)} times, not once: {old!r}")
    if stale:
        sys.exit("mutants.py: refusing, the code moved under these mutants (rewrite them):\n  " + "\n  ".join(stale))

    os.makedirs(WORK, exist_ok=True)
    log = os.path.join(WORK, "log.txt")
    open(log, "w").close()
    copy_tree()
    print(f"building the scratch copy in {TREE} (log: {log})", flush=True)
    # ccache where the machine has it (Debian's package ccache); without it the copy builds in full
    launcher = ["-DCMAKE_CXX_COMPILER_LAUNCHER=ccache"] if shutil.which("ccache") else []
    if run(["cmake", "-S", TREE, "-B", BUILD, "-DCMAKE_BUILD_TYPE=Release"] + launcher, TREE, log) != 0 or \
            run(["cmake", "--build", BUILD, "-j", a.jobs], TREE, log) != 0:
        sys.exit(f"mutants.py: the unmutated copy does not build (see {log})")
    tests = os.path.join(BUILD, "tests", "iblab_tests")
    results = []
    for name, path, old, new, what, first in mutants:
        start = time.time()
        file = os.path.join(TREE, path)
        original = open(file).read()
        open(file, "w").write(original.replace(old, new, 1))
        try:
            if run(["cmake", "--build", BUILD, "-j", a.jobs], TREE, log) != 0:
                verdict, by = "caught", "the build (it does not compile)"
            elif run([tests, "--gtest_brief=1", "--gtest_filter=" + first], os.path.join(BUILD, "tests"), log,
                     timeout=1800) != 0:
                verdict, by = "caught", f"tests {first}"
            elif run([tests, "--gtest_brief=1"], os.path.join(BUILD, "tests"), log, timeout=3600) != 0:
                verdict, by = "caught", "the full suite"
            else:
                verdict, by = "MISSED", "the full suite passes"
        finally:
            open(file, "w").write(original)
        seconds = time.time() - start
        results.append({"mutant": name, "file": path, "bug": what, "verdict": verdict, "by": by,
                        "seconds": round(seconds, 1)})
        print(f"{verdict:7} {name:30} {what} [{by}, {seconds:.0f} s]", flush=True)
    run(["cmake", "--build", BUILD, "-j", a.jobs], TREE, log)  # back to the unmutated build
    missed = [r for r in results if r["verdict"] != "caught"]
    print(f"{len(results) - len(missed)} of {len(results)} caught")
    with open(os.path.join(WORK, "report.json"), "w") as out:
        json.dump(results, out, indent=2)
    return 1 if missed else 0


if __name__ == "__main__":
    sys.exit(main())
