#define TINYGLTF_NO_INCLUDE_STB_IMAGE
#define TINYGLTF_NO_INCLUDE_STB_IMAGE_WRITE
#include "approx/ao_bake.h"

#include <fmt/core.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tiny_gltf.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.h"
#include "core/output_files.h"
#include "core/stopwatch.h"
#include "core/version.h"
#include "renderer/integrator.h"
#include "renderer/rng.h"
#include "renderer/sampling.h"

namespace iblab {

std::vector<vec3> vertex_normals(const mesh& m) {
    if (!m.normals.empty()) return m.normals;
    std::vector<vec3> normals(m.positions.size());
    for (const auto& t : m.triangles) {
        vec3 area = cross(m.positions[t[1]] - m.positions[t[0]], m.positions[t[2]] - m.positions[t[0]]);
        for (uint32_t v : t) normals[v] += area;  // area-weighted
    }
    for (vec3& n : normals) n = length(n) > 0 ? normalize(n) : vec3{0, 1, 0};
    return normals;
}

std::vector<float> bake_vertex_ao(const scene& s, const bvh& accel, int mesh_index,
                                  const ao_bake_options& options) {
    const mesh& m = s.meshes[size_t(mesh_index)];
    std::vector<vec3> normals = vertex_normals(m);
    vec3 lo(INFINITY), hi(-INFINITY);
    for (vec3 p : m.positions)
        for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
    float offset = 1e-4f * length(hi - lo);  // just above the surface, at the mesh's scale
    std::vector<float> ao(m.positions.size());
    tbb::parallel_for(tbb::blocked_range<size_t>(0, ao.size()), [&](const tbb::blocked_range<size_t>& range) {
        for (size_t v = range.begin(); v != range.end(); ++v) {
            vec3 n = normals[v];
            frame f = frame::from_normal(n);
            ray r = spawn_ray(m.positions[v] + n * offset, n, n, options.max_distance);
            uint64_t vertex_key = hash(uint64_t(mesh_index), v);
            int open = 0;
            for (int i = 0; i < options.rays; ++i) {
                sampler u(options.seed, vertex_key, uint32_t(i));  // stratified over the rays
                r.direction = f.to_world(sample_cosine_hemisphere(u.next2d()));
                open += !accel.occluded(r);
            }
            ao[v] = float(open) / float(options.rays);
        }
    });
    return ao;
}

namespace {

// Everything into buffer 0, with no uri: tinygltf's GLB writer puts buffer 0 into the binary
// chunk only when its uri is empty, and writes every other buffer as a base64 data: URI (which
// the glTF validator warns about in a GLB: DATA_URI_GLB).
void merge_buffers(tinygltf::Model& model) {
    if (model.buffers.empty()) model.buffers.emplace_back();
    std::vector<size_t> start(model.buffers.size(), 0);
    std::vector<unsigned char>& bytes = model.buffers[0].data;
    for (size_t b = 1; b < model.buffers.size(); ++b) {
        while (bytes.size() % 4) bytes.push_back(0);  // keeps every accessor's alignment
        start[b] = bytes.size();
        bytes.insert(bytes.end(), model.buffers[b].data.begin(), model.buffers[b].data.end());
    }
    for (tinygltf::BufferView& view : model.bufferViews) {
        view.byteOffset += start[size_t(view.buffer)];
        view.buffer = 0;
    }
    model.buffers.resize(1);
    model.buffers[0].uri.clear();
}

// The target of every buffer view that a primitive's attributes (and morph targets) or indices
// read, where the file left it out (the validator's hint BUFFER_VIEW_TARGET_MISSING).
void set_buffer_view_targets(tinygltf::Model& model) {
    auto set = [&](int accessor, int target) {
        if (accessor < 0 || size_t(accessor) >= model.accessors.size()) return;
        int view = model.accessors[size_t(accessor)].bufferView;
        if (view >= 0 && size_t(view) < model.bufferViews.size() &&
            model.bufferViews[size_t(view)].target == 0)
            model.bufferViews[size_t(view)].target = target;
    };
    for (const tinygltf::Mesh& mesh : model.meshes)
        for (const tinygltf::Primitive& p : mesh.primitives) {
            set(p.indices, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
            for (const auto& [name, accessor] : p.attributes) set(accessor, TINYGLTF_TARGET_ARRAY_BUFFER);
            for (const auto& morph : p.targets)
                for (const auto& [name, accessor] : morph) set(accessor, TINYGLTF_TARGET_ARRAY_BUFFER);
        }
}

}  // namespace

bake_ao_result run_bake_ao(const std::string& input, const std::string& output,
                           const ao_bake_options& options) {
    namespace fs = std::filesystem;
    if (fs::path(output).extension() != ".glb") throw error(output, "the output must be a .glb file");
    if (options.rays < 1) throw error("--rays", "must be at least 1");
    scene s;
    s.source = input;
    gltf_content content = load_gltf(input);
    s.meshes = std::move(content.meshes);
    s.materials = std::move(content.materials);
    bvh accel(s);

    tinygltf::Model model;
    tinygltf::TinyGLTF gltf;
    std::string err, warning;
    bool binary = fs::path(input).extension() == ".glb";
    if (!(binary ? gltf.LoadBinaryFromFile(&model, &err, &warning, input)
                 : gltf.LoadASCIIFromFile(&model, &err, &warning, input)))
        throw error(input, err.empty() ? "cannot load glTF" : err);
    merge_buffers(model);
    std::vector<unsigned char>& bytes = model.buffers[0].data;

    bake_ao_result result{input, output, options, {}, 0, 0, 0};
    auto start = stopwatch_clock::now();
    std::map<std::pair<int, int>, bool> baked;
    for (int i = 0; i < int(s.meshes.size()); ++i) {
        const mesh& m = s.meshes[size_t(i)];
        auto key = std::pair{m.gltf_mesh, m.gltf_primitive};
        if (m.gltf_mesh < 0 || baked[key]) continue;  // a primitive placed twice keeps its first AO
        baked[key] = true;
        std::vector<float> ao = bake_vertex_ao(s, accel, i, options);
        result.rays += uint64_t(ao.size()) * uint64_t(options.rays);
        while (bytes.size() % 4) bytes.push_back(0);
        tinygltf::BufferView view;
        view.buffer = 0;
        view.byteOffset = bytes.size();
        view.byteLength = ao.size() * sizeof(float);
        view.target = TINYGLTF_TARGET_ARRAY_BUFFER;
        bytes.resize(bytes.size() + view.byteLength);
        std::memcpy(bytes.data() + view.byteOffset, ao.data(), view.byteLength);
        model.bufferViews.push_back(view);
        tinygltf::Accessor accessor;
        accessor.bufferView = int(model.bufferViews.size()) - 1;
        accessor.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
        accessor.type = TINYGLTF_TYPE_SCALAR;
        accessor.count = ao.size();
        accessor.minValues = {double(*std::min_element(ao.begin(), ao.end()))};
        accessor.maxValues = {double(*std::max_element(ao.begin(), ao.end()))};
        model.accessors.push_back(accessor);
        model.meshes[size_t(m.gltf_mesh)].primitives[size_t(m.gltf_primitive)].attributes["_AO"] =
            int(model.accessors.size()) - 1;
    }
    result.seconds = seconds_since(start);
    result.primitives = baked.size();
    while (bytes.size() % 4) bytes.push_back(0);
    set_buffer_view_targets(model);

    std::ostringstream glb;
    if (!gltf.WriteGltfSceneToStream(&model, glb, false, true)) throw error(output, "cannot write the glTF");
    std::string data = glb.str();
    result.glb.assign(data.begin(), data.end());
    return result;
}

nlohmann::json to_json(const bake_ao_result& r) {
    return {
        {"program", "iblab bake-ao"},
        {"version", IBLAB_VERSION},
        {"input", r.input},
        {"rays_per_vertex", r.options.rays},
        {"max_distance", std::isfinite(r.options.max_distance) ? nlohmann::json(r.options.max_distance)
                                                               : nlohmann::json("infinite")},
        {"seed", r.options.seed},
        {"primitives", r.primitives},
        {"rays", r.rays},
        {"seconds", r.seconds},
        {"rays_per_second", r.seconds > 0 ? double(r.rays) / r.seconds : 0.0},
    };
}

void bake_ao_command(const std::string& input, const std::string& output, const ao_bake_options& options) {
    check_outputs_apart({output, output + ".json"}, {input});
    bake_ao_result r = run_bake_ao(input, output, options);
    nlohmann::json info = to_json(r);
    write_outputs({{output,
                    [&](const std::string& path) {
                        std::ofstream out(path, std::ios::binary);
                        out.write(reinterpret_cast<const char*>(r.glb.data()), std::streamsize(r.glb.size()));
                        if (!out.flush()) throw error(path, "cannot write");
                    }},
                   {output + ".json", [&](const std::string& p) { write_text(p, info.dump(2) + "\n"); }}});
}

}  // namespace iblab
