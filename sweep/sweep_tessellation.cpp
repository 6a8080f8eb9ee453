// The tessellation sweep: one object from fine to coarse (an icosphere, subdivided 0 to 5
// times; the bundled bunny, decimated by vertex clustering), drawn by approx/approx_render.h
// twice per mesh: with the reflection and refraction vectors and the Fresnel ratio computed
// per pixel, and at the vertices and interpolated (--eval vertex, the lecture's vertex
// shader); AO per pixel and baked per vertex. Both draw the same mesh with the same camera
// rays, so their difference is the interpolation alone. Fresnel and AO are drawn under a
// white sky (L = 1), where the image is the Fresnel ratio and the AO themselves.
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <set>

#include "approx/ao_bake.h"
#include "approx/approx_render.h"
#include "renderer/bvh.h"
#include "renderer/render.h"
#include "scene/scene.h"
#include "sweep/sweep.h"

namespace iblab {

namespace {

constexpr double rel_threshold = 0.02;

// What is evaluated per vertex; each is drawn alone.
enum class shaded_quantity { reflection, refraction, fresnel, ao };
inline constexpr std::array shaded_quantity_names = {"reflection", "refraction", "Fresnel", "AO"};

// Vertex clustering (Rossignac and Borrel 1993): the vertices snapped to a grid of `cells`
// along the largest extent, each cell's vertices merged at their mean; triangles left with
// fewer than three corners, or with no area, are dropped, and so are repeats.
mesh cluster_vertices(const mesh& m, int cells) {
    const auto [lo, hi] = mesh_bounds(m);
    const float size = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z}) / float(cells);
    std::map<std::array<int, 3>, uint32_t> cell_of;
    std::vector<vec3> sum;
    std::vector<int> count;
    std::vector<uint32_t> remap(m.positions.size());
    for (size_t v = 0; v < m.positions.size(); ++v) {
        std::array<int, 3> key;
        for (int k = 0; k < 3; ++k)
            key[size_t(k)] = std::min(int((m.positions[v][k] - lo[k]) / size), cells - 1);
        auto [it, added] = cell_of.try_emplace(key, uint32_t(sum.size()));
        if (added) sum.emplace_back(), count.push_back(0);
        sum[it->second] += m.positions[v];
        ++count[it->second];
        remap[v] = it->second;
    }
    mesh out;
    out.name = fmt::format("{} clustered {}", m.name, cells);
    for (size_t c = 0; c < sum.size(); ++c) out.positions.push_back(sum[c] / float(count[c]));
    std::set<std::array<uint32_t, 3>> seen;
    for (const auto& t : m.triangles) {
        std::array<uint32_t, 3> r{remap[t[0]], remap[t[1]], remap[t[2]]};
        if (r[0] == r[1] || r[1] == r[2] || r[2] == r[0]) continue;
        vec3 a = out.positions[r[0]], b = out.positions[r[1]], c = out.positions[r[2]];
        if (!(length(cross(b - a, c - a)) > 1e-12f)) continue;
        std::array<uint32_t, 3> sorted = r;
        std::sort(sorted.begin(), sorted.end());
        if (seen.insert(sorted).second) out.triangles.push_back(r);
    }
    return out;
}

// The bundled bunny, centred in its bounding box and scaled to a bounding radius of 1.
mesh load_bunny() {
    const std::string path = std::string(IBLAB_SOURCE_DIR) + "/scenes/meshes/bunny.glb";
    gltf_content g = load_gltf(path);
    IBLAB_CHECK(!g.meshes.empty());
    mesh m = g.meshes[0];
    const auto [lo, hi] = mesh_bounds(m);
    vec3 centre = (lo + hi) * 0.5f;
    float radius = 0;
    for (vec3 p : m.positions) radius = std::max(radius, length(p - centre));
    for (vec3& p : m.positions) p = (p - centre) / radius;
    m.name = "bunny";
    m.material = 0;
    return m;
}

// One mesh of the sweep with its smooth normals, the same per pixel and per vertex: the
// icosphere's exact ones, else area-weighted face normals (for every bunny, the original
// included, so that its levels differ in their triangles alone).
struct tessellation_level {
    mesh m;
    int triangles = 0;
    double edge_deg = 0;  // mean edge length over the bounding radius (1), as an angle
};

tessellation_level make_level(mesh m, bool keep_normals) {
    if (!keep_normals) m.normals.clear();
    m.normals = vertex_normals(m);
    tessellation_level l;
    double edges = 0;
    for (const auto& t : m.triangles)
        for (int k = 0; k < 3; ++k)
            edges += double(length(m.positions[t[size_t(k)]] - m.positions[t[size_t((k + 1) % 3)]]));
    l.triangles = int(m.triangles.size());
    l.edge_deg = edges / (3.0 * double(l.triangles)) * 180 / std::numbers::pi;
    l.m = std::move(m);
    return l;
}

material material_for(shaded_quantity q) {
    material m;
    m.base_color = vec3(1);
    switch (q) {
        case shaded_quantity::reflection: m.type = material_type::mirror; break;
        case shaded_quantity::refraction: m.type = material_type::dielectric; break;
        case shaded_quantity::fresnel: m.base_color = vec3(0); break;  // ao+reflect: F x L alone
        case shaded_quantity::ao: break;
    }
    return m;
}

approx_options options_for(shaded_quantity q, bool per_vertex, int ao_rays) {
    approx_options o;
    o.ao = ao_source::none;
    switch (q) {
        case shaded_quantity::reflection:
        case shaded_quantity::refraction: o.eval = per_vertex ? evaluation::vertex : evaluation::pixel; break;
        case shaded_quantity::fresnel:
            o.eval = per_vertex ? evaluation::vertex : evaluation::pixel;
            o.shading = lambertian_shading::ao_reflect;
            break;
        case shaded_quantity::ao:
            o.ao = per_vertex ? ao_source::vertex : ao_source::pixel;
            o.ao_rays = ao_rays;
            break;
    }
    return o;
}

struct level_error {
    double rel_error = 0;  // mean over the object's pixels of |vertex - pixel| / mean of pixel
    double ao_noise = 0;   // AO only: the binomial noise of the per-pixel estimate, as rel_error
    double vertex_ao_min = 1;
};

// Per-vertex against per-pixel evaluation of one quantity on one mesh.
// The scene's environment is the map for reflection and refraction, the white sky otherwise.
level_error measure(scene& s, const bvh& accel, shaded_quantity q, int ao_rays,
                    const std::vector<bool>& object) {
    s.materials = {material_for(q)};
    std::array<image, 2> img;
    level_error e;
    std::optional<approx_precomputation> pre;
    for (int v = 0; v < 2; ++v) {
        approx_options o = options_for(q, v == 1, ao_rays);
        // the vectors' evaluation does not change the precomputation; the AO source does
        if (!pre || q == shaded_quantity::ao) pre = precompute_approx(s, accel, o);
        if (v == 1 && q == shaded_quantity::ao)
            for (float a : pre->vertex_ao[0]) e.vertex_ao_min = std::min(e.vertex_ao_min, double(a));
        approx_frame frame = begin_frame(s, accel, o, *pre);
        img[size_t(v)] = image(s.film.width, s.film.height, 3);
        render_frame(frame, img[size_t(v)]);
    }
    double diff = 0, sum = 0, noise = 0;
    for (int y = 0; y < s.film.height; ++y)
        for (int x = 0; x < s.film.width; ++x) {
            if (!object[size_t(y * s.film.width + x)]) continue;
            double d = 0, p = 0;
            for (int c = 0; c < 3; ++c) {
                d += std::abs(double(img[1].at(x, y, c)) - double(img[0].at(x, y, c))) / 3;
                p += double(img[0].at(x, y, c)) / 3;
            }
            diff += d;
            sum += p;
            // under the white sky the per-pixel image is the AO: E|a_N - a| of N binomial rays
            if (q == shaded_quantity::ao)
                noise += std::sqrt(2 / std::numbers::pi * std::clamp(p * (1 - p), 0.0, 0.25) / ao_rays);
        }
    e.rel_error = sum > 0 ? diff / sum : 0;
    e.ao_noise = sum > 0 ? noise / sum : 0;
    return e;
}

// The pixels whose camera ray (sample 0, what both images trace) hits the object.
std::vector<bool> object_pixels(const scene& s, const bvh& accel) {
    std::vector<bool> hit(size_t(s.film.width * s.film.height));
    const float tan_half = std::tan(s.camera.yfov / 2);
    for (int y = 0; y < s.film.height; ++y)
        for (int x = 0; x < s.film.width; ++x) {
            sampler pixel = pixel_sampler(0, x, y, s.film.width, 0);
            hit[size_t(y * s.film.width + x)] =
                accel.intersect(camera_ray(s, pixel, x, y, tan_half)).has_value();
        }
    return hit;
}

}  // namespace

sweep_result run_tessellation_sweep(const sweep_options& options) {
    sweep_result r;
    r.swept = "the mesh's triangle count (an icosphere subdivided, the bunny decimated by vertex clustering)";
    const sweep_env env = load_sweep_env(options);
    const int film = options.quick ? 96 : 256, ao_rays = options.quick ? 256 : 1024;
    const envmap white = constant_envmap(vec3(1), 64, 32);

    struct object {
        std::string name;
        std::vector<tessellation_level> levels;  // fine to coarse
    };
    std::vector<object> objects(2);
    objects[0].name = "sphere";
    for (int l = options.quick ? 4 : 5; l >= 0; --l)
        objects[0].levels.push_back(make_level(icosphere(l), true));
    objects[1].name = "bunny";
    const mesh bunny = load_bunny();
    objects[1].levels.push_back(make_level(bunny, false));
    const std::vector<int> cells =
        options.quick ? std::vector<int>{40, 24, 14, 8} : std::vector<int>{64, 48, 36, 28, 20, 14, 10, 7};
    for (int c : cells) objects[1].levels.push_back(make_level(cluster_vertices(bunny, c), false));

    sweep_chart by_count{"error_vs_triangles",
                         "Per-vertex against per-pixel evaluation, fine to coarse",
                         "triangles",
                         "mean |per-vertex - per-pixel| / mean per-pixel",
                         true,
                         true,
                         {},
                         {},
                         ""};
    sweep_chart by_edge{"error_vs_edge_length",
                        "Per-vertex against per-pixel evaluation against the edge length",
                        "mean edge length over the bounding radius (degrees)",
                        "mean |per-vertex - per-pixel| / mean per-pixel",
                        true,
                        true,
                        {},
                        {},
                        ""};
    nlohmann::json levels = nlohmann::json::object();
    std::map<std::string, level_error> coarsest, finest;
    double sphere_vertex_ao_min = 1;
    for (const object& obj : objects) {
        nlohmann::json tris = nlohmann::json::array(), edges = nlohmann::json::array();
        std::vector<std::vector<level_error>> errors(shaded_quantity_names.size());
        for (const tessellation_level& l : obj.levels) {
            scene s;
            s.source = "tessellation sweep";
            s.meshes = {l.m};
            s.materials = {material()};
            s.film = {film, film};
            s.camera = look_at({0, 0.6f, 3.4f}, {0, 0, 0}, {0, 1, 0}, 42 * pi / 180);
            bvh accel(s);
            const std::vector<bool> mask = object_pixels(s, accel);
            for (size_t q = 0; q < errors.size(); ++q) {
                if (q == size_t(shaded_quantity::reflection)) s.env = env.map;
                if (q == size_t(shaded_quantity::fresnel)) s.env = white;
                errors[q].push_back(measure(s, accel, shaded_quantity(q), ao_rays, mask));
            }
            tris.push_back(l.triangles);
            edges.push_back(l.edge_deg);
        }
        std::vector<double> counts, lengths, log_counts;
        for (const tessellation_level& l : obj.levels) {
            counts.push_back(l.triangles);
            lengths.push_back(l.edge_deg);
            log_counts.push_back(-std::log10(double(l.triangles)));  // increasing from fine to coarse
        }
        for (size_t q = 0; q < errors.size(); ++q) {
            const std::string label = fmt::format("{}, {}", shaded_quantity_names[q], obj.name);
            sweep_series a{label, counts, {}}, b{label, lengths, {}};
            for (const level_error& e : errors[q]) a.y.push_back(e.rel_error), b.y.push_back(e.rel_error);
            std::optional<double> at = first_crossing(log_counts, a.y, rel_threshold);
            r.crossings.push_back({shaded_quantity_names[q], obj.name, "relative error, at triangles",
                                   rel_threshold,
                                   at ? std::optional<double>(std::pow(10.0, -*at)) : std::nullopt});
            by_count.series.push_back(a);
            by_edge.series.push_back(b);
            finest[label] = errors[q].front();
            coarsest[label] = errors[q].back();
        }
        sweep_series noise{"AO noise floor (per-pixel rays), " + obj.name, counts, {}};
        for (const level_error& e : errors[size_t(shaded_quantity::ao)]) noise.y.push_back(e.ao_noise);
        by_count.series.push_back(noise);
        if (obj.name == "sphere")
            for (const level_error& e : errors[size_t(shaded_quantity::ao)])
                sphere_vertex_ao_min = std::min(sphere_vertex_ao_min, e.vertex_ao_min);
        levels[obj.name] = {{"triangles", tris}, {"edge_deg", edges}};
    }
    r.charts = {by_count, by_edge};
    r.details = {{"env", env.path},
                 {"film", film},
                 {"ao_rays", ao_rays},
                 {"levels", levels},
                 {"bunny_clustering_cells", cells},
                 {"sphere_vertex_ao_min", sphere_vertex_ao_min},
                 {"fresnel_and_ao_sky", "white, L = 1 (the image is F, and the AO)"}};

    auto ratio = [&](const std::string& label) {
        return coarsest[label].rel_error / std::max(finest[label].rel_error, 1e-12);
    };
    const tessellation_level &s_fine = objects[0].levels.front(), &s_coarse = objects[0].levels.back(),
                             &b_fine = objects[1].levels.front(), &b_coarse = objects[1].levels.back();
    auto pct = [&](std::map<std::string, level_error>& m, const char* q, const char* o) {
        return 100 * m[fmt::format("{}, {}", q, o)].rel_error;
    };
    const size_t n = shaded_quantity_names.size();
    auto cross = [&](size_t k) {
        const std::optional<double>& at = r.crossings[k].at;
        const int finest_count = objects[k < n ? 0 : 1].levels.front().triangles;
        if (!at) return std::string("at no mesh swept");
        if (*at >= finest_count)
            return fmt::format("already at the finest mesh ({} triangles)", finest_count);
        return fmt::format("below {:.0f} triangles", *at);
    };
    const std::string sphere_ao = sphere_vertex_ao_min == 1
                                      ? std::string("exactly 1")
                                      : fmt::format("at least {:.4f}", sphere_vertex_ao_min);
    r.summary = fmt::format(
        "Per-vertex against per-pixel evaluation on the same mesh (the mean difference over the object's "
        "pixels relative to the per-pixel mean, {} x {} film). On the icosphere, from {} triangles (edges of "
        "{:.1f} degrees) to {} ({:.1f} degrees), reflection's error falls from {:.1f}% to {:.2f}% ({:.0f} "
        "times less), refraction's from {:.1f}% to {:.2f}%, Fresnel's from {:.1f}% to {:.2f}% and AO's from "
        "{:.2f}% to {:.3f}%. The sphere's per-vertex AO is {} at every vertex (a convex object occludes "
        "nothing), so its AO error is the per-pixel estimate's, whose rays below the flat triangle count "
        "as occluded. Going coarser, the error exceeds {:.0f}% for reflection {} on the icosphere and {} "
        "on the bunny; refraction {} and {}; Fresnel {} and {}; AO {} and {}. On the bunny, from {} "
        "triangles to "
        "{}, reflection's error grows from {:.1f}% to {:.1f}% and AO's from {:.1f}% to {:.1f}% (the "
        "per-pixel "
        "AO's own noise, {} rays, is {:.1f}%).",
        film, film, s_coarse.triangles, s_coarse.edge_deg, s_fine.triangles, s_fine.edge_deg,
        pct(coarsest, "reflection", "sphere"), pct(finest, "reflection", "sphere"),
        ratio("reflection, sphere"), pct(coarsest, "refraction", "sphere"),
        pct(finest, "refraction", "sphere"), pct(coarsest, "Fresnel", "sphere"),
        pct(finest, "Fresnel", "sphere"), pct(coarsest, "AO", "sphere"), pct(finest, "AO", "sphere"),
        sphere_ao, 100 * rel_threshold, cross(0), cross(n), cross(1), cross(n + 1), cross(2), cross(n + 2),
        cross(3), cross(n + 3), b_fine.triangles, b_coarse.triangles, pct(finest, "reflection", "bunny"),
        pct(coarsest, "reflection", "bunny"), pct(finest, "AO", "bunny"), pct(coarsest, "AO", "bunny"),
        ao_rays, 100 * finest["AO, bunny"].ao_noise);
    return r;
}

}  // namespace iblab
