#include "renderer/env_sampling.h"

#include <algorithm>
#include <array>

#include "core/error.h"

namespace iblab {

namespace {

std::vector<double> texel_weights(const envmap& env) {
    std::vector<double> weights(size_t(env.texel_count()));
    double row_solid_angle = 0;  // lat-long: the same along a row
    for (int i = 0; i < env.texel_count(); ++i) {
        bool same_row = env.layout == env_layout::latlong && i % env.width != 0;
        double solid_angle = same_row ? row_solid_angle : texel_solid_angle(env, i);
        row_solid_angle = solid_angle;
        weights[size_t(i)] = double(average(env.texels[size_t(i)])) * solid_angle;
    }
    return weights;
}

}  // namespace

env_sampler::env_sampler(const envmap& env) : env_(&env), table_(texel_weights(env), env.width) {
    texels_.resize(table_.order_count());  // padding included
    for (int i = 0; i < env.texel_count(); ++i)
        texels_[table_.walk_order(i)] = {env.texels[size_t(i)], table_.probability(i)};
    if (env.layout == env_layout::latlong) {
        for (int row = 0; row < env.height; ++row)
            row_solid_angle_.push_back(float(texel_solid_angle(env, row * env.width)));
        for (int row = 0; row <= env.height; ++row)
            row_cos_theta_.push_back(std::cos(pi * float(row) / float(env.height)));
        for (int row = 0; row < env.height; ++row) {
            float height = row_cos_theta_[size_t(row)] - row_cos_theta_[size_t(row) + 1];
            row_well_inside_.push_back(height * 0x1p-8f > 1e-6f && env.width <= 8192);
        }
    }
}

std::optional<vec3> env_sampler::point_in_texel(int texel, vec2 u) const {
    if (env_->layout != env_layout::latlong) return texel_point_direction(*env_, texel, u);
    // texel_point_direction's lat-long case, with the rows' cosines from a table
    int w = env_->width, row = texel / w;
    float phi = float(2 * double(pi) * ((double(texel % w) + double(u.x)) / w - 0.5));
    float cos0 = row_cos_theta_[size_t(row)], cos1 = row_cos_theta_[size_t(row) + 1];
    float cos_theta = std::clamp(cos0 + (cos1 - cos0) * u.y, -1.0f, 1.0f);
    float sin_theta = std::sqrt(std::max(0.0f, 1 - cos_theta * cos_theta));
    return vec3{sin_theta * std::cos(phi), cos_theta, sin_theta * std::sin(phi)};
}

bool env_sampler::well_inside(int texel, vec2 u) const {
    // Lat-long only: a point 2^-8 of the texel from every edge stays in the texel through float
    // round-off (below 1e-6 rad in phi, rotation included, and below 1e-6 in cos(theta), which
    // row_well_inside_ checks against the row's height in cos(theta)).
    constexpr float margin = 0x1p-8f;
    return env_->layout == env_layout::latlong && row_well_inside_[size_t(texel / env_->width)] &&
           u.x > margin && u.x < 1 - margin && u.y > margin && u.y < 1 - margin;
}

float env_sampler::jacobian(int texel, vec3 map_dir) const {
    if (env_->layout == env_layout::latlong) return row_solid_angle_[size_t(texel / env_->width)];
    return texel_jacobian(*env_, texel, map_dir);
}

env_sampler::begun_sample env_sampler::begin_sample(vec2 u) const {
    begun_sample begun;
    begin_samples({&u, 1}, {&begun, 1});
    return begun;
}

void env_sampler::begin_samples(std::span<const vec2> u, std::span<begun_sample> begun) const {
    IBLAB_CHECK(begun.size() == u.size());
    constexpr size_t batch = 16;
    std::array<grid_distribution::walk, batch> walks;
    for (size_t first = 0; first < u.size(); first += batch) {
        size_t n = std::min(batch, u.size() - first);
        table_.begin_samples(u.subspan(first, n), std::span(walks).first(n));
        for (size_t i = 0; i < n; ++i) {
            begun[first + i] = {u[first + i], walks[i]};
            // the texels among which the last line chooses: side by side in walk order
            const texel_entry* block = &texels_[table_.block_order(walks[i])];
            size_t bytes = table_.block_cells() * sizeof(texel_entry);
            for (size_t offset = 0; offset < bytes; offset += 64)
                prefetch(reinterpret_cast<const char*>(block) + offset);
        }
    }
}

std::optional<env_sampler::sample_result> env_sampler::finish_sample(const begun_sample& begun) const {
    if (empty()) return std::nullopt;
    grid_distribution::sample_result picked = table_.finish_sample(begun.walk, begun.u);
    int texel = picked.index;
    vec2 u_point = picked.u_cell;
    const texel_entry& e = texels_[picked.order];
    if (!(e.probability > 0)) return std::nullopt;
    // The direction must look up its own texel, through the same rotation and mapping as
    // lookup(): a point within round-off of the texel's edge (about 5e-5 of the samples of a
    // 1024 x 512 map) is redone by texel_point_direction, which pulls it inside, and then, for
    // a rotated map, pulled a thousandth of the texel further in.
    auto round_trip = [&](std::optional<vec3> map_dir) -> std::optional<vec3> {
        if (!map_dir) return std::nullopt;
        vec3 wi = world_from_map(*env_, *map_dir);
        if (texel_index(*env_, map_from_world(*env_, wi)) != texel) return std::nullopt;
        return wi;
    };
    std::optional<vec3> map_dir = point_in_texel(texel, u_point);
    if (well_inside(texel, u_point)) {
        float density = jacobian(texel, *map_dir);
        return sample_result{world_from_map(*env_, *map_dir), e.radiance, e.probability / density};
    }
    std::optional<vec3> wi = round_trip(map_dir);
    if (!wi) wi = round_trip(map_dir = texel_point_direction(*env_, texel, u_point));
    if (!wi && env_->rotation_deg != 0) {
        vec2 inner{u_point.x + (0.5f - u_point.x) * 0x1p-10f, u_point.y + (0.5f - u_point.y) * 0x1p-10f};
        wi = round_trip(map_dir = texel_point_direction(*env_, texel, inner));
    }
    if (!wi) return std::nullopt;
    float density = jacobian(texel, *map_dir);
    if (!(density > 0)) return std::nullopt;
    return sample_result{*wi, e.radiance, e.probability / density};
}

float env_sampler::pdf(vec3 world_dir) const {
    return lookup(world_dir).pdf;
}

env_sampler::lookup_result env_sampler::lookup(vec3 world_dir) const {
    return lookup(locate(world_dir));
}

env_sampler::located env_sampler::locate(vec3 world_dir) const {
    vec3 map_dir = map_from_world(*env_, world_dir);
    int texel = texel_index(*env_, map_dir);
    size_t entry = table_.walk_order(texel);
    prefetch(&texels_[entry]);
    return {texel, entry, map_dir};
}

env_sampler::lookup_result env_sampler::lookup(const located& where) const {
    const texel_entry& e = texels_[where.entry];
    return {e.radiance, e.probability > 0 ? e.probability / jacobian(where.texel, where.map_dir) : 0};
}

}  // namespace iblab
