#include "approx/glossy_prefilter.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <vector>

#include "approx/envconvert.h"
#include "renderer/bsdf.h"

namespace iblab {

envmap prefilter_glossy(const envmap& source, float alpha, int width, int height) {
    // a flux-conserving reduction of the source to at most 256 x 128 texels
    envmap reduced = source.layout == env_layout::latlong && source.width <= 256
                         ? source
                         : convert_envmap(source, env_layout::latlong, 256, 128);
    std::vector<vec3> directions, radiance;
    std::vector<float> solid_angle;
    for (int t = 0; t < reduced.texel_count(); ++t) {
        auto d = texel_point_direction(reduced, t, {0.5f, 0.5f});
        if (!d) continue;
        directions.push_back(world_from_map(reduced, *d));
        radiance.push_back(reduced.texels[size_t(t)]);
        solid_angle.push_back(float(texel_solid_angle(reduced, t)));
    }
    envmap out = constant_envmap(vec3(0), width, height);
    out.file = source.file + " (glossy prefiltered)";
    tbb::parallel_for(tbb::blocked_range<int>(0, out.texel_count()),
                      [&](const tbb::blocked_range<int>& range) {
                          for (int t = range.begin(); t != range.end(); ++t) {
                              vec3 r = *texel_point_direction(out, t, {0.5f, 0.5f});
                              frame f = frame::from_normal(r);
                              vec3 sum;
                              double total = 0;
                              for (size_t i = 0; i < directions.size(); ++i) {
                                  float cos_l = dot(directions[i], r);
                                  if (cos_l <= 0) continue;
                                  vec3 h = f.to_local(normalize(directions[i] + r));
                                  float w = ggx_d(h, alpha) * cos_l * solid_angle[i];
                                  sum += radiance[i] * w;
                                  total += double(w);
                              }
                              out.texels[size_t(t)] = total > 0 ? sum / float(total) : vec3(0);
                          }
                      });
    return out;
}

}  // namespace iblab
