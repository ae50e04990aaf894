// render_node.hpp - the renderer node: the simulator's arm and liquid states
// (from an LCM event log) rendered at a frame rate in simulation time, the
// virtual camera's wall height against the plant's, PNG frames, a contact
// sheet and (when Debian's ffmpeg is installed) an MP4.
#pragma once

#include <string>

#include "camera.hpp"

namespace slosh::sim {

struct RenderNodeOptions {
    std::string log;            // LCM event log of a run (slosh sim's run.lcmlog)
    std::string scenario;       // the run's scenario.json (empty: beside the log, if there)
    std::string out_dir;        // must exist
    double fps = 60;            // frames per second of simulation time, 1..1000
    int container = 0;          // the container the camera is fixed to (0-based)
    std::string world_camera;   // JSON files (empty: the defaults)
    std::string container_camera;
    bool write_frames = true;   // PNG per frame (the contact sheet and figures are always written)
    bool video = true;          // MP4 through ffmpeg when present
};

// Returns the exit code: 0 done, 1 failure, 2 bad input (message on stderr).
int run_render_node(const RenderNodeOptions &opt);

}  // namespace slosh::sim
