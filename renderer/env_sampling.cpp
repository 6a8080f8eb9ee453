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

env_sampler::env_sampler(const envmap& env) : env_(&env) {
    alias_table table(texel_weights(env));
    total_ = table.total();
    entries_.resize(table.slot_count());
    for (size_t k = 0; k < entries_.size(); ++k) {
        bool texel = k < size_t(env.texel_count());
        entries_[k] = {texel ? env.texels[k] : vec3(0), texel ? table.probability(int(k)) : 0.0f,
                       table.threshold(k), table.alias(k)};
    }
    if (env.layout == env_layout::latlong)
        for (int row = 0; row < env.height; ++row)
            row_solid_angle_.push_back(float(texel_solid_angle(env, row * env.width)));
}

float env_sampler::jacobian(int texel, vec3 map_dir) const {
    if (env_->layout == env_layout::latlong) return row_solid_angle_[size_t(texel / env_->width)];
    return texel_jacobian(*env_, texel, map_dir);
}

std::optional<env_sampler::sample_result> env_sampler::sample(vec2 u_texel, vec2 u_point) const {
    if (empty()) return std::nullopt;
    const texel_entry* e = &entries_[slot(u_texel)];
    if (!(u_texel.y < e->threshold)) e = &entries_[e->alias];
    int texel = int(e - entries_.data());
    std::optional<vec3> map_dir = texel_point_direction(*env_, texel, u_point);
    if (!map_dir) return std::nullopt;
    float density = jacobian(texel, *map_dir);
    if (!(density > 0) || !(e->probability > 0)) return std::nullopt;
    return sample_result{world_from_map(*env_, *map_dir), e->radiance, e->probability / density};
}

float env_sampler::pdf(vec3 world_dir) const { return lookup(world_dir).pdf; }

env_sampler::lookup_result env_sampler::lookup(vec3 world_dir) const {
    vec3 map_dir = map_from_world(*env_, world_dir);
    int texel = texel_index(*env_, map_dir);
    const texel_entry& e = entries_[size_t(texel)];
    return {e.radiance, e.probability > 0 ? e.probability / jacobian(texel, map_dir) : 0};
}

void env_sampler::prefetch_lookup(vec3 world_dir) const {
    __builtin_prefetch(&entries_[size_t(texel_index(*env_, map_from_world(*env_, world_dir)))]);
}

}  // namespace iblab
