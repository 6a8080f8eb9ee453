#include "compare/study_sweeps.h"

#include <fmt/core.h>

#include <algorithm>
#include <filesystem>

#include "renderer/error.h"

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
    };
    return table;
}

std::vector<study_sweep> run_study_sweeps(const std::vector<sweep_scene>& scenes, study_sweep_size size,
                                          const std::function<void(const std::string&)>& progress) {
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
            auto same = std::find_if(out.begin(), out.end(), [&](const study_sweep& done) {
                return done.result.kind == row.kind && done.environment == environment;
            });
            if (same == out.end()) {
                sweep_options o;
                o.kind = row.kind;
                o.quick = size == study_sweep_size::quick;
                o.env = environment;
                study_sweep sweep{run_sweep(o), environment, {}};
                if (sweep.result.non_finite != 0)
                    throw error(
                        "sweep " + to_string(row.kind),
                        fmt::format("{} non-finite values in the results (a bug)", sweep.result.non_finite));
                if (progress)
                    progress(
                        fmt::format("sweep {}{}: {:.1f} s", to_string(row.kind),
                                    environment.empty()
                                        ? ""
                                        : " under " + std::filesystem::path(environment).filename().string(),
                                    sweep.result.seconds));
                out.push_back(std::move(sweep));
                same = out.end() - 1;
            }
            same->scenes.push_back({s.name, row.why});
        }
    }
    return out;
}

std::string study_sweep_folder(const std::vector<study_sweep>& sweeps, size_t i) {
    auto name = [&](size_t k) {
        const study_sweep& s = sweeps[k];
        if (s.environment.empty()) return to_string(s.result.kind);
        return fmt::format("{}-{}", to_string(s.result.kind),
                           std::filesystem::path(s.environment).stem().string());
    };
    size_t same_before = 0;
    for (size_t k = 0; k < i; ++k) same_before += name(k) == name(i);
    return "images/sweeps/" + name(i) + (same_before ? fmt::format("-{}", same_before + 1) : "");
}

}  // namespace iblab
