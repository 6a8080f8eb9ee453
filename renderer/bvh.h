// Ray queries against the scene's triangles. Embree 3 lives behind this header alone.
#pragma once

#include <cmath>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "scene/scene.h"

namespace iblab {

struct ray {
    vec3 origin, direction;
    float tmax = INFINITY;
};

struct hit {
    float t;
    int mesh, triangle;
    float u, v;  // barycentrics of vertices 1 and 2
};

/// A recorded query, for replaying the renderer's exact rays through bare traversal.
struct logged_ray {
    ray r;
    bool shadow;
};

class bvh {
  public:
    /// packet_width 0: the widest packet Embree traverses natively on this CPU (16 with AVX-512,
    /// 8 with AVX2, 4 with SSE, else single rays); else 1, 4, 8 or 16 (one wider than the native
    /// width Embree emulates, slowly: for tests).
    explicit bvh(const scene& s, int packet_width = 0);
    ~bvh();
    bvh(const bvh&) = delete;
    bvh& operator=(const bvh&) = delete;

    std::optional<hit> intersect(const ray& r) const;
    bool occluded(const ray& r) const;

    /// Traces up to packet_size rays together (the lanes where `active` is set) and writes each
    /// one's hit: the same hits as intersect() one by one, faster for rays that start close
    /// together in similar directions (`coherent`: camera rays). Embree traverses them in
    /// packets of packet_width().
    static constexpr int packet_size = 16;
    void intersect(std::span<const ray> rays, std::span<const bool> active,
                   std::span<std::optional<hit>> hits, bool coherent) const;
    /// The width of Embree's packets here: the native one, or the constructor's.
    int packet_width() const;

    /// While set on a thread, every query of that thread is appended to `log` (benchmarks only).
    static void log_rays_on_this_thread(std::vector<logged_ray>* log);
    /// Traces rays with plain rtcIntersect1 / rtcOccluded1 and nothing else; returns the number
    /// of hits so that the work cannot be optimized away.
    size_t replay(const std::vector<logged_ray>& rays) const;

  private:
    struct impl;
    std::unique_ptr<impl> impl_;
};

}  // namespace iblab
