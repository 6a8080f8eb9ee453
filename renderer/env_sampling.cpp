#include "renderer/env_sampling.h"

namespace iblab {

namespace {

std::vector<double> texel_weights(const envmap& env) {
    std::vector<double> weights(size_t(env.texel_count()));
    for (int i = 0; i < env.texel_count(); ++i)
        weights[size_t(i)] = double(average(env.texels[size_t(i)])) * texel_solid_angle(env, i);
    return weights;
}

}  // namespace

env_sampler::env_sampler(const envmap& env) : env_(&env), distribution_(texel_weights(env)) {
    if (env.layout == env_layout::latlong)
        for (int row = 0; row < env.height; ++row)
            row_solid_angle_.push_back(float(texel_solid_angle(env, row * env.width)));
}

float env_sampler::jacobian(int texel, vec3 map_dir) const {
    if (env_->layout == env_layout::latlong) return row_solid_angle_[size_t(texel / env_->width)];
    return texel_jacobian(*env_, texel, map_dir);
}

std::optional<env_sampler::sample_result> env_sampler::sample(vec2 u) const {
    if (empty()) return std::nullopt;
    auto [texel, probability, remapped] = distribution_.sample(u.x);
    std::optional<vec3> map_dir = texel_point_direction(*env_, texel, {remapped, u.y});
    if (!map_dir) return std::nullopt;
    float density = jacobian(texel, *map_dir);
    if (!(density > 0)) return std::nullopt;
    return sample_result{world_from_map(*env_, *map_dir), env_->texels[size_t(texel)],
                         probability / density};
}

float env_sampler::pdf(vec3 world_dir) const {
    if (empty()) return 0;
    vec3 map_dir = map_from_world(*env_, world_dir);
    int texel = texel_index(*env_, map_dir);
    float probability = distribution_.probability(texel);
    return probability > 0 ? probability / jacobian(texel, map_dir) : 0;
}

}  // namespace iblab
