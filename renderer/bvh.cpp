// The one file that includes Embree: device with its error callback, scene build, queries.
#include "renderer/bvh.h"

#include <embree3/rtcore.h>
#include <fmt/core.h>

#include "core/error.h"

namespace iblab {

namespace {

thread_local std::vector<logged_ray>* ray_log = nullptr;

void embree_error(void*, RTCError code, const char* message) {
    fmt::print(stderr, "iblab: embree error {}: {}\n", int(code), message ? message : "");
}

RTCRay to_embree(const ray& r) {
    RTCRay e{};
    e.org_x = r.origin.x, e.org_y = r.origin.y, e.org_z = r.origin.z;
    e.dir_x = r.direction.x, e.dir_y = r.direction.y, e.dir_z = r.direction.z;
    e.tnear = 0;
    e.tfar = r.tmax;
    e.mask = ~0u;
    e.flags = 0;
    return e;
}

}  // namespace

struct bvh::impl {
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;

    std::optional<hit> intersect(const ray& r) const {
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        RTCRayHit rh;
        rh.ray = to_embree(r);
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(scene, &context, &rh);
        if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
        return hit{rh.ray.tfar, int(rh.hit.geomID), int(rh.hit.primID), rh.hit.u, rh.hit.v};
    }

    // By default the native width: a wider packet is emulated, and slowly. On a Zen 2 EPYC (AVX2)
    // rtcIntersect16 made the default scene's render 20% slower than two rtcIntersect8.
    int packet_width = 1;

    template <int N, class RayHitN>
    void intersect_lanes(std::span<const ray> rays, std::span<const bool> active, size_t first,
                         std::span<std::optional<hit>> hits, RTCIntersectContext& context) const {
        alignas(64) int valid[N];
        alignas(64) RayHitN rh;
        bool any = false;
        for (size_t k = 0; k < size_t(N); ++k) {
            size_t lane = first + k;
            bool on = lane < rays.size() && active[lane];
            any = any || on;
            valid[k] = on ? -1 : 0;
            ray r = on ? rays[lane] : ray{};
            rh.ray.org_x[k] = r.origin.x, rh.ray.org_y[k] = r.origin.y, rh.ray.org_z[k] = r.origin.z;
            rh.ray.dir_x[k] = r.direction.x, rh.ray.dir_y[k] = r.direction.y, rh.ray.dir_z[k] = r.direction.z;
            rh.ray.tnear[k] = 0;
            rh.ray.tfar[k] = r.tmax;
            rh.ray.time[k] = 0;
            rh.ray.mask[k] = ~0u;
            rh.ray.id[k] = 0;
            rh.ray.flags[k] = 0;
            rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
            rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
        }
        if (!any) return;
        if constexpr (N == 16) rtcIntersect16(valid, scene, &context, &rh);
        if constexpr (N == 8) rtcIntersect8(valid, scene, &context, &rh);
        if constexpr (N == 4) rtcIntersect4(valid, scene, &context, &rh);
        for (size_t k = 0; k < size_t(N) && first + k < rays.size(); ++k) {
            size_t lane = first + k;
            if (!active[lane]) continue;
            if (rh.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID)
                hits[lane] = std::nullopt;
            else
                hits[lane] = hit{rh.ray.tfar[k], int(rh.hit.geomID[k]), int(rh.hit.primID[k]), rh.hit.u[k],
                                 rh.hit.v[k]};
        }
    }

    // Up to 16 rays in packets of the native width.
    void intersect_packet(std::span<const ray> rays, std::span<const bool> active,
                          std::span<std::optional<hit>> hits, bool coherent) const {
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        context.flags =
            coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
        for (size_t first = 0; first < rays.size(); first += size_t(packet_width)) {
            switch (packet_width) {
                case 16: intersect_lanes<16, RTCRayHit16>(rays, active, first, hits, context); break;
                case 8: intersect_lanes<8, RTCRayHit8>(rays, active, first, hits, context); break;
                case 4: intersect_lanes<4, RTCRayHit4>(rays, active, first, hits, context); break;
                default:
                    if (active[first]) hits[first] = intersect(rays[first]);
            }
        }
    }

    bool occluded(const ray& r) const {
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        RTCRay e = to_embree(r);
        rtcOccluded1(scene, &context, &e);
        return e.tfar < 0;  // Embree sets tfar to -inf on a hit
    }
};

bvh::bvh(const scene& s, int packet_width) : impl_(std::make_unique<impl>()) {
    IBLAB_CHECK(packet_width == 0 || packet_width == 1 || packet_width == 4 || packet_width == 8 ||
                packet_width == 16);
    impl_->device = rtcNewDevice(nullptr);
    if (!impl_->device)
        throw error("embree",
                    fmt::format("cannot create a device (error {})", int(rtcGetDeviceError(nullptr))));
    rtcSetDeviceErrorFunction(impl_->device, embree_error, nullptr);
    for (auto [width, property] : {std::pair{16, RTC_DEVICE_PROPERTY_NATIVE_RAY16_SUPPORTED},
                                   std::pair{8, RTC_DEVICE_PROPERTY_NATIVE_RAY8_SUPPORTED},
                                   std::pair{4, RTC_DEVICE_PROPERTY_NATIVE_RAY4_SUPPORTED}})
        if (rtcGetDeviceProperty(impl_->device, property) > 0) {
            impl_->packet_width = width;
            break;
        }
    if (packet_width > 0) impl_->packet_width = packet_width;
    impl_->scene = rtcNewScene(impl_->device);
    rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);
    for (size_t i = 0; i < s.meshes.size(); ++i) {
        const mesh& m = s.meshes[i];
        RTCGeometry geometry = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
        auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
            geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), m.positions.size()));
        auto* indices = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(
            geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t), m.triangles.size()));
        IBLAB_CHECK(vertices && indices);
        for (size_t v = 0; v < m.positions.size(); ++v)
            for (int k = 0; k < 3; ++k) vertices[3 * v + size_t(k)] = m.positions[v][k];
        for (size_t t = 0; t < m.triangles.size(); ++t)
            for (size_t k = 0; k < 3; ++k) indices[3 * t + k] = m.triangles[t][k];
        rtcCommitGeometry(geometry);
        unsigned id = rtcAttachGeometry(impl_->scene, geometry);
        IBLAB_CHECK(id == i);  // geometry ids are mesh indices
        rtcReleaseGeometry(geometry);
    }
    rtcCommitScene(impl_->scene);
    if (rtcGetDeviceError(impl_->device) != RTC_ERROR_NONE) throw error("embree", "scene build failed");
}

bvh::~bvh() {
    if (impl_->scene) rtcReleaseScene(impl_->scene);
    if (impl_->device) rtcReleaseDevice(impl_->device);
}

std::optional<hit> bvh::intersect(const ray& r) const {
    if (ray_log) ray_log->push_back({r, false});
    return impl_->intersect(r);
}

void bvh::intersect(std::span<const ray> rays, std::span<const bool> active,
                    std::span<std::optional<hit>> hits, bool coherent) const {
    IBLAB_CHECK(rays.size() <= size_t(packet_size) && active.size() >= rays.size() &&
                hits.size() >= rays.size());
    if (ray_log)
        for (size_t k = 0; k < rays.size(); ++k)
            if (active[k]) ray_log->push_back({rays[k], false});
    impl_->intersect_packet(rays, active, hits, coherent);
}

int bvh::packet_width() const {
    return impl_->packet_width;
}

bool bvh::occluded(const ray& r) const {
    if (ray_log) ray_log->push_back({r, true});
    return impl_->occluded(r);
}

void bvh::log_rays_on_this_thread(std::vector<logged_ray>* log) {
    ray_log = log;
}

size_t bvh::replay(const std::vector<logged_ray>& rays) const {
    size_t hits = 0;
    for (const logged_ray& r : rays)
        hits += r.shadow ? impl_->occluded(r.r) : impl_->intersect(r.r).has_value();
    return hits;
}

}  // namespace iblab
