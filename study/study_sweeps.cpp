#include "study/study_sweeps.h"

#include <fmt/core.h>

#include <algorithm>
#include <filesystem>

#include "core/error.h"

namespace iblab {

const std::vector<sweep_relevance>& study_sweep_table() {
    using m = material_type;
    static const std::vector<sweep_relevance> table = {
        {sweep_kind::sh_ringing,
         {m::lambertian},
         true,
         "its diffuse surfaces can be lit by 9-term SH irradiance: how far SH rings (and goes negative) as "
         "this map's sun brightens, and what each window costs"},
        {sweep_kind::ao_separation,
         {m::lambertian},
         true,
         "its diffuse surfaces can be lit by AO x irradiance: how wrong that product is as an occluder "
         "grows, under a uniform sky and under this map's sun"},
        {sweep_kind::parallax,
         {m::mirror, m::glossy},
         true,
         "its reflections come from an environment at infinity: how wrong as the object moves off the "
         "map's centre towards a near wall"},
        {sweep_kind::fresnel,
         {m::dielectric},
         false,
         "its glass's Fresnel factor can be Schlick's: where each power departs from the exact one, by "
         "angle and IOR, outside in and inside out through total internal reflection"},
        {sweep_kind::refraction,
         {m::dielectric},
         false,
         "its glass can be refracted once into the map: how far that is from the two-interface truth by "
         "IOR and thickness"},
        {sweep_kind::tessellation,
         {m::lambertian, m::mirror, m::dielectric},
         true,
         "its meshes can be shaded per vertex (reflection, refraction, Fresnel, AO): how the error of "
         "per-vertex evaluation grows as a sphere and the bunny get coarser"},
        {sweep_kind::sampling,
         {m::lambertian, m::mirror, m::dielectric, m::glossy},
         true,
         "its ground truth is a path render under this map: how the variance with and without environment "
         "importance sampling and MIS grows as the map's sun shrinks at the same energy"},
    };
    return table;
}

std::vector<study_sweep> plan_study_sweeps(const std::vector<sweep_scene>& scenes, study_sweep_size size) {
    std::vector<study_sweep> out;
    if (size == study_sweep_size::none) return out;
    for (const sweep_relevance& row : study_sweep_table()) {
        for (const sweep_scene& s : scenes) {
            auto in_view = [&](const material_coverage& c) {
                return c.pixels > 0 &&
                       std::find(row.materials.begin(), row.materials.end(), c.type) != row.materials.end();
            };
            if (std::none_of(s.materials.begin(), s.materials.end(), in_view)) continue;
            const std::string environment = row.lit ? s.environment : "";
            auto same = std::find_if(out.begin(), out.end(), [&](const study_sweep& planned) {
                return planned.options.kind == row.kind && planned.environment == environment;
            });
            if (same == out.end()) {
                study_sweep sweep;
                sweep.options.kind = row.kind;
                sweep.options.quick = size == study_sweep_size::quick;
                sweep.options.env = environment;
                sweep.environment = environment;
                out.push_back(std::move(sweep));
                same = out.end() - 1;
            }
            same->scenes.push_back({s.name, row.why});
        }
    }
    return out;
}

std::vector<study_sweep> run_study_sweeps(const std::vector<sweep_scene>& scenes, study_sweep_size size,
                                          const std::function<void(const std::string&)>& progress) {
    std::vector<study_sweep> sweeps = plan_study_sweeps(scenes, size);
    for (study_sweep& sweep : sweeps) {
        sweep.result = run_sweep(sweep.options);
        const std::string name = to_string(sweep.options.kind);
        if (sweep.result.non_finite != 0)
            throw error("sweep " + name,
                        fmt::format("{} non-finite values in the results (a bug)", sweep.result.non_finite));
        if (progress) {
            const std::string under =
                sweep.environment.empty() ? "" : std::filesystem::path(sweep.environment).filename().string();
            progress(fmt::format("sweep {}{}{}: {:.1f} s", name, under.empty() ? "" : " under ", under,
                                 sweep.result.seconds));
        }
    }
    return sweeps;
}

std::string study_sweep_folder(const std::vector<study_sweep>& sweeps, size_t i) {
    auto name = [&](size_t k) {
        const study_sweep& s = sweeps[k];
        if (s.environment.empty()) return to_string(s.options.kind);
        return fmt::format("{}-{}", to_string(s.options.kind),
                           std::filesystem::path(s.environment).stem().string());
    };
    size_t same_before = 0;
    for (size_t k = 0; k < i; ++k) same_before += name(k) == name(i);
    return "images/sweeps/" + name(i) + (same_before ? fmt::format("-{}", same_before + 1) : "");
}

}  // namespace iblab
