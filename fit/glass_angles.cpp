#include "fit/glass_angles.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <optional>

#include "renderer/bsdf.h"
#include "renderer/integrator.h"
#include "renderer/render.h"

namespace iblab {

namespace {

bool is_glass(const scene& s, const hit& h) {
    return s.materials[size_t(s.meshes[size_t(h.mesh)].material)].type == material_type::dielectric;
}

struct pixel_angle {
    bool glass = false;
    std::optional<double> cosine;
};

pixel_angle angle_at(const scene& s, const bvh& accel, const ray& camera_ray, bool inside) {
    pixel_angle out;
    std::optional<hit> h = accel.intersect(camera_ray);
    if (!h || !is_glass(s, *h)) return out;
    out.glass = true;
    vec3 wo = -camera_ray.direction;
    surface sf = make_surface(s, *h, wo);
    if (!inside || dot(wo, sf.ng) < 0) {  // outside, or a camera already inside the glass
        out.cosine = double(dot(wo, dielectric_normal(sf, wo)));
        return out;
    }
    // u_lobe = 1 is never below the reflectance of a ray entering glass (F < 1 there), so the
    // renderer's own sampler takes its refraction lobe.
    std::optional<bsdf_sample> refracted = bsdf_sample_direction(sf, wo, {0, 0}, 1.0f);
    if (!refracted) return out;
    std::optional<hit> h2 = accel.intersect(spawn_ray(sf.p, sf.ng, refracted->wi));
    if (!h2 || !is_glass(s, *h2)) return out;
    vec3 wo2 = -refracted->wi;
    surface sf2 = make_surface(s, *h2, wo2);
    if (dot(wo2, sf2.ng) >= 0) return out;  // met glass from outside: not the inside of this one
    out.cosine = double(dot(wo2, dielectric_normal(sf2, wo2)));
    return out;
}

}  // namespace

glass_angles scene_glass_angles(const scene& s, const bvh& accel, bool inside) {
    const int width = s.film.width, height = s.film.height;
    std::vector<std::vector<pixel_angle>> rows(static_cast<size_t>(height));
    const float tan_half_fov = std::tan(s.camera.yfov / 2);
    tbb::parallel_for(tbb::blocked_range<int>(0, height), [&](const tbb::blocked_range<int>& range) {
        for (int y = range.begin(); y != range.end(); ++y) {
            rows[size_t(y)].resize(size_t(width));
            for (int x = 0; x < width; ++x) {
                sampler pixel = pixel_sampler(0, x, y, width, 0);
                ray r = camera_ray(s, pixel, x, y, tan_half_fov);  // the ground truth's first camera ray
                rows[size_t(y)][size_t(x)] = angle_at(s, accel, r, inside);
            }
        }
    });
    glass_angles out;
    out.pixels = width * height;
    for (const auto& row : rows)
        for (const pixel_angle& p : row) {
            out.glass_pixels += p.glass;
            if (p.cosine)
                out.cosines.push_back(std::clamp(*p.cosine, 0.0, 1.0));
            else if (p.glass)
                ++out.lost_inside;
        }
    return out;
}

std::vector<double> cos_histogram(const std::vector<double>& cosines, int bins) {
    std::vector<double> counts(size_t(std::max(bins, 1)), 0.0);
    for (double c : cosines)
        ++counts[size_t(std::clamp(int(c * double(counts.size())), 0, int(counts.size()) - 1))];
    return counts;
}

}  // namespace iblab
