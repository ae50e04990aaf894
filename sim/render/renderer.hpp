// renderer.hpp - off-screen renderer of the simulated scene (OSMesa).
//
// The Smart-Six as lit cylinders along its DH frames (one per link, one per
// joint axis), the tray as a plate, each container as a glass wall (drawn
// translucent, so the liquid shows through) on an opaque base, and its liquid
// with the free surface of free_surface.hpp on a polar mesh: `sectors`
// vertices around the wall (theta = 0, pi/2, pi, ... among them) and `rings`
// rings (in the container camera's view drawn in one flat colour, as dyed
// liquid against the light), so the wall's liquid line is exact at every wall vertex and off by
// A (2 pi/sectors)^2/8 between them. Multisampled (resolved before reading)
// so edges carry sub-pixel coverage. Same state, same pixels: llvmpipe
// rasterises deterministically whatever its thread count.
//
// One renderer per thread (OSMesa binds its context to the calling thread).
#pragma once

#include <memory>
#include <string>

#include "camera.hpp"
#include "image.hpp"
#include "scene_state.hpp"

namespace slosh::sim {

// The container camera's view is the measured one: fine mesh, multisampled.
// The world view shows the liquid a few dozen pixels wide: a coarser mesh.
struct RenderOptions {
    int samples = 4;         // container view multisampling (1: none), capped at what the driver offers
    int sectors = 256;       // container view: around the liquid, a multiple of 4 in 16..4096
    int rings = 48;          // container view: radial rings of the liquid surface, 2..1024
    int world_samples = 1;   // world view
    int world_sectors = 64;
    int world_rings = 12;
};

struct RenderColours {
    float liquid[3] = {0.10f, 0.36f, 0.86f};
    float glass[4] = {0.80f, 0.84f, 0.88f, 0.22f};  // alpha: opacity of one wall layer
    float background[3] = {1.0f, 1.0f, 1.0f};
};

class Renderer {
public:
    // Throws std::runtime_error when no OSMesa context can be created, and
    // std::invalid_argument on bad options.
    explicit Renderer(const RenderOptions &opt = {});
    ~Renderer();
    Renderer(const Renderer &) = delete;
    Renderer &operator=(const Renderer &) = delete;

    // The whole scene through a world camera. Throws std::invalid_argument on
    // a bad scene or camera (scene_problem, camera_problem).
    Image world(const SceneState &s, const CameraConfig &cam);
    // Container i alone (wall, base, liquid) against the plain background,
    // through a camera given in that container's frame.
    Image container(const SceneState &s, size_t i, const CameraConfig &cam);

    // Liquid surface vertices of the last frame that lay above the rim or
    // below the base (a state the container cannot hold): drawn clamped to
    // the rim or the base, never above or through it; 0 for a valid state.
    long clamped_vertices() const;

    const RenderOptions &options() const { return opt_; }
    int samples() const;           // the container view's multisampling in use
    std::string gl_description() const;  // GL_RENDERER and GL_VERSION

private:
    struct Impl;
    RenderOptions opt_;
    std::unique_ptr<Impl> impl_;
};

}  // namespace slosh::sim
